//! CiberRato text in, values out.
//!
//! This crate reads and writes every piece of text the CiberRato tools exchange, exactly as the
//! original simulator (nunolau/ciberRatoTools, `simulator/`) does. It is the wire boundary the
//! original clients depend on — pClient (`croblink.py`), libRobSock, the Java client and the Qt
//! Viewer — so the writers reproduce the original's bytes, and the parsers accept what those
//! clients send.
//!
//! * **Files** — [`Lab`] (`<Lab>` with `<Row>` patterns or `<Wall>` polygons), [`Grid`] (start
//!   positions) and [`Params`] (`<Parameters>`), following `physics.md` §1 and §15 and
//!   `protocol.md` §3. File parsers are strict: a number that does not parse is an error, where
//!   the original would silently read 0. A lab is read as the original at a [`Compat`] level
//!   reads it ([`Lab::parse_at`]: the 2026 `Row` parser of `upstream-2026.md` §1.2, or 2022's);
//!   [`Lab::is_inside`] is the 2026 point-in-wall test, [`Grid::builtin`] the built-in grid.
//! * **Messages** ([`messages`]) — [`Registration`], the Reply ([`reply_ok`], [`REPLY_REFUSED`],
//!   [`Reply`]), [`Measures`], [`Actions`], [`ViewCommand`] and [`RobotView`], following
//!   `protocol.md` §1–2. Datagram parsers take raw bytes, ignore everything from the first NUL,
//!   and never panic; [`frame`] adds the trailing NUL the original sends.
//! * **Logs** ([`log`]) — the `--log` format of `protocol.md` §3.5.
//! * **Numbers** ([`cfmt`]) — C's `%g`, `%f`, `%d`, `%u`, byte for byte.
//!
//! It has no sockets and no clock: parsers take text, writers return text. Errors ([`Error`])
//! name the source, line, element, attribute and value.
//!
//! # Example
//!
//! A robot registers, the simulator answers, and one step of Measures and Actions follows:
//!
//! ```
//! use ciberpath_proto::{
//!     frame, reply_ok, Actions, IrReading, Measures, Params, Registration, Reply, RequestedId,
//! };
//!
//! // Simulator side: read the registration pClient sends.
//! let registration = Registration::parse(b"<Robot Id=\"1\" Name=\"pClient1\" />")?;
//! let Registration::Robot(robot) = registration else { panic!("a robot") };
//! assert_eq!(robot.id, RequestedId::Slot(1));
//!
//! // Accept it: the Reply with the parameters, then the first Measures.
//! let params = Params::default();
//! let reply = frame(&reply_ok(&params, 1));
//! assert_eq!(reply.len(), 742);
//! let measures = Measures {
//!     collision: Some(false),
//!     ir: vec![IrReading { id: 0, value: 0.5 }],
//!     ..Measures::default()
//! };
//! let datagram = frame(&measures.to_xml());
//!
//! // Agent side: read both, answer with motor commands.
//! let Reply::Ok(accepted) = Reply::parse(&reply)? else { panic!("accepted") };
//! assert_eq!(accepted.params.sim_time, 1800);
//! assert_eq!(Measures::parse(&datagram)?, measures);
//! let actions = Actions { left_motor: Some(0.1), right_motor: Some(0.1), ..Actions::default() };
//! assert_eq!(actions.to_xml(), "<Actions LeftMotor=\"0.1\" RightMotor=\"0.1\"/>\n");
//! assert_eq!(Actions::parse(actions.to_xml().as_bytes())?, actions);
//! # Ok::<(), ciberpath_proto::Error>(())
//! ```
#![deny(missing_docs)]

pub mod cfmt;
mod compat;
mod error;
pub mod grid;
pub mod lab;
pub mod log;
pub mod messages;
pub mod params;
mod xml;

pub use compat::{Compat, UnknownCompat};
pub use error::Error;
pub use grid::{Grid, GridPosition};
pub use lab::{Beacon, Lab, LabCell, LabWarning, Point, RowLab, Target, Wall};
pub use log::LogRobot;
pub use messages::{
    frame, latin1, reply_ok, Actions, BeaconReading, BeaconValue, Buttons, GpsReading,
    HeardMessage, IrReading, Leds, LineReading, Measures, Registration, Reply, ReplyParams,
    RequestedId, RobotBeaconRegistration, RobotRegistration, RobotState, RobotView, ScoreReport,
    ViewCommand, LINE_ELEMENTS, MAX_SAY_CHARS, REPLY_REFUSED, RESTART,
};
pub use params::Params;
