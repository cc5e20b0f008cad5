//! `ciberpath gen` and `ciberpath bench` end to end, through the real binary where the claim is
//! about the command line: generated files load in our `proto` and put every wall character
//! where the original simulator looks for it (`physics.md` §1.5); the same seed gives the same
//! mazes; a bench gives the same JSON whatever `--jobs`; shards merged equal the unsharded run;
//! the lower bound is never above the cycles measured, even those of the agent that knows the
//! map (`-c 1`); bad input exits with 2 (the messages are checked in `bench_cli.rs`).
mod common;

use std::path::Path;
use std::process::{Command, Output};

use ciberpath::bench::{parse_case, BenchReport, Case};
use ciberpath::gen::{generate, GenOptions, Heading};
use ciberpath::run::run;
use ciberpath_agent::known_map::{from_lab, token_of};
use ciberpath_agent::AgentConfig;
use ciberpath_maze::{Cell as MazeCell, Dir, Maze};
use ciberpath_proto::{Grid, Lab, Params, Point};
use common::shared;

fn ciberpath(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .args(args)
        .output()
        .expect("the ciberpath binary runs")
}

fn ok(args: &[&str]) -> Output {
    let out = ciberpath(args);
    assert!(
        out.status.success(),
        "ciberpath {args:?}: {:?}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn p(path: &Path) -> &str {
    path.to_str().expect("temporary paths are UTF-8")
}

/// The `<Row Pos Pattern>` pairs of a lab text, in file order.
fn rows(lab_xml: &str) -> Vec<(i32, String)> {
    lab_xml
        .lines()
        .filter(|line| line.contains("<Row"))
        .map(|line| {
            let attr = |name: &str| {
                let rest = line.split(&format!("{name}=\"")).nth(1).expect("attribute");
                rest[..rest.find('"').expect("closing quote")].to_string()
            };
            (
                attr("Pos").parse().expect("Pos is a number"),
                attr("Pattern"),
            )
        })
        .collect()
}

/// Reads one odd row as the original does (`physics.md` §1.5): only `col % 3 == 0` is looked at,
/// a `-` starts a run, a space ends it at `col − 3`, a `-` at col 39 ends it at 39. Returns the
/// cell columns the runs cover and whether a run was left open (and so dropped) at the end.
fn odd_row_as_the_original_reads_it(pattern: &[u8]) -> (Vec<usize>, bool) {
    let mut covered = Vec::new();
    let mut start: Option<usize> = None;
    for (col, &ch) in pattern.iter().enumerate() {
        if col % 3 != 0 {
            continue;
        }
        if ch == b'-' && start.is_none() {
            start = Some(col);
        }
        if let Some(s) = start {
            let end = match ch {
                b' ' => Some(col - 3),
                b'-' if col == 39 => Some(39),
                _ => None,
            };
            if let Some(end) = end {
                covered.extend(s / 3..=end / 3);
                start = None;
            }
        }
    }
    (covered, start.is_some())
}

/// Every wall character of `lab_xml` sits where the original looks for it, and what the
/// original reads is exactly `maze`.
fn assert_patterns_follow_the_rules(lab_xml: &str, maze: &Maze, name: &str) {
    let rows = rows(lab_xml);
    let positions: Vec<i32> = rows.iter().map(|(pos, _)| *pos).collect();
    assert_eq!(
        positions,
        (0..13).rev().collect::<Vec<_>>(),
        "{name}: Pos 12 down to 0"
    );
    for (pos, pattern) in &rows {
        let bytes = pattern.as_bytes();
        assert_eq!(bytes.len(), 41, "{name} Pos {pos}: 41 characters");
        let row = pos / 2;
        if pos % 2 == 0 {
            // Vertical walls: `|` only at 3k+2, exactly where (row, k) has an east wall.
            for (col, &ch) in bytes.iter().enumerate() {
                if col % 3 == 2 {
                    let closed = !maze.is_open(MazeCell::new(row, (col / 3) as i32), Dir::East);
                    assert_eq!(ch == b'|', closed, "{name} Pos {pos} col {col}");
                    assert!(ch == b'|' || ch == b' ', "{name} Pos {pos} col {col}");
                } else {
                    assert_eq!(ch, b' ', "{name} Pos {pos} col {col}: only spaces between");
                }
            }
        } else {
            // Horizontal walls: `-` or space at 3k, its copy at 3k+1, `+` at 3k+2.
            for k in 0..14 {
                let ch = bytes[3 * k];
                assert!(ch == b'-' || ch == b' ', "{name} Pos {pos} col {}", 3 * k);
                assert_eq!(bytes[3 * k + 1], ch, "{name} Pos {pos} col {}", 3 * k + 1);
                if k < 13 {
                    assert_eq!(bytes[3 * k + 2], b'+', "{name} Pos {pos} col {}", 3 * k + 2);
                }
            }
            let (covered, dropped) = odd_row_as_the_original_reads_it(bytes);
            assert!(!dropped, "{name} Pos {pos}: a run left open would be lost");
            let expected: Vec<usize> = (0..14)
                .filter(|&k| !maze.is_open(MazeCell::new(row, k as i32), Dir::North))
                .collect();
            assert_eq!(
                covered, expected,
                "{name} Pos {pos}: walls on top of row {row}"
            );
        }
    }
}

#[test]
fn generated_files_load_in_proto_and_follow_the_pattern_rules() {
    let dir = tempfile::tempdir().expect("temporary directory");
    ok(&[
        "gen",
        "--seed",
        "5",
        "--count",
        "12",
        "--loops",
        "0.25",
        "--out",
        p(dir.path()),
    ]);
    let mazes = generate(&GenOptions {
        seed: 5,
        count: 12,
        loops: 0.25,
        ..GenOptions::default()
    })
    .expect("generates");
    for m in &mazes {
        let lab_path = dir.path().join(format!("{}-lab.xml", m.name));
        let grid_path = dir.path().join(format!("{}-grid.xml", m.name));
        let (lab_xml, grid_xml) = (read(&lab_path), read(&grid_path));
        assert_eq!(
            lab_xml,
            m.lab_xml(),
            "{}: the file is the library's text",
            m.name
        );
        assert_patterns_follow_the_rules(&lab_xml, &m.maze, &m.name);

        let lab = Lab::parse(&lab_xml, &m.name).expect("our proto loads the lab");
        assert_eq!(lab.name, m.name);
        assert_eq!((lab.width, lab.height), (28.0, 14.0));
        let token = m.maze.token();
        let centre = |c: MazeCell| (f64::from(2 * c.col + 1), f64::from(2 * c.row + 1));
        assert_eq!(lab.targets.len(), 1);
        assert_eq!(
            (lab.targets[0].position.x, lab.targets[0].position.y),
            centre(token)
        );
        assert_eq!(lab.targets[0].radius, 1.0);
        assert_eq!(lab.beacons.len(), 1);
        assert_eq!(
            Maze::from_lab(&lab, m.maze.start(), token),
            m.maze,
            "{}: the walls read back\n{}",
            m.name,
            m.maze.picture()
        );

        let grid = Grid::parse(&grid_xml, &m.name).expect("our proto loads the grid");
        assert_eq!(grid.positions.len(), 1);
        let start = grid.positions[0];
        assert_eq!((start.x, start.y), centre(m.maze.start()));
        assert_eq!(start.dir_deg, m.heading_deg);
        let steps = m.maze.true_shortest_len().expect("the token is reachable");
        assert!(steps >= 6, "{}: token {steps} steps away", m.name);
    }
    assert!(
        mazes.iter().any(|m| m.maze.passages() > 97),
        "--loops 0.25 opens loops"
    );
}

#[test]
fn the_same_seed_gives_the_same_files() {
    let (a, b, c) = (
        tempfile::tempdir().expect("dir"),
        tempfile::tempdir().expect("dir"),
        tempfile::tempdir().expect("dir"),
    );
    let args = |dir: &Path, seed: &'static str, count: &'static str| {
        ok(&[
            "gen",
            "--seed",
            seed,
            "--count",
            count,
            "--min-distance",
            "12",
            "--heading",
            "-90",
            "--out",
            p(dir),
        ]);
    };
    args(a.path(), "9", "4");
    args(b.path(), "9", "6");
    args(c.path(), "10", "4");
    for i in 0..4 {
        for kind in ["lab", "grid"] {
            let file =
                |dir: &Path, seed: u32| read(&dir.join(format!("gen-s{seed}-{i:03}-{kind}.xml")));
            assert_eq!(file(a.path(), 9), file(b.path(), 9), "maze {i} {kind}");
            if kind == "lab" {
                assert_ne!(
                    file(a.path(), 9).replace("gen-s9", ""),
                    file(c.path(), 10).replace("gen-s10", ""),
                    "another seed, another maze {i}"
                );
            }
        }
        let grid = read(&a.path().join(format!("gen-s9-{i:03}-grid.xml")));
        assert!(grid.contains("Dir=\"-90\""), "{grid}");
    }
    for m in generate(&GenOptions {
        seed: 9,
        count: 4,
        min_distance: 12,
        heading: Heading::Fixed(-90.0),
        ..GenOptions::default()
    })
    .expect("generates")
    {
        assert!(m.maze.true_shortest_len().expect("reachable") >= 12);
    }
}

fn bench_json(extra: &[&str], json: &Path) -> String {
    let mut args = vec!["bench", "--generate", "5", "--seed", "3", "--seeds", "2"];
    args.extend_from_slice(extra);
    args.extend_from_slice(&["--json", p(json)]);
    ok(&args);
    read(json)
}

#[test]
fn bench_json_is_the_same_for_any_jobs_and_shards_merge_to_it() {
    let dir = tempfile::tempdir().expect("dir");
    let path = |name: &str| dir.path().join(name);
    let one = bench_json(&["--jobs", "1"], &path("one.json"));
    let two = bench_json(&["--jobs", "2"], &path("two.json"));
    assert_eq!(one, two, "--jobs changes nothing");
    let three = bench_json(&["--jobs", "3"], &path("three.json"));
    assert_eq!(one, three, "--jobs changes nothing");

    for i in 0..3 {
        let shard = format!("{i}/3");
        bench_json(&["--shard", &shard], &path(&format!("shard{i}.json")));
    }
    let shard0 = BenchReport::parse(&read(&path("shard0.json")), "shard0").expect("parses");
    assert_eq!(
        shard0.runs.iter().map(|r| r.case_index).collect::<Vec<_>>(),
        [0, 0, 3, 3],
        "shard 0/3 holds cases 0 and 3, both seeds"
    );
    let out = ok(&[
        "bench",
        "merge",
        p(&path("shard2.json")),
        p(&path("shard0.json")),
        p(&path("shard1.json")),
        "--json",
        p(&path("merged.json")),
    ]);
    assert_eq!(
        read(&path("merged.json")),
        one,
        "merged shards = the unsharded run"
    );
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("| 10 | "),
        "summary table"
    );

    let report = BenchReport::parse(&one, "one").expect("parses");
    assert_eq!(report.summary.runs, 10);
    for run in &report.runs {
        let bound = run.bound_cycles.expect("generated tokens are reachable");
        assert!(
            bound <= run.facts.cycles,
            "{} seed {}: bound {bound} > {}",
            run.case,
            run.noise_seed,
            run.facts.cycles
        );
        let ratio = run.ratio.expect("a ratio");
        assert_eq!(ratio, f64::from(run.facts.cycles) / f64::from(bound));
        for field in [
            "success",
            "cycles",
            "return_path_cells",
            "pose_error_max",
            "seed",
        ] {
            assert!(
                run.report.contains_key(field),
                "the run --json field {field}"
            );
        }
        assert_eq!(run.report["seed"], run.noise_seed);
    }
    // The merged file says it is the whole bench, as the unsharded one does.
    assert_eq!(report.shard, None);
    assert_eq!(report.bench, shard0.bench, "the shards' bench");
    assert_eq!(shard0.shard.map(|s| s.to_string()).as_deref(), Some("0/3"));
    // A shard given twice, even with other numbers, is refused.
    let mut doctored = read(&path("shard1.json"));
    doctored = doctored.replacen("\"collisions\":0", "\"collisions\":7", 1);
    std::fs::write(path("doctored.json"), doctored).expect("writes");
    let refused = ciberpath(&[
        "bench",
        "merge",
        p(&path("shard0.json")),
        p(&path("shard1.json")),
        p(&path("doctored.json")),
        p(&path("shard2.json")),
    ]);
    assert_eq!(refused.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&refused.stderr).contains("shard 1/3 given twice"),
        "{}",
        String::from_utf8_lossy(&refused.stderr)
    );
}

#[test]
fn labs_written_by_gen_bench_like_the_generated_set() {
    let dir = tempfile::tempdir().expect("dir");
    let labs = dir.path().join("labs");
    ok(&["gen", "--seed", "4", "--count", "2", "--out", p(&labs)]);
    let from_files = dir.path().join("files.json");
    let generated = dir.path().join("generated.json");
    ok(&[
        "bench",
        "--labs",
        p(&labs),
        "--seeds",
        "1",
        "--json",
        p(&from_files),
    ]);
    ok(&[
        "bench",
        "--generate",
        "2",
        "--seed",
        "4",
        "--seeds",
        "1",
        "--json",
        p(&generated),
    ]);
    let strip = |path: &Path| {
        let mut report = BenchReport::parse(&read(path), "bench").expect("parses");
        for run in &mut report.runs {
            run.report.remove("lab");
        }
        report
    };
    let (a, b) = (strip(&from_files), strip(&generated));
    assert_eq!(a.runs.len(), 2);
    assert_eq!(
        a.runs, b.runs,
        "the files run exactly as the mazes in memory"
    );
    assert_eq!(a.summary, b.summary);
    // Not the same bench, though: the runs name their labs differently (paths, names).
    assert_ne!(a.bench.case_list, b.bench.case_list);
    assert_eq!(a.runs[0].case, "gen-s4-000");
}

#[test]
fn official_labs_run_through_case_and_the_bound_is_below_the_known_map_agent() {
    let official = |lab: &str, grid: &str, pos: Option<u32>| {
        let (lab, grid) = (
            shared(&format!("labs/pathfinder/{lab}")),
            shared(&format!("labs/pathfinder/{grid}")),
        );
        let mut text = format!("{},{}", lab.display(), grid.display());
        if let Some(pos) = pos {
            text.push_str(&format!(",{pos}"));
        }
        text
    };
    // One official pair through the command line, by its own file names.
    let dir = tempfile::tempdir().expect("dir");
    let json = dir.path().join("official.json");
    let case = official("pathFinderEval2.xml", "pathGridEval1.xml", None);
    ok(&["bench", "--case", &case, "--seeds", "1", "--json", p(&json)]);
    let report = BenchReport::parse(&read(&json), "official").expect("parses");
    assert_eq!(report.runs[0].case, "pathFinderEval2");
    assert!(report.runs[0].facts.success);

    // The bound against the agent that knows the map, on every official lab and on generated
    // mazes: it must never be above the cycles of a successful run.
    let params = Params::default()
        .parse_over(
            &read(&shared("labs/pathfinder/PathFinderDefaultConfig.xml")),
            "PathFinderDefaultConfig.xml",
        )
        .expect("parses");
    let mut cases: Vec<Case> = [
        ("pathFinderDefault_lab.xml", "pathGrid0.xml", None),
        ("pathFinderEval1.xml", "pathGridEval1.xml", None),
        ("pathFinderEval2.xml", "pathGridEval1.xml", None),
        ("pathFinderEval3.xml", "pathGridEval3.xml", None),
        (
            "pathFinder_PC_Scenario1_lab.xml",
            "pathGridPC_Scenario1.xml",
            Some(4),
        ),
        ("pathFinderCorridor.xml", "pathGrid0.xml", None),
        ("pathFinderCorridor1.xml", "pathGrid0.xml", None),
    ]
    .into_iter()
    .enumerate()
    .map(|(i, (lab, grid, pos))| {
        parse_case(&official(lab, grid, pos))
            .expect("parses")
            .load(i, &params)
            .expect("loads")
    })
    .collect();
    for m in generate(&GenOptions {
        seed: 77,
        count: 16,
        ..GenOptions::default()
    })
    .expect("generates")
    {
        cases.push(Case {
            name: m.name.clone(),
            index: cases.len(),
            scenario: ciberpath::gen::scenario(&m, params.clone()).expect("loads"),
            position: 1,
        });
    }
    let (mut successes, mut tightest) = (0, f64::INFINITY);
    for case in &cases {
        let bound = case.lower_bound().expect("the token is reachable");
        let start = case.scenario.grid.positions[case.position as usize - 1];
        let start = Lab::cell_of(Point {
            x: start.x,
            y: start.y,
        });
        let token = token_of(&case.scenario.lab, start).expect("a token");
        let config = AgentConfig {
            known_map: Some(from_lab(&case.scenario.lab, start, Some(token))),
            ..AgentConfig::default()
        };
        let r = run(&case.scenario, 1, case.position, config).expect("runs");
        // The known-map agent never "finds" the token (it knows it), so `success` stays false:
        // a run counts when it lit ReturningLed and came home to the start cell.
        let completed = r.returning_cycle.is_some()
            && r.return_path_cells.last() == Some(&r.start_cell)
            && r.final_state == "Done"
            && r.collisions == 0;
        if !completed {
            continue;
        }
        successes += 1;
        assert!(
            bound.cycles <= r.cycles,
            "{}: bound {bound:?} above the known-map agent's {} cycles",
            case.name,
            r.cycles
        );
        let ratio = f64::from(r.cycles) / f64::from(bound.cycles);
        println!(
            "{}: known map {} cycles, bound {} ({ratio:.3} × bound)",
            case.name, r.cycles, bound.cycles
        );
        tightest = tightest.min(ratio);
    }
    assert!(
        successes >= cases.len() - 2,
        "{successes} of {} known-map runs succeeded",
        cases.len()
    );
    println!("known-map agent: the closest to the bound is {tightest:.3} × bound");
}

#[test]
fn bad_input_exits_with_2() {
    let dir = tempfile::tempdir().expect("dir");
    let missing = dir.path().join("missing");
    let lone = dir.path().join("lone");
    std::fs::create_dir(&lone).expect("dir");
    std::fs::write(lone.join("x-lab.xml"), "<Lab/>").expect("writes");
    let cases: Vec<Vec<&str>> = vec![
        vec!["bench", "--generate", "1", "--shard", "2/2"],
        vec!["bench", "--generate", "1", "--shard", "one/two"],
        vec!["bench"],
        vec!["bench", "--labs", p(&missing)],
        vec!["bench", "--labs", p(&lone)],
        vec!["bench", "--case", "only-a-lab.xml"],
        vec!["bench", "--case", "no-such-lab.xml,no-such-grid.xml"],
        vec!["bench", "--generate", "1", "--seeds", "0"],
        vec!["bench", "--generate", "1", "--no-such-flag"],
        vec!["bench", "merge", p(&missing)],
        vec!["gen", "--heading", "45", "--out", p(dir.path())],
        vec!["gen", "--loops", "2", "--out", p(dir.path())],
        vec!["gen", "--min-distance", "98", "--out", p(dir.path())],
    ];
    for args in cases {
        let out = ciberpath(&args);
        assert_eq!(
            out.status.code(),
            Some(2),
            "ciberpath {args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}
