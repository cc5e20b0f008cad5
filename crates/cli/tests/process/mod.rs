//! Test harness: the real `ciberpath` binary as a person runs it, in a folder of its own, with
//! its stdout and stderr in files that can be read while it runs (what it tells a person is
//! checked there), signals sent as from a terminal, and every wait bounded.
#![allow(dead_code)]

use std::fs::File;
use std::net::{SocketAddr, UdpSocket};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// A running `ciberpath`, killed on drop.
pub struct Ciberpath {
    pub child: Child,
    dir: PathBuf,
    name: String,
}

impl Ciberpath {
    /// Starts `ciberpath ARGS…` in `dir`; stdout and stderr go to `dir/NAME.stdout` and
    /// `dir/NAME.stderr`.
    pub fn start(dir: &Path, name: &str, args: &[&str]) -> Ciberpath {
        let out = File::create(dir.join(format!("{name}.stdout"))).expect("stdout file");
        Ciberpath::start_with_stdout(dir, name, args, Stdio::from(out))
    }

    /// As [`Ciberpath::start`], with stdout where `stdout` says.
    pub fn start_with_stdout(dir: &Path, name: &str, args: &[&str], stdout: Stdio) -> Ciberpath {
        let err = File::create(dir.join(format!("{name}.stderr"))).expect("stderr file");
        let child = Command::new(env!("CARGO_BIN_EXE_ciberpath"))
            .args(args)
            .current_dir(dir)
            .stdin(Stdio::null())
            .stdout(stdout)
            .stderr(Stdio::from(err))
            .spawn()
            .expect("ciberpath binary runs");
        Ciberpath {
            child,
            dir: dir.to_path_buf(),
            name: name.to_string(),
        }
    }

    pub fn stdout(&self) -> String {
        std::fs::read_to_string(self.dir.join(format!("{}.stdout", self.name))).unwrap_or_default()
    }

    pub fn stderr(&self) -> String {
        std::fs::read_to_string(self.dir.join(format!("{}.stderr", self.name))).unwrap_or_default()
    }

    /// Waits until stderr contains `needle`; panics with stderr after `limit`.
    pub fn wait_stderr(&self, needle: &str, limit: Duration) {
        let end = Instant::now() + limit;
        while Instant::now() < end {
            if self.stderr().contains(needle) {
                return;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        panic!(
            "{:?} not on {}'s stderr within {limit:?}:\n{}",
            needle,
            self.name,
            self.stderr()
        );
    }

    /// The address of a `serve`'s "listening on" line (stdout to its file).
    pub fn listening_addr(&self) -> SocketAddr {
        let end = Instant::now() + Duration::from_secs(10);
        while Instant::now() < end {
            if let Some(addr) = self
                .stdout()
                .split_whitespace()
                .find_map(|w| w.parse::<SocketAddr>().ok())
            {
                return addr;
            }
            std::thread::sleep(Duration::from_millis(10));
        }
        panic!("no listening address; stderr:\n{}", self.stderr());
    }

    /// Waits for the exit, at most `limit` (panics with stderr past it).
    pub fn wait(&mut self, limit: Duration) -> ExitStatus {
        let end = Instant::now() + limit;
        while Instant::now() < end {
            if let Ok(Some(status)) = self.child.try_wait() {
                return status;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        panic!(
            "{} did not exit within {limit:?}; stderr:\n{}",
            self.name,
            self.stderr()
        );
    }

    /// Sends SIGINT, as Ctrl-C on a terminal does.
    pub fn interrupt(&self) {
        let status = Command::new("kill")
            .args(["-INT", &self.child.id().to_string()])
            .status()
            .expect("kill runs");
        assert!(status.success(), "kill -INT failed");
    }
}

impl Drop for Ciberpath {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Runs `ciberpath ARGS…` in `dir` to its end (at most 10 s): exit code, stdout, stderr.
pub fn run(dir: &Path, args: &[&str]) -> (Option<i32>, String, String) {
    let mut process = Ciberpath::start(dir, "run", args);
    let status = process.wait(Duration::from_secs(10));
    (status.code(), process.stdout(), process.stderr())
}

/// A UDP port nothing listens on (bound, then released).
pub fn free_port() -> u16 {
    let socket = UdpSocket::bind("127.0.0.1:0").expect("bind");
    socket.local_addr().expect("addr").port()
}

/// Writes `text` as `dir/name`.
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap_or_else(|e| panic!("write {}: {e}", path.display()));
    path
}

/// No panic and no error on stderr.
pub fn assert_no_error(stderr: &str) {
    for bad in ["panicked", "Broken pipe", "ciberpath: ", "error"] {
        assert!(!stderr.contains(bad), "{bad:?} on stderr:\n{stderr}");
    }
}
