//! The known-free cells, their extent, and the nodes the maximum maze size rules out.
//!
//! * The *known-free* cells are the start, the visited cells and the token cell, plus every cell
//!   joined to them by observed Open walls: they are certainly cells of the maze.
//! * The *extent* is their bounding box. A maze has at most
//!   [`MAZE_COLS`](super::MAZE_COLS) columns and [`MAZE_ROWS`](super::MAZE_ROWS) rows, so once
//!   the known cells span `k` columns, only columns within `MAZE_COLS − k` of the extent remain
//!   possible (likewise rows). Nodes outside are *impossible*, and the map treats every
//!   unobserved wall towards them as the maze border.
//! * If the evidence is inconsistent (known cells spanning more than the maximum size), the known
//!   cells themselves stay possible: the map never declares a visited cell impossible.
//! * Known cells grow incrementally as passages are observed (`Known::grow`); when evidence
//!   is overturned they are recomputed from the seeds (`Known::clear`, then `grow`).
use super::grid::node_index;
use super::{Cell, Dir, GRID_COLS, GRID_ROWS, MAX_COL_OFFSET, MAX_ROW_OFFSET};

/// The bounding box of the known-free cells (inclusive).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Extent {
    /// Southernmost known row.
    pub min_row: i32,
    /// Northernmost known row.
    pub max_row: i32,
    /// Westernmost known column.
    pub min_col: i32,
    /// Easternmost known column.
    pub max_col: i32,
}

impl Extent {
    /// Rows spanned.
    pub fn rows(&self) -> i32 {
        self.max_row - self.min_row + 1
    }

    /// Columns spanned.
    pub fn cols(&self) -> i32 {
        self.max_col - self.min_col + 1
    }
}

/// The known-free cells, their extent and the possible rows and columns.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct Known {
    known: Vec<bool>,
    extent: Extent,
    possible_rows: (i32, i32),
    possible_cols: (i32, i32),
}

impl Default for Known {
    fn default() -> Self {
        Known {
            known: vec![false; (GRID_ROWS * GRID_COLS) as usize],
            extent: Extent {
                min_row: 0,
                max_row: 0,
                min_col: 0,
                max_col: 0,
            },
            possible_rows: (-MAX_ROW_OFFSET, MAX_ROW_OFFSET),
            possible_cols: (-MAX_COL_OFFSET, MAX_COL_OFFSET),
        }
    }
}

impl Known {
    /// Forgets every known cell (the extent shrinks back to the start).
    pub(super) fn clear(&mut self) {
        *self = Known::default();
    }

    /// Whether `cell` is known free.
    pub(super) fn contains(&self, cell: Cell) -> bool {
        node_index(cell).is_some_and(|i| self.known[i])
    }

    /// Adds `seed` and every cell joined to it through walls for which `open` holds, then updates
    /// the extent and the possible rows and columns.
    pub(super) fn grow(&mut self, seed: Cell, open: impl Fn(Cell, Dir) -> bool) {
        let Some(index) = node_index(seed) else {
            return;
        };
        if self.known[index] {
            return;
        }
        self.known[index] = true;
        let mut stack = vec![seed];
        while let Some(cell) = stack.pop() {
            let extent = &mut self.extent;
            extent.min_row = extent.min_row.min(cell.row);
            extent.max_row = extent.max_row.max(cell.row);
            extent.min_col = extent.min_col.min(cell.col);
            extent.max_col = extent.max_col.max(cell.col);
            for dir in Dir::ALL {
                let next = cell.step(dir);
                let Some(j) = node_index(next) else {
                    continue;
                };
                if !self.known[j] && open(cell, dir) {
                    self.known[j] = true;
                    stack.push(next);
                }
            }
        }
        self.update_possible();
    }

    /// Whether `cell` can still be a cell of the maze.
    pub(super) fn is_possible(&self, cell: Cell) -> bool {
        // The possible ranges lie within the grid.
        let (rows, cols) = (self.possible_rows, self.possible_cols);
        cell.row >= rows.0 && cell.row <= rows.1 && cell.col >= cols.0 && cell.col <= cols.1
    }

    /// The bounding box of the known-free cells.
    pub(super) fn extent(&self) -> Extent {
        self.extent
    }

    /// The possible rows, inclusive.
    pub(super) fn possible_rows(&self) -> (i32, i32) {
        self.possible_rows
    }

    /// The possible columns, inclusive.
    pub(super) fn possible_cols(&self) -> (i32, i32) {
        self.possible_cols
    }

    /// The possible rows and columns: within `MAZE − span` of the extent, never excluding a
    /// known cell, within the grid.
    fn update_possible(&mut self) {
        let extent = self.extent;
        self.possible_rows = (
            (extent.max_row - MAX_ROW_OFFSET)
                .min(extent.min_row)
                .max(-MAX_ROW_OFFSET),
            (extent.min_row + MAX_ROW_OFFSET)
                .max(extent.max_row)
                .min(MAX_ROW_OFFSET),
        );
        self.possible_cols = (
            (extent.max_col - MAX_COL_OFFSET)
                .min(extent.min_col)
                .max(-MAX_COL_OFFSET),
            (extent.min_col + MAX_COL_OFFSET)
                .max(extent.max_col)
                .min(MAX_COL_OFFSET),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::super::{GridMap, Wall};
    use super::*;

    /// Opens a straight corridor of `len` cells from the start in `dir`.
    fn corridor(map: &mut GridMap, dir: Dir, len: i32) {
        let mut cell = Cell::START;
        for _ in 1..len {
            map.observe(cell, dir, Wall::Open);
            cell = cell.step(dir);
        }
    }

    #[test]
    fn fourteen_known_columns_make_every_other_column_impossible() {
        let mut map = GridMap::new();
        corridor(&mut map, Dir::East, 10);
        // Known columns 0..=9: possible columns 9 − 13 = −4 ..= 0 + 13.
        assert_eq!(map.extent().cols(), 10);
        assert_eq!(map.possible_cols(), -4..=13);
        assert!(!map.is_possible(Cell::new(0, -5)));
        assert!(map.is_possible(Cell::new(0, -4)));
        assert_eq!(
            map.wall(Cell::new(0, -4), Dir::West),
            Wall::Closed,
            "border"
        );
        assert_eq!(map.wall(Cell::new(2, -4), Dir::East), Wall::Unknown);
        // Reaching 14 columns fixes both borders.
        map.observe(Cell::START, Dir::West, Wall::Open);
        map.observe(Cell::new(0, -1), Dir::West, Wall::Open);
        map.observe(Cell::new(0, -2), Dir::West, Wall::Open);
        map.observe(Cell::new(0, -3), Dir::West, Wall::Open);
        assert_eq!(map.extent().cols(), 14);
        assert_eq!(map.possible_cols(), -4..=9);
        assert_eq!(map.wall(Cell::new(3, 9), Dir::East), Wall::Closed);
        assert_eq!(map.wall(Cell::new(-3, -4), Dir::West), Wall::Closed);
        assert_eq!(
            map.unknown_sides(Cell::new(0, 9)),
            vec![Dir::North, Dir::South]
        );
    }

    #[test]
    fn seven_known_rows_close_the_north_and_south_borders() {
        let mut map = GridMap::new();
        corridor(&mut map, Dir::South, 3);
        assert_eq!(map.possible_rows(), -6..=4);
        corridor(&mut map, Dir::North, 5);
        assert_eq!(map.extent().rows(), 7);
        assert_eq!(map.possible_rows(), -2..=4);
        assert_eq!(map.wall(Cell::new(4, 5), Dir::North), Wall::Closed);
        assert_eq!(map.wall(Cell::new(-2, -7), Dir::South), Wall::Closed);
        assert!(!map.is_possible(Cell::new(5, 0)));
    }

    #[test]
    fn a_closed_wall_does_not_extend_the_known_cells() {
        let mut map = GridMap::new();
        map.observe(Cell::START, Dir::East, Wall::Closed);
        assert!(!map.is_known_free(Cell::new(0, 1)));
        assert_eq!(map.extent().cols(), 1);
        // The token and visited cells are known even when not joined by observed walls.
        map.set_token(Cell::new(0, 5));
        map.mark_visited(Cell::new(0, -8));
        assert_eq!(map.extent().cols(), 14);
        assert_eq!(map.possible_cols(), -8..=5);
    }

    #[test]
    fn inconsistent_evidence_keeps_known_cells_possible() {
        let mut map = GridMap::new();
        map.mark_visited(Cell::new(0, -13));
        map.mark_visited(Cell::new(0, 13));
        assert_eq!(map.extent().cols(), 27);
        assert!(map.is_possible(Cell::new(0, -13)) && map.is_possible(Cell::new(0, 13)));
    }
}
