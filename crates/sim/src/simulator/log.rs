//! Stage 2, the log record (`physics.md` §2.2; not physics): what the original's log writes for
//! each robot while RUNNING, and the last record when the run ends.
use ciberpath_proto::{Buttons, LogRobot, Measures};

use super::{SimState, Simulator};
use crate::cmath::degrees;

impl Simulator {
    /// Stage 2: the log record, `Some` only while RUNNING. Call after the actions, before
    /// [`Simulator::step`].
    pub fn log_robots(&self) -> Option<Vec<LogRobot>> {
        (self.state == SimState::Running).then(|| self.log_records(true))
    }

    /// The last log record (no actions): the one written when the time limit ended the run, or,
    /// if the run did not end that way, the current values.
    pub fn final_log_robots(&self) -> Vec<LogRobot> {
        self.final_log
            .clone()
            .unwrap_or_else(|| self.log_records(false))
    }

    pub(super) fn log_records(&self, with_actions: bool) -> Vec<LogRobot> {
        let p = &self.params;
        let buttons = Buttons {
            start: self.next_state == SimState::Running,
            stop: self.next_state == SimState::Stopped,
        };
        self.robots
            .iter()
            .flatten()
            .map(|r| {
                let mut view = r.view(r.state, self.time);
                // The log prints `Degrees()` = θ·180/π.
                view.dir_deg = degrees(r.pose.theta);
                LogRobot {
                    view,
                    action: if with_actions {
                        r.received_action()
                    } else {
                        None
                    },
                    measures: Measures {
                        time: self.time,
                        collision: Some(r.sensors.collision_value()),
                        compass: Some(r.sensors.compass_value()),
                        ground: Some(r.sensors.ground_value()),
                        ir: r.ir_readings(|_| true),
                        beacons: if p.beacon_sensor {
                            r.beacon_readings(|_| true)
                        } else {
                            Vec::new()
                        },
                        gps: p.gps.then(|| r.gps_reading()),
                        line: r.sensors.line_value(),
                        messages: Vec::new(),
                        score: None,
                        leds: r.leds,
                        buttons,
                    },
                }
            })
            .collect()
    }
}
