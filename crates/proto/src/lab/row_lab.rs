//! A grid maze written as a Lab file in the Row-pattern shorthand (`protocol.md` §3.1.2,
//! `physics.md` §1.5), the format of the PathFinder labs: the writer of what module `row` reads.
//!
//! A [`RowLab`] is `cols × rows` cells of side 2, cell `(row, col)` with row 0 at the bottom and
//! column 0 at the left, each inner side closed or open; the outer border is the lab's implicit
//! border. [`RowLab::to_xml`] writes the `<Lab>` element, the beacons and targets exactly as
//! [`Lab::to_xml`] does, then one `<Row>` per line of the maze, `Pos` from `2·rows − 2` down to 0,
//! each pattern `3·cols − 1` characters:
//!
//! * even `Pos = 2r`: `|` at index `3k + 2` for a wall between columns `k` and `k + 1` of row
//!   `r`, spaces elsewhere;
//! * odd `Pos = 2r + 1`: `--` at indices `3k, 3k + 1` for a wall on top of cell `(r, k)`, two
//!   spaces for an open top, and `+` at every `3k + 2`.
//!
//! The reader ends a horizontal run at a space, or at a `-` in column 39 (the 14-column quirk),
//! and loses a run still open at the end of the pattern. In a 14-column maze the last top wall
//! is at column 39, so its run always ends; in other widths a pattern whose last top is closed
//! gets `+ ` appended (a space at the next run column ends the run), so every width reads back.
//!
//! [`RowLab::from_lab`] reads any parsed lab back into cells: a side is closed when its midpoint
//! (the midpoint of the two cell centres) lies in the bounding box of one of the lab's walls.
use std::fmt::Write as _;

use super::{Beacon, Lab, Target};

/// The run column at which the reader always closes a horizontal run (module `row`).
const LAST_RUN_COLUMN: usize = 39;

/// A grid maze with its beacons and targets, written in the Row-pattern format (module
/// documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct RowLab {
    /// The lab's `Name`.
    pub name: String,
    /// Beacons, written in this order.
    pub beacons: Vec<Beacon>,
    /// Targets, written in this order.
    pub targets: Vec<Target>,
    cols: usize,
    rows: usize,
    /// `rows × cols`: a wall between `(r, c)` and `(r, c + 1)` (unused in the last column).
    east_closed: Vec<bool>,
    /// `rows × cols`: a wall between `(r, c)` and `(r + 1, c)` (unused in the top row).
    north_closed: Vec<bool>,
}

impl RowLab {
    /// A lab of `cols × rows` cells (at least 1 × 1) with every inner side open and no beacon
    /// or target.
    pub fn new(name: &str, cols: usize, rows: usize) -> RowLab {
        let (cols, rows) = (cols.max(1), rows.max(1));
        RowLab {
            name: name.to_string(),
            beacons: Vec::new(),
            targets: Vec::new(),
            cols,
            rows,
            east_closed: vec![false; cols * rows],
            north_closed: vec![false; cols * rows],
        }
    }

    /// Columns of cells.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Rows of cells.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Whether a wall separates `(row, col)` from `(row, col + 1)`; the east border counts as a
    /// wall, and a cell outside the lab has walls all round.
    pub fn east_wall(&self, row: usize, col: usize) -> bool {
        self.index(row, col)
            .is_none_or(|i| col + 1 == self.cols || self.east_closed[i])
    }

    /// Whether a wall separates `(row, col)` from `(row + 1, col)`; the north border counts as a
    /// wall, and a cell outside the lab has walls all round.
    pub fn north_wall(&self, row: usize, col: usize) -> bool {
        self.index(row, col)
            .is_none_or(|i| row + 1 == self.rows || self.north_closed[i])
    }

    /// Closes or opens the side between `(row, col)` and `(row, col + 1)`; ignored for the
    /// border or a cell outside the lab.
    pub fn set_east_wall(&mut self, row: usize, col: usize, closed: bool) {
        if let Some(i) = self.index(row, col).filter(|_| col + 1 < self.cols) {
            self.east_closed[i] = closed;
        }
    }

    /// Closes or opens the side between `(row, col)` and `(row + 1, col)`; ignored for the
    /// border or a cell outside the lab.
    pub fn set_north_wall(&mut self, row: usize, col: usize, closed: bool) {
        if let Some(i) = self.index(row, col).filter(|_| row + 1 < self.rows) {
            self.north_closed[i] = closed;
        }
    }

    /// The Lab file text (module documentation).
    pub fn to_xml(&self) -> String {
        // The header, beacons and targets of the Lab writer; the walls are the Rows.
        let frame = Lab {
            name: self.name.clone(),
            width: 2.0 * self.cols as f64,
            height: 2.0 * self.rows as f64,
            beacons: self.beacons.clone(),
            targets: self.targets.clone(),
            walls: Vec::new(),
        }
        .to_xml();
        let mut out = frame.strip_suffix("</Lab>\n").unwrap_or(&frame).to_string();
        for pos in (0..2 * self.rows - 1).rev() {
            // Writing to a String cannot fail.
            let _ = writeln!(
                out,
                "\t<Row Pos=\"{pos}\" Pattern=\"{}\"/>",
                self.pattern(pos)
            );
        }
        out.push_str("</Lab>\n");
        out
    }

    /// The cells of a parsed lab (module documentation): `round(width / 2) × round(height / 2)`
    /// cells (at least 1 × 1), with its name, beacons and targets.
    pub fn from_lab(lab: &Lab) -> RowLab {
        let cells = |size: f64| (size / 2.0).round().max(1.0) as usize;
        let mut out = RowLab::new(&lab.name, cells(lab.width), cells(lab.height));
        out.beacons.clone_from(&lab.beacons);
        out.targets.clone_from(&lab.targets);
        let blocked = |x: f64, y: f64| {
            lab.walls.iter().any(|wall| {
                let xs = wall.corners.iter().map(|p| p.x);
                let ys = wall.corners.iter().map(|p| p.y);
                let (x0, x1) = (
                    xs.clone().fold(f64::MAX, f64::min),
                    xs.fold(f64::MIN, f64::max),
                );
                let (y0, y1) = (
                    ys.clone().fold(f64::MAX, f64::min),
                    ys.fold(f64::MIN, f64::max),
                );
                (x0..=x1).contains(&x) && (y0..=y1).contains(&y)
            })
        };
        for row in 0..out.rows {
            for col in 0..out.cols {
                let (x, y) = ((2 * col + 1) as f64, (2 * row + 1) as f64);
                out.set_east_wall(row, col, blocked(x + 1.0, y));
                out.set_north_wall(row, col, blocked(x, y + 1.0));
            }
        }
        out
    }

    /// One `Pattern` (module documentation).
    fn pattern(&self, pos: usize) -> String {
        let row = pos / 2;
        let mut pattern = String::with_capacity(3 * self.cols + 1);
        for col in 0..self.cols {
            let last = col + 1 == self.cols;
            if pos % 2 == 0 {
                pattern.push_str("  ");
                if !last {
                    pattern.push(if self.east_wall(row, col) { '|' } else { ' ' });
                }
            } else {
                let closed = self.north_wall(row, col);
                pattern.push_str(if closed { "--" } else { "  " });
                if !last {
                    pattern.push('+');
                } else if closed && 3 * col != LAST_RUN_COLUMN {
                    pattern.push_str("+ ");
                }
            }
        }
        pattern
    }

    fn index(&self, row: usize, col: usize) -> Option<usize> {
        (row < self.rows && col < self.cols).then(|| row * self.cols + col)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Point;

    /// A lab whose sides are closed by a fixed pseudo-random rule, with a beacon and a target.
    fn sample(cols: usize, rows: usize) -> RowLab {
        let mut lab = RowLab::new("a <b> & \"c\"", cols, rows);
        for row in 0..rows {
            for col in 0..cols {
                lab.set_east_wall(row, col, (row * 7 + col * 3) % 5 < 2);
                lab.set_north_wall(row, col, (row * 5 + col * 11) % 7 < 3);
            }
        }
        lab.beacons = vec![Beacon {
            position: Point { x: 3.0, y: 1.0 },
            height: 2.5,
        }];
        lab.targets = vec![Target {
            position: Point { x: 1.0, y: 3.0 },
            radius: 1.5,
        }];
        lab
    }

    #[test]
    fn written_then_parsed_gives_the_same_walls_beacons_and_targets() {
        for (cols, rows) in [(14, 7), (1, 1), (2, 3), (5, 4), (13, 2), (15, 3), (20, 9)] {
            let lab = sample(cols, rows);
            let parsed = Lab::parse(&lab.to_xml(), "written").expect("a valid lab");
            assert_eq!(parsed.name, lab.name);
            assert_eq!(
                (parsed.width, parsed.height),
                (2.0 * cols as f64, 2.0 * rows as f64)
            );
            assert_eq!(RowLab::from_lab(&parsed), lab, "{cols} × {rows}");
        }
    }

    #[test]
    fn the_walls_are_the_rectangles_of_the_row_rules() {
        // 2 × 2: a wall between the bottom cells, and a wall on top of the bottom-left cell.
        let mut lab = RowLab::new("m", 2, 2);
        lab.set_east_wall(0, 0, true);
        lab.set_north_wall(0, 0, true);
        let xml = lab.to_xml();
        assert_eq!(
            xml,
            "<Lab Name=\"m\" Height=\"4\" Width=\"4\">\n\
             \t<Row Pos=\"2\" Pattern=\"     \"/>\n\
             \t<Row Pos=\"1\" Pattern=\"--+  \"/>\n\
             \t<Row Pos=\"0\" Pattern=\"  |  \"/>\n\
             </Lab>\n"
        );
        let parsed = Lab::parse(&xml, "m").expect("valid");
        let corners: Vec<Vec<(f64, f64)>> = parsed
            .walls
            .iter()
            .map(|w| w.corners.iter().map(|p| (p.x, p.y)).collect())
            .collect();
        let close = |a: &[(f64, f64)], b: &[(f64, f64)]| {
            a.len() == b.len()
                && a.iter()
                    .zip(b)
                    .all(|(p, q)| (p.0 - q.0).abs() < 1e-9 && (p.1 - q.1).abs() < 1e-9)
        };
        assert_eq!(corners.len(), 2);
        // The top of (0, 0): x ∈ [0, 2], y ∈ [1.9, 2.1]; the side: x ∈ [1.9, 2.1], y ∈ [0, 2].
        assert!(close(
            &corners[0],
            &[(0.0, 1.9), (2.0, 1.9), (2.0, 2.1), (0.0, 2.1)]
        ));
        assert!(close(
            &corners[1],
            &[(1.9, 0.0), (2.1, 0.0), (2.1, 2.0), (1.9, 2.0)]
        ));
    }

    #[test]
    fn fourteen_columns_keep_the_official_41_characters() {
        let lab = sample(14, 7);
        let xml = lab.to_xml();
        for pos in 0..13 {
            let pattern = lab.pattern(pos);
            assert_eq!(pattern.chars().count(), 41, "Pos {pos}: {pattern:?}");
            assert!(xml.contains(&format!("<Row Pos=\"{pos}\" Pattern=\"{pattern}\"/>")));
        }
        // Other widths close a last run that stays open.
        let narrow = sample(5, 4);
        assert!(narrow.north_wall(0, 4));
        assert_eq!(narrow.pattern(1).chars().count(), 16);
        assert!(narrow.pattern(1).ends_with("--+ "));
    }

    #[test]
    fn borders_are_walls_and_outside_cells_are_closed() {
        let mut lab = RowLab::new("m", 3, 2);
        lab.set_east_wall(0, 2, false);
        lab.set_north_wall(1, 0, false);
        assert!(lab.east_wall(0, 2) && lab.north_wall(1, 0));
        assert!(!lab.east_wall(0, 0) && !lab.north_wall(0, 0));
        assert!(lab.east_wall(5, 0) && lab.north_wall(0, 9));
    }
}
