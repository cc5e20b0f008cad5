//! `docs/cluster/local-array.sh`, the local stand-in for a cluster job array: its shards, run as
//! separate processes side by side and merged, give the unsharded bench — byte for byte for our
//! agent in process, apart from `wall_s` for an external agent (the Python wanderer of
//! `tests/peers`).
use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn p(path: &Path) -> &str {
    path.to_str().expect("temporary paths are UTF-8")
}

/// Runs the stand-in with `shards` shards into `out`; the merge's exit code.
fn local_array(shards: usize, out: &Path, bench: &[&str]) -> Option<i32> {
    let script = workspace().join("docs/cluster/local-array.sh");
    let output = Command::new("sh")
        .arg(script)
        .arg(shards.to_string())
        .arg(out)
        .args(bench)
        .env("CIBERPATH", env!("CARGO_BIN_EXE_ciberpath"))
        .output()
        .expect("sh runs");
    assert!(
        output.status.code().is_some_and(|c| c <= 1),
        "{:?}: {}",
        output.status,
        String::from_utf8_lossy(&output.stderr)
    );
    output.status.code()
}

fn bench(args: &[&str], json: &Path) -> Option<i32> {
    Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .arg("bench")
        .args(args)
        .args(["--json", p(json)])
        .output()
        .expect("ciberpath runs")
        .status
        .code()
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn the_local_array_of_our_agent_merges_into_the_whole_bench_byte_for_byte() {
    let dir = tempfile::tempdir().expect("dir");
    let args = ["--generate", "5", "--seeds", "2", "--jobs", "1"];
    let out = dir.path().join("array");
    assert_eq!(local_array(3, &out, &args), Some(0));
    for i in 0..3 {
        assert!(
            read(&out.join(format!("shard-{i}.json"))).contains(&format!("\"shard\": \"{i}/3\""))
        );
    }
    let whole = dir.path().join("whole.json");
    assert_eq!(bench(&args, &whole), Some(0));
    assert_eq!(read(&out.join("merged.json")), read(&whole));
}

#[test]
fn the_local_array_of_an_external_agent_merges_into_the_whole_bench_but_wall_times() {
    let dir = tempfile::tempdir().expect("dir");
    let param = dir.path().join("param.xml");
    let official = ciberpath_testdata::text("labs/pathfinder/PathFinderDefaultConfig.xml");
    std::fs::write(
        &param,
        official.replace("SimTime=\"5000\"", "SimTime=\"150\""),
    )
    .expect("param");
    let wanderer = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/peers/wanderer.py");
    let agent = format!("python3 {} {{host}}", wanderer.display());
    let runs = dir.path().join("runs");
    let args = [
        "--generate",
        "4",
        "--seeds",
        "1",
        "--jobs",
        "2",
        "--param",
        p(&param),
        "--agent",
        &agent,
        "--run-dir",
        p(&runs),
        "--sync-wait",
        "1000",
    ];
    // Two shards side by side, two jobs each: four runs at once on four loopback addresses.
    let out = dir.path().join("array");
    assert_eq!(
        local_array(2, &out, &args),
        Some(1),
        "the wanderer never succeeds"
    );
    let whole = dir.path().join("whole.json");
    assert_eq!(bench(&args, &whole), Some(1));
    let parse = |path: &Path| -> Value {
        let mut report: Value = serde_json::from_str(&read(path)).expect("JSON");
        for run in report["runs"].as_array_mut().expect("runs") {
            assert!(run["wall_s"].as_f64().is_some_and(|s| s > 0.0), "{run}");
            run.as_object_mut().map(|r| r.remove("wall_s"));
        }
        report
    };
    let merged = parse(&out.join("merged.json"));
    assert_eq!(merged["runs"].as_array().map(Vec::len), Some(4));
    assert_eq!(merged["bench"]["agent"], agent.as_str());
    for run in merged["runs"].as_array().expect("runs") {
        assert_eq!(run["end_reason"], "sim_time", "{run}");
    }
    assert_eq!(merged, parse(&whole));
}
