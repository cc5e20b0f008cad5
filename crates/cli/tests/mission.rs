//! The Pathfinder mission end to end, in process (our simulator and the agent in lock-step), with
//! the official noise (`labs/pathfinder/PathFinderDefaultConfig.xml`), judged against the truth:
//! success (token found, ReturningLed there, EndLed at the start cell before SimTime), no
//! collision, a return path as long as the true shortest token–start path, and a pose error
//! (estimate vs truth) under 0.2 at all times.
//!
//! `cargo test` runs the official labs with 3 seeds each and a handful of generated mazes; the
//! full set (50 generated mazes × 3 seeds) is `cargo test -- --ignored full_generated_set`.
mod common;

use ciberpath::run::{run, RunReport};
use ciberpath::scenario::Scenario;
use ciberpath_agent::AgentConfig;
use common::{generated_pathfinder, official_pathfinder as official};

/// A generated 14 × 7 maze: even seeds perfect, odd ones with loops; start heading cycling
/// through 0°, 90°, 180°, −90°.
fn generated(i: u64) -> Scenario {
    let loops = if i % 2 == 0 { 0.0 } else { 0.15 };
    let heading = [0.0, 90.0, 180.0, -90.0][(i % 4) as usize];
    generated_pathfinder(1000 + i, loops, heading, &format!("generated-{i}"))
}

fn assert_mission(name: &str, r: &RunReport) {
    let what = format!("{name} seed {}: {r:?}", r.seed);
    assert!(r.success, "mission failed: {what}");
    assert_eq!(r.collisions, 0, "collided: {what}");
    assert!(r.return_optimal, "return path not shortest: {what}");
    assert_eq!(
        r.return_path_cells.len(),
        r.shortest_cells.expect("token reachable") + 1
    );
    assert!(
        r.pose_error_max < 0.2,
        "pose error {:.3}: {what}",
        r.pose_error_max
    );
}

#[test]
fn official_pathfinder_labs_with_three_noise_seeds() {
    let cases = [
        ("pathFinderDefault_lab.xml", "pathGrid0.xml", 1),
        ("pathFinderEval1.xml", "pathGridEval1.xml", 1),
        ("pathFinderEval2.xml", "pathGridEval1.xml", 1),
        ("pathFinderEval3.xml", "pathGridEval3.xml", 1),
        // Positions 1–3 of this grid are walled off from the token: position 4 is the one that
        // can reach it.
        (
            "pathFinder_PC_Scenario1_lab.xml",
            "pathGridPC_Scenario1.xml",
            4,
        ),
        // The corridors have no grid of their own; they share the default lab's token.
        ("pathFinderCorridor.xml", "pathGrid0.xml", 1),
        ("pathFinderCorridor1.xml", "pathGrid0.xml", 1),
    ];
    for (lab, grid, pos) in cases {
        let scenario = official(lab, grid);
        for seed in 1..=3 {
            let r = run(&scenario, seed, pos, AgentConfig::default()).expect("runs");
            assert_mission(lab, &r);
        }
    }
}

#[test]
fn a_start_walled_off_from_the_token_ends_at_home_without_success_or_collision() {
    let scenario = official(
        "pathFinder_PC_Scenario1_lab.xml",
        "pathGridPC_Scenario1.xml",
    );
    let r = run(&scenario, 1, 1, AgentConfig::default()).expect("runs");
    assert!(!r.success, "{r:?}");
    assert_eq!(r.token_found_cycle, None);
    assert_eq!(r.collisions, 0);
    assert_eq!(
        r.final_state, "Done",
        "explored everything reachable, then went home"
    );
    assert!(r.cycles < 5000);
}

#[test]
fn generated_mazes_sample() {
    for i in 0..6 {
        let scenario = generated(i);
        let r = run(&scenario, 1 + i as u32, 1, AgentConfig::default()).expect("runs");
        assert_mission(&scenario.lab_source, &r);
    }
}

/// `ciberpath bench --generate 100 --seed 12 --loops 0 --seeds 2`'s maze 61 at noise seed 1,
/// as the bench runs it (its parameters, the 2026 level). It used to fail: backing out of the
/// start's West neighbour, a reading of an unknown wall's end fused against a known wall's
/// moved the estimate 0.09 at once, the wall beside the robot was then read Open (it is Closed),
/// and the robot backed into it and pressed on until SimTime, every collision taken for one
/// ahead (`estimate/mod.rs`'s `trusted_sensors`, `perception`'s `is_backing`).
#[test]
fn a_maze_where_the_robot_once_backed_into_a_wall_until_simtime() {
    let mazes = ciberpath::gen::generate(&ciberpath::gen::GenOptions {
        seed: 12,
        count: 62,
        loops: 0.0,
        ..ciberpath::gen::GenOptions::default()
    })
    .expect("generates");
    let maze = &mazes[61];
    assert_eq!(maze.name, "gen-s12-061");
    let params = ciberpath::scenario::pathfinder_params(ciberpath_proto::Params::default());
    let scenario = ciberpath::gen::scenario(maze, params).expect("loads");
    let r = run(&scenario, 1, 1, AgentConfig::default()).expect("runs");
    assert_mission(&maze.name, &r);
}

#[test]
fn seeded_runs_are_identical() {
    let scenario = generated(3);
    let a = run(&scenario, 7, 1, AgentConfig::default()).expect("runs");
    let b = run(&scenario, 7, 1, AgentConfig::default()).expect("runs");
    assert_eq!(a, b);
    assert_eq!(a.pose_error_rms.to_bits(), b.pose_error_rms.to_bits());
}

#[test]
#[ignore = "the full set: 50 generated mazes × 3 seeds (about 90 s in release)"]
fn full_generated_set() {
    let mut cycles = Vec::new();
    for i in 0..50 {
        let scenario = generated(i);
        for seed in 1..=3 {
            let r = run(&scenario, seed, 1, AgentConfig::default()).expect("runs");
            assert_mission(&scenario.lab_source, &r);
            cycles.push(r.cycles);
        }
    }
    cycles.sort_unstable();
    println!(
        "median cycles over {} runs: {}",
        cycles.len(),
        cycles[cycles.len() / 2]
    );
}
