//! What the agent knows about the maze: directions, cells relative to the start, walls, and the
//! 13 × 27 node grid that holds them (the design's "discrete world").
//!
//! # Frame
//!
//! * A [`Cell`] is relative to the start cell, which is `(0, 0)`. Row +1 is North (+y), column +1
//!   is East (+x). Cells are 2 × 2 lab units, so a cell's centre is at `(2·col, 2·row)` lab units
//!   from the start cell's centre (`protocol.md` §4.5, the `.path` frame).
//! * A Pathfinder maze is at most 14 columns × 7 rows (`physics.md` §1.3: every PathFinder lab is
//!   28 × 14) and the start can be any of its cells, so relative to the start the maze lies within
//!   rows −6..=6 and columns −13..=13: the 13 × 27 nodes of a [`GridMap`].
//! * The same frame, doubled, is the 27 × 55 text of `mapping.out` (`protocol.md` §4.3): cell
//!   `(row, col)` is character line `2·row + 13` from the bottom, column `2·col + 27` from the left
//!   (0-based), i.e. the start is on line 14 from the top, column 28 (1-based). See [`text`].
//!
//! # Invariants
//!
//! * A wall is shared by the two cells it separates: there is one record per wall, so the two
//!   sides can never disagree.
//! * [`GridMap::observe`] is the only public writer of walls, and it never silently replaces a
//!   known wall (see [`grid`]). Noisy readings reach it through one tally, [`GridMap::read`]
//!   (see [`reading`]).
use ciberpath_proto::LabCell;

pub mod extent;
pub mod grid;
pub mod reading;
pub mod text;
pub mod update;
pub mod wall;

pub use extent::Extent;
pub use grid::{
    GridMap, GRID_COLS, GRID_ROWS, MAX_COL_OFFSET, MAX_ROW_OFFSET, MAZE_COLS, MAZE_ROWS,
};
pub use reading::{WallReading, READINGS_TO_DECIDE};
pub use text::{to_path_text, tour};
pub use update::{Bump, MapUpdate, Sighting, BUMP_READINGS};
pub use wall::{Evidence, Observation, Resolution, Wall};

/// A compass direction of the maze: North = +y (90°), East = +x (0°), South = −y, West = −x.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Dir {
    /// +y, heading 90°.
    North,
    /// +x, heading 0°.
    East,
    /// −y, heading −90°.
    South,
    /// −x, heading 180°.
    West,
}

impl Dir {
    /// The four directions in the design's preference order: North, East, South, West.
    pub const ALL: [Dir; 4] = [Dir::North, Dir::East, Dir::South, Dir::West];

    /// The opposite direction.
    pub fn opposite(self) -> Dir {
        match self {
            Dir::North => Dir::South,
            Dir::East => Dir::West,
            Dir::South => Dir::North,
            Dir::West => Dir::East,
        }
    }

    /// The direction 90° to the left (counter-clockwise).
    pub fn left(self) -> Dir {
        match self {
            Dir::North => Dir::West,
            Dir::East => Dir::North,
            Dir::South => Dir::East,
            Dir::West => Dir::South,
        }
    }

    /// The direction 90° to the right (clockwise).
    pub fn right(self) -> Dir {
        self.left().opposite()
    }

    /// `(d_row, d_col)` of one step in this direction.
    pub fn delta(self) -> (i32, i32) {
        match self {
            Dir::North => (1, 0),
            Dir::East => (0, 1),
            Dir::South => (-1, 0),
            Dir::West => (0, -1),
        }
    }

    /// The heading of this direction in degrees, counter-clockwise from +x, in (−180, 180]:
    /// East 0, North 90, West 180, South −90 (the simulator's compass convention).
    pub fn heading_deg(self) -> f64 {
        match self {
            Dir::North => 90.0,
            Dir::East => 0.0,
            Dir::South => -90.0,
            Dir::West => 180.0,
        }
    }

    /// The direction nearest to a heading in degrees (any value; boundaries at ±45° go
    /// counter-clockwise, e.g. 45° is North). A non-finite heading gives East.
    pub fn from_heading_deg(heading_deg: f64) -> Dir {
        if !heading_deg.is_finite() {
            return Dir::East;
        }
        // Quarter turns from East, rounded half up: 45° → 1 (North).
        let quarter = (heading_deg / 90.0 + 0.5).floor();
        match quarter.rem_euclid(4.0) as u8 {
            1 => Dir::North,
            2 => Dir::West,
            3 => Dir::South,
            _ => Dir::East,
        }
    }

    /// Position of this direction in [`Dir::ALL`] (N 0, E 1, S 2, W 3).
    pub fn index(self) -> usize {
        match self {
            Dir::North => 0,
            Dir::East => 1,
            Dir::South => 2,
            Dir::West => 3,
        }
    }
}

/// A cell relative to the start cell `(0, 0)`; row +1 is North, column +1 is East.
///
/// `Ord` is row, then column: the order used wherever a tie between cells must be broken.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Cell {
    /// Rows North of the start (negative: South).
    pub row: i32,
    /// Columns East of the start (negative: West).
    pub col: i32,
}

impl Cell {
    /// The start cell, `(0, 0)`.
    pub const START: Cell = Cell { row: 0, col: 0 };

    /// A cell from its row and column.
    pub const fn new(row: i32, col: i32) -> Cell {
        Cell { row, col }
    }

    /// The lab cell `cell` as seen from the start's lab cell `start`.
    pub fn relative(cell: LabCell, start: LabCell) -> Cell {
        Cell::new(cell.row() - start.row(), cell.col() - start.col())
    }

    /// The neighbour one step in `dir`.
    pub fn step(self, dir: Dir) -> Cell {
        let (d_row, d_col) = dir.delta();
        Cell::new(self.row + d_row, self.col + d_col)
    }

    /// The Manhattan distance in cell steps.
    pub fn manhattan(self, other: Cell) -> u32 {
        self.row.abs_diff(other.row) + self.col.abs_diff(other.col)
    }

    /// The direction from `self` to `other` when they are 4-neighbours, else `None`.
    pub fn dir_to(self, other: Cell) -> Option<Dir> {
        Dir::ALL.into_iter().find(|&dir| self.step(dir) == other)
    }

    /// The centre `(x, y)` in lab units relative to the start cell's centre: `(2·col, 2·row)`.
    pub fn centre(self) -> (f64, f64) {
        (2.0 * f64::from(self.col), 2.0 * f64::from(self.row))
    }

    /// The cell containing a point given in lab units relative to the start cell's centre
    /// (cell boundaries at odd coordinates; a point on a boundary belongs to the cell above /
    /// to the right). `None` for a non-finite point or one far outside any maze.
    pub fn containing(x: f64, y: f64) -> Option<Cell> {
        let index = |v: f64| {
            let k = ((v + 1.0) / 2.0).floor();
            (k.is_finite() && k.abs() <= 1.0e6).then_some(k as i32)
        };
        Some(Cell::new(index(y)?, index(x)?))
    }
}

/// Maps for the tests of the stages that read a map (mission, decision).
#[cfg(test)]
pub(crate) mod test_maps {
    use super::{Cell, Dir, GridMap, Wall};

    /// A fully known straight corridor along row 0 over `cols`, all other walls Closed.
    pub(crate) fn corridor(cols: std::ops::RangeInclusive<i32>) -> GridMap {
        let mut map = GridMap::new();
        for col in cols.clone() {
            let cell = Cell::new(0, col);
            map.mark_visited(cell);
            map.observe(cell, Dir::North, Wall::Closed);
            map.observe(cell, Dir::South, Wall::Closed);
            let east = if col < *cols.end() {
                Wall::Open
            } else {
                Wall::Closed
            };
            map.observe(cell, Dir::East, east);
            if col == *cols.start() {
                map.observe(cell, Dir::West, Wall::Closed);
            }
        }
        map
    }

    /// Two rows of three cells, (0, 0)..=(1, 2), all entered and every side known: Open through
    /// the passages `open` (either side named), Closed elsewhere.
    pub(crate) fn two_rows(open: &[(Cell, Dir)]) -> GridMap {
        let mut map = GridMap::new();
        for row in 0..=1 {
            for col in 0..=2 {
                let cell = Cell::new(row, col);
                map.mark_visited(cell);
                for dir in Dir::ALL {
                    let passage = open.contains(&(cell, dir))
                        || open.contains(&(cell.step(dir), dir.opposite()));
                    map.observe(cell, dir, if passage { Wall::Open } else { Wall::Closed });
                }
            }
        }
        map
    }

    /// Every Closed side of `cells` read Closed `readings` times more.
    pub(crate) fn read_closed_again(
        map: &mut GridMap,
        cells: impl IntoIterator<Item = Cell>,
        readings: u32,
    ) {
        for cell in cells {
            for dir in Dir::ALL {
                if map.wall(cell, dir) == Wall::Closed {
                    let reading = super::WallReading {
                        cell,
                        dir,
                        wall: Wall::Closed,
                    };
                    map.read(reading, readings);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_is_north_east_south_west_and_opposites_pair_up() {
        assert_eq!(Dir::ALL, [Dir::North, Dir::East, Dir::South, Dir::West]);
        for dir in Dir::ALL {
            assert_eq!(dir.opposite().opposite(), dir);
            assert_ne!(dir.opposite(), dir);
            let (a, b) = dir.delta();
            let (c, d) = dir.opposite().delta();
            assert_eq!((a + c, b + d), (0, 0));
            assert_eq!(dir.left().right(), dir);
            assert_eq!(Dir::ALL[dir.index()], dir);
        }
    }

    #[test]
    fn headings_follow_the_compass_convention() {
        assert_eq!(Dir::East.heading_deg(), 0.0);
        assert_eq!(Dir::North.heading_deg(), 90.0);
        assert_eq!(Dir::West.heading_deg(), 180.0);
        assert_eq!(Dir::South.heading_deg(), -90.0);
        for dir in Dir::ALL {
            assert_eq!(Dir::from_heading_deg(dir.heading_deg()), dir);
            assert_eq!(Dir::from_heading_deg(dir.heading_deg() + 360.0), dir);
            assert_eq!(Dir::from_heading_deg(dir.heading_deg() + 44.0), dir);
            assert_eq!(Dir::from_heading_deg(dir.heading_deg() - 44.0), dir);
        }
        assert_eq!(Dir::from_heading_deg(-180.0), Dir::West);
        assert_eq!(Dir::from_heading_deg(45.0), Dir::North);
        assert_eq!(Dir::from_heading_deg(f64::NAN), Dir::East);
        // The left of the heading is +90°.
        assert_eq!(Dir::East.left(), Dir::North);
    }

    #[test]
    fn north_is_plus_row_and_east_is_plus_col() {
        assert_eq!(Cell::START.step(Dir::North), Cell::new(1, 0));
        assert_eq!(Cell::START.step(Dir::East), Cell::new(0, 1));
        assert_eq!(Cell::new(2, -3).centre(), (-6.0, 4.0));
        assert_eq!(Cell::new(1, 1).dir_to(Cell::new(1, 2)), Some(Dir::East));
        assert_eq!(Cell::new(1, 1).dir_to(Cell::new(2, 2)), None);
        assert_eq!(Cell::new(1, 1).manhattan(Cell::new(-2, 3)), 5);
    }

    #[test]
    fn containing_inverts_centre() {
        for row in -6..=6 {
            for col in -13..=13 {
                let cell = Cell::new(row, col);
                let (x, y) = cell.centre();
                assert_eq!(Cell::containing(x, y), Some(cell));
                assert_eq!(Cell::containing(x + 0.99, y - 0.99), Some(cell));
            }
        }
        assert_eq!(Cell::containing(1.0, -1.0), Some(Cell::new(0, 1)));
        assert_eq!(Cell::containing(f64::INFINITY, 0.0), None);
    }
}
