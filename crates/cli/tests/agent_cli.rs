//! `ciberpath agent` as a person meets it, against `ciberpath serve --sync` on the built-in maze
//! (well under a second per run): its progress on a terminal and none elsewhere, the final line,
//! the files named once, the summary's cycles, a closed stdout, an agent started before its
//! simulator, and output folders checked before registering.
mod process;

use std::process::{Command, Stdio};
use std::time::Duration;

use process::{assert_no_error, free_port, run, Ciberpath};

const LIMIT: Duration = Duration::from_secs(60);

/// A lock-step server on the built-in maze that ends with the run, writing `server.json`.
fn server(dir: &std::path::Path) -> Ciberpath {
    Ciberpath::start(
        dir,
        "serve",
        &[
            "serve",
            "--port",
            "0",
            "--sync",
            "--autostart",
            "1",
            "--exit-on-finish",
            "--json",
            "server.json",
        ],
    )
}

fn json(path: &std::path::Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}\n{text}", path.display()))
}

#[test]
fn on_a_terminal_the_agent_shows_its_progress_then_a_final_line() {
    let dir = tempfile::tempdir().expect("tmp");
    let mut serve = server(dir.path());
    let port = serve.listening_addr().port().to_string();
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/peers/tty_stderr.py");
    let transcript = dir.path().join("terminal.txt");
    let output = Command::new("python3")
        .arg(script)
        .arg(&transcript)
        .arg(env!("CARGO_BIN_EXE_ciberpath"))
        .args([
            "agent",
            "--port",
            &port,
            "-f",
            "run",
            "--json",
            "agent.json",
        ])
        .current_dir(dir.path())
        .stdin(Stdio::null())
        .output()
        .expect("python3 runs (it is part of the machine image)");
    let drawn =
        String::from_utf8_lossy(&std::fs::read(&transcript).expect("transcript")).into_owned();
    assert!(output.status.success(), "{:?}: {drawn}", output.status);
    for needle in [
        "ciberpath agent: cycle ",
        // serve's default SimTime is the original's 1800.
        " of 1800, exploring, looking for the token, ",
        // The first cycle of each state is drawn, however fast the run: on the built-in maze the
        // token is found at cycle 1400 and the way home proven three cycles later, at the token.
        ", token found, exploring to prove the shortest way home, ",
        ", returning home along the proven path, ",
        " cells known (",
    ] {
        assert!(drawn.contains(needle), "{needle:?} not drawn:\n{drawn}");
    }
    assert!(
        drawn.contains('\r') || drawn.contains("\x1b["),
        "updated in place: {drawn:?}"
    );
    assert!(drawn.contains("wrote run.map"), "{drawn}");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        stdout.starts_with("ciberpath agent: success: EndLed at cycle "),
        "{stdout}"
    );
    assert!(
        stdout.contains("(token found at cycle ") && stdout.trim_end().ends_with(')'),
        "{stdout}"
    );
    assert!(serve.wait(LIMIT).success(), "{}", serve.stderr());
}

#[test]
fn off_a_terminal_nothing_is_drawn_the_files_are_named_once_and_the_cycles_agree() {
    let dir = tempfile::tempdir().expect("tmp");
    let mut serve = server(dir.path());
    let port = serve.listening_addr().port().to_string();
    let mut agent = Ciberpath::start(
        dir.path(),
        "agent",
        &[
            "agent",
            "--port",
            &port,
            "-f",
            "run",
            "--json",
            "agent.json",
        ],
    );
    assert!(agent.wait(LIMIT).success(), "{}", agent.stderr());
    assert!(serve.wait(LIMIT).success(), "{}", serve.stderr());
    let stderr = agent.stderr();
    assert!(
        !stderr.contains("cells known"),
        "no progress off a terminal:\n{stderr}"
    );
    for file in ["run.map", "run.path", "agent.json"] {
        assert_eq!(
            stderr.matches(&format!("wrote {file}\n")).count(),
            1,
            "{file} named once:\n{stderr}"
        );
    }
    let summary = json(&dir.path().join("agent.json"));
    let outcome = json(&dir.path().join("server.json"));
    let cycles = summary["cycles"].as_u64().expect("cycles");
    // `cycles` is the simulator's EndLed cycle; `end_cycle` the Measures the agent answered
    // with EndLed, applied one cycle later.
    assert_eq!(
        outcome["robots"][0]["end_led_cycle"].as_u64(),
        Some(cycles),
        "{summary} vs {outcome}"
    );
    assert_eq!(summary["end_cycle"].as_u64(), Some(cycles - 1), "{summary}");
    assert_eq!(
        agent.stdout(),
        format!(
            "ciberpath agent: success: EndLed at cycle {cycles} (token found at cycle {}, path \
             proven at {}, ReturningLed at {})\n",
            summary["token_found_cycle"], summary["proven_cycle"], summary["returning_cycle"]
        )
    );
}

#[test]
fn a_closed_stdout_is_no_error_for_the_agent() {
    let dir = tempfile::tempdir().expect("tmp");
    let mut serve = server(dir.path());
    let port = serve.listening_addr().port().to_string();
    let mut agent = Ciberpath::start_with_stdout(
        dir.path(),
        "agent",
        &["agent", "--port", &port],
        Stdio::piped(),
    );
    drop(agent.child.stdout.take());
    let status = agent.wait(LIMIT);
    assert_eq!(status.code(), Some(0), "{}", agent.stderr());
    assert_no_error(&agent.stderr());
    assert!(serve.wait(LIMIT).success());
}

#[test]
fn an_agent_started_before_its_simulator_registers_once_the_simulator_listens() {
    let dir = tempfile::tempdir().expect("tmp");
    let port = free_port().to_string();
    let mut agent = Ciberpath::start(dir.path(), "agent", &["agent", "--port", &port]);
    // The first registration is lost: nothing listens yet.
    std::thread::sleep(Duration::from_millis(700));
    let mut serve = Ciberpath::start(
        dir.path(),
        "serve",
        &[
            "serve",
            "--port",
            &port,
            "--sync",
            "--autostart",
            "1",
            "--exit-on-finish",
        ],
    );
    let status = agent.wait(LIMIT);
    assert!(status.success(), "{}", agent.stderr());
    assert!(agent.stdout().contains("success"), "{}", agent.stdout());
    assert!(serve.wait(LIMIT).success(), "{}", serve.stderr());
    let log = serve.stderr();
    assert_eq!(log.matches("robot registered peer=").count(), 1, "{log}");
    assert!(!log.contains("refused"), "{log}");
}

#[test]
fn output_files_in_missing_folders_are_refused_before_registering() {
    let dir = tempfile::tempdir().expect("tmp");
    // Port 9 (discard): a case that wrongly went on to register would fail differently.
    for (args, needle) in [
        (
            &["-f", "nodir/run"][..],
            "-f nodir/run: the folder nodir does not exist",
        ),
        (
            &["--json", "nodir/a.json"][..],
            "--json nodir/a.json: the folder nodir does not exist",
        ),
    ] {
        let mut full = vec!["agent", "--port", "9"];
        full.extend_from_slice(args);
        let (code, _, stderr) = run(dir.path(), &full);
        assert_eq!(code, Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
    }
}

#[test]
fn range_errors_read_like_sentences() {
    let dir = tempfile::tempdir().expect("tmp");
    for (args, needle) in [
        (
            &["agent", "-c", "6"][..],
            "[possible values: 1, 2, 3, 4, 5]",
        ),
        (&["agent", "--port", "0"][..], "must be at least 1"),
    ] {
        let (code, _, stderr) = run(dir.path(), args);
        assert_eq!(code, Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
        assert!(!stderr.contains("is not in"), "{args:?}: {stderr}");
    }
}

#[test]
fn help_names_the_default_files_and_the_summarys_cycles() {
    let dir = tempfile::tempdir().expect("tmp");
    let (code, stdout, _) = run(dir.path(), &["agent", "--help"]);
    assert_eq!(code, Some(0));
    let help = stdout.split_whitespace().collect::<Vec<_>>().join(" ");
    for needle in [
        "`-f run` writes run.map and run.path; the default writes map.out and map.path",
        "[default: map.out]",
        "`end_cycle` is normally `cycles` − 1",
    ] {
        assert!(help.contains(needle), "{needle:?} not in:\n{stdout}");
    }
}
