//! `ciberpath bench`, `bench merge` and `gen` as a person meets them, through the real binary:
//! `merge` refuses sets of shards that are not one whole bench (naming the files), every bad
//! flag or file is refused before anything runs with exit 2 and a sentence, the progress on a
//! non-terminal stderr adds up and never reaches stdout, every file written is named once, and
//! a closed stdout ends the output quietly.
use std::path::Path;
use std::process::{Command, Output, Stdio};

fn ciberpath(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .args(args)
        .output()
        .expect("the ciberpath binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn ok(args: &[&str]) -> Output {
    let out = ciberpath(args);
    assert!(
        out.status.success(),
        "ciberpath {args:?}: {:?}\n{}",
        out.status,
        text(&out.stderr)
    );
    out
}

/// Runs `args`, expects exit 2 and a stderr that contains every one of `needles`.
fn refused(args: &[&str], needles: &[&str]) -> String {
    let out = ciberpath(args);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "ciberpath {args:?}: {stderr}");
    for needle in needles {
        assert!(
            stderr.contains(needle),
            "ciberpath {args:?}: {needle:?} not in\n{stderr}"
        );
    }
    stderr
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn p(path: &Path) -> &str {
    path.to_str().expect("temporary paths are UTF-8")
}

#[test]
fn merge_takes_every_shard_of_one_bench_once_and_nothing_else() {
    let dir = tempfile::tempdir().expect("dir");
    let path = |name: &str| dir.path().join(name);
    let name = |name: &str| p(&path(name)).to_string();
    let bench = |extra: &[&str], json: &str| {
        let mut args = vec!["bench", "--generate", "5", "--seeds", "1"];
        args.extend_from_slice(extra);
        let file = path(json);
        args.extend_from_slice(&["--json", p(&file)]);
        ok(&args);
        read(&path(json))
    };
    let whole = bench(&[], "whole.json");
    assert!(
        whole.starts_with("{\"bench\": {\"cases\":5,\"case_list\":\"fnv1a64:"),
        "{whole}"
    );
    assert!(whole.contains(
        "\"param\":null,\"seeds\":1,\"compat\":\"2026\"},\n\"shard\": null,\n\"runs\": [\n"
    ));
    for i in 0..4 {
        let shard = bench(&["--shard", &format!("{i}/4")], &format!("s{i}.json"));
        assert!(
            shard.contains(&format!("\n\"shard\": \"{i}/4\",\n")),
            "{shard}"
        );
    }
    let shards = |names: &[&str]| -> Vec<String> { names.iter().map(|n| name(n)).collect() };
    fn merge(files: &[String]) -> Vec<&str> {
        let mut args = vec!["bench", "merge"];
        args.extend(files.iter().map(String::as_str));
        args
    }

    // The whole set, in any order: the unsharded file byte for byte, saying it is unsharded.
    let all = shards(&["s3.json", "s1.json", "s0.json", "s2.json"]);
    let mut args = merge(&all);
    let merged = name("merged.json");
    args.extend(["--json", &merged]);
    let out = ok(&args);
    assert_eq!(read(&path("merged.json")), whole);
    assert_eq!(text(&out.stderr).matches("wrote ").count(), 1);
    assert!(text(&out.stderr).contains(&format!("wrote {merged}\n")));
    // A whole bench alone is its own merge.
    ok(&merge(&shards(&["whole.json"])));

    // 3 of 4 shards.
    refused(
        &merge(&shards(&["s0.json", "s1.json", "s2.json"])),
        &["shard 3/4 missing", &name("s0.json"), &name("s2.json")],
    );
    // One shard twice.
    refused(
        &merge(&shards(&[
            "s0.json", "s1.json", "s2.json", "s3.json", "s1.json",
        ])),
        &["shard 1/4 given twice", &name("s1.json")],
    );
    // Whole and shards mixed.
    refused(
        &merge(&shards(&["whole.json", "s1.json"])),
        &[
            &name("whole.json"),
            "is a whole bench, not a shard",
            "is shard 1/4",
        ],
    );
    // Another N.
    bench(&["--shard", "1/3"], "third.json");
    refused(
        &merge(&shards(&["s0.json", "third.json"])),
        &["is shard 0/4", "is shard 1/3", "share their N"],
    );
    // Shards of other benches: more cases, other mazes, other seeds, other parameters.
    for (generate, seeds, loops, file, why) in [
        ("6", "1", "0.1", "cases.json", "5 cases against 6"),
        ("5", "1", "0.3", "loops.json", "other cases"),
        ("5", "2", "0.1", "seeds.json", "seeds 1 to 1 against 1 to 2"),
    ] {
        ok(&[
            "bench",
            "--generate",
            generate,
            "--seeds",
            seeds,
            "--loops",
            loops,
            "--shard",
            "3/4",
            "--json",
            p(&path(file)),
        ]);
        refused(
            &merge(&shards(&["s0.json", "s1.json", "s2.json", file])),
            &["are not shards of the same bench", why, &name(file)],
        );
    }
    // A shard that lost a run.
    let s2 = read(&path("s2.json"));
    let lines: Vec<&str> = s2.lines().collect();
    let short: String = lines
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != 3)
        .map(|(_, l)| format!("{l}\n"))
        .collect();
    std::fs::write(path("short.json"), short).expect("writes");
    refused(
        &merge(&shards(&["s0.json", "s1.json", "short.json", "s3.json"])),
        &[
            &name("short.json"),
            "shard 2/4 should hold 1 run (1 case × 1 seed), the file holds 0",
        ],
    );
    // A file written before shards were recorded, and files that are no bench at all.
    let old = whole
        .lines()
        .filter(|l| !l.starts_with("{\"bench\"") && !l.starts_with("\"shard\""))
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(path("old.json"), format!("{{{old}")).expect("writes");
    refused(
        &merge(&shards(&["old.json"])),
        &[
            &name("old.json"),
            "does not say which bench and shard",
            "run the bench",
        ],
    );
    std::fs::write(path("lab.xml"), "<Lab/>").expect("writes");
    std::fs::write(path("other.json"), "{\"runs\": 3}").expect("writes");
    refused(
        &merge(&shards(&["lab.xml"])),
        &[&name("lab.xml"), "not a bench JSON file"],
    );
    refused(
        &merge(&shards(&["other.json"])),
        &[&name("other.json"), "not a bench JSON file"],
    );
    // Nothing was written by any refusal.
    assert_eq!(read(&path("merged.json")), whole);
}

#[test]
fn shards_without_cases_are_written_and_merge() {
    let dir = tempfile::tempdir().expect("dir");
    let path = |name: &str| dir.path().join(name);
    ok(&[
        "bench",
        "--generate",
        "2",
        "--seeds",
        "1",
        "--json",
        p(&path("whole.json")),
    ]);
    for i in 0..4 {
        let out = ok(&[
            "bench",
            "--generate",
            "2",
            "--seeds",
            "1",
            "--shard",
            &format!("{i}/4"),
            "--json",
            p(&path(&format!("s{i}.json"))),
        ]);
        if i >= 2 {
            assert!(
                text(&out.stderr)
                    .contains(&format!("shard {i}/4 holds no cases (the bench has 2)")),
                "{}",
                text(&out.stderr)
            );
        }
    }
    let files: Vec<String> = (0..4)
        .map(|i| p(&path(&format!("s{i}.json"))).to_string())
        .collect();
    let mut args = vec!["bench", "merge"];
    args.extend(files.iter().map(String::as_str));
    let merged = path("merged.json");
    args.extend(["--json", p(&merged)]);
    ok(&args);
    assert_eq!(read(&merged), read(&path("whole.json")));
}

#[test]
fn bad_flags_and_files_are_refused_in_sentences_before_anything_runs() {
    let dir = tempfile::tempdir().expect("dir");
    let d = p(dir.path());
    let empty = dir.path().join("empty");
    std::fs::create_dir(&empty).expect("dir");
    let lone = dir.path().join("lone");
    std::fs::create_dir(&lone).expect("dir");
    std::fs::write(lone.join("a-lab.xml"), "<Lab/>").expect("writes");
    std::fs::write(lone.join("b-lab.xml"), "<Lab/>").expect("writes");
    std::fs::write(lone.join("b-grid.xml"), "<Grid/>").expect("writes");
    let no_token = dir.path().join("no-token");
    std::fs::create_dir(&no_token).expect("dir");
    std::fs::write(no_token.join("x-lab.xml"), "<Lab/>").expect("writes");
    std::fs::write(
        no_token.join("x-grid.xml"),
        "<Grid><Position X=\"1\" Y=\"1\" Dir=\"0\"/></Grid>",
    )
    .expect("writes");
    let no_position = dir.path().join("no-position");
    std::fs::create_dir(&no_position).expect("dir");
    std::fs::write(no_position.join("x-lab.xml"), "<Lab/>").expect("writes");
    std::fs::write(no_position.join("x-grid.xml"), "<Grid/>").expect("writes");
    let file = dir.path().join("file.txt");
    std::fs::write(&file, "x").expect("writes");
    let out = dir.path().join("out.json");
    let missing = dir.path().join("missing");
    let nowhere = missing.join("x.json");
    let no_lab = format!("{}/none-lab.xml,{}/none-grid.xml", d, d);
    let cases: Vec<(Vec<&str>, Vec<&str>)> = vec![
        (
            vec!["gen", "--count", "0", "--out", d],
            vec!["--count <N>", "must be at least 1"],
        ),
        (
            vec!["gen", "--count", "-2", "--out", d],
            vec!["must be at least 1"],
        ),
        (
            vec!["gen", "--loops", "1.5", "--out", d],
            vec!["--loops <FRACTION>", "must be from 0 to 1"],
        ),
        (
            vec!["gen", "--loops", "-0.5", "--out", d],
            vec!["must be from 0 to 1"],
        ),
        (
            vec!["gen", "--min-distance", "98", "--out", d],
            vec!["--min-distance <CELLS>", "must be from 1 to 97"],
        ),
        (
            vec!["gen", "--min-distance", "0", "--out", d],
            vec!["must be from 1 to 97"],
        ),
        (
            vec!["gen", "--min-distance", "70", "--loops", "1", "--out", d],
            vec!["start and token 70 steps apart", "lower --min-distance"],
        ),
        (
            vec!["gen", "--out", p(&file)],
            vec!["--out", "not a folder"],
        ),
        (
            vec!["bench", "--generate", "0"],
            vec!["--generate <N>", "must be at least 1"],
        ),
        (
            vec!["bench", "--generate", "1", "--seeds", "0"],
            vec!["--seeds <K>", "must be at least 1"],
        ),
        (
            vec!["bench", "--generate", "1", "--seeds", "1.5"],
            vec!["--seeds <K>", "must be a whole number"],
        ),
        (
            vec!["bench", "--generate", "1", "--jobs", "0"],
            vec!["--jobs <N>", "must be at least 1"],
        ),
        (
            vec!["bench", "--generate", "1", "--loops", "2"],
            vec!["must be from 0 to 1"],
        ),
        (
            vec!["bench", "--generate", "1", "--min-distance", "100"],
            vec!["must be from 1 to 97"],
        ),
        (
            vec!["bench", "--generate", "1", "--shard", "4/4"],
            vec!["shards of 4 are 0/4 to 3/4"],
        ),
        (
            vec!["bench", "--generate", "1", "--shard", "1/0"],
            vec!["must be at least 1"],
        ),
        (
            vec!["bench", "--labs", p(&empty)],
            vec!["--labs", "no NAME-lab.xml files", "ciberpath gen"],
        ),
        (
            vec!["bench", "--labs", p(&lone)],
            vec!["a-lab.xml", "needs its NAME-grid.xml"],
        ),
        (
            vec!["bench", "--labs", p(&missing)],
            vec!["--labs", "cannot read the folder"],
        ),
        (
            vec!["bench", "--generate", "1", "--case", &no_lab],
            vec!["case none", "cannot read", "none-lab.xml"],
        ),
        (
            vec!["bench", "--labs", p(&no_token)],
            vec!["case x: the lab has no target outside the start cell"],
        ),
        (
            vec!["bench", "--labs", p(&no_position)],
            vec!["case x: grid position 1 does not exist (the grid has 0)"],
        ),
        (
            vec!["bench", "--case", "a.xml,b.xml,0"],
            vec!["grid position must be at least 1"],
        ),
        (
            vec!["bench", "--case", "a.xml"],
            vec!["is not a case LAB,GRID or LAB,GRID,POS"],
        ),
        (
            vec!["bench", "--labs", p(&lone), "--seed", "4"],
            vec!["--seed describes the mazes of --generate"],
        ),
        (
            vec!["bench", "--labs", p(&lone), "--loops", "0.2"],
            vec!["--loops describes the mazes of --generate"],
        ),
        (vec!["bench"], vec!["nothing to run"]),
        (
            vec!["bench", "--generate", "1", "--json", p(&nowhere)],
            vec!["--json", "does not exist"],
        ),
        (
            vec!["bench", "--generate", "1", "--csv", d],
            vec!["--csv", "is a folder"],
        ),
        (
            vec![
                "bench",
                "--generate",
                "1",
                "--json",
                p(&out),
                "--csv",
                p(&out),
            ],
            vec!["--json and --csv both name"],
        ),
        (
            vec!["bench", "merge", p(&missing)],
            vec!["cannot read", "missing"],
        ),
    ];
    for (args, needles) in cases {
        let stderr = refused(&args, &needles);
        assert!(
            !stderr.contains("bench: "),
            "ciberpath {args:?} ran: {stderr}"
        );
        assert!(
            !stderr.contains("is not in 1.."),
            "clap's range wording: {stderr}"
        );
    }
    assert!(!out.exists(), "no output was written");
    assert!(!missing.exists());
}

/// `bench: D/N runs done, S succeeded, F failed, T` as (D, N, S, F).
fn progress_counts(line: &str) -> (usize, usize, usize, usize) {
    let rest = line.strip_prefix("bench: ").expect("a progress line");
    let words: Vec<&str> = rest
        .split([' ', '/', ','])
        .filter(|w| !w.is_empty())
        .collect();
    let n = |i: usize| -> usize { words[i].parse().unwrap_or_else(|_| panic!("{line}")) };
    assert_eq!(
        (words[2], words[3], words[5], words[7]),
        ("runs", "done", "succeeded", "failed"),
        "{line}"
    );
    (n(0), n(1), n(4), n(6))
}

#[test]
fn progress_lines_on_a_pipe_add_up_and_stay_off_stdout() {
    let dir = tempfile::tempdir().expect("dir");
    let json = dir.path().join("bench.json");
    let csv = dir.path().join("bench.csv");
    let out = ok(&[
        "bench",
        "--generate",
        "3",
        "--seeds",
        "2",
        "--progress-every",
        "0.05",
        "--json",
        p(&json),
        "--csv",
        p(&csv),
    ]);
    let (stdout, stderr) = (text(&out.stdout), text(&out.stderr));
    let lines: Vec<&str> = stderr
        .lines()
        .filter(|l| l.starts_with("bench: "))
        .collect();
    assert!(
        lines.len() >= 2,
        "a line while running and one at the end:\n{stderr}"
    );
    let mut last_done = 0;
    for line in &lines {
        let (done, runs, succeeded, failed) = progress_counts(line);
        assert_eq!(runs, 6, "{line}");
        assert_eq!(succeeded + failed, done, "{line}");
        assert!(done >= last_done && done <= runs, "{line}");
        assert!(line.ends_with(" s"), "{line}");
        last_done = done;
    }
    assert_eq!(progress_counts(lines[lines.len() - 1]), (6, 6, 6, 0));
    assert!(
        !stdout.contains("bench: ") && !stdout.contains("wrote"),
        "{stdout}"
    );
    assert!(stdout.starts_with("| runs | success |"), "{stdout}");
    assert!(stdout.contains("\nworst: "), "{stdout}");
    assert!(stdout.contains("3 cases × 2 seeds in "), "{stdout}");
    for file in [&json, &csv] {
        assert_eq!(
            stderr
                .matches(&format!("wrote {}\n", file.display()))
                .count(),
            1,
            "{stderr}"
        );
    }
    assert_eq!(stderr.matches("wrote ").count(), 2, "{stderr}");
}

#[test]
fn gen_names_both_files_of_each_maze_and_describes_it_on_stdout() {
    let dir = tempfile::tempdir().expect("dir");
    let d = dir.path().join("mazes");
    let out = ok(&["gen", "--seed", "3", "--count", "2", "--out", p(&d)]);
    let (stdout, stderr) = (text(&out.stdout), text(&out.stderr));
    let mazes = ciberpath::gen::generate(&ciberpath::gen::GenOptions {
        seed: 3,
        count: 2,
        ..Default::default()
    })
    .expect("generates");
    let mut expected_out = String::new();
    let mut expected_err = String::new();
    for m in &mazes {
        let file = |kind: &str| d.join(format!("{}-{kind}.xml", m.name));
        assert_eq!(read(&file("lab")), m.lab_xml());
        expected_err.push_str(&format!(
            "wrote {} and {}\n",
            file("lab").display(),
            file("grid").display()
        ));
        expected_out.push_str(&ciberpath::gen::describe(m));
        expected_out.push('\n');
        let line = ciberpath::gen::describe(m);
        let start = m.maze.start();
        assert!(
            line.starts_with(&format!(
                "{}: start [{}, {}] heading ",
                m.name, start.row, start.col
            )),
            "{line}"
        );
        assert!(!line.contains("Some(") && !line.contains("None"), "{line}");
    }
    assert_eq!(stderr, expected_err);
    assert_eq!(stdout, expected_out);
    // Another set into the same folder: bench --labs would run both, and gen says so.
    let again = ok(&["gen", "--seed", "4", "--count", "1", "--out", p(&d)]);
    assert!(
        text(&again.stderr).contains("also holds 2 other NAME-lab.xml files"),
        "{}",
        text(&again.stderr)
    );
}

#[test]
fn a_closed_stdout_ends_quietly() {
    for args in [
        &["bench", "--generate", "1", "--seeds", "1"][..],
        &["gen", "--count", "3", "--out"][..],
    ] {
        let dir = tempfile::tempdir().expect("dir");
        let mut command = Command::new(env!("CARGO_BIN_EXE_ciberpath"));
        command.args(args);
        if args[0] == "gen" {
            command.arg(dir.path());
        }
        let mut child = command
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("runs");
        drop(child.stdout.take());
        let out = child.wait_with_output().expect("waits");
        let stderr = text(&out.stderr);
        assert!(out.status.success(), "{args:?}: {:?} {stderr}", out.status);
        assert!(
            !stderr.contains("panicked") && !stderr.contains("Broken pipe"),
            "{stderr}"
        );
    }
}
