//! `bench --challenge c1..c5 --agent CMD` and `gen --challenge` through the real binary: the
//! test wanderer (`peers/wanderer.py`, port 6000 hard-coded) laps the official C1 lab and a
//! generated one, and its `lap_points` equal the score of the same run served by `ciberpath
//! serve --scoring 1`; agents that leave known map and path files (the references themselves,
//! one wrong character, an out-and-back path, a shortest tour) get the expected `map_score` and
//! `path_score` at C2, C3 and C4; our agent in process refuses a challenge. Every run is short
//! (a few hundred cycles, read over the challenge's parameters with `--param`).
use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

/// The benches and servers of these tests use the same addresses: one at a time.
static ADDRESSES: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn addresses() -> std::sync::MutexGuard<'static, ()> {
    ADDRESSES
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

fn ciberpath(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("the ciberpath binary runs")
}

fn shared(relative: &str) -> String {
    ciberpath_testdata::path(relative).display().to_string()
}

fn wanderer() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/peers/wanderer.py")
        .display()
        .to_string()
}

fn p(path: &Path) -> &str {
    path.to_str().expect("temporary paths are UTF-8")
}

/// A parameter file that only shortens the run (read over the challenge's parameters).
fn short(dir: &Path, sim_time: u32) -> PathBuf {
    let path = dir.join("short.xml");
    std::fs::write(&path, format!("<Parameters SimTime=\"{sim_time}\"/>")).expect("written");
    path
}

/// The runs of a bench (`--json` added), with its exit code.
fn bench(dir: &Path, args: &[&str]) -> (Option<i32>, Vec<Value>) {
    let json = dir.join("bench.json");
    let mut all = vec!["bench", "--json", p(&json)];
    all.extend_from_slice(args);
    let out = ciberpath(dir, &all);
    let text = std::fs::read_to_string(&json).unwrap_or_else(|e| {
        panic!(
            "no bench JSON: {e}\n{}",
            String::from_utf8_lossy(&out.stderr)
        )
    });
    let report: Value = serde_json::from_str(&text).expect("JSON");
    let runs = report["runs"].as_array().expect("runs").clone();
    (out.status.code(), runs)
}

/// The score `serve --scoring 1` gives the wanderer on `lab`/`grid` with `param`, noise seed 1:
/// the simulator's own count, from its `--json` outcome.
fn served_c1_score(dir: &Path, lab: &str, grid: &str, param: &Path) -> (i64, i64) {
    let outcome = dir.join("served.json");
    let host = "127.0.0.9";
    let mut server = Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .current_dir(dir)
        .args([
            "serve",
            "--lab",
            lab,
            "--grid",
            grid,
            "--param",
            p(param),
            "--scoring",
            "1",
            "--seed",
            "1",
            "--bind",
            host,
            "--sync",
            "--autostart",
            "1",
            "--exit-on-finish",
            "--json",
            p(&outcome),
        ])
        .spawn()
        .expect("serve starts");
    std::thread::sleep(std::time::Duration::from_millis(300));
    let agent = Command::new("python3")
        .args([&wanderer(), host])
        .output()
        .expect("the wanderer runs");
    assert!(agent.status.success(), "{agent:?}");
    let status = server.wait().expect("serve ends");
    assert!(status.success(), "{status:?}");
    let served: Value =
        serde_json::from_str(&std::fs::read_to_string(&outcome).expect("outcome")).expect("JSON");
    let robot = &served["robots"][0];
    (
        robot["score"].as_i64().expect("score"),
        robot["collisions"].as_i64().expect("collisions"),
    )
}

/// The one run of a C1 bench of the wanderer (`args` after the agent and the 300-cycle
/// parameters), checked against the simulator's own score of the same run served with `lab`,
/// `grid` and `config` cut to 300 cycles: the lap points are that score.
fn assert_laps_are_the_simulators(
    dir: &Path,
    args: &[&str],
    lab: &str,
    grid: &str,
    config: &str,
) -> Value {
    let param = short(dir, 300);
    let agent = format!("python3 {} {{host}}", wanderer());
    let mut all = vec![
        "--challenge",
        "c1",
        "--agent",
        &agent,
        "--seeds",
        "1",
        "--param",
        p(&param),
    ];
    all.extend_from_slice(args);
    let (code, runs) = bench(dir, &all);
    assert_eq!(runs.len(), 1);
    let run = runs[0].clone();
    let config = std::fs::read_to_string(config).expect("the config");
    let served_param = dir.join("c1-300.xml");
    std::fs::write(
        &served_param,
        config.replace("SimTime=\"5000\"", "SimTime=\"300\""),
    )
    .expect("written");
    let served = served_c1_score(dir, lab, grid, &served_param);
    let laps = run["lap_points"].as_i64().expect("lap points");
    assert_eq!(
        (laps, run["collisions"].as_i64().expect("collisions")),
        served,
        "{run}"
    );
    assert_eq!(run["score"].as_i64(), Some(laps));
    // +10 per loop cell entered in order, −5 per collision (C1's CollisionWallPenalty).
    assert_eq!((laps + 5 * served.1) % 10, 0, "{run}");
    assert!(
        laps >= 10,
        "the wanderer drives into the loop's second cell: {run}"
    );
    assert_eq!(run["end_reason"], "sim_time");
    assert_eq!(
        run["success"], true,
        "SimTime without EndLed, lap points won: {run}"
    );
    assert_eq!((code, run["challenge"].as_str()), (Some(0), Some("c1")));
    run
}

#[test]
fn lap_points_on_the_official_c1_lab_are_the_simulators_score() {
    let _one = addresses();
    let dir = tempfile::tempdir().expect("dir");
    let run = assert_laps_are_the_simulators(
        dir.path(),
        &["--official-labs", &shared("labs/rmi-2122")],
        &shared("labs/rmi-2122/C1-lab.xml"),
        &shared("labs/rmi-2122/C1-grid.xml"),
        &shared("labs/rmi-2122/C1-config.xml"),
    );
    assert_eq!(run["case"], "C1");
    // bench compare reads a challenge bench like any other.
    let json = dir.path().join("bench.json");
    let compared = ciberpath(dir.path(), &["bench", "compare", p(&json), p(&json)]);
    assert_eq!(compared.status.code(), Some(0), "{compared:?}");
    let table = String::from_utf8_lossy(&compared.stdout);
    assert!(table.contains("| successes | 1 | 1 |"), "{table}");
}

#[test]
fn lap_points_on_a_generated_c1_lab_are_the_simulators_score() {
    let _one = addresses();
    let dir = tempfile::tempdir().expect("dir");
    let labs = dir.path().join("labs");
    let made = ciberpath(
        dir.path(),
        &[
            "gen",
            "--challenge",
            "c1",
            "--seed",
            "4",
            "--heading",
            "0",
            "--out",
            p(&labs),
        ],
    );
    assert!(made.status.success(), "{made:?}");
    let name = "gen-c1-s4-000";
    let file = |kind: &str| {
        labs.join(format!("{name}-{kind}.xml"))
            .display()
            .to_string()
    };
    let run = assert_laps_are_the_simulators(
        dir.path(),
        &["--labs", p(&labs)],
        &file("lab"),
        &file("grid"),
        &file("config"),
    );
    assert_eq!(run["case"], name);
}

/// An agent that leaves `map` and `path` (when given) at `{map}` / `{path}`, then wanders.
fn copying_agent(map: Option<&Path>, path: Option<&Path>) -> String {
    let mut command = String::new();
    for (file, placeholder) in [(map, "{map}"), (path, "{path}")] {
        if let Some(file) = file {
            command.push_str(&format!("cp {} {placeholder} && ", p(file)));
        }
    }
    command + &format!("exec python3 {} {{host}}", wanderer())
}

/// The (map_score, map_score_max, path_score) of one short run at `challenge` on its official
/// lab with the agent's files.
fn scores(
    dir: &Path,
    challenge: &str,
    map: Option<&Path>,
    path: Option<&Path>,
) -> [Option<f64>; 3] {
    let param = short(dir, 60);
    let (_, runs) = bench(
        dir,
        &[
            "--challenge",
            challenge,
            "--agent",
            &copying_agent(map, path),
            "--seeds",
            "1",
            "--param",
            p(&param),
            "--official-labs",
            &shared("labs/rmi-2122"),
        ],
    );
    let run = &runs[0];
    assert_eq!(
        run["success"], false,
        "the wanderer never lights EndLed: {run}"
    );
    ["map_score", "map_score_max", "path_score"].map(|f| run[f].as_f64())
}

/// A shortest closed tour through the targets of a `planning.out`, as a path file: breadth-first
/// between the consecutive targets of its tour line, over the open passages of its map.
fn tour_path(planning: &str) -> String {
    let lines: Vec<Vec<char>> = planning.lines().map(|l| l.chars().collect()).collect();
    // Half-cell position (u, v) from the start is at line 13 − v, column 27 + u (0-based): the
    // cell (dx, dy) at (2·dx, 2·dy), the passage between two cells at their midpoint.
    let at = |u: i32, v: i32| {
        let (line, col) = (13 - v, 27 + u);
        usize::try_from(line)
            .ok()
            .zip(usize::try_from(col).ok())
            .and_then(|(l, c)| lines.get(l)?.get(c).copied())
            .unwrap_or(' ')
    };
    let mut targets = std::collections::BTreeMap::new();
    for dy in -7..7 {
        for dx in -14..14 {
            if let Some(d) = at(2 * dx, 2 * dy).to_digit(10) {
                targets.insert(d, (dx, dy));
            }
        }
    }
    let order: Vec<u32> = lines[27]
        .iter()
        .collect::<String>()
        .split_whitespace()
        .map(|id| id.parse().expect("a target id"))
        .collect();
    let mut cells = vec![(0, 0)];
    for pair in order.windows(2) {
        let (from, to) = (targets[&pair[0]], targets[&pair[1]]);
        let mut before = std::collections::BTreeMap::from([(from, from)]);
        let mut queue = VecDeque::from([from]);
        while let Some((x, y)) = queue.pop_front() {
            for (sx, sy) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
                let next = (x + sx, y + sy);
                let open = at(2 * x + sx, 2 * y + sy) == 'X';
                if open && !before.contains_key(&next) {
                    before.insert(next, (x, y));
                    queue.push_back(next);
                }
            }
        }
        let mut leg = vec![to];
        while *leg.last().expect("a cell") != from {
            leg.push(before[leg.last().expect("a cell")]);
        }
        cells.extend(leg.into_iter().rev().skip(1));
    }
    cells
        .iter()
        .map(|(x, y)| format!("{} {}\n", 2 * x, 2 * y))
        .collect()
}

#[test]
fn the_agents_files_get_the_official_scores_of_each_challenge() {
    let _one = addresses();
    let dir = tempfile::tempdir().expect("dir");
    let d = dir.path();
    let write = |name: &str, text: &str| {
        let path = d.join(name);
        std::fs::write(&path, text).expect("written");
        path
    };
    // C2: mapping.out itself scores 10 per character (3110); one `X` made a wall costs 15.
    let mapping = std::fs::read_to_string(shared("golden/sim-outputs/C2-mapping.out")).expect("C2");
    let perfect = write("c2.map", &mapping);
    assert_eq!(
        scores(d, "c2", Some(&perfect), None),
        [Some(3110.0), Some(3110.0), None]
    );
    let at = mapping.find('X').expect("an X");
    let mut wrong = mapping.clone();
    wrong.replace_range(at..at + 1, "|");
    let wrong = write("c2-wrong.map", &wrong);
    assert_eq!(
        scores(d, "c2", Some(&wrong), None),
        [Some(3095.0), Some(3110.0), None]
    );
    // C3 scores the path only: out and back visits target 0 of 3 (76 / 76 − 2/3); the tour, 1.
    let c3 = std::fs::read_to_string(shared("golden/sim-outputs/C3-planning.out")).expect("C3");
    let out_and_back = write("back.path", "0 0\n2 0\n0 0\n");
    let [map, max, path] = scores(d, "c3", Some(&perfect), Some(&out_and_back));
    assert_eq!((map, max), (None, None));
    assert!(
        (path.expect("scored") - 1.0 / 3.0).abs() < 1e-12,
        "{path:?}"
    );
    let tour = tour_path(&c3);
    assert_eq!(
        tour.lines().count(),
        39,
        "76 units of 2 and both ends:\n{tour}"
    );
    let tour = write("c3.path", &tour);
    assert_eq!(scores(d, "c3", None, Some(&tour))[2], Some(1.0));
    // C4: the map against planning.out (its digits, 3130), the best tour 1.
    let c4 = std::fs::read_to_string(shared("golden/sim-outputs/C4-planning.out")).expect("C4");
    let c4_map = write("c4.map", &c4);
    let c4_tour = write("c4.path", &tour_path(&c4));
    assert_eq!(
        scores(d, "c4", Some(&c4_map), Some(&c4_tour)),
        [Some(3130.0), Some(3130.0), Some(1.0)]
    );
    // The C2 map at C4 has `I` where planning.out has `0`, and C4's other walls.
    let [c2_at_c4, _, none] = scores(d, "c4", Some(&perfect), None);
    assert!(c2_at_c4.expect("scored") < 3130.0);
    assert_eq!(none, None, "no path file, no path score");
}

#[test]
fn our_agents_challenge_runs_are_recorded_as_run_records_them() {
    let dir = tempfile::tempdir().expect("dir");
    let labs = shared("labs/rmi-2122");
    // Runs `command` on the official C3 lab, seed 1, and reads back the recording at `file`.
    let recording = |command: &[&str], file: &str| {
        let args = [command, &["--challenge", "c3", "--official-labs", &labs]].concat();
        let out = ciberpath(dir.path(), &args);
        assert!(out.status.success(), "{args:?}: {out:?}");
        std::fs::read(dir.path().join(file)).expect("the recording")
    };
    let bench = ["bench", "--seeds", "1", "--record-dir", "r", "--worst", "1"];
    let recorded = recording(&bench, "r/C3/seed-1.json");
    // The same bytes as `run --challenge c3 --seed 1 --record`.
    let run = recording(&["run", "--seed", "1", "--record", "run.json"], "run.json");
    assert!(recorded == run, "bench and run record the same run alike");
    let value: serde_json::Value = serde_json::from_slice(&recorded).expect("JSON");
    assert_eq!(value["challenge"]["challenge"], "c3");
    let verdict = value["challenge"]["verdict"].as_str().expect("a verdict");
    assert!(
        verdict.starts_with("C3 success: path 1, 3 of 3 targets"),
        "{verdict}"
    );
    for drawn in ["r/C3/seed-1.svg", "r/C3/seed-1.html"] {
        assert!(dir.path().join(drawn).is_file(), "{drawn} drawn");
    }
    // A C1 loop has no maze flags; a missing official folder is named.
    let loops = ciberpath(
        dir.path(),
        &[
            "bench",
            "--challenge",
            "c1",
            "--agent",
            "true",
            "--generate",
            "1",
            "--loops",
            "0.2",
        ],
    );
    assert_eq!(loops.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&loops.stderr).contains("--loops does not apply"));
    let missing = ciberpath(
        dir.path(),
        &[
            "bench",
            "--challenge",
            "c2",
            "--agent",
            "true",
            "--official-labs",
            "nowhere",
        ],
    );
    assert_eq!(missing.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("nowhere/C2-lab.xml does not exist"));
}

#[test]
fn gen_challenge_labs_are_seeded_and_complete() {
    let dir = tempfile::tempdir().expect("dir");
    let run = |out: &str| {
        let made = ciberpath(
            dir.path(),
            &[
                "gen",
                "--challenge",
                "c5",
                "--seed",
                "3",
                "--count",
                "2",
                "--out",
                out,
            ],
        );
        assert!(made.status.success(), "{made:?}");
        String::from_utf8_lossy(&made.stdout).into_owned()
    };
    let (a, b) = (run("a"), run("b"));
    assert_eq!(a, b);
    assert!(a.starts_with("gen-c5-s3-000: start ["), "{a}");
    let mut names: Vec<String> = std::fs::read_dir(dir.path().join("a"))
        .expect("a folder")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names.len(), 6, "{names:?}");
    for name in &names {
        let a = std::fs::read(dir.path().join("a").join(name)).expect("a");
        assert_eq!(
            a,
            std::fs::read(dir.path().join("b").join(name)).expect("b"),
            "{name}"
        );
    }
    let lab = std::fs::read_to_string(dir.path().join("a/gen-c5-s3-000-lab.xml")).expect("lab");
    assert_eq!(
        lab.matches("<Target ").count(),
        4,
        "start and 3 targets: {lab}"
    );
    assert!(
        lab.contains("Height=\"5\"") && lab.contains("Height=\"3\""),
        "C5 beacons: {lab}"
    );
    let config =
        std::fs::read_to_string(dir.path().join("a/gen-c5-s3-000-config.xml")).expect("config");
    assert!(config.contains("BeaconSensor=\"On\"") && config.contains("CompassSensor=\"Off\""));
    let refused = ciberpath(
        dir.path(),
        &[
            "gen",
            "--challenge",
            "c1",
            "--min-distance",
            "3",
            "--out",
            "c",
        ],
    );
    assert_eq!(refused.status.code(), Some(2));
}

#[test]
fn a_challenge_bench_does_not_name_each_servers_reference_file() {
    let _one = addresses();
    let dir = tempfile::tempdir().expect("dir");
    let param = short(dir.path(), 40);
    let json = dir.path().join("bench.json");
    let out = ciberpath(
        dir.path(),
        &[
            "bench",
            "--json",
            p(&json),
            "--challenge",
            "c2",
            "--agent",
            &copying_agent(None, None),
            "--seeds",
            "2",
            "--param",
            p(&param),
            "--official-labs",
            &shared("labs/rmi-2122"),
        ],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    let report: Value =
        serde_json::from_str(&std::fs::read_to_string(&json).expect("a bench JSON")).expect("JSON");
    // Both runs were scored against the mapping.out their server wrote…
    let runs = report["runs"].as_array().expect("runs");
    assert_eq!(runs.len(), 2);
    assert!(
        runs.iter().all(|r| r["map_score_max"] == 3110.0),
        "{report}"
    );
    // …and the servers said nothing of it: the bench names only the files asked for.
    assert!(!stderr.contains("mapping.out"), "{stderr}");
    assert!(stderr.contains("wrote"), "the JSON is named: {stderr}");
}
