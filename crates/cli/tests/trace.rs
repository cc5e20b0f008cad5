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
    let ours = run_trace(&["--compat", "2022"], dir.path());
    let golden = std::fs::read_to_string(shared("golden/trace-C2-nonoise.txt")).expect("golden");
    assert_same_lines(&ours, &golden);
}

/// At 2026 (the default) the noise-free trace is the 2022 one with the line sensor, which reads
/// nothing in a maze, after the ground sensor: the 7 extra draws per step change no value when
/// every noise is 0.
#[test]
fn noise_free_trace_at_2026_adds_an_empty_line_sensor() {
    let dir = tempfile::tempdir().expect("tmp");
    let ours = run_trace(&[], dir.path());
    let golden = std::fs::read_to_string(shared("golden/trace-C2-nonoise.txt")).expect("golden");
    let expected: String = golden
        .lines()
        .map(|line| {
            let (before, beacons) = line.split_at(line.find(" b0=").expect("a beacon field"));
            format!("{before} line=0000000{beacons}\n")
        })
        .collect();
    assert_same_lines(&ours, &expected);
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
    let ours = run_trace(
        &["--param", &params, "--seed", "12345", "--compat", "2022"],
        dir.path(),
    );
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

/// `n` input lines driving slowly forward.
fn slow_inputs(dir: &std::path::Path, n: usize) -> std::path::PathBuf {
    let inputs = dir.join("inputs.txt");
    std::fs::write(&inputs, "0.01 0.01\n".repeat(n)).expect("write inputs");
    inputs
}

#[test]
fn a_reader_that_goes_away_ends_the_trace_quietly() {
    use std::io::{BufRead, BufReader};
    let dir = tempfile::tempdir().expect("tmp");
    // 20,000 lines of about 200 bytes: far more than a pipe holds, so the trace is still
    // writing when its reader goes away.
    let inputs = slow_inputs(dir.path(), 20_000);
    let params = dir.path().join("long.xml");
    std::fs::write(&params, r#"<Parameters SimTime="100000"/>"#).expect("write params");
    let mut child = Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .arg("trace")
        .arg("--param")
        .arg(&params)
        .arg("--inputs")
        .arg(&inputs)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("ciberpath runs");
    let stdout = child.stdout.take().expect("stdout");
    let first: Vec<String> = BufReader::new(stdout)
        .lines()
        .take(3)
        .map(|l| l.expect("a line"))
        .collect();
    assert!(first[0].starts_with("t=1 in=(0.01,0.01)"), "{first:?}");
    // The reader is dropped here, like `| head -3`.
    let output = child.wait_with_output().expect("exits");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(0), "{stderr}");
    assert_eq!(stderr, "", "nothing on stderr");
}

#[test]
fn inputs_beyond_the_time_limit_are_said_to_be_unused() {
    let dir = tempfile::tempdir().expect("tmp");
    let inputs = slow_inputs(dir.path(), 1850);
    let output = Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .arg("trace")
        .arg("--inputs")
        .arg(&inputs)
        .output()
        .expect("runs");
    assert!(output.status.success());
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert_eq!(stdout.lines().count(), 1800, "SimTime 1800 by default");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("the run ended at SimTime 1800: 50 of the 1850 input lines of")
            && stderr.contains("inputs.txt were not used"),
        "{stderr}"
    );
}

#[test]
fn a_grid_without_positions_is_refused_naming_it() {
    let dir = tempfile::tempdir().expect("tmp");
    let inputs = slow_inputs(dir.path(), 10);
    let grid = dir.path().join("empty-grid.xml");
    std::fs::write(&grid, "<Grid>\n</Grid>\n").expect("write grid");
    let output = Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .arg("trace")
        .arg("--lab")
        .arg(shared("labs/rmi-2122/C2-lab.xml"))
        .arg("--grid")
        .arg(&grid)
        .arg("--inputs")
        .arg(&inputs)
        .output()
        .expect("runs");
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("empty-grid.xml: the grid has no start positions"),
        "{stderr}"
    );
}

#[test]
fn help_says_that_without_param_every_noise_is_zero() {
    let output = Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .args(["trace", "--help"])
        .output()
        .expect("runs");
    let help = String::from_utf8_lossy(&output.stdout);
    let help = help.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(
        help.contains("the original's defaults with every noise 0"),
        "{help}"
    );
}
