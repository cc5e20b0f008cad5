//! Stage 8, UpdateState (`physics.md` §2.8, §13; `cbsimulator.cpp:1036-1074`,
//! `cbrobot.cpp:571-616, 739-1253`): the time limit, the simulator's state change, then every
//! robot's state machine; in scoring 1–3 the STOPPED → RUNNING transition at Time 0 makes the
//! challenge outputs.
//!
//! Competitive machine, in priority order: RUNNING → REMOVED / STOPPED / FINISHED (EndLed) /
//! RETURNING or FINISHED (ReturningLed); RETURNING → REMOVED / STOPPED / FINISHED (EndLed);
//! STOPPED → the remembered state once the simulator is no longer STOPPED; FINISHED → REMOVED.
//! The other modes only know EndLed → FINISHED.
use ciberpath_proto::{RobotState, Target};

use super::{ScoringMode, SimState, Simulator};
use crate::challenge_outputs;
use crate::geometry::physical_lab;
use crate::robot::Robot;
use crate::scoring::{target_at_pos, visited_all};

impl Simulator {
    /// UpdateState (`cbsimulator.cpp:1036-1074`): time limit, state change, robot machines.
    pub(super) fn update_state(&mut self) {
        let timed = self.params.sim_time > 0;
        if timed && self.params.sim_time <= self.time {
            self.next_state = SimState::Finished;
            if self.state == SimState::Running && self.final_log.is_none() {
                self.final_log = Some(self.log_records(false));
            }
        }
        self.state = self.next_state;
        let mode = self.options.scoring;
        for slot in 0..self.robots.len() {
            let Some(r) = self.robots[slot].as_mut() else {
                continue;
            };
            if !robot_machine(r, mode, self.state, self.time, &self.lab.targets) {
                continue;
            }
            match mode {
                ScoringMode::Control => {
                    r.score.control_path = self.control_loops.get(slot).cloned();
                }
                ScoringMode::Mapping => {
                    let text = challenge_outputs::mapping_out(
                        &physical_lab(&self.lab, self.options.compat),
                        r.center(),
                    );
                    self.challenge_files.push(("mapping.out".to_string(), text));
                }
                ScoringMode::Planning => {
                    // Checked in `new`: the failure cases do not depend on the start.
                    if let Ok(text) = challenge_outputs::planning_out(
                        &physical_lab(&self.lab, self.options.compat),
                        r.center(),
                    ) {
                        self.challenge_files
                            .push(("planning.out".to_string(), text));
                    }
                }
                ScoringMode::Competitive => {}
            }
        }
    }
}

/// Runs the robot's state machine for `mode` (`updateStateCompetitive`, `updateStateControl`,
/// `updateStateMapping`, `updateStatePlanning`). Returns true when the robot went from STOPPED
/// to RUNNING at Time 0 in a non-competitive mode (the moment the reference is computed).
fn robot_machine(
    robot: &mut Robot,
    mode: ScoringMode,
    sim: SimState,
    time: u32,
    targets: &[Target],
) -> bool {
    let competitive = mode == ScoringMode::Competitive;
    match robot.state {
        RobotState::Running => {
            if robot.removed {
                robot.state = RobotState::Removed;
            } else if sim == SimState::Stopped {
                robot.unstopped_state = robot.state;
                robot.state = RobotState::Stopped;
            } else if robot.leds.end {
                robot.state = RobotState::Finished;
            } else if competitive && robot.leds.returning {
                robot.state = if target_at_pos(targets, robot.center()) != -1 && visited_all(robot)
                {
                    RobotState::Returning
                } else {
                    RobotState::Finished
                };
            }
            false
        }
        RobotState::Returning if competitive => {
            if robot.removed {
                robot.state = RobotState::Removed;
            } else if sim == SimState::Stopped {
                robot.unstopped_state = robot.state;
                robot.state = RobotState::Stopped;
            } else if robot.leds.end {
                robot.state = RobotState::Finished;
            }
            false
        }
        RobotState::Stopped => {
            if robot.removed {
                robot.state = RobotState::Removed;
            } else if sim != SimState::Stopped {
                robot.state = robot.unstopped_state;
            }
            !competitive && robot.state == RobotState::Running && time == 0
        }
        RobotState::Finished => {
            if robot.removed {
                robot.state = RobotState::Removed;
            }
            false
        }
        _ => false,
    }
}
