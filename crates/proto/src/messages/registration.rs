//! Registrations sent to the receptionist port (`protocol.md` §1.4.1;
//! `cbreceptionhandler.cpp:56-171`).
//!
//! The root element chooses the client: `<Robot Id Name>` with optional `<IRSensor Id Angle/>`
//! children, `<RobotBeacon Id Name Height/>`, `<View/>` or `<Panel/>`. **Any other element
//! anywhere**, or malformed XML, is an error (the original then sends no reply at all). Text is
//! ignored.
//!
//! * `Id` → [`RequestedId`]. The original reads it with `QString::toUInt`, so `"abc"`, `"-5"` or
//!   `"1.5"` silently mean 0, "first free slot". **Deliberate difference:** anything that is not
//!   a whole decimal number is kept as [`RequestedId::Invalid`], so the simulator can refuse it
//!   instead of placing the robot somewhere its author did not ask for.
//! * `IRSensor`: ignored without `Id` or without `Angle`, like the original; `Id` and `Angle`
//!   are read like Qt (text that is not a number reads 0). Angles are degrees. Ids ≥ 4 are kept:
//!   the original writes out of bounds for them, a simulator should ignore them.
//! * `RobotBeacon Height` is read like Qt (0 when absent or not a number).
//! * Stricter than the original, which applies nested registrations in odd ways: an `IRSensor`
//!   anywhere but directly inside `<Robot>`, and any child of `RobotBeacon`, `View` or `Panel`,
//!   is an error.
//!
//! The writers produce libRobSock's forms (`libRobSock/croblink.cpp:40-73`), e.g.
//! `<Robot Name="n" Id="1"><IRSensor Id="0" Angle="0"/>…</Robot>`; the Qt Viewer's `<View/>\n`.
use std::fmt::Write as _;

use crate::cfmt::g;
use crate::xml::{self, datagram_text, escape_attr, lenient_f64, lenient_u32, Tree};
use crate::Error;

const SOURCE: &str = "registration datagram";

/// The `Id` of a robot registration, as read (`protocol.md` §1.4.1).
///
/// Deliberate difference from the original, which reads it with `atoi`: anything that is not a
/// whole decimal number is kept as [`RequestedId::Invalid`] so the simulator can refuse it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum RequestedId {
    /// `Id` absent or `"0"`: the first free grid slot.
    Auto,
    /// A whole number ≥ 1: that grid slot (1-based).
    Slot(u32),
    /// Anything else, verbatim.
    Invalid(String),
}

impl RequestedId {
    /// Reads an `Id` attribute: absent → Auto; ASCII digits (surrounding XML white space allowed,
    /// as `toUInt` allows it) that fit a `u32` → Auto for 0, Slot otherwise; else Invalid.
    pub fn from_attr(value: Option<&str>) -> RequestedId {
        let Some(text) = value else {
            return RequestedId::Auto;
        };
        let digits = text.trim_matches([' ', '\t', '\n', '\r']);
        if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
            return RequestedId::Invalid(text.to_string());
        }
        match digits.parse::<u32>() {
            Ok(0) => RequestedId::Auto,
            Ok(n) => RequestedId::Slot(n),
            Err(_) => RequestedId::Invalid(text.to_string()),
        }
    }

    /// The attribute text: "0" for Auto.
    pub fn to_attr(&self) -> String {
        match self {
            RequestedId::Auto => "0".to_string(),
            RequestedId::Slot(n) => n.to_string(),
            RequestedId::Invalid(text) => text.clone(),
        }
    }
}

/// `<Robot Id Name>` with optional `<IRSensor Id Angle/>` children.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotRegistration {
    /// Requested slot.
    pub id: RequestedId,
    /// `Name`, if present.
    pub name: Option<String>,
    /// `(sensor id, angle in degrees)` in message order; IRSensor elements without `Angle` are
    /// left out.
    pub ir_angles: Vec<(u32, f64)>,
}

/// `<RobotBeacon Id Name Height>`.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotBeaconRegistration {
    /// Requested slot.
    pub id: RequestedId,
    /// `Name`, if present.
    pub name: Option<String>,
    /// Beacon height.
    pub height: f64,
}

/// Anything a client may send to the receptionist port.
#[derive(Debug, Clone, PartialEq)]
pub enum Registration {
    /// A robot.
    Robot(RobotRegistration),
    /// A robot carrying a beacon.
    RobotBeacon(RobotBeaconRegistration),
    /// A viewer (`<View/>`).
    View,
    /// A panel (`<Panel/>`).
    Panel,
}

impl Registration {
    /// Parses a registration datagram (anything from the first NUL on is ignored).
    pub fn parse(bytes: &[u8]) -> Result<Registration, Error> {
        let doc = xml::parse(&datagram_text(bytes), SOURCE)?;
        let tree = doc.tree();
        let root = tree.element;
        let no_children = |tree: &Tree<'_>, what: &'static str| match tree.children.first() {
            Some(child) => Err(doc.unexpected(child.element, what)),
            None => Ok(()),
        };
        match root.name.as_str() {
            "Robot" => {
                let mut ir_angles = Vec::new();
                for child in &tree.children {
                    if child.element.name != "IRSensor" {
                        return Err(doc.unexpected(
                            child.element,
                            "a <Robot> registration may only contain <IRSensor Id Angle/>",
                        ));
                    }
                    no_children(child, "<IRSensor> has no children")?;
                    let sensor = child.element;
                    if let (Some(id), Some(angle)) = (sensor.attr("Id"), sensor.attr("Angle")) {
                        ir_angles.push((lenient_u32(id), lenient_f64(angle)));
                    }
                }
                Ok(Registration::Robot(RobotRegistration {
                    id: RequestedId::from_attr(root.attr("Id")),
                    name: root.attr("Name").map(str::to_string),
                    ir_angles,
                }))
            }
            "RobotBeacon" => {
                no_children(&tree, "<RobotBeacon> has no children")?;
                Ok(Registration::RobotBeacon(RobotBeaconRegistration {
                    id: RequestedId::from_attr(root.attr("Id")),
                    name: root.attr("Name").map(str::to_string),
                    height: root.attr("Height").map(lenient_f64).unwrap_or(0.0),
                }))
            }
            "View" => {
                no_children(&tree, "<View> has no children")?;
                Ok(Registration::View)
            }
            "Panel" => {
                no_children(&tree, "<Panel> has no children")?;
                Ok(Registration::Panel)
            }
            _ => Err(doc.unexpected(
                root,
                "a registration is <Robot>, <RobotBeacon>, <View> or <Panel>",
            )),
        }
    }

    /// The registration text a client sends (without NUL; see [`crate::frame`]).
    pub fn to_xml(&self) -> String {
        match self {
            Registration::Robot(robot) => robot.to_xml(),
            Registration::RobotBeacon(beacon) => beacon.to_xml(),
            Registration::View => "<View/>\n".to_string(),
            Registration::Panel => "<Panel/>\n".to_string(),
        }
    }
}

/// ` Name="n"` when there is a name.
fn name_attr(name: Option<&str>) -> String {
    name.map(|n| format!(" Name=\"{}\"", escape_attr(n)))
        .unwrap_or_default()
}

impl RobotRegistration {
    /// libRobSock's `<Robot Name="n" Id="k"></Robot>`, with `<IRSensor Id="i" Angle="%g"/>`
    /// children when angles are given.
    pub fn to_xml(&self) -> String {
        let mut out = format!(
            "<Robot{} Id=\"{}\">",
            name_attr(self.name.as_deref()),
            escape_attr(&self.id.to_attr())
        );
        for (id, angle) in &self.ir_angles {
            // Writing to a String cannot fail.
            let _ = write!(out, "<IRSensor Id=\"{id}\" Angle=\"{}\"/>", g(*angle));
        }
        out.push_str("</Robot>");
        out
    }
}

impl RobotBeaconRegistration {
    /// libRobSock's `<RobotBeacon Name="n" Id="k" Height="%g"/>`.
    pub fn to_xml(&self) -> String {
        format!(
            "<RobotBeacon{} Id=\"{}\" Height=\"{}\"/>",
            name_attr(self.name.as_deref()),
            escape_attr(&self.id.to_attr()),
            g(self.height)
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pclient_angles_registration_from_the_probe() {
        let sent = b"<Robot Id=\"1\" Name=\"pClient1\"><IRSensor Id=\"0\" Angle=\"0.0\" />\
            <IRSensor Id=\"1\" Angle=\"60.0\" /><IRSensor Id=\"2\" Angle=\"-60.0\" />\
            <IRSensor Id=\"3\" Angle=\"180.0\" /></Robot>";
        let reg = Registration::parse(sent).expect("valid");
        assert_eq!(
            reg,
            Registration::Robot(RobotRegistration {
                id: RequestedId::Slot(1),
                name: Some("pClient1".into()),
                ir_angles: vec![(0, 0.0), (1, 60.0), (2, -60.0), (3, 180.0)],
            })
        );
    }

    #[test]
    fn requested_ids() {
        let id = |v: Option<&str>| RequestedId::from_attr(v);
        assert_eq!(id(None), RequestedId::Auto);
        assert_eq!(id(Some("0")), RequestedId::Auto);
        assert_eq!(id(Some("7")), RequestedId::Slot(7));
        assert_eq!(id(Some(" 7 ")), RequestedId::Slot(7));
        for bad in ["abc", "-5", "1.5", "", "+3", "99999999999"] {
            assert_eq!(id(Some(bad)), RequestedId::Invalid(bad.into()), "{bad:?}");
        }
    }

    #[test]
    fn simple_forms_and_nul_handling() {
        assert_eq!(Registration::parse(b"<View/>\n\0"), Ok(Registration::View));
        assert_eq!(Registration::parse(b"<Panel/>"), Ok(Registration::Panel));
        assert_eq!(
            Registration::parse(b"<Robot Name='a'/>\0<Foo/>"),
            Ok(Registration::Robot(RobotRegistration {
                id: RequestedId::Auto,
                name: Some("a".into()),
                ir_angles: vec![],
            }))
        );
        let beacon = Registration::parse(b"<RobotBeacon Id='2' Name='b' Height='x'/>");
        assert_eq!(
            beacon,
            Ok(Registration::RobotBeacon(RobotBeaconRegistration {
                id: RequestedId::Slot(2),
                name: Some("b".into()),
                height: 0.0,
            }))
        );
    }

    #[test]
    fn ir_sensors_without_id_or_angle_are_ignored() {
        let reg = Registration::parse(b"<Robot><IRSensor Id='1'/><IRSensor Angle='5'/></Robot>");
        assert!(matches!(reg, Ok(Registration::Robot(r)) if r.ir_angles.is_empty()));
    }

    #[test]
    fn unknown_or_misplaced_elements_fail() {
        for bad in [
            &b"<Foo/>"[..],
            b"<Actions LeftMotor='0.1'/>",
            b"<Robot><Foo/></Robot>",
            b"<View><IRSensor Id='0' Angle='1'/></View>",
            b"<IRSensor Id='0' Angle='1'/>",
            b"<Robot Id='1'",
            b"<View/><View/>",
            b"",
        ] {
            assert!(
                Registration::parse(bad).is_err(),
                "{:?}",
                String::from_utf8_lossy(bad)
            );
        }
    }

    #[test]
    fn writers_round_trip() {
        let robot = Registration::Robot(RobotRegistration {
            id: RequestedId::Slot(1),
            name: Some("libRobSock".into()),
            ir_angles: vec![(0, 0.0), (1, 60.0), (2, -60.0), (3, 180.0)],
        });
        assert_eq!(
            robot.to_xml(),
            "<Robot Name=\"libRobSock\" Id=\"1\"><IRSensor Id=\"0\" Angle=\"0\"/>\
             <IRSensor Id=\"1\" Angle=\"60\"/><IRSensor Id=\"2\" Angle=\"-60\"/>\
             <IRSensor Id=\"3\" Angle=\"180\"/></Robot>"
        );
        assert_eq!(Registration::parse(robot.to_xml().as_bytes()), Ok(robot));
        assert_eq!(Registration::View.to_xml(), "<View/>\n");
    }
}
