//! Stage 1, RobotActions (`physics.md` §2.1, `cbsimulator.cpp:802-830`): every robot's received
//! flags, Say text and sensor requests are cleared, then its action datagrams are applied in
//! arrival order (the last value wins; missing fields keep their old value).
use ciberpath_proto::Actions;

use super::Simulator;
use crate::error::ActionError;

impl Simulator {
    /// Stage 1, first half: clears every robot's received flags, Say text and sensor requests.
    pub fn begin_step(&mut self) {
        for r in self.robots.iter_mut().flatten() {
            r.begin_step();
        }
    }

    /// Stage 1: applies one `<Actions>` datagram of robot `id` (motors clamped, LEDs, sensor
    /// requests within NRequestsPerCycle, Say of at most 100 characters). Removed robots still
    /// accept actions, as in the original.
    ///
    /// # Errors
    /// [`ActionError::UnknownRobot`] if no robot has this id.
    pub fn apply_actions(&mut self, id: u32, actions: &Actions) -> Result<(), ActionError> {
        // `maxSensorsRequested` is unsigned: a negative NRequestsPerCycle wraps.
        let max_requests = self.params.n_requests_per_cycle as u32;
        let robot = self.slot_mut(id).ok_or(ActionError::UnknownRobot(id))?;
        robot.apply(actions, max_requests);
        Ok(())
    }
}
