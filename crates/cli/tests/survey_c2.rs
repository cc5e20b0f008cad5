//! The mapping challenge C2 in process (issue 13): our agent playing [`Assignment::Survey`] with
//! the GPS, on the official rmi-2122 C2 lab, grid and config (`protocol.md` §3.4: GPS with its
//! constant offset, compass, MotorsNoise 1.5, scoring 2) and on labs `gen --challenge c2` makes,
//! scored by the judge against the `mapping.out` the simulator writes for that lab and start
//! (`protocol.md` §4.3, §4.6).
//!
//! Claimed and checked for every run: EndLed lit (where the map is complete: mode 2 finishes the
//! robot wherever it is), 0 collisions, the `.map` scoring the maximum (3110 on the official
//! lab); on the generated labs, a median below that of the survey driving home first. The cycles are printed (`--nocapture`). The
//! binary's `run --challenge c2` and `agent --assignment rmi2122 -c 2` (over UDP) are checked on
//! the official lab.
use ciberpath::challenge::Challenge;
use ciberpath::gen::{challenge_scenario, generate_challenge};
use ciberpath::judge::challenge::challenge_scores;
use ciberpath::judge::EndReason;
use ciberpath::run::run_scored;
use ciberpath::scenario::{Scenario, ScenarioFiles};
use ciberpath_agent::{AgentConfig, Assignment};
use ciberpath_maze::GenOptions;

mod common;

/// Runs the survey on `scenario` from its first position with noise `seed`, checks the claims
/// and returns the cycles and the map score's maximum.
fn mapped(scenario: &Scenario, seed: u32) -> (u32, f64) {
    let start = scenario.grid.positions[0];
    let config = Challenge::C2.agent_config(AgentConfig::from_params(&scenario.params));
    assert_eq!(
        (config.use_gps, config.assignment),
        (true, Assignment::Survey)
    );
    let scoring = Challenge::C2.scoring();
    let report = run_scored(scenario, seed, 1, config, scoring, |_| {}).expect("runs");
    let scores = challenge_scores(
        Challenge::C2,
        &scenario.lab,
        (start.x, start.y),
        scenario.compat,
        Some(&report.map_text),
        None,
    );
    let label = format!("{} seed {seed}", scenario.lab_source);
    println!(
        "{label}: {} cycles, map score {:?} of {:?}, collisions {}, {} decisions, {} looks, {} cells moved",
        report.cycles,
        scores.map_score,
        scores.map_score_max,
        report.collisions,
        report.decisions,
        report.looks,
        report.efficiency.cells_moved
    );
    assert_eq!(report.end_reason, EndReason::Finished, "{label}");
    assert_eq!(report.final_state, "Done", "{label}");
    assert_eq!(report.collisions, 0, "{label}");
    let max = scores.map_score_max.expect("C2 scores the map");
    assert_eq!(scores.map_score, Some(max), "{label}:\n{}", report.map_text);
    (report.cycles, max)
}

#[test]
fn the_official_c2_lab_is_mapped_perfectly_on_five_seeds_without_a_collision() {
    let file = |name: &str| Some(ciberpath_testdata::path(&format!("labs/rmi-2122/{name}")));
    let scenario = ScenarioFiles {
        lab: file("C2-lab.xml"),
        grid: file("C2-grid.xml"),
        param: file("C2-config.xml"),
        ..ScenarioFiles::default()
    }
    .load()
    .expect("the official C2 files load");
    assert!(scenario.params.gps, "C2 runs with the GPS");
    for seed in 1..=5 {
        let (cycles, max) = mapped(&scenario, seed);
        assert_eq!(max, 3110.0);
        assert!(cycles < 5000, "seed {seed}");
    }
}

#[test]
fn generated_c2_labs_are_mapped_perfectly_on_three_seeds_without_a_collision() {
    let options = GenOptions {
        count: 10,
        ..GenOptions::default()
    };
    let labs = generate_challenge(Challenge::C2, &options).expect("generates");
    let mut cycles = Vec::new();
    for lab in &labs {
        let scenario =
            challenge_scenario(lab, Challenge::C2.params(), Default::default()).expect("loads");
        for seed in 1..=3 {
            cycles.push(mapped(&scenario, seed).0);
        }
    }
    cycles.sort_unstable();
    println!(
        "{} generated C2 labs × 3 seeds: median {} cycles, max {}",
        labs.len(),
        cycles[cycles.len() / 2],
        cycles[cycles.len() - 1]
    );
    // Nearest-first alone took a median of 2638 cycles on these 30 runs, driving home at the
    // end; with sole entrances first (the survey's module documentation) 2614; ending where the
    // map is complete, 2362; with strong readings counted twice, 2327.
    assert!(cycles[cycles.len() / 2] < 2614, "{cycles:?}");
}

/// The binary: `run --challenge c2 --json --map FILE` reports the perfect map and writes the
/// simulator's `mapping.out` (the golden one of the official lab); over UDP against `serve --sync
/// --exit-on-finish --scoring 2`, `agent --assignment rmi2122 -c 2 -f BASENAME` ends with EndLed
/// (exit 0, no collision) and leaves the same `BASENAME.map`.
#[test]
fn the_binary_plays_c2_in_process_and_over_udp() {
    let dir = tempfile::tempdir().expect("dir");
    let golden = ciberpath_testdata::text("golden/sim-outputs/C2-mapping.out");
    let report = common::run_json(
        dir.path(),
        &["--challenge", "c2", "--json", "--map", "c2.map"],
    );
    assert_eq!(report["challenge"], "c2");
    assert_eq!(report["success"], true);
    assert_eq!(report["map_score"], 3110.0);
    assert_eq!(report["map_score_max"], 3110.0);
    assert_eq!(report["collisions"], 0);
    let map = std::fs::read_to_string(dir.path().join("c2.map")).expect("map");
    assert_eq!(map, golden);

    let (stdout, _) = common::rmi2122_over_udp(dir.path(), "C2", 2, 2, common::Pacing::Lockstep);
    assert!(stdout.contains("success: C2 mapped"), "{stdout}");
    let map = std::fs::read_to_string(dir.path().join("udp.map")).expect("udp.map");
    assert_eq!(map, golden);
}
