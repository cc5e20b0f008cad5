//! The challenge C4 (issue 13): our agent playing [`Assignment::SurveyTour`] — C2's mapping and
//! C3's tour without the GPS, localised by the Pathfinder filter with the compass (noise 2°),
//! scoring 3 — on the official C4 lab, grid and config, in process and over UDP against
//! `ciberpath serve` in real time with lost and late actions.
//!
//! Claimed and checked for every run: EndLed lit in the start cell (the robot Finished there),
//! every target entered, 0 collisions, the `.map` scoring the most `planning.out` allows (3130 on
//! the official lab) and the `.path` scoring 1, in process within [`C4_CYCLES`]. The rest (5
//! seeds, 50 generated labs × 3 seeds) is measured with `bench --challenge c4` (README).
use ciberpath::challenge::Challenge;
use ciberpath::run::challenge_config;
use ciberpath_agent::Assignment;

mod common;

/// The most cycles a run on the official C4 lab takes in process, issue 13's target: 2465–2478
/// measured on seeds 1–5 (the survey with C2's sole-entrance rule, strong readings counted
/// twice; 2654–2659 counting every reading once).
const C4_CYCLES: u32 = 2500;

#[test]
fn the_official_c4_lab_is_mapped_and_toured_perfectly_on_three_seeds() {
    let scenario = common::official_scenario("C4");
    assert!(!scenario.params.gps, "C4 runs without the GPS");
    let config = challenge_config(Challenge::C4, &scenario).expect("C4 is played");
    assert_eq!(
        (config.assignment, config.use_gps, config.targets),
        (Assignment::SurveyTour, false, 4)
    );
    for seed in 1..=3 {
        let (report, scores) = common::toured(Challenge::C4, &scenario, seed, 4, C4_CYCLES);
        assert_eq!(
            (scores.map_score, scores.map_score_max),
            (Some(3130.0), Some(3130.0)),
            "seed {seed}:\n{}",
            report.map_text
        );
    }
}

/// Over UDP in real time: `serve` paces the official C4 lab at a CycleTime of 20 ms (the config's
/// 50 ms would make the test last over two minutes; the agent answers in well under a
/// millisecond), losing 5 % of the actions and applying 5 % a cycle late; `agent --assignment
/// rmi2122 -c 4` ends with EndLed at the start (exit 0), no collision, and leaves a `.map`
/// scoring 3130 and a `.path` scoring 1 against the golden `planning.out`. With every answer in
/// time this is the run of fault seed 1 in `lossy_link.rs` (EndLed at cycle 2492 both ways on
/// 2026-12-24), where the filter alone, without the lost-command hypothesis, hit a wall twice
/// while every wall reading counted once.
#[test]
fn over_udp_in_real_time_with_lost_and_late_actions_c4_is_mapped_and_toured_perfectly() {
    common::assert_toured_perfectly_over_a_lossy_real_time_link("C4", 4);
}
