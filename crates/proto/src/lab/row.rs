//! The `<Row Pos Pattern>` shorthand of grid mazes (`physics.md` §1.5, `protocol.md` §3.1.2;
//! the original's `cbLabHandler::startElement`, `cblabhandler.cpp:122-186`).
//!
//! Cell size S = 2, wall half-thickness 0.05·S = 0.1, gap 0. The pattern is indexed by character
//! position `col` from 0 — UTF-16 code units, as Qt's `QString` indexes it, so `·` (U+00B7) is one
//! position; the scan stops at the end or at a NUL.
//!
//! * **Even `Pos` r**: each `|` at `col` is a vertical wall, x ∈ [2(col+1)/3 − 0.1, 2(col+1)/3 + 0.1],
//!   y ∈ [r, r+2]; corners (x−.1, r), (x+.1, r), (x+.1, r+2), (x−.1, r+2).
//! * **Odd r**: only `col % 3 == 0` is looked at. A `-` outside a run starts one (`start = col`);
//!   a space inside a run ends it with `end = col − 3`; a `-` at exactly `col == 39` ends the run
//!   with `end = 39` (the original's hard-wired 14-column width — a `-` there first starts a run
//!   if none is open, so it can be a one-cell wall). Each run is one rectangle x ∈ [2·start/3,
//!   2·end/3 + 2], y ∈ [r+1 − 0.1, r+1 + 0.1]; corners (x0, y−.1), (x1, y−.1), (x1, y+.1),
//!   (x0, y+.1). A run still open at the end of the pattern is lost (the quirk of §3.1.2). Other
//!   characters at `col % 3 == 0` neither start nor end a run.
//!
//! Parity follows C's `%`: a negative odd `Pos` is odd (−1 % 2 == −1). Every coordinate is
//! computed with the original's expression and operation order, so the doubles are identical
//! (e.g. `((col+1)/3.0 − 0.05)·2.0`, not `2(col+1)/3 − 0.1`). Row walls have height 4.
use super::{Point, Wall};

const CUBE_SIZE: f64 = 2.0;
const WALL_WIDTH: f64 = 0.05;
const WALL_GAP: f64 = 0.0;
const ROW_WALL_HEIGHT: f64 = 4.0;
/// The column at which a `-` always closes a horizontal run.
const LAST_RUN_COLUMN: usize = 39;

/// The walls of one `<Row>`, in creation order.
pub(crate) fn row_walls(pos: i32, pattern: &str) -> Vec<Wall> {
    let row = f64::from(pos);
    let mut walls = Vec::new();
    let mut runs = Runs::default();
    for (col, unit) in pattern.encode_utf16().take_while(|&u| u != 0).enumerate() {
        if pos % 2 == 0 {
            if unit == u16::from(b'|') {
                walls.push(vertical(col, row));
            }
        } else if col % 3 == 0 {
            if let Some((start, end)) = runs.step(col, unit) {
                walls.push(horizontal(start, end, pos));
            }
        }
    }
    walls
}

/// The horizontal-run state machine of a pattern, fed the characters at `col % 3 == 0` (the
/// same in 2022 and 2026).
#[derive(Debug, Default)]
pub(super) struct Runs {
    /// The column where the open run started.
    start: Option<usize>,
}

impl Runs {
    /// Feeds `unit` at run column `col`; returns the run `(start, end)` it finishes, if any.
    pub(super) fn step(&mut self, col: usize, unit: u16) -> Option<(usize, usize)> {
        let is_dash = unit == u16::from(b'-');
        let is_space = unit == u16::from(b' ');
        if is_dash && self.start.is_none() {
            self.start = Some(col);
        }
        let start = self.start?;
        let closes_at_last_column = is_dash && col == LAST_RUN_COLUMN;
        if !is_space && !closes_at_last_column {
            return None;
        }
        self.start = None;
        let end = if is_dash { col } else { col - 3 };
        Some((start, end))
    }
}

/// A `|` at `col` on an even row.
fn vertical(col: usize, row: f64) -> Wall {
    let c = (col + 1) as f64 / 3.0;
    let x0 = (c - WALL_WIDTH) * CUBE_SIZE;
    let x1 = (c + WALL_WIDTH) * CUBE_SIZE;
    let y0 = (row * 0.5 + WALL_GAP) * CUBE_SIZE;
    let y1 = (row * 0.5 + 1.0 - WALL_GAP) * CUBE_SIZE;
    rectangle(x0, x1, y0, y1, ROW_WALL_HEIGHT)
}

/// A run of `-` from column `start` to column `end` (both multiples of 3) on odd row `pos`.
fn horizontal(start: usize, end: usize, pos: i32) -> Wall {
    let x0 = (start as f64 / 3.0 + WALL_GAP) * CUBE_SIZE;
    let x1 = (end as f64 / 3.0 + 1.0 - WALL_GAP) * CUBE_SIZE;
    // (row+1) is an int expression in the original; i64 avoids overflow at i32::MAX.
    let boundary = (i64::from(pos) + 1) as f64 * 0.5;
    let y0 = (boundary - WALL_WIDTH) * CUBE_SIZE;
    let y1 = (boundary + WALL_WIDTH) * CUBE_SIZE;
    rectangle(x0, x1, y0, y1, ROW_WALL_HEIGHT)
}

/// A wall of `height` with corners (x0,y0), (x1,y0), (x1,y1), (x0,y1): counter-clockwise.
pub(super) fn rectangle(x0: f64, x1: f64, y0: f64, y1: f64, height: f64) -> Wall {
    Wall {
        height,
        corners: vec![
            Point { x: x0, y: y0 },
            Point { x: x1, y: y0 },
            Point { x: x1, y: y1 },
            Point { x: x0, y: y1 },
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn corners(wall: &Wall) -> Vec<(f64, f64)> {
        wall.corners.iter().map(|p| (p.x, p.y)).collect()
    }

    fn close(a: &[(f64, f64)], b: &[(f64, f64)]) -> bool {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(p, q)| (p.0 - q.0).abs() < 1e-12 && (p.1 - q.1).abs() < 1e-12)
    }

    #[test]
    fn verified_c1_vertical_wall() {
        // C1 Pos 12, '|' at c = 11 → (7.9,12), (8.1,12), (8.1,14), (7.9,14) [verified].
        let walls = row_walls(12, "           |              |              ");
        assert_eq!(walls.len(), 2);
        assert!(close(
            &corners(&walls[0]),
            &[(7.9, 12.0), (8.1, 12.0), (8.1, 14.0), (7.9, 14.0)]
        ));
        assert_eq!(walls[0].height, 4.0);
    }

    #[test]
    fn verified_c1_horizontal_run() {
        // Pos 11 "--+--+--+--+  +--+…" → x 0..8 at y = 12 [verified].
        let walls = row_walls(11, "--+--+--+--+  +--+--+--+  +  +  +  +  +  ");
        assert!(close(
            &corners(&walls[0]),
            &[(0.0, 11.9), (8.0, 11.9), (8.0, 12.1), (0.0, 12.1)]
        ));
        assert!(close(
            &corners(&walls[1]),
            &[(10.0, 11.9), (16.0, 11.9), (16.0, 12.1), (10.0, 12.1)]
        ));
        assert_eq!(walls.len(), 2);
    }

    #[test]
    fn a_dash_at_column_39_closes_the_run_and_an_open_run_is_lost() {
        let full = format!("{}-", "  +".repeat(13)); // only col 39 is '-'
        let walls = row_walls(1, &full);
        assert_eq!(walls.len(), 1);
        assert!(close(
            &corners(&walls[0]),
            &[(26.0, 1.9), (28.0, 1.9), (28.0, 2.1), (26.0, 2.1)]
        ));
        // A run that reaches the end of a short pattern without col 39 is dropped.
        assert!(row_walls(1, "--+--").is_empty());
        // The same run closed by a space is kept.
        assert_eq!(row_walls(1, "--+--+  ").len(), 1);
    }

    #[test]
    fn other_characters_at_run_columns_neither_start_nor_end() {
        // '+' at col 3 does not end the run started at col 0; the space at col 6 does.
        let walls = row_walls(3, "--++++  ");
        assert_eq!(walls.len(), 1);
        assert!(close(
            &corners(&walls[0]),
            &[(0.0, 3.9), (4.0, 3.9), (4.0, 4.1), (0.0, 4.1)]
        ));
        // A dash at a column that is not a multiple of 3 starts nothing.
        assert!(row_walls(3, " -  ").is_empty());
    }

    #[test]
    fn characters_are_counted_not_bytes() {
        // '·' is two bytes in UTF-8 but one position: the '|' is still at col 2.
        let walls = row_walls(0, "··|");
        assert_eq!(walls.len(), 1);
        assert!((walls[0].corners[0].x - 1.9).abs() < 1e-12);
        // Odd rows: '·' at col 0 is decoration, the dash at col 3 starts a run.
        let walls = row_walls(1, "·  --  ");
        assert_eq!(walls.len(), 1);
        assert!((walls[0].corners[0].x - 2.0).abs() < 1e-12);
    }

    #[test]
    fn parity_follows_c_for_negative_rows() {
        assert_eq!(row_walls(-2, "  |").len(), 1); // even
        assert_eq!(row_walls(-1, "  |").len(), 0); // odd: '|' ignored
        assert_eq!(row_walls(-1, "-- ").len(), 0); // run open at end: lost
        assert_eq!(row_walls(-1, "--+  ").len(), 1);
    }

    #[test]
    fn the_scan_stops_at_a_nul() {
        assert!(row_walls(0, "\0|").is_empty());
    }
}
