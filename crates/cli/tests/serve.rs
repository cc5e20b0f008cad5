//! `ciberpath serve` over real loopback UDP: registration, Measures, motion, start modes, lock-step,
//! viewers, and every kind of bad input (protocol.md §1–2).
mod common;

use std::time::{Duration, Instant};

use common::{
    attr, default_maze_lab, five_position_grid, open_lab, param_file, time_of, Client, ServeProcess,
};

const ROBOT: &str = r#"<Robot Id="1" Name="tester"/>"#;

fn quiet_params(dir: &std::path::Path, extra: &str) -> String {
    param_file(dir, &format!(r#"GPSLinNoise="0" GPSDirNoise="0" {extra}"#))
        .display()
        .to_string()
}

/// A quiet server (CycleTime 10, GPS, autostart with one robot) on a lab without inner walls,
/// starting at (5, 7) facing 10 free units east: for tests that drive (the default maze's start
/// faces a wall).
fn open_room_server(dir: &std::path::Path) -> ServeProcess {
    let params = quiet_params(dir, r#"CycleTime="10""#);
    let lab = open_lab(dir).display().to_string();
    let grid = five_position_grid(dir).display().to_string();
    ServeProcess::start(&[
        "--param",
        &params,
        "--lab",
        &lab,
        "--grid",
        &grid,
        "--gps",
        "--autostart",
        "1",
    ])
}

/// Reads Measures until one with Start="On" and Time ≥ `time` arrives.
fn measures_at(client: &Client, time: u32) -> String {
    loop {
        let text = client.next_text();
        assert!(text.starts_with("<Measures"), "{text}");
        if time_of(&text) >= time {
            return text;
        }
    }
}

#[test]
fn registration_gets_a_reply_from_a_new_port_then_measures_and_the_robot_moves() {
    let dir = tempfile::tempdir().expect("tmp");
    let server = open_room_server(dir.path());
    let mut client = Client::new();
    let reply = client.register(server.addr, ROBOT);
    assert!(
        reply.starts_with("<Reply Status=\"Ok\">\n\t<Parameters SimTime=\"1800\" CycleTime=\"10\""),
        "{reply}"
    );
    assert!(
        reply.contains(r#"NBeacons="1""#) && reply.ends_with("/>\n</Reply>\n"),
        "{reply}"
    );

    let first = client.next_text();
    assert_eq!(time_of(&first), 0);
    assert!(
        first.contains(r#"<Buttons Start="Off" Stop="On"/>"#),
        "{first}"
    );
    let at_1 = measures_at(&client, 1);
    let x0: f64 = attr(&at_1, "X").parse().expect("GPS X");
    client.act(r#"<Actions LeftMotor="0.15" RightMotor="0.15"/>"#);
    let later = measures_at(&client, 25);
    let x1: f64 = attr(&later, "X").parse().expect("GPS X");
    assert!(x1 - x0 > 1.0, "the robot drove forward: {x0} -> {x1}");
}

#[test]
fn autostart_looks_exactly_like_a_viewer_start() {
    let dir = tempfile::tempdir().expect("tmp");
    let params = quiet_params(dir.path(), r#"CycleTime="10""#);
    let server = ServeProcess::start(&["--param", &params, "--autostart", "1"]);
    let mut client = Client::new();
    client.register(server.addr, ROBOT);
    let a = client.next_text();
    let b = client.next_text();
    let c = client.next_text();
    assert_eq!((time_of(&a), time_of(&b), time_of(&c)), (0, 0, 1));
    assert!(a.contains(r#"Start="Off" Stop="On""#), "{a}");
    assert!(b.contains(r#"Start="On" Stop="Off""#), "{b}");
    assert!(c.contains(r#"Start="On" Stop="Off""#), "{c}");
}

#[test]
fn a_viewer_gets_lab_grid_and_robot_views_and_starts_the_run() {
    let dir = tempfile::tempdir().expect("tmp");
    let params = quiet_params(dir.path(), r#"CycleTime="10""#);
    let server = ServeProcess::start(&["--param", &params]);
    let mut robot = Client::new();
    robot.register(server.addr, ROBOT);
    let mut viewer = Client::new();
    let reply = viewer.register(server.addr, "<View/>\n\0");
    assert!(reply.starts_with("<Reply Status=\"Ok\">"), "{reply}");
    viewer.act("<LabReq/>\0");
    viewer.act("<GridReq/>\0");
    let mut saw_lab = false;
    let mut saw_grid = false;
    let mut saw_robot = false;
    let end = Instant::now() + Duration::from_secs(3);
    while Instant::now() < end && !(saw_lab && saw_grid && saw_robot) {
        let text = viewer.next_text();
        saw_lab |= text.starts_with("<Lab Name=\"ciberpath default maze\"")
            && text.contains("<Wall Height=\"4\">");
        saw_grid |= text.starts_with("<Grid>\n\t<Position X=\"25\" Y=\"5\" Dir=\"0\"/>");
        saw_robot |= text.starts_with("<Robot Name=\"tester\" Id=\"1\" Time=\"0\"")
            && text.contains("State=\"Stopped\"");
    }
    assert!(
        saw_lab && saw_grid && saw_robot,
        "lab {saw_lab} grid {saw_grid} robot {saw_robot}"
    );
    // Nothing moves before Start.
    let before = robot.next_text();
    assert_eq!(time_of(&before), 0);
    viewer.act("<Start/>\0");
    let running = measures_at(&robot, 3);
    assert!(running.contains(r#"Start="On""#), "{running}");
}

fn drive_deterministically(server_args: &[&str]) -> (Vec<String>, String) {
    let dir = tempfile::tempdir().expect("tmp");
    let params = param_file(dir.path(), r#"SimTime="150" CycleTime="50""#)
        .display()
        .to_string();
    let json = dir.path().join("out.json");
    let json_arg = json.display().to_string();
    let mut args = vec![
        "--param",
        &params,
        "--sync",
        "--autostart",
        "1",
        "--exit-on-finish",
        "--json",
        &json_arg,
        "--seed",
        "77",
    ];
    args.extend_from_slice(server_args);
    let mut server = ServeProcess::start(&args);
    let mut client = Client::new();
    client.register(server.addr, ROBOT);
    let mut seen = Vec::new();
    while let Some((bytes, _)) = client.recv_within(Duration::from_secs(3)) {
        let text = String::from_utf8_lossy(&bytes).into_owned();
        // A reactive wall-follower: a pure function of the Measures.
        let front: f64 = text
            .split("<IRSensor Id=\"0\" Value=\"")
            .nth(1)
            .and_then(|s| s.split('"').next())
            .and_then(|s| s.parse().ok())
            .unwrap_or(0.0);
        let (l, r) = if front > 1.2 {
            (0.1, -0.1)
        } else {
            (0.12, 0.1)
        };
        client.act(&format!(r#"<Actions LeftMotor="{l}" RightMotor="{r}"/>"#));
        let done = time_of(&text) >= 150;
        seen.push(text);
        if done {
            break;
        }
    }
    server
        .wait_exit(Duration::from_secs(10))
        .expect("exits at the end");
    let outcome = std::fs::read_to_string(&json).expect("json written");
    (seen, outcome)
}

#[test]
fn lockstep_runs_are_reproducible_and_skip_no_cycle() {
    let (first, first_json) = drive_deterministically(&[]);
    let (second, second_json) = drive_deterministically(&[]);
    let times: Vec<u32> = first
        .iter()
        .map(|m| time_of(m))
        .filter(|t| *t > 0)
        .collect();
    assert_eq!(
        times,
        (1..=150).collect::<Vec<u32>>(),
        "one Measures per cycle"
    );
    assert_eq!(first, second, "same seed, same agent: same Measures");
    assert_eq!(first_json, second_json);
    let outcome: serde_json::Value = serde_json::from_str(&first_json).expect("json");
    let robot = &outcome["robots"][0];
    assert_eq!(robot["id"], 1);
    assert_eq!(robot["name"], "tester");
    assert!(
        robot["distance"].as_f64().expect("distance") > 1.0,
        "{robot}"
    );
    for key in [
        "state",
        "score",
        "collisions",
        "cycles",
        "final_pose",
        "visiting_led_cycle",
        "returning_led_cycle",
        "end_led_cycle",
    ] {
        assert!(robot.get(key).is_some(), "missing {key} in {robot}");
    }
}

#[test]
fn lockstep_does_not_wait_for_ever_for_a_silent_agent() {
    let dir = tempfile::tempdir().expect("tmp");
    let params = param_file(dir.path(), r#"SimTime="20" CycleTime="20""#)
        .display()
        .to_string();
    let mut server = ServeProcess::start(&[
        "--param",
        &params,
        "--sync",
        "--autostart",
        "1",
        "--exit-on-finish",
    ]);
    let mut client = Client::new();
    client.register(server.addr, ROBOT);
    let last = measures_at(&client, 20);
    assert_eq!(time_of(&last), 20);
    let status = server.wait_exit(Duration::from_secs(10)).expect("exits");
    assert!(status.success());
}

#[test]
fn lockstep_does_not_pace_the_start_for_an_agent_that_answers() {
    // CycleTime 1 s: paced like real time, the registration, the Stop and Start steps and the
    // first running step would take about 3 s. An agent that answers every Measures, also
    // before the start, gets to Time 3 at once.
    let dir = tempfile::tempdir().expect("tmp");
    let params = quiet_params(dir.path(), r#"CycleTime="1000""#);
    let server = ServeProcess::start(&["--param", &params, "--sync", "--autostart", "1"]);
    let mut client = Client::new();
    let began = Instant::now();
    client.register(server.addr, ROBOT);
    loop {
        let text = client.next_text();
        assert!(text.starts_with("<Measures"), "{text}");
        client.act(r#"<Actions LeftMotor="0" RightMotor="0"/>"#);
        if time_of(&text) >= 3 {
            break;
        }
    }
    let elapsed = began.elapsed();
    assert!(
        elapsed < Duration::from_millis(900),
        "Time 3 after {elapsed:?}: a step waited for its CycleTime"
    );
}

#[test]
fn real_time_mode_paces_steps_at_cycle_time_even_with_an_eager_agent() {
    let dir = tempfile::tempdir().expect("tmp");
    let params = quiet_params(dir.path(), r#"CycleTime="20""#);
    let server = ServeProcess::start(&["--param", &params, "--autostart", "1"]);
    let mut client = Client::new();
    client.register(server.addr, ROBOT);
    measures_at(&client, 1);
    let start = Instant::now();
    for _ in 0..10 {
        client.act(r#"<Actions LeftMotor="0.1" RightMotor="0.1"/>"#);
        client.next_text();
    }
    let elapsed = start.elapsed();
    assert!(
        elapsed >= Duration::from_millis(180),
        "10 cycles of 20 ms took {elapsed:?}"
    );
}

#[test]
fn malformed_unknown_and_oversized_registrations_get_no_reply_and_change_nothing() {
    let dir = tempfile::tempdir().expect("tmp");
    let params = quiet_params(dir.path(), r#"CycleTime="10""#);
    let server = ServeProcess::start(&["--param", &params]);
    let probe = Client::new();
    let oversized = format!(r#"<Robot Id="1" Name="{}"/>"#, "x".repeat(1100));
    for bad in [
        "<Robot Id=\"1\" Name=\"x\"".to_string(),
        "<Foo/>".to_string(),
        "<Robot Id=\"1\" Name=\"x\"><Bogus/></Robot>".to_string(),
        "<Actions LeftMotor=\"0.1\"/>".to_string(),
        "\u{0}\u{1}garbage".to_string(),
        oversized,
    ] {
        probe.send_to(bad.as_bytes(), server.addr);
        assert!(
            probe.recv_within(Duration::from_millis(200)).is_none(),
            "no reply to {:?}",
            &bad[..bad.len().min(40)]
        );
    }
    // Slot 1 is still free.
    let mut client = Client::new();
    let reply = client.register(server.addr, ROBOT);
    assert!(reply.starts_with("<Reply Status=\"Ok\">"), "{reply}");
}

#[test]
fn bad_ids_and_taken_slots_are_refused_with_the_original_bytes() {
    let dir = tempfile::tempdir().expect("tmp");
    let grid = five_position_grid(dir.path()).display().to_string();
    let lab = default_maze_lab(dir.path()).display().to_string();
    let server = ServeProcess::start(&["--lab", &lab, "--grid", &grid]);
    let mut first = Client::new();
    assert!(first
        .register(server.addr, ROBOT)
        .starts_with("<Reply Status=\"Ok\">"));
    for bad in [
        ROBOT.to_string(),                           // taken
        r#"<Robot Id="6" Name="x"/>"#.to_string(),   // the grid has 5 positions
        r#"<Robot Id="abc" Name="x"/>"#.to_string(), // atoi would say 0 = auto
        r#"<Robot Id="-5" Name="x"/>"#.to_string(),
        r#"<Robot Id="1.5" Name="x"/>"#.to_string(),
    ] {
        let mut client = Client::new();
        client.send_to(bad.as_bytes(), server.addr);
        let (bytes, from) = client
            .recv_within(Duration::from_secs(3))
            .unwrap_or_else(|| panic!("a refusal for {bad}"));
        assert_eq!(
            bytes, b"<Reply Status=\"Refused\"></Reply>\n\0",
            "for {bad}"
        );
        assert_ne!(from.port(), server.addr.port());
        client.robot_addr = Some(from);
    }
    // Auto id takes the next free slot.
    let mut auto = Client::new();
    auto.register(server.addr, r#"<Robot Id="0" Name="auto"/>"#);
    let measures = auto.next_text();
    assert!(measures.starts_with("<Measures Time=\"0\">"), "{measures}");
}

#[test]
fn actions_from_an_address_that_did_not_register_are_dropped() {
    let dir = tempfile::tempdir().expect("tmp");
    let params = quiet_params(dir.path(), r#"CycleTime="10""#);
    let server = ServeProcess::start(&["--param", &params, "--gps", "--autostart", "1"]);
    let mut owner = Client::new();
    owner.register(server.addr, ROBOT);
    let start = measures_at(&owner, 1);
    let intruder = Client::new();
    let robot_port = owner.robot_addr.expect("port");
    for _ in 0..5 {
        intruder.send_to(
            br#"<Actions LeftMotor="0.15" RightMotor="0.15"/>"#,
            robot_port,
        );
    }
    let later = measures_at(&owner, 20);
    assert_eq!(
        attr(&start, "X"),
        attr(&later, "X"),
        "the robot did not move"
    );
}

#[test]
fn malformed_actions_are_dropped_and_the_next_good_one_applies() {
    let dir = tempfile::tempdir().expect("tmp");
    let server = open_room_server(dir.path());
    let mut client = Client::new();
    client.register(server.addr, ROBOT);
    let start = measures_at(&client, 1);
    client.act(r#"<Actions LeftMotor="0.15" RightMotor="0.15"><Bogus/></Actions>"#);
    client.act("<Actions");
    client.act(&format!(r#"<Actions LeftMotor="{}"/>"#, "9".repeat(1100)));
    let still = measures_at(&client, 10);
    assert_eq!(attr(&start, "X"), attr(&still, "X"), "nothing applied");
    client.act(r#"<Actions LeftMotor="0.15" RightMotor="0.15"/>"#);
    let moved = measures_at(&client, 30);
    let (x0, x1): (f64, f64) = (
        attr(&start, "X").parse().expect("x"),
        attr(&moved, "X").parse().expect("x"),
    );
    assert!(x1 > x0 + 0.5, "{x0} -> {x1}");
}

#[test]
fn a_burst_of_bad_datagrams_delays_a_registration_by_at_most_a_few_cycles() {
    let dir = tempfile::tempdir().expect("tmp");
    let params = quiet_params(dir.path(), r#"CycleTime="20""#);
    let grid = five_position_grid(dir.path()).display().to_string();
    let lab = default_maze_lab(dir.path()).display().to_string();
    let server = ServeProcess::start(&["--param", &params, "--lab", &lab, "--grid", &grid]);
    let mut witness = Client::new();
    witness.register(server.addr, ROBOT);
    witness.next_text();
    let attacker = Client::new();
    // 200 datagrams: as many as the kernel's default socket buffer (about 200 KiB, some 270
    // small datagrams) surely holds, so none is lost before the server can read it, even on a
    // loaded machine; what is measured is the server's handling of the queue.
    for i in 0..200 {
        attacker.send_to(format!("<Garbage n=\"{i}\"").as_bytes(), server.addr);
    }
    let late = Client::new();
    late.send_to(br#"<Robot Id="2" Name="late"/>"#, server.addr);
    let (reply, _) = late
        .recv_within(Duration::from_secs(3))
        .expect("the valid registration is answered");
    assert!(reply.starts_with(b"<Reply Status=\"Ok\">"));
    // Count the cycles the witness saw meanwhile (its queue holds one Measures per cycle).
    let mut cycles = 0;
    while witness.recv_within(Duration::from_millis(1)).is_some() {
        cycles += 1;
    }
    assert!(cycles <= 6, "{cycles} cycles passed before the reply");
}

#[test]
fn dropping_every_action_keeps_the_robot_still() {
    let dir = tempfile::tempdir().expect("tmp");
    let params = quiet_params(dir.path(), r#"CycleTime="10""#);
    let server = ServeProcess::start(&[
        "--param",
        &params,
        "--gps",
        "--autostart",
        "1",
        "--drop-actions",
        "1",
    ]);
    let mut client = Client::new();
    client.register(server.addr, ROBOT);
    let start = measures_at(&client, 1);
    for _ in 0..10 {
        client.act(r#"<Actions LeftMotor="0.15" RightMotor="0.15"/>"#);
        client.next_text();
    }
    let later = measures_at(&client, 20);
    assert_eq!(attr(&start, "X"), attr(&later, "X"));
}

#[test]
fn a_port_in_use_is_a_clear_error() {
    let first = ServeProcess::start(&[]);
    let port = first.addr.port().to_string();
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .args(["serve", "--port", &port])
        .output()
        .expect("runs");
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains(&format!("cannot bind UDP 127.0.0.1:{port}")),
        "{stderr}"
    );
}

#[test]
fn bad_flags_and_files_exit_with_code_2_and_say_what() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .args(["serve", "--no-such-flag"])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    let dir = tempfile::tempdir().expect("tmp");
    let lab = dir.path().join("broken-lab.xml");
    std::fs::write(
        &lab,
        "<Lab Width=\"28\">\n<Row Pos=\"x\" Pattern=\"\"/>\n</Lab>\n",
    )
    .expect("write");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_ciberpath"))
        .args(["serve", "--port", "0", "--lab"])
        .arg(&lab)
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("broken-lab.xml:2"),
        "names file and line: {stderr}"
    );
}

#[test]
fn exit_on_finish_writes_the_log_and_the_json_outcome() {
    let dir = tempfile::tempdir().expect("tmp");
    let params = quiet_params(dir.path(), r#"SimTime="25" CycleTime="10""#);
    let log = dir.path().join("run.log");
    let json = dir.path().join("run.json");
    let mut server = ServeProcess::start(&[
        "--param",
        &params,
        "--autostart",
        "1",
        "--exit-on-finish",
        "--log",
        &log.display().to_string(),
        "--json",
        &json.display().to_string(),
    ]);
    let mut client = Client::new();
    client.register(server.addr, ROBOT);
    measures_at(&client, 2);
    client.act(r#"<Actions LeftMotor="0.05" RightMotor="0.05" VisitingLed="On"/>"#);
    let status = server.wait_exit(Duration::from_secs(10)).expect("exits");
    assert!(status.success());
    let text = std::fs::read_to_string(&log).expect("log");
    assert!(text.starts_with("<Log Date=\""), "{}", &text[..40]);
    assert!(text.contains("\n<Parameters SimTime=\"25\" CycleTime=\"10\"\n"));
    assert!(text.ends_with("</Log>\n"));
    assert_eq!(
        text.matches("<LogInfo Time=").count(),
        26,
        "SimTime + 1 records"
    );
    let outcome: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).expect("json")).expect("valid json");
    assert_eq!(outcome["time"], 25);
    let robot = &outcome["robots"][0];
    assert!(robot["visiting_led_cycle"].as_u64().is_some(), "{robot}");
    assert_eq!(robot["final_pose"].as_array().map(|a| a.len()), Some(3));
}

#[test]
fn a_client_with_the_stock_python_clients_expectations_runs_unchanged() {
    let dir = tempfile::tempdir().expect("tmp");
    let params = quiet_params(dir.path(), r#"CycleTime="10""#);
    let server = ServeProcess::start(&["--param", &params, "--autostart", "1"]);
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/peers/pclient_like.py");
    let output = std::process::Command::new("python3")
        .arg(script)
        .arg("127.0.0.1")
        .arg(server.addr.port().to_string())
        .arg("30")
        .output()
        .expect("python3 runs (it is part of the machine image)");
    assert!(
        output.status.success(),
        "client failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let result: serde_json::Value =
        serde_json::from_slice(&output.stdout).expect("client prints JSON");
    assert_eq!(result["nBeacons"], "1");
    assert_eq!(result["simTime"], "1800");
    assert_eq!(result["reply_port_differs"], true);
    assert_eq!(result["endLed"], true, "EndLed echoed after finish()");
    let times: Vec<u64> = result["times"]
        .as_array()
        .expect("times")
        .iter()
        .filter_map(|t| t.as_u64())
        .collect();
    assert_eq!(times.len(), 30);
    assert!(times.windows(2).all(|w| w[1] > w[0]), "{times:?}");
}

#[test]
fn scoring_modes_2_and_3_write_the_reference_files_at_the_start() {
    for (mode, lab, file) in [("2", "C2", "mapping.out"), ("3", "C3", "planning.out")] {
        let dir = tempfile::tempdir().expect("tmp");
        let shared = |f: &str| {
            common::shared(&format!("labs/rmi-2122/{f}"))
                .display()
                .to_string()
        };
        let out_dir = dir.path().display().to_string();
        let server = ServeProcess::start(&[
            "--lab",
            &shared(&format!("{lab}-lab.xml")),
            "--grid",
            &shared(&format!("{lab}-grid.xml")),
            "--param",
            &shared(&format!("{lab}-config.xml")),
            "--scoring",
            mode,
            "--autostart",
            "1",
            "--output-dir",
            &out_dir,
        ]);
        let mut client = Client::new();
        client.register(server.addr, ROBOT);
        measures_at(&client, 1);
        let written = std::fs::read_to_string(dir.path().join(file)).expect("written at Start");
        let golden_name = format!("golden/sim-outputs/{lab}-{file}");
        let golden = std::fs::read_to_string(common::shared(&golden_name)).expect("golden");
        assert_eq!(written, golden, "{file} for {lab}");
    }
}

#[test]
fn several_robots_take_their_grid_positions_and_all_get_measures() {
    let dir = tempfile::tempdir().expect("tmp");
    let params = quiet_params(dir.path(), r#"CycleTime="10""#);
    let grid = five_position_grid(dir.path()).display().to_string();
    let lab = default_maze_lab(dir.path()).display().to_string();
    let server = ServeProcess::start(&[
        "--param",
        &params,
        "--lab",
        &lab,
        "--grid",
        &grid,
        "--gps",
        "--autostart",
        "3",
    ]);
    let mut clients: Vec<Client> = (0..3).map(|_| Client::new()).collect();
    for (i, client) in clients.iter_mut().enumerate() {
        let id = [1, 3, 0][i];
        client.register(server.addr, &format!(r#"<Robot Id="{id}" Name="r{i}"/>"#));
    }
    // Grid positions 1 (5, 7), 2 (1, 1), 3 (27, 13); Id 0 takes the first free slot, 2.
    let expected = [(5.0, 7.0), (27.0, 13.0), (1.0, 1.0)];
    for (client, (x, y)) in clients.iter().zip(expected) {
        let m = measures_at(client, 1);
        let gx: f64 = attr(&m, "X").parse().expect("x");
        let gy: f64 = attr(&m, "Y").parse().expect("y");
        // The GPS carries the fixed start-up offsets (physics.md §9).
        assert!(
            (gx - 840.1877 - x).abs() < 0.2 && (gy - 394.3829 - y).abs() < 0.2,
            "{m}"
        );
    }
}

#[test]
fn a_viewer_removes_a_robot_which_then_gets_no_more_measures() {
    let dir = tempfile::tempdir().expect("tmp");
    let params = quiet_params(dir.path(), r#"CycleTime="10""#);
    let server = ServeProcess::start(&["--param", &params]);
    let mut robot = Client::new();
    robot.register(server.addr, ROBOT);
    let mut viewer = Client::new();
    viewer.register(server.addr, "<View/>\0");
    robot.next_text();
    viewer.act(r#"<Robot Id="1" Removed="Yes"/>"#);
    // Within a few cycles the viewer sees the robot Removed ...
    let mut removed = false;
    for _ in 0..50 {
        let text = viewer.next_text();
        if text.contains(r#"State="Removed""#) {
            removed = true;
            break;
        }
    }
    assert!(removed, "the viewer reports the robot removed");
    // ... and the robot's Measures stop (drain what was already queued).
    while robot.recv_within(Duration::from_millis(30)).is_some() {}
    assert!(
        robot.recv_within(Duration::from_millis(200)).is_none(),
        "a removed robot gets no Measures"
    );
}
