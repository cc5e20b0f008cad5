//! Lab files: the maze geometry (`physics.md` §1.3–1.7, `protocol.md` §3.1).
//!
//! A [`Lab`] holds the walls exactly as the original creates them, in creation order, without the
//! implicit zero-thickness border (the simulator adds that itself as wall 0).
//!
//! # Reading (`cblabhandler.cpp`)
//!
//! * `<Lab Name Width Height>` must be the first element; defaults "NO NAMED LAB", 16 × 16.
//! * `<Beacon X Y Height>` (height default 0), `<Target X Y Radius>` (radius default 2), numbered
//!   in file order; missing X or Y are 0.
//! * `<Wall Height>` (default 4) with `<Corner X Y>` children: on `</Wall>` the corners are put in
//!   counter-clockwise order (reversed when their turning angles add up to −2π), or the wall is
//!   **discarded** when it has fewer than 3 corners or the sum is not ±2π within 0.001
//!   (`physics.md` §1.4; module `wall`). A discarded wall is not an error: it is reported as a [`LabWarning`] by
//!   [`Lab::parse_with_warnings`].
//! * `<Row Pos Pattern>`: the grid-maze shorthand, read as the compatibility level asks
//!   ([`Lab::parse_at`]): at [`Compat::V2022`] every rule of `physics.md` §1.5 and
//!   `protocol.md` §3.1.2 (characters not bytes, even rows `|`, odd rows runs of `-` at
//!   `col % 3 == 0`, the column-39 quirk, lost open runs, height 4, a `Height` attribute
//!   ignored; module `row`); at [`Compat::V2026`] the rewritten parser of `upstream-2026.md`
//!   §1.2 (`Height`, default 4; `\` and `/` diagonals; `|` in every row; runs in even rows as
//!   height-0 floor lines; module `row2026`). Both give the same bits for every old lab.
//! * Other elements are ignored (their contents are still read, as the original's SAX handler
//!   sees every element), and so is text.
//!
//! A wall of height ≤ 0 is a floor **line** (`upstream-2026.md` §1.1): the lab keeps it like any
//! wall; which walls are physical is the simulator's decision. [`Lab::is_inside`] is the
//! point-in-wall test of §1.4 (module `inside`).
//!
//! Files are read strictly, where the original (`QString::toDouble`) silently reads 0: a number
//! that does not parse, a `<Row>` without `Pattern`, a `<Corner>` outside a `<Wall>`, and a lab
//! element nested where it cannot belong (a `<Wall>` inside a `<Wall>`, anything known inside a
//! `<Beacon>`, `<Target>`, `<Row>` or `<Corner>`, a second `<Lab>`) are errors naming the line,
//! element, attribute and value. None of the shipped files has any of these.
//!
//! # Writing (`cblab.cpp:176-212`)
//!
//! [`Lab::to_xml`] is the text sent for `<LabReq/>` and written in logs (`protocol.md` §3.1.4):
//! beacons, targets, then every wall (Row walls expanded) as `<Wall>`/`<Corner>`, numbers `%g`.
mod cell;
mod inside;
mod row;
mod row2026;
mod row_lab;
mod wall;

use std::fmt::Write as _;

pub use row_lab::RowLab;

use crate::cfmt::g;
use crate::xml::{self, escape_attr, Document, Element, Node};
use crate::{Compat, Error};

pub use cell::{LabCell, CELL_SIZE};

/// A point in lab units; x grows to the right, y grows upwards, origin at the bottom-left corner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// Horizontal coordinate.
    pub x: f64,
    /// Vertical coordinate.
    pub y: f64,
}

/// A wall: a closed polygon, corners in counter-clockwise order (`physics.md` §1.4).
#[derive(Debug, Clone, PartialEq)]
pub struct Wall {
    /// Height, default 4.0; walls lower than a beacon do not hide it.
    pub height: f64,
    /// The corners, counter-clockwise, at least 3.
    pub corners: Vec<Point>,
}

/// A point beacon (`physics.md` §1.7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Beacon {
    /// Centre.
    pub position: Point,
    /// Height, default 0.0.
    pub height: f64,
}

/// A circular target area (`physics.md` §1.7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Target {
    /// Centre.
    pub position: Point,
    /// Radius, default 2.0.
    pub radius: f64,
}

/// A parsed lab.
#[derive(Debug, Clone, PartialEq)]
pub struct Lab {
    /// `Name` attribute, default "NO NAMED LAB".
    pub name: String,
    /// `Width`, default 16.
    pub width: f64,
    /// `Height`, default 16.
    pub height: f64,
    /// Beacons in file order.
    pub beacons: Vec<Beacon>,
    /// Targets in file order.
    pub targets: Vec<Target>,
    /// Walls in creation (parse) order, border excluded.
    pub walls: Vec<Wall>,
}

/// A `<Wall>` the original would drop with "Verify lab file, Found error in wall".
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{source_name}:{line}: <Wall> with {corners} corner(s) discarded: {reason}")]
pub struct LabWarning {
    /// The source name given to the parser.
    pub source_name: String,
    /// Line of the `<Wall>` start tag.
    pub line: usize,
    /// How many corners it had.
    pub corners: usize,
    /// Why it was discarded.
    pub reason: String,
}

/// Default lab name (`cblab.cpp:34-48`).
pub const DEFAULT_LAB_NAME: &str = "NO NAMED LAB";
/// Default lab width and height.
pub const DEFAULT_LAB_SIZE: f64 = 16.0;
/// Default `<Wall Height>`.
pub const DEFAULT_WALL_HEIGHT: f64 = 4.0;
/// Default `<Beacon Height>`.
pub const DEFAULT_BEACON_HEIGHT: f64 = 0.0;
/// Default `<Target Radius>`.
pub const DEFAULT_TARGET_RADIUS: f64 = 2.0;

impl Lab {
    /// Parses a lab file as the 2022 original reads it ([`Lab::parse_at`] at
    /// [`Compat::V2022`]); discarded walls are dropped silently (see
    /// [`Lab::parse_with_warnings`]).
    pub fn parse(text: &str, source_name: &str) -> Result<Lab, Error> {
        Lab::parse_at(text, source_name, Compat::V2022)
    }

    /// Parses a lab file as the original at `compat` reads it: the level decides how `<Row>`
    /// patterns become walls (module documentation); discarded walls are dropped silently.
    pub fn parse_at(text: &str, source_name: &str, compat: Compat) -> Result<Lab, Error> {
        Lab::parse_with_warnings_at(text, source_name, compat).map(|(lab, _)| lab)
    }

    /// Parses a lab file given as bytes, at 2022: invalid UTF-8 is replaced by U+FFFD, one
    /// character per invalid byte, which is harmless (a raw `0xB7` ornament of the old default
    /// lab becomes one decoration character; `physics.md` §17).
    pub fn parse_bytes(bytes: &[u8], source_name: &str) -> Result<Lab, Error> {
        Lab::parse_bytes_at(bytes, source_name, Compat::V2022)
    }

    /// [`Lab::parse_bytes`] at `compat`.
    pub fn parse_bytes_at(bytes: &[u8], source_name: &str, compat: Compat) -> Result<Lab, Error> {
        Lab::parse_at(&String::from_utf8_lossy(bytes), source_name, compat)
    }

    /// Parses the Lab datagram a viewer receives after `<LabReq/>` (the text up to its NUL).
    /// The original writes only `<Wall>` polygons there, which every level reads alike.
    pub fn from_datagram(bytes: &[u8]) -> Result<Lab, Error> {
        Lab::parse(&xml::datagram_text(bytes), "Lab datagram")
    }

    /// [`Lab::parse_bytes`] with the discarded walls reported.
    pub fn parse_bytes_with_warnings(
        bytes: &[u8],
        source_name: &str,
    ) -> Result<(Lab, Vec<LabWarning>), Error> {
        Lab::parse_bytes_with_warnings_at(bytes, source_name, Compat::V2022)
    }

    /// [`Lab::parse_bytes_with_warnings`] at `compat`.
    pub fn parse_bytes_with_warnings_at(
        bytes: &[u8],
        source_name: &str,
        compat: Compat,
    ) -> Result<(Lab, Vec<LabWarning>), Error> {
        Lab::parse_with_warnings_at(&String::from_utf8_lossy(bytes), source_name, compat)
    }

    /// Parses a lab file at 2022 and reports the `<Wall>` elements that were discarded.
    pub fn parse_with_warnings(
        text: &str,
        source_name: &str,
    ) -> Result<(Lab, Vec<LabWarning>), Error> {
        Lab::parse_with_warnings_at(text, source_name, Compat::V2022)
    }

    /// [`Lab::parse_with_warnings`] at `compat`.
    pub fn parse_with_warnings_at(
        text: &str,
        source_name: &str,
        compat: Compat,
    ) -> Result<(Lab, Vec<LabWarning>), Error> {
        let doc = xml::parse(text, source_name)?;
        LabReader::new(compat).read(&doc)
    }

    /// The Lab XML of LabReq replies and logs (`protocol.md` §3.1.4), without the trailing NUL.
    pub fn to_xml(&self) -> String {
        let mut out = String::new();
        // Writing to a String cannot fail.
        let _ = writeln!(
            out,
            "<Lab Name=\"{}\" Height=\"{}\" Width=\"{}\">",
            escape_attr(&self.name),
            g(self.height),
            g(self.width)
        );
        for beacon in &self.beacons {
            let _ = writeln!(
                out,
                "\t<Beacon X=\"{}\" Y=\"{}\" Height=\"{}\"/>",
                g(beacon.position.x),
                g(beacon.position.y),
                g(beacon.height)
            );
        }
        for target in &self.targets {
            let _ = writeln!(
                out,
                "\t<Target X=\"{}\" Y=\"{}\" Radius=\"{}\"/>",
                g(target.position.x),
                g(target.position.y),
                g(target.radius)
            );
        }
        for wall in &self.walls {
            let _ = writeln!(out, "\t<Wall Height=\"{}\">", g(wall.height));
            for corner in &wall.corners {
                let _ = writeln!(
                    out,
                    "\t\t<Corner X=\"{}\" Y=\"{}\"/>",
                    g(corner.x),
                    g(corner.y)
                );
            }
            out.push_str("\t</Wall>\n");
        }
        out.push_str("</Lab>\n");
        out
    }
}

/// What an open element is, for the nesting rules.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Open {
    Lab,
    Wall,
    /// Beacon, Target, Row or Corner: nothing known may be inside.
    Leaf,
    /// An element the format does not know: ignored, its contents still read.
    Unknown,
}

/// An open `<Wall>` collecting corners.
#[derive(Debug)]
struct PendingWall {
    line: usize,
    height: f64,
    corners: Vec<Point>,
}

#[derive(Debug)]
struct LabReader {
    /// How `<Row>` patterns are read.
    compat: Compat,
    lab: Option<Lab>,
    open: Vec<Open>,
    wall: Option<PendingWall>,
    warnings: Vec<LabWarning>,
}

impl LabReader {
    fn new(compat: Compat) -> LabReader {
        LabReader {
            compat,
            lab: None,
            open: Vec::new(),
            wall: None,
            warnings: Vec::new(),
        }
    }

    fn read(mut self, doc: &Document) -> Result<(Lab, Vec<LabWarning>), Error> {
        for node in &doc.nodes {
            match node {
                Node::Start(element) => self.start(doc, element)?,
                Node::End => self.end(doc),
                Node::Text(_) => {}
            }
        }
        // `xml::parse` guarantees a root, and `start` rejects any root but `<Lab>`.
        let lab = self.lab.unwrap_or_else(|| Lab::empty(DEFAULT_LAB_NAME));
        Ok((lab, self.warnings))
    }

    /// The innermost open element that the format knows.
    fn context(&self) -> Option<Open> {
        self.open
            .iter()
            .rev()
            .copied()
            .find(|o| *o != Open::Unknown)
    }

    fn start(&mut self, doc: &Document, element: &Element) -> Result<(), Error> {
        let context = self.context();
        let Some(lab) = self.lab.as_mut() else {
            if element.name != "Lab" {
                return Err(doc.unexpected(element, "a lab file starts with <Lab>"));
            }
            let mut lab = Lab::empty(element.attr("Name").unwrap_or(DEFAULT_LAB_NAME));
            if let Some(width) = doc.f64_attr(element, "Width")? {
                lab.width = width;
            }
            if let Some(height) = doc.f64_attr(element, "Height")? {
                lab.height = height;
            }
            self.lab = Some(lab);
            self.open.push(Open::Lab);
            return Ok(());
        };
        let kind = match element.name.as_str() {
            "Lab" => return Err(doc.unexpected(element, "a lab file has one <Lab>")),
            "Corner" => {
                let Some(wall) = self.wall.as_mut().filter(|_| context == Some(Open::Wall)) else {
                    return Err(doc.unexpected(element, "<Corner> belongs inside a <Wall>"));
                };
                wall.corners.push(point(doc, element)?);
                Open::Leaf
            }
            "Beacon" | "Target" | "Row" | "Wall" => {
                if context != Some(Open::Lab) {
                    return Err(doc.unexpected(
                        element,
                        "<Beacon>, <Target>, <Row> and <Wall> belong directly inside <Lab>",
                    ));
                }
                match element.name.as_str() {
                    "Beacon" => {
                        let height = doc.f64_attr(element, "Height")?;
                        lab.beacons.push(Beacon {
                            position: point(doc, element)?,
                            height: height.unwrap_or(DEFAULT_BEACON_HEIGHT),
                        });
                        Open::Leaf
                    }
                    "Target" => {
                        let radius = doc.f64_attr(element, "Radius")?;
                        lab.targets.push(Target {
                            position: point(doc, element)?,
                            radius: radius.unwrap_or(DEFAULT_TARGET_RADIUS),
                        });
                        Open::Leaf
                    }
                    "Row" => {
                        let pos = doc.i32_attr(element, "Pos")?.unwrap_or(0);
                        let pattern = doc.required(element, "Pattern")?;
                        match self.compat {
                            Compat::V2022 => lab.walls.extend(row::row_walls(pos, pattern)),
                            Compat::V2026 => {
                                let height = doc
                                    .f64_attr(element, "Height")?
                                    .unwrap_or(DEFAULT_WALL_HEIGHT);
                                lab.walls.extend(row2026::row_walls(pos, height, pattern));
                            }
                        }
                        Open::Leaf
                    }
                    _ => {
                        let height = doc.f64_attr(element, "Height")?;
                        self.wall = Some(PendingWall {
                            line: element.line,
                            height: height.unwrap_or(DEFAULT_WALL_HEIGHT),
                            corners: Vec::new(),
                        });
                        Open::Wall
                    }
                }
            }
            _ => Open::Unknown,
        };
        self.open.push(kind);
        Ok(())
    }

    fn end(&mut self, doc: &Document) {
        if self.open.pop() != Some(Open::Wall) {
            return;
        }
        let (Some(pending), Some(lab)) = (self.wall.take(), self.lab.as_mut()) else {
            return;
        };
        let mut corners = pending.corners;
        let reason = match wall::orientation(&corners) {
            wall::Orientation::CounterClockwise => None,
            wall::Orientation::Clockwise => {
                corners.reverse();
                None
            }
            wall::Orientation::Invalid if corners.len() < 3 => {
                Some("a wall needs at least 3 corners".to_string())
            }
            wall::Orientation::Invalid => {
                Some("the corners do not go once around a polygon".to_string())
            }
        };
        match reason {
            None => lab.walls.push(Wall {
                height: pending.height,
                corners,
            }),
            Some(reason) => self.warnings.push(LabWarning {
                source_name: doc.source_name.clone(),
                line: pending.line,
                corners: corners.len(),
                reason,
            }),
        }
    }
}

impl Lab {
    fn empty(name: &str) -> Lab {
        Lab {
            name: name.to_string(),
            width: DEFAULT_LAB_SIZE,
            height: DEFAULT_LAB_SIZE,
            beacons: Vec::new(),
            targets: Vec::new(),
            walls: Vec::new(),
        }
    }
}

/// `X` and `Y`, each 0 when absent.
fn point(doc: &Document, element: &Element) -> Result<Point, Error> {
    Ok(Point {
        x: doc.f64_attr(element, "X")?.unwrap_or(0.0),
        y: doc.f64_attr(element, "Y")?.unwrap_or(0.0),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_apply_to_a_bare_lab() {
        let lab = Lab::parse("<Lab/>", "t").expect("valid");
        assert_eq!(lab, Lab::empty("NO NAMED LAB"));
        let lab = Lab::parse(
            "<Lab><Beacon X='1' Y='2'/><Target X='3' Y='4'/><Foo><Bar/></Foo></Lab>",
            "t",
        )
        .expect("valid");
        assert_eq!(lab.beacons[0].height, 0.0);
        assert_eq!(lab.beacons[0].position, Point { x: 1.0, y: 2.0 });
        assert_eq!(lab.targets[0].radius, 2.0);
    }

    #[test]
    fn walls_are_reordered_or_discarded_with_a_warning() {
        let text = "<Lab>\n\
            <Wall><Corner X='0' Y='0'/><Corner X='0' Y='1'/><Corner X='1' Y='0'/></Wall>\n\
            <Wall Height='2'><Corner X='0' Y='0'/><Corner X='1' Y='0'/></Wall>\n\
            </Lab>";
        let (lab, warnings) = Lab::parse_with_warnings(text, "w.xml").expect("valid");
        assert_eq!(lab.walls.len(), 1);
        let corners: Vec<(f64, f64)> = lab.walls[0].corners.iter().map(|p| (p.x, p.y)).collect();
        assert_eq!(corners, vec![(1.0, 0.0), (0.0, 1.0), (0.0, 0.0)]);
        assert_eq!(lab.walls[0].height, 4.0);
        assert_eq!(warnings.len(), 1);
        assert_eq!(warnings[0].line, 3);
        assert_eq!(warnings[0].corners, 2);
        assert!(
            warnings[0].to_string().starts_with("w.xml:3: <Wall>"),
            "{}",
            warnings[0]
        );
    }

    #[test]
    fn a_raw_b7_byte_is_one_character() {
        let bytes = b"<Lab><Row Pos='0' Pattern='\xb7\xb7|'/></Lab>";
        let lab = Lab::parse_bytes(bytes, "t").expect("valid");
        assert_eq!(lab.walls.len(), 1);
        assert!((lab.walls[0].corners[0].x - 1.9).abs() < 1e-12);
    }

    #[test]
    fn broken_files_name_line_element_attribute_and_value() {
        let err = Lab::parse("<Lab>\n<Beacon X='abc'/></Lab>", "bad.xml").expect_err("bad");
        assert_eq!(
            err,
            Error::InvalidValue {
                source_name: "bad.xml".into(),
                line: 2,
                element: "Beacon".into(),
                attribute: "X".into(),
                value: "abc".into(),
                problem: "expected a finite number",
            }
        );
        let err = Lab::parse("<Lab>\n\n<Row Pos='1'/></Lab>", "bad.xml").expect_err("bad");
        assert!(
            matches!(err, Error::MissingAttribute { line: 3, ref attribute, .. }
            if attribute == "Pattern"),
            "{err}"
        );
        let err = Lab::parse("<Lab><Row Pos='1.5' Pattern=''/></Lab>", "b").expect_err("bad");
        assert!(matches!(err, Error::InvalidValue { ref attribute, .. } if attribute == "Pos"));
        let err = Lab::parse("<Grid/>", "b").expect_err("bad");
        assert!(matches!(err, Error::UnexpectedElement { ref element, .. } if element == "Grid"));
        for misplaced in [
            "<Lab><Corner/></Lab>",
            "<Lab><Wall><Wall/></Wall></Lab>",
            "<Lab><Beacon><Target/></Beacon></Lab>",
            "<Lab><Lab/></Lab>",
            "<Lab><Wall><Foo><Row Pattern=''/></Foo></Wall></Lab>",
        ] {
            let err = Lab::parse(misplaced, "b").expect_err(misplaced);
            assert!(
                matches!(err, Error::UnexpectedElement { .. }),
                "{misplaced}: {err}"
            );
        }
        let err = Lab::parse("<Lab>\n<Beacon>", "b").expect_err("unclosed");
        assert!(matches!(err, Error::Xml { line: 2, .. }), "{err}");
    }

    #[test]
    fn the_row_parser_is_the_levels() {
        let text = "<Lab>\n<Row Pos='2' Height='0.0' Pattern='  |  \\  /--- '/>\n</Lab>";
        // 2022: even rows see only '|', the Height is ignored.
        let old = Lab::parse_at(text, "t", Compat::V2022).expect("valid");
        assert_eq!(old, Lab::parse(text, "t").expect("valid"));
        assert_eq!(old.walls.len(), 1);
        assert_eq!(old.walls[0].height, 4.0);
        // 2026: the '|', the two diagonals and the run from col 9 to col 9, all of height 0.
        let new = Lab::parse_at(text, "t", Compat::V2026).expect("valid");
        assert_eq!(new.walls.len(), 4);
        assert!(new.walls.iter().all(|w| w.height == 0.0));
        assert_eq!(new.walls[0].corners, old.walls[0].corners);
        // Viewers get lines as ordinary walls of height 0 (`upstream-2026.md` §1.6).
        assert_eq!(new.to_xml().matches("\t<Wall Height=\"0\">\n").count(), 4);
        // Without Height a 2026 row is 4 high; an unreadable one is an error, where the original
        // would silently read 0.
        let plain = Lab::parse_at(
            "<Lab><Row Pos='1' Pattern='--+ '/></Lab>",
            "t",
            Compat::V2026,
        );
        assert_eq!(plain.expect("valid").walls[0].height, 4.0);
        let bad = "<Lab>\n<Row Pos='1' Height='low' Pattern=''/></Lab>";
        let err = Lab::parse_at(bad, "b.xml", Compat::V2026).expect_err("bad height");
        assert_eq!(
            err.to_string(),
            Error::InvalidValue {
                source_name: "b.xml".into(),
                line: 2,
                element: "Row".into(),
                attribute: "Height".into(),
                value: "low".into(),
                problem: "expected a finite number",
            }
            .to_string()
        );
        assert!(Lab::parse_at(bad, "b.xml", Compat::V2022).is_ok());
    }

    #[test]
    fn corners_inside_unknown_elements_of_a_wall_still_count() {
        let text = "<Lab><Wall><G><Corner X='0' Y='0'/><Corner X='1' Y='0'/></G>\
                    <Corner X='1' Y='1'/></Wall></Lab>";
        let lab = Lab::parse(text, "t").expect("valid");
        assert_eq!(lab.walls[0].corners.len(), 3);
    }

    #[test]
    fn to_xml_layout() {
        let lab = Lab {
            name: "L".into(),
            width: 28.0,
            height: 14.0,
            beacons: vec![Beacon {
                position: Point { x: 3.0, y: 11.0 },
                height: 4.0,
            }],
            targets: vec![Target {
                position: Point { x: 3.0, y: 11.0 },
                radius: 1.0,
            }],
            walls: vec![Wall {
                height: 4.0,
                corners: vec![
                    Point { x: 7.9, y: 12.0 },
                    Point { x: 8.1, y: 12.0 },
                    Point { x: 8.1, y: 14.0 },
                ],
            }],
        };
        assert_eq!(
            lab.to_xml(),
            "<Lab Name=\"L\" Height=\"14\" Width=\"28\">\n\
             \t<Beacon X=\"3\" Y=\"11\" Height=\"4\"/>\n\
             \t<Target X=\"3\" Y=\"11\" Radius=\"1\"/>\n\
             \t<Wall Height=\"4\">\n\
             \t\t<Corner X=\"7.9\" Y=\"12\"/>\n\
             \t\t<Corner X=\"8.1\" Y=\"12\"/>\n\
             \t\t<Corner X=\"8.1\" Y=\"14\"/>\n\
             \t</Wall>\n\
             </Lab>\n"
        );
        assert_eq!(Lab::parse(&lab.to_xml(), "t").expect("re-reads"), lab);
    }
}
