//! `ciberpath run` and `ciberpath render` as a person meets them: the real binary, its exit code
//! (0 success, 1 the mission failed or a write failed after the run, 2 bad input), its stdout
//! summary and its stderr messages.
//!
//! Runs are on the built-in default maze (a fraction of a second each) unless a test needs an
//! official lab from `../shared`.
mod common;

use std::path::Path;
use std::process::{Command, Output, Stdio};

use common::shared;

fn ciberpath(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .output()
        .expect("ciberpath runs")
}

fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Bad input: exit 2, nothing on stdout (no run happened), stderr contains every piece of `want`.
fn assert_refused(out: &Output, want: &[&str]) {
    let (text, err) = (stdout(out), stderr(out));
    assert_eq!(out.status.code(), Some(2), "stdout {text:?} stderr {err:?}");
    assert!(text.is_empty(), "bad input must not run: {text}");
    for piece in want {
        assert!(err.contains(piece), "{piece:?} missing from {err:?}");
    }
}

fn path_str(path: &Path) -> &str {
    path.to_str().expect("utf-8 temp path")
}

#[test]
fn a_lab_without_its_grid_or_a_grid_without_its_lab_is_refused() {
    let dir = tempfile::tempdir().expect("temp dir");
    let lab = shared("labs/pathfinder/pathFinderEval1.xml");
    let grid = shared("labs/pathfinder/pathGridEval1.xml");
    let out = ciberpath(&["run", "--lab", path_str(&lab)], dir.path());
    assert_refused(&out, &[path_str(&lab), "add --grid FILE"]);
    let out = ciberpath(&["run", "--grid", path_str(&grid)], dir.path());
    assert_refused(&out, &[path_str(&grid), "add --lab FILE"]);
    // The parameter file's Lab= counts like --lab.
    let params = dir.path().join("params.xml");
    std::fs::write(
        &params,
        format!("<Parameters Lab=\"{}\"/>\n", lab.display()),
    )
    .expect("write params");
    let out = ciberpath(&["run", "--param", path_str(&params)], dir.path());
    assert_refused(&out, &["Lab= in", "Grid= to the parameter file"]);
}

#[test]
fn a_lab_named_x_lab_runs_with_the_x_grid_beside_it_and_says_so() {
    let dir = tempfile::tempdir().expect("temp dir");
    // The built-in maze under gen's names: the same mission as with no files at all.
    std::fs::write(
        dir.path().join("maze-lab.xml"),
        ciberpath::scenario::DEFAULT_LAB_XML,
    )
    .expect("write lab");
    std::fs::write(
        dir.path().join("maze-grid.xml"),
        ciberpath::scenario::DEFAULT_GRID_XML,
    )
    .expect("write grid");
    let out = ciberpath(&["run", "--lab", "maze-lab.xml", "--json"], dir.path());
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("grid: maze-grid.xml (beside the lab)"),
        "{}",
        stderr(&out)
    );
    let beside: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let builtin = ciberpath(&["run", "--json"], dir.path());
    let builtin: serde_json::Value = serde_json::from_slice(&builtin.stdout).expect("JSON");
    assert_eq!(beside["lab"], "maze-lab.xml");
    for key in ["cycles", "start_cell", "token_cell", "pose_error_rms"] {
        assert_eq!(beside[key], builtin[key], "{key}");
    }
}

#[test]
fn a_grid_without_positions_is_refused_naming_the_file() {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("empty-grid.xml"), "<Grid>\n</Grid>\n").expect("write grid");
    let lab = shared("labs/pathfinder/pathFinderEval1.xml");
    let out = ciberpath(
        &["run", "--lab", path_str(&lab), "--grid", "empty-grid.xml"],
        dir.path(),
    );
    assert_refused(&out, &["empty-grid.xml", "no start positions"]);
}

#[test]
fn output_paths_are_checked_before_the_run() {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::create_dir(dir.path().join("pictures.svg")).expect("mkdir");
    std::fs::create_dir(dir.path().join("outdir")).expect("mkdir");
    std::fs::write(dir.path().join("plain"), "x").expect("write");
    for (flag, path, why) in [
        (
            "--render",
            "nodir/out.svg",
            "the folder nodir does not exist",
        ),
        ("--render", "pictures.svg", "is a folder"),
        ("--record", "outdir", "is a folder"),
        ("--replay", "plain/run.html", "plain is not a folder"),
        (
            "--record",
            "nodir/run.json",
            "the folder nodir does not exist",
        ),
        (
            "--plot",
            "nodir/errors.png",
            "the folder nodir does not exist",
        ),
        ("--map", "nodir/run.map", "the folder nodir does not exist"),
        (
            "--path",
            "nodir/run.path",
            "the folder nodir does not exist",
        ),
    ] {
        let out = ciberpath(&["run", flag, path], dir.path());
        assert_refused(&out, &[&format!("{flag} {path}: {why}")]);
    }
    let out = ciberpath(
        &["run", "--map", "run.out", "--path", "run.out"],
        dir.path(),
    );
    assert_refused(&out, &["--map and --path both name run.out"]);
    // Nothing was written on the way.
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .expect("list")
        .map(|e| e.expect("entry").file_name())
        .collect();
    assert_eq!(left.len(), 3, "{left:?}");
}

#[test]
fn each_output_needs_an_extension_it_can_be_written_as() {
    let dir = tempfile::tempdir().expect("temp dir");
    for (flag, path, accepted) in [
        ("--render", "run.gif", ".svg or .png"),
        ("--plot", "errors.jpg", ".png or .svg"),
        ("--replay", "run.htm", ".html"),
        ("--record", "run.txt", ".json"),
        ("--record", "run", ".json"),
    ] {
        let out = ciberpath(&["run", flag, path], dir.path());
        assert_refused(
            &out,
            &[&format!(
                "{flag} {path}: the file name must end in {accepted}"
            )],
        );
    }
}

#[test]
fn the_summary_reads_for_people_and_every_file_is_named_once() {
    let dir = tempfile::tempdir().expect("temp dir");
    let files = [
        ("--map", "run.map"),
        ("--path", "run.path"),
        ("--render", "run.svg"),
        ("--plot", "errors.svg"),
        ("--replay", "run.html"),
        ("--record", "run.json"),
    ];
    let mut args = vec!["run"];
    for (flag, file) in &files {
        args.extend([*flag, *file]);
    }
    let out = ciberpath(&args, dir.path());
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    assert_eq!(text.lines().count(), 1, "{text}");
    assert!(
        text.starts_with("built-in default maze: success in "),
        "{text}"
    );
    for piece in [
        "token at [",
        "found at cycle ",
        "proven at cycle ",
        "(optimal)",
        "score 0 (penalty: lower is better)",
    ] {
        assert!(text.contains(piece), "{piece:?} missing from {text}");
    }
    for debug in ["Some(", "None"] {
        assert!(!text.contains(debug), "{debug} in {text}");
    }
    let err = stderr(&out);
    for (_, file) in &files {
        assert_eq!(
            err.matches(&format!("wrote {file}\n")).count(),
            1,
            "{file} in {err}"
        );
        assert!(dir.path().join(file).is_file(), "{file} not written");
    }
    // The plot asked for as .svg is SVG, as .png a PNG.
    let plot = std::fs::read_to_string(dir.path().join("errors.svg")).expect("plot");
    assert!(plot.starts_with("<svg "), "{:.80}", plot);
    // `render` names its files the same way and writes nothing on stdout.
    let out = ciberpath(
        &[
            "render",
            "run.json",
            "--out",
            "again.png",
            "--plot",
            "errors.png",
        ],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(stdout(&out), "");
    assert_eq!(stderr(&out), "wrote again.png\nwrote errors.png\n");
    let png = std::fs::read(dir.path().join("errors.png")).expect("png");
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"));
}

#[test]
fn a_failed_run_says_what_never_happened_and_exits_1() {
    let dir = tempfile::tempdir().expect("temp dir");
    let lab = shared("labs/pathfinder/pathFinder_PC_Scenario1_lab.xml");
    let grid = shared("labs/pathfinder/pathGridPC_Scenario1.xml");
    let out = ciberpath(
        &[
            "run",
            "--lab",
            path_str(&lab),
            "--grid",
            path_str(&grid),
            "--pos",
            "1",
        ],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let text = stdout(&out);
    for piece in [
        ": FAILED after ",
        "token at [3, 11] never found",
        "nothing left to explore at cycle ",
        "no return from the token (the token cannot be reached from the start)",
        "(penalty: lower is better)",
    ] {
        assert!(text.contains(piece), "{piece:?} missing from {text}");
    }
    for debug in ["Some(", "None", "found at cycle"] {
        assert!(!text.contains(debug), "{debug} in {text}");
    }
}

#[test]
fn a_write_failing_after_the_run_still_prints_the_summary_first() {
    let dir = tempfile::tempdir().expect("temp dir");
    // /dev/full passes every check (its folder exists) and refuses every write.
    let out = ciberpath(&["run", "--map", "/dev/full"], dir.path());
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stdout(&out).starts_with("built-in default maze: success in "),
        "{}",
        stdout(&out)
    );
    assert!(
        stderr(&out).contains("cannot write /dev/full"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn bad_positions_are_bad_input_in_words() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = ciberpath(&["run", "--pos", "0"], dir.path());
    assert_refused(&out, &["--pos", "must be at least 1"]);
    let out = ciberpath(&["run", "--pos", "3"], dir.path());
    assert_refused(
        &out,
        &["grid position 3 does not exist: the built-in default grid has only position 1"],
    );
}

#[test]
fn render_refuses_unclear_requests_before_reading_anything() {
    let dir = tempfile::tempdir().expect("temp dir");
    // --out and --render name the same picture: one of them would be ignored.
    let out = ciberpath(
        &["render", "run.json", "--out", "a.svg", "--render", "b.svg"],
        dir.path(),
    );
    assert_refused(&out, &["--out", "--render", "cannot be used with"]);
    let out = ciberpath(&["render", "run.json"], dir.path());
    assert_refused(&out, &["nothing to draw"]);
    let out = ciberpath(&["render", "run.json", "--out", "nodir/a.svg"], dir.path());
    assert_refused(
        &out,
        &["--out nodir/a.svg: the folder nodir does not exist"],
    );
    let out = ciberpath(&["render", "run.json", "--plot", "errors.html"], dir.path());
    assert_refused(
        &out,
        &["--plot errors.html: the file name must end in .png or .svg"],
    );
    let out = ciberpath(&["render", "missing.json", "--out", "a.svg"], dir.path());
    assert_refused(&out, &["missing.json"]);
}

#[test]
fn json_output_keeps_its_fields_and_a_closed_pipe_is_quiet() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = ciberpath(&["run", "--json"], dir.path());
    assert_eq!(out.status.code(), Some(0));
    let value: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    let mut keys: Vec<&str> = value
        .as_object()
        .expect("an object")
        .keys()
        .map(String::as_str)
        .collect();
    keys.sort_unstable();
    let mut want = vec![
        "lab",
        "seed",
        "success",
        "cycles",
        "token_found_cycle",
        "proven_cycle",
        "returning_cycle",
        "collisions",
        "start_cell",
        "token_cell",
        "return_path_cells",
        "shortest_cells",
        "return_optimal",
        "pose_error_rms",
        "pose_error_max",
        "heading_error_max_deg",
        "score",
        "final_state",
        "looks",
        "decisions",
        // The judge's figures from the simulator's truth (the same for external agents).
        "visiting_led_cycle",
        "end_led_cycle",
        "distance",
        "final_pose",
        "end_reason",
        "cells_moved",
        "cells_to_token",
        "distinct_cells_to_token",
        "cycles_per_cell",
        "quarter_turns",
        "limit_cycles",
        "arc_cycles",
        "stops",
        "spin_cycles",
    ];
    want.sort_unstable();
    assert_eq!(keys, want);
    // The reader goes away before the summary is printed: no panic, the mission's exit code.
    let mut child = Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .arg("run")
        .current_dir(dir.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("ciberpath runs");
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("waits");
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(stderr(&out), "");
}

#[test]
fn the_help_states_the_rule_that_pairs_a_lab_with_its_grid() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = ciberpath(&["run", "--help"], dir.path());
    assert_eq!(out.status.code(), Some(0));
    let help = stdout(&out);
    for piece in [
        "for a lab named X-lab.xml the file X-grid.xml beside it",
        "a grid without a lab is refused",
        "Without --lab and --grid: the built-in default maze and its grid",
        "SimTime of 5000 cycles",
        ".png or .svg",
    ] {
        assert!(help.contains(piece), "{piece:?} missing from {help}");
    }
}
