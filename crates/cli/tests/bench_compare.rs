//! `ciberpath bench compare` (issue 10 item 6) on real bench results: the same 4 generated
//! mazes × 2 noise seeds run with two parameter sets, and a hand-edited copy of one whose
//! differences are known, so every count of the comparison is known.
mod common;

use std::path::Path;
use std::process::Output;

use serde_json::Value;

fn ciberpath(args: &[&str], dir: &Path) -> Output {
    common::ciberpath_in(dir, args)
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("read")).expect("json")
}

/// `bench --generate 4 --seeds 2 --json NAME` (with `extra` flags) in `dir`.
fn bench(dir: &Path, name: &str, extra: &[&str]) -> Value {
    let mut args = vec![
        "bench",
        "--generate",
        "4",
        "--seeds",
        "2",
        "--jobs",
        "2",
        "--json",
        name,
    ];
    args.extend_from_slice(extra);
    let out = ciberpath(&args, dir);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    read_json(&dir.join(name))
}

fn compare_json(dir: &Path, a: &str, b: &str) -> Value {
    let out = ciberpath(&["bench", "compare", a, b, "--json"], dir);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("the comparison is JSON")
}

#[test]
fn two_parameter_sets_compare_run_by_run() {
    let dir = tempfile::tempdir().expect("tmp");
    let a = bench(dir.path(), "a.json", &[]);
    std::fs::write(
        dir.path().join("noisy.xml"),
        r#"<Parameters SimTime="5000" MotorsNoise="4"/>"#,
    )
    .expect("write");
    let b = bench(dir.path(), "b.json", &["--param", "noisy.xml"]);
    let c = compare_json(dir.path(), "a.json", "b.json");
    assert_eq!(c["pairs"], 8);
    assert_eq!(c["only_in_a"].as_array().map(Vec::len), Some(0));
    let successes = |v: &Value| {
        v["runs"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|r| r["success"] == true)
            .count()
    };
    assert_eq!(c["a"]["successes"], successes(&a));
    assert_eq!(c["b"]["successes"], successes(&b));

    // The cycles metric, recomputed here from the two files (same order: case, then seed).
    let (ra, rb) = (a["runs"].as_array().unwrap(), b["runs"].as_array().unwrap());
    let mut ratios = Vec::new();
    let (mut b_wins, mut a_wins) = (0u64, 0u64);
    for (x, y) in ra.iter().zip(rb) {
        assert_eq!(
            (&x["case"], &x["noise_seed"]),
            (&y["case"], &y["noise_seed"])
        );
        if x["success"] == true && y["success"] == true {
            let (cx, cy) = (x["cycles"].as_f64().unwrap(), y["cycles"].as_f64().unwrap());
            ratios.push(cy / cx);
            b_wins += u64::from(cy < cx);
            a_wins += u64::from(cx < cy);
        }
    }
    ratios.sort_by(f64::total_cmp);
    let cycles = &c["metrics"][0];
    assert_eq!(cycles["metric"], "cycles");
    assert_eq!(cycles["pairs"], ratios.len());
    assert_eq!(
        cycles["median_ratio"].as_f64(),
        Some(ratios[ratios.len().div_ceil(2) - 1])
    );
    assert_eq!(
        (cycles["b_wins"].as_u64(), cycles["a_wins"].as_u64()),
        (Some(b_wins), Some(a_wins))
    );
    assert!(b_wins + a_wins > 0, "more motor noise changes some runs");
    assert_eq!(c["metrics"][1]["metric"], "ratio");

    // The table and the plot.
    let out = ciberpath(
        &[
            "bench",
            "compare",
            "a.json",
            "b.json",
            "--plot",
            "cycles.png",
        ],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(0));
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(table.contains("8 paired by case and noise seed"), "{table}");
    assert!(table.contains("| cycles | 8 |"), "{table}");
    let png = std::fs::read(dir.path().join("cycles.png")).expect("the plot");
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let svg_out = ciberpath(
        &[
            "bench",
            "compare",
            "a.json",
            "b.json",
            "--plot",
            "cycles.svg",
        ],
        dir.path(),
    );
    assert_eq!(svg_out.status.code(), Some(0));
    let svg = std::fs::read_to_string(dir.path().join("cycles.svg")).expect("svg");
    assert_eq!(svg.matches("r=\"3.5\"").count(), 8, "one point per pair");
}

#[test]
fn a_hand_edited_copy_gives_the_known_differences() {
    let dir = tempfile::tempdir().expect("tmp");
    let a = bench(dir.path(), "a.json", &[]);
    let runs = a["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 8);
    assert!(runs
        .iter()
        .all(|r| r["success"] == true && r["collisions"] == 0));
    // B: run 0 100 cycles faster, run 1 failed, run 2 with 3 collisions, run 3 missing.
    let mut b = a.clone();
    let edited = b["runs"].as_array_mut().unwrap();
    let faster = edited[0]["cycles"].as_f64().unwrap() - 100.0;
    edited[0]["cycles"] = faster.into();
    edited[1]["success"] = false.into();
    edited[2]["collisions"] = 3.into();
    let failed = format!(
        "{} seed {}",
        edited[1]["case"].as_str().unwrap(),
        edited[1]["noise_seed"]
    );
    edited.remove(3);
    std::fs::write(
        dir.path().join("b.json"),
        serde_json::to_string(&b).unwrap(),
    )
    .expect("write");

    let c = compare_json(dir.path(), "a.json", "b.json");
    assert_eq!(c["pairs"], 7);
    assert_eq!(c["only_in_a"].as_array().map(Vec::len), Some(1));
    assert_eq!(
        c["a"],
        serde_json::json!({"successes": 7, "collision_runs": 0, "collisions": 0})
    );
    assert_eq!(
        c["b"],
        serde_json::json!({"successes": 6, "collision_runs": 1, "collisions": 3})
    );
    // Cycles over the 6 pairs where both succeeded: one win for B, 5 equal; the lower middle
    // of the sorted ratios (one below 1, five of 1) is 1.
    let cycles = &c["metrics"][0];
    assert_eq!(
        (
            &cycles["pairs"],
            &cycles["b_wins"],
            &cycles["a_wins"],
            &cycles["ties"]
        ),
        (&6.into(), &1.into(), &0.into(), &5.into())
    );
    assert_eq!(cycles["median_ratio"], 1.0);
    assert_eq!(c["only_a_succeeded"].as_array().map(Vec::len), Some(1));
    assert_eq!(c["only_b_succeeded"].as_array().map(Vec::len), Some(0));
    let table = ciberpath(&["bench", "compare", "a.json", "b.json"], dir.path());
    let table = String::from_utf8_lossy(&table.stdout);
    assert!(
        table.contains(&format!("only A succeeded: {failed}\n")),
        "{table}"
    );
    assert!(table.contains("only B succeeded: none\n"), "{table}");
    assert!(table.contains("| collisions | 0 | 3 |"), "{table}");
}

#[test]
fn files_that_cannot_be_compared_are_refused() {
    let dir = tempfile::tempdir().expect("tmp");
    let a = bench(dir.path(), "a.json", &[]);
    std::fs::write(dir.path().join("not.json"), "{\"runs\": 3}").expect("write");
    let out = ciberpath(&["bench", "compare", "a.json", "not.json"], dir.path());
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("not.json: not a bench JSON file"));
    // No run in common.
    let mut other = a.clone();
    for (i, run) in other["runs"].as_array_mut().unwrap().iter_mut().enumerate() {
        run["noise_seed"] = (100 + i).into();
    }
    std::fs::write(dir.path().join("other.json"), other.to_string()).expect("write");
    let out = ciberpath(&["bench", "compare", "a.json", "other.json"], dir.path());
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no run in common"));
    // A run named twice.
    let mut twice = a.clone();
    let first = twice["runs"][0].clone();
    twice["runs"].as_array_mut().unwrap().push(first);
    std::fs::write(dir.path().join("twice.json"), twice.to_string()).expect("write");
    let out = ciberpath(&["bench", "compare", "twice.json", "a.json"], dir.path());
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("appears twice"));
    // The plot's extension is checked before anything is read.
    let out = ciberpath(
        &["bench", "compare", "a.json", "a.json", "--plot", "x.gif"],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(2));
}
