//! One registered robot: pose, motors, LEDs, received flags, sensor requests, Say text, sensors
//! and score bookkeeping (`physics.md` §3, §11, §13; `protocol.md` §1.5–1.7; `cbrobot.cpp`).
//!
//! Sensor request ids, in the order of the original's `sensors` vector (`cbrobot.cpp:50-89`):
//! `Collision`, `Ground`, `Compass`, `IRSensor0..3`, `GPS`, `Beacon0..B−1`. A robot may make at
//! most `NRequestsPerCycle` successful requests per step; once the limit is reached every further
//! request is refused, and unknown ids do not count (`cbrobot.cpp:242-261`).
use ciberpath_proto::{
    Actions, BeaconReading, BeaconValue, GpsReading, IrReading, LabCell, Leds, Point, RobotState,
    RobotView, ScoreReport,
};

use crate::graph::DistanceField;
use crate::kinematics::Pose;
use crate::motor::Motor;
use crate::scoring::return_score;
use crate::sensors::{SensorBank, NUM_IR_SENSORS};
use std::cell::OnceCell;
use std::sync::Arc;

/// Index of `GPS` in the request list.
const GPS_REQUEST: usize = 3 + NUM_IR_SENSORS;
/// Index of `Beacon0` in the request list.
const FIRST_BEACON_REQUEST: usize = GPS_REQUEST + 1;
/// Maximum Say length in UTF-16 units (`QString::length() <= 100`).
pub const MAX_SAY_UNITS: usize = 100;

/// Which actuator fields arrived in this step (`cbrobot.h` `rec*`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Received {
    /// LeftMotor.
    pub left: bool,
    /// RightMotor.
    pub right: bool,
    /// EndLed.
    pub end: bool,
    /// ReturningLed.
    pub returning: bool,
    /// VisitingLed.
    pub visiting: bool,
}

/// Score bookkeeping (`cbrobot.h`): the C fields are `unsigned int`, so arithmetic wraps.
#[derive(Debug, Clone, PartialEq)]
pub struct ScoreState {
    /// `score`; read it with [`ScoreState::score`].
    pub(crate) score: ScoreValue,
    /// `scorePenalties`.
    pub penalties: u32,
    /// `arrivalTime`.
    pub arrival_time: u32,
    /// `startReturningTime`.
    pub start_returning_time: u32,
    /// `returningTime`.
    pub returning_time: u32,
    /// `distAtArrival`: d₀ of the return score.
    pub dist_at_arrival: f64,
    /// `targetVisited`.
    pub visited: Vec<bool>,
    /// `collisionCount`.
    pub collision_count: u32,
    /// `collisionPrevCycle`.
    pub collision_prev: bool,
    /// Control scoring: the reference loop (start cell first), if computed.
    pub control_path: Option<Vec<LabCell>>,
    /// `nextPathInd`.
    pub next_path_index: usize,
    /// `scoreControl`: 10 per loop cell reached.
    pub control_points: i32,
}

impl ScoreState {
    /// The current score (`score`), as the score sensor, the viewers and the log see it.
    pub fn score(&self) -> u32 {
        self.score.get()
    }
}

/// The `score` field. While RETURNING the original recomputes `penalties + ⌊100·d/d₀⌋` every
/// step, d being a shortest-path query; here the step records what the query needs and the
/// value is computed when somebody reads it (at most once per step), so a run nobody watches
/// pays for one query at the end instead of one per cycle. The value read is the same.
#[derive(Debug, Clone)]
pub(crate) enum ScoreValue {
    /// A computed value.
    Known(u32),
    /// A return score waiting for its distance.
    Return(Box<PendingReturn>),
}

/// What a return score `penalties + ⌊100·d/d₀⌋` needs, d being the distance from the start to
/// `at`.
#[derive(Debug, Clone)]
pub(crate) struct PendingReturn {
    pub(crate) penalties: u32,
    pub(crate) at: Point,
    pub(crate) dist_at_arrival: f64,
    pub(crate) field: Arc<DistanceField>,
    pub(crate) value: OnceCell<u32>,
}

impl ScoreValue {
    fn get(&self) -> u32 {
        match self {
            ScoreValue::Known(v) => *v,
            ScoreValue::Return(p) => *p.value.get_or_init(|| {
                p.penalties
                    .wrapping_add(return_score(p.field.distance(p.at), p.dist_at_arrival))
            }),
        }
    }
}

impl PartialEq for ScoreValue {
    fn eq(&self, other: &Self) -> bool {
        self.get() == other.get()
    }
}

/// Per-run statistics that are not part of the original's state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Stats {
    /// First cycle each LED was on: visiting, returning, end.
    pub first_lit: [Option<u32>; 3],
    /// Last cycle in which the commit stage was not blocked.
    pub last_active_cycle: u32,
    /// Sum of the lengths of the committed displacements.
    pub distance: f64,
}

/// A registered robot.
#[derive(Debug, Clone)]
pub struct Robot {
    /// Id = grid slot, 1-based.
    pub id: u32,
    /// Name as registered (`None`: the original shows `(null)`).
    pub name: Option<String>,
    /// Its grid start.
    pub start: Point,
    /// Current pose.
    pub pose: Pose,
    /// Next pose (proposed by the motors).
    pub next: Pose,
    /// `vel`: the last linear velocity.
    pub vel: f64,
    /// Left motor.
    pub left: Motor,
    /// Right motor.
    pub right: Motor,
    /// IR rim angles in radians.
    pub ir_angles: [f64; NUM_IR_SENSORS],
    /// LEDs.
    pub leds: Leds,
    /// Fields received this step.
    pub received: Received,
    /// This step's Say text ("" = nothing said).
    pub say: String,
    /// Requested flags, one per sensor in request-id order.
    pub requested: Vec<bool>,
    /// Successful requests this step.
    pub n_requested: u32,
    /// `collisionWall`.
    pub collision_wall: bool,
    /// `collisionRobot`.
    pub collision_robot: bool,
    /// Robot state.
    pub state: RobotState,
    /// State to return to when the simulator restarts.
    pub unstopped_state: RobotState,
    /// Marked for removal (becomes REMOVED at the end of the step).
    pub removed: bool,
    /// Sensors.
    pub sensors: SensorBank,
    /// Score bookkeeping.
    pub score: ScoreState,
    /// Shortest-path distances from the start, built (or taken from the simulator's
    /// [`DistanceFieldCache`](crate::graph::DistanceFieldCache)) on first use.
    pub distance_field: Option<Arc<DistanceField>>,
    /// Statistics.
    pub stats: Stats,
    /// Whether Measures went to this robot in the last step (not REMOVED at send time).
    pub sent: bool,
    /// The state viewers were shown in the last step (before UpdateState).
    pub view_state: RobotState,
}

impl Robot {
    /// The robot's centre.
    pub fn center(&self) -> Point {
        Point {
            x: self.pose.x,
            y: self.pose.y,
        }
    }

    /// `hasCollide()`.
    pub fn collided(&self) -> bool {
        self.collision_wall || self.collision_robot
    }

    /// `blocked()`: STOPPED or FINISHED robots are not moved.
    pub fn blocked(&self) -> bool {
        matches!(self.state, RobotState::Stopped | RobotState::Finished)
    }

    /// The name as the original prints it.
    pub fn display_name(&self) -> String {
        self.name.clone().unwrap_or_else(|| "(null)".to_string())
    }

    /// Stage 1 reset (`resetReceivedFlags`, `resetRequestedSensors`).
    pub fn begin_step(&mut self) {
        self.received = Received::default();
        self.say.clear();
        self.requested.iter_mut().for_each(|r| *r = false);
        self.n_requested = 0;
    }

    /// Applies the fields of one `<Actions>` datagram (`cbsimulator.cpp:811-828`).
    pub fn apply(&mut self, actions: &Actions, max_requests: u32) {
        if let Some(l) = actions.left_motor {
            self.received.left = true;
            self.left.set_input(l);
        }
        if let Some(r) = actions.right_motor {
            self.received.right = true;
            self.right.set_input(r);
        }
        if let Some(on) = actions.end_led {
            self.received.end = true;
            self.leds.end = on;
        }
        if let Some(on) = actions.returning_led {
            self.received.returning = true;
            self.leds.returning = on;
        }
        if let Some(on) = actions.visiting_led {
            self.received.visiting = true;
            self.leds.visiting = on;
        }
        for name in &actions.sensor_requests {
            self.request(name, max_requests);
        }
        if let Some(text) = &actions.say {
            if text.encode_utf16().count() <= MAX_SAY_UNITS {
                self.say.clone_from(text);
            }
        }
    }

    /// `cbRobot::requestSensor`.
    pub fn request(&mut self, name: &str, max_requests: u32) {
        if self.n_requested == max_requests {
            return;
        }
        if let Some(i) = request_index(name, self.requested.len()) {
            self.requested[i] = true;
            self.n_requested += 1;
        }
    }

    /// Whether sensor `i` (request-id order) was requested this step.
    pub fn was_requested(&self, i: usize) -> bool {
        self.requested.get(i).copied().unwrap_or(false)
    }

    /// The visited mask: one '0'/'1' per target.
    pub fn visited_mask(&self) -> String {
        self.score
            .visited
            .iter()
            .map(|&v| if v { '1' } else { '0' })
            .collect()
    }

    /// The viewer datagram's content (`cbRobot::toXml`) with the given state and time.
    pub fn view(&self, state: RobotState, time: u32) -> RobotView {
        RobotView {
            name: self.display_name(),
            id: self.id,
            time,
            score: i64::from(self.score.score() as i32),
            arrival_time: i64::from(self.score.arrival_time as i32),
            returning_time: i64::from(self.score.returning_time as i32),
            collisions: i64::from(self.score.collision_count as i32),
            collision: self.collided(),
            visited_mask: self.visited_mask(),
            state,
            x: self.pose.x,
            y: self.pose.y,
            dir_deg: self.pose.theta * (180.0 / std::f64::consts::PI),
        }
    }

    /// The `<Score>` element of the score sensor.
    pub fn score_report(&self) -> ScoreReport {
        ScoreReport {
            score: i64::from(self.score.score() as i32),
            arrival_time: i64::from(self.score.arrival_time as i32),
            returning_time: i64::from(self.score.returning_time as i32),
            collisions: i64::from(self.score.collision_count as i32),
            collision: self.collided(),
            visited_mask: self.visited_mask(),
        }
    }

    /// IR readings, all or only the available ones.
    pub fn ir_readings(&self, only: impl Fn(usize) -> bool) -> Vec<IrReading> {
        (0..NUM_IR_SENSORS)
            .filter(|&i| only(i))
            .map(|i| IrReading {
                id: i as u32,
                value: self.sensors.ir_value(i),
            })
            .collect()
    }

    /// Beacon readings, all or only the available ones.
    pub fn beacon_readings(&self, only: impl Fn(usize) -> bool) -> Vec<BeaconReading> {
        (0..self.sensors.beacons.len())
            .filter(|&b| only(b))
            .map(|b| {
                let m = self.sensors.beacon_value(b);
                BeaconReading {
                    id: b as u32,
                    value: if m.visible {
                        BeaconValue::Visible(m.degrees)
                    } else {
                        BeaconValue::NotVisible
                    },
                }
            })
            .collect()
    }

    /// The GPS element (Dir is never sent: `GPSDirOn` is false).
    pub fn gps_reading(&self) -> GpsReading {
        let g = self.sensors.gps_value();
        GpsReading {
            x: g.x,
            y: g.y,
            dir: None,
        }
    }

    /// The actuator fields received this step, as the log's `<Action>` shows them; `None` unless
    /// a motor, EndLed or ReturningLed arrived (`receivedAction()`).
    pub fn received_action(&self) -> Option<Actions> {
        let r = self.received;
        if !(r.returning || r.end || r.left || r.right) {
            return None;
        }
        Some(Actions {
            left_motor: r.left.then_some(self.left.input),
            right_motor: r.right.then_some(self.right.input),
            end_led: r.end.then_some(self.leds.end),
            returning_led: r.returning.then_some(self.leds.returning),
            visiting_led: r.visiting.then_some(self.leds.visiting),
            sensor_requests: Vec::new(),
            say: None,
        })
    }
}

/// Position of `name` in the request-id list of a robot with `n` request slots.
pub fn request_index(name: &str, n: usize) -> Option<usize> {
    let index = match name {
        "Collision" => Some(0),
        "Ground" => Some(1),
        "Compass" => Some(2),
        "GPS" => Some(GPS_REQUEST),
        _ => {
            if let Some(k) = name.strip_prefix("IRSensor") {
                number(k).filter(|&k| k < NUM_IR_SENSORS).map(|k| 3 + k)
            } else if let Some(k) = name.strip_prefix("Beacon") {
                number(k).map(|k| FIRST_BEACON_REQUEST + k)
            } else {
                None
            }
        }
    };
    index.filter(|&i| i < n)
}

/// Request-list index of IR sensor `i`.
pub fn ir_request(i: usize) -> usize {
    3 + i
}

/// Request-list index of beacon `b`.
pub fn beacon_request(b: usize) -> usize {
    FIRST_BEACON_REQUEST + b
}

/// Request-list index of the GPS.
pub fn gps_request() -> usize {
    GPS_REQUEST
}

/// Number of request slots of a robot with `n_beacons` beacon sensors.
pub fn request_slots(n_beacons: usize) -> usize {
    FIRST_BEACON_REQUEST + n_beacons
}

/// `QString::number(i)` inverse: a canonical decimal (no sign, no leading zeros).
fn number(text: &str) -> Option<usize> {
    let canonical = !text.is_empty()
        && text.bytes().all(|b| b.is_ascii_digit())
        && (text == "0" || !text.starts_with('0'));
    if canonical {
        text.parse().ok()
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn request_ids_follow_the_sensor_order() {
        let n = request_slots(2);
        assert_eq!(request_index("Collision", n), Some(0));
        assert_eq!(request_index("Ground", n), Some(1));
        assert_eq!(request_index("Compass", n), Some(2));
        assert_eq!(request_index("IRSensor0", n), Some(3));
        assert_eq!(request_index("IRSensor3", n), Some(6));
        assert_eq!(request_index("IRSensor4", n), None);
        assert_eq!(request_index("GPS", n), Some(7));
        assert_eq!(request_index("Beacon1", n), Some(9));
        assert_eq!(request_index("Beacon2", n), None);
        assert_eq!(request_index("Beacon01", n), None);
        assert_eq!(request_index("compass", n), None);
    }
}
