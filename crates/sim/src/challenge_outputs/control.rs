//! The control challenge's reference loop (scoring mode 1, `protocol.md` §4.2;
//! `cbrobot.cpp:730-798`; `upstream-2026.md` §8.2).
//!
//! From the start cell the walk steps one cell to +x (without looking), heading 0°. At every cell
//! it tries the relative turns of [`turn_order`] — at 2022 −90° (right), then 0°, then +90°
//! (left); from 2026 on 0° (straight), then −90°, then +90° — and takes the first direction whose
//! neighbour centre is [`reachable`](super::reachable) from the cell centre. It stops when it steps
//! back onto the start cell. The loop is the list of cells visited, start first, start not
//! repeated at the end.
//!
//! Cells are the original's `((int)(x/2), (int)(y/2))`, C truncation towards zero
//! ([`Lab::cell_of_truncating`], `physics.md` §1.6).

use crate::geometry::{Sight, WallIndex};
use ciberpath_proto::{Compat, Lab, LabCell, Point};
use std::collections::BTreeSet;

/// Capacity of the original's cell array (`controlCellPath[1024]`, `cbrobot.h`).
pub const MAX_LOOP_CELLS: usize = 1024;

/// Why a lab has no control loop from the given start.
///
/// The original prints "Lab has no Loop! Does not fit for this challenge!" and exits the
/// simulator for a dead end; for the other two cases its behaviour is undefined (an endless walk
/// or a write past its 1024-cell array).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NoLoop {
    /// At cell (col, row) none of right, straight and left is reachable.
    #[error("Lab has no Loop! Does not fit for this challenge! (dead end at cell ({col}, {row}))")]
    DeadEnd {
        /// Column of the dead-end cell.
        col: i32,
        /// Row of the dead-end cell.
        row: i32,
    },
    /// The walk enters a cycle that does not contain the start cell.
    #[error("the right-hand walk from cell ({col}, {row}) never returns to it")]
    NeverReturns {
        /// Column of the start cell.
        col: i32,
        /// Row of the start cell.
        row: i32,
    },
    /// The loop would exceed the original's [`MAX_LOOP_CELLS`] cells.
    #[error("the control loop has more than {MAX_LOOP_CELLS} cells")]
    TooLong,
}

/// The relative turns, in degrees, the walk tries at each cell, in order: right, straight, left
/// at 2022 (`@e6cdaa7 cbrobot.cpp:771`); straight, right, left from 2026 on (8043a7e).
pub fn turn_order(compat: Compat) -> [i32; 3] {
    match compat {
        Compat::V2022 => [-90, 0, 90],
        Compat::V2026 => [0, -90, 90],
    }
}

/// The reference loop of `protocol.md` §4.2 for a robot starting at `start`, as cells, start
/// cell first, with the turn order of `compat`.
///
/// # Errors
/// [`NoLoop`] when the walk hits a dead end, cycles without returning to the start, or grows
/// past [`MAX_LOOP_CELLS`] cells.
pub fn control_loop(lab: &Lab, start: Point, compat: Compat) -> Result<Vec<LabCell>, NoLoop> {
    let walls = WallIndex::new(lab);
    let start_cell = Lab::cell_of_truncating(start);
    let mut path = vec![start_cell];
    let mut cell = LabCell::new(start_cell.row(), start_cell.col() + 1);
    let mut dir_deg: i32 = 0;
    let mut seen = BTreeSet::new();
    while cell != start_cell {
        if path.len() >= MAX_LOOP_CELLS {
            return Err(NoLoop::TooLong);
        }
        if !seen.insert((cell, dir_deg)) {
            return Err(NoLoop::NeverReturns {
                col: start_cell.col(),
                row: start_cell.row(),
            });
        }
        path.push(cell);
        let centre = cell.centre();
        let turn = turn_order(compat).into_iter().find_map(|d| {
            let heading = f64::from(d + dir_deg) * std::f64::consts::PI / 180.0;
            let probe = Point {
                x: centre.x + heading.cos() * 2.0,
                y: centre.y + heading.sin() * 2.0,
            };
            walls.reachable(centre, probe).then_some((d, heading))
        });
        let Some((d, heading)) = turn else {
            return Err(NoLoop::DeadEnd {
                col: cell.col(),
                row: cell.row(),
            });
        };
        cell = LabCell::new(
            (f64::from(cell.row()) + heading.sin()).round() as i32,
            (f64::from(cell.col()) + heading.cos()).round() as i32,
        );
        dir_deg = (dir_deg + d + 360) % 360;
    }
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::test_labs::{lab, p, rect};

    /// Cells `(col, row)` as the tests below write them.
    fn cells(cr: &[(i32, i32)]) -> Vec<LabCell> {
        cr.iter().map(|&(c, r)| LabCell::new(r, c)).collect()
    }

    #[test]
    fn the_loop_starts_in_the_truncated_start_cell() {
        // x = −0.5 truncates to column 0 (floor would say −1): the start of the 2 × 2 loop.
        let l = lab(4.0, 4.0, vec![]);
        let path = control_loop(&l, p(-0.5, 1.0), Compat::V2022).expect("square loop");
        assert_eq!(path[0], LabCell::new(0, 0));
    }

    #[test]
    fn ring_around_a_central_block_is_walked_clockwise() {
        // 3 × 3 cells with the centre cell walled in: the loop is the 8 outer cells.
        let l = lab(6.0, 6.0, vec![rect(1.9, 1.9, 4.1, 4.1)]);
        let path = control_loop(&l, p(1.0, 1.0), Compat::V2022).expect("ring has a loop");
        // Right-hand rule from (0,0) heading +x: (1,0), right is the border, so straight to
        // (2,0), then left (up) around the block, back along the top and down the left side.
        assert_eq!(
            path,
            cells(&[
                (0, 0),
                (1, 0),
                (2, 0),
                (2, 1),
                (2, 2),
                (1, 2),
                (0, 2),
                (0, 1)
            ])
        );
    }

    #[test]
    fn open_field_prefers_right_turns() {
        // 2 × 2 open cells: from (0,0) step to (1,0); right and straight hit the border, so
        // left to (1,1); there again only left, to (0,1); and left once more back to (0,0).
        let l = lab(4.0, 4.0, vec![]);
        let path = control_loop(&l, p(1.0, 1.0), Compat::V2022).expect("square loop");
        assert_eq!(path, cells(&[(0, 0), (1, 0), (1, 1), (0, 1)]));
    }

    #[test]
    fn from_2026_on_the_walk_goes_straight_first() {
        // 3 × 3 open cells from the centre (1,1), first step to (2,1) heading east. At 2022 the
        // walk turns right at once: (2,0), (1,0) and back to the start. At 2026 it goes straight
        // where it can: the border stops it at (2,1), it turns right to (2,0), then runs west
        // past the start cell's column and around the border, never to come back to (1,1).
        let l = lab(6.0, 6.0, vec![]);
        let start = p(3.0, 3.0);
        assert_eq!(
            control_loop(&l, start, Compat::V2022),
            Ok(cells(&[(1, 1), (2, 1), (2, 0), (1, 0)]))
        );
        assert_eq!(
            control_loop(&l, start, Compat::V2026),
            Err(NoLoop::NeverReturns { col: 1, row: 1 })
        );
        // Along the border (the right side always blocked) both orders walk the same loop.
        let corner = p(1.0, 1.0);
        assert_eq!(
            control_loop(&l, corner, Compat::V2026),
            control_loop(&l, corner, Compat::V2022)
        );
        assert_eq!(turn_order(Compat::V2022), [-90, 0, 90]);
        assert_eq!(turn_order(Compat::V2026), [0, -90, 90]);
    }

    #[test]
    fn corridor_without_loop_is_a_dead_end() {
        // A single row of 3 cells: the walk reaches the far end and cannot turn.
        let l = lab(6.0, 2.0, vec![]);
        // From (0,0): (1,0) → right/straight/left: straight to (2,0); at (2,0) all blocked.
        assert_eq!(
            control_loop(&l, p(1.0, 1.0), Compat::V2022),
            Err(NoLoop::DeadEnd { col: 2, row: 0 })
        );
    }

    #[test]
    fn walk_that_cycles_away_from_the_start_is_reported() {
        // 4 × 2 cells. The start cell (0,1) is walled off from everything; the blind first step
        // to (1,1) enters the ring (1,0)-(3,0)-(3,1)-(1,1), which the walk circles forever
        // ((0,0) is walled off too).
        let walls = vec![
            rect(0.0, 1.9, 2.0, 2.1), // between (0,0) and (0,1)
            rect(1.9, 0.0, 2.1, 2.0), // between (0,0) and (1,0)
            rect(1.9, 2.0, 2.1, 4.0), // between (0,1) and (1,1)
        ];
        let l = lab(8.0, 4.0, walls);
        assert_eq!(
            control_loop(&l, p(1.0, 3.0), Compat::V2022),
            Err(NoLoop::NeverReturns { col: 0, row: 1 })
        );
    }
}
