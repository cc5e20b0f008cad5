//! The UDP messages between agents, viewers and the simulator (`protocol.md` §1–2).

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

/// Beacon sensor value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BeaconValue {
    /// Degrees relative to the heading, positive to the left.
    Visible(f64),
    /// Hidden by a wall or outside the aperture.
    NotVisible,
}

/// One `<IRSensor Id Value/>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IrReading {
    /// Sensor id, 0..3.
    pub id: u32,
    /// Value as sent (about 1/distance).
    pub value: f64,
}

/// One `<BeaconSensor Id Value/>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeaconReading {
    /// Beacon index.
    pub id: u32,
    /// The reading.
    pub value: BeaconValue,
}

/// `<GPS X Y [Dir]/>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GpsReading {
    /// X including the constant offset.
    pub x: f64,
    /// Y including the constant offset.
    pub y: f64,
    /// Direction in degrees; never sent by the original.
    pub dir: Option<f64>,
}

/// `<Message From>` with its text.
#[derive(Debug, Clone, PartialEq)]
pub struct HeardMessage {
    /// Id of the robot that said it.
    pub from: u32,
    /// The text (at most 100 characters).
    pub text: String,
}

/// `<Score .../>` of the score sensor.
#[derive(Debug, Clone, PartialEq)]
pub struct ScoreReport {
    /// Score, printed with `%d`.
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
}

/// The three LEDs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Leds {
    /// EndLed.
    pub end: bool,
    /// ReturningLed.
    pub returning: bool,
    /// VisitingLed.
    pub visiting: bool,
}

/// The two buttons (from the simulator's next state).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Buttons {
    /// Start="On".
    pub start: bool,
    /// Stop="On".
    pub stop: bool,
}

/// `<Measures>`: what a robot receives every step (`protocol.md` §1.5).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Measures {
    /// `Time`, the current cycle.
    pub time: u32,
    /// `Collision`, if available.
    pub collision: Option<bool>,
    /// `Compass` in degrees, if available.
    pub compass: Option<f64>,
    /// `Ground`, if available (−1 = no target).
    pub ground: Option<i32>,
    /// IR readings in id order.
    pub ir: Vec<IrReading>,
    /// Beacon readings in id order.
    pub beacons: Vec<BeaconReading>,
    /// GPS, if on.
    pub gps: Option<GpsReading>,
    /// Messages heard this step.
    pub messages: Vec<HeardMessage>,
    /// Score sensor, if on.
    pub score: Option<ScoreReport>,
    /// LED states.
    pub leds: Leds,
    /// Buttons.
    pub buttons: Buttons,
}

/// `<Actions>`: what a robot sends (`protocol.md` §1.6). Absent fields leave things unchanged.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Actions {
    /// `LeftMotor` (unparsable text reads as 0.0).
    pub left_motor: Option<f64>,
    /// `RightMotor`.
    pub right_motor: Option<f64>,
    /// `EndLed` (only "On" is on).
    pub end_led: Option<bool>,
    /// `ReturningLed`.
    pub returning_led: Option<bool>,
    /// `VisitingLed`.
    pub visiting_led: Option<bool>,
    /// Names of the sensors requested with "Yes", in order.
    pub sensor_requests: Vec<String>,
    /// `<Say>` text.
    pub say: Option<String>,
}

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
