//! `ciberpath trace` against the golden traces computed with the original simulator code
//! (`../shared/golden/README.md`): the printed text must be identical.
mod common;

use std::process::Command;

use common::shared;

/// The scripted inputs of the golden README: cycles 1–80 (0.1, 0.1); 81–110 (−0.05, 0.05);
/// 111–150 (0.15, 0.15); 151–200 (0.15, −0.15).
fn golden_inputs() -> String {
    let mut text = String::new();
    for cycle in 1..=200 {
        let (l, r) = match cycle {
            1..=80 => (0.1, 0.1),
            81..=110 => (-0.05, 0.05),
            111..=150 => (0.15, 0.15),
            _ => (0.15, -0.15),
        };
        text.push_str(&format!("{l} {r}\n"));
    }
    text
}

fn run_trace(extra: &[&str], dir: &std::path::Path) -> String {
    let inputs = dir.join("inputs.txt");
    std::fs::write(&inputs, golden_inputs()).expect("write inputs");
    let output = Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .arg("trace")
        .arg("--lab")
        .arg(shared("labs/rmi-2122/C2-lab.xml"))
        .arg("--grid")
        .arg(shared("labs/rmi-2122/C2-grid.xml"))
        .arg("--inputs")
        .arg(&inputs)
        .args(extra)
        .output()
        .expect("ciberpath runs");
    assert!(
        output.status.success(),
        "trace failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout).expect("utf-8")
}

fn assert_same_lines(ours: &str, golden: &str) {
    for (n, (a, b)) in ours.lines().zip(golden.lines()).enumerate() {
        assert_eq!(a, b, "first difference at line {}", n + 1);
    }
    assert_eq!(ours.lines().count(), golden.lines().count(), "line count");
}

#[test]
fn noise_free_trace_equals_the_golden_file() {
    let dir = tempfile::tempdir().expect("tmp");
    let ours = run_trace(&[], dir.path());
    let golden = std::fs::read_to_string(shared("golden/trace-C2-nonoise.txt")).expect("golden");
    assert_same_lines(&ours, &golden);
}

#[test]
fn seeded_noisy_trace_equals_the_golden_file() {
    let dir = tempfile::tempdir().expect("tmp");
    // The golden run's noise: motors 1.5 %, compass 2°, beacon 2°, IR 0.1, GPS 0.
    let params = dir.path().join("noise.xml");
    std::fs::write(
        &params,
        r#"<Parameters MotorsNoise="1.5" CompassNoise="2" BeaconNoise="2" ObstacleNoise="0.1" GPSLinNoise="0" GPSDirNoise="0"/>"#,
    )
    .expect("write params");
    let params = params.display().to_string();
    let ours = run_trace(&["--param", &params, "--seed", "12345"], dir.path());
    let golden = std::fs::read_to_string(shared("golden/trace-C2-seed12345.txt")).expect("golden");
    assert_same_lines(&ours, &golden);
}

#[test]
fn a_bad_inputs_line_is_reported_with_its_line_number() {
    let dir = tempfile::tempdir().expect("tmp");
    let inputs = dir.path().join("bad.txt");
    std::fs::write(&inputs, "0.1 0.1\n0.1 zero\n").expect("write");
    let output = Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .arg("trace")
        .arg("--inputs")
        .arg(&inputs)
        .output()
        .expect("runs");
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("bad.txt:2"), "{stderr}");
}
