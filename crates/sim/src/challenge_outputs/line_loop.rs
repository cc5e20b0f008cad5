//! The reference loops of the line-following challenges (`upstream-2026.md` §8.4, §8.8;
//! `cbrobot.cpp:1268-1395`): scoring 4 (LineControl2022, orthogonal lines) and scoring 7
//! (LineControl2023, 45° lines).
//!
//! Both walk the floor lines from the robot's start, heading 0°, with a blind first step of one
//! unit of their grid to +x. At every point they try the relative turns in a fixed order, testing
//! a probe point just ahead with `Lab::is_inside`, and take the first one that
//! lies on a line; the walk ends when it steps back onto the start point. The loop is the list of
//! points visited, start first, start not repeated at the end.
//!
//! | mode | grid point of a position p | turns, in order | probe | limit |
//! |---|---|---|---|---|
//! | 4 | `((int)(x+0.5), (int)(y+0.5))`, 1 × 1 cells | −90°, 0°, +90° | 0.5 from the cell | 1024 (the array) |
//! | 7 | `((int)(2x+0.5), (int)(2y+0.5))`, half units | −135° … +135° by 45° | 0.2 from the node | 500 (`exit(1)`) |
//!
//! A step moves by `(round(cos), round(sin))` of the direction taken, so a diagonal moves one grid
//! unit on both axes. Where the original hangs (a dead end shows a modal box that a headless run
//! never dismisses), walks forever or writes past its array, these functions return an error.

use ciberpath_proto::{Lab, Point};
use std::collections::BTreeSet;
use std::f64::consts::PI;

/// Capacity of the original's `controlCellPath[1024]`: the longest mode-4 loop.
pub const MAX_LINE_LOOP_2022: usize = 1024;
/// The longest mode-7 loop: the original exits when the walk passes 500 entries.
pub const MAX_LINE_LOOP_2023: usize = 500;

/// Why a lab has no line loop from the given start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LineLoopError {
    /// At (x, y) no turn leads onto a line. The original prints the message and shows a modal
    /// box (a headless run hangs).
    #[error("Lab has no Loop! Does not fit for this challenge! (dead end at ({x}, {y}))")]
    DeadEnd {
        /// x of the dead end, in lab units.
        x: f64,
        /// y of the dead end, in lab units.
        y: f64,
    },
    /// The walk enters a cycle that does not contain the start (the original walks until its
    /// array overflows or its limit exits it).
    #[error("the line walk from ({x}, {y}) never returns to it")]
    NeverReturns {
        /// x of the start point, in lab units.
        x: f64,
        /// y of the start point, in lab units.
        y: f64,
    },
    /// The loop would have more than `limit` points.
    #[error("the line loop has more than {limit} points")]
    TooLong {
        /// The limit of the mode.
        limit: usize,
    },
}

/// The 1 × 1 cell of mode 4 containing `p`: `((int)(x+0.5), (int)(y+0.5))`, truncating.
pub fn line_cell(p: Point) -> (i32, i32) {
    ((p.x + 0.5) as i32, (p.y + 0.5) as i32)
}

/// The half-unit node of mode 7 nearest `p`: `((int)(2x+0.5), (int)(2y+0.5))`, truncating; in
/// doubled coordinates.
pub fn line_node(p: Point) -> (i32, i32) {
    ((p.x * 2.0 + 0.5) as i32, (p.y * 2.0 + 0.5) as i32)
}

/// One walk's rules.
struct Walk {
    /// Relative turns in degrees, tried in order.
    turns: &'static [i32],
    /// Lab units per grid unit.
    unit: f64,
    /// Distance of the probe point from the grid point.
    probe: f64,
    /// Most points in the loop.
    limit: usize,
    /// Whether the limit is checked after appending (mode 7's `exit`) rather than before
    /// writing past the array (mode 4).
    check_after_push: bool,
}

/// The mode-4 (LineControl2022) reference loop from `start`, as [`line_cell`]s, start first.
///
/// # Errors
/// [`LineLoopError`] for a dead end, a walk that never returns, or a loop longer than
/// [`MAX_LINE_LOOP_2022`].
pub fn line_loop_2022(lab: &Lab, start: Point) -> Result<Vec<(i32, i32)>, LineLoopError> {
    let walk = Walk {
        turns: &[-90, 0, 90],
        unit: 1.0,
        probe: 0.5,
        limit: MAX_LINE_LOOP_2022,
        check_after_push: false,
    };
    walk.run(lab, line_cell(start))
}

/// The mode-7 (LineControl2023) reference loop from `start`, as [`line_node`]s (doubled
/// coordinates), start first.
///
/// # Errors
/// [`LineLoopError`] for a dead end, a walk that never returns, or a loop longer than
/// [`MAX_LINE_LOOP_2023`].
pub fn line_loop_2023(lab: &Lab, start: Point) -> Result<Vec<(i32, i32)>, LineLoopError> {
    let walk = Walk {
        turns: &[-135, -90, -45, 0, 45, 90, 135],
        unit: 0.5,
        probe: 0.2,
        limit: MAX_LINE_LOOP_2023,
        check_after_push: true,
    };
    walk.run(lab, line_node(start))
}

impl Walk {
    fn run(&self, lab: &Lab, first: (i32, i32)) -> Result<Vec<(i32, i32)>, LineLoopError> {
        let lab_units = |p: (i32, i32)| (f64::from(p.0) * self.unit, f64::from(p.1) * self.unit);
        let mut path = vec![first];
        let mut point = (first.0 + 1, first.1);
        let mut dir_deg: i32 = 0;
        let mut seen = BTreeSet::new();
        while point != first {
            if !self.check_after_push && path.len() >= self.limit {
                return Err(LineLoopError::TooLong { limit: self.limit });
            }
            if !seen.insert((point, dir_deg)) {
                let (x, y) = lab_units(first);
                return Err(LineLoopError::NeverReturns { x, y });
            }
            path.push(point);
            if self.check_after_push && path.len() > self.limit {
                return Err(LineLoopError::TooLong { limit: self.limit });
            }
            let (px, py) = lab_units(point);
            let turn = self.turns.iter().find_map(|&d| {
                let heading = f64::from(d + dir_deg) * PI / 180.0;
                let probe = Point {
                    x: px + heading.cos() * self.probe,
                    y: py + heading.sin() * self.probe,
                };
                lab.is_inside(probe).then_some((d, heading))
            });
            let Some((d, heading)) = turn else {
                return Err(LineLoopError::DeadEnd { x: px, y: py });
            };
            point = (
                (f64::from(point.0) + heading.cos()).round() as i32,
                (f64::from(point.1) + heading.sin()).round() as i32,
            );
            dir_deg = (dir_deg + d + 360) % 360;
        }
        Ok(path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_labs::{lab, line, p};

    /// The square of lines (2,2)–(6,2)–(6,6)–(2,6).
    fn square() -> Lab {
        lab(
            8.0,
            8.0,
            vec![
                line(p(2.0, 2.0), p(6.0, 2.0)),
                line(p(2.0, 6.0), p(6.0, 6.0)),
                line(p(2.0, 2.0), p(2.0, 6.0)),
                line(p(6.0, 2.0), p(6.0, 6.0)),
            ],
        )
    }

    #[test]
    fn grid_points_truncate_after_the_half_offset() {
        assert_eq!(line_cell(p(5.0, 10.0)), (5, 10));
        assert_eq!(line_cell(p(10.49, 9.51)), (10, 10));
        assert_eq!(line_cell(p(10.5, 9.49)), (11, 9));
        assert_eq!(line_node(p(4.0, 10.0)), (8, 20));
        assert_eq!(line_node(p(4.26, 9.74)), (9, 19));
    }

    #[test]
    fn mode_4_walks_the_square_turning_left_at_each_corner() {
        // From (2,2) heading +x the right turn probes below the line: nothing; straight on
        // to (6,2), then left up, left along the top, left down.
        let path = line_loop_2022(&square(), p(2.0, 2.0)).expect("a loop");
        let mut expected = vec![];
        expected.extend((2..6).map(|x| (x, 2)));
        expected.extend((2..6).map(|y| (6, y)));
        expected.extend((3..=6).rev().map(|x| (x, 6)));
        expected.extend((3..=6).rev().map(|y| (2, y)));
        assert_eq!(path, expected);
        assert_eq!(path.len(), 16);
    }

    #[test]
    fn mode_4_prefers_the_right_turn() {
        // A T junction at (4,2) with a short line down to (4,1): the right turn (down) is
        // taken before straight on, and the line's end is a dead end.
        let mut l = square();
        l.walls.push(line(p(4.0, 1.0), p(4.0, 2.0)));
        assert_eq!(
            line_loop_2022(&l, p(2.0, 2.0)),
            Err(LineLoopError::DeadEnd { x: 4.0, y: 1.0 })
        );
    }

    #[test]
    fn mode_4_line_that_ends_is_a_dead_end() {
        let l = lab(8.0, 4.0, vec![line(p(1.0, 2.0), p(4.0, 2.0))]);
        assert_eq!(
            line_loop_2022(&l, p(1.0, 2.0)),
            Err(LineLoopError::DeadEnd { x: 4.0, y: 2.0 })
        );
    }

    #[test]
    fn mode_4_walk_around_a_ring_away_from_the_start_never_returns() {
        // The start (1,2) is off every line; its blind step to (2,2) enters the square.
        assert_eq!(
            line_loop_2022(&square(), p(1.0, 2.0)),
            Err(LineLoopError::NeverReturns { x: 1.0, y: 2.0 })
        );
    }

    #[test]
    fn mode_7_walks_half_units_and_cuts_the_diagonal() {
        // A triangle (2,2)–(6,2)–(6,6)–back along the diagonal: at (6,6) heading +y only the
        // last turn tried, +135°, finds a line (the diagonal), which moves −1 on both axes.
        let l = lab(
            8.0,
            8.0,
            vec![
                line(p(2.0, 2.0), p(6.0, 2.0)),
                line(p(6.0, 2.0), p(6.0, 6.0)),
                line(p(2.0, 2.0), p(6.0, 6.0)),
            ],
        );
        let path = line_loop_2023(&l, p(2.0, 2.0)).expect("a loop");
        let mut expected = vec![];
        expected.extend((4..12).map(|x| (x, 4)));
        expected.extend((4..12).map(|y| (12, y)));
        expected.extend((5..=12).rev().map(|k| (k, k)));
        assert_eq!(path, expected);
    }

    #[test]
    fn mode_7_loop_longer_than_500_points_is_refused() {
        // A 66 × 66 square of lines has 4 · 132 = 528 half-unit points.
        let l = lab(
            70.0,
            70.0,
            vec![
                line(p(2.0, 2.0), p(68.0, 2.0)),
                line(p(2.0, 68.0), p(68.0, 68.0)),
                line(p(2.0, 2.0), p(2.0, 68.0)),
                line(p(68.0, 2.0), p(68.0, 68.0)),
            ],
        );
        assert_eq!(
            line_loop_2023(&l, p(2.0, 2.0)),
            Err(LineLoopError::TooLong { limit: 500 })
        );
        // The same square in mode 4 has 264 cells: within the 1024 of its array.
        assert_eq!(line_loop_2022(&l, p(2.0, 2.0)).map(|v| v.len()), Ok(264));
    }
}
