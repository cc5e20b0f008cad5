//! Stage 4, ViewCommands (`physics.md` §2.4, §13; `cbsimulator.cpp:725-795`): Start and Stop set
//! the next state, which takes effect in stage 8; a viewer's removal marks a robot REMOVED at
//! the end of the step.
use super::{SimState, Simulator};

impl Simulator {
    /// Stage 4: Start (acts only when STOPPED; takes effect at the end of the step).
    pub fn start(&mut self) {
        if self.state == SimState::Stopped {
            self.next_state = SimState::Running;
        }
    }

    /// Stage 4: Stop (acts only when RUNNING).
    pub fn stop(&mut self) {
        if self.state == SimState::Running {
            self.next_state = SimState::Stopped;
        }
    }

    /// Stage 4: a viewer's `<Robot Id="k" Removed="Yes"/>`: robot k becomes REMOVED at the end
    /// of the step. Unknown ids are ignored.
    pub fn remove_robot(&mut self, id: u32) {
        if let Some(r) = self.slot_mut(id) {
            r.removed = true;
        }
    }
}
