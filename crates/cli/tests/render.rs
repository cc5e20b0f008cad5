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
        distance_fields: Default::default(),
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
    // Each visited cell once, the start and every cell of the way home among them.
    let mut cells: Vec<[i32; 2]> = rec.visits.iter().map(|v| [v[1], v[2]]).collect();
    cells.sort();
    cells.dedup();
    assert_eq!(cells.len(), rec.visits.len());
    for cell in rec.return_path.iter().chain([&rec.start_cell]) {
        assert!(cells.binary_search(cell).is_ok(), "{cell:?} not visited");
    }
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

/// Headless Chromium: `$CHROMIUM`, else `chromium` / `chromium-browser` on the PATH.
fn chromium() -> Option<PathBuf> {
    if let Some(path) = std::env::var_os("CHROMIUM") {
        return Some(PathBuf::from(path));
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .flat_map(|dir| ["chromium", "chromium-browser"].map(|name| dir.join(name)))
        .find(|p| p.is_file())
}

/// Runs headless Chromium with the flags this machine needs (no sandbox as root, no network
/// chatter, a fresh profile), killing it after a minute.
fn run_chromium(browser: &Path, profile: &Path, args: &[String]) -> std::process::Output {
    let child = std::process::Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start {}: {e}", browser.display()));
    let id = child.id();
    let (done, wait) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = done.send(child.wait_with_output());
    });
    match wait.recv_timeout(std::time::Duration::from_secs(60)) {
        Ok(output) => output.expect("chromium output"),
        Err(_) => {
            let _ = std::process::Command::new("kill")
                .arg(id.to_string())
                .status();
            panic!("chromium did not finish within a minute");
        }
    }
}

#[test]
fn the_replay_plays_in_headless_chromium() {
    let Some(browser) = chromium() else {
        if std::env::var("CI").as_deref() == Ok("true") {
            panic!("chromium not found (CI=true): .ci/run installs Debian's chromium");
        }
        eprintln!("SKIPPED the_replay_plays_in_headless_chromium: no chromium on the PATH");
        return;
    };
    let json = {
        let _turn = GOLDEN.lock().unwrap_or_else(|e| e.into_inner());
        std::fs::read_to_string(golden("render_run.json")).expect("golden recording")
    };
    let rec: Recording = serde_json::from_str(&json).expect("parses");
    let html = ciberpath::render::replay::render(&rec).expect("renders");
    let dir = tempfile::tempdir().expect("temp dir");
    let page = dir.path().join("replay.html");
    std::fs::write(&page, &html).expect("write page");
    let url = format!("file://{}#autoplay", page.display());

    // The page clicks its own Play button and reports into <pre id="result">.
    let output = run_chromium(
        &browser,
        &dir.path().join("profile-dom"),
        &[
            "--virtual-time-budget=6000".into(),
            "--dump-dom".into(),
            url.clone(),
        ],
    );
    let dom = String::from_utf8_lossy(&output.stdout);
    let result = dom
        .split("<pre id=\"result\">")
        .nth(1)
        .and_then(|rest| rest.split("</pre>").next())
        .unwrap_or("");
    assert!(
        result.starts_with("PASS cycle 0 to ") && result.ends_with(" errors 0"),
        "the replay did not play: result {result:?}; stderr {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let after: u32 = result
        .trim_start_matches("PASS cycle 0 to ")
        .trim_end_matches(" errors 0")
        .parse()
        .expect("a cycle number");
    assert!(after > 50, "only reached cycle {after}");
    assert!(
        dom.contains("<div id=\"errors\"></div>"),
        "the page shows errors: {dom:.3000}"
    );

    // A screenshot to look at (mid-run: 1.5 s of play), kept in the target directory.
    let shot = Path::new(env!("CARGO_TARGET_TMPDIR")).join("replay.png");
    let _ = std::fs::remove_file(&shot);
    let output = run_chromium(
        &browser,
        &dir.path().join("profile-shot"),
        &[
            "--virtual-time-budget=1500".into(),
            "--window-size=1200,800".into(),
            format!("--screenshot={}", shot.display()),
            url,
        ],
    );
    let png = std::fs::read(&shot).unwrap_or_else(|e| {
        panic!(
            "no screenshot {}: {e}; stderr {}",
            shot.display(),
            String::from_utf8_lossy(&output.stderr)
        )
    });
    assert!(png.starts_with(b"\x89PNG") && png.len() > 10_000);
    eprintln!("replay screenshot: {}", shot.display());
}

#[test]
fn run_and_render_write_every_picture() {
    let dir = tempfile::tempdir().expect("temp dir");
    let file = |name: &str| dir.path().join(name);
    let bin = env!("CARGO_BIN_EXE_ciberpath");
    let status = std::process::Command::new(bin)
        .arg("run")
        .arg("--render")
        .arg(file("run.svg"))
        .arg("--plot")
        .arg(file("errors.png"))
        .arg("--replay")
        .arg(file("replay.html"))
        .arg("--record")
        .arg(file("run.json"))
        .stdout(std::process::Stdio::null())
        .status()
        .expect("ciberpath runs");
    assert!(status.success(), "run on the default maze: {status}");
    let status = std::process::Command::new(bin)
        .arg("render")
        .arg(file("run.json"))
        .arg("--out")
        .arg(file("again.svg"))
        .status()
        .expect("ciberpath runs");
    assert!(status.success());
    let status = std::process::Command::new(bin)
        .arg("render")
        .arg(file("run.json"))
        .arg("--out")
        .arg(file("run.png"))
        .status()
        .expect("ciberpath runs");
    assert!(status.success());
    // The recording draws the same picture again; the PNGs are PNGs of a sensible size.
    let svg = std::fs::read_to_string(file("run.svg")).expect("svg written");
    assert_eq!(
        std::fs::read_to_string(file("again.svg")).expect("svg"),
        svg
    );
    assert!(svg.starts_with("<svg ") && svg.contains("ciberpath default maze"));
    for png in ["errors.png", "run.png"] {
        let bytes = std::fs::read(file(png)).expect("png written");
        assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"), "{png}");
        let width = u32::from_be_bytes([bytes[16], bytes[17], bytes[18], bytes[19]]);
        assert!(width >= 800, "{png} is {width} px wide");
    }
    let html = std::fs::read_to_string(file("replay.html")).expect("html written");
    assert!(html.contains("\"frames\":[") && !html.contains("<script src"));
    // Nothing asked for is an error (exit 2), and so is an unknown picture format.
    let status = std::process::Command::new(bin)
        .arg("render")
        .arg(file("run.json"))
        .arg("--out")
        .arg(file("run.gif"))
        .stderr(std::process::Stdio::null())
        .status()
        .expect("ciberpath runs");
    assert_eq!(status.code(), Some(2));
}
