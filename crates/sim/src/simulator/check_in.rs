//! Stage 3, CheckIn (`physics.md` §2.3, §1.8, §14; `cbsimulator.cpp:536-584, 663-723`):
//! registrations of robots, viewers and panels. A robot takes its grid slot (Id 0: the first
//! free one) with both its current and next pose there; the first registration moves INIT to
//! STOPPED as the next state.
use ciberpath_proto::{Beacon, Leds, Point, Registration, RequestedId, RobotState};

use super::{SimState, Simulator};
use crate::cmath::PI;
use crate::kinematics::Pose;
use crate::robot::{request_slots, Received, Robot, ScoreState, ScoreValue, Stats};
use crate::scoring::initial_penalties;
use crate::sensors::{SensorBank, DEFAULT_IR_ANGLES};

/// Why a robot registration was refused (`protocol.md` §1.4.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RefusalReason {
    /// A RobotBeacon while the lab already has beacons.
    BeaconInLab,
    /// The Id was not a whole number (kept as [`RequestedId::Invalid`]).
    InvalidId,
    /// Id larger than the number of grid positions.
    IdOutOfRange,
    /// Another robot has this Id.
    SlotTaken,
    /// Id 0 (first free slot) and every slot is taken.
    GridFull,
}

/// The answer to a registration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RegistrationOutcome {
    /// A robot was accepted with this id.
    Robot(u32),
    /// A viewer registered (never refused).
    Viewer,
    /// A panel registered.
    Panel,
    /// A robot was refused.
    Refused(RefusalReason),
}

impl Simulator {
    /// Stage 3: one registration (`cbsimulator.cpp:536-584, 663-711`). A viewer, and any robot
    /// registration except a RobotBeacon refused for the lab's beacons, moves INIT to STOPPED
    /// (as the next state), even when the robot is then refused.
    pub fn register(&mut self, registration: &Registration) -> RegistrationOutcome {
        match registration {
            Registration::View => {
                self.leave_init();
                RegistrationOutcome::Viewer
            }
            Registration::Panel => RegistrationOutcome::Panel,
            Registration::Robot(r) => {
                self.register_robot(&r.id, r.name.clone(), &r.ir_angles, None)
            }
            Registration::RobotBeacon(r) => {
                if !self.lab.beacons.is_empty() {
                    return RegistrationOutcome::Refused(RefusalReason::BeaconInLab);
                }
                self.register_robot(&r.id, r.name.clone(), &[], Some(r.height))
            }
        }
    }

    fn leave_init(&mut self) {
        if self.state == SimState::Init {
            self.next_state = SimState::Stopped;
        }
    }

    fn register_robot(
        &mut self,
        id: &RequestedId,
        name: Option<String>,
        ir_angles: &[(u32, f64)],
        beacon_height: Option<f64>,
    ) -> RegistrationOutcome {
        self.leave_init();
        let slot = match id {
            RequestedId::Auto | RequestedId::Slot(0) => {
                match self.robots.iter().position(Option::is_none) {
                    Some(i) => i,
                    None => return RegistrationOutcome::Refused(RefusalReason::GridFull),
                }
            }
            RequestedId::Slot(k) => {
                let i = (*k as usize) - 1;
                match self.robots.get(i) {
                    None => return RegistrationOutcome::Refused(RefusalReason::IdOutOfRange),
                    Some(Some(_)) => return RegistrationOutcome::Refused(RefusalReason::SlotTaken),
                    Some(None) => i,
                }
            }
            RequestedId::Invalid(_) => {
                return RegistrationOutcome::Refused(RefusalReason::InvalidId)
            }
        };
        let Some(position) = self.grid.positions.get(slot) else {
            return RegistrationOutcome::Refused(RefusalReason::IdOutOfRange);
        };
        let pose = Pose {
            x: position.x,
            y: position.y,
            theta: (position.dir_deg * PI) / 180.0,
        };
        let mut angles = DEFAULT_IR_ANGLES;
        for &(i, deg) in ir_angles {
            // Ids ≥ 4 are undefined behaviour in the original; they are ignored here.
            if let Some(a) = angles.get_mut(i as usize) {
                *a = deg / 180.0 * PI;
            }
        }
        let n_beacons = self.lab.beacons.len();
        let n_targets = self.lab.targets.len();
        let id = slot as u32 + 1;
        self.robots[slot] = Some(Robot {
            id,
            name,
            start: Point {
                x: position.x,
                y: position.y,
            },
            pose,
            next: pose,
            vel: 0.0,
            left: Default::default(),
            right: Default::default(),
            ir_angles: angles,
            leds: Leds::default(),
            received: Received::default(),
            say: String::new(),
            requested: vec![false; request_slots(n_beacons)],
            n_requested: 0,
            collision_wall: false,
            collision_robot: false,
            state: RobotState::Stopped,
            unstopped_state: RobotState::Running,
            removed: false,
            sensors: SensorBank::new(self.latencies, n_beacons, self.options.compat),
            score: ScoreState {
                score: ScoreValue::Known(0),
                penalties: initial_penalties(self.options.scoring, n_targets),
                arrival_time: 0,
                start_returning_time: 0,
                returning_time: 0,
                dist_at_arrival: 0.0,
                visited: vec![false; n_targets],
                collision_count: 0,
                collision_prev: false,
                control_path: None,
                next_path_index: 1,
                control_points: 0,
            },
            distance_field: None,
            stats: Stats::default(),
            sent: false,
            view_state: RobotState::Stopped,
        });
        if let Some(height) = beacon_height {
            // `cbBeacon::Center()` is not virtual: the lab sees the beacon part's own centre,
            // which stays (0, 0) (`physics.md` §14).
            self.lab.beacons.push(Beacon {
                position: Point { x: 0.0, y: 0.0 },
                height,
            });
        }
        RegistrationOutcome::Robot(id)
    }
}
