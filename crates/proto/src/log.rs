//! The simulator's `--log` file format (`protocol.md` §3.5).
use crate::{Actions, Measures, RobotView};

/// One robot's block inside a `<LogInfo>`.
#[derive(Debug, Clone, PartialEq)]
pub struct LogRobot {
    /// Name, id, state, pose and scores.
    pub view: RobotView,
    /// The motor and LED fields received in this step (motors clamped), if any arrived.
    pub action: Option<Actions>,
    /// The robot's current measures (as last computed).
    pub measures: Measures,
}
