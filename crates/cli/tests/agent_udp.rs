//! `ciberpath agent` over real loopback UDP: the real binary against `ciberpath serve` (whole
//! missions lock-step, also with faults; one short real-time run; killed mid-run), against a
//! scripted fake simulator, against nothing, and with bad flags (`protocol.md` §1, §4.5).
mod common;

use std::fs::File;
use std::net::{SocketAddr, UdpSocket};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

use common::{param_file, shared, ServeProcess};

/// A running `ciberpath agent`, killed on drop; its stdout and stderr go to files in `dir`.
struct AgentProcess {
    child: Child,
    dir: PathBuf,
}

impl AgentProcess {
    fn start(dir: &Path, args: &[&str]) -> AgentProcess {
        let out = File::create(dir.join("agent.stdout")).expect("stdout file");
        let err = File::create(dir.join("agent.stderr")).expect("stderr file");
        let child = Command::new(env!("CARGO_BIN_EXE_ciberpath"))
            .arg("agent")
            .args(args)
            .current_dir(dir)
            .stdout(Stdio::from(out))
            .stderr(Stdio::from(err))
            .spawn()
            .expect("ciberpath binary runs");
        AgentProcess {
            child,
            dir: dir.to_path_buf(),
        }
    }

    /// Waits for the exit, at most `limit` (panics with the agent's stderr past it).
    fn wait(&mut self, limit: Duration) -> ExitStatus {
        let end = Instant::now() + limit;
        while Instant::now() < end {
            if let Ok(Some(status)) = self.child.try_wait() {
                return status;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        panic!(
            "the agent did not exit within {limit:?}; stderr:\n{}",
            self.stderr()
        );
    }

    fn stderr(&self) -> String {
        std::fs::read_to_string(self.dir.join("agent.stderr")).unwrap_or_default()
    }

    fn stdout(&self) -> String {
        std::fs::read_to_string(self.dir.join("agent.stdout")).unwrap_or_default()
    }
}

impl Drop for AgentProcess {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn json(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}\n{text}", path.display()))
}

/// The map file is 27 lines of 55 characters; the path file starts and ends with `0 0` and
/// moves one cell (2 units along one axis) per line. Returns the number of path lines.
fn check_files(map: &Path, path: &Path) -> usize {
    let map_text = std::fs::read_to_string(map).expect("the map file exists");
    let lines: Vec<&str> = map_text.lines().collect();
    assert_eq!(lines.len(), 27, "{map_text}");
    assert!(lines.iter().all(|l| l.chars().count() == 55), "{map_text}");
    let path_text = std::fs::read_to_string(path).expect("the path file exists");
    let points: Vec<(i64, i64)> = path_text
        .lines()
        .map(|l| {
            let mut it = l
                .split_whitespace()
                .map(|v| v.parse::<i64>().expect("integer"));
            (it.next().expect("x"), it.next().expect("y"))
        })
        .collect();
    assert_eq!(points.first(), Some(&(0, 0)), "{path_text}");
    assert_eq!(points.last(), Some(&(0, 0)), "{path_text}");
    for pair in points.windows(2) {
        let (dx, dy) = (pair[1].0 - pair[0].0, pair[1].1 - pair[0].1);
        assert_eq!(dx.abs() + dy.abs(), 2, "one cell per line: {path_text}");
    }
    points.len()
}

/// The one robot of a `serve --json` outcome.
fn robot(outcome: &serde_json::Value) -> &serde_json::Value {
    let robots = outcome["robots"].as_array().expect("robots");
    assert_eq!(robots.len(), 1, "{outcome}");
    &robots[0]
}

/// A whole mission on the default maze over UDP, lock-step (`serve --sync`: each step as soon as
/// the agent has answered, at the latest after CycleTime), so it waits for nothing but the agent;
/// `real_time_is_paced_and_the_agent_keeps_up` covers real-time pacing.
fn lockstep_run(extra_serve_args: &[&str]) {
    let dir = tempfile::tempdir().expect("tmp");
    let params = param_file(dir.path(), r#"SimTime="5000" CycleTime="50""#);
    let server_json = dir.path().join("server.json");
    let params_arg = params.display().to_string();
    let json_arg = server_json.display().to_string();
    let mut serve_args = vec![
        "--sync",
        "--autostart",
        "1",
        "--exit-on-finish",
        "--json",
        &json_arg,
        "--param",
        &params_arg,
    ];
    serve_args.extend_from_slice(extra_serve_args);
    let mut server = ServeProcess::start(&serve_args);
    let port = server.addr.port().to_string();
    let started = Instant::now();
    let mut agent = AgentProcess::start(
        dir.path(),
        &["-h", "127.0.0.1", "--port", &port, "--json", "agent.json"],
    );
    let status = agent.wait(Duration::from_secs(300));
    assert!(status.success(), "{status}: {}", agent.stderr());
    assert!(
        agent.stdout().contains("EndLed at cycle"),
        "{}",
        agent.stdout()
    );
    eprintln!("lock-step run took {:?}", started.elapsed());

    let lines = check_files(&dir.path().join("map.out"), &dir.path().join("map.path"));
    assert!(lines > 2, "the path goes somewhere");
    let summary = json(&dir.path().join("agent.json"));
    assert_eq!(summary["success"], true, "{summary}");
    assert_eq!(summary["ending"], "end_led", "{summary}");
    assert_eq!(summary["final_state"], "Done", "{summary}");
    assert!(summary["token_found_cycle"].is_u64(), "{summary}");

    assert!(server.wait_exit(Duration::from_secs(10)).is_some());
    let outcome = json(&server_json);
    let robot = robot(&outcome);
    assert_eq!(robot["state"], "Finished", "{outcome}");
    assert_eq!(robot["collisions"], 0, "{outcome}");
    let end = robot["end_led_cycle"].as_u64().expect("an EndLed cycle");
    assert_eq!(
        summary["cycles"].as_u64(),
        Some(end),
        "{summary} vs {outcome}"
    );
}

#[test]
fn the_default_maze_finishes_over_udp_with_files_and_no_collision() {
    lockstep_run(&[]);
}

#[test]
fn lost_and_late_actions_still_finish_without_collision() {
    lockstep_run(&["--drop-actions", "0.05", "--late-actions", "0.05"]);
}

/// Real time, briefly: 80 cycles of 50 ms. The server paces the run (it takes at least 4 s), the
/// agent answers every cycle in time (it drives, without a collision), and at SimTime the agent
/// reports the run ended without EndLed (exit 1) after writing its files.
#[test]
fn real_time_is_paced_and_the_agent_keeps_up() {
    const CYCLES: u64 = 80;
    let dir = tempfile::tempdir().expect("tmp");
    let params = param_file(dir.path(), &format!(r#"SimTime="{CYCLES}" CycleTime="50""#));
    let server_json = dir.path().join("server.json");
    let params_arg = params.display().to_string();
    let json_arg = server_json.display().to_string();
    let mut server = ServeProcess::start(&[
        "--autostart",
        "1",
        "--exit-on-finish",
        "--json",
        &json_arg,
        "--param",
        &params_arg,
    ]);
    let port = server.addr.port().to_string();
    let started = Instant::now();
    let mut agent = AgentProcess::start(dir.path(), &["-h", "127.0.0.1", "--port", &port]);
    let status = agent.wait(Duration::from_secs(60));
    let elapsed = started.elapsed();
    assert_eq!(status.code(), Some(1), "{}", agent.stderr());
    assert!(
        elapsed >= Duration::from_millis(CYCLES * 50),
        "{CYCLES} cycles of 50 ms took only {elapsed:?}"
    );
    assert!(dir.path().join("map.out").is_file(), "the map is written");
    assert!(server.wait_exit(Duration::from_secs(10)).is_some());
    let outcome = json(&server_json);
    assert_eq!(outcome["time"].as_u64(), Some(CYCLES), "{outcome}");
    let robot = robot(&outcome);
    assert_eq!(robot["collisions"], 0, "{outcome}");
    let travelled = robot["distance"].as_f64().expect("a distance");
    assert!(travelled > 1.0, "the agent drove in real time: {outcome}");
}

/// A port nothing listens on (bound, then released).
fn free_port() -> u16 {
    let socket = UdpSocket::bind("127.0.0.1:0").expect("bind");
    socket.local_addr().expect("addr").port()
}

#[test]
fn no_simulator_fails_within_seconds_naming_host_and_port() {
    let dir = tempfile::tempdir().expect("tmp");
    let port = free_port();
    let started = Instant::now();
    let mut agent = AgentProcess::start(dir.path(), &["--port", &port.to_string()]);
    let status = agent.wait(Duration::from_secs(10));
    assert!(
        started.elapsed() < Duration::from_secs(5),
        "{:?}",
        started.elapsed()
    );
    assert_eq!(status.code(), Some(1), "{}", agent.stderr());
    let stderr = agent.stderr();
    assert!(
        stderr.contains(&format!("no simulator answered at 127.0.0.1:{port}")),
        "{stderr}"
    );
}

#[test]
fn a_killed_simulator_is_reported_lost_and_the_files_are_left() {
    let dir = tempfile::tempdir().expect("tmp");
    let params = param_file(dir.path(), r#"SimTime="5000" CycleTime="20""#);
    let mut server =
        ServeProcess::start(&["--autostart", "1", "--param", &params.display().to_string()]);
    let port = server.addr.port().to_string();
    let mut agent = AgentProcess::start(
        dir.path(),
        &["--port", &port, "-f", "out", "--json", "agent.json"],
    );
    // 1.5 s is about 75 cycles: the run is under way, far from its end.
    std::thread::sleep(Duration::from_millis(1500));
    server.child.kill().expect("kill the server");
    let killed = Instant::now();
    let status = agent.wait(Duration::from_secs(10));
    assert!(
        killed.elapsed() < Duration::from_secs(5),
        "{:?}",
        killed.elapsed()
    );
    assert_eq!(status.code(), Some(1), "{}", agent.stderr());
    let stderr = agent.stderr();
    assert!(
        stderr.contains("silent") && stderr.contains("lost"),
        "{stderr}"
    );
    let summary = json(&dir.path().join("agent.json"));
    assert_eq!(summary["success"], false, "{summary}");
    assert_eq!(summary["ending"], "simulator_lost", "{summary}");
    assert!(
        summary["cycles"].as_u64().is_some_and(|t| t > 10),
        "{summary}"
    );
    let map = std::fs::read_to_string(dir.path().join("out.map")).expect("map left");
    assert_eq!(map.lines().count(), 27);
    assert!(dir.path().join("out.path").exists());
}

#[test]
fn challenge_one_with_a_known_corridor_lab_finishes_on_the_shortest_path() {
    let dir = tempfile::tempdir().expect("tmp");
    let lab = shared("labs/pathfinder/pathFinderCorridor.xml");
    let grid = shared("labs/pathfinder/pathGrid0.xml");
    let params = shared("labs/pathfinder/PathFinderDefaultConfig.xml");
    let server_json = dir.path().join("server.json");
    let mut server = ServeProcess::start(&[
        "--sync",
        "--autostart",
        "1",
        "--exit-on-finish",
        "--lab",
        &lab.display().to_string(),
        "--grid",
        &grid.display().to_string(),
        "--param",
        &params.display().to_string(),
        "--json",
        &server_json.display().to_string(),
    ]);
    let port = server.addr.port().to_string();
    // Grid position 1 is (5, 7): row 3, column 2; the token (25, 7) is 10 cells East.
    let mut agent = AgentProcess::start(
        dir.path(),
        &[
            "-c",
            "1",
            "-m",
            &lab.display().to_string(),
            "-s",
            "3,2",
            "-p",
            "1",
            "-r",
            "known",
            "--port",
            &port,
            "-f",
            "c1",
            "--json",
            "agent.json",
        ],
    );
    let status = agent.wait(Duration::from_secs(120));
    assert!(status.success(), "{status}: {}", agent.stderr());
    let lines = check_files(&dir.path().join("c1.map"), &dir.path().join("c1.path"));
    assert_eq!(lines, 21, "start → token → start, 10 cells each way");
    let summary = json(&dir.path().join("agent.json"));
    assert_eq!(summary["success"], true, "{summary}");
    assert_eq!(summary["challenge"], "KnownMap", "{summary}");
    assert!(server.wait_exit(Duration::from_secs(10)).is_some());
    let outcome = json(&server_json);
    let robot = robot(&outcome);
    assert_eq!(robot["name"], "known", "{outcome}");
    assert_eq!(robot["state"], "Finished", "{outcome}");
    assert_eq!(robot["collisions"], 0, "{outcome}");
}

#[test]
fn bad_flags_exit_with_code_two_and_say_why() {
    let dir = tempfile::tempdir().expect("tmp");
    let lab = shared("labs/pathfinder/pathFinderCorridor.xml")
        .display()
        .to_string();
    let cases: [(&[&str], &str); 7] = [
        (&["-c", "7"], "challenge"),
        (&["-c", "1", "-m", &lab, "-s", "x,y"], "x,y"),
        (&["-c", "1"], "-m"),
        (&["-c", "1", "-m", &lab], "-s"),
        (&["-c", "1", "-m", &lab, "-s", "9,2"], "outside"),
        (
            &["-c", "1", "-m", "/nonexistent/lab.xml", "-s", "1,1"],
            "/nonexistent/lab.xml",
        ),
        (&["-c", "3", "-m", &lab, "-s", "3,2"], "-c 1"),
    ];
    for (args, needle) in cases {
        // Port 9 (discard): a case that wrongly went on to register would fail differently.
        let mut full = args.to_vec();
        full.extend_from_slice(&["--port", "9"]);
        let mut agent = AgentProcess::start(dir.path(), &full);
        let status = agent.wait(Duration::from_secs(10));
        let stderr = agent.stderr();
        assert_eq!(status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
    }
}

/// A scripted simulator: answers the registration from a fresh socket, then sends `script`.
struct FakeSimulator {
    receptionist: UdpSocket,
}

impl FakeSimulator {
    fn new() -> FakeSimulator {
        let receptionist = UdpSocket::bind("127.0.0.1:0").expect("bind");
        receptionist
            .set_read_timeout(Some(Duration::from_secs(5)))
            .expect("timeout");
        FakeSimulator { receptionist }
    }

    fn port(&self) -> String {
        self.receptionist
            .local_addr()
            .expect("addr")
            .port()
            .to_string()
    }

    /// Waits for the registration; returns its text, the agent's address and the robot socket.
    fn accept(&self, reply: &str) -> (String, SocketAddr, UdpSocket) {
        let mut buf = vec![0u8; 4096];
        let (n, agent) = self
            .receptionist
            .recv_from(&mut buf)
            .expect("a registration");
        let robot = UdpSocket::bind("127.0.0.1:0").expect("bind robot");
        robot
            .set_read_timeout(Some(Duration::from_secs(2)))
            .expect("timeout");
        robot
            .send_to(&ciberpath_proto::frame(reply), agent)
            .expect("reply");
        (
            String::from_utf8_lossy(&buf[..n]).into_owned(),
            agent,
            robot,
        )
    }
}

fn measures(time: u32, start: bool, stop: bool, end: bool) -> String {
    let on = |b: bool| if b { "On" } else { "Off" };
    format!(
        "<Measures Time=\"{time}\">\n\t<Sensors Compass=\"0\">\n\t\t<IRSensor Id=\"0\" Value=\"0.5\"/>\n\t\t<IRSensor Id=\"1\" Value=\"1.1\"/>\n\t\t<IRSensor Id=\"2\" Value=\"1.1\"/>\n\t\t<IRSensor Id=\"3\" Value=\"0.5\"/>\n\t</Sensors>\n\t<Leds EndLed=\"{}\" ReturningLed=\"Off\" VisitingLed=\"Off\"/>\n\t<Buttons Start=\"{}\" Stop=\"{}\"/>\n</Measures>\n",
        on(end),
        on(start),
        on(stop)
    )
}

#[test]
fn against_a_scripted_simulator_garbage_is_skipped_actions_go_to_the_reply_port_endled_ends() {
    let dir = tempfile::tempdir().expect("tmp");
    let sim = FakeSimulator::new();
    let mut agent = AgentProcess::start(
        dir.path(),
        &[
            "--port",
            &sim.port(),
            "-p",
            "2",
            "-r",
            "fake",
            "--json",
            "a.json",
        ],
    );
    let reply = ciberpath_proto::reply_ok(&ciberpath_proto::Params::default(), 1);
    let (registration, agent_addr, robot) = sim.accept(&reply);
    assert!(
        registration.starts_with(r#"<Robot Name="fake" Id="2">"#),
        "{registration}"
    );
    for (id, angle) in [(0, "0"), (1, "60"), (2, "-60"), (3, "180")] {
        assert!(
            registration.contains(&format!(r#"<IRSensor Id="{id}" Angle="{angle}"/>"#)),
            "{registration}"
        );
    }
    let mut buf = vec![0u8; 4096];
    let send = |text: &str| {
        robot
            .send_to(&ciberpath_proto::frame(text), agent_addr)
            .expect("send");
    };
    send(&measures(0, false, true, false));
    let (n, _) = robot.recv_from(&mut buf).expect("an answer before Start");
    let answer = ciberpath_proto::Actions::parse(&buf[..n]).expect("an Actions datagram");
    assert_eq!(
        (answer.left_motor, answer.right_motor),
        (Some(0.0), Some(0.0)),
        "zero motors before Start: {answer:?}"
    );
    send("<Bogus/>");
    send("not xml at all");
    send(&measures(1, true, false, false));
    let (n, _) = robot.recv_from(&mut buf).expect("an answer to cycle 1");
    ciberpath_proto::Actions::parse(&buf[..n]).expect("an Actions datagram");
    send(&measures(2, true, false, true));
    let status = agent.wait(Duration::from_secs(10));
    assert!(status.success(), "{status}: {}", agent.stderr());
    let summary = json(&dir.path().join("a.json"));
    assert_eq!(summary["malformed_datagrams"], 2, "{summary}");
    assert_eq!(summary["measures_received"], 3, "{summary}");
    assert_eq!(summary["cycles"], 2, "{summary}");
    assert_eq!(summary["robot_id"], 2, "{summary}");
    assert!(dir.path().join("map.out").exists() && dir.path().join("map.path").exists());
}

#[test]
fn a_run_that_ends_without_endled_fails_with_code_one() {
    let dir = tempfile::tempdir().expect("tmp");
    let sim = FakeSimulator::new();
    let mut agent = AgentProcess::start(dir.path(), &["--port", &sim.port()]);
    let reply = ciberpath_proto::reply_ok(&ciberpath_proto::Params::default(), 1);
    let (_, agent_addr, robot) = sim.accept(&reply);
    for m in [
        measures(0, false, true, false),
        measures(1800, false, false, false),
    ] {
        robot
            .send_to(&ciberpath_proto::frame(&m), agent_addr)
            .expect("send");
    }
    let status = agent.wait(Duration::from_secs(10));
    assert_eq!(status.code(), Some(1), "{}", agent.stderr());
    let stderr = agent.stderr();
    assert!(stderr.contains("without EndLed"), "{stderr}");
}

#[test]
fn a_refused_registration_fails_with_code_one() {
    let dir = tempfile::tempdir().expect("tmp");
    let sim = FakeSimulator::new();
    let mut agent = AgentProcess::start(dir.path(), &["--port", &sim.port(), "-p", "9"]);
    sim.accept(ciberpath_proto::REPLY_REFUSED);
    let status = agent.wait(Duration::from_secs(10));
    assert_eq!(status.code(), Some(1), "{}", agent.stderr());
    assert!(
        agent.stderr().contains("refused robot 9"),
        "{}",
        agent.stderr()
    );
}
