//! The challenge C4 (issue 13): our agent playing [`Assignment::SurveyTour`] — C2's mapping and
//! C3's tour without the GPS, localised by the Pathfinder filter with the compass (noise 2°),
//! scoring 3 — on the official C4 lab, grid and config, in process and over UDP against
//! `ciberpath serve` in real time with lost and late actions.
//!
//! Claimed and checked for every run: EndLed lit in the start cell (the robot Finished there),
//! every target entered, 0 collisions, the `.map` scoring the most `planning.out` allows (3130 on
//! the official lab) and the `.path` scoring 1, in process within [`C4_CYCLES`]. The rest (5
//! seeds, 50 generated labs × 3 seeds) is measured with `bench --challenge c4` (README).
use std::time::Duration;

use ciberpath::challenge::Challenge;
use ciberpath::run::challenge_config;
use ciberpath_agent::Assignment;

mod common;

/// The most cycles a run on the official C4 lab takes in process: 2768–2778 measured on seeds
/// 1–5.
const C4_CYCLES: u32 = 2850;

fn official(name: &str) -> std::path::PathBuf {
    ciberpath_testdata::path(&format!("labs/rmi-2122/{name}"))
}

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
/// scoring 3130 and a `.path` scoring 1 against the golden `planning.out`.
#[test]
fn over_udp_in_real_time_with_lost_and_late_actions_c4_is_mapped_and_toured_perfectly() {
    let dir = tempfile::tempdir().expect("dir");
    let config = std::fs::read_to_string(official("C4-config.xml")).expect("config");
    let fast = dir.path().join("c4-20ms.xml");
    let replaced = config.replace("CycleTime=\"50\"", "CycleTime=\"20\"");
    assert_ne!(replaced, config, "the config sets CycleTime 50");
    std::fs::write(&fast, replaced).expect("param");
    let server_json = dir.path().join("server.json");
    let args = [
        "--lab",
        &official("C4-lab.xml").display().to_string(),
        "--grid",
        &official("C4-grid.xml").display().to_string(),
        "--param",
        &fast.display().to_string(),
        "--scoring",
        "3",
        "--autostart",
        "1",
        "--exit-on-finish",
        "--drop-actions",
        "0.05",
        "--late-actions",
        "0.05",
        "--json",
        &server_json.display().to_string(),
    ]
    .map(|s| s.to_string());
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let mut server = common::ServeProcess::start(&args);
    let port = server.addr.port().to_string();
    let mut agent = std::process::Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .args(["agent", "--assignment", "rmi2122", "-c", "4", "-p", "1"])
        .args(["-r", "c4", "-h", "127.0.0.1", "--port", &port, "-f", "udp"])
        .current_dir(dir.path())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("agent runs");
    let (status, stdout) = common::finish_child(&mut agent, Duration::from_secs(240));
    assert!(status.success(), "{status}: {stdout}");
    assert!(stdout.contains("success: C4 mapped and toured"), "{stdout}");
    assert!(server.wait_exit(Duration::from_secs(10)).is_some());
    let outcome: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&server_json).expect("server json"))
            .expect("json");
    let robot = &outcome["robots"][0];
    println!("C4 over UDP: {stdout}{robot}");
    assert_eq!(robot["state"], "Finished", "{outcome}");
    assert_eq!(robot["collisions"], 0, "{outcome}");
    let [x, y] = [&robot["final_pose"][0], &robot["final_pose"][1]].map(|v| v.as_f64());
    let (x, y) = (x.expect("x"), y.expect("y"));
    assert!((x - 3.0).abs() < 1.0 && (y - 11.0).abs() < 1.0, "{outcome}");
    common::assert_c4_files(dir.path(), "udp");
}
