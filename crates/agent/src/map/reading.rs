//! Wall readings: the one tally of what perception says about each wall.
//!
//! A [`WallReading`] says Open or Closed for one side of a cell; [`GridMap::read`] counts it,
//! with a weight (how many readings it is worth), on the wall's own record:
//!
//! * While the wall is `Unknown`, readings are tallied net (+ Closed, − Open,
//!   [`GridMap::undecided`]). A wall reaches the map only when one state leads by
//!   [`READINGS_TO_DECIDE`]: it is then observed in that state once ([`GridMap::observe`]) and
//!   the tally starts again from zero. So a single noisy reading (the 1/d noise is gaussian: a 3σ
//!   reading happens every few hundred) cannot send the robot through a wall.
//! * Once the wall is known (observed, or inferred as the maze border), every reading is an
//!   observation of its own, and a contradiction is resolved by majority
//!   ([`GridMap::resolve_by_majority`]): a contradicting majority flips it.
//!
//! A tally left over when a wall becomes known by inference stays on its record, and counts again
//! should the inference be withdrawn.
use super::{Cell, Dir, GridMap, Observation, Wall};

/// Readings needed (net, one state over the other) before an unknown wall goes on the map.
pub const READINGS_TO_DECIDE: u32 = 3;

/// What one reading says about one wall: the side `dir` of `cell` is `wall`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WallReading {
    /// The cell whose side was read (the robot's cell).
    pub cell: Cell,
    /// The side.
    pub dir: Dir,
    /// What the reading says (`Unknown` says nothing).
    pub wall: Wall,
}

impl GridMap {
    /// The net readings (+ Closed, − Open) of the wall on side `dir` of `cell` not yet enough to
    /// decide it (zero outside the grid).
    pub fn undecided(&self, cell: Cell, dir: Dir) -> i32 {
        self.key(cell, dir)
            .map(|key| self.record(key).undecided)
            .unwrap_or_default()
    }

    /// Counts `reading` as `weight` readings of its wall: see the module documentation.
    pub fn read(&mut self, reading: WallReading, weight: u32) {
        let WallReading { cell, dir, wall } = reading;
        if wall == Wall::Unknown {
            return;
        }
        if self.wall(cell, dir) != Wall::Unknown {
            for _ in 0..weight {
                if let Observation::Conflict { .. } = self.observe(cell, dir, wall) {
                    self.resolve_by_majority(cell, dir);
                }
            }
            return;
        }
        // An Unknown wall is always inside the grid, so it has a record.
        let Some(key) = self.key(cell, dir) else {
            return;
        };
        let tally = &mut self.record_mut(key).undecided;
        let weight = i32::try_from(weight).unwrap_or(i32::MAX);
        *tally = if wall == Wall::Closed {
            tally.saturating_add(weight)
        } else {
            tally.saturating_sub(weight)
        };
        if tally.unsigned_abs() >= READINGS_TO_DECIDE {
            let decided = if *tally > 0 { Wall::Closed } else { Wall::Open };
            *tally = 0;
            self.observe(cell, dir, decided);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::Evidence;

    fn reading(cell: Cell, dir: Dir, wall: Wall) -> WallReading {
        WallReading { cell, dir, wall }
    }

    #[test]
    fn an_unknown_wall_is_decided_by_three_net_readings_from_either_side() {
        let mut map = GridMap::new();
        let east = Cell::new(0, 1);
        map.read(reading(Cell::START, Dir::East, Wall::Closed), 1);
        map.read(reading(east, Dir::West, Wall::Open), 1);
        map.read(reading(east, Dir::West, Wall::Closed), 1);
        assert_eq!(map.undecided(Cell::START, Dir::East), 1);
        assert_eq!(map.wall(Cell::START, Dir::East), Wall::Unknown);
        map.read(reading(Cell::START, Dir::East, Wall::Closed), 1);
        assert_eq!(map.wall(Cell::START, Dir::East), Wall::Unknown, "net 2");
        map.read(reading(east, Dir::West, Wall::Closed), 1);
        assert_eq!(map.wall(Cell::START, Dir::East), Wall::Closed);
        // One observation on the map, and the tally spent.
        assert_eq!(
            map.evidence(Cell::START, Dir::East),
            Evidence { open: 0, closed: 1 }
        );
        assert_eq!(map.undecided(east, Dir::West), 0);
    }

    #[test]
    fn a_heavy_reading_decides_at_once() {
        let mut map = GridMap::new();
        map.read(reading(Cell::START, Dir::North, Wall::Open), 3);
        assert_eq!(map.wall(Cell::START, Dir::North), Wall::Open);
        assert_eq!(
            map.evidence(Cell::START, Dir::North),
            Evidence { open: 1, closed: 0 }
        );
    }

    #[test]
    fn a_known_wall_takes_each_reading_as_evidence_and_flips_on_a_contradicting_majority() {
        let mut map = GridMap::new();
        let north = reading(Cell::START, Dir::North, Wall::Closed);
        map.read(north, 3);
        map.read(north, 1);
        assert_eq!(
            map.evidence(Cell::START, Dir::North),
            Evidence { open: 0, closed: 2 }
        );
        let open = reading(Cell::new(1, 0), Dir::South, Wall::Open);
        map.read(open, 2);
        assert_eq!(
            map.wall(Cell::START, Dir::North),
            Wall::Closed,
            "a tie keeps it"
        );
        map.read(open, 1);
        assert_eq!(map.wall(Cell::START, Dir::North), Wall::Open);
        assert_eq!(map.undecided(Cell::START, Dir::North), 0);
    }

    #[test]
    fn unknown_readings_and_the_grid_edge_change_nothing() {
        let mut map = GridMap::new();
        let before = map.clone();
        map.read(reading(Cell::START, Dir::North, Wall::Unknown), 5);
        map.read(reading(Cell::new(9, 0), Dir::North, Wall::Closed), 5);
        assert_eq!(map, before);
        let edge = Cell::new(6, 0);
        map.read(reading(edge, Dir::North, Wall::Open), 9);
        assert_eq!(map.wall(edge, Dir::North), Wall::Closed);
    }
}
