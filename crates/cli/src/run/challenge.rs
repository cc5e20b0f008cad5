//! Our agent's runs at the rmi-2122 challenges (`protocol.md` §3.4, §4.2–4.7): its
//! configuration for each challenge it plays, and the judge's scores, success and one-line
//! summary of a run of it (C1's lap points, C2's map, C3's path, C4's map and path); and the
//! recording of such a run for the pictures ([`record_challenge_run`]): the frames as for the
//! Pathfinder, plus the challenge's layer ([`ChallengeRun`]).
use ciberpath_agent::AgentConfig;
use ciberpath_proto::{Lab, Point};
use ciberpath_sim::challenge_outputs::control_loop;

use super::{run_linked, start_position, RunReport};
use crate::challenge::Challenge;
use crate::error::CliError;
use crate::human;
use crate::judge::challenge::{challenge_scores, ChallengeScores};
use crate::judge::{cell_of, row_col, EndReason};
use crate::record::{path_file_cells, ChallengeRun, Outcome, Recording};
use crate::scenario::Scenario;
use crate::serve::LinkFaults;

/// The judge's verdict on a run of our agent at a challenge ([`judge_our_run`]): the scores of
/// its files (`None` at C1, which scores none) and whether it solved the challenge.
pub type Judged = (Option<ChallengeScores>, bool);

/// The judge's scores of a run of our agent at `challenge` and whether it solved it: C1 scores
/// no file ([`c1_success`]); C2 the map ([`c2_scores`], [`c2_success`]); C3–C5 the path and,
/// C4 and C5, the map ([`planning_scores`], [`planning_success`]). The one judgement `run
/// --challenge` and `bench --challenge` both report.
pub fn judge_our_run(
    challenge: Challenge,
    scenario: &Scenario,
    position: u32,
    report: &RunReport,
) -> Judged {
    match challenge {
        Challenge::C1 => (None, c1_success(report)),
        Challenge::C2 => {
            let scores = c2_scores(scenario, position, report);
            let success = c2_success(report, &scores);
            (Some(scores), success)
        }
        Challenge::C3 | Challenge::C4 | Challenge::C5 => {
            let scores = planning_scores(challenge, scenario, position, report);
            let success = planning_success(challenge, report, &scores);
            (Some(scores), success)
        }
    }
}

/// Whether a run of our agent at the rmi-2122 control challenge C1 solved it: SimTime reached
/// without EndLed (which would have thrown the lap points away) and a positive score.
pub fn c1_success(report: &RunReport) -> bool {
    report.end_reason == EndReason::SimTime && report.end_led_cycle.is_none() && report.score > 0
}

/// The one line `run --challenge c1` prints for people: the lap points (the simulator's mode-1
/// score), the collisions, the cycles, and whether EndLed stayed off.
pub fn c1_summary(report: &RunReport) -> String {
    format!(
        "{}: C1 lap points {} (+10 per loop cell entered in order, less the collision penalties), {} collision{}, {} cycles, {}",
        if c1_success(report) { "done" } else { "failed" },
        report.score,
        report.collisions,
        if report.collisions == 1 { "" } else { "s" },
        report.cycles,
        match report.end_led_cycle {
            Some(cycle) => format!("EndLed lit at cycle {cycle} (the lap points are lost)"),
            None => "EndLed never lit".to_string(),
        }
    )
}

/// Our agent's configuration for an rmi-2122 challenge run of `scenario`: its parameters, the
/// challenge's mission ([`Challenge::agent_config`]), and its number of beacons as the Reply's
/// `NBeacons` would say; `None` for a challenge it does not play (none today).
pub fn challenge_config(challenge: Challenge, scenario: &Scenario) -> Option<AgentConfig> {
    Some(AgentConfig {
        targets: scenario.lab.beacons.len(),
        ..challenge.agent_config(AgentConfig::from_params(&scenario.params))
    })
}

/// The judge's scores of a run of our agent at a planning challenge (C3: the `.path`; C4: the
/// `.map` and the `.path`, both against the `planning.out` of the lab and start,
/// [`challenge_scores`]).
pub fn planning_scores(
    challenge: Challenge,
    scenario: &Scenario,
    position: u32,
    report: &RunReport,
) -> ChallengeScores {
    let start = start_position(scenario, position).map_or((0.0, 0.0), |p| (p.x, p.y));
    challenge_scores(
        challenge,
        &scenario.lab,
        start,
        scenario.compat,
        Some(&report.map_text),
        Some(&report.path_text),
    )
}

/// Whether a run of our agent at a planning challenge solved it in full: EndLed lit in the start
/// cell, every target entered, the path scoring 1 and (C4, C5) the map its maximum.
pub fn planning_success(
    challenge: Challenge,
    report: &RunReport,
    scores: &ChallengeScores,
) -> bool {
    let [x, y, _] = report.final_pose;
    let map_perfect = scores.map_score.is_some() && scores.map_score == scores.map_score_max;
    report.end_reason == EndReason::Finished
        && row_col(cell_of(x, y)) == report.start_cell
        && report.all_targets_cycle.is_some()
        && scores.path_score == Some(1.0)
        && (challenge.map_reference().is_none() || map_perfect)
}

/// The one line `run --challenge c3|c4` prints for people: the path score (and C4's map score
/// of the most), the targets entered, collisions, cycles, and where EndLed was lit.
pub fn planning_summary(
    challenge: Challenge,
    report: &RunReport,
    scores: &ChallengeScores,
) -> String {
    let score = |s: Option<f64>| s.map_or_else(|| human::ABSENT.to_string(), |s| s.to_string());
    let map = match challenge.map_reference() {
        Some(_) => format!(
            "map score {} of {}, ",
            score(scores.map_score),
            score(scores.map_score_max)
        ),
        None => String::new(),
    };
    format!(
        "{}: {} path score {}, {map}{} target{} entered, {}",
        if planning_success(challenge, report, scores) {
            "done"
        } else {
            "failed"
        },
        challenge.official_stem(),
        score(scores.path_score),
        report.targets_visited,
        if report.targets_visited == 1 { "" } else { "s" },
        ending(report)
    )
}

/// The judge's map score of a run of our agent at the mapping challenge C2 (its `.map` against
/// the `mapping.out` of the lab and start, [`challenge_scores`]).
pub fn c2_scores(scenario: &Scenario, position: u32, report: &RunReport) -> ChallengeScores {
    let start = start_position(scenario, position).map_or((0.0, 0.0), |p| (p.x, p.y));
    challenge_scores(
        Challenge::C2,
        &scenario.lab,
        start,
        scenario.compat,
        Some(&report.map_text),
        None,
    )
}

/// Whether a run of our agent at C2 solved it: EndLed lit (wherever: mode 2 finishes the robot on
/// EndLed, `protocol.md` §4.3) and the map scoring the most any map can, as
/// [`crate::judge::challenge::challenge_success`] judges any agent.
pub fn c2_success(report: &RunReport, scores: &ChallengeScores) -> bool {
    report.end_reason == EndReason::Finished
        && scores.map_score.is_some()
        && scores.map_score == scores.map_score_max
}

/// The one line `run --challenge c2` prints for people: the map score of the most, collisions,
/// cycles, and where EndLed was lit.
pub fn c2_summary(report: &RunReport, scores: &ChallengeScores) -> String {
    let score = |s: Option<f64>| s.map_or_else(|| human::ABSENT.to_string(), |s| s.to_string());
    format!(
        "{}: C2 map score {} of {}, {}",
        if c2_success(report, scores) {
            "done"
        } else {
            "failed"
        },
        score(scores.map_score),
        score(scores.map_score_max),
        ending(report)
    )
}

/// The end of the summary lines of the challenges that end with EndLed: `N collisions, N
/// cycles, EndLed lit at cycle N` (or `EndLed never lit`).
fn ending(report: &RunReport) -> String {
    format!(
        "{} collision{}, {} cycles, {}",
        report.collisions,
        if report.collisions == 1 { "" } else { "s" },
        report.cycles,
        match report.end_led_cycle {
            Some(cycle) => format!("EndLed lit at cycle {cycle}"),
            None => "EndLed never lit".to_string(),
        }
    )
}

/// Runs our agent at `challenge` like [`run_linked`] (over `link`) in the challenge's scoring
/// mode, recording every cycle ([`Recording::observe`]) and the challenge's layer: the
/// milestones as they happen ([`ChallengeRun::observe`]), then C1's reference loop
/// (`protocol.md` §4.2; none when the lab has no loop from the start), C3–C5's planned tour (the
/// cells of the `.path` the run wrote) and the cycles of all targets entered and of EndLed. No
/// token is drawn and no return path is kept (the targets are). The run is then judged
/// ([`judge_our_run`]: its scores and success come back with it) and the recording completed
/// with the outcome and verdict (`conclude_recording`).
pub fn record_challenge_run(
    challenge: Challenge,
    scenario: &Scenario,
    seed: u32,
    position: u32,
    config: AgentConfig,
    link: LinkFaults,
) -> Result<(RunReport, Recording, Option<ChallengeScores>, bool), CliError> {
    let start = start_position(scenario, position)?;
    let start_point = Point {
        x: start.x,
        y: start.y,
    };
    let start_cell = row_col(Lab::cell_of(start_point));
    let mut rec = Recording::new(scenario.lab.to_xml(), start_cell, None);
    let mut layer = ChallengeRun::new(challenge.name());
    let scoring = challenge.scoring();
    let report = run_linked(scenario, seed, position, config, scoring, link, |o| {
        rec.observe(o);
        layer.observe(o);
    })?;
    if challenge == Challenge::C1 {
        layer.loop_cells = control_loop(&scenario.lab, start_point, scenario.compat)
            .map(|cells| cells.into_iter().map(row_col).collect())
            .unwrap_or_default();
    }
    if challenge.scores_path() {
        layer.tour = path_file_cells(&report.path_text, start_cell);
        layer.all_targets_cycle = report.all_targets_cycle;
    }
    layer.end_led_cycle = report.end_led_cycle;
    rec.return_path.clear();
    rec.challenge = Some(layer);
    let (scores, success) = judge_our_run(challenge, scenario, position, &report);
    conclude_recording(
        &mut rec,
        challenge,
        scenario,
        &report,
        scores.as_ref(),
        success,
    );
    Ok((report, rec, scores, success))
}

/// Completes a recording of [`record_challenge_run`] once the run is judged: its outcome (the
/// challenge's `success`, the run's cycles, no token milestones) and the verdict the pictures'
/// titles give ([`picture_verdict`]).
fn conclude_recording(
    rec: &mut Recording,
    challenge: Challenge,
    scenario: &Scenario,
    report: &RunReport,
    scores: Option<&ChallengeScores>,
    success: bool,
) {
    rec.outcome = Some(Outcome {
        success,
        cycles: report.cycles,
        token_found_cycle: None,
        proven_cycle: None,
        returning_cycle: None,
        external: false,
    });
    let verdict = picture_verdict(challenge, scenario, report, scores, success);
    if let Some(layer) = &mut rec.challenge {
        layer.verdict = verdict;
    }
}

/// A challenge run's verdict in a title's length: `C1 success: 3730 lap points, 0 collisions,
/// 5000 cycles, no EndLed`; `C4 success: path 1, map 3130 of 3130, 4 of 4 targets, 0
/// collisions, EndLed at cycle 2768` (`scores` are C2's map or C3–C5's planning scores).
pub fn picture_verdict(
    challenge: Challenge,
    scenario: &Scenario,
    report: &RunReport,
    scores: Option<&ChallengeScores>,
    success: bool,
) -> String {
    let score = |s: Option<f64>| s.map_or_else(|| human::ABSENT.to_string(), |s| s.to_string());
    let map =
        |s: &ChallengeScores| format!("map {} of {}", score(s.map_score), score(s.map_score_max));
    let what = match (challenge, scores) {
        (Challenge::C1, _) => format!("{} lap points", report.score),
        (_, None) => format!("score {}", report.score),
        (Challenge::C2, Some(s)) => map(s),
        (_, Some(s)) => {
            let map = match challenge.map_reference() {
                Some(_) => format!(", {}", map(s)),
                None => String::new(),
            };
            format!(
                "path {}{map}, {} of {} targets",
                score(s.path_score),
                report.targets_visited,
                scenario.lab.targets.len()
            )
        }
    };
    let end = match report.end_led_cycle {
        Some(cycle) => format!("EndLed at cycle {cycle}"),
        None => format!("{} cycles, no EndLed", report.cycles),
    };
    format!(
        "{} {}: {what}, {} collision{}, {end}",
        challenge.official_stem(),
        if success { "success" } else { "FAILED" },
        report.collisions,
        if report.collisions == 1 { "" } else { "s" },
    )
}
