//! Doubting the map when it holds out of reach what cannot be: the missions' way out when a
//! wall is mapped Closed wrongly (a collision the estimate put at the wrong wall, readings taken
//! with the pose out).
//!
//! * **No way home** (the robot came from the start, so there is one): the robot goes to look
//!   again at the wall likeliest wrong ([`doubted_path`](super::doubted_path)), as long as it
//!   takes: its readings there either open it or add to its lead until another wall is likelier.
//! * **Nothing left to explore with a target not found** ([`Doubts::towards_unentered`]): the
//!   target is somewhere the robot has not been, so the robot goes to look again at the wall
//!   likeliest wrong between it and a cell not entered, among the walls read Closed at most
//!   [`DOUBT_MAX_LEAD`] times more often than Open. Each wall is looked at for [`DOUBT_LOOKS`]
//!   decisions and then given up on, and the wall chosen is kept until then (its lead grows
//!   with every reading on the way, so choosing again on the way would send the robot back and
//!   forth), so that a start truly walled off from the token still ends at home.
use std::collections::BTreeMap;

use super::{astar, doubted_path_where, lead, UnknownAs};
use crate::map::{Cell, Dir, GridMap, Wall};

/// The largest lead of Closed readings over Open ones at which a wall is doubted while a target
/// is missing: walls read Closed more surely are taken as they are. On the official PathFinder
/// lab PC_Scenario1 from its positions 1-3, walled off from the token, the agent ends at home
/// after 213, 410 and 1000 cycles at noise seed 1 (213, 264 and 614 without the doubt); with a
/// lead of 5, 231, 631 and 1172, of 8, 526, 877 and 1372.
pub const DOUBT_MAX_LEAD: u32 = 3;

/// Decisions a wall doubted while a target is missing is looked at (the robot facing it from
/// its cell's centre, a decision a cycle) before it is given up on.
pub const DOUBT_LOOKS: u32 = 8;

/// What a mission remembers of the walls it doubted while a target is missing.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Doubts {
    /// Decisions taken facing each wall, by the cell it was looked at from.
    looked: BTreeMap<(Cell, Dir), u32>,
    /// The wall the robot is on its way to look at.
    pursued: Option<(Cell, Dir)>,
}

impl Doubts {
    /// None yet.
    pub fn new() -> Doubts {
        Doubts::default()
    }

    /// With nothing left to explore and a target not found: the way to the wall to look at
    /// again, and that wall (the path is the robot's cell alone once there), or `None` when no
    /// wall is left to doubt. See the module documentation.
    pub fn towards_unentered(
        &mut self,
        map: &GridMap,
        robot: Cell,
    ) -> Option<(Vec<Cell>, (Cell, Dir))> {
        for _ in 0..2 {
            let looks = |key: &(Cell, Dir)| self.looked.get(key).copied().unwrap_or(0);
            let done = |(cell, dir): (Cell, Dir)| {
                let here = looks(&(cell, dir));
                let there = looks(&(cell.step(dir), dir.opposite()));
                here.max(there) >= DOUBT_LOOKS
                    || map.wall(cell, dir) == Wall::Open
                    || lead(map, cell, dir) > DOUBT_MAX_LEAD
            };
            let skip = |cell, dir| done((cell, dir));
            let unentered = |cell: Cell| map.is_possible(cell) && !map.is_visited(cell);
            let (_, nearest) = doubted_path_where(map, robot, unentered, skip)?;
            let wall = match self.pursued {
                Some(wall) if !done(wall) => wall,
                _ => nearest,
            };
            if wall.0 == robot {
                *self.looked.entry(wall).or_insert(0) += 1;
                self.pursued = Some(wall);
                return Some((vec![robot], wall));
            }
            if let Some(path) = astar(map, robot, wall.0, UnknownAs::Closed) {
                self.pursued = Some(wall);
                return Some((path, wall));
            }
            // Its cell out of reach now: choose again.
            self.pursued = None;
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::test_maps::{corridor, read_closed_again};
    use crate::map::WallReading;

    #[test]
    fn a_doubted_wall_is_kept_looked_at_then_given_up_on_and_sure_walls_are_not_doubted() {
        // The corridor (0, 0)..=(0, 2), every cell entered (corridor's), every wall read Closed
        // once but the passages: each of its walls to the cells beyond is doubtable.
        let mut map = corridor(0..=2);
        let end = Cell::new(0, 2);
        let mut doubts = Doubts::new();
        // From the far end: its own North wall first (cheapest, N before E, S, W).
        let north = (end, Dir::North);
        for _ in 0..DOUBT_LOOKS {
            assert_eq!(
                doubts.towards_unentered(&map, end),
                Some((vec![end], north))
            );
        }
        // Given up on: the next, East.
        let east = (end, Dir::East);
        assert_eq!(doubts.towards_unentered(&map, end), Some((vec![end], east)));
        // A wall read Closed surely (a lead over DOUBT_MAX_LEAD) is not doubted: South next.
        let reading = WallReading {
            cell: end,
            dir: Dir::East,
            wall: Wall::Closed,
        };
        map.read(reading, DOUBT_MAX_LEAD + 1);
        assert_eq!(
            doubts.towards_unentered(&map, end),
            Some((vec![end], (end, Dir::South)))
        );
        // From the start, the wall pursued is kept though nearer ones are as cheap.
        let start = Cell::START;
        let (path, wall) = doubts.towards_unentered(&map, start).expect("a wall");
        assert_eq!(wall, (end, Dir::South));
        assert_eq!(path, vec![start, Cell::new(0, 1), end]);
    }

    #[test]
    fn with_every_cell_entered_or_every_wall_sure_there_is_nothing_to_doubt() {
        let mut map = corridor(0..=2);
        let cells: Vec<Cell> = map.cells().collect();
        for cell in cells {
            map.mark_visited(cell);
        }
        assert_eq!(Doubts::new().towards_unentered(&map, Cell::START), None);
        let mut map = corridor(0..=2);
        read_closed_again(
            &mut map,
            (0..=2).map(|col| Cell::new(0, col)),
            DOUBT_MAX_LEAD + 1,
        );
        assert_eq!(Doubts::new().towards_unentered(&map, Cell::START), None);
    }
}
