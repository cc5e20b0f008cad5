//! The agent's process: `sh -c CMD` in its own process group, stdin closed, stdout and stderr
//! copied into `{rundir}/agent.log` up to [`LOG_LIMIT`] bytes (the rest is read and dropped, so
//! a chatty agent never blocks on a full pipe), and stopped as a group: TERM, a grace, then KILL,
//! so that nothing it started outlives its run. A thread of its own waits for the shell, so
//! the exit is known the moment it happens: asking costs no system call (the server asks after
//! every cycle) and a wait ends with the exit instead of at the next poll.
use std::fs::File;
use std::io::{Read, Write};
use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::{Command, ExitStatus, Stdio};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, TryRecvError};
use std::sync::{Arc, Mutex};
use std::thread;
use std::time::{Duration, Instant};

use nix::sys::signal::{killpg, Signal};
use nix::unistd::Pid;

use crate::error::CliError;

/// Most bytes of the agent's stdout and stderr kept in `agent.log`.
pub const LOG_LIMIT: usize = 1 << 20;
/// How long an agent has, after TERM, before KILL.
const TERM_GRACE: Duration = Duration::from_millis(500);
/// How long the log copiers may take to see the end of the pipes after the group is gone.
const LOG_DRAIN: Duration = Duration::from_secs(1);

/// A running agent.
#[derive(Debug)]
pub struct AgentProcess {
    /// The shell's process id, which is its process group's.
    group: Pid,
    /// Whether the shell has exited, and its exit status (`None` when it could not be read).
    ended: Option<Option<ExitStatus>>,
    /// The reaper thread's one message: the shell's exit status.
    exit: Receiver<std::io::Result<ExitStatus>>,
    /// One message per log copier when it is done.
    copiers: Receiver<()>,
}

impl AgentProcess {
    /// Starts `sh -c command` in `dir`, its output going to `log`.
    pub fn spawn(command: &str, dir: &Path, log: &Path) -> Result<AgentProcess, CliError> {
        let file = File::create(log).map_err(|source| CliError::File {
            action: crate::error::WRITE,
            path: log.to_path_buf(),
            source,
        })?;
        let mut child = Command::new("/bin/sh")
            .arg("-c")
            .arg(command)
            .current_dir(dir)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .process_group(0)
            .spawn()
            .map_err(|source| CliError::Net {
                action: format!("cannot start the agent `{command}` in {}", dir.display()),
                source,
            })?;
        let sink = Arc::new(Mutex::new(BoundedLog {
            file,
            room: LOG_LIMIT,
        }));
        let (done, copiers) = mpsc::channel();
        let pipes: [Option<Box<dyn Read + Send>>; 2] = [
            child
                .stdout
                .take()
                .map(|p| Box::new(p) as Box<dyn Read + Send>),
            child
                .stderr
                .take()
                .map(|p| Box::new(p) as Box<dyn Read + Send>),
        ];
        for mut pipe in pipes.into_iter().flatten() {
            let sink = Arc::clone(&sink);
            let done = done.clone();
            thread::spawn(move || {
                let mut buffer = [0u8; 8192];
                while let Ok(n @ 1..) = pipe.read(&mut buffer) {
                    sink.lock()
                        .unwrap_or_else(|poisoned| poisoned.into_inner())
                        .write(&buffer[..n]);
                }
                let _ = done.send(());
            });
        }
        let group = Pid::from_raw(i32::try_from(child.id()).unwrap_or(i32::MAX));
        let (reaped, exit) = mpsc::channel();
        thread::spawn(move || {
            let _ = reaped.send(child.wait());
        });
        Ok(AgentProcess {
            group,
            ended: None,
            exit,
            copiers,
        })
    }

    /// Whether the agent (the shell) has exited; never blocks.
    pub fn exited(&mut self) -> bool {
        if self.ended.is_none() {
            match self.exit.try_recv() {
                Ok(status) => self.ended = Some(status.ok()),
                Err(TryRecvError::Disconnected) => self.ended = Some(None),
                Err(TryRecvError::Empty) => {}
            }
        }
        self.ended.is_some()
    }

    /// Waits up to `grace` for the agent to exit by itself.
    pub fn wait_for(&mut self, grace: Duration) -> bool {
        if self.ended.is_none() {
            match self.exit.recv_timeout(grace) {
                Ok(status) => self.ended = Some(status.ok()),
                Err(RecvTimeoutError::Disconnected) => self.ended = Some(None),
                Err(RecvTimeoutError::Timeout) => {}
            }
        }
        self.ended.is_some()
    }

    /// Stops the whole process group (TERM, up to half a second for the shell to exit, KILL:
    /// whatever the agent started goes too), reaps the shell and waits briefly for the log.
    /// Returns the exit status as a shell reports it: the code, or 128 + the signal.
    pub fn stop(mut self) -> Option<i32> {
        // A group already empty answers ESRCH: nothing to stop.
        let _ = killpg(self.group, Signal::SIGTERM);
        self.wait_for(TERM_GRACE);
        let _ = killpg(self.group, Signal::SIGKILL);
        if self.ended.is_none() {
            // KILL ends the shell: the reaper's message comes at once.
            self.ended = Some(self.exit.recv().ok().and_then(Result::ok));
        }
        let until = Instant::now() + LOG_DRAIN;
        for _ in 0..2 {
            let left = until.saturating_duration_since(Instant::now());
            if self.copiers.recv_timeout(left).is_err() {
                break;
            }
        }
        self.ended.flatten().and_then(shell_status)
    }
}

/// The status as `$?` shows it.
fn shell_status(status: ExitStatus) -> Option<i32> {
    use std::os::unix::process::ExitStatusExt;
    status.code().or_else(|| status.signal().map(|s| 128 + s))
}

/// The log file with the room left in it.
struct BoundedLog {
    file: File,
    room: usize,
}

impl BoundedLog {
    /// Keeps what fits; a failed write only loses log lines.
    fn write(&mut self, bytes: &[u8]) {
        let kept = bytes.len().min(self.room);
        if kept > 0 && self.file.write_all(&bytes[..kept]).is_ok() {
            self.room -= kept;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_log_is_bounded_and_the_group_is_stopped() {
        let dir = tempfile::tempdir().expect("dir");
        let log = dir.path().join("agent.log");
        // Two MiB of output, then a child that would sleep for ever in the same group.
        let command = "head -c 2097152 /dev/zero; echo done >&2; sleep 1000 & wait";
        let mut agent = AgentProcess::spawn(command, dir.path(), &log).expect("spawned");
        assert!(
            !agent.wait_for(Duration::from_millis(300)),
            "still sleeping"
        );
        assert_eq!(agent.stop(), Some(128 + 15), "TERM ended the shell");
        let size = std::fs::metadata(&log).expect("log").len();
        assert_eq!(size, LOG_LIMIT as u64);
        // The exit code of an agent that ends by itself.
        let mut quick = AgentProcess::spawn("exit 3", dir.path(), &log).expect("spawned");
        assert!(quick.wait_for(Duration::from_secs(5)));
        assert_eq!(quick.stop(), Some(3));
    }
}
