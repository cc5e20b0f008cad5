//! `ciberpath serve` with the line scorers of 2026 (`upstream-2026.md` §8.1, §8.6, §8.7): the
//! line `mapping.out` / `planning.out` written into `--output-dir` at the start, and the line
//! modes refused at `--compat 2022`.

mod common;

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use ciberpath_proto::{Compat, Grid, Lab, Point};
use ciberpath_sim::challenge_outputs;
use common::{time_of, Client, ServeProcess};

const ROBOT: &str = r#"<Robot Id="1" Name="lines"/>"#;

/// `labs/<set>/<name>` of the official files, as a path argument.
fn official(set_and_name: &str) -> String {
    common::shared(&format!("labs/{set_and_name}"))
        .display()
        .to_string()
}

/// What the simulator library computes for the lab and grid (read at 2026).
fn expected(
    lab: &str,
    grid: &str,
    file: fn(&Lab, Point) -> Result<String, challenge_outputs::LineMapError>,
) -> String {
    let text = std::fs::read_to_string(official(lab)).expect("lab");
    let lab = Lab::parse_at(&text, lab, Compat::V2026).expect("a 2026 lab");
    let grid = Grid::parse(
        &std::fs::read_to_string(official(grid)).expect("grid"),
        grid,
    )
    .expect("a grid");
    let start = grid.positions.first().expect("a position");
    file(
        &lab,
        Point {
            x: start.x,
            y: start.y,
        },
    )
    .expect("a reference")
}

#[test]
fn scoring_5_and_6_write_the_line_reference_files_at_the_start() {
    for (mode, set, challenge, file) in [
        ("5", "rmi-2223", "C2", "mapping.out"),
        ("6", "rmi-2324", "C4", "planning.out"),
    ] {
        let dir = tempfile::tempdir().expect("tmp");
        let (lab, grid) = (
            format!("{set}/{challenge}-lab.xml"),
            format!("{set}/{challenge}-grid.xml"),
        );
        let out_dir = dir.path().display().to_string();
        let server = ServeProcess::start(&[
            "--lab",
            &official(&lab),
            "--grid",
            &official(&grid),
            "--param",
            &official(&format!("{set}/{challenge}-config.xml")),
            "--scoring",
            mode,
            "--autostart",
            "1",
            "--output-dir",
            &out_dir,
        ]);
        let mut client = Client::new();
        client.register(server.addr, ROBOT);
        let end = Instant::now() + Duration::from_secs(10);
        while time_of(&client.next_text()) < 1 {
            assert!(Instant::now() < end, "no Measures of Time 1");
        }
        let written = std::fs::read_to_string(dir.path().join(file)).expect("written at Start");
        let reference = if mode == "5" {
            expected(&lab, &grid, challenge_outputs::line_mapping_out)
        } else {
            expected(&lab, &grid, challenge_outputs::line_planning_out)
        };
        assert_eq!(written, reference, "{file} for {lab}");
        assert_eq!(
            written.lines().take(21).filter(|l| l.len() == 49).count(),
            21
        );
        if mode == "6" {
            assert!(written.ends_with("\n 0 1 2 0\n71.798990\n"), "{written}");
        }
    }
}

#[test]
fn line_scoring_modes_are_refused_at_compat_2022() {
    for mode in ["4", "5", "6", "7"] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_ciberpath"))
            .args([
                "serve",
                "--port",
                "0",
                "--compat",
                "2022",
                "--scoring",
                mode,
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("ciberpath runs");
        let end = Instant::now() + Duration::from_secs(20);
        let status = loop {
            if let Some(status) = child.try_wait().expect("wait") {
                break status;
            }
            if Instant::now() > end {
                let _ = child.kill();
                panic!("serve --compat 2022 --scoring {mode} did not exit");
            }
            std::thread::sleep(Duration::from_millis(20));
        };
        let mut stderr = String::new();
        if let Some(mut pipe) = child.stderr.take() {
            std::io::Read::read_to_string(&mut pipe, &mut stderr).expect("stderr");
        }
        assert_eq!(status.code(), Some(2), "{stderr}");
        assert!(
            stderr.contains(&format!("scoring {mode} (Line"))
                && stderr.contains("exists only from --compat 2026 on"),
            "{stderr}"
        );
    }
}
