//! The mapping challenge C2 in process (issue 13): our agent playing
//! [`Assignment::Survey`] with the GPS on the official rmi-2122 C2 lab, grid and config
//! (`protocol.md` §3.4: GPS with its constant offset, compass, MotorsNoise 1.5, scoring 2),
//! scored by the judge against the `mapping.out` the simulator writes for that lab and start
//! (`protocol.md` §4.3, §4.6).
//!
//! Claimed and checked for every seed: EndLed lit at the start cell, 0 collisions, the `.map`
//! scoring the maximum, 3110. The cycles are printed (`--nocapture`).
use ciberpath::challenge::Challenge;
use ciberpath::judge::challenge::challenge_scores;
use ciberpath::judge::{cell_of, row_col, EndReason};
use ciberpath::run::run_scored;
use ciberpath::scenario::ScenarioFiles;
use ciberpath_agent::{AgentConfig, Assignment};

/// The noise seeds run here (the issue asks for 5).
const SEEDS: [u32; 5] = [1, 2, 3, 4, 5];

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
    let start = scenario.grid.positions[0];
    for seed in SEEDS {
        let config = AgentConfig {
            use_gps: true,
            assignment: Assignment::Survey,
            ..AgentConfig::from_params(&scenario.params)
        };
        let report =
            run_scored(&scenario, seed, 1, config, Challenge::C2.scoring(), |_| {}).expect("runs");
        let scores = challenge_scores(
            Challenge::C2,
            &scenario.lab,
            (start.x, start.y),
            scenario.compat,
            Some(&report.map_text),
            None,
        );
        println!(
            "C2 seed {seed}: {} cycles, map score {:?} of {:?}, collisions {}, {} decisions, {} looks, {} cells moved",
            report.cycles,
            scores.map_score,
            scores.map_score_max,
            report.collisions,
            report.decisions,
            report.looks,
            report.efficiency.cells_moved
        );
        assert_eq!(report.end_reason, EndReason::Finished, "seed {seed}");
        assert_eq!(report.final_state, "Done", "seed {seed}");
        assert_eq!(report.collisions, 0, "seed {seed}");
        assert_eq!(scores.map_score_max, Some(3110.0));
        assert_eq!(
            scores.map_score,
            Some(3110.0),
            "seed {seed}:\n{}",
            report.map_text
        );
        let [x, y, _] = report.final_pose;
        assert_eq!(
            row_col(cell_of(x, y)),
            report.start_cell,
            "seed {seed}: EndLed away from the start"
        );
        assert!(report.cycles < 5000, "seed {seed}");
    }
}
