//! Our agent at the rmi-2122 control challenge C1 (`protocol.md` §4.2), in process on the
//! official lab with its config (no GPS, no compass, MotorsNoise 1.5, CollisionWallPenalty 5):
//!
//! * shortened to 1500 cycles: the loop it learns is the simulator's reference loop, it never
//!   collides nor lights EndLed, and the simulator's mode-1 score is at least what its lap rate
//!   gives (the first lap learnt within 720 cycles, then on the racing line at most 13.5 cycles
//!   per cell); on the racing line the estimate stays within [`RACE_POSE_ERROR`] of the truth
//!   and the true centre at least [`RACE_WALL_DISTANCE`] from every wall;
//! * the whole 5000 cycles, 5 seeds: at least [`FULL_RUN_POINTS`] points each (the issue's
//!   target is 3500), no collision.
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
/// The racing line is followed within this many cycles of the loop's closing (measured: 13).
const RACING_WITHIN: u32 = 20;
/// Largest cycles per cell on the racing line (measured: 13.0 over the shortened run).
const RACE_CYCLES_PER_CELL: f64 = 13.5;
/// Largest position error of the estimate on the racing line (measured: up to 0.087 over the
/// runs of either length; its heading error up to 4.0°, asserted below 6°).
const RACE_POSE_ERROR: f64 = 0.1;
/// Least distance of the true centre to a wall on the racing line (0.5 is contact; the line
/// keeps 0.65, [`ciberpath_agent::lap::RACE_CLEARANCE`] − 0.1; measured: 0.608).
const RACE_WALL_DISTANCE: f64 = 0.57;
/// Least points over the whole 5000 cycles (measured: 3730 to 3740 over seeds 1 to 5).
const FULL_RUN_POINTS: i64 = 3700;

fn official(stem: &str) -> std::path::PathBuf {
    ciberpath_testdata::path(&format!("labs/rmi-2122/{stem}"))
}

struct Lapped {
    report: RunReport,
    route: Vec<Cell>,
    closed_at: Option<u32>,
    /// The start position in lab coordinates.
    origin: (f64, f64),
    /// The first cycle on the racing line.
    racing_from: Option<u32>,
    /// On the racing line: the largest position error of the estimate (lab units) and heading
    /// error (radians).
    race_error: (f64, f64),
    /// On the racing line: the least distance from the true centre to a wall (lab units, 0.5 is
    /// contact).
    race_clearance: f64,
}

/// Distance from `p` to segment `a`–`b`.
fn segment_distance(p: (f64, f64), a: Point, b: Point) -> f64 {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let t = (((p.0 - a.x) * dx + (p.1 - a.y) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
    (p.0 - a.x - t * dx).hypot(p.1 - a.y - t * dy)
}

/// Distance from `p` to the nearest wall edge of `lab`, the border included (`physics.md` §4).
fn wall_distance(lab: &ciberpath_proto::Lab, p: (f64, f64)) -> f64 {
    let border = p.0.min(p.1).min(lab.width - p.0).min(lab.height - p.1);
    lab.walls
        .iter()
        .flat_map(|w| {
            let n = w.corners.len();
            (0..n).map(move |i| segment_distance(p, w.corners[i], w.corners[(i + 1) % n]))
        })
        .fold(border, f64::min)
}

fn lap_the_official_lab(seed: u32, sim_time: u32) -> Lapped {
    let lab_text = std::fs::read_to_string(official("C1-lab.xml")).expect("lab");
    let lab = ciberpath_proto::Lab::parse(&lab_text, "C1-lab.xml").expect("parses");
    let files = ScenarioFiles {
        lab: Some(official("C1-lab.xml")),
        grid: Some(official("C1-grid.xml")),
        param: None,
        compat: Compat::V2026,
    };
    let mut scenario = files.load().expect("the official C1 files");
    scenario.params = Challenge::C1.params();
    scenario.params.sim_time = sim_time;
    let config = Challenge::C1.agent_config(AgentConfig::from_params(&scenario.params));
    assert_eq!(config.assignment, Assignment::Laps);
    assert!(!scenario.params.compass_sensor, "C1 has no compass");
    let (mut route, mut closed_at, mut origin) = (Vec::new(), None, (0.0, 0.0));
    let (mut racing_from, mut race_error, mut race_clearance) = (None, (0.0f64, 0.0f64), 9.0f64);
    let report = run_scored(&scenario, seed, 1, config, Challenge::C1.scoring(), |o| {
        assert!(o.measures.compass.is_none() && o.measures.gps.is_none());
        origin = o.origin;
        let Some(lap) = o.agent.lap() else { return };
        if lap.closed() && closed_at.is_none() {
            closed_at = Some(o.measures.time);
            route = lap.route().to_vec();
        }
        let (true, Some(truth), Some(belief)) = (lap.racing(), o.truth, o.agent.status().pose)
        else {
            return;
        };
        racing_from.get_or_insert(o.measures.time);
        let (x, y) = (truth.0 - origin.0, truth.1 - origin.1);
        let heading = ciberpath_agent::estimate::wrap(truth.2 - belief.theta).abs();
        race_error.0 = race_error.0.max((x - belief.x).hypot(y - belief.y));
        race_error.1 = race_error.1.max(heading);
        race_clearance = race_clearance.min(wall_distance(&lab, (truth.0, truth.1)));
    })
    .expect("runs");
    Lapped {
        report,
        route,
        closed_at,
        origin,
        racing_from,
        race_error,
        race_clearance,
    }
}

#[test]
fn the_official_c1_loop_is_learnt_and_lapped_without_a_collision() {
    let lab_text = std::fs::read_to_string(official("C1-lab.xml")).expect("lab");
    let lab = ciberpath_proto::Lab::parse(&lab_text, "C1-lab.xml").expect("parses");
    for seed in [1, 2] {
        let lapped = lap_the_official_lab(seed, SIM_TIME);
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
        // The racing line is driven from a few cycles after the loop closes (its computation
        // is spread over cycles), the estimate near the truth and the robot clear of the walls.
        let racing_from = lapped.racing_from.expect("racing");
        assert!(
            (closed..=closed + RACING_WITHIN).contains(&racing_from),
            "seed {seed}: closed at {closed}, racing from {racing_from}"
        );
        let (position_error, heading_error) = lapped.race_error;
        assert!(
            position_error < RACE_POSE_ERROR,
            "seed {seed}: {position_error}"
        );
        assert!(
            heading_error < 5f64.to_radians(),
            "seed {seed}: {heading_error}"
        );
        assert!(
            lapped.race_clearance > RACE_WALL_DISTANCE,
            "seed {seed}: {}",
            lapped.race_clearance
        );
        // The start cell counts when the robot comes back to it: cells entered in order from
        // cycle `closed`, one every RACE_CYCLES_PER_CELL at the least, beside the 40 of the
        // first lap.
        let raced = f64::from(SIM_TIME - closed) / RACE_CYCLES_PER_CELL;
        let cells = LOOP_CELLS as u32 - 1 + raced as u32;
        assert!(
            report.score >= 10 * i64::from(cells),
            "seed {seed}: {} points, {cells} cells expected",
            report.score
        );
    }
}

#[test]
fn the_whole_official_c1_run_scores_above_3500_on_every_seed() {
    for seed in 1..=5 {
        let lapped = lap_the_official_lab(seed, 5000);
        let report = &lapped.report;
        eprintln!(
            "seed {seed}: {} points, race pose error {:.3} / {:.2}°, wall distance {:.3}",
            report.score,
            lapped.race_error.0,
            lapped.race_error.1.to_degrees(),
            lapped.race_clearance
        );
        assert_eq!(report.collisions, 0, "seed {seed}");
        assert_eq!(report.end_led_cycle, None, "seed {seed}");
        assert!(
            report.score >= FULL_RUN_POINTS,
            "seed {seed}: {} points",
            report.score
        );
        assert!(lapped.race_error.0 < RACE_POSE_ERROR, "seed {seed}");
        assert!(
            lapped.race_clearance > RACE_WALL_DISTANCE,
            "seed {seed}: {}",
            lapped.race_clearance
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
    // and `challenge_c4.rs`'s, C5 `beacon_c5.rs`'s, their recordings `bench_challenge.rs`'s);
    // a challenge number the assignment does not have is refused.
    let args = ["agent", "--assignment", "rmi2122", "-c", "6"];
    let out = ciberpath(dir.path(), &args);
    assert_eq!(out.status.code(), Some(2), "{args:?}");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("challenges are 1 to 5"),
        "{args:?}: {stderr}"
    );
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
