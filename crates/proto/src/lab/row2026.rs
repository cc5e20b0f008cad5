//! The `<Row Pos Height Pattern>` shorthand as the 2026 upstream reads it (`upstream-2026.md`
//! §1.2; `cblabhandler.cpp:123-213` at 528480e): wall heights, `\` and `/` diagonals, `|` in every
//! row, and horizontal runs in even rows as height-0 floor lines.
//!
//! Cell size 2, wall width **0.2** (an absolute constant; 2022's 0.05 was a fraction of the cell),
//! gap 0. The pattern is indexed by UTF-16 position `col` from 0 and stops at the end or at a NUL,
//! as in 2022 (module `row`). Every row, whatever its parity, applies four rules, the first that
//! matches wins:
//!
//! 1. `|`: the rectangle x ∈ [2(col+1)/3 − 0.1, 2(col+1)/3 + 0.1], y ∈ [r, r+2], corners
//!    (x−, r), (x+, r), (x+, r+2), (x−, r+2).
//! 2. `\`: a 0.2-wide diagonal from A = (2·col/3, r+2) down to B = (2·(col+3)/3, r), its ends cut
//!    square; with a = 0.1·cos(π/4) and b = 0.1·sin(π/4) (1 ulp apart), the corners
//!    (Ax−a, Ay−b), (Ax+a, Ay+b), (Bx+a, By+b), (Bx−a, By−b) — a **clockwise** list, kept as the
//!    original keeps it (Row walls are never reordered).
//! 3. `/`: from A = (2·col/3, r) up to B = (2·(col+3)/3, r+2), corners (Ax−a, Ay+b),
//!    (Ax+a, Ay−b), (Bx+a, By−b), (Bx−a, By+b).
//! 4. otherwise, at `col % 3 == 0`, the run logic of 2022 unchanged (a `-` starts a run, a space
//!    ends it at col − 3, a `-` at col 39 ends it at 39, an open run is lost): the rectangle
//!    x ∈ [2·start/3, 2·end/3 + 2], y ∈ [(r+1) − 0.1, (r+1) + 0.1].
//!
//! Every wall gets the row's `Height` (default 4), except the runs of **even** rows, which get
//! 0: floor lines through the middle of cell row r/2 (pc-2425). Parity is C's `r % 2 == 1`, so a
//! run of a negative odd row is a line too. Walls are appended in scan order, a run when it
//! ends. Every coordinate uses the original's expression and operation order; for the rows and
//! columns of every old lab they give the same bits as 2022's expressions (checked over every
//! official lab by `tests/every_file_loads.rs`).
use super::row::{rectangle, Runs};
use super::{Point, Wall};
use std::f64::consts::FRAC_PI_4;

const CUBE_SIZE: f64 = 2.0;
const WALL_WIDTH: f64 = 0.2;
const WALL_GAP: f64 = 0.0;
const BAR: u16 = b'|' as u16;
const BACKSLASH: u16 = b'\\' as u16;
const SLASH: u16 = b'/' as u16;

/// The walls of one `<Row>` whose `Height` is `height`, in creation order.
pub(crate) fn row_walls(pos: i32, height: f64, pattern: &str) -> Vec<Wall> {
    let row = f64::from(pos);
    let mut walls = Vec::new();
    let mut runs = Runs::default();
    for (col, unit) in pattern.encode_utf16().take_while(|&u| u != 0).enumerate() {
        let wall = match unit {
            BAR => Some(vertical(col, row, height)),
            BACKSLASH => Some(falling(col, row, height)),
            SLASH => Some(rising(col, row, height)),
            _ if col % 3 == 0 => runs.step(col, unit).map(|(start, end)| {
                let run_height = if pos % 2 == 1 { height } else { 0.0 };
                horizontal(start, end, pos, run_height)
            }),
            _ => None,
        };
        walls.extend(wall);
    }
    walls
}

/// The x of a vertical wall's centre line, `((col+1)/3.0)*2.0`.
fn vertical_x(col: usize) -> f64 {
    ((col + 1) as f64 / 3.0) * CUBE_SIZE
}

/// Rule 1: a `|` at `col` on row `row`.
fn vertical(col: usize, row: f64, height: f64) -> Wall {
    let x = vertical_x(col);
    let y0 = (row * 0.5 + WALL_GAP) * CUBE_SIZE;
    let y1 = (row * 0.5 + 1.0 - WALL_GAP) * CUBE_SIZE;
    rectangle(x - WALL_WIDTH * 0.5, x + WALL_WIDTH * 0.5, y0, y1, height)
}

/// The x and y half-width offsets of a diagonal, `0.2*0.5*cos(π/4)` and `0.2*0.5*sin(π/4)`.
fn diagonal_offsets() -> (f64, f64) {
    (
        WALL_WIDTH * 0.5 * FRAC_PI_4.cos(),
        WALL_WIDTH * 0.5 * FRAC_PI_4.sin(),
    )
}

/// The x of a diagonal's left end (`col/3.0*2.0`) and right end (`(col+3)/3.0*2.0`).
fn diagonal_xs(col: usize) -> (f64, f64) {
    (
        (col as f64 / 3.0) * CUBE_SIZE,
        ((col + 3) as f64 / 3.0) * CUBE_SIZE,
    )
}

/// Rule 2: a `\` from the top-left corner of its cell column to the bottom-right one.
fn falling(col: usize, row: f64, height: f64) -> Wall {
    let (a, b) = diagonal_offsets();
    let (ax, bx) = diagonal_xs(col);
    let ay = (row * 0.5 + 1.0 + WALL_GAP) * CUBE_SIZE;
    let by = (row * 0.5 - WALL_GAP) * CUBE_SIZE;
    polygon(
        height,
        [
            (ax - a, ay - b),
            (ax + a, ay + b),
            (bx + a, by + b),
            (bx - a, by - b),
        ],
    )
}

/// Rule 3: a `/` from the bottom-left corner of its cell column to the top-right one.
fn rising(col: usize, row: f64, height: f64) -> Wall {
    let (a, b) = diagonal_offsets();
    let (ax, bx) = diagonal_xs(col);
    let ay = (row * 0.5 + WALL_GAP) * CUBE_SIZE;
    let by = (row * 0.5 + 1.0 - WALL_GAP) * CUBE_SIZE;
    polygon(
        height,
        [
            (ax - a, ay + b),
            (ax + a, ay - b),
            (bx + a, by - b),
            (bx - a, by + b),
        ],
    )
}

/// Rule 4: a run of `-` from column `start` to column `end` on row `pos`.
fn horizontal(start: usize, end: usize, pos: i32, height: f64) -> Wall {
    let x0 = (start as f64 / 3.0 + WALL_GAP) * CUBE_SIZE;
    let x1 = (end as f64 / 3.0 + 1.0 - WALL_GAP) * CUBE_SIZE;
    // (row+1) is an int expression in the original; i64 avoids overflow at i32::MAX.
    let y = ((i64::from(pos) + 1) as f64 * 0.5) * CUBE_SIZE;
    rectangle(x0, x1, y - WALL_WIDTH * 0.5, y + WALL_WIDTH * 0.5, height)
}

/// A wall of `height` with these corners, in this order.
fn polygon(height: f64, corners: [(f64, f64); 4]) -> Wall {
    Wall {
        height,
        corners: corners.iter().map(|&(x, y)| Point { x, y }).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn corners(wall: &Wall) -> Vec<(f64, f64)> {
        wall.corners.iter().map(|p| (p.x, p.y)).collect()
    }

    /// cos(π/4) = 0.7071067811865476 and sin(π/4) = 0.7071067811865475 as glibc gives them
    /// (`upstream-2026.md` §1.2): 1/√2 rounded, and the double below it.
    const COS: f64 = std::f64::consts::FRAC_1_SQRT_2;
    const SIN: f64 = f64::from_bits(COS.to_bits() - 1);
    const A: f64 = 0.1 * COS;
    const B: f64 = 0.1 * SIN;

    #[test]
    fn the_diagonal_offsets_differ_by_one_ulp_as_in_glibc() {
        assert_eq!(FRAC_PI_4.cos(), COS);
        assert_eq!(FRAC_PI_4.sin(), SIN);
        assert_eq!(
            format!("{COS} {SIN}"),
            "0.7071067811865476 0.7071067811865475"
        );
        assert_eq!(diagonal_offsets(), (A, B));
        assert_ne!(A, B);
    }

    #[test]
    fn a_falling_diagonal_spans_its_cell_column_top_left_to_bottom_right() {
        // '\' at col 6 (cell column 2) of row 8: A = (4, 10), B = (6, 8).
        let walls = row_walls(8, 0.0, "      \\");
        assert_eq!(walls.len(), 1);
        assert_eq!(
            corners(&walls[0]),
            vec![
                (4.0 - A, 10.0 - B),
                (4.0 + A, 10.0 + B),
                (6.0 + A, 8.0 + B),
                (6.0 - A, 8.0 - B),
            ]
        );
        assert_eq!(walls[0].height, 0.0);
    }

    #[test]
    fn a_rising_diagonal_matches_the_verified_viewer_dump() {
        // rmi-2324/C1 row 10 col 33: A = (22, 10), B = (24, 12); §1.6 prints its corners as
        // (21.9293, 10.0707), (22.0707, 9.92929), (24.0707, 11.9293), (23.9293, 12.0707).
        let pattern = format!("{}/", " ".repeat(33));
        let walls = row_walls(10, 2.5, &pattern);
        assert_eq!(
            corners(&walls[0]),
            vec![
                (22.0 - A, 10.0 + B),
                (22.0 + A, 10.0 - B),
                (24.0 + A, 12.0 - B),
                (24.0 - A, 12.0 + B),
            ]
        );
        assert_eq!(walls[0].height, 2.5);
        let printed: Vec<String> = walls[0]
            .corners
            .iter()
            .map(|p| format!("{} {}", crate::cfmt::g(p.x), crate::cfmt::g(p.y)))
            .collect();
        assert_eq!(
            printed,
            [
                "21.9293 10.0707",
                "22.0707 9.92929",
                "24.0707 11.9293",
                "23.9293 12.0707"
            ]
        );
    }

    #[test]
    fn a_bar_in_an_odd_row_spans_two_cell_middles() {
        // '|' at col 2 of row 3: x ∈ [1.9, 2.1], y ∈ [3, 5], with the row's height.
        let walls = row_walls(3, 1.5, "  |");
        assert_eq!(walls.len(), 1);
        assert_eq!(
            corners(&walls[0]),
            vec![(1.9, 3.0), (2.1, 3.0), (2.1, 5.0), (1.9, 5.0)]
        );
        assert_eq!(walls[0].height, 1.5);
    }

    #[test]
    fn runs_in_even_rows_are_floor_lines_and_in_odd_rows_take_the_height() {
        // pc-2425/C1 row 12: a run from col 15 to col 21 → x ∈ [10, 16] at y = 13, height 0;
        // the '|' at col 11 and col 26 keep the default height 4.
        let walls = row_walls(12, 4.0, "           |   --------   |              ");
        assert_eq!(walls.len(), 3);
        assert_eq!(
            corners(&walls[0]),
            vec![(7.9, 12.0), (8.1, 12.0), (8.1, 14.0), (7.9, 14.0)]
        );
        assert_eq!(walls[0].height, 4.0);
        // The run is appended when the space at col 24 ends it, before the '|' at col 26.
        assert_eq!(
            corners(&walls[1]),
            vec![(10.0, 12.9), (16.0, 12.9), (16.0, 13.1), (10.0, 13.1)]
        );
        assert_eq!(walls[1].height, 0.0);
        assert_eq!(walls[2].height, 4.0);
        // Odd row: the run takes the row's height (0.0 in line labs).
        let walls = row_walls(11, 0.0, "--+--+  ");
        assert_eq!(
            corners(&walls[0]),
            vec![(0.0, 11.9), (4.0, 11.9), (4.0, 12.1), (0.0, 12.1)]
        );
        assert_eq!(walls[0].height, 0.0);
        assert_eq!(row_walls(11, 3.0, "--+--+  ")[0].height, 3.0);
        // C's parity: a negative odd row is not `% 2 == 1`, so its runs are lines.
        assert_eq!(row_walls(-1, 4.0, "--+  ")[0].height, 0.0);
    }

    #[test]
    fn bars_and_diagonals_at_run_columns_neither_start_nor_end_a_run() {
        // The '|' at col 3 is a wall, and the run from col 0 goes on to the space at col 6.
        let walls = row_walls(1, 4.0, "--+|-+  ");
        assert_eq!(walls.len(), 2);
        assert_eq!(corners(&walls[0])[0], (8.0 / 3.0 - 0.1, 1.0));
        assert_eq!(
            corners(&walls[1]),
            vec![(0.0, 1.9), (4.0, 1.9), (4.0, 2.1), (0.0, 2.1)]
        );
        // A '/' at col 0 starts nothing.
        assert_eq!(row_walls(1, 4.0, "/  ").len(), 1);
        assert!(row_walls(0, 4.0, "\0\\").is_empty());
    }
}
