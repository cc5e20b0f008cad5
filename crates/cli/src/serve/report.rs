//! What `serve` tells the person running it, on stderr: how the run started (autostart or a
//! viewer's Start, and who had registered), how it ended (SimTime, every robot finished, or
//! Ctrl-C), one line per robot with its outcome, and whether the server keeps running.
//!
//! The texts are built here from plain values, so they are tested without a socket; the server
//! prints them. Scores are explained as the scorer of `--scoring` counts them (`protocol.md` §4):
//! the competitive score is a penalty (lower is better), the control score counts loop cells
//! (higher is better), and mapping and planning only count penalties, their real grade being the
//! agent's files compared with `mapping.out` / `planning.out`.
use std::io::Write;
use std::net::SocketAddr;

use ciberpath_sim::ScoringMode;

use crate::outcome::{RobotResult, RunOutcome};

/// Printed before every line of the server's own messages.
pub const PREFIX: &str = "ciberpath serve:";

/// Prints one line for the person on stderr. A closed stderr (`serve 2>&1 | head`) is no reason
/// to stop serving, so a failed write is ignored (where `eprintln!` would panic).
pub fn tell(line: &str) {
    let _ = writeln!(std::io::stderr().lock(), "{line}");
}

/// What started the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StartCause {
    /// `--autostart N` once N robots had registered.
    Autostart(usize),
    /// A viewer sent `<Start/>`.
    Viewer,
}

/// Why the run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EndCause {
    /// The time limit (SimTime) was reached.
    SimTime,
    /// Every registered robot finished (or was removed).
    AllFinished,
    /// Ctrl-C (or another termination signal) stopped the server.
    Interrupted,
}

/// The line printed after the listening address: what the server waits for.
pub fn waiting_line(autostart: Option<usize>, positions: usize) -> String {
    let places = plural(positions, "grid position");
    match autostart {
        Some(n) => format!(
            "{PREFIX} waiting for robots ({places}); the run starts when {} registered (--autostart {n})",
            plural_verb(n, "robot has", "robots have")
        ),
        None => format!(
            "{PREFIX} waiting for robots ({places}); the run starts at a viewer's Start \
             (or give --autostart N to start once N robots have registered)"
        ),
    }
}

/// The line printed when the run starts: how, and which robots are in it (`(id, name)`).
pub fn start_line(cause: StartCause, robots: &[(u32, String)]) -> String {
    let how = match cause {
        StartCause::Autostart(n) => format!("by --autostart {n}"),
        StartCause::Viewer => "by a viewer's Start".to_string(),
    };
    let who = if robots.is_empty() {
        "no robot registered".to_string()
    } else {
        let names: Vec<String> = robots
            .iter()
            .map(|(id, name)| format!("{id} {name:?}"))
            .collect();
        format!(
            "{} registered: {}",
            plural(robots.len(), "robot"),
            names.join(", ")
        )
    };
    format!("{PREFIX} run started {how}, {who}")
}

/// The lines printed when the run ends (or the server stops before it `started`): why, then one
/// line per robot.
pub fn end_lines(
    cause: EndCause,
    outcome: &RunOutcome,
    scoring: ScoringMode,
    started: bool,
) -> Vec<String> {
    let why = match cause {
        EndCause::SimTime => "SimTime reached".to_string(),
        EndCause::AllFinished if outcome.robots.iter().any(|r| r.state == "Removed") => {
            "every robot finished or was removed".to_string()
        }
        EndCause::AllFinished => "every robot finished".to_string(),
        EndCause::Interrupted => "interrupted (Ctrl-C or kill)".to_string(),
    };
    let what = if started {
        "run ended"
    } else {
        "stopped before the run started,"
    };
    let mut lines = vec![format!("{PREFIX} {what} at cycle {}: {why}", outcome.time)];
    if outcome.robots.is_empty() {
        lines.push(format!("{PREFIX}   no robot had registered"));
    }
    lines.extend(
        outcome
            .robots
            .iter()
            .map(|robot| robot_line(robot, scoring)),
    );
    lines
}

/// One robot's outcome: id, name, state, cycles, the score with its meaning, collisions.
pub fn robot_line(robot: &RobotResult, scoring: ScoringMode) -> String {
    format!(
        "{PREFIX}   robot {} {:?}: {}, {} cycles, {}, {}",
        robot.id,
        robot.name,
        robot.state,
        robot.cycles,
        score_words(scoring, robot.score),
        plural(usize::try_from(robot.collisions).unwrap_or(0), "collision"),
    )
}

/// A score with what it counts under `scoring`.
pub fn score_words(scoring: ScoringMode, score: i64) -> String {
    match scoring {
        ScoringMode::Competitive => crate::human::competitive_score(score),
        ScoringMode::Control => format!(
            "score {score} (control: 10 points per cell of the reference loop, less collision \
             penalties; higher is better)"
        ),
        ScoringMode::Mapping => format!(
            "score {score} (penalties only, lower is better; the map is graded against mapping.out)"
        ),
        ScoringMode::Planning => format!(
            "score {score} (penalties only, lower is better; the plan is graded against planning.out)"
        ),
        ScoringMode::LineControl2022 | ScoringMode::LineControl2023 => format!(
            "score {score} (line control: 10 points per point of the reference loop, less 10 per \
             cycle off it and the collision penalties; higher is better)"
        ),
        ScoringMode::LineMapping | ScoringMode::LinePlanning => format!(
            "score {score} (10 per cycle off the lines, lower is better; graded against {})",
            if scoring == ScoringMode::LineMapping {
                "mapping.out"
            } else {
                "planning.out"
            }
        ),
    }
}

/// The line printed when the run has ended and the server (process `pid`) keeps running.
pub fn still_serving_line(addr: Option<SocketAddr>, pid: u32) -> String {
    let on = addr.map_or_else(String::new, |a| format!(" on {a}"));
    format!(
        "{PREFIX} still serving{on} (agents and viewers see the final state): stop it with \
         Ctrl-C (or kill {pid}), or give --exit-on-finish to end serve with the run"
    )
}

/// The line printed at the end when `--log` was asked for but no robot ever registered (the log
/// opens at the first registration, as the original's).
pub fn no_log_line(path: &std::path::Path) -> String {
    format!(
        "{PREFIX} --log {}: not written, no robot registered",
        path.display()
    )
}

fn plural(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

fn plural_verb(n: usize, one: &str, many: &str) -> String {
    if n == 1 {
        format!("1 {one}")
    } else {
        format!("{n} {many}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn robot(id: u32, name: &str, state: &str, score: i64, collisions: i64) -> RobotResult {
        RobotResult {
            id,
            name: name.into(),
            state: state.into(),
            score,
            collisions,
            cycles: 1724,
            visiting_led_cycle: None,
            returning_led_cycle: None,
            end_led_cycle: Some(1724),
            final_pose: [25.0, 5.0, 0.0],
            distance: 60.0,
        }
    }

    fn outcome(robots: Vec<RobotResult>) -> RunOutcome {
        RunOutcome {
            lab: "built-in default maze".into(),
            seed: 1,
            time: 1724,
            robots,
        }
    }

    #[test]
    fn the_start_says_how_and_who() {
        assert_eq!(
            start_line(StartCause::Autostart(1), &[(1, "ciberpath".into())]),
            "ciberpath serve: run started by --autostart 1, 1 robot registered: 1 \"ciberpath\""
        );
        assert_eq!(
            start_line(StartCause::Viewer, &[(1, "a".into()), (3, "b".into())]),
            "ciberpath serve: run started by a viewer's Start, 2 robots registered: 1 \"a\", 3 \"b\""
        );
        assert!(start_line(StartCause::Viewer, &[]).ends_with("no robot registered"));
    }

    #[test]
    fn the_end_gives_the_reason_and_one_line_per_robot_with_the_score_explained() {
        let lines = end_lines(
            EndCause::AllFinished,
            &outcome(vec![robot(1, "ciberpath", "Finished", 0, 0)]),
            ScoringMode::Competitive,
            true,
        );
        assert_eq!(
            lines,
            [
                "ciberpath serve: run ended at cycle 1724: every robot finished",
                "ciberpath serve:   robot 1 \"ciberpath\": Finished, 1724 cycles, score 0 \
                 (penalty: lower is better), 0 collisions",
            ]
        );
        let lines = end_lines(
            EndCause::Interrupted,
            &outcome(vec![]),
            ScoringMode::Competitive,
            false,
        );
        assert_eq!(
            lines[0],
            "ciberpath serve: stopped before the run started, at cycle 1724: interrupted (Ctrl-C \
             or kill)"
        );
        assert!(lines[1].contains("no robot had registered"), "{lines:?}");
        let removed = end_lines(
            EndCause::AllFinished,
            &outcome(vec![robot(1, "a", "Removed", 200, 1)]),
            ScoringMode::Competitive,
            true,
        );
        assert!(removed[0].ends_with("every robot finished or was removed"));
        assert!(removed[1].ends_with("1 collision"), "{removed:?}");
    }

    #[test]
    fn each_scorer_says_what_its_score_counts() {
        assert!(score_words(ScoringMode::Control, 30).contains("higher is better"));
        assert!(score_words(ScoringMode::Mapping, 0).contains("mapping.out"));
        assert!(score_words(ScoringMode::Planning, 0).contains("planning.out"));
        assert!(score_words(ScoringMode::Competitive, 200).contains("lower is better"));
    }

    #[test]
    fn waiting_and_still_serving_say_what_to_do() {
        assert!(waiting_line(Some(2), 5).contains("when 2 robots have registered"));
        assert!(waiting_line(None, 1).contains("a viewer's Start"));
        assert!(waiting_line(None, 1).contains("1 grid position)"));
        let still = still_serving_line(Some(SocketAddr::from(([127, 0, 0, 1], 6000))), 4242);
        assert!(still.contains("still serving on 127.0.0.1:6000"), "{still}");
        assert!(still.contains("Ctrl-C (or kill 4242)") && still.contains("--exit-on-finish"));
    }
}
