//! The judge's figures of a run at one of the rmi-2122 challenges (`protocol.md` §4.2–4.7),
//! from the simulator's truth and the agent's files, the same for every agent.
//!
//! * **Lap points** (C1): the simulator's own scoring-mode-1 score at the end of the run
//!   (`sim::scoring`: +10 per loop cell entered in order, − CollisionWallPenalty per collision;
//!   EndLed throws the lap points away), taken from the robot's outcome, not recomputed.
//! * **Map score** (C2, C4, C5): the official `mapping_score.awk` score of the agent's `{map}`
//!   file against the reference the simulator writes for the lab and start: `mapping.out` at C2,
//!   the map lines of `planning.out` (target digits, no `I`) at C4 and C5
//!   ([`crate::challenge::MapReference`]). `map_score_max` is the reference's own score, the
//!   most any map can get (10 per character it holds: 3110 for the official C2 lab).
//! * **Path score** (C3, C4, C5): the official `planning_score.awk` score of `{path}` against
//!   `planning.out` (1 is a shortest closed tour through every target).
//! * **Success**, the challenge solved in full: C1 — SimTime reached without EndLed, with a
//!   positive lap score; C2 — EndLed lit and the map scores `map_score_max`; C3 — EndLed lit in
//!   the start cell after every target was entered, path score 1; C4 and C5 — both.
//!
//! A score the challenge does not count is absent, as is a score of a file the agent did not
//! write (or left empty), or one whose reference the lab cannot have (a beacon off a cell
//! centre).
use ciberpath_proto::{Compat, Lab, Point};
use ciberpath_sim::challenge_outputs::{mapping_out, planning_out};
use ciberpath_sim::grading::{self, MAP_LINES};

use super::{written, EndReason, Verdict};
use crate::challenge::{Challenge, MapReference};

/// The official scores of an agent's files at a challenge.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ChallengeScores {
    /// `mapping_score.awk` of the map file against the challenge's reference.
    pub map_score: Option<f64>,
    /// The reference's own score: the best any map can get (present when the challenge scores
    /// a map and the reference exists).
    pub map_score_max: Option<f64>,
    /// `planning_score.awk` of the path file against `planning.out`.
    pub path_score: Option<f64>,
}

/// The scores of `map` and `path` (the files' texts) at `challenge` for a robot starting at
/// `start` of `lab` (module documentation).
pub fn challenge_scores(
    challenge: Challenge,
    lab: &Lab,
    start: (f64, f64),
    compat: Compat,
    map: Option<&str>,
    path: Option<&str>,
) -> ChallengeScores {
    let start = Point {
        x: start.0,
        y: start.1,
    };
    let planning = || planning_out(lab, start).ok();
    let reference = challenge.map_reference().and_then(|kind| match kind {
        MapReference::Mapping => Some(mapping_out(lab, start)),
        MapReference::Planning => planning().map(|text| {
            let lines: Vec<&str> = text.lines().take(MAP_LINES).collect();
            lines.join("\n") + "\n"
        }),
    });
    let map_score = |map: &str| {
        reference
            .as_deref()
            .map(|reference| grading::mapping_score_at(compat, reference, map).score)
    };
    let path_score = written(path)
        .filter(|_| challenge.scores_path())
        .and_then(|path| {
            planning().map(|reference| grading::planning_score_at(compat, &reference, path).score)
        });
    ChallengeScores {
        map_score: written(map).and_then(map_score),
        map_score_max: reference.as_deref().and_then(map_score),
        path_score,
    }
}

/// Whether the run solved `challenge` in full (module documentation).
pub fn challenge_success(
    challenge: Challenge,
    verdict: &Verdict,
    end_reason: EndReason,
    scores: &ChallengeScores,
) -> bool {
    let finished = verdict.end_led_cycle.is_some();
    let toured = finished && verdict.back_at_start && verdict.all_targets_cycle.is_some();
    let map_perfect = scores.map_score.is_some() && scores.map_score == scores.map_score_max;
    let path_perfect = scores.path_score == Some(1.0);
    match challenge {
        Challenge::C1 => end_reason == EndReason::SimTime && !finished && verdict.score > 0,
        Challenge::C2 => finished && map_perfect,
        Challenge::C3 => toured && path_perfect,
        Challenge::C4 | Challenge::C5 => toured && map_perfect && path_perfect,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn official(stem: &str) -> (Lab, (f64, f64)) {
        let name = format!("labs/rmi-2122/{stem}-lab.xml");
        let lab = Lab::parse(&ciberpath_testdata::text(&name), &name).expect("parses");
        (lab, (3.0, 11.0))
    }

    #[test]
    fn the_references_score_their_maximum_and_wrong_characters_cost_fifteen() {
        let (c2, start) = official("C2");
        let reference = ciberpath_testdata::text("golden/sim-outputs/C2-mapping.out");
        let scores = challenge_scores(
            Challenge::C2,
            &c2,
            start,
            Compat::V2026,
            Some(&reference),
            None,
        );
        assert_eq!(
            (scores.map_score, scores.map_score_max),
            (Some(3110.0), Some(3110.0))
        );
        // One `X` of the reference made a wall: +10 becomes −5.
        let at = reference.find('X').expect("an X");
        let mut wrong = reference.clone();
        wrong.replace_range(at..at + 1, "|");
        let scores = challenge_scores(Challenge::C2, &c2, start, Compat::V2026, Some(&wrong), None);
        assert_eq!(scores.map_score, Some(3095.0));
        // C3 scores no map, C2 no path.
        let path = Some("0 0\n2 0\n0 0\n");
        let c3 = challenge_scores(
            Challenge::C3,
            &c2,
            start,
            Compat::V2026,
            Some(&reference),
            None,
        );
        assert_eq!((c3.map_score, c3.map_score_max), (None, None));
        assert_eq!(
            challenge_scores(Challenge::C2, &c2, start, Compat::V2026, None, path).path_score,
            None
        );
    }

    #[test]
    fn a_c4_map_is_scored_against_planning_out_with_its_digits() {
        let (c4, start) = official("C4");
        let planning = ciberpath_testdata::text("golden/sim-outputs/C4-planning.out");
        let scores = challenge_scores(
            Challenge::C4,
            &c4,
            start,
            Compat::V2026,
            Some(&planning),
            None,
        );
        assert_eq!(
            (scores.map_score, scores.map_score_max),
            (Some(3130.0), Some(3130.0))
        );
        // The C2 frame's `I` instead of the start's `0` is one wrong character.
        let with_i = planning.replacen('0', "I", 1);
        let scores = challenge_scores(
            Challenge::C4,
            &c4,
            start,
            Compat::V2026,
            Some(&with_i),
            None,
        );
        assert_eq!(scores.map_score, Some(3115.0));
    }
}
