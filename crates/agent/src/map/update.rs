//! The map update stage: what perception saw this cycle (a [`Sighting`]) onto the [`GridMap`],
//! always in this order:
//!
//! 1. the wall readings of the robot's cell, one reading each ([`GridMap::read`]);
//! 2. a collision ([`Bump`]): when the robot was past its cell's centre, the wall ahead is the one
//!    it touched, read Closed with the weight of [`BUMP_READINGS`];
//! 3. the cell whose centre the robot is at, aligned, is visited;
//! 4. the token: the first time the ground sensor sees a target there (never in the start cell,
//!    where the robot begins and must return), that cell is the token.
//!
//! The answer, a [`MapUpdate`], is what the later stages react to: the collision, the token
//! just found, and an Open wall a reading said Closed (the map keeps it Open until a majority
//! says otherwise, [`GridMap::read`]; the robot must not drive into it meanwhile).
use super::{Cell, Dir, GridMap, Wall, WallReading, READINGS_TO_DECIDE};

/// Readings a collision is worth for the wall pushed against: it decides an unknown wall at once
/// and outweighs earlier readings of a known one.
pub const BUMP_READINGS: u32 = 3 * READINGS_TO_DECIDE;

/// A collision: the simulator cancelled the robot's move (a wall the map got wrong, or a control
/// error).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Bump {
    /// The robot's cell.
    pub cell: Cell,
    /// The axis direction the robot was moving in: the one it faces, or the one behind it when
    /// it was backing.
    pub ahead: Dir,
    /// Whether it was backing (moving against its heading), so that `ahead` is behind it.
    pub backing: bool,
    /// Whether the robot is past its cell's centre towards `ahead`, so that the wall it touched
    /// is the one ahead.
    pub pushing_ahead: bool,
}

impl Bump {
    /// The axis direction the robot faces.
    pub fn facing(&self) -> Dir {
        if self.backing {
            self.ahead.opposite()
        } else {
            self.ahead
        }
    }
}

/// What perception saw this cycle: the map update's input.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Sighting {
    /// Walls of the robot's cell read by the IR sensors.
    pub walls: Vec<WallReading>,
    /// The collision the Measures report, if any.
    pub bump: Option<Bump>,
    /// The cell whose centre the robot is at, aligned with an axis.
    pub centred: Option<Cell>,
    /// Whether the ground sensor sees a target.
    pub on_target: bool,
}

/// What the map update hands on.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct MapUpdate {
    /// The collision of this cycle.
    pub bump: Option<Bump>,
    /// The token cell, when it was found this cycle.
    pub token_found: Option<Cell>,
    /// The first wall, of this cycle's readings, that was Open on the map and read Closed (it
    /// may still be Open: see the module documentation).
    pub contradicted: Option<(Cell, Dir)>,
}

impl GridMap {
    /// The map update stage: see the module documentation.
    pub fn update(&mut self, sighting: &Sighting) -> MapUpdate {
        let mut contradicted = None;
        for reading in &sighting.walls {
            let (cell, dir) = (reading.cell, reading.dir);
            if reading.wall == Wall::Closed && self.wall(cell, dir) == Wall::Open {
                contradicted = contradicted.or(Some((cell, dir)));
            }
            self.read(*reading, 1);
        }
        if let Some(bump) = sighting.bump.filter(|b| b.pushing_ahead) {
            let touched = WallReading {
                cell: bump.cell,
                dir: bump.ahead,
                wall: Wall::Closed,
            };
            self.read(touched, BUMP_READINGS);
        }
        let mut token_found = None;
        if let Some(cell) = sighting.centred {
            self.mark_visited(cell);
            if sighting.on_target && cell != Cell::START && self.token().is_none() {
                self.set_token(cell);
                token_found = Some(cell);
            }
        }
        MapUpdate {
            bump: sighting.bump,
            token_found,
            contradicted,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bump(pushing_ahead: bool) -> Bump {
        Bump {
            cell: Cell::START,
            ahead: Dir::East,
            backing: false,
            pushing_ahead,
        }
    }

    #[test]
    fn wall_readings_reach_the_map_after_three_cycles() {
        let mut map = GridMap::new();
        let sighting = Sighting {
            walls: vec![WallReading {
                cell: Cell::START,
                dir: Dir::North,
                wall: Wall::Open,
            }],
            ..Sighting::default()
        };
        map.update(&sighting);
        map.update(&sighting);
        assert_eq!(map.wall(Cell::START, Dir::North), Wall::Unknown);
        assert_eq!(map.update(&sighting), MapUpdate::default());
        assert_eq!(map.wall(Cell::START, Dir::North), Wall::Open);
    }

    #[test]
    fn a_closed_reading_of_an_open_wall_is_handed_on_while_the_majority_keeps_it_open() {
        let mut map = GridMap::new();
        let east = |wall| Sighting {
            walls: vec![WallReading {
                cell: Cell::START,
                dir: Dir::East,
                wall,
            }],
            ..Sighting::default()
        };
        // Unknown, then Open on three readings: nothing contradicted.
        for _ in 0..3 {
            assert_eq!(map.update(&east(Wall::Closed)).contradicted, None);
        }
        let mut map = GridMap::new();
        for _ in 0..5 {
            assert_eq!(map.update(&east(Wall::Open)).contradicted, None);
        }
        assert_eq!(map.wall(Cell::START, Dir::East), Wall::Open);
        let doubted = Some((Cell::START, Dir::East));
        assert_eq!(map.update(&east(Wall::Closed)).contradicted, doubted);
        assert_eq!(map.wall(Cell::START, Dir::East), Wall::Open, "1 against 3");
        // The reading that flips the wall is a contradiction too; after it, none.
        for _ in 0..3 {
            assert_eq!(map.update(&east(Wall::Closed)).contradicted, doubted);
        }
        assert_eq!(map.wall(Cell::START, Dir::East), Wall::Closed);
        assert_eq!(map.update(&east(Wall::Closed)).contradicted, None);
    }

    #[test]
    fn a_bump_past_the_centre_closes_the_wall_ahead_and_is_handed_on() {
        let mut map = GridMap::new();
        let before = map.clone();
        let update = map.update(&Sighting {
            bump: Some(bump(false)),
            ..Sighting::default()
        });
        assert_eq!(update.bump, Some(bump(false)));
        assert_eq!(map, before, "short of the centre: which wall is not known");
        // Even against an Open wall with evidence, a bump outweighs it.
        map.read(
            WallReading {
                cell: Cell::START,
                dir: Dir::East,
                wall: Wall::Open,
            },
            3,
        );
        for _ in 0..2 {
            map.read(
                WallReading {
                    cell: Cell::START,
                    dir: Dir::East,
                    wall: Wall::Open,
                },
                1,
            );
        }
        map.update(&Sighting {
            bump: Some(bump(true)),
            ..Sighting::default()
        });
        assert_eq!(map.wall(Cell::START, Dir::East), Wall::Closed);
    }

    #[test]
    fn the_centred_cell_is_visited_and_the_token_found_once_never_at_the_start() {
        let mut map = GridMap::new();
        let at = |cell: Cell| Sighting {
            centred: Some(cell),
            on_target: true,
            ..Sighting::default()
        };
        assert_eq!(map.update(&at(Cell::START)).token_found, None);
        let north = Cell::new(1, 0);
        assert!(!map.is_visited(north));
        assert_eq!(map.update(&at(north)).token_found, Some(north));
        assert!(map.is_visited(north));
        assert_eq!(map.token(), Some(north));
        assert_eq!(map.update(&at(north)).token_found, None, "found once");
        let elsewhere = Cell::new(2, 0);
        assert_eq!(map.update(&at(elsewhere)).token_found, None);
        assert_eq!(map.token(), Some(north));
        // Not centred: nothing visited, whatever the ground sensor says.
        map.update(&Sighting {
            on_target: true,
            ..Sighting::default()
        });
        assert!(!map.is_visited(Cell::new(3, 0)));
    }
}
