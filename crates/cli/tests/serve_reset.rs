//! A viewer's `<Reset/>` over UDP (`upstream-2026.md` §7.1): at the 2026 level the log ends with
//! `</Log>`, the viewer gets `<Restart/>` and nothing more, the robot nothing more, and a new
//! registration starts a new run at Time 0 with Stop on; at 2022 the command does nothing.
mod common;

use std::time::{Duration, Instant};

use common::{param_file, time_of, Client, ServeProcess};

const ROBOT: &str = "<Robot Id=\"1\" Name=\"tester\"/>\0";

/// A server with a robot and a viewer registered and the run under way (Time ≥ 3).
fn running(compat: &str, dir: &std::path::Path) -> (ServeProcess, Client, Client) {
    let params = param_file(dir, r#"CycleTime="10""#).display().to_string();
    let log = dir.join("run.log").display().to_string();
    let server = ServeProcess::start(&[
        "--compat",
        compat,
        "--param",
        &params,
        "--log",
        &log,
        "--autostart",
        "1",
    ]);
    let mut robot = Client::new();
    robot.register(server.addr, ROBOT);
    let mut viewer = Client::new();
    viewer.register(server.addr, "<View/>\0");
    let end = Instant::now() + Duration::from_secs(5);
    while time_of(&robot.next_text()) < 3 {
        assert!(Instant::now() < end, "the run starts");
    }
    (server, robot, viewer)
}

/// Every datagram until none arrives for `quiet`, at most for 2 s, as text.
fn drain(client: &Client, quiet: Duration) -> Vec<String> {
    let end = Instant::now() + Duration::from_secs(2);
    let mut texts = Vec::new();
    while Instant::now() < end {
        let Some((bytes, _)) = client.recv_within(quiet) else {
            break;
        };
        texts.push(String::from_utf8_lossy(&bytes).into_owned());
    }
    texts
}

#[test]
fn reset_at_2026_restarts_viewers_closes_the_log_and_frees_the_robots() {
    let dir = tempfile::tempdir().expect("tmp");
    let (server, robot, viewer) = running("2026", dir.path());
    // The Qt Viewer's Disconnect: `<Reset/>\n`, no NUL.
    viewer.act("<Reset/>\n");
    let to_viewer = drain(&viewer, Duration::from_millis(300));
    let restart = to_viewer
        .iter()
        .position(|t| t == "<Restart/>\0")
        .unwrap_or_else(|| panic!("no <Restart/> among {} datagrams", to_viewer.len()));
    assert_eq!(restart, to_viewer.len() - 1, "nothing after <Restart/>");
    // The robot's Measures stop.
    drain(&robot, Duration::from_millis(50));
    assert!(
        robot.recv_within(Duration::from_millis(200)).is_none(),
        "a deleted robot gets no Measures"
    );
    // The log is complete.
    let log = std::fs::read_to_string(dir.path().join("run.log")).expect("the log");
    assert!(
        log.starts_with("<Log Date="),
        "{}",
        &log[..log.len().min(80)]
    );
    assert!(
        log.ends_with("</LogInfo>\n</Log>\n"),
        "the log ends with </Log>"
    );
    // A new robot gets slot 1 and a new run, from Time 0 with Stop on.
    let mut again = Client::new();
    let reply = again.register(server.addr, ROBOT);
    assert!(reply.starts_with("<Reply Status=\"Ok\">"), "{reply}");
    let first = again.next_text();
    assert_eq!(time_of(&first), 0, "{first}");
    assert!(
        first.contains(r#"<Buttons Start="Off" Stop="On"/>"#),
        "{first}"
    );
    assert!(first.contains("<LineSensor Value="), "{first}");
    // --autostart 1 starts the new run too.
    let end = Instant::now() + Duration::from_secs(5);
    while time_of(&again.next_text()) < 2 {
        assert!(Instant::now() < end, "the new run starts");
    }
}

#[test]
fn reset_at_2022_changes_nothing() {
    let dir = tempfile::tempdir().expect("tmp");
    let (_server, robot, viewer) = running("2022", dir.path());
    viewer.act("<Reset/>\0");
    let to_viewer = drain(&viewer, Duration::from_millis(200));
    assert!(
        !to_viewer.iter().any(|t| t.contains("Restart")),
        "no <Restart/> at 2022"
    );
    let before = time_of(&robot.next_text());
    std::thread::sleep(Duration::from_millis(100));
    let texts = drain(&robot, Duration::from_millis(50));
    let last = texts.last().expect("the run goes on");
    assert!(time_of(last) > before, "the run goes on: {last}");
    assert!(!last.contains("LineSensor"), "no line sensor at 2022");
}
