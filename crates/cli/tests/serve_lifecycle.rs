//! `ciberpath serve` as a person meets it: what is refused at start-up instead of waiting for
//! ever, what it says when a run starts and ends, that it says it is still serving and how to
//! stop it, that Ctrl-C ends it cleanly with its files complete, and that a closed stdout is no
//! error.
mod common;
mod process;

use std::process::Stdio;
use std::time::Duration;

use common::{default_maze_lab, five_position_grid, open_lab, param_file, time_of, Client};
use process::{assert_no_error, free_port, run, write, Ciberpath};

const ROBOT: &str = r#"<Robot Id="1" Name="tester"/>"#;

/// Reads Measures until one with Time ≥ `time`, answering each with `actions`; panics with the
/// server's stderr when none comes.
fn drive_until(server: &Ciberpath, client: &Client, time: u32, actions: &str) -> String {
    loop {
        let Some((bytes, _)) = client.recv_within(Duration::from_secs(3)) else {
            panic!("no Measures; server stderr:\n{}", server.stderr());
        };
        let text = String::from_utf8_lossy(&bytes)
            .trim_end_matches('\0')
            .to_string();
        client.act(actions);
        if time_of(&text) >= time {
            return text;
        }
    }
}

/// Registers a robot with `server`; panics with the server's stderr when no Reply comes.
fn register(server: &Ciberpath, addr: std::net::SocketAddr, xml: &str) -> Client {
    let mut client = Client::new();
    client.send_to(xml.as_bytes(), addr);
    match client.recv_within(Duration::from_secs(3)) {
        Some((_, from)) => client.robot_addr = Some(from),
        None => panic!(
            "no Reply from {addr}; server stderr:\n{}\nstdout:\n{}",
            server.stderr(),
            server.stdout()
        ),
    }
    client
}

const SLOW: &str = r#"<Actions LeftMotor="0.05" RightMotor="0.05"/>"#;

#[test]
fn a_grid_without_positions_is_refused_at_start_up_naming_the_grid() {
    let dir = tempfile::tempdir().expect("tmp");
    write(dir.path(), "empty-grid.xml", "<Grid>\n</Grid>\n");
    let lab = default_maze_lab(dir.path()).display().to_string();
    let (code, stdout, stderr) = run(
        dir.path(),
        &[
            "serve",
            "--port",
            "0",
            "--lab",
            &lab,
            "--grid",
            "empty-grid.xml",
            "--autostart",
            "1",
            "--exit-on-finish",
        ],
    );
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("empty-grid.xml: the grid has no start positions"),
        "{stderr}"
    );
    assert!(!stdout.contains("listening"), "{stdout}");
}

#[test]
fn an_autostart_the_grid_cannot_satisfy_is_refused_at_start_up() {
    let dir = tempfile::tempdir().expect("tmp");
    let (code, _, stderr) = run(dir.path(), &["serve", "--port", "0", "--autostart", "3"]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("--autostart 3: the built-in default grid has only 1 start position,"),
        "{stderr}"
    );
    let grid = five_position_grid(dir.path()).display().to_string();
    let (code, _, stderr) = run(
        dir.path(),
        &[
            "serve",
            "--port",
            "0",
            "--lab",
            &default_maze_lab(dir.path()).display().to_string(),
            "--grid",
            &grid,
            "--autostart",
            "6",
        ],
    );
    assert_eq!(code, Some(2), "{stderr}");
    assert!(stderr.contains("has only 5 start positions"), "{stderr}");
}

#[test]
fn output_files_in_missing_folders_are_refused_before_the_run() {
    let dir = tempfile::tempdir().expect("tmp");
    for (flag, value, needle) in [
        (
            "--json",
            "nodir/out.json",
            "--json nodir/out.json: the folder nodir does not exist",
        ),
        (
            "--log",
            "nodir/run.log",
            "--log nodir/run.log: the folder nodir does not exist",
        ),
        (
            "--output-dir",
            "nodir",
            "--output-dir nodir: no such folder",
        ),
    ] {
        let (code, _, stderr) = run(dir.path(), &["serve", "--port", "0", flag, value]);
        assert_eq!(code, Some(2), "{flag}: {stderr}");
        assert!(stderr.contains(needle), "{flag}: {stderr}");
    }
}

#[test]
fn range_errors_read_like_sentences() {
    let dir = tempfile::tempdir().expect("tmp");
    for (args, needle) in [
        (&["serve", "--autostart", "0"][..], "must be at least 1"),
        (
            &["serve", "--scoring", "7"][..],
            "[possible values: 0, 1, 2, 3]",
        ),
        (
            &["serve", "--drop-actions", "1.5"][..],
            "must be from 0 to 1",
        ),
        (&["serve", "--late-actions=-0.5"][..], "must be from 0 to 1"),
    ] {
        let (code, _, stderr) = run(dir.path(), args);
        assert_eq!(code, Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
        assert!(!stderr.contains("is not in"), "{args:?}: {stderr}");
    }
}

#[test]
fn a_port_in_use_says_who_may_hold_it_and_what_to_do() {
    let dir = tempfile::tempdir().expect("tmp");
    let first = Ciberpath::start(dir.path(), "first", &["serve", "--port", "0"]);
    let port = first.listening_addr().port().to_string();
    let (code, _, stderr) = run(dir.path(), &["serve", "--port", &port]);
    assert_eq!(code, Some(2), "{stderr}");
    for needle in [
        format!("cannot bind UDP 127.0.0.1:{port}"),
        "another simulator or `ciberpath serve` is using port".to_string(),
        "--port".to_string(),
    ] {
        assert!(stderr.contains(&needle), "{needle}: {stderr}");
    }
}

#[test]
fn the_start_and_the_end_of_a_run_are_told_with_each_robots_outcome_and_files() {
    let dir = tempfile::tempdir().expect("tmp");
    param_file(dir.path(), r#"SimTime="30" CycleTime="50""#);
    let mut server = Ciberpath::start(
        dir.path(),
        "serve",
        &[
            "serve",
            "--port",
            "0",
            "--param",
            "params.xml",
            "--sync",
            "--autostart",
            "1",
            "--exit-on-finish",
            "--json",
            "out.json",
            "--log",
            "run.log",
        ],
    );
    let addr = server.listening_addr();
    server.wait_stderr(
        "the run starts when 1 robot has registered (--autostart 1)",
        SECOND,
    );
    let client = register(&server, addr, ROBOT);
    drive_until(&server, &client, 30, SLOW);
    let status = server.wait(Duration::from_secs(10));
    assert!(status.success(), "{}", server.stderr());
    let stderr = server.stderr();
    for needle in [
        "ciberpath serve: run started by --autostart 1, 1 robot registered: 1 \"tester\"\n",
        "ciberpath serve: run ended at cycle 30: SimTime reached\n",
        // The default maze's start faces a wall: driving on, the robot hits it once (+2).
        "ciberpath serve:   robot 1 \"tester\": Running, 30 cycles, score 202 (penalty: lower is \
         better), 1 collision\n",
    ] {
        assert!(stderr.contains(needle), "{needle:?} in:\n{stderr}");
    }
    assert_eq!(stderr.matches("wrote out.json\n").count(), 1, "{stderr}");
    assert_eq!(stderr.matches("wrote run.log\n").count(), 1, "{stderr}");
    let started = stderr.find("run started").expect("started");
    let ended = stderr.find("run ended").expect("ended");
    assert!(started < ended, "{stderr}");
    let outcome: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("out.json")).expect("json"))
            .expect("valid JSON");
    assert_eq!(outcome["robots"][0]["score"], 202, "{outcome}");
    assert_eq!(outcome["robots"][0]["collisions"], 1, "{outcome}");
}

const SECOND: Duration = Duration::from_secs(5);

#[test]
fn without_exit_on_finish_the_server_says_it_still_serves_and_ctrl_c_ends_it() {
    let dir = tempfile::tempdir().expect("tmp");
    param_file(dir.path(), r#"SimTime="20" CycleTime="20""#);
    let mut server = Ciberpath::start(
        dir.path(),
        "serve",
        &[
            "serve",
            "--port",
            "0",
            "--param",
            "params.xml",
            "--sync",
            "--autostart",
            "1",
            "--json",
            "out.json",
            "--log",
            "run.log",
        ],
    );
    let addr = server.listening_addr();
    let client = register(&server, addr, ROBOT);
    drive_until(&server, &client, 20, SLOW);
    server.wait_stderr("still serving on", SECOND);
    let stderr = server.stderr();
    assert!(
        stderr.contains(&format!(
            "ciberpath serve: still serving on {addr} (agents and viewers see the final state): \
             stop it with Ctrl-C (or kill {}), or give --exit-on-finish to end serve with the run",
            server.child.id()
        )),
        "{stderr}"
    );
    // The run's files are complete although the server goes on.
    assert!(stderr.contains("wrote out.json") && stderr.contains("wrote run.log"));
    let log = std::fs::read_to_string(dir.path().join("run.log")).expect("log");
    assert!(
        log.ends_with("</Log>\n"),
        "the log is closed at the end of the run"
    );
    assert!(
        server.child.try_wait().expect("status").is_none(),
        "still running"
    );
    server.interrupt();
    let status = server.wait(SECOND);
    assert_eq!(status.code(), Some(0), "{}", server.stderr());
    let stderr = server.stderr();
    assert_eq!(
        stderr.matches("run ended").count(),
        1,
        "told once:\n{stderr}"
    );
    assert_eq!(stderr.matches("wrote out.json").count(), 1, "{stderr}");
    assert!(
        stderr.ends_with("ciberpath serve: stopped (Ctrl-C or kill)\n"),
        "{stderr}"
    );
}

#[test]
fn ctrl_c_during_a_run_ends_it_as_interrupted_with_log_and_json_complete() {
    let dir = tempfile::tempdir().expect("tmp");
    param_file(dir.path(), r#"SimTime="5000" CycleTime="10""#);
    let mut server = Ciberpath::start(
        dir.path(),
        "serve",
        &[
            "serve",
            "--port",
            "0",
            "--param",
            "params.xml",
            "--autostart",
            "1",
            "--json",
            "out.json",
            "--log",
            "run.log",
        ],
    );
    let addr = server.listening_addr();
    let client = register(&server, addr, ROBOT);
    drive_until(&server, &client, 10, SLOW);
    server.interrupt();
    let status = server.wait(SECOND);
    assert_eq!(status.code(), Some(0), "{}", server.stderr());
    let stderr = server.stderr();
    assert!(
        stderr.contains(": interrupted (Ctrl-C or kill)\n")
            && stderr.contains("ciberpath serve:   robot 1 \"tester\": Running, "),
        "{stderr}"
    );
    assert!(!stderr.contains("still serving"), "{stderr}");
    let log = std::fs::read_to_string(dir.path().join("run.log")).expect("log");
    assert!(log.ends_with("</Log>\n"), "the log is complete");
    let outcome: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("out.json")).expect("json"))
            .expect("valid JSON");
    let time = outcome["time"].as_u64().expect("time");
    assert!((10..5000).contains(&time), "{outcome}");
    assert!(
        stderr.contains(&format!("run ended at cycle {time}: interrupted")),
        "{stderr}"
    );
}

#[test]
fn a_viewer_start_is_told_as_such_and_a_reference_file_is_named_once() {
    let dir = tempfile::tempdir().expect("tmp");
    let lab = open_lab(dir.path()).display().to_string();
    let grid = five_position_grid(dir.path()).display().to_string();
    param_file(dir.path(), r#"CycleTime="10""#);
    let server = Ciberpath::start(
        dir.path(),
        "serve",
        &[
            "serve",
            "--port",
            "0",
            "--param",
            "params.xml",
            "--lab",
            &lab,
            "--grid",
            &grid,
            "--scoring",
            "2",
        ],
    );
    let addr = server.listening_addr();
    server.wait_stderr("the run starts at a viewer's Start", SECOND);
    let mut robots = [Client::new(), Client::new()];
    robots[0].register(addr, ROBOT);
    robots[1].register(addr, r#"<Robot Id="2" Name="second"/>"#);
    let mut viewer = Client::new();
    viewer.register(addr, "<View/>\0");
    viewer.act("<Start/>\0");
    server.wait_stderr("run started", SECOND);
    drive_until(&server, &robots[0], 5, SLOW);
    let stderr = server.stderr();
    assert!(
        stderr.contains(
            "ciberpath serve: run started by a viewer's Start, 2 robots registered: 1 \"tester\", \
             2 \"second\""
        ),
        "{stderr}"
    );
    // mapping.out is written once per robot that starts, and named once.
    assert_eq!(
        stderr.matches("mapping.out\n").count(),
        1,
        "named once:\n{stderr}"
    );
    assert!(dir.path().join("mapping.out").exists());
}

#[test]
fn a_closed_stdout_is_no_error_for_serve() {
    let dir = tempfile::tempdir().expect("tmp");
    param_file(dir.path(), r#"SimTime="10" CycleTime="20""#);
    let port = free_port().to_string();
    let mut server = Ciberpath::start_with_stdout(
        dir.path(),
        "serve",
        &[
            "serve",
            "--port",
            &port,
            "--param",
            "params.xml",
            "--sync",
            "--autostart",
            "1",
            "--exit-on-finish",
        ],
        Stdio::piped(),
    );
    // The reader goes away before the server writes its listening line.
    drop(server.child.stdout.take());
    server.wait_stderr("waiting for robots", SECOND);
    let mut client = Client::new();
    client.register(format!("127.0.0.1:{port}").parse().expect("addr"), ROBOT);
    drive_until(&server, &client, 10, SLOW);
    let status = server.wait(SECOND);
    assert_eq!(status.code(), Some(0), "{}", server.stderr());
    assert_no_error(&server.stderr());
}

#[test]
fn ctrl_c_before_any_robot_registered_says_so_and_what_was_not_written() {
    let dir = tempfile::tempdir().expect("tmp");
    let mut server = Ciberpath::start(
        dir.path(),
        "serve",
        &[
            "serve", "--port", "0", "--json", "out.json", "--log", "run.log",
        ],
    );
    server.listening_addr();
    server.wait_stderr("waiting for robots", SECOND);
    server.interrupt();
    let status = server.wait(SECOND);
    assert_eq!(status.code(), Some(0), "{}", server.stderr());
    let stderr = server.stderr();
    for needle in [
        "ciberpath serve: stopped before the run started, at cycle ",
        ": interrupted (Ctrl-C or kill)\n",
        "ciberpath serve:   no robot had registered\n",
        "ciberpath serve: --log run.log: not written, no robot registered\n",
        "wrote out.json\n",
    ] {
        assert!(stderr.contains(needle), "{needle:?} in:\n{stderr}");
    }
    assert!(!dir.path().join("run.log").exists());
    let outcome: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("out.json")).expect("json"))
            .expect("valid JSON");
    assert_eq!(outcome["robots"], serde_json::json!([]), "{outcome}");
}
