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
//! latest CycleTime ms after the previous step; before Start and after the end it paces like real
//! time.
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
pub mod report;
mod startup;
mod stop;

use std::collections::{BTreeMap, BTreeSet};
use std::net::{IpAddr, SocketAddr};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use ciberpath_proto::{
    frame, reply_ok, Actions, Registration, RobotState, ViewCommand, REPLY_REFUSED, RESTART,
};
use ciberpath_sim::{RegistrationOutcome, SimOptions, SimState, Simulator};
use mio::{Events, Poll, Token, Waker};

pub use complaints::{Complaint, Complaints};
pub use faults::{Fate, Faults};
use links::{
    Datagram, Endpoint, RobotLink, ViewerLink, MAX_MESSAGE, MAX_VIEW_COMMAND, RECV_BUFFER,
};
pub use logfile::{ctime_utc, LogFile};
use report::{EndCause, StartCause};
use startup::{check_fraction, check_grid, check_outputs, explain_bind_error};
pub use stop::StopHandle;

use crate::error::{announce_written, write_file, write_output, CliError};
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
    /// Fraction of action datagrams lost.
    pub drop_actions: f64,
    /// Fraction of action datagrams applied one cycle late.
    pub late_actions: f64,
    /// Seed of the fault-injection generator.
    pub fault_seed: u64,
    /// Where `mapping.out` / `planning.out` are written (scoring 2 and 3).
    pub output_dir: PathBuf,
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
            drop_actions: 0.0,
            late_actions: 0.0,
            fault_seed: 1,
            output_dir: PathBuf::from("."),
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
        check_fraction("--drop-actions", config.drop_actions)?;
        check_fraction("--late-actions", config.late_actions)?;
        check_grid(&scenario, config.autostart)?;
        check_outputs(&config)?;
        let seed = options.seed;
        let lab_source = scenario.lab_source.clone();
        let sim = Simulator::new(scenario.lab, scenario.grid, scenario.params, options)?;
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
        let faults = Faults::new(config.drop_actions, config.late_actions, config.fault_seed);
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
    pub fn run(mut self) -> Result<RunOutcome, CliError> {
        let cycle = Duration::from_millis(u64::from(self.sim.params().cycle_time));
        let mut events = Events::with_capacity(256);
        let mut deadline = Instant::now() + cycle;
        loop {
            self.wait(&mut events, deadline)?;
            if self.stop.requested() {
                return match self.ended.take() {
                    Some(outcome) => {
                        report::tell(&format!("{} stopped (Ctrl-C or kill)", report::PREFIX));
                        Ok(outcome)
                    }
                    None => self.end_run(EndCause::Interrupted),
                };
            }
            let step_start = Instant::now();
            self.cycle()?;
            deadline = if self.config.sync {
                step_start + cycle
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
                let outcome = self.end_run(cause)?;
                if self.config.exit_on_finish {
                    return Ok(outcome);
                }
                report::tell(&report::still_serving_line(
                    self.local_addr(),
                    std::process::id(),
                ));
                self.ended = Some(outcome);
            }
        }
    }

    /// Waits for the next step: until `deadline`, or in `--sync` until every running robot
    /// answered. Reads what arrives into the queues.
    fn wait(&mut self, events: &mut Events, deadline: Instant) -> Result<(), CliError> {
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
            let tokens: Vec<Token> = events.iter().map(|e| e.token()).collect();
            for token in tokens {
                self.drain(token);
            }
        }
    }

    /// True when `--sync`, the simulation is running, and every running robot has answered.
    fn lockstep_ready(&self) -> bool {
        if !self.config.sync || self.sim.state() != SimState::Running {
            return false;
        }
        let views = self.sim.robot_views();
        let mut any_running = false;
        for view in &views {
            if matches!(view.state, RobotState::Running | RobotState::Returning) {
                any_running = true;
                match self.robots.get(&view.id) {
                    Some(link) if link.answered => {}
                    _ => return false,
                }
            }
        }
        any_running
    }

    fn drain(&mut self, token: Token) {
        if token == RECEPTIONIST {
            self.receptionist.drain(&mut self.buffer);
            return;
        }
        match self.tokens.get(&token).copied() {
            Some(Owner::Robot(id)) => {
                if let Some(link) = self.robots.get_mut(&id) {
                    let already = link.endpoint.queue.len();
                    link.endpoint.drain(&mut self.buffer);
                    let fresh: Vec<Datagram> = link.endpoint.queue.drain(already..).collect();
                    for datagram in fresh {
                        // Only datagrams from the registered address are actions (and answers).
                        if datagram.from == link.peer {
                            link.answered = true;
                            link.endpoint.queue.push_back(datagram);
                        } else {
                            self.complaints.record(
                                datagram.from,
                                Complaint::ForeignSender,
                                &format!(
                                    "datagram on robot {id}'s port from an address that did not register it"
                                ),
                            );
                        }
                    }
                }
            }
            Some(Owner::Viewer(index)) => {
                if let Some(link) = self.viewers.get_mut(index) {
                    link.endpoint.drain(&mut self.buffer);
                }
            }
            None => {}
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
        self.drain_all();
        self.sim.begin_step();
        self.robot_actions();
        self.log_record()?;
        self.check_in()?;
        self.view_commands()?;
        self.sim.step();
        self.tell_start();
        self.write_reference_files()?;
        self.send_sensors();
        self.update_views();
        self.schedule_autostart();
        Ok(())
    }

    /// Stage 1: apply each robot's queued actions (late ones from the last step first).
    fn robot_actions(&mut self) {
        for (id, link) in self.robots.iter_mut() {
            for actions in std::mem::take(&mut link.late) {
                if let Err(e) = self.sim.apply_actions(*id, &actions) {
                    self.complaints
                        .record(link.peer, Complaint::RejectedActions, &e.to_string());
                }
            }
            while let Some(datagram) = link.endpoint.queue.pop_front() {
                if datagram.bytes.len() > MAX_MESSAGE {
                    self.complaints.record(
                        datagram.from,
                        Complaint::OversizedActions,
                        &format!(
                            "action datagram of {} bytes (limit {MAX_MESSAGE}) for robot {id}",
                            datagram.bytes.len()
                        ),
                    );
                    break;
                }
                let actions = match Actions::parse(&datagram.bytes) {
                    Ok(a) => a,
                    Err(e) => {
                        // As the original: the rest of this robot's queue waits a step.
                        self.complaints.record(
                            datagram.from,
                            Complaint::BadActions,
                            &format!("robot {id}: {e}"),
                        );
                        break;
                    }
                };
                match self.faults.fate() {
                    Fate::Dropped => continue,
                    Fate::Late => link.late.push(actions),
                    Fate::OnTime => {
                        if let Err(e) = self.sim.apply_actions(*id, &actions) {
                            self.complaints.record(
                                datagram.from,
                                Complaint::RejectedActions,
                                &format!("robot {id}: {e}"),
                            );
                        }
                    }
                }
            }
        }
    }

    /// Stage 2: the log record of a RUNNING step.
    fn log_record(&mut self) -> Result<(), CliError> {
        if let Some(log) = self.log.as_mut() {
            if let Some(robots) = self.sim.log_robots() {
                log.record(self.sim.time(), &robots)?;
            }
        }
        Ok(())
    }

    /// Stage 3: registrations.
    fn check_in(&mut self) -> Result<(), CliError> {
        let mut handled = 0;
        while let Some(datagram) = self.receptionist.queue.pop_front() {
            handled += 1;
            if handled > MAX_REGISTRATIONS_PER_STEP {
                self.receptionist.queue.push_front(datagram);
                break;
            }
            if datagram.bytes.len() > MAX_MESSAGE {
                self.complaints.record(
                    datagram.from,
                    Complaint::OversizedRegistration,
                    &format!(
                        "registration of {} bytes (limit {MAX_MESSAGE})",
                        datagram.bytes.len()
                    ),
                );
                continue;
            }
            let registration = match Registration::parse(&datagram.bytes) {
                Ok(r) => r,
                Err(e) => {
                    self.complaints.record(
                        datagram.from,
                        Complaint::BadRegistration,
                        &format!("registration: {e}"),
                    );
                    continue;
                }
            };
            let was_init = self.sim.next_state() == SimState::Init;
            let outcome = self.sim.register(&registration);
            if was_init && self.sim.next_state() != SimState::Init {
                self.open_log()?;
            }
            self.answer_registration(datagram.from, outcome)?;
        }
        Ok(())
    }

    fn open_log(&mut self) -> Result<(), CliError> {
        if let (Some(path), None) = (&self.config.log, &self.log) {
            self.log = Some(LogFile::create(path, &self.sim)?);
        }
        Ok(())
    }

    fn answer_registration(
        &mut self,
        peer: SocketAddr,
        outcome: RegistrationOutcome,
    ) -> Result<(), CliError> {
        let token = Token(self.next_token);
        self.next_token += 1;
        let endpoint = Endpoint::ephemeral(self.config.bind, token, self.poll.registry())?;
        let reply = match &outcome {
            RegistrationOutcome::Refused(reason) => {
                self.complaints.record(
                    peer,
                    Complaint::RefusedRegistration,
                    &format!("registration refused: {reason:?}"),
                );
                frame(REPLY_REFUSED)
            }
            _ => frame(&reply_ok(self.sim.params(), self.sim.lab().beacons.len())),
        };
        if let Err(e) = endpoint.send(&reply, peer) {
            self.complaints
                .record(peer, Complaint::SendFailed, &format!("reply: {e}"));
        }
        match outcome {
            RegistrationOutcome::Robot(id) => {
                tracing::info!(%peer, id, "robot registered");
                self.tokens.insert(token, Owner::Robot(id));
                self.robots.insert(
                    id,
                    RobotLink {
                        peer,
                        endpoint,
                        answered: false,
                        late: Vec::new(),
                    },
                );
            }
            RegistrationOutcome::Viewer | RegistrationOutcome::Panel => {
                let is_panel = matches!(outcome, RegistrationOutcome::Panel);
                tracing::info!(%peer, is_panel, "viewer registered");
                self.tokens.insert(token, Owner::Viewer(self.viewers.len()));
                self.viewers.push(ViewerLink {
                    peer,
                    endpoint,
                    is_panel,
                });
            }
            RegistrationOutcome::Refused(_) => endpoint.close(self.poll.registry()),
        }
        Ok(())
    }

    /// Stage 4: viewer commands (and the automatic start). A `<Reset/>` the simulator accepts
    /// ends the stage: the viewers that would send more are gone ([`Server::reset_by_viewer`]).
    fn view_commands(&mut self) -> Result<(), CliError> {
        if self.autostart_pending {
            self.autostart_pending = false;
            self.autostarted = true;
            if let Some(n) = self.config.autostart {
                self.start_cause.get_or_insert(StartCause::Autostart(n));
            }
            self.sim.start();
        }
        for index in 0..self.viewers.len() {
            while let Some(datagram) = self.viewers[index].endpoint.queue.pop_front() {
                let link = &self.viewers[index];
                if datagram.from != link.peer {
                    self.complaints.record(
                        datagram.from,
                        Complaint::ForeignSender,
                        "datagram on a viewer's port from an address that did not register it",
                    );
                    continue;
                }
                if link.is_panel {
                    continue;
                }
                if datagram.bytes.len() > MAX_VIEW_COMMAND {
                    self.complaints.record(
                        datagram.from,
                        Complaint::BadViewCommand,
                        &format!(
                            "viewer command of {} bytes (limit {MAX_VIEW_COMMAND})",
                            datagram.bytes.len()
                        ),
                    );
                    continue;
                }
                let command = match ViewCommand::parse(&datagram.bytes) {
                    Ok(c) => c,
                    Err(e) => {
                        self.complaints.record(
                            datagram.from,
                            Complaint::BadViewCommand,
                            &format!("viewer command: {e}"),
                        );
                        continue;
                    }
                };
                match command {
                    ViewCommand::Start => {
                        self.start_cause.get_or_insert(StartCause::Viewer);
                        self.sim.start();
                    }
                    ViewCommand::Stop => self.sim.stop(),
                    ViewCommand::RemoveRobot(id) => self.sim.remove_robot(id),
                    ViewCommand::LabReq => {
                        let bytes = frame(&self.sim.lab().to_xml());
                        self.send_to_viewer(index, &bytes);
                    }
                    ViewCommand::GridReq => {
                        let bytes = frame(&self.sim.grid().to_xml());
                        self.send_to_viewer(index, &bytes);
                    }
                    ViewCommand::Reset => {
                        if self.sim.reset() {
                            return self.reset_by_viewer();
                        }
                        self.complaints.record(
                            datagram.from,
                            Complaint::BadViewCommand,
                            "viewer command <Reset/> exists from --compat 2026 on",
                        );
                    }
                }
            }
        }
        Ok(())
    }

    /// The server's part of a viewer's `<Reset/>` (`upstream-2026.md` §7.1), after
    /// [`Simulator::reset`]: the log closed with `</Log>`, `<Restart/>` to every viewer, then
    /// every viewer and robot forgotten (their sockets closed) and the run's start and end
    /// forgotten, so the next registration begins a new run. No new log is opened: the original
    /// asks for its name in a modal dialog, which headless never answers.
    fn reset_by_viewer(&mut self) -> Result<(), CliError> {
        if let Some(log) = self.log.take() {
            log.close()?;
            if let Some(path) = self.config.log.take() {
                announce_written(&path);
            }
        }
        let restart = frame(RESTART);
        for index in 0..self.viewers.len() {
            if !self.viewers[index].is_panel {
                self.send_to_viewer(index, &restart);
            }
        }
        self.viewers.clear();
        self.robots.clear();
        self.tokens.clear();
        self.autostart_pending = false;
        self.autostarted = false;
        self.start_cause = None;
        self.started = false;
        self.ended = None;
        report::tell(&format!(
            "{} reset by a viewer (<Reset/>): robots and viewers dropped, waiting for registrations",
            report::PREFIX
        ));
        Ok(())
    }

    fn send_to_viewer(&mut self, index: usize, bytes: &[u8]) {
        let link = &self.viewers[index];
        if let Err(e) = link.endpoint.send(bytes, link.peer) {
            self.complaints
                .record(link.peer, Complaint::SendFailed, &format!("to viewer: {e}"));
        }
    }

    /// Tells the start of the run, the first time the simulator is seen RUNNING.
    fn tell_start(&mut self) {
        if self.started || self.sim.state() != SimState::Running {
            return;
        }
        self.started = true;
        let robots: Vec<(u32, String)> = self
            .sim
            .robot_outcomes()
            .into_iter()
            .map(|r| (r.id, r.name))
            .collect();
        let cause = self.start_cause.unwrap_or(StartCause::Viewer);
        report::tell(&report::start_line(cause, &robots));
    }

    /// Writes `mapping.out` / `planning.out` (named on stderr the first time each is written).
    fn write_reference_files(&mut self) -> Result<(), CliError> {
        for (name, contents) in self.sim.take_reference_files() {
            let path = if self.config.output_dir == Path::new(".") {
                PathBuf::from(&name)
            } else {
                self.config.output_dir.join(&name)
            };
            write_file(&path, contents.as_bytes())?;
            if self.announced.insert(path.clone()) {
                announce_written(&path);
            }
        }
        Ok(())
    }

    /// Stage 6: Measures to every robot that is not removed.
    fn send_sensors(&mut self) {
        for (id, link) in self.robots.iter_mut() {
            if let Some(measures) = self.sim.measures(*id) {
                let bytes = frame(&measures.to_xml());
                if let Err(e) = link.endpoint.send(&bytes, link.peer) {
                    self.complaints.record(
                        link.peer,
                        Complaint::SendFailed,
                        &format!("measures: {e}"),
                    );
                }
                link.answered = false;
            }
        }
    }

    /// Stage 7: every robot's pose to every viewer.
    fn update_views(&mut self) {
        if self.viewers.iter().all(|v| v.is_panel) {
            return;
        }
        let datagrams: Vec<Vec<u8>> = self
            .sim
            .robot_views()
            .iter()
            .map(|view| frame(&view.to_xml()))
            .collect();
        for link in self.viewers.iter().filter(|v| !v.is_panel) {
            for bytes in &datagrams {
                if let Err(e) = link.endpoint.send(bytes, link.peer) {
                    self.complaints.record(
                        link.peer,
                        Complaint::SendFailed,
                        &format!("to viewer: {e}"),
                    );
                }
            }
        }
    }

    /// `--autostart N`: once N robots are registered, start in the next step, so each robot has
    /// seen a `Time="0"` Measures with Stop="On" first (`protocol.md` §1.3).
    fn schedule_autostart(&mut self) {
        if let Some(n) = self.config.autostart {
            if !self.autostarted
                && !self.autostart_pending
                && self.robots.len() >= n
                && self.sim.state() == SimState::Stopped
            {
                self.autostart_pending = true;
            }
        }
    }

    /// Ends the run: tells why and each robot's outcome, completes the log, writes the JSON
    /// outcome (each file named on stderr).
    fn end_run(&mut self, cause: EndCause) -> Result<RunOutcome, CliError> {
        let outcome = RunOutcome::from_sim(&self.sim, &self.lab_source, self.seed);
        for line in report::end_lines(cause, &outcome, self.sim.options().scoring, self.started) {
            report::tell(&line);
        }
        self.complaints.log_summary();
        if let Some(log) = self.log.take() {
            let robots = self.sim.final_log_robots();
            log.finish(self.sim.time(), &robots)?;
            if let Some(path) = &self.config.log {
                announce_written(path);
            }
        } else if let Some(path) = &self.config.log {
            report::tell(&report::no_log_line(path));
        }
        if let Some(path) = &self.config.json {
            let text = serde_json::to_string_pretty(&outcome)
                .map_err(|e| CliError::Usage(format!("cannot encode the outcome as JSON: {e}")))?;
            write_output(path, text.as_bytes())?;
        }
        Ok(outcome)
    }
}
