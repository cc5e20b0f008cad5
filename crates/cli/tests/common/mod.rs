//! Test harness: runs the real `ciberpath` binary and talks to it over loopback UDP like a
//! CiberRato client (pClient's framing: no NUL on what we send, one NUL on what we receive).
#![allow(dead_code)]

pub mod chromium;

use std::io::{BufRead, BufReader};
use std::net::{SocketAddr, UdpSocket};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// An official file or folder of `<shared>/` (found at run time, see `ciberpath_testdata`); a
/// missing one fails the test with the one message of `ciberpath_testdata::Missing`.
pub fn shared(relative: &str) -> PathBuf {
    ciberpath_testdata::path(relative)
}

/// The official rmi-2122 scenario `stem` (`C3`, …): its lab, grid and config.
pub fn official_scenario(stem: &str) -> ciberpath::scenario::Scenario {
    let file = |kind: &str| Some(shared(&format!("labs/rmi-2122/{stem}-{kind}.xml")));
    ciberpath::scenario::ScenarioFiles {
        lab: file("lab"),
        grid: file("grid"),
        param: file("config"),
        ..ciberpath::scenario::ScenarioFiles::default()
    }
    .load()
    .unwrap_or_else(|e| panic!("the official {stem} files load: {e}"))
}

/// Our agent at the planning challenge `challenge` on `scenario` from position 1 with noise
/// `seed`, checked: EndLed in the start cell after all `targets` targets, 0 collisions, the path
/// scoring 1, the challenge solved ([`ciberpath::run::planning_success`]) within `max_cycles`.
pub fn toured(
    challenge: ciberpath::challenge::Challenge,
    scenario: &ciberpath::scenario::Scenario,
    seed: u32,
    targets: usize,
    max_cycles: u32,
) -> (
    ciberpath::run::RunReport,
    ciberpath::judge::challenge::ChallengeScores,
) {
    use ciberpath::run::{challenge_config, planning_scores, planning_success, run_scored};
    let config = challenge_config(challenge, scenario).expect("a challenge our agent plays");
    let report = run_scored(scenario, seed, 1, config, challenge.scoring(), |_| {}).expect("runs");
    let scores = planning_scores(challenge, scenario, 1, &report);
    let label = format!("{} seed {seed}", challenge.official_stem());
    println!("{label}: {} cycles, {scores:?}", report.cycles);
    assert_eq!(
        report.end_reason,
        ciberpath::judge::EndReason::Finished,
        "{label}"
    );
    assert_eq!(report.collisions, 0, "{label}");
    assert_eq!(report.targets_visited, targets, "{label}");
    assert_eq!(
        scores.path_score,
        Some(1.0),
        "{label}:\n{}",
        report.path_text
    );
    assert!(planning_success(challenge, &report, &scores), "{label}");
    assert!(
        report.cycles <= max_cycles,
        "{label}: {} cycles",
        report.cycles
    );
    (report, scores)
}

/// A running `ciberpath serve`.
pub struct ServeProcess {
    pub child: Child,
    pub addr: SocketAddr,
}

impl ServeProcess {
    /// Starts `ciberpath serve --port 0 ARGS...` and waits for its "listening on" line.
    pub fn start(args: &[&str]) -> ServeProcess {
        let mut child = Command::new(env!("CARGO_BIN_EXE_ciberpath"))
            .arg("serve")
            .args(["--port", "0"])
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("ciberpath binary runs");
        let stdout = child.stdout.take().expect("stdout piped");
        let mut line = String::new();
        BufReader::new(stdout)
            .read_line(&mut line)
            .expect("reads the first line");
        let addr = line
            .split_whitespace()
            .find_map(|w| w.parse::<SocketAddr>().ok())
            .unwrap_or_else(|| panic!("no address in {line:?}"));
        ServeProcess { child, addr }
    }

    /// Waits for the process to exit by itself, at most `limit`.
    pub fn wait_exit(&mut self, limit: Duration) -> Option<std::process::ExitStatus> {
        let end = Instant::now() + limit;
        while Instant::now() < end {
            if let Ok(Some(status)) = self.child.try_wait() {
                return Some(status);
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        None
    }
}

impl Drop for ServeProcess {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// `serve --sync --autostart 1 --exit-on-finish` on `lab`, `grid` and `param` at scoring
/// `scoring`, its outcome written to `json`.
pub fn serve_lockstep(
    lab: &Path,
    grid: &Path,
    param: &Path,
    scoring: u32,
    json: &Path,
) -> ServeProcess {
    let scoring = scoring.to_string();
    let args = [
        "--lab",
        &lab.display().to_string(),
        "--grid",
        &grid.display().to_string(),
        "--param",
        &param.display().to_string(),
        "--scoring",
        &scoring,
        "--sync",
        "--autostart",
        "1",
        "--exit-on-finish",
        "--json",
        &json.display().to_string(),
    ]
    .map(str::to_string);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    ServeProcess::start(&args)
}

/// Waits at most `limit` for a spawned `child` (its stdout piped) to exit, killing it and
/// failing the test past that; its exit status and stdout.
pub fn finish_child(
    child: &mut std::process::Child,
    limit: Duration,
) -> (std::process::ExitStatus, String) {
    let end = Instant::now() + limit;
    let status = loop {
        if let Some(status) = child.try_wait().expect("waits") {
            break status;
        }
        if Instant::now() > end {
            let _ = child.kill();
            panic!("the child did not end within {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let mut stdout = String::new();
    if let Some(mut pipe) = child.stdout.take() {
        std::io::Read::read_to_string(&mut pipe, &mut stdout).expect("stdout");
    }
    (status, stdout)
}

/// A client socket.
pub struct Client {
    pub socket: UdpSocket,
    /// Where actions go: the source port of the Reply.
    pub robot_addr: Option<SocketAddr>,
}

impl Client {
    pub fn new() -> Client {
        let socket = UdpSocket::bind("127.0.0.1:0").expect("bind client");
        socket
            .set_read_timeout(Some(Duration::from_secs(3)))
            .expect("timeout");
        Client {
            socket,
            robot_addr: None,
        }
    }

    /// Sends raw bytes.
    pub fn send_to(&self, bytes: &[u8], to: SocketAddr) {
        self.socket.send_to(bytes, to).expect("send");
    }

    /// Receives one datagram (bytes, sender), or None on timeout. A receive interrupted by a
    /// signal (EINTR: a socket with a timeout is not restarted) is tried again.
    pub fn recv_within(&self, limit: Duration) -> Option<(Vec<u8>, SocketAddr)> {
        let end = Instant::now() + limit;
        let mut buf = vec![0u8; 65536];
        loop {
            let left = end.saturating_duration_since(Instant::now());
            if left.is_zero() {
                return None;
            }
            self.socket.set_read_timeout(Some(left)).expect("timeout");
            match self.socket.recv_from(&mut buf) {
                Ok((n, from)) => return Some((buf[..n].to_vec(), from)),
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                Err(_) => return None,
            }
        }
    }

    /// Registers with `xml`; returns the Reply text (without its NUL) and remembers its port.
    pub fn register(&mut self, server: SocketAddr, xml: &str) -> String {
        self.send_to(xml.as_bytes(), server);
        let (bytes, from) = self
            .recv_within(Duration::from_secs(3))
            .expect("a reply within 3 s");
        assert_eq!(bytes.last(), Some(&0), "datagrams end with one NUL");
        assert_ne!(
            from.port(),
            server.port(),
            "the reply comes from a new port"
        );
        self.robot_addr = Some(from);
        String::from_utf8(bytes[..bytes.len() - 1].to_vec()).expect("ascii reply")
    }

    /// The next datagram from the robot's port as text (NUL stripped).
    pub fn next_text(&self) -> String {
        let (bytes, _) = self
            .recv_within(Duration::from_secs(3))
            .expect("a datagram within 3 s");
        assert_eq!(bytes.last(), Some(&0), "datagrams end with one NUL");
        String::from_utf8(bytes[..bytes.len() - 1].to_vec()).expect("ascii")
    }

    /// Sends an action text to the robot's port.
    pub fn act(&self, xml: &str) {
        let to = self.robot_addr.expect("registered");
        self.send_to(xml.as_bytes(), to);
    }
}

/// `Time="N"` of a Measures text.
pub fn time_of(measures: &str) -> u32 {
    attr(measures, "Time").parse().expect("Time is a number")
}

/// The value of the first `name="..."` in `text`.
pub fn attr(text: &str, name: &str) -> String {
    let key = format!(" {name}=\"");
    let start = text
        .find(&key)
        .unwrap_or_else(|| panic!("no {name} in {text}"))
        + key.len();
    let end = text[start..].find('"').expect("closing quote") + start;
    text[start..end].to_string()
}

/// Writes `text` as `dir/name`.
fn test_file(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap_or_else(|e| panic!("write {}: {e}", path.display()));
    path
}

/// A grid file with five start positions, for tests with several robots (the built-in default
/// grid has one).
pub fn five_position_grid(dir: &Path) -> PathBuf {
    test_file(
        dir,
        "five-grid.xml",
        "<Grid>\n\t<Position X=\"5\" Y=\"7\" Dir=\"0\"/>\n\t<Position X=\"1\" Y=\"1\" Dir=\"0\"/>\n\t<Position X=\"27\" Y=\"13\" Dir=\"180\"/>\n\t<Position X=\"1\" Y=\"13\" Dir=\"0\"/>\n\t<Position X=\"27\" Y=\"1\" Dir=\"180\"/>\n</Grid>\n",
    )
}

/// The built-in default maze's lab as a file, for tests that pair it with a grid of their own (a
/// grid alone is refused: its lab must be named).
pub fn default_maze_lab(dir: &Path) -> PathBuf {
    test_file(
        dir,
        "default-maze.xml",
        ciberpath::scenario::DEFAULT_LAB_XML,
    )
}

/// A 14 × 7 lab without inner walls and with the token at (21, 7), for tests that drive the
/// robot around freely.
pub fn open_lab(dir: &Path) -> PathBuf {
    test_file(
        dir,
        "open-lab.xml",
        "<Lab Name=\"open\" Height=\"14\" Width=\"28\">\n\t<Beacon X=\"21\" Y=\"7\" Height=\"4\"/>\n\t<Target X=\"21\" Y=\"7\" Radius=\"1\"/>\n</Lab>\n",
    )
}

/// Writes a parameters file with the given attributes over nothing else.
pub fn param_file(dir: &Path, attributes: &str) -> PathBuf {
    test_file(dir, "params.xml", &format!("<Parameters {attributes} />\n"))
}

/// Runs `ciberpath ARGS...` in `dir`, stdin closed, and returns its output.
pub fn ciberpath_in(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .output()
        .expect("ciberpath runs")
}

/// The official PathFinder parameters (`labs/pathfinder/PathFinderDefaultConfig.xml`).
pub fn official_params() -> ciberpath_proto::Params {
    let path = shared("labs/pathfinder/PathFinderDefaultConfig.xml");
    let text = std::fs::read_to_string(&path).expect("official config");
    ciberpath_proto::Params::default()
        .parse_over(&text, "PathFinderDefaultConfig.xml")
        .expect("parses")
}

/// An official PathFinder lab and grid of `labs/pathfinder/`, with the official parameters.
pub fn official_pathfinder(lab: &str, grid: &str) -> ciberpath::scenario::Scenario {
    ciberpath::scenario::ScenarioFiles {
        lab: Some(shared(&format!("labs/pathfinder/{lab}"))),
        grid: Some(shared(&format!("labs/pathfinder/{grid}"))),
        param: Some(shared("labs/pathfinder/PathFinderDefaultConfig.xml")),
        compat: ciberpath_proto::Compat::V2022,
    }
    .load()
    .expect("official files load")
}

/// A generated 14 × 7 maze (`Maze::generate(seed, loops)`) with the official parameters, the
/// start heading `heading` degrees.
pub fn generated_pathfinder(
    seed: u64,
    loops: f64,
    heading: f64,
    name: &str,
) -> ciberpath::scenario::Scenario {
    let maze = ciberpath_maze::Maze::generate(seed, loops);
    ciberpath::scenario::Scenario {
        lab: ciberpath_proto::Lab::parse(&maze.to_lab_xml(name), name).expect("generated lab"),
        grid: ciberpath_proto::Grid::parse(&maze.to_grid_xml(heading), name)
            .expect("generated grid"),
        params: official_params(),
        lab_source: name.to_string(),
        distance_fields: Default::default(),
        compat: ciberpath_proto::Compat::V2022,
    }
}

/// How `serve` paces an rmi-2122 run over UDP ([`rmi2122_over_udp`]).
#[derive(Clone, Copy)]
pub enum Pacing {
    /// `--sync`: a step as soon as the agent has answered.
    Lockstep,
    /// Real time, one step every `cycle_ms` ms (the config's CycleTime 50 replaced), with
    /// `--drop-actions faults --late-actions faults`.
    RealTime { cycle_ms: u32, faults: f64 },
}

/// The official rmi-2122 challenge `stem` (`C2` … `C5`) over UDP: `serve` paced by `pacing` on
/// its lab, grid and config with `--scoring scoring --autostart 1 --exit-on-finish`, and `agent
/// --assignment rmi2122 -c number -f udp` run in `dir` against it; checked: the agent exits 0
/// and says `success`, the server ends with EndLed and no collision. Returns the agent's stdout
/// and the server's JSON outcome of the robot.
pub fn rmi2122_over_udp(
    dir: &Path,
    stem: &str,
    number: u32,
    scoring: u32,
    pacing: Pacing,
) -> (String, serde_json::Value) {
    let official = |kind: &str| shared(&format!("labs/rmi-2122/{stem}-{kind}.xml"));
    let server_json = dir.join("server.json");
    let (mut server, limit) = match pacing {
        Pacing::Lockstep => (
            serve_lockstep(
                &official("lab"),
                &official("grid"),
                &official("config"),
                scoring,
                &server_json,
            ),
            Duration::from_secs(120),
        ),
        Pacing::RealTime { cycle_ms, faults } => {
            let config = std::fs::read_to_string(official("config")).expect("config");
            let paced = config.replace("CycleTime=\"50\"", &format!("CycleTime=\"{cycle_ms}\""));
            assert_ne!(paced, config, "the config sets CycleTime 50");
            let param = dir.join(format!("{stem}-{cycle_ms}ms.xml"));
            std::fs::write(&param, paced).expect("param");
            let (scoring, faults) = (scoring.to_string(), faults.to_string());
            let args = [
                "--lab",
                &official("lab").display().to_string(),
                "--grid",
                &official("grid").display().to_string(),
                "--param",
                &param.display().to_string(),
                "--scoring",
                &scoring,
                "--autostart",
                "1",
                "--exit-on-finish",
                "--drop-actions",
                &faults,
                "--late-actions",
                &faults,
                "--json",
                &server_json.display().to_string(),
            ]
            .map(str::to_string);
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            (ServeProcess::start(&args), Duration::from_secs(240))
        }
    };
    let port = server.addr.port().to_string();
    let number = number.to_string();
    let mut agent = Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .args(["agent", "--assignment", "rmi2122", "-c", &number, "-p", "1"])
        .args(["-r", stem, "-h", "127.0.0.1", "--port", &port, "-f", "udp"])
        .current_dir(dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("agent runs");
    let (status, stdout) = finish_child(&mut agent, limit);
    assert!(status.success(), "{status}: {stdout}");
    assert!(stdout.contains("success: "), "{stdout}");
    assert!(server.wait_exit(Duration::from_secs(10)).is_some());
    let outcome: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&server_json).expect("server json"))
            .expect("json");
    let robot = outcome["robots"][0].clone();
    assert_eq!(robot["collisions"], 0, "{outcome}");
    assert!(robot["end_led_cycle"].is_u64(), "{outcome}");
    (stdout, robot)
}

/// The official C4 or C5 lab (`stem`, challenge `number`) over UDP against `serve` in real time
/// (CycleTime 20 ms) with 5 % of the actions lost and 5 % late ([`rmi2122_over_udp`]), checked
/// mapped and toured perfectly: the agent's success, EndLed in the start cell, the `.map`
/// scoring 3130 and the `.path` 1 against the golden `planning.out` ([`assert_c4_files`]; the C5
/// lab is the C4 maze with the same targets).
pub fn assert_toured_perfectly_over_a_lossy_real_time_link(stem: &str, number: u32) {
    let dir = tempfile::tempdir().expect("dir");
    let pacing = Pacing::RealTime {
        cycle_ms: 20,
        faults: 0.05,
    };
    let (stdout, robot) = rmi2122_over_udp(dir.path(), stem, number, 3, pacing);
    println!("{stem} over UDP: {stdout}{robot}");
    let success = format!("success: {stem} mapped and toured");
    assert!(stdout.contains(&success), "{stdout}");
    assert_finished_at_start(&robot);
    assert_c4_files(dir.path(), "udp");
}

/// Asserts that the server's `robot` outcome ([`rmi2122_over_udp`]) is Finished within a cell of
/// the rmi-2122 start (3, 11).
pub fn assert_finished_at_start(robot: &serde_json::Value) {
    assert_eq!(robot["state"], "Finished", "{robot}");
    let [x, y] = [&robot["final_pose"][0], &robot["final_pose"][1]].map(|v| v.as_f64());
    let (x, y) = (x.expect("x"), y.expect("y"));
    assert!((x - 3.0).abs() < 1.0 && (y - 11.0).abs() < 1.0, "{robot}");
}

/// `ciberpath run ARGS` (e.g. `--challenge c3 --json`) in `dir`, the official files found through
/// `CIBERPATH_SHARED` (the folder is a temporary one with no `shared/` beside it): it must exit
/// 0, and its stdout is the JSON report.
pub fn run_json(dir: &Path, args: &[&str]) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .arg("run")
        .args(args)
        .env("CIBERPATH_SHARED", ciberpath_testdata::shared_dir().0)
        .current_dir(dir)
        .output()
        .expect("run");
    assert!(out.status.success(), "{out:?}");
    serde_json::from_slice(&out.stdout).expect("a JSON report")
}

/// Asserts that `dir/BASENAME.map` scores 3130 (the maximum) and `dir/BASENAME.path` scores 1
/// against the official C4 `planning.out` (the golden one; the C5 lab is the C4 maze with its
/// targets in the same cells, so it is C5's too).
pub fn assert_c4_files(dir: &Path, basename: &str) {
    use ciberpath_proto::Compat;
    use ciberpath_sim::grading::{mapping_score_at, planning_score_at, MAP_LINES};
    let golden = ciberpath_testdata::text("golden/sim-outputs/C4-planning.out");
    let reference: String = golden
        .lines()
        .take(MAP_LINES)
        .map(|l| format!("{l}\n"))
        .collect();
    let read = |ext: &str| {
        let file = dir.join(format!("{basename}.{ext}"));
        std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()))
    };
    let (map, path) = (read("map"), read("path"));
    assert_eq!(
        mapping_score_at(Compat::V2026, &reference, &map).score,
        3130.0,
        "{map}"
    );
    assert_eq!(
        planning_score_at(Compat::V2026, &golden, &path).score,
        1.0,
        "{path}"
    );
}
