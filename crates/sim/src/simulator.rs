//! The simulator: states, registration, and one step as the sequence of `physics.md` §2.
//!
//! The caller (the server) drives each cycle in the original's order:
//!
//! 1. [`Simulator::begin_step`], then [`Simulator::apply_actions`] once per action datagram in
//!    arrival order (stage 1, RobotActions);
//! 2. [`Simulator::log_robots`] for the log record (stage 2, only while RUNNING);
//! 3. [`Simulator::register`] per registration (stage 3, CheckIn);
//! 4. [`Simulator::start`], [`Simulator::stop`], [`Simulator::remove_robot`] (stage 4,
//!    ViewCommands);
//! 5. [`Simulator::step`]: if RUNNING, Time += 1, next positions, collisions, commit, sensors,
//!    scores; otherwise sensors only. It then remembers what stages 6 and 7 send and runs stage 8
//!    (UpdateState: time limit, state change, robot state machines);
//! 6. [`Simulator::measures`] per robot (stage 6, SendSensors) and [`Simulator::robot_views`]
//!    (stage 7, UpdateViews): both report the values as they were at send time, before stage 8.
//!
//! Simulator states INIT → STOPPED → RUNNING ⇄ STOPPED → FINISHED (`physics.md` §13). Start,
//! Stop and the first registration set the *next* state, which takes effect in stage 8; the
//! buttons in Measures show that next state.
//!
//! Randomness: the two GPS offsets are the first two `rand()` values of an unseeded program
//! (840.1877…, 394.3829…); the generator is then seeded with [`SimOptions::seed`] (`physics.md`
//! §9, §12). Every draw happens in the order of `physics.md` §12.
use ciberpath_proto::{
    Actions, Beacon, Buttons, Grid, Lab, Leds, LogRobot, Measures, Params, Point, Registration,
    RequestedId, RobotState, RobotView,
};

use crate::challenge_outputs;
use crate::cmath::{degrees, PI};
use crate::collision::{commit, moving_towards, next_centres_overlap};
use crate::error::{ActionError, Error};
use crate::geometry::{distance, WallIndex, ROBOT_RADIUS};
use crate::graph::DistanceFieldCache;
use crate::kinematics::{next_pose, Pose};
use crate::rng::GlibcRand;
use crate::robot::{
    beacon_request, gps_request, ir_request, request_slots, Received, Robot, ScoreState,
    ScoreValue, Stats,
};
use crate::scoring::{
    initial_penalties, update_score_competitive, update_score_control, update_state, ScoreContext,
};
use crate::sensors::{Latencies, Noise, SensorBank, World, DEFAULT_IR_ANGLES};

/// Largest accepted sensor latency, in steps.
pub const MAX_LATENCY: u32 = 100_000;
/// Say messages reach robots whose centre is nearer than this (`MESSAGE_DIST_LIMIT`).
pub const MESSAGE_RANGE: f64 = 8.0;
/// Range of the GPS offsets drawn at start-up: uniform on [0, 1000).
const GPS_OFFSET_RANGE: f64 = 1000.0;

/// The scoring mode, `--scoring 0..3` (`protocol.md` §4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ScoringMode {
    /// 0: competitive (visit targets, return home).
    #[default]
    Competitive,
    /// 1: control (follow the reference loop), C1.
    Control,
    /// 2: mapping (`mapping.out`), C2.
    Mapping,
    /// 3: planning (`planning.out`), C3–C5.
    Planning,
}

/// Options that are not part of the original's parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SimOptions {
    /// Scoring mode.
    pub scoring: ScoringMode,
    /// Seed of the noise generator (`srand` after the GPS offsets are drawn).
    pub seed: u32,
}

impl Default for SimOptions {
    /// Competitive scoring, seed 1.
    fn default() -> SimOptions {
        SimOptions {
            scoring: ScoringMode::Competitive,
            seed: 1,
        }
    }
}

/// Simulator states (`cbsimulator.h:66`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SimState {
    /// Nobody registered yet ("Ready").
    Init,
    /// Waiting for Start.
    Stopped,
    /// Moving.
    Running,
    /// The time limit was reached; nothing moves any more.
    Finished,
}

impl SimState {
    /// The original's name (`cbsimulator.cpp:606-610`).
    pub fn as_str(self) -> &'static str {
        match self {
            SimState::Init => "Ready",
            SimState::Stopped => "Stopped",
            SimState::Running => "Running",
            SimState::Finished => "Finished",
        }
    }
}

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

/// One robot's result at the end of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotOutcome {
    /// Id (grid slot, 1-based).
    pub id: u32,
    /// Name.
    pub name: String,
    /// Current state.
    pub state: RobotState,
    /// Score (the C `unsigned` read as signed, as the score sensor prints it).
    pub score: i64,
    /// Collision edges counted.
    pub collisions: i64,
    /// The last cycle in which it could move (for a finished robot: the cycle it finished).
    pub cycles: u32,
    /// First cycle with VisitingLed on.
    pub visiting_led_cycle: Option<u32>,
    /// First cycle with ReturningLed on.
    pub returning_led_cycle: Option<u32>,
    /// First cycle with EndLed on.
    pub end_led_cycle: Option<u32>,
    /// Final (x, y, heading in degrees).
    pub final_pose: (f64, f64, f64),
    /// Sum of the committed displacement lengths.
    pub distance: f64,
}

/// The CiberRato simulator, deterministic and without I/O.
#[derive(Debug, Clone)]
pub struct Simulator {
    lab: Lab,
    grid: Grid,
    params: Params,
    options: SimOptions,
    walls: WallIndex,
    rng: GlibcRand,
    gps_offset: (f64, f64),
    noise: Noise,
    latencies: Latencies,
    state: SimState,
    next_state: SimState,
    time: u32,
    /// One entry per grid position.
    robots: Vec<Option<Robot>>,
    /// Control scoring: the reference loop from each grid position.
    control_loops: Vec<Vec<(i32, i32)>>,
    reference_files: Vec<(String, String)>,
    /// The buttons of the last step's Measures.
    buttons_sent: Buttons,
    /// The log record written when the time limit ended the run.
    final_log: Option<Vec<LogRobot>>,
    /// Scratch list of the other robots' centres (no allocation per step).
    others: Vec<Point>,
    /// Distance fields shared with other simulators ([`Simulator::share_distance_fields`]).
    distance_fields: Option<DistanceFieldCache>,
}

impl Simulator {
    /// A simulator for `lab`, `grid` and `params` (`physics.md` §15 defaults are the caller's
    /// [`Params::default`]).
    ///
    /// # Errors
    /// [`Error::LatencyTooLarge`]; in control scoring [`Error::NoControlLoop`] when a grid
    /// position has no reference loop; in planning scoring [`Error::Planning`] when
    /// `planning.out` cannot be computed.
    pub fn new(
        lab: Lab,
        grid: Grid,
        params: Params,
        options: SimOptions,
    ) -> Result<Simulator, Error> {
        let latency = |sensor: &'static str, latency: u32| -> Result<usize, Error> {
            if latency > MAX_LATENCY {
                Err(Error::LatencyTooLarge {
                    sensor,
                    latency,
                    max: MAX_LATENCY,
                })
            } else {
                Ok(latency as usize)
            }
        };
        let latencies = Latencies {
            collision: latency("collisionLatency", params.collision_latency)?,
            ground: latency("GroundLatency", params.ground_latency)?,
            compass: latency("CompassLatency", params.compass_latency)?,
            obstacle: latency("ObstacleLatency", params.obstacle_latency)?,
            beacon: latency("BeaconLatency", params.beacon_latency)?,
        };
        let starts: Vec<Point> = grid
            .positions
            .iter()
            .map(|p| Point { x: p.x, y: p.y })
            .collect();
        let mut control_loops = Vec::new();
        if options.scoring == ScoringMode::Control {
            for (i, &start) in starts.iter().enumerate() {
                let path = challenge_outputs::control_loop(&lab, start).map_err(|source| {
                    Error::NoControlLoop {
                        slot: i + 1,
                        source,
                    }
                })?;
                control_loops.push(path);
            }
        }
        if options.scoring == ScoringMode::Planning {
            if let Some(&start) = starts.first() {
                challenge_outputs::planning_out(&lab, start)?;
            }
        }
        let walls = WallIndex::new(&lab);
        let mut startup = GlibcRand::default();
        let gps_offset = (
            startup.uniform(0.0, GPS_OFFSET_RANGE),
            startup.uniform(0.0, GPS_OFFSET_RANGE),
        );
        let noise = Noise {
            compass: params.compass_noise * PI / 180.0,
            beacon: params.beacon_noise * PI / 180.0,
            obstacle: params.obstacle_noise,
            gps_lin: params.gps_lin_noise,
            gps_dir: params.gps_dir_noise,
        };
        let robots = vec![None; grid.positions.len()];
        Ok(Simulator {
            lab,
            grid,
            params,
            options,
            walls,
            rng: GlibcRand::new(options.seed),
            gps_offset,
            noise,
            latencies,
            state: SimState::Init,
            next_state: SimState::Init,
            time: 0,
            robots,
            control_loops,
            reference_files: Vec::new(),
            buttons_sent: Buttons::default(),
            final_log: None,
            others: Vec::new(),
            distance_fields: None,
        })
    }

    /// `srand(seed)` again (the trace seeds just before cycle 1).
    pub fn reseed(&mut self, seed: u32) {
        self.rng = GlibcRand::new(seed);
    }

    /// Share the return score's distance fields (one per lab and start, `physics.md` §13) with
    /// the other simulators holding a clone of `cache`: the first to need a field builds it.
    /// Only worth it when several simulators run the same lab, e.g. one maze with several noise
    /// seeds; the scores are the same either way.
    pub fn share_distance_fields(&mut self, cache: DistanceFieldCache) {
        self.distance_fields = Some(cache);
    }

    /// The lab (with any RobotBeacon beacons added).
    pub fn lab(&self) -> &Lab {
        &self.lab
    }

    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The options.
    pub fn options(&self) -> SimOptions {
        self.options
    }

    /// The current state.
    pub fn state(&self) -> SimState {
        self.state
    }

    /// The state the next stage 8 will switch to (what the buttons show). A registration in INIT
    /// sets it to STOPPED at once, while [`Simulator::state`] changes only at the end of the step.
    pub fn next_state(&self) -> SimState {
        self.next_state
    }

    /// The current cycle (`curCycle`): 0 until the first RUNNING step.
    pub fn time(&self) -> u32 {
        self.time
    }

    /// True when the run is over: FINISHED, or at least one robot registered and every robot
    /// FINISHED or REMOVED.
    pub fn is_over(&self) -> bool {
        if self.state == SimState::Finished {
            return true;
        }
        let mut any = false;
        for r in self.robots.iter().flatten() {
            any = true;
            if !matches!(r.state, RobotState::Finished | RobotState::Removed) {
                return false;
            }
        }
        any
    }

    fn slot(&self, id: u32) -> Option<&Robot> {
        let i = usize::try_from(id).ok()?.checked_sub(1)?;
        self.robots.get(i)?.as_ref()
    }

    fn slot_mut(&mut self, id: u32) -> Option<&mut Robot> {
        let i = usize::try_from(id).ok()?.checked_sub(1)?;
        self.robots.get_mut(i)?.as_mut()
    }

    /// Test and trace hook: the internal state of robot `id` (ground truth included).
    #[doc(hidden)]
    pub fn robot(&self, id: u32) -> Option<&Robot> {
        self.slot(id)
    }

    /// Ground truth pose (x, y, heading in radians) of robot `id`. **For tests and benchmarks
    /// only: never give it to an agent.**
    pub fn true_pose(&self, id: u32) -> Option<(f64, f64, f64)> {
        self.slot(id).map(|r| (r.pose.x, r.pose.y, r.pose.theta))
    }

    /// Test hook: puts robot `id` at a pose (both current and next), as the grid would.
    #[doc(hidden)]
    pub fn place_robot(&mut self, id: u32, x: f64, y: f64, theta: f64) -> bool {
        match self.slot_mut(id) {
            Some(r) => {
                r.pose = Pose { x, y, theta };
                r.next = r.pose;
                true
            }
            None => false,
        }
    }

    /// Test hook: replaces the GPS offsets.
    #[doc(hidden)]
    pub fn set_gps_offset(&mut self, x: f64, y: f64) {
        self.gps_offset = (x, y);
    }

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
            sensors: SensorBank::new(self.latencies, n_beacons),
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

    /// Stage 5 and 8 of one cycle (`cbsimulator.cpp:612-653`).
    pub fn step(&mut self) {
        if self.state == SimState::Running {
            self.time += 1;
            self.next_positions();
            self.check_collisions();
            self.commit();
            self.update_sensors();
            self.update_scores();
        } else {
            self.update_sensors();
        }
        self.remember_sent();
        self.update_state();
    }

    /// NextPositions: every robot that is not REMOVED steps its motors (right, then left) and
    /// proposes a pose — STOPPED and FINISHED ones included.
    fn next_positions(&mut self) {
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

    /// CheckCollisions: reset, walls, then robot pairs.
    fn check_collisions(&mut self) {
        for r in self.robots.iter_mut().flatten() {
            if r.state != RobotState::Removed {
                r.collision_wall = false;
                r.collision_robot = false;
            }
        }
        for r in self.robots.iter_mut().flatten() {
            if r.state == RobotState::Removed {
                continue;
            }
            let next = Point {
                x: r.next.x,
                y: r.next.y,
            };
            if self.walls.wall_distance_below(next, ROBOT_RADIUS) {
                r.collision_wall = true;
            }
        }
        let n = self.robots.len();
        for i in 0..n {
            for j in i + 1..n {
                let (Some(a), Some(b)) = (&self.robots[i], &self.robots[j]) else {
                    continue;
                };
                if a.state == RobotState::Removed || b.state == RobotState::Removed {
                    continue;
                }
                let a_next = Point {
                    x: a.next.x,
                    y: a.next.y,
                };
                let b_next = Point {
                    x: b.next.x,
                    y: b.next.y,
                };
                if !next_centres_overlap(a_next, b_next) {
                    continue;
                }
                let a_hits = moving_towards(a.center(), a.pose.theta, a.vel, b.center());
                let b_hits = moving_towards(b.center(), b.pose.theta, b.vel, a.center());
                if let (true, Some(a)) = (a_hits, self.robots[i].as_mut()) {
                    a.collision_robot = true;
                }
                if let (true, Some(b)) = (b_hits, self.robots[j].as_mut()) {
                    b.collision_robot = true;
                }
            }
        }
    }

    /// Commit: blocked robots keep their pose, colliding ones take only the heading.
    fn commit(&mut self) {
        let time = self.time;
        for r in self.robots.iter_mut().flatten() {
            if r.state == RobotState::Removed {
                continue;
            }
            let blocked = r.blocked();
            let collided = r.collided();
            if !blocked {
                r.stats.last_active_cycle = time;
                if !collided {
                    r.stats.distance += distance(
                        r.center(),
                        Point {
                            x: r.next.x,
                            y: r.next.y,
                        },
                    );
                }
            }
            r.pose = commit(r.pose, r.next, blocked, collided);
        }
    }

    /// UpdateSensors: every robot that is not REMOVED, in slot order.
    fn update_sensors(&mut self) {
        let Simulator {
            lab,
            walls,
            robots,
            rng,
            others,
            noise,
            params,
            gps_offset,
            ..
        } = self;
        let world = World {
            walls,
            targets: &lab.targets,
            beacons: &lab.beacons,
            noise: *noise,
            aperture: params.beacon_aperture,
            gps_offset: *gps_offset,
        };
        for i in 0..robots.len() {
            let Some(r) = &robots[i] else { continue };
            if r.state == RobotState::Removed {
                continue;
            }
            others.clear();
            for (j, other) in robots.iter().enumerate() {
                if let Some(o) = other {
                    if j != i && o.state != RobotState::Removed {
                        others.push(o.center());
                    }
                }
            }
            if let Some(r) = robots[i].as_mut() {
                let collided = r.collided();
                let (pose, angles) = (r.pose, r.ir_angles);
                r.sensors
                    .update(pose, collided, &angles, others, &world, rng);
            }
        }
    }

    /// UpdateScores: control scoring in mode 1, competitive otherwise.
    fn update_scores(&mut self) {
        let ctx = ScoreContext {
            time: self.time,
            sim_time: self.params.sim_time,
            lab: &self.lab,
            wall_penalty: self.params.collision_wall_penalty,
            robot_penalty: self.params.collision_robot_penalty,
            fields: self.distance_fields.as_ref(),
        };
        for r in self.robots.iter_mut().flatten() {
            match self.options.scoring {
                ScoringMode::Control => update_score_control(r, &ctx),
                _ => update_score_competitive(r, &self.lab.targets, &ctx),
            }
        }
    }

    /// What stages 6 and 7 send: the buttons, which robots get Measures, the states viewers see;
    /// also the first cycle each LED was seen on.
    fn remember_sent(&mut self) {
        self.buttons_sent = Buttons {
            start: self.next_state == SimState::Running,
            stop: self.next_state == SimState::Stopped,
        };
        let time = self.time;
        for r in self.robots.iter_mut().flatten() {
            r.sent = r.state != RobotState::Removed;
            r.view_state = r.state;
            let lit = [r.leds.visiting, r.leds.returning, r.leds.end];
            for (first, on) in r.stats.first_lit.iter_mut().zip(lit) {
                if on && first.is_none() {
                    *first = Some(time);
                }
            }
        }
    }

    /// UpdateState (`cbsimulator.cpp:1036-1074`): time limit, state change, robot machines.
    fn update_state(&mut self) {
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
            if !update_state(r, mode, self.state, self.time, &self.lab.targets) {
                continue;
            }
            match mode {
                ScoringMode::Control => {
                    r.score.control_path = self.control_loops.get(slot).cloned();
                }
                ScoringMode::Mapping => {
                    let text = challenge_outputs::mapping_out(&self.lab, r.center());
                    self.reference_files.push(("mapping.out".to_string(), text));
                }
                ScoringMode::Planning => {
                    // Checked in `new`: the failure cases do not depend on the start.
                    if let Ok(text) = challenge_outputs::planning_out(&self.lab, r.center()) {
                        self.reference_files
                            .push(("planning.out".to_string(), text));
                    }
                }
                ScoringMode::Competitive => {}
            }
        }
    }

    /// Stage 6: the Measures robot `id` was sent in the last step, `None` if it is not
    /// registered or got none (REMOVED, or registered after that step).
    pub fn measures(&self, id: u32) -> Option<Measures> {
        let r = self.slot(id)?;
        if !r.sent {
            return None;
        }
        let p = &self.params;
        let available = |requestable: bool, i: usize| !requestable || r.was_requested(i);
        Some(Measures {
            time: self.time,
            collision: available(p.collision_requestable, 0).then(|| r.sensors.collision_value()),
            compass: (p.compass_sensor && available(p.compass_requestable, 2))
                .then(|| r.sensors.compass_value()),
            ground: available(p.ground_requestable, 1).then(|| r.sensors.ground_value()),
            ir: r.ir_readings(|i| available(p.obstacle_requestable, ir_request(i))),
            beacons: if p.beacon_sensor {
                r.beacon_readings(|b| available(p.beacon_requestable, beacon_request(b)))
            } else {
                Vec::new()
            },
            gps: (p.gps && available(false, gps_request())).then(|| r.gps_reading()),
            messages: self.heard_by(r),
            score: p.score_sensor.then(|| r.score_report()),
            leds: r.leds,
            buttons: self.buttons_sent,
        })
    }

    /// The Say messages robot `r` hears: every registered robot within 8.0 (itself included)
    /// that said something this step, in slot order.
    fn heard_by(&self, r: &Robot) -> Vec<ciberpath_proto::HeardMessage> {
        self.robots
            .iter()
            .enumerate()
            .filter_map(|(i, s)| {
                let s = s.as_ref()?;
                (distance(s.center(), r.center()) < MESSAGE_RANGE && !s.say.is_empty()).then(|| {
                    ciberpath_proto::HeardMessage {
                        from: i as u32 + 1,
                        text: s.say.clone(),
                    }
                })
            })
            .collect()
    }

    /// Stage 7: one view per registered robot (REMOVED ones included), as sent in the last step.
    pub fn robot_views(&self) -> Vec<RobotView> {
        self.robots
            .iter()
            .flatten()
            .map(|r| r.view(r.view_state, self.time))
            .collect()
    }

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

    fn log_records(&self, with_actions: bool) -> Vec<LogRobot> {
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
                        messages: Vec::new(),
                        score: None,
                        leds: r.leds,
                        buttons,
                    },
                }
            })
            .collect()
    }

    /// The reference files made at the transition to RUNNING at Time 0 in scoring 2/3:
    /// `("mapping.out" | "planning.out", contents)`, one per robot that started, in slot order
    /// (the original rewrites the file for each). The caller writes them.
    pub fn take_reference_files(&mut self) -> Vec<(String, String)> {
        std::mem::take(&mut self.reference_files)
    }

    /// Every registered robot's result so far, in id order.
    pub fn robot_outcomes(&self) -> Vec<RobotOutcome> {
        self.robots
            .iter()
            .flatten()
            .map(|r| RobotOutcome {
                id: r.id,
                name: r.display_name(),
                state: r.state,
                score: i64::from(r.score.score() as i32),
                collisions: i64::from(r.score.collision_count),
                cycles: r.stats.last_active_cycle,
                visiting_led_cycle: r.stats.first_lit[0],
                returning_led_cycle: r.stats.first_lit[1],
                end_led_cycle: r.stats.first_lit[2],
                final_pose: (r.pose.x, r.pose.y, degrees(r.pose.theta)),
                distance: r.stats.distance,
            })
            .collect()
    }
}
