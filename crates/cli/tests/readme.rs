//! The README cannot drift: every `sh` block in it runs, as written, in a fresh folder with the
//! official files at `../shared` and the `ciberpath` binary on PATH, and must exit 0; every
//! synopsis (a `text` block opening with `ciberpath SUBCOMMAND`) names exactly the flags that
//! `ciberpath SUBCOMMAND --help` lists.
//!
//! A block may be preceded by directives in HTML comments, which the rendered README does not
//! show:
//!
//! * `<!-- readme-test: replace "A" "B" -->`: run the block with every `A` replaced by `B` (a fast
//!   variant of a slow block: fewer mazes, lock-step instead of real time). The replaced text must
//!   occur in the block, so a stale directive fails the test.
//! * `<!-- readme-test: skip "REASON" -->`: not run, for the one block that cannot run inside the
//!   tests (the test command itself); the reason is printed.
//!
//! Blocks run one after another in one folder, so a later block may read what an earlier one
//! wrote (as a reader following the README would). Each runs under `bash -euo pipefail` in its own
//! process group, which is killed when the block ends (background servers included).
use std::io::Read;
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The longest a block may take (the slow ones have fast variants).
const BLOCK_LIMIT: Duration = Duration::from_secs(240);

fn readme() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md");
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A fenced code block of the README.
#[derive(Debug)]
struct Block {
    /// The info string (`sh`, `text`, …).
    info: String,
    /// 1-based line of the opening fence.
    line: usize,
    /// The text between the fences.
    body: String,
    /// `replace` directives before it.
    replace: Vec<(String, String)>,
    /// The reason of a `skip` directive before it.
    skip: Option<String>,
}

/// The quoted arguments of a directive: `"A" "B"` → `[A, B]`.
fn quoted(text: &str) -> Vec<String> {
    text.split('"')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect()
}

fn blocks(markdown: &str) -> Vec<Block> {
    let mut out = Vec::new();
    let mut replace = Vec::new();
    let mut skip = None;
    let mut lines = markdown.lines().enumerate();
    while let Some((index, line)) = lines.next() {
        let trimmed = line.trim();
        if let Some(directive) = trimmed
            .strip_prefix("<!-- readme-test:")
            .and_then(|d| d.strip_suffix("-->"))
        {
            let directive = directive.trim();
            let args = quoted(directive);
            if directive.starts_with("replace") {
                assert_eq!(args.len(), 2, "README:{}: replace \"A\" \"B\"", index + 1);
                replace.push((args[0].clone(), args[1].clone()));
            } else if directive.starts_with("skip") {
                assert_eq!(args.len(), 1, "README:{}: skip \"REASON\"", index + 1);
                skip = Some(args[0].clone());
            } else {
                panic!("README:{}: unknown directive {directive:?}", index + 1);
            }
            continue;
        }
        if let Some(info) = trimmed.strip_prefix("```") {
            let mut body = String::new();
            for (_, inner) in lines.by_ref() {
                if inner.trim() == "```" {
                    break;
                }
                body.push_str(inner);
                body.push('\n');
            }
            out.push(Block {
                info: info.trim().to_string(),
                line: index + 1,
                body,
                replace: std::mem::take(&mut replace),
                skip: skip.take(),
            });
        }
    }
    assert!(
        replace.is_empty() && skip.is_none(),
        "a directive at the end of the README belongs to no block"
    );
    out
}

/// A folder laid out like a checkout with the official files beside it: `ROOT/work` (where the
/// blocks run) and `ROOT/shared` → the real official folder.
fn workplace() -> (tempfile::TempDir, PathBuf) {
    let root = tempfile::tempdir().expect("temporary folder");
    let shared = ciberpath_testdata::path("labs")
        .parent()
        .expect("labs/ has a parent")
        .to_path_buf();
    std::os::unix::fs::symlink(&shared, root.path().join("shared")).expect("symlink shared");
    let work = root.path().join("work");
    std::fs::create_dir(&work).expect("work folder");
    (root, work)
}

fn path_with_binary() -> String {
    let bin = Path::new(env!("CARGO_BIN_EXE_ciberpath"))
        .parent()
        .expect("the binary is in a folder")
        .to_path_buf();
    match std::env::var_os("PATH") {
        Some(path) => format!("{}:{}", bin.display(), path.to_string_lossy()),
        None => bin.display().to_string(),
    }
}

/// Runs `script` under bash in `dir`; returns (exit code, output) or panics on the time limit.
fn run_block(script: &str, dir: &Path, line: usize) -> (Option<i32>, String) {
    let log = dir.join(format!(".block-{line}.log"));
    let log_file = std::fs::File::create(&log).expect("log file");
    let mut child = Command::new("bash")
        .args(["-euo", "pipefail", "-c", script])
        .current_dir(dir)
        .env("PATH", path_with_binary())
        .env_remove("CIBERPATH_SHARED")
        .stdin(Stdio::null())
        .stdout(log_file.try_clone().expect("log file"))
        .stderr(log_file)
        .process_group(0)
        .spawn()
        .expect("bash runs");
    let began = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break Some(status);
        }
        if began.elapsed() > BLOCK_LIMIT {
            break None;
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    // The block's background jobs (a server started with `&`) end with it.
    let _ = Command::new("kill")
        .args(["-KILL", "--", &format!("-{}", child.id())])
        .stderr(Stdio::null())
        .status();
    let _ = child.wait();
    let mut output = String::new();
    if let Ok(mut file) = std::fs::File::open(&log) {
        let _ = file.read_to_string(&mut output);
    }
    match status {
        Some(status) => (status.code(), output),
        None => panic!(
            "README block at line {line} ran over {BLOCK_LIMIT:?}:\n{script}\n--- output ---\n{output}"
        ),
    }
}

#[test]
fn every_sh_block_of_the_readme_runs_as_written() {
    let all = blocks(&readme());
    let sh: Vec<&Block> = all.iter().filter(|b| b.info == "sh").collect();
    assert!(sh.len() >= 5, "the README has its command blocks");
    let (_root, work) = workplace();
    let mut ran = 0;
    for block in sh {
        if let Some(reason) = &block.skip {
            eprintln!("README:{}: not run here: {reason}", block.line);
            continue;
        }
        let mut script = block.body.clone();
        for (from, to) in &block.replace {
            assert!(
                script.contains(from.as_str()),
                "README:{}: the directive replaces {from:?}, which the block does not contain",
                block.line
            );
            script = script.replace(from.as_str(), to);
        }
        let began = Instant::now();
        let (code, output) = run_block(&script, &work, block.line);
        assert_eq!(
            code,
            Some(0),
            "README block at line {} failed:\n{script}\n--- output ---\n{output}",
            block.line
        );
        eprintln!(
            "README:{}: ok in {:.1} s",
            block.line,
            began.elapsed().as_secs_f64()
        );
        ran += 1;
    }
    assert!(ran >= 5, "ran {ran} blocks");
}

/// The flags a synopsis or a help text names: `--long` and `-s` words.
fn flags(text: &str) -> std::collections::BTreeSet<String> {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '-'))
        .filter(|word| {
            let long = word.strip_prefix("--").is_some_and(|rest| {
                rest.len() > 1 && rest.starts_with(|c: char| c.is_ascii_lowercase())
            });
            let short = word.len() == 2
                && word.starts_with('-')
                && word[1..].starts_with(|c: char| c.is_ascii_alphabetic());
            long || short
        })
        .map(str::to_string)
        .collect()
}

fn help_of(subcommand: &[&str]) -> String {
    let output = Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .args(subcommand)
        .arg("--help")
        .output()
        .expect("ciberpath runs");
    assert!(output.status.success(), "{subcommand:?} --help");
    String::from_utf8_lossy(&output.stdout).into_owned()
}

/// The options of a `--help` text, each as the set of its names (`-p, --pos` → {-p, --pos}),
/// without clap's own `--help` and `--version`.
fn help_options(help: &str) -> Vec<std::collections::BTreeSet<String>> {
    let mut out = Vec::new();
    for line in help.lines() {
        let trimmed = line.trim_start();
        if !trimmed.starts_with('-') {
            continue;
        }
        // "-p, --pos <POS>  text": the names come before the first double space.
        let head = trimmed.split("  ").next().unwrap_or(trimmed);
        let names = flags(head);
        if !(names.is_empty() || names.contains("--help") || names.contains("--version")) {
            out.push(names);
        }
    }
    out
}

/// The commands of a synopsis block: a line opening with `ciberpath ` starts one, indented
/// lines continue it.
fn synopsis_commands(body: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for line in body.lines() {
        match out.last_mut() {
            Some(command) if !line.starts_with("ciberpath ") => {
                command.push(' ');
                command.push_str(line.trim());
            }
            _ => out.push(line.to_string()),
        }
    }
    out
}

#[test]
fn every_synopsis_names_the_flags_of_its_help() {
    let synopses: Vec<Block> = blocks(&readme())
        .into_iter()
        .filter(|b| b.info == "text" && b.body.starts_with("ciberpath "))
        .collect();
    let mut checked = 0;
    for block in synopses {
        for command in synopsis_commands(&block.body) {
            let subcommand: Vec<&str> = command
                .split_whitespace()
                .skip(1)
                .take_while(|w| w.chars().all(|c| c.is_ascii_lowercase()))
                .collect();
            let mut documented = flags(&command);
            documented.remove("--help");
            let options = help_options(&help_of(&subcommand));
            let name = format!(
                "README:{}: `ciberpath {}`",
                block.line,
                subcommand.join(" ")
            );
            let undocumented: Vec<_> = options
                .iter()
                .filter(|names| names.is_disjoint(&documented))
                .collect();
            assert!(
                undocumented.is_empty(),
                "{name}: --help has options the synopsis lacks: {undocumented:?}"
            );
            let unknown: Vec<_> = documented
                .iter()
                .filter(|flag| !options.iter().any(|names| names.contains(*flag)))
                .collect();
            assert!(
                unknown.is_empty(),
                "{name}: the synopsis names options --help does not have: {unknown:?}"
            );
            checked += 1;
        }
    }
    // serve, run, agent, trace, gen, bench, bench merge, render.
    assert!(checked >= 8, "checked {checked} synopses");
}
