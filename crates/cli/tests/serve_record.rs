//! `serve --record` (issue 10 item 5): any agent's run recorded from the simulator's side, its
//! map file standing in for the belief map, then drawn by `ciberpath render`. The agent here is
//! our own, as an external process over UDP (`ciberpath agent`), which the server cannot see
//! inside: exactly the position of a student's Python or C agent.
mod common;

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

use ciberpath::record::{map_file_walls, Recording};
use common::ServeProcess;

/// A child process killed (and reaped) when the test is done with it, pass or fail.
struct KillOnDrop(std::process::Child);

impl Drop for KillOnDrop {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn path_str(p: &Path) -> &str {
    p.to_str().expect("temporary paths are UTF-8")
}

/// Runs our agent over UDP against `serve --sync --autostart 1 --record`, returns the recording,
/// the final map file's text and the server's JSON outcome.
fn recorded_run(dir: &Path) -> (Recording, String, serde_json::Value) {
    let (rec, map, json) = (
        dir.join("run.json"),
        dir.join("agent.map"),
        dir.join("outcome.json"),
    );
    let mut serve = ServeProcess::start(&[
        "--sync",
        "--autostart",
        "1",
        "--exit-on-finish",
        "--record",
        path_str(&rec),
        "--agent-map",
        path_str(&map),
        "--json",
        path_str(&json),
    ]);
    let agent = Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .args([
            "agent",
            "--port",
            &serve.addr.port().to_string(),
            "-f",
            path_str(&map),
        ])
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("agent runs");
    let mut agent = KillOnDrop(agent);
    let status = serve
        .wait_exit(Duration::from_secs(120))
        .expect("serve ends with the run");
    assert!(status.success(), "serve: {status:?}");
    let _ = agent.0.wait();
    let recording = ciberpath::render::load(&rec).expect("the recording loads");
    let map_text = std::fs::read_to_string(&map).expect("the agent wrote its map");
    let outcome: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).expect("outcome")).expect("json");
    (recording, map_text, outcome)
}

#[test]
fn an_external_agent_is_recorded_rendered_and_replayed() {
    let dir = tempfile::tempdir().expect("tmp");
    let (rec, map_text, outcome) = recorded_run(dir.path());
    let robot = &outcome["robots"][0];
    let end = robot["end_led_cycle"].as_u64().expect("EndLed") as u32;

    // One frame per cycle, 0..=end, the truth only: no estimate.
    let times: Vec<u32> = rec.frames.iter().map(|f| f.t).collect();
    assert_eq!(times, (0..=end).collect::<Vec<_>>());
    assert!(rec.frames.iter().all(|f| f.belief.is_none()));
    // Lock-step: the agent answered every cycle of the run (the first frame is before Start).
    let missed = rec.frames[1..]
        .iter()
        .filter(|f| f.received.is_none())
        .count();
    assert_eq!(missed, 0, "cycles without actions");
    assert!(rec
        .frames
        .iter()
        .all(|f| f.ground.is_some() && f.collision.is_some()));
    let last = rec.frames.last().expect("frames");
    let final_pose: Vec<f64> = serde_json::from_value(robot["final_pose"].clone()).expect("pose");
    // The outcome's heading is in degrees.
    assert_eq!(last.truth[..2], final_pose[..2]);
    assert!((last.truth[2].to_degrees() - final_pose[2]).abs() < 1e-9);
    assert!(last.leds[2], "EndLed on in the last frame");

    // The milestones as the simulator saw them.
    let outcome = rec.outcome.clone().expect("an outcome");
    assert!(outcome.success && outcome.external, "{outcome:?}");
    assert_eq!(outcome.cycles, end);
    assert_eq!(outcome.proven_cycle, None);
    let (found, returning) = (
        outcome.token_found_cycle.unwrap(),
        outcome.returning_cycle.unwrap(),
    );
    assert!(found <= returning && returning < end, "{outcome:?}");
    assert_eq!(rec.return_path.first(), rec.token_cell.as_ref());
    assert_eq!(rec.return_path.last(), Some(&rec.start_cell));

    // The belief map is the final map file's walls, in absolute cells.
    let want: BTreeMap<(i32, i32, u8), u8> = map_file_walls(&map_text)
        .into_iter()
        .map(|w| {
            (
                (w.row + rec.start_cell[0], w.col + rec.start_cell[1], w.side),
                w.wall,
            )
        })
        .collect();
    let got: BTreeMap<(i32, i32, u8), u8> = ciberpath::render::beliefs_at(&rec, u32::MAX)
        .into_iter()
        .filter(|(_, wall)| *wall != 0)
        .collect();
    assert!(
        want.len() > 100,
        "the agent mapped part of the maze: {}",
        want.len()
    );
    assert_eq!(got, want);

    // `render` draws it: the picture without an estimated trajectory, the replay page.
    let ciberpath = |args: &[&str]| common::ciberpath_in(dir.path(), args);

    let drawn = ciberpath(&[
        "render", "run.json", "--out", "run.svg", "--replay", "run.html",
    ]);
    assert_eq!(
        drawn.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&drawn.stderr)
    );
    let svg = std::fs::read_to_string(dir.path().join("run.svg")).expect("svg");
    assert!(svg.contains(&format!("success in {end} cycles")), "title");
    assert!(svg.contains("id=\"true-trajectory\""));
    assert!(!svg.contains("estimated-trajectory") && !svg.contains("estimated trajectory"));
    assert!(svg.contains("believed wall, right"));
    let html = std::fs::read_to_string(dir.path().join("run.html")).expect("html");
    assert!(html.contains("\"external\":true") && html.contains("Actions received"));

    // The pose-error plot needs an estimate: refused with a sentence, nothing written.
    let plot = ciberpath(&["render", "run.json", "--plot", "err.png"]);
    assert_eq!(plot.status.code(), Some(2));
    let err = String::from_utf8_lossy(&plot.stderr);
    assert!(err.contains("no pose estimate"), "{err}");
    assert!(!dir.path().join("err.png").exists());
}

#[test]
fn record_is_checked_before_the_run_and_needs_a_robot() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = common::ciberpath_in(dir.path(), &["serve", "--port", "0", "--record", "run.svg"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--record"));
    let alone = common::ciberpath_in(
        dir.path(),
        &["serve", "--port", "0", "--agent-map", "m.map"],
    );
    assert_eq!(alone.status.code(), Some(2), "--agent-map without --record");
}
