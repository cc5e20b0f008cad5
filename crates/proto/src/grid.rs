//! Grid files: the robots' start poses (`physics.md` §1.8, `protocol.md` §3.2;
//! `cbgridhandler.cpp:42-81`, `cbgrid.cpp:38-56`).
//!
//! * `<Grid>` must be the first element; each `<Position X Y Dir>` inside it (at any depth, as the
//!   original's SAX handler sees them) is one robot slot, in file order. Missing values are 0;
//!   `Dir` is in degrees and not normalised.
//! * Text is ignored: every shipped grid has a stray `\n"` after `<Grid>`.
//! * Other elements are ignored. Numbers are read strictly (a value that does not parse is an
//!   error, where the original reads 0), and a `<Position>` inside a `<Position>` is an error.
//!
//! [`Grid::builtin`] is the original's built-in default grid at a compatibility level.
//!
//! [`Grid::to_xml`] writes `<Grid>\n\t<Position X="%g" Y="%g" Dir="%g"/>\n…</Grid>\n`.
use std::fmt::Write as _;

use crate::cfmt::g;
use crate::xml::{self, Node};
use crate::{Compat, Error};

/// One start pose. The robot with Id k starts at position k−1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridPosition {
    /// Horizontal coordinate of the centre.
    pub x: f64,
    /// Vertical coordinate of the centre.
    pub y: f64,
    /// Heading in degrees, counter-clockwise from +x, not normalised.
    pub dir_deg: f64,
}

/// A parsed grid: the start positions, one robot slot each.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Positions in file order.
    pub positions: Vec<GridPosition>,
}

impl Grid {
    /// Parses a grid file.
    pub fn parse(text: &str, source_name: &str) -> Result<Grid, Error> {
        let doc = xml::parse(text, source_name)?;
        let mut positions = Vec::new();
        // For each open element: is it a <Position>?
        let mut open: Vec<bool> = Vec::new();
        for node in &doc.nodes {
            match node {
                Node::Start(element) => {
                    if open.is_empty() && element.name != "Grid" {
                        return Err(doc.unexpected(element, "a grid file starts with <Grid>"));
                    }
                    let is_position = element.name == "Position";
                    if is_position {
                        if open.iter().any(|&p| p) {
                            return Err(doc.unexpected(element, "<Position> inside <Position>"));
                        }
                        positions.push(GridPosition {
                            x: doc.f64_attr(element, "X")?.unwrap_or(0.0),
                            y: doc.f64_attr(element, "Y")?.unwrap_or(0.0),
                            dir_deg: doc.f64_attr(element, "Dir")?.unwrap_or(0.0),
                        });
                    }
                    open.push(is_position);
                }
                Node::End => {
                    open.pop();
                }
                Node::Text(_) => {}
            }
        }
        Ok(Grid { positions })
    }

    /// Parses the Grid datagram a viewer receives after `<GridReq/>` (the text up to its NUL).
    pub fn from_datagram(bytes: &[u8]) -> Result<Grid, Error> {
        Grid::parse(&xml::datagram_text(bytes), "Grid datagram")
    }

    /// The Grid XML of GridReq replies and logs, without the trailing NUL.
    pub fn to_xml(&self) -> String {
        let mut out = String::from("<Grid>\n");
        for p in &self.positions {
            // Writing to a String cannot fail.
            let _ = writeln!(
                out,
                "\t<Position X=\"{}\" Y=\"{}\" Dir=\"{}\"/>",
                g(p.x),
                g(p.y),
                g(p.dir_deg)
            );
        }
        out.push_str("</Grid>\n");
        out
    }
}

impl Grid {
    /// The grid the original uses when neither the command line nor the parameters name one:
    /// at 2022 five positions (5,7), (9,11), (7,9), (7,5), (9,3), the copy of
    /// `Labs/PathFinder/pathGrid0.xml` (`physics.md` §1.8); at 2026 the single position (9,3)
    /// (`upstream-2026.md` §1.5), so a second robot is refused. All face Dir 0.
    pub fn builtin(compat: Compat) -> Grid {
        let starts: &[(f64, f64)] = match compat {
            Compat::V2022 => &[(5.0, 7.0), (9.0, 11.0), (7.0, 9.0), (7.0, 5.0), (9.0, 3.0)],
            Compat::V2026 => &[(9.0, 3.0)],
        };
        Grid {
            positions: starts
                .iter()
                .map(|&(x, y)| GridPosition { x, y, dir_deg: 0.0 })
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_layout_with_stray_text_and_missing_values() {
        let text = "<Grid>\\n\"\n   <Position X=\"3.0\" Y=\"11.0\"  Dir=\"0.0\"/>\n\
                    <Position Y='2'/>\n</Grid>\n";
        let grid = Grid::parse(text, "g.xml").expect("valid");
        assert_eq!(
            grid.positions,
            vec![
                GridPosition {
                    x: 3.0,
                    y: 11.0,
                    dir_deg: 0.0
                },
                GridPosition {
                    x: 0.0,
                    y: 2.0,
                    dir_deg: 0.0
                },
            ]
        );
        assert_eq!(
            grid.to_xml(),
            "<Grid>\n\t<Position X=\"3\" Y=\"11\" Dir=\"0\"/>\n\t<Position X=\"0\" Y=\"2\" Dir=\"0\"/>\n</Grid>\n"
        );
    }

    #[test]
    fn errors_name_the_place() {
        let err =
            Grid::parse("<Grid>\n<Position X='1' Dir='north'/></Grid>", "g").expect_err("bad");
        assert!(
            matches!(&err, Error::InvalidValue { line: 2, attribute, value, .. }
                if attribute == "Dir" && value == "north"),
            "{err}"
        );
        let err = Grid::parse("<Lab/>", "g").expect_err("bad");
        assert!(matches!(err, Error::UnexpectedElement { .. }));
        let err = Grid::parse("<Grid><Position><Position/></Position></Grid>", "g").expect_err("x");
        assert!(matches!(err, Error::UnexpectedElement { .. }));
    }

    #[test]
    fn the_builtin_grid_has_five_slots_in_2022_and_one_in_2026() {
        let old = Grid::builtin(Compat::V2022);
        assert_eq!(old.positions.len(), 5);
        assert_eq!((old.positions[0].x, old.positions[0].y), (5.0, 7.0));
        // The GridReq answer of the 2026 built-in grid [verified]: one Position.
        assert_eq!(
            Grid::builtin(Compat::V2026).to_xml(),
            "<Grid>\n\t<Position X=\"9\" Y=\"3\" Dir=\"0\"/>\n</Grid>\n"
        );
        assert_eq!(
            Grid::builtin(Compat::V2026).positions[..],
            old.positions[4..]
        );
    }

    #[test]
    fn written_then_parsed_gives_the_same_positions() {
        let at = |x, y, dir_deg| GridPosition { x, y, dir_deg };
        for positions in [
            vec![],
            vec![at(3.0, 11.0, 0.0)],
            vec![
                at(27.0, 13.0, -90.0),
                at(1.0, 1.0, 180.0),
                at(5.0, 7.0, 90.0),
            ],
            vec![at(2.5, 0.125, 45.5), at(-1.0, 1e-3, 360.0)],
        ] {
            let grid = Grid { positions };
            let back = Grid::parse(&grid.to_xml(), "written").expect("valid");
            assert_eq!(back, grid);
        }
    }

    #[test]
    fn empty_grid_has_no_slots() {
        assert!(Grid::parse("<Grid/>", "g")
            .expect("ok")
            .positions
            .is_empty());
    }
}
