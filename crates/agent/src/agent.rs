//! The agent's cycle, one pure function: [`Agent::tick`] takes the Measures of a cycle and
//! returns the Actions for the next one. No sockets, no clock, no access to the simulator.
//!
//! `tick` is the pipeline of the stages, each handing the next a typed value:
//!
//! ```text
//! Measures → estimate   (estimate/)        Estimator::estimate → Estimate (the pose)
//!          → perception (perception/)      perceive            → Sighting (wall readings)
//!          → map        (map/update.rs)    GridMap::update     → MapUpdate
//!          → mission    (decision.rs)      Decider::react/next → Intent (Mission::decide inside)
//!          → plan       (plan/commands.rs) commands_for        → Vec<Command>
//!          → control    (control.rs)       control             → Wheels → Actions
//! ```
//!
//! The last three run in a loop within the cycle ([`Agent::tick`]'s `drive`): when a command is
//! done the next one runs, and when none is left the decision stage is asked again, so that a
//! cycle's powers always come from the command in force. A path on the way back, or through
//! cells with nothing to read, is raced on its racing line instead, once that is computed
//! ([`crate::transit`]).
//!
//! Timing (`physics.md` §2): the Actions sent after Measures t are applied in cycle t+1, so at
//! each tick the filter first predicts one cycle (or as many as the Time advanced, when Measures
//! were missed) with the powers sent before, then fuses this cycle's readings.
use ciberpath_proto::{Actions, Measures};

use crate::control::{backing, control, Command, ControlParams, Wheels, COMMANDS_PER_CYCLE};
use crate::decision::{Decider, Progress};
use crate::estimate::{is_running, Estimate, Estimator, FilterParams};
use crate::ir_model::Pose;
use crate::lap::Lapper;
use crate::map::{to_path_text, tour, Cell, GridMap};
use crate::mission::{Mission, MissionOptions, State};
use crate::perception::{is_backing, nearest_dir, perceive, Learning};
use crate::plan::{cheapest_follow, commands_for, Intent};
use crate::planning::Planning;
use crate::transit::{nothing_to_read, transit_clearance, Step, Transit};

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
    /// Lateral position σ (lab units) above which the robot slows down, to half speed at twice
    /// this.
    pub caution_from: f64,
    /// What the agent plays: the Pathfinder mission, the control challenge's laps, the
    /// mapping challenge's survey or a planning challenge's tour.
    pub assignment: Assignment,
    /// How many targets the lab has (the Reply's `NBeacons`), for the planning challenges.
    pub targets: usize,
    /// Race the paths on the way back, and those with nothing to read, on their racing lines
    /// ([`crate::transit`]).
    pub race_transits: bool,
}

/// What the agent plays.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Assignment {
    /// The Pathfinder mission (the mission and decision stages).
    #[default]
    Pathfinder,
    /// The rmi-2122 control challenge C1: learn the closed loop and lap it until the end
    /// ([`crate::lap`]).
    Laps,
    /// The rmi-2122 mapping challenge C2: map every reachable cell, then EndLed where the robot
    /// is ([`crate::survey`]).
    Survey,
    /// The rmi-2122 planning challenge C3: find every target, prove the shortest closed tour
    /// through them, back to the start, EndLed ([`crate::planning`], [`Planning::touring`]).
    Tour,
    /// The rmi-2122 challenges C4 and C5: C2's survey and C3's tour together
    /// ([`Planning::surveying`]).
    SurveyTour,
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
            caution_from: 0.04,
            assignment: Assignment::Pathfinder,
            targets: 0,
            race_transits: true,
        }
    }
}

impl AgentConfig {
    /// The default configuration with the filter of a simulator that runs with `params`
    /// ([`FilterParams::from_params`]): what `run`, `bench` and `agent` (from the Reply) use.
    pub fn from_params(params: &ciberpath_proto::Params) -> AgentConfig {
        AgentConfig {
            filter: FilterParams::from_params(params),
            ..AgentConfig::default()
        }
    }
}

/// What the agent is doing, for reports and tests.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Status {
    /// The estimated pose (agent frame) of the last cycle whose IR readings were fused (a
    /// collision cycle keeps the one before), once initialised.
    pub pose: Option<Pose>,
    /// Cycle of the last Measures.
    pub time: u32,
    /// The cycle at which the token was first seen.
    pub token_found_cycle: Option<u32>,
    /// The mission's figures: its state, the proven / returning / end cycles, looks and
    /// decisions.
    pub progress: Progress,
}

/// The agent.
#[derive(Debug, Clone)]
pub struct Agent {
    config: AgentConfig,
    /// The IR sensors' rim angles in radians, by id.
    angles: [f64; 4],
    estimator: Estimator,
    map: GridMap,
    decider: Decider,
    /// The commands in force, the first one running.
    commands: Vec<Command>,
    /// The path in force raced on its racing line, when it is one to race.
    transit: Option<Transit>,
    /// The last powers sent, clamped.
    sent: Wheels,
    /// Cycle of the last Measures.
    time: u32,
    /// See [`Status::pose`].
    pose: Option<Pose>,
    token_found_cycle: Option<u32>,
    /// The lap driver, when playing [`Assignment::Laps`] (it replaces the decision stage).
    lap: Option<Lapper>,
}

impl Agent {
    /// A fresh agent, at the start cell, knowing nothing.
    pub fn new(config: AgentConfig) -> Agent {
        let angles = config.ir_angles_deg.map(f64::to_radians);
        Agent {
            angles,
            estimator: Estimator::new(config.filter.clone(), angles, config.use_gps),
            map: config.known_map.clone().unwrap_or_default(),
            decider: match config.assignment {
                Assignment::Survey => Decider::surveying(config.mission),
                Assignment::Tour => {
                    Decider::planning(config.mission, Planning::touring(config.targets))
                }
                Assignment::SurveyTour => {
                    Decider::planning(config.mission, Planning::surveying(config.targets))
                }
                Assignment::Pathfinder | Assignment::Laps => Decider::new(config.mission),
            },
            commands: Vec::new(),
            transit: None,
            sent: Wheels::STOP,
            time: 0,
            pose: None,
            token_found_cycle: None,
            lap: (config.assignment == Assignment::Laps).then(Lapper::new),
            config,
        }
    }

    /// The map so far.
    pub fn map(&self) -> &GridMap {
        &self.map
    }

    /// The mission.
    pub fn mission(&self) -> &Mission {
        self.decider.mission()
    }

    /// Progress figures.
    pub fn status(&self) -> Status {
        Status {
            pose: self.pose,
            time: self.time,
            token_found_cycle: self.token_found_cycle,
            progress: self.decider.progress(),
        }
    }

    /// The command in force (the one the last cycle's powers came from, or the next to run),
    /// for reports.
    pub fn command(&self) -> Option<&Command> {
        match &self.lap {
            Some(lap) => lap.command(),
            None => self.commands.first(),
        }
    }

    /// The lap driver, when playing [`Assignment::Laps`].
    pub fn lap(&self) -> Option<&Lapper> {
        self.lap.as_ref()
    }

    /// Whether the mission is over (EndLed asked for).
    pub fn finished(&self) -> bool {
        self.decider.progress().state == State::Done
    }

    /// The planning mission, when playing [`Assignment::Tour`] or [`Assignment::SurveyTour`].
    pub fn planning(&self) -> Option<&Planning> {
        self.decider.planning_mission()
    }

    /// The map file text (27 × 55, `protocol.md` §4.3): the map only, as `mapping_score.awk`
    /// scores it (in `planning.out`'s frame, with the target digits, for a planning
    /// challenge); the return path is in [`Agent::path_text`].
    pub fn map_text(&self) -> String {
        match self.planning() {
            Some(planning) => planning.map_text(&self.map),
            None => self.map.to_map_text(),
        }
    }

    /// The path file text (`protocol.md` §4.5): start → token → start along the return path,
    /// or the closed tour through every target for a planning challenge.
    pub fn path_text(&self) -> String {
        match self.planning() {
            Some(planning) => planning.path_text(&self.map),
            None => to_path_text(&tour(self.mission().return_path())),
        }
    }

    /// One cycle: Measures in, Actions out. See the module documentation.
    pub fn tick(&mut self, measures: &Measures) -> Actions {
        self.time = measures.time;
        let readings = ir_readings(measures);
        let estimate = self
            .estimator
            .estimate(measures, &readings, self.sent, &self.map);
        if estimate.walls_fused {
            self.pose = Some(estimate.pose);
        }
        // Without a compass, the start beacon gives the start heading while the robot stands on
        // it (`estimate/beacons.rs`): no move before.
        if !is_running(measures) || self.finished() || !self.estimator.heading_settled() {
            return self.actions(Wheels::STOP);
        }
        let learn_walls = self.config.known_map.is_none();
        let sighting = perceive(
            &self.map,
            estimate.pose,
            is_backing(estimate.motor_outputs),
            &self.angles,
            &readings,
            measures,
            match (learn_walls, self.config.assignment) {
                (false, _) => Learning::Off,
                // C1's laps: counted twice, the race's pose error reached 0.110 (official lab,
                // seed 5; 0.092 counting once), for 10 points more on 2 seeds of 5.
                (true, Assignment::Laps) => Learning::Once,
                (true, _) => Learning::StrongTwice,
            },
        );
        let mut update = self.map.update(&sighting);
        if update.token_found.is_some() {
            self.token_found_cycle = Some(measures.time);
        }
        if let Some(planning) = self.decider.planning_mission_mut() {
            // The ground sensor reads a target within 0.5 of its centre: the robot's cell is
            // the target's. No stop on a target: the planning scores count no visit.
            let cell = Cell::containing(estimate.pose.x, estimate.pose.y);
            if let (Some(id), Some(cell)) = (measures.ground.filter(|&g| g >= 0), cell) {
                planning.saw_target(id, cell);
            }
            update.token_found = None;
        }
        if let Some(mut lap) = self.lap.take() {
            let params = self.cautious_control(estimate.sigma_across);
            let wheels = lap.drive(&self.map, &update, &estimate, &params);
            self.lap = Some(lap);
            return self.actions(wheels);
        }
        self.decider.report(measures.leds, sighting.on_target);
        if let Some(intent) = self.decider.react(&update, estimate.pose) {
            self.plan(&intent, &estimate);
        }
        let wheels = self.drive(&estimate);
        self.actions(wheels)
    }

    /// Decision → commands → control, within one cycle: runs the current command; when it is
    /// done, the next; when none is left, takes the decision stage's next intent. On the last run
    /// of the commands, the decision stage may take the next decision ahead.
    fn drive(&mut self, estimate: &Estimate) -> Wheels {
        let pose = estimate.pose;
        let params = self.cautious_control(estimate.sigma_across);
        if let Some(transit) = &mut self.transit {
            match transit.step(estimate, &params, &mut self.commands) {
                Step::Race(wheels) => return wheels,
                Step::Commands => {}
                Step::Over => self.transit = None,
            }
        }
        for _ in 0..COMMANDS_PER_CYCLE {
            if self.commands.is_empty() {
                if let Some(intent) = self.decider.next(&self.map, pose, self.time) {
                    self.plan(&intent, estimate);
                }
            }
            let Some(command) = self.commands.first().copied() else {
                return Wheels::STOP;
            };
            if command == Command::Stop {
                // A hold lasts one whole cycle, braking to a standstill, so what was decided
                // with it (an LED) is sent while the robot stands still.
                self.commands.remove(0);
                return control(&command, pose, estimate.motor_outputs, &params).wheels();
            }
            // The last run of the commands, to a stop: the next decision may be taken ahead,
            // unless the robot is backing to it (the target still behind it).
            if let Command::Move {
                target,
                heading,
                stop_at_target: true,
            } = command
            {
                if self.commands.len() == 1 && !backing(target, heading, pose, &params) {
                    let ahead = self
                        .decider
                        .ahead(&self.map, target, heading, pose, self.time);
                    if let Some(intent) = ahead {
                        self.plan(&intent, estimate);
                    }
                }
            }
            let Some(command) = self.commands.first().copied() else {
                return Wheels::STOP;
            };
            let out = control(&command, pose, estimate.motor_outputs, &params);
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

    /// The plan stage, the only writer of the commands: `intent` replaces the commands in force.
    /// A path out of a dead end is driven by the cheapest manoeuvre from the `estimate`'s pose
    /// and motor outputs ([`cheapest_follow`]).
    fn plan(&mut self, intent: &Intent, estimate: &Estimate) {
        let map = &self.map;
        let visited = |cell| map.is_visited(cell);
        let returning = matches!(
            self.decider.progress().state,
            State::ReturningToToken | State::ReturningHome
        );
        self.transit = match intent {
            Intent::Follow(path)
                if self.config.race_transits && (returning || nothing_to_read(map, path)) =>
            {
                Transit::for_path(
                    path,
                    |cell| !returning && !map.is_visited(cell),
                    transit_clearance(self.config.use_gps),
                )
            }
            _ => None,
        };
        self.commands = match intent {
            Intent::Follow(path) => cheapest_follow(
                path,
                nearest_dir(estimate.pose.theta),
                estimate.pose,
                estimate.motor_outputs,
                &self.config.control,
                visited,
            ),
            _ => commands_for(intent, &visited),
        };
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

    /// The Actions: the powers clamped to the limit (and kept for the next prediction), and the
    /// LEDs the decisions have switched.
    fn actions(&mut self, wheels: Wheels) -> Actions {
        let max = self.config.control.max_power;
        let (left, right) = (wheels.left.clamp(-max, max), wheels.right.clamp(-max, max));
        self.sent = Wheels { left, right };
        let leds = self.decider.leds();
        Actions {
            left_motor: Some(left),
            right_motor: Some(right),
            end_led: Some(leds.end),
            returning_led: Some(leds.returning),
            visiting_led: Some(leds.visiting),
            sensor_requests: Vec::new(),
            say: None,
        }
    }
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

#[cfg(test)]
mod tests {
    use ciberpath_proto::{Buttons, IrReading};

    use super::*;

    fn measures(time: u32, start: bool) -> Measures {
        Measures {
            time,
            compass: Some(0.0),
            collision: Some(false),
            buttons: Buttons { start, stop: false },
            ..Measures::default()
        }
    }

    #[test]
    fn readings_are_placed_by_sensor_id_and_unknown_ids_ignored() {
        let m = Measures {
            ir: vec![
                IrReading { id: 3, value: 1.5 },
                IrReading { id: 0, value: 2.5 },
                IrReading { id: 7, value: 9.0 },
            ],
            ..Measures::default()
        };
        assert_eq!(ir_readings(&m), [Some(2.5), None, None, Some(1.5)]);
    }

    #[test]
    fn before_start_the_agent_stands_still_and_only_estimates() {
        let mut agent = Agent::new(AgentConfig::default());
        let actions = agent.tick(&measures(0, false));
        assert_eq!(
            (actions.left_motor, actions.right_motor),
            (Some(0.0), Some(0.0))
        );
        assert_eq!(actions.end_led, Some(false));
        let status = agent.status();
        assert_eq!((status.time, status.progress.decisions), (0, 0));
        assert!(status.pose.is_some());
    }

    #[test]
    fn once_started_the_agent_looks_at_the_unknown_sides_of_the_start_then_moves() {
        let mut agent = Agent::new(AgentConfig::default());
        agent.tick(&measures(0, false));
        // Nothing seen: the first side looked at is North, a quarter turn left.
        let turn = agent.tick(&measures(1, true));
        let (left, right) = (
            turn.left_motor.unwrap_or_default(),
            turn.right_motor.unwrap_or_default(),
        );
        assert!(right > 0.0 && left < 0.0, "{turn:?}");
        assert!(left.abs() <= 0.15 && right.abs() <= 0.15, "clamped");
        assert_eq!(agent.status().progress.looks, 1);
    }

    #[test]
    fn without_a_compass_the_robot_stands_on_the_start_beacon_until_the_heading_is_settled() {
        use crate::estimate::beacons::START_READINGS;
        use ciberpath_proto::{BeaconReading, BeaconValue};
        let mut agent = Agent::new(AgentConfig::default());
        let unseen = |time: u32| Measures {
            compass: None,
            beacons: vec![BeaconReading {
                id: 0,
                value: BeaconValue::NotVisible,
            }],
            ..measures(time, time > 0)
        };
        let still = |a: &Actions| (a.left_motor, a.right_motor) == (Some(0.0), Some(0.0));
        for time in 0..START_READINGS - 1 {
            assert!(still(&agent.tick(&unseen(time))), "cycle {time}");
            assert_eq!(agent.status().progress.looks, 0, "no decision asked yet");
        }
        // The last NotVisible reading settles it (facing 90°): the mission starts, with a look.
        agent.tick(&unseen(START_READINGS - 1));
        assert_eq!(agent.status().progress.looks, 1);
        let theta = agent.status().pose.map(|p| p.theta);
        assert_eq!(theta, Some(std::f64::consts::FRAC_PI_2));
    }
}
