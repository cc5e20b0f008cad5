//! `ciberpath serve`: the CiberRato simulator over UDP (`protocol.md` §1–2), real-time or in
//! lock-step.
//!
//! One cycle follows `physics.md` §2 with the sockets around the pure [`Simulator`]:
//!
//! 1. **RobotActions**: each robot's queued datagrams, in arrival order, until one fails to parse
//!    (the rest wait for the next step, as in the original);
//! 2. **Log**: one `<LogInfo>` when RUNNING and `--log` is on;
//! 3. **CheckIn**: registrations on the receptionist, each answered from a fresh ephemeral socket;
//! 4. **ViewCommands**: `<Start/>`, `<Stop/>`, `<LabReq/>`, `<GridReq/>`, robot removal;
//! 5. the simulation step itself ([`Simulator::step`]);
//! 6. **SendSensors**: `<Measures>` to every robot not removed;
//! 7. **UpdateViews**: one `<Robot>` per robot to every viewer.
//!
//! Pacing: in real time a step runs every CycleTime ms. With `--sync`, while robots are running,
//! the next step runs as soon as every running robot has answered the last Measures, and at the
//! latest CycleTime ms after they were sent (`--sync-wait`); before Start it runs as soon as a
//! registration is queued or every registered robot has answered, else paced like real time, and
//! after the end it paces like real time.
//!
//! Deliberate differences from the original, each for robustness against bad input: a registration
//! that fails to parse is dropped without holding back the ones queued behind it; datagrams on a
//! robot's or viewer's socket from an address other than the one that registered are dropped.
//!
//! **Start-up checks** ([`Server::new`]): a grid without positions, an `--autostart N` larger
//! than the grid's positions (the run could never start), an output file in a folder that does
//! not exist and a port that cannot be bound are errors before anything runs (exit code 2).
//!
//! **The end of a run** (SimTime reached, every robot finished, or [`StopHandle::stop`], which
//! `main` calls on Ctrl-C) is told on stderr with each robot's outcome ([`report`]), and the
//! `--log` and `--json` files are completed then. With `--exit-on-finish` [`Server::run`]
//! returns; without it the server keeps serving the final state until it is stopped.
mod complaints;
mod faults;
mod links;
mod logfile;
mod recording;
pub mod report;
mod stages;
mod startup;
mod stop;

use std::collections::{BTreeMap, BTreeSet};
use std::net::{IpAddr, SocketAddr};
use std::path::PathBuf;
use std::time::{Duration, Instant};

use ciberpath_proto::RobotState;
use ciberpath_sim::{SimOptions, SimState, Simulator};
use mio::{Events, Poll, Token, Waker};

pub use complaints::{Complaint, Complaints};
pub use faults::{Fate, Faults, LinkFaults};
use links::{Endpoint, RobotLink, ViewerLink, RECV_BUFFER};
pub use logfile::{ctime_utc, LogFile};
use report::{EndCause, StartCause};
use startup::{check_fraction, check_grid, check_outputs, explain_bind_error};
pub use stop::StopHandle;

use crate::error::{announce_written, write_output, CliError};
use crate::outcome::RunOutcome;
use crate::scenario::Scenario;

/// Most registrations handled in one step, so a flood cannot stall the cycle.
const MAX_REGISTRATIONS_PER_STEP: usize = 4096;
const RECEPTIONIST: Token = Token(0);
/// The token of the [`StopHandle`]'s waker (client tokens count up from 1).
const STOP: Token = Token(usize::MAX);

/// How `serve` runs.
#[derive(Debug, Clone)]
pub struct ServeConfig {
    /// Address to bind (default 127.0.0.1).
    pub bind: IpAddr,
    /// Receptionist port (default 6000; 0 picks a free one, printed at start).
    pub port: u16,
    /// Lock-step mode.
    pub sync: bool,
    /// Start once this many robots registered.
    pub autostart: Option<usize>,
    /// Exit when the run ends.
    pub exit_on_finish: bool,
    /// `--log FILE`.
    pub log: Option<PathBuf>,
    /// `--json FILE`.
    pub json: Option<PathBuf>,
    /// `--drop-actions`, `--late-actions`, `--fault-seed`: the faults injected into the robots'
    /// action datagrams.
    pub link: LinkFaults,
    /// Where `mapping.out` / `planning.out` are written (scoring 2 and 3).
    pub output_dir: PathBuf,
    /// With `--sync`: the longest wait for the running robots' answers (`None`: CycleTime).
    pub sync_wait: Option<Duration>,
    /// Tell nothing on stderr (the start, the end and the outcome lines): for `bench --agent`,
    /// which runs many servers and reports the runs itself.
    pub quiet: bool,
    /// `--record FILE`: the first robot's run, recorded for `ciberpath render`.
    pub record: Option<PathBuf>,
    /// `--agent-map FILE`: the agent's map file, the recording's belief map.
    pub agent_map: Option<PathBuf>,
}

impl Default for ServeConfig {
    fn default() -> Self {
        ServeConfig {
            bind: IpAddr::from([127, 0, 0, 1]),
            port: 6000,
            sync: false,
            autostart: None,
            exit_on_finish: false,
            log: None,
            json: None,
            link: LinkFaults::NONE,
            output_dir: PathBuf::from("."),
            sync_wait: None,
            quiet: false,
            record: None,
            agent_map: None,
        }
    }
}

/// The running server.
pub struct Server {
    sim: Simulator,
    config: ServeConfig,
    lab_source: String,
    seed: u32,
    poll: Poll,
    receptionist: Endpoint,
    robots: BTreeMap<u32, RobotLink>,
    viewers: Vec<ViewerLink>,
    tokens: BTreeMap<Token, Owner>,
    next_token: usize,
    faults: Faults,
    complaints: Complaints,
    log: Option<LogFile>,
    autostart_pending: bool,
    autostarted: bool,
    buffer: Vec<u8>,
    stop: StopHandle,
    /// What will have started the run, once a start was asked for.
    start_cause: Option<StartCause>,
    /// The run has been seen RUNNING (and its start told).
    started: bool,
    /// The outcome, once the run has ended (and its end told).
    ended: Option<RunOutcome>,
    /// Output files already named on stderr (`mapping.out` is rewritten per robot).
    announced: BTreeSet<PathBuf>,
    /// `--record`: the recording under way.
    recording: Option<recording::ServeRecording>,
    /// Every socket was read to its end after the last poll, and nothing else came between
    /// (`--sync` only): the next step need not read them again ([`Server::wait`]).
    drained: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Owner {
    Robot(u32),
    Viewer(usize),
}

impl Server {
    /// Checks the configuration against the scenario, binds the receptionist and builds the
    /// simulator. Every error here is bad input (exit code 2): see the module documentation.
    pub fn new(
        scenario: Scenario,
        options: SimOptions,
        config: ServeConfig,
    ) -> Result<Server, CliError> {
        check_fraction("--drop-actions", config.link.drop_actions)?;
        check_fraction("--late-actions", config.link.late_actions)?;
        check_grid(&scenario, config.autostart)?;
        check_outputs(&config)?;
        let seed = options.seed;
        let lab_source = scenario.lab_source.clone();
        let mut sim = Simulator::new(scenario.lab, scenario.grid, scenario.params, options)?;
        // The scenario's cache: shared by the servers of one bench case's noise seeds.
        sim.share_distance_fields(scenario.distance_fields);
        let poll = Poll::new().map_err(|source| CliError::Net {
            action: "cannot create the socket poll".into(),
            source,
        })?;
        let addr = SocketAddr::new(config.bind, config.port);
        let receptionist = Endpoint::bind(addr, RECEPTIONIST, poll.registry())
            .map_err(|e| explain_bind_error(e, addr))?;
        let waker = Waker::new(poll.registry(), STOP).map_err(|source| CliError::Net {
            action: "cannot create the stop signal of the socket poll".into(),
            source,
        })?;
        let stop = StopHandle::new(waker);
        let faults = config.link.injector();
        let recording = config
            .record
            .clone()
            .map(|path| recording::ServeRecording::new(path, config.agent_map.clone()));
        Ok(Server {
            sim,
            config,
            lab_source,
            seed,
            poll,
            receptionist,
            robots: BTreeMap::new(),
            viewers: Vec::new(),
            tokens: BTreeMap::new(),
            next_token: 1,
            faults,
            complaints: Complaints::default(),
            log: None,
            autostart_pending: false,
            autostarted: false,
            buffer: vec![0; RECV_BUFFER],
            stop,
            start_cause: None,
            started: false,
            ended: None,
            announced: BTreeSet::new(),
            recording,
            drained: false,
        })
    }

    /// A handle that stops [`Server::run`] from another thread (e.g. a Ctrl-C handler).
    pub fn stop_handle(&self) -> StopHandle {
        self.stop.clone()
    }

    /// What the server waits for before the run starts, for the person who started it.
    pub fn waiting_line(&self) -> String {
        report::waiting_line(self.config.autostart, self.sim.grid().positions.len())
    }

    /// The receptionist's address (useful with port 0).
    pub fn local_addr(&self) -> Option<SocketAddr> {
        self.receptionist.local_addr()
    }

    /// The simulator (read-only).
    pub fn sim(&self) -> &Simulator {
        &self.sim
    }

    /// The complaints recorded so far.
    pub fn complaints(&self) -> &Complaints {
        &self.complaints
    }

    /// Runs until the run ends (with `--exit-on-finish`) or until [`StopHandle::stop`]. The end
    /// of the run is told on stderr and completes the `--log` and `--json` files; the outcome is
    /// returned.
    pub fn run(self) -> Result<RunOutcome, CliError> {
        self.run_observed(|_| true).map(|(outcome, _)| outcome)
    }

    /// [`Server::run`], calling `observe` with the simulator after every cycle (before the end
    /// of the run is looked for, so the last cycle is observed too); when it returns `false` the
    /// run ends as [`EndCause::Interrupted`]. Returns the outcome and why the run ended.
    pub fn run_observed(
        mut self,
        mut observe: impl FnMut(&Simulator) -> bool,
    ) -> Result<(RunOutcome, EndCause), CliError> {
        let cycle = Duration::from_millis(u64::from(self.sim.params().cycle_time));
        let sync_wait = self.config.sync_wait.unwrap_or(cycle);
        let mut events = Events::with_capacity(256);
        let mut deadline = Instant::now() + cycle;
        loop {
            self.wait(&mut events, deadline)?;
            if self.stop.requested() {
                return match self.ended.take() {
                    Some(outcome) => {
                        self.tell(&format!("{} stopped (Ctrl-C or kill)", report::PREFIX));
                        Ok((outcome, EndCause::Interrupted))
                    }
                    None => self.end_run(EndCause::Interrupted),
                };
            }
            let step_start = Instant::now();
            self.cycle()?;
            let go_on = observe(&self.sim);
            deadline = if self.config.sync {
                // `--sync-wait` bounds the wait for answers, counted from the Measures sent (a
                // slow step, e.g. one that builds the lab's shortest-path field, takes nothing
                // from it); before Start and after the end the server paces like real time.
                if self.sim.state() == SimState::Running {
                    Instant::now() + sync_wait
                } else {
                    step_start + cycle
                }
            } else {
                // Real time: a fixed tick; after a stall, start afresh instead of bursting.
                let next = deadline + cycle;
                if next + cycle < step_start {
                    step_start + cycle
                } else {
                    next
                }
            };
            if self.ended.is_none() && self.sim.is_over() {
                let cause = if self.sim.state() == SimState::Finished {
                    EndCause::SimTime
                } else {
                    EndCause::AllFinished
                };
                let (outcome, cause) = self.end_run(cause)?;
                if self.config.exit_on_finish {
                    return Ok((outcome, cause));
                }
                self.tell(&report::still_serving_line(
                    self.local_addr(),
                    std::process::id(),
                ));
                self.ended = Some(outcome);
            }
            if !go_on {
                return match self.ended.take() {
                    Some(outcome) => Ok((outcome, EndCause::Interrupted)),
                    None => self.end_run(EndCause::Interrupted),
                };
            }
        }
    }

    /// [`report::tell`], unless the server is quiet.
    fn tell(&self, line: &str) {
        if !self.config.quiet {
            report::tell(line);
        }
    }

    /// Waits for the next step: until `deadline`, or in `--sync` until every running robot
    /// answered. Reads what arrives into the queues.
    ///
    /// With `--sync` the reading after the last poll counts as the step's own (`drained`): what
    /// the poll did not report was not there, so the step does not ask every socket again.
    fn wait(&mut self, events: &mut Events, deadline: Instant) -> Result<(), CliError> {
        self.drained = false;
        loop {
            if self.lockstep_ready() || self.stop.requested() {
                return Ok(());
            }
            let now = Instant::now();
            if now >= deadline {
                return Ok(());
            }
            match self.poll.poll(events, Some(deadline - now)) {
                Ok(()) => {}
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                Err(source) => {
                    return Err(CliError::Net {
                        action: "socket poll failed".into(),
                        source,
                    })
                }
            }
            let mut complete = true;
            for event in events.iter() {
                complete &= self.drain(event.token());
            }
            self.drained = self.config.sync && complete;
        }
    }

    /// True when `--sync` and the next step need not wait: while running, every running robot
    /// has answered; before Start, a registration is queued (nobody registered yet) or every
    /// registered robot has answered (a robot that does not answer before Start waits for the
    /// pacing deadline instead, as in real time).
    fn lockstep_ready(&self) -> bool {
        if !self.config.sync {
            return false;
        }
        let answered = self.robots.values().filter(|link| link.answered).count();
        let all_answered = !self.robots.is_empty() && answered == self.robots.len();
        match self.sim.state() {
            // The step of the Start command runs before the robots do: they start moving at the
            // next step, so until one runs, the registered robots' answers are waited for.
            // When every robot or none has answered, whether each runs changes nothing (every
            // running robot has answered, or none; with none running the answer is
            // `all_answered`), so the robots' states are asked only when some have answered
            // and some not: asking builds every robot's view, score included, which while
            // returning costs a shortest-path query.
            SimState::Running if answered == 0 || all_answered => all_answered,
            SimState::Running => self.running_robots_answered().unwrap_or(all_answered),
            SimState::Init => !self.receptionist.queue.is_empty(),
            SimState::Stopped => all_answered,
            SimState::Finished => false,
        }
    }

    /// Whether every running robot has answered the last Measures; `None` when none runs.
    fn running_robots_answered(&self) -> Option<bool> {
        let views = self.sim.robot_views();
        let mut any_running = false;
        for view in &views {
            if matches!(view.state, RobotState::Running | RobotState::Returning) {
                any_running = true;
                match self.robots.get(&view.id) {
                    Some(link) if link.answered => {}
                    _ => return Some(false),
                }
            }
        }
        any_running.then_some(true)
    }

    /// Reads the socket of `token` to its end into its queue; `false` when a receive error
    /// stopped the reading first.
    fn drain(&mut self, token: Token) -> bool {
        if token == RECEPTIONIST {
            return self.receptionist.drain(&mut self.buffer);
        }
        match self.tokens.get(&token).copied() {
            Some(Owner::Robot(id)) => {
                if let Some(link) = self.robots.get_mut(&id) {
                    let mut next = link.endpoint.queue.len();
                    let complete = link.endpoint.drain(&mut self.buffer);
                    let queue = &mut link.endpoint.queue;
                    // Only datagrams from the registered address are actions (and answers).
                    while let Some(datagram) = queue.get(next) {
                        if datagram.from == link.peer {
                            link.answered = true;
                            next += 1;
                        } else if let Some(datagram) = queue.remove(next) {
                            self.complaints.record(
                                datagram.from,
                                Complaint::ForeignSender,
                                &format!(
                                    "datagram on robot {id}'s port from an address that did not register it"
                                ),
                            );
                        }
                    }
                    return complete;
                }
                true
            }
            Some(Owner::Viewer(index)) => self
                .viewers
                .get_mut(index)
                .is_none_or(|link| link.endpoint.drain(&mut self.buffer)),
            None => true,
        }
    }

    fn drain_all(&mut self) {
        let tokens: Vec<Token> = std::iter::once(RECEPTIONIST)
            .chain(self.tokens.keys().copied())
            .collect();
        for token in tokens {
            self.drain(token);
        }
    }

    /// One simulation cycle, stages 1–7 around [`Simulator::step`].
    pub fn cycle(&mut self) -> Result<(), CliError> {
        if !std::mem::take(&mut self.drained) {
            self.drain_all();
        }
        self.sim.begin_step();
        self.robot_actions();
        self.log_record()?;
        self.check_in()?;
        self.view_commands()?;
        self.sim.step();
        if let Some(recording) = self.recording.as_mut() {
            recording.stepped(&self.sim);
        }
        self.tell_start();
        self.write_reference_files()?;
        self.send_sensors();
        self.update_views();
        self.schedule_autostart();
        Ok(())
    }

    /// Ends the run: tells why and each robot's outcome, completes the log, writes the JSON
    /// outcome (each file named on stderr).
    fn end_run(&mut self, cause: EndCause) -> Result<(RunOutcome, EndCause), CliError> {
        let outcome = RunOutcome::from_sim(&self.sim, &self.lab_source, self.seed);
        for line in report::end_lines(cause, &outcome, self.sim.options().scoring, self.started) {
            self.tell(&line);
        }
        self.complaints.log_summary();
        if let Some(log) = self.log.take() {
            let robots = self.sim.final_log_robots();
            log.finish(self.sim.time(), &robots)?;
            if let Some(path) = &self.config.log {
                announce_written(path);
            }
        } else if let Some(path) = &self.config.log {
            self.tell(&report::no_log_line(path));
        }
        if let Some(recording) = self.recording.as_mut() {
            recording.finish(&self.sim)?;
        }
        if let Some(path) = &self.config.json {
            let text = serde_json::to_string_pretty(&outcome)
                .map_err(|e| CliError::encoding("the outcome as JSON", e))?;
            write_output(path, text.as_bytes())?;
        }
        Ok((outcome, cause))
    }
}
