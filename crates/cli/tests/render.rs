//! Pictures of a run: the SVG is pinned by a golden file, and the replay page is played in a real
//! headless Chromium.
//!
//! The golden input is a recorded run (`golden/render_run.json`: generated maze 3 with 10 %
//! loops, noise seed 1, frames thinned to every 5th cycle) and the golden output its SVG
//! (`golden/render_run.svg`). Rendering is checked against the recorded run, so a change in the
//! agent does not break the picture test; re-bless both after a change of the renderer (or to
//! refresh the run) with
//!
//! ```sh
//! BLESS=1 cargo test -p ciberpath --test render
//! ```
//!
//! then look at the new SVG before committing it.
use std::path::{Path, PathBuf};

use ciberpath::record::Recording;
use ciberpath::scenario::{pathfinder_params, Scenario};
use ciberpath_agent::testmaze::TestMaze;
use ciberpath_agent::AgentConfig;
use ciberpath_proto::{Grid, Lab, Params};

fn golden(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(name)
}

/// Blessing writes the golden input that other tests read: they take turns.
static GOLDEN: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// The text of the `<g id="ID">` group (groups here do not nest).
fn group<'a>(svg: &'a str, id: &str) -> &'a str {
    let open = format!("<g id=\"{id}\"");
    let start = svg
        .find(&open)
        .unwrap_or_else(|| panic!("group {id} missing"));
    let len = svg[start..].find("</g>").expect("group closed");
    &svg[start..start + len]
}

fn bless() -> bool {
    std::env::var_os("BLESS").is_some_and(|v| v != "0" && !v.is_empty())
}

/// A live run on generated maze 3 (10 % loops), noise seed 1, recorded.
fn record_run() -> Recording {
    let maze = TestMaze::generate(3, 0.1);
    let name = "generated-3";
    let scenario = Scenario {
        lab: Lab::parse(&maze.to_lab_xml(name), name).expect("generated lab"),
        grid: Grid::parse(&maze.to_grid_xml(90.0), name).expect("generated grid"),
        params: pathfinder_params(Params::default()),
        lab_source: name.into(),
    };
    let start = [maze.start().row, maze.start().col];
    let token = [maze.token().row, maze.token().col];
    let mut rec = Recording::new(maze.to_lab_xml(name), start, Some(token));
    let report =
        ciberpath::run::run_observed(&scenario, 1, 1, AgentConfig::default(), |o| rec.observe(o))
            .expect("run");
    assert!(
        report.success,
        "the recorded run should succeed: {report:?}"
    );
    rec
}

#[test]
fn svg_matches_the_golden_file() {
    let _turn = GOLDEN.lock().unwrap_or_else(|e| e.into_inner());
    let input = golden("render_run.json");
    let output = golden("render_run.svg");
    if bless() {
        let mut rec = record_run();
        let last = rec.frames.last().map(|f| f.t);
        rec.frames.retain(|f| f.t % 5 == 0 || Some(f.t) == last);
        let json = serde_json::to_string(&rec).expect("encodes");
        std::fs::write(&input, json).expect("write golden input");
    }
    let json = std::fs::read_to_string(&input)
        .unwrap_or_else(|e| panic!("{}: {e} (bless with BLESS=1)", input.display()));
    let rec: Recording = serde_json::from_str(&json).expect("golden recording parses");
    let svg = ciberpath::render::svg::render(&rec).expect("renders");
    if bless() {
        std::fs::write(&output, &svg).expect("write golden svg");
        eprintln!("blessed {} and {}", input.display(), output.display());
    }
    let want = std::fs::read_to_string(&output)
        .unwrap_or_else(|e| panic!("{}: {e} (bless with BLESS=1)", output.display()));
    if svg != want {
        let actual = Path::new(env!("CARGO_TARGET_TMPDIR")).join("render_run.actual.svg");
        let _ = std::fs::write(&actual, &svg);
        let line = svg
            .lines()
            .zip(want.lines())
            .position(|(a, b)| a != b)
            .map_or(svg.lines().count().min(want.lines().count()), |i| i);
        panic!(
            "SVG differs from {} at line {} (actual written to {}); re-bless with BLESS=1 if the change is intended",
            output.display(),
            line + 1,
            actual.display()
        );
    }
}

#[test]
fn the_picture_shows_what_the_run_did() {
    let _turn = GOLDEN.lock().unwrap_or_else(|e| e.into_inner());
    let json = std::fs::read_to_string(golden("render_run.json")).expect("golden recording");
    let rec: Recording = serde_json::from_str(&json).expect("parses");
    let svg = ciberpath::render::svg::render(&rec).expect("renders");
    // One polygon per true wall, one line per cell side, both trajectories, the return path
    // with one point per cell of the kept path, the legend.
    let lab = Lab::parse(&rec.lab_xml, "lab").expect("lab");
    assert_eq!(svg.matches("<polygon ").count(), lab.walls.len());
    let segments = 14 * 7 * 2 + 14 + 7;
    assert_eq!(group(&svg, "belief").matches("<line ").count(), segments);
    assert!(!rec.return_path.is_empty());
    let path_line = svg
        .lines()
        .find(|l| l.starts_with("<polyline id=\"return-path\""))
        .expect("return path drawn");
    assert_eq!(
        path_line.matches(',').count(),
        rec.return_path.len(),
        "{path_line}"
    );
    assert_eq!(
        group(&svg, "visited").matches("<rect ").count(),
        rec.visits.len()
    );
    // Every cell was visited but the two the agent never needed (bottom left).
    assert_eq!(rec.visits.len(), 14 * 7 - 2);
    for id in [
        "true-trajectory",
        "estimated-trajectory",
        "legend",
        "start",
        "token",
    ] {
        assert!(svg.contains(&format!("id=\"{id}\"")), "{id} missing");
    }
    // This run classified every wall it saw correctly: nothing is drawn in the "wrong" red.
    assert!(!group(&svg, "belief").contains("#d7191c"));
}
