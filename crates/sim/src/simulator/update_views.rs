//! Stage 7, UpdateViews (`physics.md` §2.7, `protocol.md` §2): one `<Robot>` pose per registered
//! robot for the viewers, as sent in the last step.
use ciberpath_proto::RobotView;

use super::Simulator;

impl Simulator {
    /// Stage 7: one view per registered robot (REMOVED ones included), as sent in the last step.
    pub fn robot_views(&self) -> Vec<RobotView> {
        self.robots
            .iter()
            .flatten()
            .map(|r| r.view(r.view_state, self.time))
            .collect()
    }
}
