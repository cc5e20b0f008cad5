//! `bench --agent CMD`: any CiberRato agent, unchanged, as an external process against our
//! server, one run per case and noise seed.
//!
//! Per run:
//!
//! 1. The run's folder `{rundir}` = `--run-dir DIR/<case>/seed-<s>` is made, with the lab, grid
//!    and parameters of the run written as `lab.xml`, `grid.xml` and `param.xml` (the
//!    `{lab}`, `{grid}`, `{param}` of the command); a stale `agent.log`, `agent.map` and
//!    `agent.path` of an earlier bench are removed.
//! 2. Our server runs in this thread exactly as `serve --sync --autostart 1 --exit-on-finish`
//!    would ([`Server::run_observed`], quiet), with the case's lab, grid, parameters and the
//!    run's noise seed, on the run's own address ([`slots`]): 127.0.0.(k+2) port 6000.
//! 3. `sh -c CMD`, its placeholders replaced ([`command_for`]), starts in `--agent-dir` with
//!    stdin closed, in its own process group, its output in `{rundir}/agent.log` ([`process`]).
//! 4. The run ends ([`EndReason`]) at EndLed (`finished`), at SimTime (`sim_time`), when the
//!    agent exits (`agent_exited`), after `--timeout` wall seconds (`timed_out`), or — when the
//!    agent exited or timed out without a robot registering — as `never_registered`. After
//!    `finished` and `sim_time` the agent has half a second to write its files and exit by itself;
//!    then its group gets TERM, then KILL, and the server's sockets are closed.
//! 5. The run's figures come from the simulator's truth ([`crate::judge`]), with `end_reason`,
//!    `agent_exit` (the exit code, or 128 + the signal), `wall_s`, and the official `map_score`
//!    and `path_score` of the files the agent left at `{map}` and `{path}`.
//!
//! Ctrl-C (or SIGTERM) ends every run at its next cycle, stops every agent's group and ends the
//! bench with exit code 130.
pub mod process;
pub mod slots;

use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use ciberpath_sim::{ScoringMode, SimOptions, SimState};

use crate::bench::Case;
use crate::error::{write_file, CliError};
use crate::judge::{agent_file_scores, EndReason, Judge, Verdict};
use crate::serve::report::EndCause;
use crate::serve::{LinkFaults, ServeConfig, Server};
use process::AgentProcess;
pub use slots::{Slot, Slots};

/// How long an agent has after `finished` or `sim_time` to exit by itself.
const FINISH_GRACE: Duration = Duration::from_millis(500);

/// Set by Ctrl-C: every run stops at its next cycle.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// The options of `bench` for an external agent.
#[derive(Debug, Clone, clap::Args)]
pub struct ExternalArgs {
    /// Run this agent command (through `sh -c`) instead of ours in process; {host} {port}
    /// {pos} {name} {lab} {grid} {param} {map} {path} {rundir} are replaced per run.
    #[arg(long, value_name = "CMD")]
    pub agent: Option<String>,
    /// With --agent: the folder the command runs in [default: the current one].
    #[arg(long, value_name = "DIR")]
    pub agent_dir: Option<PathBuf>,
    /// With --agent: end a run after this many wall seconds [default: 600].
    #[arg(long, value_name = "S", value_parser = crate::args::between(0.1, 1e6),
          allow_negative_numbers = true)]
    pub timeout: Option<f64>,
    /// With --agent: the longest lock-step wait for the agent's answer, in ms
    /// [default: CycleTime].
    #[arg(long, value_name = "MS", value_parser = crate::args::at_least(1u64),
          allow_negative_numbers = true)]
    pub sync_wait: Option<u64>,
    /// With --agent: the folder of the runs' folders ({rundir} = DIR/CASE/seed-S)
    /// [default: bench-runs].
    #[arg(long, value_name = "DIR")]
    pub run_dir: Option<PathBuf>,
}

impl ExternalArgs {
    /// The external agent, checked; `None` without `--agent` (its options are then refused).
    pub fn agent(&self) -> Result<Option<ExternalAgent>, CliError> {
        let Some(command) = &self.agent else {
            let given = [
                ("--agent-dir", self.agent_dir.is_some()),
                ("--timeout", self.timeout.is_some()),
                ("--sync-wait", self.sync_wait.is_some()),
                ("--run-dir", self.run_dir.is_some()),
            ];
            if let Some((flag, _)) = given.iter().find(|(_, given)| *given) {
                return Err(CliError::Usage(format!(
                    "{flag} is an option of an external agent, and no --agent CMD was given"
                )));
            }
            return Ok(None);
        };
        if command.trim().is_empty() {
            return Err(CliError::Usage("--agent: the command is empty".into()));
        }
        let absolute = |flag: &str, path: &Path| {
            std::path::absolute(path)
                .map_err(|e| CliError::Usage(format!("{flag} {}: {e}", path.display())))
        };
        let dir = absolute(
            "--agent-dir",
            self.agent_dir.as_deref().unwrap_or(Path::new(".")),
        )?;
        if !dir.is_dir() {
            return Err(CliError::Usage(format!(
                "--agent-dir {}: no such folder",
                dir.display()
            )));
        }
        let run_dir = absolute(
            "--run-dir",
            self.run_dir.as_deref().unwrap_or(Path::new("bench-runs")),
        )?;
        Ok(Some(ExternalAgent {
            command: command.clone(),
            dir,
            timeout: Duration::from_secs_f64(self.timeout.unwrap_or(600.0)),
            sync_wait: self.sync_wait.map(Duration::from_millis),
            run_dir,
            challenge: None,
            link: LinkFaults::NONE,
        }))
    }
}

/// An external agent, ready to run.
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalAgent {
    /// The command, placeholders unreplaced.
    pub command: String,
    /// Where it runs (absolute).
    pub dir: PathBuf,
    /// `--timeout`.
    pub timeout: Duration,
    /// `--sync-wait` (`None`: CycleTime).
    pub sync_wait: Option<Duration>,
    /// `--run-dir` (absolute).
    pub run_dir: PathBuf,
    /// `bench --challenge`: its scoring mode and its scores of the agent's files
    /// ([`crate::judge::agent_file_scores`]); `None`: the Pathfinder's.
    pub challenge: Option<crate::challenge::Challenge>,
    /// `bench --drop-actions`, `--late-actions`, `--fault-seed`: the faults its server injects
    /// ([`LinkFaults::for_noise_seed`]).
    pub link: LinkFaults,
}

/// What an external run gives, besides the bench's own fields.
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalRun {
    /// The judge's figures.
    pub verdict: Verdict,
    /// Why the run ended.
    pub end_reason: EndReason,
    /// The agent's exit status (the code, or 128 + the signal).
    pub agent_exit: Option<i32>,
    /// Wall seconds of the run, from its folder made to its agent stopped (to the ms).
    pub wall_s: f64,
    /// The official score of the map file the agent wrote at `{map}` ([`crate::judge::file_scores`]).
    pub map_score: Option<f64>,
    /// The official score of the path file the agent wrote at `{path}`.
    pub path_score: Option<f64>,
}

/// The files of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunFiles {
    /// `{rundir}`.
    pub dir: PathBuf,
    /// `{lab}`.
    pub lab: PathBuf,
    /// `{grid}`.
    pub grid: PathBuf,
    /// `{param}`.
    pub param: PathBuf,
    /// `{map}`: where the agent may write its map.
    pub map: PathBuf,
    /// `{path}`: where the agent may write its path.
    pub path: PathBuf,
    /// The agent's stdout and stderr.
    pub log: PathBuf,
}

impl RunFiles {
    /// The files of the run of `case` with noise seed `seed` under `run_dir`.
    pub fn new(run_dir: &Path, case: &str, seed: u32) -> RunFiles {
        let safe: String = case
            .chars()
            .map(|c| match c {
                'a'..='z' | 'A'..='Z' | '0'..='9' | '.' | '_' | '-' => c,
                _ => '_',
            })
            .collect();
        let dir = run_dir.join(safe).join(format!("seed-{seed}"));
        RunFiles {
            lab: dir.join("lab.xml"),
            grid: dir.join("grid.xml"),
            param: dir.join("param.xml"),
            map: dir.join("agent.map"),
            path: dir.join("agent.path"),
            log: dir.join("agent.log"),
            dir,
        }
    }

    /// Makes the folder, writes the run's lab, grid and parameters (unless an earlier bench
    /// left them as they are: rewriting a file frees its blocks, which on a file system mounted
    /// with `discard` waits for the disk), removes an earlier run's agent files.
    fn prepare(&self, case: &Case) -> Result<(), CliError> {
        make_folder(&self.dir)?;
        for stale in [&self.log, &self.map, &self.path] {
            let _ = std::fs::remove_file(stale);
        }
        let scenario = &case.scenario;
        let params = scenario.params.to_xml(scenario.lab.beacons.len());
        for (file, text) in [
            (&self.lab, scenario.lab.to_xml()),
            (&self.grid, scenario.grid.to_xml()),
            (&self.param, params),
        ] {
            if std::fs::read(file).ok().as_deref() != Some(text.as_bytes()) {
                write_file(file, text.as_bytes())?;
            }
        }
        Ok(())
    }
}

/// Makes `folder` and the folders above it, with the path in the error.
pub fn make_folder(folder: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(folder).map_err(|source| CliError::File {
        action: crate::error::WRITE,
        path: folder.to_path_buf(),
        source,
    })
}

/// A value as one shell word: as it is when it has no special character, else single-quoted.
fn shell_word(value: &str) -> String {
    let plain = !value.is_empty()
        && value
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_./:=,+-@%".contains(c));
    if plain {
        value.to_string()
    } else {
        format!("'{}'", value.replace('\'', "'\\''"))
    }
}

/// The command of one run: every placeholder replaced by its value as one shell word.
pub fn command_for(command: &str, server: SocketAddr, case: &Case, files: &RunFiles) -> String {
    let path = |p: &Path| shell_word(&p.display().to_string());
    let values = [
        ("{host}", shell_word(&server.ip().to_string())),
        ("{port}", server.port().to_string()),
        ("{pos}", case.position.to_string()),
        ("{name}", shell_word(&case.name)),
        ("{lab}", path(&files.lab)),
        ("{grid}", path(&files.grid)),
        ("{param}", path(&files.param)),
        ("{map}", path(&files.map)),
        ("{path}", path(&files.path)),
        ("{rundir}", path(&files.dir)),
    ];
    values
        .iter()
        .fold(command.to_string(), |text, (key, value)| {
            text.replace(key, value)
        })
}

/// Installs the Ctrl-C (and SIGTERM) handler that ends every run and the bench (exit 130).
pub fn stop_on_ctrl_c() {
    if let Err(e) = ctrlc::set_handler(|| INTERRUPTED.store(true, Ordering::SeqCst)) {
        tracing::warn!("Ctrl-C will not stop the agents' process groups: {e}");
    }
}

fn interrupted() -> CliError {
    CliError::Interrupted("bench: interrupted (Ctrl-C); every agent was stopped".into())
}

impl ExternalAgent {
    /// Runs `case` with noise seed `seed` on a slot of `slots` (module documentation).
    pub fn run(
        &self,
        case: &Case,
        seed: u32,
        slots: &Slots,
        record_dir: Option<&Path>,
    ) -> Result<ExternalRun, CliError> {
        if INTERRUPTED.load(Ordering::SeqCst) {
            return Err(interrupted());
        }
        let began = Instant::now();
        let files = RunFiles::new(&self.run_dir, &case.name, seed);
        files.prepare(case)?;
        let record = record_dir.map(|dir| crate::bench::recording_file(dir, &case.name, seed));
        if let Some(folder) = record.as_deref().and_then(Path::parent) {
            make_folder(folder)?;
        }
        let options = SimOptions {
            scoring: self
                .challenge
                .map_or(ScoringMode::Competitive, |c| c.scoring()),
            seed,
            compat: case.scenario.compat,
        };
        let link = self.link.for_noise_seed(seed);
        let slot = slots.take();
        let mut last_error = None;
        let mut bound = None;
        for address in slot.candidates() {
            let config = ServeConfig {
                bind: address.ip(),
                port: address.port(),
                sync: true,
                autostart: Some(1),
                exit_on_finish: true,
                sync_wait: self.sync_wait,
                quiet: true,
                output_dir: files.dir.clone(),
                record: record.clone(),
                agent_map: record_dir.map(|_| files.map.clone()),
                link,
                ..ServeConfig::default()
            };
            if address.port() == 0 {
                if let Some(error) = &last_error {
                    slot.tell_fallback(error);
                }
            }
            match Server::new(case.scenario.clone(), options, config) {
                Ok(server) => {
                    bound = Some((server, address));
                    break;
                }
                Err(error) if slots::address_unavailable(&error) => last_error = Some(error),
                Err(error) => return Err(error),
            }
        }
        let Some((server, address)) = bound else {
            return Err(last_error.unwrap_or_else(|| {
                CliError::Internal("no address to serve an external run on".into())
            }));
        };
        let address = server.local_addr().unwrap_or(address);
        let command = command_for(&self.command, address, case, &files);
        let mut agent = AgentProcess::spawn(&command, &self.dir, &files.log)?;
        let deadline = began + self.timeout;
        let mut watch = Watch::default();
        let served = server.run_observed(|sim| watch.cycle(sim, &mut agent, deadline));
        let reason = match &served {
            Ok((_, cause)) => watch.reason(*cause),
            Err(_) => EndReason::AgentExited,
        };
        if matches!(reason, EndReason::Finished | EndReason::SimTime) {
            agent.wait_for(FINISH_GRACE);
        }
        let agent_exit = agent.stop();
        drop(slot);
        let (outcome, _) = served?;
        if watch.interrupted {
            return Err(interrupted());
        }
        let robot = outcome.robots.iter().find(|r| Some(r.id) == watch.robot);
        let judge = match watch.judge {
            Some(judge) => judge,
            None => Judge::new(&case.scenario.lab, start_of(case, case.position)),
        };
        let read = |file: &Path| {
            std::fs::read(file)
                .ok()
                .map(|b| String::from_utf8_lossy(&b).into_owned())
        };
        let (map, path) = (read(&files.map), read(&files.path));
        let start = start_of(case, watch.robot.unwrap_or(case.position));
        let (map_score, path_score) = agent_file_scores(
            self.challenge,
            &case.scenario.lab,
            start,
            case.scenario.compat,
            map.as_deref(),
            path.as_deref(),
        );
        Ok(ExternalRun {
            verdict: judge.verdict(robot, outcome.time),
            end_reason: reason,
            agent_exit,
            wall_s: (began.elapsed().as_secs_f64() * 1000.0).round() / 1000.0,
            map_score,
            path_score,
        })
    }
}

/// The lab point of grid position `id` (the grid's first when it has no such position).
fn start_of(case: &Case, id: u32) -> (f64, f64) {
    let positions = &case.scenario.grid.positions;
    let position = (id as usize)
        .checked_sub(1)
        .and_then(|i| positions.get(i))
        .or(positions.first());
    position.map_or((0.0, 0.0), |p| (p.x, p.y))
}

/// What the server's observer keeps between cycles.
#[derive(Debug, Default)]
struct Watch {
    /// The registered robot's id, once there is one.
    robot: Option<u32>,
    /// Its judge.
    judge: Option<Judge>,
    /// Why the observer ended the run.
    stopped: Option<EndReason>,
    /// Ctrl-C ended it.
    interrupted: bool,
}

impl Watch {
    /// One cycle of the server: the truth to the judge, then whether the run goes on.
    fn cycle(
        &mut self,
        sim: &ciberpath_sim::Simulator,
        agent: &mut AgentProcess,
        deadline: Instant,
    ) -> bool {
        if self.robot.is_none() {
            if let Some(first) = sim.robot_outcomes().first() {
                self.robot = Some(first.id);
            }
        }
        if let Some(id) = self.robot {
            if sim.state() == SimState::Running {
                if let Some(truth) = sim.true_pose(id) {
                    let start = sim
                        .grid()
                        .positions
                        .get(id as usize - 1)
                        .map_or((0.0, 0.0), |p| (p.x, p.y));
                    self.judge
                        .get_or_insert_with(|| Judge::new(sim.lab(), start))
                        .observe(sim.time(), truth);
                }
            }
        }
        if INTERRUPTED.load(Ordering::SeqCst) {
            self.interrupted = true;
            return false;
        }
        if agent.exited() {
            self.stopped = Some(EndReason::AgentExited);
            return false;
        }
        if Instant::now() >= deadline {
            self.stopped = Some(EndReason::TimedOut);
            return false;
        }
        true
    }

    /// Why the run ended, from the server's end and the observer's.
    fn reason(&self, cause: EndCause) -> EndReason {
        let reason = match cause {
            EndCause::SimTime => EndReason::SimTime,
            EndCause::AllFinished => EndReason::Finished,
            EndCause::Interrupted => self.stopped.unwrap_or(EndReason::TimedOut),
        };
        match reason {
            EndReason::AgentExited | EndReason::TimedOut if self.robot.is_none() => {
                EndReason::NeverRegistered
            }
            other => other,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_become_single_shell_words() {
        assert_eq!(shell_word("127.0.0.2"), "127.0.0.2");
        assert_eq!(shell_word("/tmp/a b/lab.xml"), "'/tmp/a b/lab.xml'");
        assert_eq!(shell_word("it's"), "'it'\\''s'");
        assert_eq!(shell_word(""), "''");
    }

    #[test]
    fn run_folders_are_named_after_the_case_and_seed() {
        let files = RunFiles::new(Path::new("/r"), "gen 1/7", 3);
        assert_eq!(files.dir, Path::new("/r/gen_1_7/seed-3"));
        assert_eq!(files.map, Path::new("/r/gen_1_7/seed-3/agent.map"));
    }

    #[test]
    fn agent_options_need_an_agent() {
        let args = ExternalArgs {
            agent: None,
            agent_dir: None,
            timeout: Some(3.0),
            sync_wait: None,
            run_dir: None,
        };
        let err = args.agent().expect_err("refused");
        assert!(err.to_string().contains("--timeout"), "{err}");
        assert_eq!(err.exit_code(), 2);
    }
}
