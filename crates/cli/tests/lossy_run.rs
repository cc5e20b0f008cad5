//! A lossy link in process (`run` and `bench` with `--drop-actions P --late-actions P
//! --fault-seed S`) is the one `serve` makes: the same faults drawn for the same actions, so our
//! agent at C4 over `serve --sync` with those faults ends as it does in process, field for
//! field; and a bench draws each run's faults from the fault seed S + N − 1 of its noise seed N.
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

mod common;

/// The link of these tests: 5 % of the actions lost, 5 % late, as C4's real-time test has it.
const FAULTS: &str = "0.05";

#[test]
fn c4_over_serve_sync_with_faults_ends_as_in_process_with_the_same_faults() {
    let dir = tempfile::tempdir().expect("temp dir");
    let lossy = link("2");
    let mut args = vec!["--challenge", "c4", "--json"];
    args.extend(lossy);
    let ours = common::run_json(dir.path(), &args);
    let (dropped, late) = (&ours["actions_dropped"], &ours["actions_late"]);
    let faults = dropped.as_u64().zip(late.as_u64()).map(|(d, l)| d + l);
    assert!(faults.is_some_and(|n| n > 150), "{dropped} {late}");

    let official = |kind: &str| common::shared(&format!("labs/rmi-2122/C4-{kind}.xml"));
    let server_json = dir.path().join("server.json");
    let [lab, grid, param, json] = [
        official("lab"),
        official("grid"),
        official("config"),
        server_json.clone(),
    ]
    .map(|p| p.display().to_string());
    let mut serve_args = vec![
        "--lab",
        &lab,
        "--grid",
        &grid,
        "--param",
        &param,
        "--scoring",
        "3",
        "--sync",
        "--autostart",
        "1",
        "--exit-on-finish",
        "--json",
        &json,
    ];
    serve_args.extend(lossy);
    let mut server = common::ServeProcess::start(&serve_args);
    let port = server.addr.port().to_string();
    let mut agent = Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .args(["agent", "--assignment", "rmi2122", "-c", "4", "-p", "1"])
        .args(["-r", "C4", "-h", "127.0.0.1", "--port", &port, "-f", "udp"])
        .current_dir(dir.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("agent runs");
    let (status, stdout) = common::finish_child(&mut agent, Duration::from_secs(120));
    assert!(status.success(), "{status}: {stdout}");
    assert!(server.wait_exit(Duration::from_secs(10)).is_some());
    let served = read_json(&server_json);
    let robot = &served["robots"][0];
    assert_eq!(
        robot["end_led_cycle"], ours["end_led_cycle"],
        "{robot}\n{ours}"
    );
    assert_eq!(robot["collisions"], ours["collisions"], "{robot}\n{ours}");
    assert_eq!(robot["state"], "Finished", "{robot}");
    for axis in 0..3 {
        let (a, b) = (&robot["final_pose"][axis], &ours["final_pose"][axis]);
        let close = a
            .as_f64()
            .zip(b.as_f64())
            .map(|(a, b)| (a - b).abs() < 1e-9);
        assert_eq!(close, Some(true), "final pose {axis}: {a} against {b}");
    }
}

#[test]
fn a_lossy_bench_draws_each_runs_faults_from_its_noise_seed() {
    let dir = tempfile::tempdir().expect("temp dir");
    let bench = lossy_c4_bench(dir.path(), &[], "bench.json");
    let runs = bench["runs"].as_array().expect("runs");
    assert_eq!(runs.len(), 2);
    let identity = bench["bench"]["link"].as_str().unwrap_or_default();
    assert!(identity.contains("--fault-seed 5"), "{}", bench["bench"]);
    // Noise seed N, fault seed 5 + N − 1: the runs of `run --seed N --fault-seed 4 + N`.
    for run in runs {
        let seed = run["noise_seed"].as_u64().expect("a noise seed");
        let (noise, faults) = (seed.to_string(), (4 + seed).to_string());
        let mut args = vec!["--challenge", "c4", "--json", "--seed", &noise];
        args.extend(link(&faults));
        let alone = common::run_json(dir.path(), &args);
        for field in ["cycles", "collisions", "actions_dropped", "actions_late"] {
            assert_eq!(run[field], alone[field], "seed {seed}: {field}");
        }
    }
    // Our agent as an external process over the same faults: the same runs (its server is
    // `serve --sync`'s, drawing the same faults for the same actions).
    let command = format!(
        "{} agent --assignment rmi2122 -c 4 -h {{host}} --port {{port}} -p {{pos}} -f {{rundir}}/agent",
        env!("CARGO_BIN_EXE_ciberpath")
    );
    let external = lossy_c4_bench(dir.path(), &["--agent", &command], "external.json");
    let theirs = external["runs"].as_array().expect("runs");
    assert_eq!(theirs.len(), runs.len());
    for (ours, theirs) in runs.iter().zip(theirs) {
        for field in ["cycles", "collisions", "map_score", "path_score"] {
            assert_eq!(ours[field], theirs[field], "{field}");
        }
    }
    // Over a perfect link the runs carry no such counts, and the bench no link.
    let plain = dir.path().join("plain.json");
    let plain_arg = plain.display().to_string();
    let args = [
        "bench",
        "--challenge",
        "c4",
        "--seeds",
        "1",
        "--json",
        &plain_arg,
    ];
    let out = ciberpath_shared(dir.path(), &args);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let plain = read_json(&plain);
    assert!(plain["runs"][0].get("actions_dropped").is_none(), "{plain}");
    assert!(plain["bench"].get("link").is_none(), "{}", plain["bench"]);
    assert_ne!(plain["runs"][0]["cycles"], runs[0]["cycles"]);
}

#[test]
fn a_fraction_out_of_range_is_refused_naming_the_flag() {
    let dir = tempfile::tempdir().expect("temp dir");
    for args in [
        ["run", "--drop-actions", "1.5"],
        ["bench", "--late-actions", "2"],
    ] {
        let out = common::ciberpath_in(dir.path(), &args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {out:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(args[1]), "{args:?}: {stderr}");
    }
}

/// The flags of the link of these tests, from `fault_seed`.
fn link(fault_seed: &str) -> [&str; 6] {
    [
        "--drop-actions",
        FAULTS,
        "--late-actions",
        FAULTS,
        "--fault-seed",
        fault_seed,
    ]
}

/// `bench --challenge c4 --seeds 2` in `dir` with `extra`, over the link of these tests from
/// fault seed 5: its JSON (written to `name`), the bench having exited 0.
fn lossy_c4_bench(dir: &Path, extra: &[&str], name: &str) -> serde_json::Value {
    let json = dir.join(name).display().to_string();
    let mut args = vec!["bench", "--challenge", "c4", "--seeds", "2"];
    args.extend(link("5"));
    args.extend(extra);
    args.extend(["--json", &json]);
    let out = ciberpath_shared(dir, &args);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    read_json(Path::new(&json))
}

/// `ciberpath ARGS` in `dir`, the official files found through `CIBERPATH_SHARED`.
fn ciberpath_shared(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .args(args)
        .env("CIBERPATH_SHARED", ciberpath_testdata::shared_dir().0)
        .current_dir(dir)
        .stdin(Stdio::null())
        .output()
        .expect("ciberpath runs")
}

fn read_json(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).expect("the JSON file");
    serde_json::from_str(&text).expect("JSON")
}
