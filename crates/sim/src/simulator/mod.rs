//! The simulator: its state, and one cycle as the sequence of `physics.md` §2, one stage per
//! file (each opening with the section it follows).
//!
//! The caller (the server) drives each cycle in the original's order:
//!
//! 1. RobotActions ([`robot_actions`]): [`Simulator::begin_step`], then
//!    [`Simulator::apply_actions`] once per action datagram in arrival order;
//! 2. the log record ([`log`]): [`Simulator::log_robots`] (only while RUNNING);
//! 3. CheckIn ([`check_in`]): [`Simulator::register`] per registration;
//! 4. ViewCommands ([`view_commands`]): [`Simulator::start`], [`Simulator::stop`],
//!    [`Simulator::remove_robot`];
//! 5. [`Simulator::step`]: if RUNNING, Time += 1, then NextPositions ([`next_positions`]),
//!    CheckCollisions ([`check_collisions`]), Commit ([`commit`]), UpdateSensors
//!    ([`update_sensors`]) and UpdateScores ([`update_scores`]); otherwise UpdateSensors only. It
//!    then records what stages 6 and 7 send and runs UpdateState ([`update_state`], stage 8:
//!    time limit, state change, robot state machines);
//! 6. SendSensors ([`send_sensors`]): [`Simulator::measures`] per robot, and UpdateViews
//!    ([`update_views`], stage 7): [`Simulator::robot_views`]. Both report the values as they
//!    were at send time, before stage 8.
//!
//! Simulator states INIT → STOPPED → RUNNING ⇄ STOPPED → FINISHED (`physics.md` §13). Start,
//! Stop and the first registration set the *next* state, which takes effect in stage 8; the
//! buttons in Measures show that next state.
//!
//! Randomness: the two GPS offsets are the first two `rand()` values of an unseeded program
//! (840.1877…, 394.3829…); the generator is then seeded with [`SimOptions::seed`] (`physics.md`
//! §9, §12). Every draw happens in the order of `physics.md` §12.
//!
//! Geometry: the lab's physical walls at [`SimOptions::compat`] (`crate::geometry::solid`; at
//! 2026 floor lines are not obstacles) are what collisions, IR, the control loop, the maze maps
//! and the return score's distance graph see; viewers and logs get the whole lab.
mod check_collisions;
mod check_in;
mod commit;
mod log;
mod next_positions;
mod robot_actions;
mod send_sensors;
mod update_scores;
mod update_sensors;
mod update_state;
mod update_views;
mod view_commands;

use std::borrow::Cow;

use ciberpath_proto::{Buttons, Compat, Grid, Lab, LabCell, LogRobot, Params, Point, RobotState};

pub use crate::scoring::ScoringMode;
pub use check_in::{RefusalReason, RegistrationOutcome};

use crate::challenge_outputs;
use crate::cmath::{degrees, PI};
use crate::error::Error;
use crate::geometry::{physical_lab, WallIndex, Walls};
use crate::graph::DistanceFieldCache;
use crate::rng::GlibcRand;
use crate::robot::Robot;
use crate::sensors::line::LineFloor;
use crate::sensors::{Latencies, Noise, NUM_IR_SENSORS};

/// Largest accepted sensor latency, in steps.
pub const MAX_LATENCY: u32 = 100_000;
/// Say messages reach robots whose centre is nearer than this (`MESSAGE_DIST_LIMIT`).
pub const MESSAGE_RANGE: f64 = 8.0;
/// Walls of this height or lower are left out of the off-line penalty's distance (modes 5, 6).
const OFF_LINE_MIN_HEIGHT: f64 = -1.0;
/// Range of the GPS offsets drawn at start-up: uniform on [0, 1000).
const GPS_OFFSET_RANGE: f64 = 1000.0;

/// Options that are not part of the original's parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SimOptions {
    /// Scoring mode.
    pub scoring: ScoringMode,
    /// Seed of the noise generator (`srand` after the GPS offsets are drawn).
    pub seed: u32,
    /// The version of the original to follow (`upstream-2026.md`): at 2026 the line sensor is
    /// drawn, sent and logged (`upstream-2026.md` §4.3).
    pub compat: Compat,
}

impl Default for SimOptions {
    /// Competitive scoring, seed 1, the 2026 level.
    fn default() -> SimOptions {
        SimOptions {
            scoring: ScoringMode::Competitive,
            seed: 1,
            compat: Compat::default(),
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
    /// Scoring 5 and 6: every wall above height −1, lines included, for the off-line penalty.
    line_walls: Option<Walls>,
    /// The lab without the walls that are not physical at the level, when it has any (as it was
    /// built: the robots' beacons are not added); `None` means the lab itself.
    physical: Option<Lab>,
    /// The line sensor's floor test (`upstream-2026.md` §1.4).
    floor: LineFloor,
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
    control_loops: Vec<Vec<LabCell>>,
    /// The challenge outputs made at the start of a scoring 2/3 run, until taken.
    challenge_files: Vec<(String, String)>,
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
    /// `planning.out` cannot be computed; in the line modes [`Error::NoLineLoop`] /
    /// [`Error::LineMap`] when a grid position has no line loop, map or plan;
    /// [`Error::ScoringNeedsCompat`] for a line mode (4–7) at [`Compat::V2022`].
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
        if options.scoring.since() > options.compat {
            return Err(Error::ScoringNeedsCompat {
                mode: options.scoring,
                since: options.scoring.since(),
                compat: options.compat,
            });
        }
        let physical = match physical_lab(&lab, options.compat) {
            Cow::Owned(physical) => Some(physical),
            Cow::Borrowed(_) => None,
        };
        let solid = physical.as_ref().unwrap_or(&lab);
        let control_loops = reference_loops(&lab, solid, &starts, options.scoring, options.compat)?;
        check_reference_files(&lab, solid, &starts, options.scoring)?;
        let walls = WallIndex::at(&lab, options.compat);
        let line_walls = matches!(
            options.scoring,
            ScoringMode::LineMapping | ScoringMode::LinePlanning
        )
        .then(|| off_line_walls(&lab));
        let floor = LineFloor::new(&lab);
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
            line_true_prob: params.line_sensor_true_prob,
        };
        let robots = vec![None; grid.positions.len()];
        Ok(Simulator {
            lab,
            grid,
            params,
            options,
            walls,
            line_walls,
            physical,
            floor,
            rng: GlibcRand::new(options.seed),
            gps_offset,
            noise,
            latencies,
            state: SimState::Init,
            next_state: SimState::Init,
            time: 0,
            robots,
            control_loops,
            challenge_files: Vec::new(),
            buttons_sent: Buttons::default(),
            final_log: None,
            others: Vec::new(),
            distance_fields: None,
        })
    }

    /// `srand(seed)` again (the trace seeds just before cycle 1).
    pub(crate) fn reseed(&mut self, seed: u32) {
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

    /// The internal state of robot `id` (ground truth included), for the trace and the tests.
    pub(crate) fn robot(&self, id: u32) -> Option<&Robot> {
        self.slot(id)
    }

    /// The value IR sensor `sensor` (0–3) of robot `id` reports now — what its Measures carry
    /// when the sensor is sent — without assembling a Measures: a cheap read for in-process
    /// drivers and benchmarks. `None` for an unknown robot or sensor.
    pub fn ir_value(&self, id: u32, sensor: usize) -> Option<f64> {
        let robot = self.slot(id)?;
        (sensor < NUM_IR_SENSORS).then(|| robot.sensors.ir_value(sensor))
    }

    /// Ground truth pose (x, y, heading in radians) of robot `id`. **For tests and benchmarks
    /// only: never give it to an agent.**
    pub fn true_pose(&self, id: u32) -> Option<(f64, f64, f64)> {
        self.slot(id).map(|r| (r.pose.x, r.pose.y, r.pose.theta))
    }

    /// Test hook: puts robot `id` at a pose (both current and next), as the grid would.
    #[cfg(test)]
    pub(crate) fn place_robot(&mut self, id: u32, x: f64, y: f64, theta: f64) -> bool {
        match self.slot_mut(id) {
            Some(r) => {
                r.pose = crate::kinematics::Pose { x, y, theta };
                r.next = r.pose;
                true
            }
            None => false,
        }
    }

    /// Test hook: replaces the GPS offsets.
    #[cfg(test)]
    pub(crate) fn set_gps_offset(&mut self, x: f64, y: f64) {
        self.gps_offset = (x, y);
    }

    /// Stages 5 and 8 of one cycle (`physics.md` §2, `cbsimulator.cpp:612-653`).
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

    /// The challenge outputs made at the transition to RUNNING at Time 0 in scoring 2/3:
    /// `("mapping.out" | "planning.out", contents)`, one per robot that started, in slot order
    /// (the original rewrites the file for each). The caller writes them.
    pub fn take_reference_files(&mut self) -> Vec<(String, String)> {
        std::mem::take(&mut self.challenge_files)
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

/// The reference loop from every grid position in scoring 1 (in the `solid` walls), 4 and 7
/// (on the whole lab's lines); none otherwise.
fn reference_loops(
    lab: &Lab,
    solid: &Lab,
    starts: &[Point],
    scoring: ScoringMode,
    compat: Compat,
) -> Result<Vec<Vec<LabCell>>, Error> {
    let line_loop = match scoring {
        ScoringMode::Control => {
            return starts
                .iter()
                .enumerate()
                .map(|(i, &start)| {
                    challenge_outputs::control_loop(solid, start, compat).map_err(|source| {
                        Error::NoControlLoop {
                            slot: i + 1,
                            source,
                        }
                    })
                })
                .collect();
        }
        ScoringMode::LineControl2022 => challenge_outputs::line_loop_2022,
        ScoringMode::LineControl2023 => challenge_outputs::line_loop_2023,
        _ => return Ok(Vec::new()),
    };
    starts
        .iter()
        .enumerate()
        .map(|(i, &start)| {
            // A line loop's `(x, y)` lattice indices (1 × 1 cells at mode 4, half-unit nodes at
            // mode 7) as the robot's `control_path` holds them: row = y, col = x.
            line_loop(lab, start)
                .map(|nodes| nodes.iter().map(|&(x, y)| LabCell::new(y, x)).collect())
                .map_err(|source| Error::NoLineLoop {
                    slot: i + 1,
                    source,
                })
        })
        .collect()
}

/// Fails when the run start could not write its reference file: `planning.out` in scoring 3
/// (in the `solid` walls; the failure does not depend on the start), the line `mapping.out` /
/// `planning.out` of scoring 5 / 6 (on the whole lab's lines) from any grid position.
fn check_reference_files(
    lab: &Lab,
    solid: &Lab,
    starts: &[Point],
    scoring: ScoringMode,
) -> Result<(), Error> {
    let line_file = match scoring {
        ScoringMode::Planning => {
            if let Some(&start) = starts.first() {
                challenge_outputs::planning_out(solid, start)?;
            }
            return Ok(());
        }
        ScoringMode::LineMapping => challenge_outputs::line_mapping_out,
        ScoringMode::LinePlanning => challenge_outputs::line_planning_out,
        _ => return Ok(()),
    };
    for (i, &start) in starts.iter().enumerate() {
        line_file(lab, start).map_err(|source| Error::LineMap {
            slot: i + 1,
            source,
        })?;
    }
    Ok(())
}

/// The walls whose outlines the off-line penalty of scoring 5 and 6 measures from
/// (`wallDistanceAboveHeight(p, −1.0)`, `upstream-2026.md` §1.1): the border and every wall
/// higher than −1, floor lines (height 0) included.
fn off_line_walls(lab: &Lab) -> Walls {
    let above = Lab {
        walls: lab
            .walls
            .iter()
            .filter(|w| w.height > OFF_LINE_MIN_HEIGHT)
            .cloned()
            .collect(),
        ..lab.clone()
    };
    Walls::new(&above)
}
