//! The viewer protocol (`protocol.md` §2.1; `cbviewhandler.cpp:41-133`, `cbrobot.cpp:1506-1544`).
//!
//! Commands a viewer sends to its per-view port, parsed by [`ViewCommand::parse`]: `<Start/>`,
//! `<Stop/>`, `<LabReq/>`, `<GridReq/>`, `<Robot Id="k" Removed="Yes"/>` and, from the 2026
//! upstream on, `<Reset/>` (`upstream-2026.md` §7.1; parsed at every level, the simulator decides
//! whether its level knows it). Anything else —
//! another element, a child element, a `<Robot>` without `Removed="Yes"` or with an `Id` that is
//! not a whole number, malformed XML — is an error. (The original keeps the last command type
//! between datagrams, so a `<Robot Id>` without `Removed` right after a removal is accepted as
//! another removal; that state is deliberately not reproduced.)
//!
//! Every step each viewer receives one [`RobotView`] per registered robot:
//!
//! ```text
//! <Robot Name="%s" Id="%d" Time="%u" Score="%u" ArrivalTime="%u" ReturningTime="%u" Collisions="%u" Collision="True|False" VisitedMask="010" State="Running">\n
//! \t<Position X="%g" Y="%g" Dir="%g"/>\n
//! </Robot>\n
//! ```
//!
//! The scores are C `%u`, so a negative score appears as 2³² − k ([`crate::cfmt::u`]).
//! [`RobotView::parse`] reads that text back (client side); the `%u` fields then come back as
//! their unsigned values.
use crate::cfmt::{d, g, u};
use crate::messages::measures::true_false;
use crate::xml::{self, datagram_text, escape_attr, Document, Element};
use crate::Error;

const SOURCE: &str = "viewer datagram";

/// A command a viewer sends to its per-view port (`protocol.md` §2.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ViewCommand {
    /// `<Start/>`.
    Start,
    /// `<Stop/>`.
    Stop,
    /// `<LabReq/>`.
    LabReq,
    /// `<GridReq/>`.
    GridReq,
    /// `<Robot Id="k" Removed="Yes"/>`.
    RemoveRobot(u32),
    /// `<Reset/>` (2026): robots deleted, the simulator back to INIT, viewers told
    /// [`RESTART`] and forgotten.
    Reset,
}

/// What every viewer receives when a `<Reset/>` resets the simulator (sent with its NUL: 11
/// bytes, `cbsimulator.cpp:226-229`).
pub const RESTART: &str = "<Restart/>";

impl ViewCommand {
    /// Parses a viewer command datagram (anything from the first NUL on is ignored).
    pub fn parse(bytes: &[u8]) -> Result<ViewCommand, Error> {
        let doc = xml::parse(&datagram_text(bytes), SOURCE)?;
        let tree = doc.tree();
        let root = tree.element;
        if let Some(child) = tree.children.first() {
            return Err(doc.unexpected(child.element, "viewer commands have no children"));
        }
        match root.name.as_str() {
            "Start" => Ok(ViewCommand::Start),
            "Stop" => Ok(ViewCommand::Stop),
            "LabReq" => Ok(ViewCommand::LabReq),
            "GridReq" => Ok(ViewCommand::GridReq),
            "Reset" => Ok(ViewCommand::Reset),
            "Robot" => {
                let removed = doc.required(root, "Removed")?;
                if removed != "Yes" {
                    return Err(doc.invalid(root, "Removed", removed, "only \"Yes\" is a command"));
                }
                let id = doc
                    .u32_attr(root, "Id")?
                    .ok_or_else(|| doc.missing(root, "Id"))?;
                Ok(ViewCommand::RemoveRobot(id))
            }
            _ => Err(doc.unexpected(
                root,
                "a viewer command is <Start/>, <Stop/>, <LabReq/>, <GridReq/>, <Reset/> or <Robot Id Removed=\"Yes\"/>",
            )),
        }
    }

    /// The command text (without NUL; see [`crate::frame`]).
    pub fn to_xml(&self) -> String {
        match self {
            ViewCommand::Start => "<Start/>".to_string(),
            ViewCommand::Stop => "<Stop/>".to_string(),
            ViewCommand::LabReq => "<LabReq/>".to_string(),
            ViewCommand::GridReq => "<GridReq/>".to_string(),
            ViewCommand::RemoveRobot(id) => format!("<Robot Id=\"{id}\" Removed=\"Yes\"/>"),
            ViewCommand::Reset => "<Reset/>".to_string(),
        }
    }
}

/// A robot's state as viewers and logs name it (`protocol.md` §1.8, `cbrobot.cpp:41-44`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RobotState {
    /// "Stopped".
    Stopped,
    /// "Running".
    Running,
    /// "Waiting" (cooperative code only).
    Waiting,
    /// "Returning".
    Returning,
    /// "Finished".
    Finished,
    /// "Removed".
    Removed,
}

impl RobotState {
    /// Every state, in the original's enum order.
    pub const ALL: [RobotState; 6] = [
        RobotState::Stopped,
        RobotState::Running,
        RobotState::Waiting,
        RobotState::Returning,
        RobotState::Finished,
        RobotState::Removed,
    ];

    /// The original's name: "Stopped", "Running", "Waiting", "Returning", "Finished", "Removed".
    pub fn as_str(self) -> &'static str {
        match self {
            RobotState::Stopped => "Stopped",
            RobotState::Running => "Running",
            RobotState::Waiting => "Waiting",
            RobotState::Returning => "Returning",
            RobotState::Finished => "Finished",
            RobotState::Removed => "Removed",
        }
    }

    /// The state with that exact name.
    pub fn from_name(name: &str) -> Option<RobotState> {
        RobotState::ALL.into_iter().find(|s| s.as_str() == name)
    }
}

/// The per-robot datagram a viewer receives every step (`protocol.md` §2.1): scores are printed
/// with `%u`, so negative values appear as 2³²−k there.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotView {
    /// Robot name.
    pub name: String,
    /// Robot id (grid slot, 1-based).
    pub id: u32,
    /// Current cycle.
    pub time: u32,
    /// Score.
    pub score: i64,
    /// Arrival time.
    pub arrival_time: i64,
    /// Returning time.
    pub returning_time: i64,
    /// Collision count.
    pub collisions: i64,
    /// Colliding now.
    pub collision: bool,
    /// One '0' or '1' per target.
    pub visited_mask: String,
    /// State.
    pub state: RobotState,
    /// Position x.
    pub x: f64,
    /// Position y.
    pub y: f64,
    /// Heading in degrees.
    pub dir_deg: f64,
}

impl RobotView {
    /// The view update text (without NUL; see [`crate::frame`]).
    pub fn to_xml(&self) -> String {
        format!(
            "<Robot Name=\"{}\" Id=\"{}\" Time=\"{}\" Score=\"{}\" ArrivalTime=\"{}\" \
             ReturningTime=\"{}\" Collisions=\"{}\" Collision=\"{}\" VisitedMask=\"{}\" \
             State=\"{}\">\n\t<Position X=\"{}\" Y=\"{}\" Dir=\"{}\"/>\n</Robot>\n",
            escape_attr(&self.name),
            d(i64::from(self.id)),
            self.time,
            u(self.score),
            u(self.arrival_time),
            u(self.returning_time),
            u(self.collisions),
            true_false(self.collision),
            escape_attr(&self.visited_mask),
            self.state.as_str(),
            g(self.x),
            g(self.y),
            g(self.dir_deg),
        )
    }

    /// Parses a view update (anything from the first NUL on is ignored). Every attribute of
    /// [`RobotView::to_xml`] is required.
    pub fn parse(bytes: &[u8]) -> Result<RobotView, Error> {
        let doc = xml::parse(&datagram_text(bytes), SOURCE)?;
        let tree = doc.tree();
        let root = tree.element;
        if root.name != "Robot" {
            return Err(doc.unexpected(root, "a view update is <Robot …><Position/></Robot>"));
        }
        let Some(position) = tree
            .children
            .iter()
            .map(|child| child.element)
            .find(|e| e.name == "Position")
        else {
            return Err(doc.missing(root, "Position (child element)"));
        };
        let number = |e: &Element, name: &str| -> Result<u32, Error> {
            doc.u32_attr(e, name)?.ok_or_else(|| doc.missing(e, name))
        };
        let state_text = doc.required(root, "State")?;
        let state = RobotState::from_name(state_text)
            .ok_or_else(|| doc.invalid(root, "State", state_text, "not a robot state"))?;
        let collision = doc.required(root, "Collision")? == "True";
        Ok(RobotView {
            name: doc.required(root, "Name")?.to_string(),
            id: number(root, "Id")?,
            time: number(root, "Time")?,
            score: i64::from(number(root, "Score")?),
            arrival_time: i64::from(number(root, "ArrivalTime")?),
            returning_time: i64::from(number(root, "ReturningTime")?),
            collisions: i64::from(number(root, "Collisions")?),
            collision,
            visited_mask: doc.required(root, "VisitedMask")?.to_string(),
            state,
            x: required_f64(&doc, position, "X")?,
            y: required_f64(&doc, position, "Y")?,
            dir_deg: required_f64(&doc, position, "Dir")?,
        })
    }
}

fn required_f64(doc: &Document, element: &Element, name: &str) -> Result<f64, Error> {
    doc.f64_attr(element, name)?
        .ok_or_else(|| doc.missing(element, name))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn probe_view() -> RobotView {
        RobotView {
            name: "pClient1".into(),
            id: 1,
            time: 10,
            score: 0,
            arrival_time: 0,
            returning_time: 0,
            collisions: 0,
            collision: false,
            visited_mask: "000".into(),
            state: RobotState::Running,
            x: 3.781_459_8,
            y: 10.995_2,
            dir_deg: -0.965_477,
        }
    }

    #[test]
    fn verified_example_of_section_2_1() {
        assert_eq!(
            crate::frame(&probe_view().to_xml()),
            b"<Robot Name=\"pClient1\" Id=\"1\" Time=\"10\" Score=\"0\" ArrivalTime=\"0\" \
ReturningTime=\"0\" Collisions=\"0\" Collision=\"False\" VisitedMask=\"000\" State=\"Running\">\n\
\t<Position X=\"3.78146\" Y=\"10.9952\" Dir=\"-0.965477\"/>\n</Robot>\n\0"
                .to_vec()
        );
    }

    #[test]
    fn negative_scores_wrap_like_u() {
        let view = RobotView {
            score: -5,
            ..probe_view()
        };
        assert!(view.to_xml().contains(" Score=\"4294967291\" "));
    }

    #[test]
    fn states_have_the_original_names() {
        let names: Vec<&str> = RobotState::ALL.iter().map(|s| s.as_str()).collect();
        assert_eq!(
            names,
            [
                "Stopped",
                "Running",
                "Waiting",
                "Returning",
                "Finished",
                "Removed"
            ]
        );
        for s in RobotState::ALL {
            assert_eq!(RobotState::from_name(s.as_str()), Some(s));
        }
    }

    #[test]
    fn commands() {
        assert_eq!(ViewCommand::parse(b"<Start/>\0"), Ok(ViewCommand::Start));
        assert_eq!(ViewCommand::parse(b"<Stop/>"), Ok(ViewCommand::Stop));
        assert_eq!(ViewCommand::parse(b"<LabReq/>\0"), Ok(ViewCommand::LabReq));
        assert_eq!(
            ViewCommand::parse(b"<GridReq></GridReq>"),
            Ok(ViewCommand::GridReq)
        );
        assert_eq!(
            ViewCommand::parse(b"<Robot Id=\"2\" Removed=\"Yes\"/>\0"),
            Ok(ViewCommand::RemoveRobot(2))
        );
        for bad in [
            &b"<Robot Id='2'/>"[..],
            b"<Robot Id='x' Removed='Yes'/>",
            b"<Robot Removed='No' Id='1'/>",
            b"<Start><Stop/></Start>",
            b"<View/>",
            b"<Start/><Start/>",
        ] {
            assert!(
                ViewCommand::parse(bad).is_err(),
                "{}",
                String::from_utf8_lossy(bad)
            );
        }
        for c in [
            ViewCommand::Start,
            ViewCommand::Stop,
            ViewCommand::LabReq,
            ViewCommand::GridReq,
            ViewCommand::RemoveRobot(3),
            ViewCommand::Reset,
        ] {
            assert_eq!(ViewCommand::parse(&crate::frame(&c.to_xml())), Ok(c));
        }
    }

    #[test]
    fn reset_as_the_qt_viewer_and_the_network_send_it() {
        // The Qt Viewer's Disconnect: 9 bytes, a newline and no NUL (`upstream-2026.md` §7.2).
        assert_eq!(ViewCommand::parse(b"<Reset/>\n"), Ok(ViewCommand::Reset));
        assert_eq!(ViewCommand::parse(b"<Reset/>\0"), Ok(ViewCommand::Reset));
        assert!(ViewCommand::parse(b"<Reset><Start/></Reset>").is_err());
        assert_eq!(crate::frame(RESTART), b"<Restart/>\0");
        assert_eq!(crate::frame(RESTART).len(), 11);
    }

    #[test]
    fn view_round_trip() {
        let view = RobotView {
            x: 3.78146,
            y: 10.9952,
            ..probe_view()
        };
        assert_eq!(RobotView::parse(view.to_xml().as_bytes()), Ok(view));
    }
}
