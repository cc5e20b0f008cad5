//! The files an agent hands in (`protocol.md` §4.5): the 27 × 55 `.map` text in the frame of the
//! simulator's `mapping.out` (§4.3), and the `.path` list of cell centres (§4.5, scored by
//! `planning_score.awk`, §4.7).
//!
//! # `.map` ([`GridMap::to_map_text`])
//!
//! Character grid `L[ly][lx]`, `ly = 0` the bottom line (written last), `lx = 0` the left column.
//! Cell `(row, col)` is at `L[2·row + 13][2·col + 27]`, so the start is line 14 from the top,
//! column 28 (1-based), whatever the start's place in the maze.
//!
//! * Every known-free cell (see [`super::grid`]) is `X`.
//! * Every wall with a known-free cell on at least one side: `X` when Open, `|` (between columns)
//!   or `-` (between rows) when Closed, a space when Unknown. This is the simulator's rule (walls
//!   with no reachable cell beside them are cleared), so a fully explored map equals
//!   `mapping.out` character for character.
//! * Corners (even, even) are always spaces; so is everything unknown.
//! * `I` at the start cell (the C2 convention).
//! * Nothing else: the return path goes to the `.path` file only. `mapping_score.awk` (§4.6)
//!   compares every non-space character with `mapping.out`, so any other mark (a `*` for the
//!   route home, say) would cost 5 points instead of earning 10.
//!
//! # `.path` ([`to_path_text`])
//!
//! One line `x y` per cell centre in lab units relative to the start (`2·col`, `2·row`), y up,
//! each line ending in `\n`, no blank line. Graders accept a path only if its first and last
//! lines are `0 0` and consecutive lines differ by exactly 2 in one coordinate (no repeated
//! point, no diagonal): pass a start → … → start tour such as [`tour`] builds. The writer
//! writes what it is given and does not repair a path.
use std::fmt::Write as _;

use super::{Cell, Dir, GridMap, Wall, MAX_COL_OFFSET, MAX_ROW_OFFSET};

/// Lines of the `.map` text: `4·(14/2) − 1`.
pub const MAP_LINES: usize = (4 * MAX_ROW_OFFSET + 3) as usize;
/// Characters per `.map` line: `4·(28/2) − 1`.
pub const MAP_COLUMNS: usize = (4 * MAX_COL_OFFSET + 3) as usize;

/// `(ly, lx)` of a character-grid position given in half-cells from the start, if inside.
fn position(twice_row: i32, twice_col: i32) -> Option<(usize, usize)> {
    let ly = usize::try_from(twice_row + 2 * MAX_ROW_OFFSET + 1).ok()?;
    let lx = usize::try_from(twice_col + 2 * MAX_COL_OFFSET + 1).ok()?;
    (ly < MAP_LINES && lx < MAP_COLUMNS).then_some((ly, lx))
}

/// The position of a cell.
fn cell_position(cell: Cell) -> Option<(usize, usize)> {
    position(2 * cell.row, 2 * cell.col)
}

/// The position of the wall on side `dir` of `cell`.
fn wall_position(cell: Cell, dir: Dir) -> Option<(usize, usize)> {
    let (d_row, d_col) = dir.delta();
    position(2 * cell.row + d_row, 2 * cell.col + d_col)
}

impl GridMap {
    /// The `.map` text: 27 lines of 55 characters, each ending in `\n`. See the module
    /// documentation.
    pub fn to_map_text(&self) -> String {
        let mut grid = vec![[' '; MAP_COLUMNS]; MAP_LINES];
        let mut put = |at: Option<(usize, usize)>, c: char| {
            if let Some((ly, lx)) = at {
                grid[ly][lx] = c;
            }
        };
        for cell in self.cells().filter(|&cell| self.is_known_free(cell)) {
            put(cell_position(cell), 'X');
            for dir in Dir::ALL {
                let c = match self.wall(cell, dir) {
                    Wall::Open => 'X',
                    Wall::Closed if matches!(dir, Dir::East | Dir::West) => '|',
                    Wall::Closed => '-',
                    Wall::Unknown => ' ',
                };
                put(wall_position(cell, dir), c);
            }
        }
        put(cell_position(Cell::START), 'I');
        let mut text = String::with_capacity(MAP_LINES * (MAP_COLUMNS + 1));
        for line in grid.iter().rev() {
            text.extend(line.iter());
            text.push('\n');
        }
        text
    }
}

/// The `.path` text: one `x y` line per cell centre, relative to the start, in lab units. See the
/// module documentation.
pub fn to_path_text(path: &[Cell]) -> String {
    let mut text = String::new();
    for &cell in path {
        // Writing to a String cannot fail.
        let _ = writeln!(text, "{} {}", 2 * cell.col, 2 * cell.row);
    }
    text
}

/// The start → token → start tour of a return path given token → start: the path reversed, then
/// the path again without repeating the token. `[]` for an empty path.
pub fn tour(return_path: &[Cell]) -> Vec<Cell> {
    let mut out: Vec<Cell> = return_path.iter().rev().copied().collect();
    out.extend(return_path.iter().skip(1));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lines(text: &str) -> Vec<Vec<char>> {
        text.lines().map(|line| line.chars().collect()).collect()
    }

    #[test]
    fn an_empty_map_has_only_the_start_in_a_27_by_55_frame() {
        let text = GridMap::new().to_map_text();
        assert!(text.ends_with('\n'));
        let l = lines(&text);
        assert_eq!(l.len(), 27);
        assert!(l.iter().all(|line| line.len() == 55));
        // Line 14 from the top, column 28, 1-based.
        assert_eq!(l[13][27], 'I');
        assert_eq!(text.chars().filter(|c| !c.is_whitespace()).count(), 1);
    }

    #[test]
    fn walls_and_passages_sit_between_cells() {
        let mut map = GridMap::new();
        map.observe(Cell::START, Dir::North, Wall::Open);
        map.observe(Cell::START, Dir::East, Wall::Closed);
        map.observe(Cell::START, Dir::South, Wall::Closed);
        map.observe(Cell::new(1, 0), Dir::North, Wall::Closed);
        let l = lines(&map.to_map_text());
        // Lines from the top: the start is on index 13, North is up (index 12 and 11).
        assert_eq!(l[12][27], 'X', "open passage");
        assert_eq!(l[11][27], 'X', "the cell beyond is known free");
        assert_eq!(l[10][27], '-');
        assert_eq!(l[13][28], '|');
        assert_eq!(l[14][27], '-');
        assert_eq!(l[13][26], ' ', "unknown");
        assert_eq!(l[12][28], ' ', "corner");
    }

    #[test]
    fn path_text_is_x_y_in_lab_units_relative_to_the_start() {
        let return_path = [Cell::new(1, -1), Cell::new(1, 0), Cell::START];
        let tour = tour(&return_path);
        assert_eq!(
            tour,
            vec![
                Cell::START,
                Cell::new(1, 0),
                Cell::new(1, -1),
                Cell::new(1, 0),
                Cell::START
            ]
        );
        assert_eq!(to_path_text(&tour), "0 0\n0 2\n-2 2\n0 2\n0 0\n");
        assert_eq!(to_path_text(&[]), "");
        assert_eq!(super::tour(&[]), Vec::<Cell>::new());
    }
}
