//! The agent's cycle, one pure function: [`Agent::tick`] takes the Measures of a cycle and
//! returns the Actions for the next one. No sockets, no clock, no access to the simulator.
//!
//! ```text
//! Measures → estimate (motor-model predict · compass / IR-wall update) → Pose
//!          → map (IR → wall observations, never overwriting a known wall) → GridMap
//!          → mission (the four states of the design) → path
//!          → plan (the path's first straight run as Rotate / Move commands)
//!          → control (P loops on heading and distance) → Actions
//! ```
//!
//! Timing (`physics.md` §2): the Actions sent after Measures t are applied in cycle t+1, so at
//! each tick the filter first predicts one cycle (or as many as the Time advanced, when Measures
//! were missed) with the command sent before, then fuses this cycle's readings.
use ciberpath_proto::{Actions, Measures};

use crate::control::{control, Command, ControlParams, Wheels};
use crate::estimate::{is_running, Estimate, Estimator, FilterParams};
use crate::ir_model::Pose;
use crate::map::{to_path_text, tour, Cell, Dir, GridMap, MapUpdate};
use crate::mission::{Decision, Led, Mission, MissionOptions, State};
use crate::perception::{nearest_dir, perceive};

/// Radius of the arcs on which corners are taken (the distance from a cell centre to its wall
/// faces, so the arc is centred on the inner corner).
const CORNER_RADIUS: f64 = 0.9;
/// How far before the end of a run (lab units) the next decision is taken.
const DECIDE_AHEAD: f64 = 0.45;

/// Everything tunable about the agent, in one place.
#[derive(Debug, Clone, PartialEq)]
pub struct AgentConfig {
    /// The Kalman filter.
    pub filter: FilterParams,
    /// The motion controller.
    pub control: ControlParams,
    /// The mission.
    pub mission: MissionOptions,
    /// IR sensor rim angles in degrees, as registered with the simulator.
    pub ir_angles_deg: [f64; 4],
    /// A map known in advance (challenge 1): planned on directly, not re-learnt.
    pub known_map: Option<GridMap>,
    /// Use the GPS when the Measures carry it (challenges 1 and 2): position + unknown constant
    /// offset, the offset learnt against the filter's own estimate.
    pub use_gps: bool,
    /// σ assumed for the GPS, lab units.
    pub gps_sigma: f64,
    /// Lateral position σ (lab units) above which the robot slows down, to half speed at twice
    /// this.
    pub caution_from: f64,
}

impl Default for AgentConfig {
    fn default() -> Self {
        AgentConfig {
            filter: FilterParams::default(),
            control: ControlParams::default(),
            mission: MissionOptions::default(),
            ir_angles_deg: [0.0, 60.0, -60.0, 180.0],
            known_map: None,
            use_gps: false,
            gps_sigma: 0.5,
            caution_from: 0.04,
        }
    }
}

/// What the agent is doing, for reports and tests.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Status {
    /// Mission state.
    pub state: State,
    /// The estimated pose (agent frame), once initialised.
    pub pose: Option<Pose>,
    /// Cycle of the last Measures.
    pub time: u32,
    /// The cycle at which the token was first seen.
    pub token_found_cycle: Option<u32>,
    /// The cycle at which the return path was proven (or accepted).
    pub proven_cycle: Option<u32>,
    /// The cycle at which ReturningLed was switched on.
    pub returning_cycle: Option<u32>,
    /// The cycle at which EndLed was switched on.
    pub end_cycle: Option<u32>,
    /// Turns made to look at a side that could not be told from where the robot was.
    pub looks: u32,
    /// Decisions taken by the mission.
    pub decisions: u32,
}

/// The agent.
#[derive(Debug, Clone)]
pub struct Agent {
    config: AgentConfig,
    angles: [f64; 4],
    estimator: Estimator,
    map: GridMap,
    mission: Mission,
    /// The last powers sent, clamped.
    sent: Wheels,
    commands: Vec<Command>,
    /// A decision taken on the approach to a cell, to apply on arrival.
    pending: Option<(Cell, Decision)>,
    /// How often the robot turned to look at an unknown side of a cell.
    looks: std::collections::BTreeMap<(Cell, Dir), u32>,
    leds: ciberpath_proto::Leds,
    status: Status,
}

impl Agent {
    /// A fresh agent, at the start cell, knowing nothing.
    pub fn new(config: AgentConfig) -> Agent {
        let angles = config.ir_angles_deg.map(f64::to_radians);
        let mission = Mission::new(config.mission);
        let map = config.known_map.clone().unwrap_or_default();
        let gps_sigma = config.use_gps.then_some(config.gps_sigma);
        let estimator = Estimator::new(config.filter.clone(), angles, gps_sigma);
        Agent {
            config,
            angles,
            estimator,
            map,
            mission,
            sent: Wheels::STOP,
            commands: Vec::new(),
            pending: None,
            looks: std::collections::BTreeMap::new(),
            leds: ciberpath_proto::Leds::default(),
            status: Status {
                state: State::Exploring,
                pose: None,
                time: 0,
                token_found_cycle: None,
                proven_cycle: None,
                returning_cycle: None,
                end_cycle: None,
                looks: 0,
                decisions: 0,
            },
        }
    }

    /// The map so far.
    pub fn map(&self) -> &GridMap {
        &self.map
    }

    /// The mission.
    pub fn mission(&self) -> &Mission {
        &self.mission
    }

    /// Progress figures.
    pub fn status(&self) -> Status {
        self.status
    }

    /// Whether the mission is over (EndLed asked for).
    pub fn finished(&self) -> bool {
        self.status.state == State::Done
    }

    /// The map file text (27 × 55, `protocol.md` §4.3) with the return path marked.
    pub fn map_text(&self) -> String {
        self.map.to_map_text(self.mission.return_path())
    }

    /// The path file text (`protocol.md` §4.5): start → token → start along the return path.
    pub fn path_text(&self) -> String {
        to_path_text(&tour(self.mission.return_path()))
    }

    /// One cycle: Measures in, Actions out.
    pub fn tick(&mut self, measures: &Measures) -> Actions {
        self.status.time = measures.time;
        let readings = ir_readings(measures);
        let estimate = self
            .estimator
            .estimate(measures, &readings, self.sent, &self.map);
        if estimate.walls_fused {
            self.status.pose = Some(estimate.pose);
        }
        if !is_running(measures) || self.finished() {
            return self.actions(Wheels::STOP);
        }
        let sighting = perceive(
            &self.map,
            estimate.pose,
            &self.angles,
            &readings,
            measures,
            self.config.known_map.is_none(),
        );
        let update = self.map.update(&sighting);
        self.react(&update, estimate.pose, measures.time);
        let wheels = self.drive(&estimate, measures);
        self.actions(wheels)
    }

    /// The answer to the map update: after a collision, back off to the cell's centre before
    /// deciding again (a decision waiting for an arrival no longer holds); on the token just
    /// found, stop on its centre so the visit registers there.
    fn react(&mut self, update: &MapUpdate, pose: Pose, time: u32) {
        if let Some(bump) = update.bump {
            self.pending = None;
            let (cx, cy) = bump.cell.centre();
            self.commands = vec![Command::Move {
                target: [cx, cy],
                heading: dir_heading(bump.ahead),
                stop_at_target: true,
            }];
        }
        if let Some(cell) = update.token_found {
            self.status.token_found_cycle = Some(time);
            let (x, y) = cell.centre();
            self.commands = vec![Command::Move {
                target: [x, y],
                heading: dir_heading(nearest_dir(pose.theta)),
                stop_at_target: true,
            }];
        }
    }

    /// Runs the current command; when it is done, the next; when none is left, asks the mission.
    fn drive(&mut self, estimate: &Estimate, measures: &Measures) -> Wheels {
        let (pose, outputs) = (estimate.pose, estimate.motor_outputs);
        let params = self.cautious_control(estimate.sigma_across);
        for _ in 0..4 {
            if self.commands.is_empty() {
                let here = Cell::containing(pose.x, pose.y);
                match self.pending.take() {
                    Some((cell, decision)) if Some(cell) == here => {
                        self.apply(decision, measures.time)
                    }
                    _ => self.decide(pose, measures),
                }
            }
            let Some(command) = self.commands.first().copied() else {
                return Wheels::STOP;
            };
            if command == Command::Stop {
                // A hold lasts one whole cycle, so what was decided with it (an LED) is sent
                // while the robot stands still.
                self.commands.remove(0);
                return Wheels::STOP;
            }
            if let Command::Move {
                target,
                heading,
                stop_at_target: true,
            } = command
            {
                if self.commands.len() == 1 && self.pending.is_none() {
                    self.decide_ahead(target, heading, pose, measures);
                }
            }
            let Some(command) = self.commands.first().copied() else {
                return Wheels::STOP;
            };
            let out = control(&command, pose, outputs, &params);
            if !out.done {
                return out.wheels();
            }
            self.commands.remove(0);
            if self.commands.is_empty() && self.finished() {
                return Wheels::STOP;
            }
        }
        Wheels::STOP
    }

    /// The control parameters for this cycle: where no wall has been measured for a while (an
    /// open field), the position uncertainty grows and the robot slows down, since the lateral
    /// drift from the heading error then grows with the speed (the motor noise that perturbs the
    /// heading is proportional to the output, physics.md §3.2, while the compass corrects it at
    /// a fixed rate per cycle).
    ///
    /// Only the lateral uncertainty `sigma_across` counts: along the run it does not steer the
    /// robot into a wall.
    fn cautious_control(&self, sigma_across: f64) -> ControlParams {
        let mut params = self.config.control.clone();
        let (calm, wary) = (self.config.caution_from, 2.0 * self.config.caution_from);
        if sigma_across > calm {
            let t = ((sigma_across - calm) / (wary - calm)).min(1.0);
            params.max_power *= 1.0 - 0.5 * t;
        }
        params
    }

    /// On the approach to the end of a run, once that cell's sides are all known, asks the
    /// mission what comes next. When the answer goes straight on (and switches no LED), the run
    /// is extended so the robot does not stop; otherwise the decision waits for the arrival.
    fn decide_ahead(&mut self, target: [f64; 2], heading: f64, pose: Pose, measures: &Measures) {
        let Some(end) = Cell::containing(target[0], target[1]) else {
            return;
        };
        if Cell::containing(pose.x, pose.y) != Some(end) {
            return;
        }
        let (s, c) = heading.sin_cos();
        let remaining = (target[0] - pose.x) * c + (target[1] - pose.y) * s;
        if remaining > DECIDE_AHEAD || !self.map.unknown_sides(end).is_empty() {
            return;
        }
        let dir = nearest_dir(heading);
        let token_seen = self.map.token() == Some(end);
        let decision = self.mission.decide(&self.map, end, dir, token_seen);
        let straight_on = decision.leds.is_empty()
            && decision.path.len() >= 2
            && end.dir_to(decision.path[1]) == Some(dir);
        if straight_on {
            self.apply(decision, measures.time);
        } else {
            self.pending = Some((end, decision));
        }
    }

    fn decide(&mut self, pose: Pose, measures: &Measures) {
        let Some(robot) = Cell::containing(pose.x, pose.y) else {
            return;
        };
        let heading = nearest_dir(pose.theta);
        // Every side of the cell must be known before the mission can choose: turn to face an
        // unknown side (the front sensor tells a wall from a passage best) and look for a few
        // cycles. A side that stays unknown after two looks is left to the mission.
        if let Some(&side) = self.map.unknown_sides(robot).first() {
            let looks = self.looks.entry((robot, side)).or_insert(0);
            if *looks < 2 {
                *looks += 1;
                self.status.looks += 1;
                self.commands = vec![
                    Command::Rotate {
                        heading: dir_heading(side),
                    },
                    Command::Stop,
                    Command::Stop,
                ];
                return;
            }
        }
        let token_seen = self.map.token() == Some(robot);
        let decision = self.mission.decide(&self.map, robot, heading, token_seen);
        self.apply(decision, measures.time);
    }

    /// Takes a mission decision: LEDs, progress figures, and the commands of its first run.
    fn apply(&mut self, decision: Decision, time: u32) {
        self.status.decisions += 1;
        if matches!(
            decision.state,
            State::ReturningToToken | State::ReturningHome | State::Done
        ) && self.status.proven_cycle.is_none()
        {
            self.status.proven_cycle = Some(time);
        }
        self.status.state = decision.state;
        for change in &decision.leds {
            match change.led {
                Led::Visiting => self.leds.visiting = change.on,
                Led::Returning => {
                    self.leds.returning = change.on;
                    if change.on {
                        self.status.returning_cycle.get_or_insert(time);
                    }
                }
                Led::End => {
                    self.leds.end = change.on;
                    if change.on {
                        self.status.end_cycle.get_or_insert(time);
                    }
                }
            }
        }
        self.commands = plan_commands(&decision.path);
        if self.commands.is_empty() {
            // "Stay": hold for this cycle and ask again next time.
            self.commands.push(Command::Stop);
        }
    }

    fn actions(&mut self, wheels: Wheels) -> Actions {
        let max = self.config.control.max_power;
        let (left, right) = (wheels.left.clamp(-max, max), wheels.right.clamp(-max, max));
        self.sent = Wheels { left, right };
        Actions {
            left_motor: Some(left),
            right_motor: Some(right),
            end_led: Some(self.leds.end),
            returning_led: Some(self.leds.returning),
            visiting_led: Some(self.leds.visiting),
            sensor_requests: Vec::new(),
            say: None,
        }
    }
}

/// The whole of `path` (which starts at the robot's cell) as commands: one Move per straight
/// run, the last one stopping on the path's last cell. A quarter turn inside the path is taken as
/// an [`Command::Arc`] of radius [`CORNER_RADIUS`] around the corner of the turning cell, so the
/// robot does not stop there; any other change of direction stops and turns in place.
///
/// The arc is safe in any cell: its centre is the inner corner of the turn (0.9 from the cell
/// centre along both axes, where the wall faces meet), so the robot's centre stays 0.9 from that
/// corner and farther from every other wall face of the cell (`physics.md` §1.3, §1.6).
fn plan_commands(path: &[Cell]) -> Vec<Command> {
    let mut commands = Vec::new();
    let mut i = 0;
    while i + 1 < path.len() {
        let Some(dir) = path[i].dir_to(path[i + 1]) else {
            return commands;
        };
        let mut end = i + 1;
        while end + 1 < path.len() && path[end].dir_to(path[end + 1]) == Some(dir) {
            end += 1;
        }
        let heading = dir_heading(dir);
        let (cx, cy) = path[end].centre();
        let turn = path
            .get(end + 1)
            .and_then(|next| path[end].dir_to(*next))
            .filter(|next| *next == dir.left() || *next == dir.right());
        match turn {
            Some(next) => {
                let (dx, dy) = delta(dir);
                let (nx, ny) = delta(next);
                let r = CORNER_RADIUS;
                commands.push(Command::Move {
                    target: [cx - r * dx, cy - r * dy],
                    heading,
                    stop_at_target: false,
                });
                commands.push(Command::Arc {
                    centre: [cx - r * dx + r * nx, cy - r * dy + r * ny],
                    radius: r,
                    left: next == dir.left(),
                    to_heading: dir_heading(next),
                });
            }
            None => commands.push(Command::Move {
                target: [cx, cy],
                heading,
                stop_at_target: true,
            }),
        }
        i = end;
    }
    commands
}

/// The unit vector (x, y) of a direction.
fn delta(dir: Dir) -> (f64, f64) {
    let (dr, dc) = dir.delta();
    (f64::from(dc), f64::from(dr))
}

fn dir_heading(dir: Dir) -> f64 {
    dir.heading_deg().to_radians()
}

/// This cycle's IR readings by sensor id (`None` for a sensor not reported).
fn ir_readings(measures: &Measures) -> [Option<f64>; 4] {
    let mut out = [None; 4];
    for ir in &measures.ir {
        if let Some(slot) = out.get_mut(ir.id as usize) {
            *slot = Some(ir.value);
        }
    }
    out
}
