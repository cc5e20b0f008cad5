//! `ciberpath run`: our simulator and the agent in one process, in lock-step, with the truth
//! recorded beside the agent's belief so the outcome can be judged (return path optimal, pose
//! error, collisions).
//!
//! The loop is the same conversation as over UDP, without the sockets: the simulator's Measures
//! go to [`Agent::tick`], its Actions go back to the simulator, one cycle each. The agent never
//! sees the simulator's state; only this harness does, to grade the run.
use ciberpath_agent::{Agent, AgentConfig};
use ciberpath_proto::{GridPosition, Registration, RequestedId, RobotRegistration};
use ciberpath_sim::{ScoringMode, SimOptions, SimState, Simulator};
use serde::Serialize;

use crate::error::CliError;
use crate::human;
pub use crate::judge::row_col;
use crate::judge::{cell_of, Efficiency, EndReason, Judge};
use crate::scenario::Scenario;
use crate::serve::{Fate, LinkFaults};

mod challenge;
pub use challenge::{
    c1_success, c1_summary, c2_scores, c2_success, c2_summary, challenge_config, judge_our_run,
    picture_verdict, planning_scores, planning_success, planning_summary, record_challenge_run,
    Judged,
};

/// Everything `run --json` prints (see the README for the meaning of each field).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct RunReport {
    /// Where the lab came from.
    pub lab: String,
    /// The simulator's noise seed.
    pub seed: u32,
    /// The token was found, ReturningLed lit there, and EndLed lit back in the start cell before
    /// SimTime.
    pub success: bool,
    /// Cycle of EndLed, else the last cycle.
    pub cycles: u32,
    /// The first cycle in the token's target, from the true pose (the agent tells it then or
    /// a cycle later).
    pub token_found_cycle: Option<u32>,
    /// Cycle at which the return path was proven.
    pub proven_cycle: Option<u32>,
    /// Cycle at which ReturningLed was lit.
    pub returning_cycle: Option<u32>,
    /// Collision edges counted by the simulator.
    pub collisions: i64,
    /// True start cell `[row, col]`, row 0 at the bottom.
    pub start_cell: [i32; 2],
    /// True token cell `[row, col]`.
    pub token_cell: Option<[i32; 2]>,
    /// Cells entered on the way home (from the true trajectory), token first.
    pub return_path_cells: Vec<[i32; 2]>,
    /// True shortest token–start path length, in cell moves.
    pub shortest_cells: Option<usize>,
    /// The way home was a shortest path.
    pub return_optimal: bool,
    /// RMS of the position error (estimate vs truth) over the run.
    pub pose_error_rms: f64,
    /// Largest position error.
    pub pose_error_max: f64,
    /// Largest heading error, degrees.
    pub heading_error_max_deg: f64,
    /// The simulator's competitive score.
    pub score: i64,
    /// The final mission state.
    pub final_state: String,
    /// Turns the agent made to look at a side it could not tell.
    pub looks: u32,
    /// Mission decisions taken.
    pub decisions: u32,
    /// First cycle with VisitingLed on (the simulator's).
    pub visiting_led_cycle: Option<u32>,
    /// First cycle with EndLed on (the simulator's).
    pub end_led_cycle: Option<u32>,
    /// Distance travelled (sum of the committed displacements).
    pub distance: f64,
    /// `[x, y, heading_deg]` at the end.
    pub final_pose: [f64; 3],
    /// `finished` (EndLed) or `sim_time`.
    pub end_reason: EndReason,
    /// Cells moved, to the token, cycles per cell ([`crate::judge`]).
    #[serde(flatten)]
    pub efficiency: Efficiency,
    /// Over a lossy link ([`run_linked`]), the agent's actions lost and applied late (absent
    /// over a perfect link).
    #[serde(flatten)]
    pub link: Option<LinkCounts>,
    /// The map file text written by the agent.
    #[serde(skip)]
    pub map_text: String,
    /// The path file text written by the agent.
    #[serde(skip)]
    pub path_text: String,
    /// How many of the lab's targets the true pose entered (the judge's, for the planning
    /// challenges).
    #[serde(skip)]
    pub targets_visited: usize,
    /// The first cycle at which every target had been entered.
    #[serde(skip)]
    pub all_targets_cycle: Option<u32>,
}

/// What a lossy link did to a run's actions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct LinkCounts {
    /// Actions lost.
    pub actions_dropped: u32,
    /// Actions applied a cycle late.
    pub actions_late: u32,
}

impl RunReport {
    /// The summary `run` prints for people, one line: the verdict, the token (where, when
    /// found), the proof, the way home, collisions, the pose errors and the score with its
    /// meaning; cells as `[row, col]`, absent values in words.
    pub fn summary(&self) -> String {
        let outcome = crate::record::Outcome::of(self);
        let token = match (self.token_cell, self.token_found_cycle) {
            (None, _) => "no token in the lab apart from the start".to_string(),
            (Some(cell), Some(found)) => {
                format!("token at {} found at cycle {found}", human::cell(cell))
            }
            (Some(cell), None) => format!("token at {} never found", human::cell(cell)),
        };
        let proof = match (self.token_found_cycle, self.proven_cycle) {
            (Some(_), Some(cycle)) => format!("shortest way home proven at cycle {cycle}"),
            (Some(_), None) => "shortest way home never proven".to_string(),
            (None, Some(cycle)) => format!("nothing left to explore at cycle {cycle}"),
            (None, None) => "exploring until the end".to_string(),
        };
        let shortest = match (self.token_cell, self.shortest_cells) {
            (_, Some(n)) => format!("shortest {n}"),
            (Some(_), None) => "the token cannot be reached from the start".to_string(),
            (None, None) => format!("shortest {}", human::ABSENT),
        };
        let home = match self.returning_cycle {
            Some(cycle) => format!(
                "return from cycle {cycle}: {} cell moves, {shortest}{}",
                self.return_path_cells.len().saturating_sub(1),
                if self.return_optimal {
                    " (optimal)"
                } else {
                    " (not optimal)"
                }
            ),
            None => format!("no return from the token ({shortest})"),
        };
        format!(
            "{}: {} (final state {}); {token}; {proof}; {home}; collisions {}; pose error max {:.3} rms {:.3}; heading error max {:.1}°; {}",
            self.lab,
            outcome.headline(),
            self.final_state,
            self.collisions,
            self.pose_error_max,
            self.pose_error_rms,
            self.heading_error_max_deg,
            human::competitive_score(self.score),
        )
    }
}

/// The simulator of `scenario` with noise `seed` and `scoring`, sharing the scenario's distance
/// fields: what [`run_linked`] steps.
fn simulator(scenario: &Scenario, seed: u32, scoring: ScoringMode) -> Result<Simulator, CliError> {
    let options = SimOptions {
        scoring,
        seed,
        compat: scenario.compat,
    };
    let mut sim = Simulator::new(
        scenario.lab.clone(),
        scenario.grid.clone(),
        scenario.params.clone(),
        options,
    )?;
    sim.share_distance_fields(scenario.distance_fields.clone());
    Ok(sim)
}

/// Grid position `position` (1-based, the robot's id) of the scenario; one that does not exist
/// is bad input, with the positions there are.
pub fn start_position(scenario: &Scenario, position: u32) -> Result<GridPosition, CliError> {
    let positions = scenario.grid.positions.len();
    position
        .checked_sub(1)
        .and_then(|i| scenario.grid.positions.get(i as usize))
        .copied()
        .ok_or_else(|| {
            let grid = scenario
                .params
                .grid
                .clone()
                .unwrap_or_else(|| "the built-in default grid".into());
            let there = match positions {
                0 => "none".to_string(),
                1 => "only position 1".to_string(),
                n => format!("positions 1 to {n}"),
            };
            CliError::Usage(format!(
                "grid position {position} does not exist: {grid} has {there}"
            ))
        })
}

/// Runs the agent from grid position `position` (1-based, the robot's id) until EndLed or the
/// end of the run.
pub fn run(
    scenario: &Scenario,
    seed: u32,
    position: u32,
    config: AgentConfig,
) -> Result<RunReport, CliError> {
    run_observed(scenario, seed, position, config, |_| {})
}

/// One cycle as an observer of [`run_observed`] sees it.
#[derive(Debug)]
pub struct Observation<'a> {
    /// What the agent received.
    pub measures: &'a ciberpath_proto::Measures,
    /// What it answered.
    pub actions: &'a ciberpath_proto::Actions,
    /// The simulator's true pose `(x, y, heading_rad)` in lab coordinates.
    pub truth: Option<(f64, f64, f64)>,
    /// The agent after the tick (its belief, map and mission).
    pub agent: &'a Agent,
    /// The start position `(x, y)` in lab coordinates: the origin of the agent's frame.
    pub origin: (f64, f64),
}

/// [`run`], calling `observe` once per cycle after the agent's tick (for benchmarks, recordings
/// and pictures).
pub fn run_observed(
    scenario: &Scenario,
    seed: u32,
    position: u32,
    config: AgentConfig,
    observe: impl FnMut(&Observation<'_>),
) -> Result<RunReport, CliError> {
    run_scored(
        scenario,
        seed,
        position,
        config,
        ScoringMode::Competitive,
        observe,
    )
}

/// [`run_observed`] with the simulator scoring by `scoring` (a challenge's mode: the report's
/// `score` is then that mode's, e.g. C1's lap points).
pub fn run_scored(
    scenario: &Scenario,
    seed: u32,
    position: u32,
    config: AgentConfig,
    scoring: ScoringMode,
    observe: impl FnMut(&Observation<'_>),
) -> Result<RunReport, CliError> {
    let link = LinkFaults::NONE;
    run_linked(scenario, seed, position, config, scoring, link, observe)
}

/// [`run_scored`] over a lossy link: the fate of every action the agent answers, from the first,
/// drawn by `link`'s injector as `serve` draws it (`serve --drop-actions P --late-actions P
/// --fault-seed S`): a lost action is never applied, a late one is applied at the start of the
/// next step, before that step's own, which overwrites it; without an action the motors keep
/// their last inputs (`physics.md` §2). The report counts the lost and late actions.
pub fn run_linked(
    scenario: &Scenario,
    seed: u32,
    position: u32,
    config: AgentConfig,
    scoring: ScoringMode,
    link: LinkFaults,
    mut observe: impl FnMut(&Observation<'_>),
) -> Result<RunReport, CliError> {
    let robot = position;
    let start = start_position(scenario, position)?;
    let mut sim = simulator(scenario, seed, scoring)?;
    let registration = Registration::Robot(RobotRegistration {
        id: RequestedId::Slot(robot),
        name: Some("ciberpath".into()),
        ir_angles: config
            .ir_angles_deg
            .iter()
            .enumerate()
            .map(|(i, a)| (i as u32, *a))
            .collect(),
    });
    sim.register(&registration);
    sim.step();
    let mut agent = Agent::new(config);
    let mut faults = link.injector();
    let (mut late, mut dropped_count, mut late_count) = (None, 0, 0);
    let mut started = false;
    let mut errors = ErrorStats::default();
    let mut judge = Judge::new(&scenario.lab, (start.x, start.y));
    while let Some(measures) = sim.measures(robot) {
        let actions = agent.tick(&measures);
        observe(&Observation {
            measures: &measures,
            actions: &actions,
            truth: sim.true_pose(robot),
            agent: &agent,
            origin: (start.x, start.y),
        });
        tracing::trace!(
            time = measures.time,
            truth = ?sim.true_pose(robot),
            belief = ?agent.status().pose,
            state = ?agent.status().progress.state,
            left = ?actions.left_motor,
            right = ?actions.right_motor,
            "cycle"
        );
        if sim.state() == SimState::Running {
            if let (Some(truth), Some(belief)) = (sim.true_pose(robot), agent.status().pose) {
                errors.add(truth, (start.x, start.y), belief);
                judge.observe(sim.time(), truth);
            }
        }
        if agent.finished() && measures.leds.end || sim.state() == SimState::Finished {
            break;
        }
        sim.begin_step();
        // Our own actions are well-formed; a rejection would be a bug worth seeing, and a
        // failure while running (exit 1), not bad input.
        let rejected =
            |e| CliError::Internal(format!("the simulator rejected the agent's actions: {e}"));
        if let Some(late) = late.take() {
            sim.apply_actions(robot, &late).map_err(rejected)?;
        }
        match faults.fate() {
            Fate::OnTime => sim.apply_actions(robot, &actions).map_err(rejected)?,
            Fate::Dropped => dropped_count += 1,
            Fate::Late => {
                late_count += 1;
                late = Some(actions);
            }
        }
        if !started {
            sim.start();
            started = true;
        }
        sim.step();
    }
    let status = agent.status();
    let outcome = sim.robot_outcomes().into_iter().find(|r| r.id == robot);
    let start_cell = judge.start_cell();
    let return_path_cells = judge.return_path(status.progress.returning_cycle);
    let end_cycle = outcome.as_ref().and_then(|o| o.end_led_cycle);
    let final_cell = sim
        .true_pose(robot)
        .map(|(x, y, _)| cell_of(x, y))
        .unwrap_or(start_cell);
    // The mission is done when the robot saw the token, lit ReturningLed there and EndLed back
    // in the start cell. (A robot that finds the token unreachable also ends at home with
    // EndLed, but that is not a success.)
    let success = end_cycle.is_some()
        && final_cell == start_cell
        && status.token_found_cycle.is_some()
        && status.progress.returning_cycle.is_some();
    let return_optimal = judge.is_optimal(success, &return_path_cells);
    let cycles = end_cycle.unwrap_or(sim.time());
    let (targets_visited, all_targets_cycle) = judge.targets_entered();
    Ok(RunReport {
        lab: scenario.lab_source.clone(),
        seed,
        success,
        cycles,
        // The truth's, as for any agent: the agent may tell the token a cycle later.
        token_found_cycle: judge.token_found_cycle(),
        proven_cycle: status.progress.proven_cycle,
        returning_cycle: status.progress.returning_cycle,
        collisions: outcome.as_ref().map(|o| o.collisions).unwrap_or(0),
        start_cell: row_col(start_cell),
        token_cell: judge.token_cell().map(row_col),
        return_path_cells: return_path_cells.into_iter().map(row_col).collect(),
        shortest_cells: judge.shortest_cells(),
        return_optimal,
        pose_error_rms: errors.rms(),
        pose_error_max: errors.max,
        heading_error_max_deg: errors.heading_max_deg,
        score: outcome.as_ref().map(|o| o.score).unwrap_or(0),
        final_state: format!("{:?}", status.progress.state),
        looks: status.progress.looks,
        decisions: status.progress.decisions,
        visiting_led_cycle: outcome.as_ref().and_then(|o| o.visiting_led_cycle),
        end_led_cycle: end_cycle,
        distance: outcome.as_ref().map_or(0.0, |o| o.distance),
        final_pose: outcome.as_ref().map_or([0.0; 3], |o| {
            [o.final_pose.0, o.final_pose.1, o.final_pose.2]
        }),
        end_reason: if end_cycle.is_some() {
            EndReason::Finished
        } else {
            EndReason::SimTime
        },
        efficiency: judge.efficiency(cycles),
        link: link.any().then_some(LinkCounts {
            actions_dropped: dropped_count,
            actions_late: late_count,
        }),
        map_text: agent.map_text(),
        path_text: agent.path_text(),
        targets_visited,
        all_targets_cycle,
    })
}

/// Pose error statistics: the agent's frame has its origin at the start position.
#[derive(Debug, Default)]
struct ErrorStats {
    sum_sq: f64,
    n: u64,
    max: f64,
    heading_max_deg: f64,
}

impl ErrorStats {
    fn add(
        &mut self,
        truth: (f64, f64, f64),
        origin: (f64, f64),
        belief: ciberpath_agent::ir_model::Pose,
    ) {
        let (tx, ty) = (truth.0 - origin.0, truth.1 - origin.1);
        let e = (belief.x - tx).hypot(belief.y - ty);
        self.sum_sq += e * e;
        self.n += 1;
        self.max = self.max.max(e);
        let dh = ciberpath_agent::estimate::wrap(belief.theta - truth.2)
            .abs()
            .to_degrees();
        self.heading_max_deg = self.heading_max_deg.max(dh);
    }

    fn rms(&self) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            (self.sum_sq / self.n as f64).sqrt()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn report(success: bool) -> RunReport {
        RunReport {
            lab: "built-in default maze".into(),
            seed: 1,
            success,
            cycles: 1724,
            token_found_cycle: Some(1522),
            proven_cycle: Some(1527),
            returning_cycle: Some(1530),
            collisions: 0,
            start_cell: [3, 10],
            token_cell: Some([0, 4]),
            return_path_cells: (0..13).map(|i| [0, i]).collect(),
            shortest_cells: Some(12),
            return_optimal: success,
            pose_error_rms: 0.018,
            pose_error_max: 0.068,
            heading_error_max_deg: 2.6,
            score: 0,
            final_state: "Done".into(),
            looks: 0,
            decisions: 10,
            visiting_led_cycle: None,
            end_led_cycle: Some(1724),
            distance: 30.0,
            final_pose: [21.0, 7.0, 90.0],
            end_reason: EndReason::Finished,
            efficiency: Efficiency::default(),
            link: None,
            map_text: String::new(),
            path_text: String::new(),
            targets_visited: 0,
            all_targets_cycle: None,
        }
    }

    #[test]
    fn a_successful_runs_summary_reads_as_words_and_cells() {
        assert_eq!(
            report(true).summary(),
            "built-in default maze: success in 1724 cycles (final state Done); token at [0, 4] \
             found at cycle 1522; shortest way home proven at cycle 1527; return from cycle 1530: \
             12 cell moves, shortest 12 (optimal); collisions 0; pose error max 0.068 rms 0.018; \
             heading error max 2.6°; score 0 (penalty: lower is better)"
        );
    }

    #[test]
    fn a_failed_runs_summary_says_what_never_happened() {
        let mut r = report(false);
        r.cycles = 231;
        r.token_cell = Some([3, 11]);
        r.token_found_cycle = None;
        r.proven_cycle = Some(164);
        r.returning_cycle = None;
        r.return_path_cells.clear();
        r.shortest_cells = None;
        r.score = 200;
        let text = r.summary();
        assert_eq!(
            text,
            "built-in default maze: FAILED after 231 cycles (final state Done); token at [3, 11] \
             never found; nothing left to explore at cycle 164; no return from the token (the \
             token cannot be reached from the start); collisions 0; pose error max 0.068 rms \
             0.018; heading error max 2.6°; score 200 (penalty: lower is better)"
        );
        for debug in ["Some(", "None"] {
            assert!(!text.contains(debug), "{debug} in {text}");
        }
        // Found but never proven: said so, and the shortest length is a number again.
        r.token_found_cycle = Some(900);
        r.proven_cycle = None;
        r.shortest_cells = Some(7);
        let text = r.summary();
        assert!(text.contains("token at [3, 11] found at cycle 900; shortest way home never proven; no return from the token (shortest 7)"), "{text}");
    }
}
