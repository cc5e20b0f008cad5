//! The cells of a lab: the 2 × 2 squares of the grid maze (`physics.md` §1.5, `protocol.md`
//! §3.1.2), column `col` covering `x ∈ [2·col, 2·col + 2)` and row `row` covering
//! `y ∈ [2·row, 2·row + 2)`, row 0 at the bottom.
//!
//! A lab point has two cells, and both are needed:
//!
//! * [`Lab::cell_of`] — the square that contains the point (`floor(x / 2)`, `floor(y / 2)`):
//!   what the agent, the mission judge and the renderings mean by "the cell of a point".
//! * [`Lab::cell_of_truncating`] — the original simulator's `getRobotCell`
//!   (`cbrobot.cpp`, `(int)(x / 2)`, `(int)(y / 2)`): C truncation towards zero, which differs
//!   from the floor for negative coordinates. The simulator's scoring and challenge outputs use
//!   it to stay bit-exact with the original.
use super::{Lab, Point};

/// The side of a cell in lab units.
pub const CELL_SIZE: f64 = 2.0;

/// A cell of a lab, in absolute coordinates: row 0 at the bottom, column 0 at the left.
///
/// `Ord` is row, then column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct LabCell {
    row: i32,
    col: i32,
}

impl LabCell {
    /// The cell in row `row` (counted upwards) and column `col` (counted rightwards).
    pub const fn new(row: i32, col: i32) -> LabCell {
        LabCell { row, col }
    }

    /// The row, counted upwards from the bottom of the lab.
    pub const fn row(self) -> i32 {
        self.row
    }

    /// The column, counted rightwards from the left of the lab.
    pub const fn col(self) -> i32 {
        self.col
    }

    /// The centre of the cell, `(2·col + 1, 2·row + 1)`.
    pub fn centre(self) -> Point {
        Point {
            x: CELL_SIZE * f64::from(self.col) + 1.0,
            y: CELL_SIZE * f64::from(self.row) + 1.0,
        }
    }
}

impl Lab {
    /// The cell containing `p`: `(floor(y / 2), floor(x / 2))`. A point on a cell boundary
    /// belongs to the cell above / to the right.
    pub fn cell_of(p: Point) -> LabCell {
        LabCell::new(
            (p.y / CELL_SIZE).floor() as i32,
            (p.x / CELL_SIZE).floor() as i32,
        )
    }

    /// The original simulator's cell of `p`, `((int)(x / 2), (int)(y / 2))` (`cbrobot.cpp`
    /// `getRobotCell`): truncation towards zero, so points with −2 < x < 0 fall in column 0. Only
    /// the simulator's bit-exact scoring and challenge outputs want this; everything else asks
    /// [`Lab::cell_of`].
    pub fn cell_of_truncating(p: Point) -> LabCell {
        LabCell::new((p.y / CELL_SIZE) as i32, (p.x / CELL_SIZE) as i32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> Point {
        Point { x, y }
    }

    #[test]
    fn the_cell_of_a_point_is_the_square_that_contains_it() {
        assert_eq!(Lab::cell_of(p(3.0, 11.0)), LabCell::new(5, 1));
        assert_eq!(Lab::cell_of(p(3.99, 1.99)), LabCell::new(0, 1));
        // Boundaries belong to the cell above / to the right.
        assert_eq!(Lab::cell_of(p(2.0, 4.0)), LabCell::new(2, 1));
        assert_eq!(Lab::cell_of(p(-1.5, 0.5)), LabCell::new(0, -1));
        assert_eq!(Lab::cell_of(p(0.5, -0.1)), LabCell::new(-1, 0));
    }

    #[test]
    fn the_originals_cell_truncates_towards_zero() {
        assert_eq!(Lab::cell_of_truncating(p(3.0, 11.0)), LabCell::new(5, 1));
        assert_eq!(Lab::cell_of_truncating(p(3.99, 1.99)), LabCell::new(0, 1));
        assert_eq!(Lab::cell_of_truncating(p(-1.5, 0.5)), LabCell::new(0, 0));
        assert_eq!(Lab::cell_of_truncating(p(0.5, -1.9)), LabCell::new(0, 0));
        assert_eq!(Lab::cell_of_truncating(p(-2.5, -2.5)), LabCell::new(-1, -1));
    }

    #[test]
    fn accessors_and_centre_read_back_the_cell() {
        let c = LabCell::new(3, 7);
        assert_eq!((c.row(), c.col()), (3, 7));
        assert_eq!(c.centre(), p(15.0, 7.0));
        assert_eq!(Lab::cell_of(c.centre()), c);
        assert!(LabCell::new(0, 9) < LabCell::new(1, 0));
    }
}
