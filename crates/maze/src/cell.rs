//! Cells and directions of a grid maze, in **absolute** lab cells (`physics.md` §1.6): row 0 at
//! the bottom, column 0 at the left, cell `(row, col)` centred on `(2·col + 1, 2·row + 1)`.

/// A cell of the maze: `row` up from the bottom, `col` right from the left.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Cell {
    /// Row, 0 at the bottom.
    pub row: i32,
    /// Column, 0 at the left.
    pub col: i32,
}

impl Cell {
    /// The cell at `(row, col)`.
    pub const fn new(row: i32, col: i32) -> Cell {
        Cell { row, col }
    }

    /// The neighbour one step in `dir`.
    pub fn step(self, dir: Dir) -> Cell {
        match dir {
            Dir::North => Cell::new(self.row + 1, self.col),
            Dir::East => Cell::new(self.row, self.col + 1),
            Dir::South => Cell::new(self.row - 1, self.col),
            Dir::West => Cell::new(self.row, self.col - 1),
        }
    }

    /// The centre of the cell in lab units.
    pub fn centre(self) -> (f64, f64) {
        (f64::from(2 * self.col + 1), f64::from(2 * self.row + 1))
    }
}

/// One of the four sides of a cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Dir {
    /// Up (+y).
    North,
    /// Right (+x).
    East,
    /// Down (−y).
    South,
    /// Left (−x).
    West,
}

impl Dir {
    /// The four directions in the order the generator draws among them: N, E, S, W.
    pub const ALL: [Dir; 4] = [Dir::North, Dir::East, Dir::South, Dir::West];
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_and_centres() {
        let c = Cell::new(2, 3);
        let around: Vec<Cell> = Dir::ALL.into_iter().map(|d| c.step(d)).collect();
        assert_eq!(
            around,
            vec![
                Cell::new(3, 3),
                Cell::new(2, 4),
                Cell::new(1, 3),
                Cell::new(2, 2)
            ]
        );
        assert_eq!(c.centre(), (7.0, 5.0));
    }
}
