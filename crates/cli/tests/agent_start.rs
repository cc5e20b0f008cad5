//! `ciberpath agent` started a moment before the simulator (`serve … &` then `agent`, as the
//! README's Quick start does): the registration is sent again until a Reply comes, so the agent
//! does not fail for a server that binds its port a little later.
use std::net::UdpSocket;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[test]
fn an_agent_started_before_the_server_registers_once_the_server_listens() {
    let port = {
        let probe = UdpSocket::bind("127.0.0.1:0").expect("a free port");
        probe.local_addr().expect("address").port()
    };
    let dir = tempfile::tempdir().expect("temporary folder");
    let bin = env!("CARGO_BIN_EXE_ciberpath");
    let mut agent = Command::new(bin)
        .args([
            "agent",
            "-h",
            "127.0.0.1",
            "--port",
            &port.to_string(),
            "-f",
        ])
        .arg(dir.path().join("run"))
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("agent starts");
    // Longer than one resend interval, well within the agent's 3 s wait for a Reply.
    std::thread::sleep(Duration::from_millis(700));
    let mut server = Command::new(bin)
        .args(["serve", "--port", &port.to_string()])
        .args(["--sync", "--autostart", "1", "--exit-on-finish"])
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("server starts");
    let began = Instant::now();
    let status = loop {
        if let Some(status) = agent.try_wait().expect("wait for the agent") {
            break Some(status);
        }
        if began.elapsed() > Duration::from_secs(120) {
            break None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let _ = agent.kill();
    let server_status = server.wait_timeout_or_kill(Duration::from_secs(10));
    let status = status.expect("the agent ends within 2 minutes in lock-step");
    assert!(
        status.success(),
        "the agent completes the mission: {status:?}"
    );
    assert_eq!(
        server_status.map(|s| s.success()),
        Some(true),
        "serve exits 0"
    );
    assert!(dir.path().join("run.map").is_file());
}

trait WaitTimeout {
    fn wait_timeout_or_kill(&mut self, limit: Duration) -> Option<std::process::ExitStatus>;
}

impl WaitTimeout for std::process::Child {
    fn wait_timeout_or_kill(&mut self, limit: Duration) -> Option<std::process::ExitStatus> {
        let end = Instant::now() + limit;
        while Instant::now() < end {
            if let Ok(Some(status)) = self.try_wait() {
                return Some(status);
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let _ = self.kill();
        let _ = self.wait();
        None
    }
}
