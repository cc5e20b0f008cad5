//! Stage 5, NextPositions (`physics.md` §2.5, §3; `cbsimulator.cpp:837-848`): every robot that
//! is not REMOVED steps its motors (right, then left) and proposes a pose — STOPPED and FINISHED
//! ones included, so their motor filters evolve and their draws are consumed.
use ciberpath_proto::RobotState;

use super::Simulator;
use crate::kinematics::next_pose;

impl Simulator {
    /// NextPositions: every robot that is not REMOVED steps its motors (right, then left) and
    /// proposes a pose — STOPPED and FINISHED ones included.
    pub(super) fn next_positions(&mut self) {
        let noise = self.params.motors_noise;
        for r in self.robots.iter_mut().flatten() {
            if r.state == RobotState::Removed {
                continue;
            }
            let known = r.sensors.heading_trig;
            let motion = next_pose(
                r.pose,
                &mut r.left,
                &mut r.right,
                &mut self.rng,
                noise,
                known,
            );
            r.next = motion.next;
            r.vel = motion.vel;
        }
    }
}
