//! Our agent at the rmi-2122 control challenge C1 (`protocol.md` §4.2), in process on the
//! official lab with its config (no GPS, no compass, MotorsNoise 1.5, CollisionWallPenalty 5),
//! shortened to 1500 cycles: the loop it learns is the simulator's reference loop, it never
//! collides nor lights EndLed, and the simulator's mode-1 score is at least what its lap rate
//! gives (the first lap learnt within 720 cycles, then at most 16 cycles per cell).
//!
//! The binary's `run --challenge c1` and `bench --challenge c1` are checked on the same lab.
use std::path::Path;
use std::process::Command;

use ciberpath::args::Challenge;
use ciberpath::run::{run_scored, RunReport};
use ciberpath::scenario::ScenarioFiles;
use ciberpath_agent::map::Cell;
use ciberpath_agent::{AgentConfig, Assignment};
use ciberpath_proto::{Compat, Point};
use ciberpath_sim::challenge_outputs::control_loop;

/// The shortened run.
const SIM_TIME: u32 = 1500;
/// The loop is known by this cycle.
const LEARNT_BY: u32 = 720;
/// Cells of the official loop.
const LOOP_CELLS: usize = 40;

fn official(stem: &str) -> std::path::PathBuf {
    ciberpath_testdata::path(&format!("labs/rmi-2122/{stem}"))
}

struct Lapped {
    report: RunReport,
    route: Vec<Cell>,
    closed_at: Option<u32>,
    /// The start position in lab coordinates.
    origin: (f64, f64),
}

fn lap_the_official_lab(seed: u32) -> Lapped {
    let files = ScenarioFiles {
        lab: Some(official("C1-lab.xml")),
        grid: Some(official("C1-grid.xml")),
        param: None,
        compat: Compat::V2026,
    };
    let mut scenario = files.load().expect("the official C1 files");
    scenario.params = Challenge::C1.params();
    scenario.params.sim_time = SIM_TIME;
    let config = AgentConfig {
        assignment: Assignment::Laps,
        ..AgentConfig::from_params(&scenario.params)
    };
    assert!(!scenario.params.compass_sensor, "C1 has no compass");
    let (mut route, mut closed_at, mut origin) = (Vec::new(), None, (0.0, 0.0));
    let report = run_scored(&scenario, seed, 1, config, Challenge::C1.scoring(), |o| {
        assert!(o.measures.compass.is_none() && o.measures.gps.is_none());
        if let Some(lap) = o.agent.lap() {
            if lap.closed() && closed_at.is_none() {
                closed_at = Some(o.measures.time);
                route = lap.route().to_vec();
            }
        }
        origin = o.origin;
    })
    .expect("runs");
    Lapped {
        report,
        route,
        closed_at,
        origin,
    }
}

#[test]
fn the_official_c1_loop_is_learnt_and_lapped_without_a_collision() {
    let lab_text = std::fs::read_to_string(official("C1-lab.xml")).expect("lab");
    let lab = ciberpath_proto::Lab::parse(&lab_text, "C1-lab.xml").expect("parses");
    for seed in [1, 2] {
        let lapped = lap_the_official_lab(seed);
        let report = &lapped.report;
        let (x0, y0) = lapped.origin;
        let reference: Vec<Cell> = control_loop(&lab, Point { x: x0, y: y0 }, Compat::V2026)
            .expect("the lab has a loop")
            .into_iter()
            .map(|c| {
                let start = ciberpath_proto::Lab::cell_of_truncating(Point { x: x0, y: y0 });
                Cell::new(c.row() - start.row(), c.col() - start.col())
            })
            .collect();
        assert_eq!(reference.len(), LOOP_CELLS);
        assert_eq!(lapped.route, reference, "seed {seed}: the learnt loop");
        let closed = lapped.closed_at.expect("the loop closed");
        assert!(closed <= LEARNT_BY, "seed {seed}: learnt at cycle {closed}");
        assert_eq!(report.collisions, 0, "seed {seed}");
        assert_eq!(report.end_led_cycle, None, "seed {seed}: EndLed never");
        assert_eq!(report.cycles, SIM_TIME);
        // The start cell counts when the robot comes back to it: cells entered in order from
        // cycle `closed`, one every 16 cycles at the least, beside the 40 of the first lap.
        let cells = LOOP_CELLS as u32 - 1 + (SIM_TIME - closed) / 16;
        assert!(
            report.score >= 10 * i64::from(cells),
            "seed {seed}: {} points, {cells} cells expected",
            report.score
        );
    }
}

fn ciberpath(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .args(args)
        .current_dir(dir)
        .env("CIBERPATH_SHARED", ciberpath_testdata::shared_dir().0)
        .output()
        .expect("runs")
}

#[test]
fn run_and_bench_play_c1_in_process() {
    let dir = tempfile::tempdir().expect("dir");
    let config = dir.path().join("short.xml");
    std::fs::write(&config, format!("<Parameters SimTime=\"{SIM_TIME}\"/>")).expect("config");
    let config = config.display().to_string();
    let out = ciberpath(
        dir.path(),
        &["run", "--challenge", "c1", "--param", &config, "--json"],
    );
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let run: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!(run["challenge"], "c1");
    assert_eq!(run["success"], true);
    assert_eq!(run["collisions"], 0);
    assert_eq!(run["cycles"], SIM_TIME);
    assert!(
        run["lap_points"].as_i64().is_some_and(|p| p >= 800),
        "{run}"
    );
    assert_eq!(run["lap_points"], run["score"]);
    let bench = ciberpath(
        dir.path(),
        &[
            "bench",
            "--challenge",
            "c1",
            "--seeds",
            "2",
            "--param",
            &config,
            "--json",
            "c1.json",
        ],
    );
    assert_eq!(bench.status.code(), Some(0), "{bench:?}");
    let text = std::fs::read_to_string(dir.path().join("c1.json")).expect("bench json");
    let report: serde_json::Value = serde_json::from_str(&text).expect("json");
    let runs = report["runs"].as_array().expect("runs");
    assert_eq!(runs.len(), 2);
    for run in runs {
        assert_eq!(run["challenge"], "c1");
        assert_eq!(run["success"], true);
        assert_eq!(run["collisions"], 0);
        assert!(
            run["lap_points"].as_i64().is_some_and(|p| p >= 800),
            "{run}"
        );
        assert_eq!(run["map_score"], serde_json::Value::Null);
    }
    // Our agent plays every challenge (C2 is `survey_c2.rs`'s, C3 and C4 `challenge_c3.rs`'s
    // and `challenge_c4.rs`'s, C5 `beacon_c5.rs`'s), but a recording of its challenge runs
    // stays refused, and so does a challenge number the assignment does not have.
    for args in [
        &["bench", "--challenge", "c1", "--record-dir", "r"][..],
        &["bench", "--challenge", "c2", "--record-dir", "r"],
        &["bench", "--challenge", "c5", "--record-dir", "r"],
        &["agent", "--assignment", "rmi2122", "-c", "6"],
    ] {
        let out = ciberpath(dir.path(), args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            stderr.contains("not recorded yet") || stderr.contains("challenges are 1 to 5"),
            "{args:?}: {stderr}"
        );
    }
}

mod common;

/// Over UDP against `serve --sync --exit-on-finish` on the official C1 lab (800 cycles):
/// `agent --assignment rmi2122 -c 1` laps until the server ends the run, exit 0, never EndLed,
/// no collision, and the server's mode-1 score counts its cells.
#[test]
fn over_udp_the_c1_agent_laps_until_the_server_ends_the_run() {
    let dir = tempfile::tempdir().expect("dir");
    let config = std::fs::read_to_string(official("C1-config.xml")).expect("config");
    let short = dir.path().join("c1-800.xml");
    std::fs::write(
        &short,
        config.replace("SimTime=\"5000\"", "SimTime=\"800\""),
    )
    .expect("param");
    let (lab, grid) = (official("C1-lab.xml"), official("C1-grid.xml"));
    let server_json = dir.path().join("server.json");
    let mut server = common::serve_lockstep(&lab, &grid, &short, 1, &server_json);
    let port = server.addr.port().to_string();
    let mut agent = Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .args(["agent", "--assignment", "rmi2122", "-c", "1", "-p", "1"])
        .args(["-r", "c1", "-h", "127.0.0.1", "--port", &port, "-f", "lap"])
        .current_dir(dir.path())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("agent runs");
    let (status, stdout) = common::finish_child(&mut agent, std::time::Duration::from_secs(120));
    assert!(status.success(), "{status}: {stdout}");
    assert!(
        stdout.contains("C1 lapped") && stdout.contains("EndLed never lit"),
        "{stdout}"
    );
    assert!(server
        .wait_exit(std::time::Duration::from_secs(10))
        .is_some());
    let outcome: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&server_json).expect("server json"))
            .expect("json");
    let robot = &outcome["robots"][0];
    assert_eq!(robot["collisions"], 0, "{outcome}");
    assert_eq!(robot["end_led_cycle"], serde_json::Value::Null, "{outcome}");
    // The first lap (40 cells) within about 720 cycles, then on.
    assert!(
        robot["score"].as_i64().is_some_and(|s| s >= 400),
        "{outcome}"
    );
}
