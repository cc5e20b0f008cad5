//! `bench --agent CMD`: external agents through the real binary. A Python wanderer written from
//! `protocol.md` (port 6000 hard-coded, only a host given) runs two at a time on 127.0.0.2 and
//! 127.0.0.3; faulty agents (a crash at cycle 10, a hang that ignores TERM and leaves a child, no
//! registration, garbage every cycle, an answer every other cycle) each end with their
//! `end_reason`, leave the other runs unchanged, and leave no process and no bound address
//! behind; Ctrl-C stops everything with exit 130; our own agent as an external process runs
//! exactly as in process.
use std::collections::BTreeMap;
use std::net::UdpSocket;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

/// The benches of these tests use the same addresses (127.0.0.2, …): one at a time.
static ADDRESSES: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn addresses() -> std::sync::MutexGuard<'static, ()> {
    ADDRESSES
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

fn ciberpath(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .args(args)
        .output()
        .expect("the ciberpath binary runs")
}

fn peer(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/peers")
        .join(name)
        .display()
        .to_string()
}

fn shared(relative: &str) -> String {
    ciberpath_testdata::path(relative).display().to_string()
}

fn p(path: &Path) -> &str {
    path.to_str().expect("temporary paths are UTF-8")
}

/// The official parameters with another SimTime and CycleTime (ms).
fn params(dir: &Path, sim_time: u32, cycle_time: u32) -> PathBuf {
    let text = std::fs::read_to_string(shared("labs/pathfinder/PathFinderDefaultConfig.xml"))
        .expect("the official parameters");
    let path = dir.join(format!("param-{sim_time}.xml"));
    std::fs::write(
        &path,
        text.replace("SimTime=\"5000\"", &format!("SimTime=\"{sim_time}\""))
            .replace("CycleTime=\"50\"", &format!("CycleTime=\"{cycle_time}\"")),
    )
    .expect("written");
    path
}

/// A `--labs` folder holding the default PathFinder maze once per name.
fn labs(dir: &Path, names: &[&str]) -> PathBuf {
    let labs = dir.join("labs");
    std::fs::create_dir_all(&labs).expect("folder");
    for name in names {
        for (from, to) in [
            ("labs/pathfinder/pathFinderDefault_lab.xml", "lab"),
            ("labs/pathfinder/pathGrid0.xml", "grid"),
        ] {
            std::fs::copy(shared(from), labs.join(format!("{name}-{to}.xml"))).expect("copied");
        }
    }
    labs
}

/// Runs a bench and returns its runs by case name and seed, with the exit code.
fn bench(args: &[&str], json: &Path) -> (Option<i32>, BTreeMap<(String, u64), Value>) {
    let mut all = vec!["bench"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--json", p(json)]);
    let out = ciberpath(&all);
    let text = std::fs::read_to_string(json).unwrap_or_else(|e| {
        panic!(
            "no {}: {e}\n{}",
            json.display(),
            String::from_utf8_lossy(&out.stderr)
        )
    });
    let report: Value = serde_json::from_str(&text).expect("JSON");
    let runs = report["runs"]
        .as_array()
        .expect("runs")
        .iter()
        .map(|r| {
            let key = (
                r["case"].as_str().expect("case").to_string(),
                r["noise_seed"].as_u64().expect("seed"),
            );
            (key, r.clone())
        })
        .collect();
    (out.status.code(), runs)
}

/// The run without its wall time (which differs from one bench to the next).
fn timeless(run: &Value) -> Value {
    let mut run = run.clone();
    if let Some(map) = run.as_object_mut() {
        map.remove("wall_s");
    }
    run
}

/// The processes whose command line holds `marker`.
fn processes_with(marker: &str) -> Vec<String> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir("/proc").expect("/proc").flatten() {
        let cmdline = std::fs::read(entry.path().join("cmdline")).unwrap_or_default();
        let text = String::from_utf8_lossy(&cmdline).replace('\0', " ");
        if text.contains(marker) && !text.contains("cargo") {
            found.push(format!("{}: {text}", entry.file_name().to_string_lossy()));
        }
    }
    found
}

fn assert_addresses_free(count: u8) {
    for k in 2..2 + count {
        let addr = format!("127.0.0.{k}:6000");
        UdpSocket::bind(&addr).unwrap_or_else(|e| panic!("{addr} still bound: {e}"));
    }
}

#[test]
fn the_wanderer_runs_two_at_a_time_on_its_own_addresses() {
    let _one_at_a_time = addresses();
    let dir = tempfile::tempdir().expect("dir");
    let param = params(dir.path(), 400, 50);
    let runs = dir.path().join("runs");
    let agent = format!("python3 {} {{host}}", peer("wanderer.py"));
    let lab = shared("labs/pathfinder/pathFinderDefault_lab.xml");
    let grid = shared("labs/pathfinder/pathGrid0.xml");
    let case = format!("{lab},{grid}");
    let wanderers = |jobs: &str, json: &str| {
        bench(
            &[
                "--case",
                &case,
                "--seeds",
                "4",
                "--jobs",
                jobs,
                "--param",
                p(&param),
                "--agent",
                &agent,
                "--run-dir",
                p(&runs),
                "--timeout",
                "60",
                "--sync-wait",
                "1000",
            ],
            &dir.path().join(json),
        )
    };
    let began = Instant::now();
    let (code, results) = wanderers("2", "w.json");
    let elapsed = began.elapsed().as_secs_f64();
    assert_eq!(
        code,
        Some(1),
        "the wanderer never comes home: every run fails"
    );
    assert_eq!(results.len(), 4);
    let mut hosts = Vec::new();
    let mut wall = 0.0;
    for ((case, seed), run) in &results {
        assert_eq!(run["end_reason"], "sim_time", "{case} {seed}: {run}");
        assert_eq!(run["cycles"], 400);
        assert!(run["cells_moved"].as_u64().expect("cells") > 5, "{run}");
        assert_eq!(run["pose_error_max"], Value::Null);
        wall += run["wall_s"].as_f64().expect("wall");
        let log = std::fs::read_to_string(
            runs.join(format!("pathFinderDefault_lab/seed-{seed}/agent.log")),
        )
        .expect("agent.log");
        let host = log
            .lines()
            .find_map(|l| l.strip_prefix("wanderer on "))
            .unwrap_or_else(|| panic!("no host in {log}"))
            .to_string();
        hosts.push(host);
    }
    hosts.sort();
    hosts.dedup();
    assert!(
        hosts.iter().all(|h| h == "127.0.0.2" || h == "127.0.0.3"),
        "{hosts:?}"
    );
    assert!(
        elapsed < wall,
        "two at a time: {elapsed:.1} s for {wall:.1} s of runs"
    );
    // Lock-step: the same runs again, one at a time, give the same figures.
    let (_, again) = wanderers("1", "w1.json");
    for (key, run) in &results {
        assert_eq!(timeless(run), timeless(&again[key]), "{key:?}");
    }
    assert_addresses_free(2);
}

#[test]
fn faulty_agents_end_with_their_reason_and_leave_nothing_behind() {
    let _one_at_a_time = addresses();
    let dir = tempfile::tempdir().expect("dir");
    let marker = format!("ciberpath-faulty-{}", std::process::id());
    // 40 cycles of 200 ms: an agent that never answers would need 8 s, one that answers every
    // other cycle 4 s; the timeout is between. (The long cycle is also the wanderer's lock-step
    // margin on a loaded machine.)
    let param = params(dir.path(), 40, 200);
    let names = ["crash", "garbage", "hang", "never", "skip", "wander"];
    let labs = labs(dir.path(), &names);
    let agent = format!(
        "if [ {{name}} = wander ]; then exec python3 {w} {{host}}; \
         else exec python3 {f} {{host}} {{name}} {marker}; fi",
        w = peer("wanderer.py"),
        f = peer("faulty.py"),
    );
    let common = |labs: &Path, jobs: &str, json: &str| {
        bench(
            &[
                "--labs",
                p(labs),
                "--seeds",
                "1",
                "--jobs",
                jobs,
                "--param",
                p(&param),
                "--agent",
                &agent,
                "--run-dir",
                p(&dir.path().join("runs")),
                "--timeout",
                "6",
            ],
            &dir.path().join(json),
        )
    };
    let (code, results) = common(&labs, "3", "faulty.json");
    assert_eq!(code, Some(1));
    let run = |name: &str| &results[&(name.to_string(), 1)];
    let expected = [
        ("crash", "agent_exited", Some(3)),
        ("garbage", "sim_time", None),
        ("hang", "timed_out", Some(128 + 9)),
        ("never", "never_registered", Some(128 + 15)),
        ("skip", "sim_time", None),
        ("wander", "sim_time", None),
    ];
    for (name, reason, exit) in expected {
        let r = run(name);
        assert_eq!(r["end_reason"], reason, "{name}: {r}");
        if let Some(exit) = exit {
            assert_eq!(r["agent_exit"], exit, "{name}: {r}");
        }
        assert_eq!(r["success"], false, "{name}");
    }
    // The crash came at cycle 10, the others kept still, the wanderer wandered.
    let crash_cycles = run("crash")["cycles"].as_u64().expect("cycles");
    assert!((9..=14).contains(&crash_cycles), "{crash_cycles}");
    for name in ["garbage", "skip"] {
        assert_eq!(run(name)["cycles"], 40, "{name}");
        assert_eq!(run(name)["cells_moved"], 0, "{name}");
    }
    assert_eq!(run("never")["cycles"], 0);
    // Nothing left: no process, every address bindable.
    assert_eq!(processes_with(&marker), Vec::<String>::new());
    assert_addresses_free(3);
    // The wanderer alone gives the same run as beside the faulty ones.
    let alone = crate::labs(&dir.path().join("alone"), &["wander"]);
    let (_, single) = common(&alone, "1", "alone.json");
    let placeless = |run: &Value| {
        let mut run = timeless(run);
        for field in ["lab", "case_index"] {
            run.as_object_mut().map(|m| m.remove(field));
        }
        run
    };
    assert_eq!(
        placeless(&single[&("wander".to_string(), 1)]),
        placeless(run("wander"))
    );
}

#[test]
fn ctrl_c_stops_every_agent_and_exits_130() {
    let _one_at_a_time = addresses();
    let dir = tempfile::tempdir().expect("dir");
    let marker = format!("ciberpath-interrupted-{}", std::process::id());
    let labs = labs(dir.path(), &["hang1", "hang2"]);
    let agent = format!("exec python3 {} {{host}} hang {marker}", peer("faulty.py"));
    let mut child = Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .args([
            "bench",
            "--labs",
            p(&labs),
            "--seeds",
            "1",
            "--jobs",
            "2",
            "--agent",
            &agent,
        ])
        .args(["--run-dir", p(&dir.path().join("runs")), "--timeout", "60"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("bench runs");
    // Both agents registered and hanging (each has started its sleeping child).
    let until = Instant::now() + Duration::from_secs(20);
    while processes_with(&marker).len() < 4 {
        assert!(Instant::now() < until, "{:?}", processes_with(&marker));
        std::thread::sleep(Duration::from_millis(50));
    }
    let pid = nix::unistd::Pid::from_raw(i32::try_from(child.id()).expect("pid"));
    nix::sys::signal::kill(pid, nix::sys::signal::Signal::SIGINT).expect("SIGINT sent");
    let until = Instant::now() + Duration::from_secs(10);
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        assert!(Instant::now() < until, "bench still running after Ctrl-C");
        std::thread::sleep(Duration::from_millis(20));
    };
    let stderr = std::io::read_to_string(child.stderr.take().expect("stderr")).expect("stderr");
    assert_eq!(status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("interrupted"), "{stderr}");
    assert_eq!(processes_with(&marker), Vec::<String>::new());
    assert_addresses_free(2);
}

#[test]
fn our_agent_as_an_external_process_runs_as_in_process() {
    let _one_at_a_time = addresses();
    let dir = tempfile::tempdir().expect("dir");
    let pathfinder = |f: &str| shared(&format!("labs/pathfinder/{f}"));
    let default = format!(
        "{},{}",
        pathfinder("pathFinderDefault_lab.xml"),
        pathfinder("pathGrid0.xml")
    );
    let eval1 = format!(
        "{},{}",
        pathfinder("pathFinderEval1.xml"),
        pathfinder("pathGridEval1.xml")
    );
    let cases = [
        "--case", &default, "--case", &eval1, "--seeds", "2", "--jobs", "2",
    ];
    let recordings = dir.path().join("recordings");
    let in_recordings = recordings.join("in");
    let in_process = [&cases[..], &["--record-dir", p(&in_recordings)]].concat();
    let (code, ours) = bench(&in_process, &dir.path().join("in.json"));
    assert_eq!(code, Some(0));
    let agent = format!(
        "{} agent -h {{host}} -p {{pos}} -f {{map}}",
        env!("CARGO_BIN_EXE_ciberpath")
    );
    let mut external = cases.to_vec();
    let runs = dir.path().join("runs");
    // A wait for the answer longer than any scheduling delay, shorter than the agent's own
    // 2 s silence limit.
    external.extend_from_slice(&[
        "--agent",
        &agent,
        "--run-dir",
        p(&runs),
        "--sync-wait",
        "1000",
    ]);
    let external_recordings = recordings.join("ext");
    external.extend_from_slice(&["--record-dir", p(&external_recordings), "--worst", "1"]);
    let (code, theirs) = bench(&external, &dir.path().join("ext.json"));
    assert_eq!(code, Some(0));
    assert_eq!(ours.len(), 4);
    // The external run of the highest ratio, the first in run order on a tie: the one
    // `--worst 1` draws.
    let ratio = |run: &Value| run["ratio"].as_f64().expect("a ratio");
    let order = |run: &Value| (run["case_index"].as_u64(), run["noise_seed"].as_u64());
    let worst_key = theirs
        .iter()
        .max_by(|a, b| {
            ratio(a.1)
                .total_cmp(&ratio(b.1))
                .then(order(b.1).cmp(&order(a.1)))
        })
        .map(|(key, _)| key.clone())
        .expect("runs");
    assert_eq!(worst_key.0, "pathFinderEval1", "Eval1 is the harder lab");
    for (key, a) in &ours {
        let b = &theirs[key];
        for field in [
            "success",
            "cycles",
            "collisions",
            "return_path_cells",
            "return_optimal",
            "token_found_cycle",
            "cells_moved",
            "cells_to_token",
            "distinct_cells_to_token",
            "cycles_per_cell",
            "distance",
            "final_pose",
            "score",
            "end_led_cycle",
            "visiting_led_cycle",
            "end_reason",
            "map_score",
            "path_score",
        ] {
            assert_eq!(a[field], b[field], "{key:?} {field}");
        }
        // The agent decides at the Measures of cycle t, the simulator lights it at t + 1.
        assert_eq!(
            a["returning_cycle"].as_u64().map(|c| c + 1),
            b["returning_cycle"].as_u64(),
            "{key:?}"
        );
        assert_eq!(b["agent_exit"], 0);
        // The map file our agent wrote over UDP scores as the one it keeps in process.
        assert!(b["map_score"].as_f64().is_some_and(|s| s > 0.0), "{b}");
        let map = runs.join(format!("{}/seed-{}/agent.map", key.0, key.1));
        assert!(
            std::fs::metadata(&map).is_ok_and(|m| m.len() > 0),
            "{}",
            map.display()
        );
        // Both runs were recorded, and `render` draws either; `--worst 1` drew the worst
        // external run (an Eval1 seed, the highest ratio), and only it.
        let drawn = external_recordings.join(format!("{}/seed-{}.svg", key.0, key.1));
        let worst = *key == worst_key;
        assert_eq!(drawn.exists(), worst, "{}", drawn.display());
        assert_eq!(drawn.with_extension("html").exists(), worst);
        for side in ["in", "ext"] {
            let recording = recordings.join(format!("{side}/{}/seed-{}.json", key.0, key.1));
            let picture = dir.path().join(format!("{side}-{}-{}.svg", key.0, key.1));
            let out = ciberpath(&["render", p(&recording), "--out", p(&picture)]);
            assert!(
                out.status.success(),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
            let svg = std::fs::read_to_string(&picture).expect("the picture");
            assert!(svg.contains("<svg"), "{}", picture.display());
        }
    }
}
