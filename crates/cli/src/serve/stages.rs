//! The stages of one server cycle around [`Simulator::step`](ciberpath_sim::Simulator::step),
//! in the order of `physics.md` §2 (the module documentation of [`super`] lists them): the robots'
//! actions, the log record, the registrations, the viewer commands, the reference files, the
//! Measures and the viewers' robot poses, and the automatic start.
use std::net::SocketAddr;
use std::path::{Path, PathBuf};

use ciberpath_proto::{
    frame, reply_ok, Actions, Registration, ViewCommand, REPLY_REFUSED, RESTART,
};
use ciberpath_sim::{RegistrationOutcome, SimState};
use mio::Token;

use super::links::{Endpoint, RobotLink, ViewerLink, MAX_MESSAGE, MAX_VIEW_COMMAND};
use super::report::{self, StartCause};
use super::{Complaint, Fate, LogFile, Owner, Server, MAX_REGISTRATIONS_PER_STEP};
use crate::error::{announce_written, write_file, CliError};

impl Server {
    /// Stage 1: apply each robot's queued actions (late ones from the last step first).
    pub(super) fn robot_actions(&mut self) {
        for (id, link) in self.robots.iter_mut() {
            for actions in std::mem::take(&mut link.late) {
                match self.sim.apply_actions(*id, &actions) {
                    Ok(()) => {
                        if let Some(recording) = self.recording.as_mut() {
                            recording.applied(*id, &actions);
                        }
                    }
                    Err(e) => self.complaints.record(
                        link.peer,
                        Complaint::RejectedActions,
                        &e.to_string(),
                    ),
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
                    Fate::OnTime => match self.sim.apply_actions(*id, &actions) {
                        Ok(()) => {
                            if let Some(recording) = self.recording.as_mut() {
                                recording.applied(*id, &actions);
                            }
                        }
                        Err(e) => self.complaints.record(
                            datagram.from,
                            Complaint::RejectedActions,
                            &format!("robot {id}: {e}"),
                        ),
                    },
                }
            }
        }
    }

    /// Stage 2: the log record of a RUNNING step.
    pub(super) fn log_record(&mut self) -> Result<(), CliError> {
        if let Some(log) = self.log.as_mut() {
            if let Some(robots) = self.sim.log_robots() {
                log.record(self.sim.time(), &robots)?;
            }
        }
        Ok(())
    }

    /// Stage 3: registrations.
    pub(super) fn check_in(&mut self) -> Result<(), CliError> {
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
                if self.config.quiet {
                    tracing::debug!(%peer, id, "robot registered");
                } else {
                    tracing::info!(%peer, id, "robot registered");
                }
                if let Some(recording) = self.recording.as_mut() {
                    recording.registered(&self.sim, id);
                }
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
    pub(super) fn view_commands(&mut self) -> Result<(), CliError> {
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
    /// [`ciberpath_sim::Simulator::reset`]: the log closed with `</Log>`, `<Restart/>` to every
    /// viewer, then every viewer and robot forgotten (their sockets closed) and the run's start
    /// and end forgotten, so the next registration begins a new run. No new log is opened: the
    /// original asks for its name in a modal dialog, which headless never answers.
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
    pub(super) fn tell_start(&mut self) {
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
        self.tell(&report::start_line(cause, &robots));
    }

    /// Writes `mapping.out` / `planning.out` (named on stderr the first time each is written,
    /// unless the server is quiet: a bench's servers write one per run).
    pub(super) fn write_reference_files(&mut self) -> Result<(), CliError> {
        for (name, contents) in self.sim.take_reference_files() {
            let path = if self.config.output_dir == Path::new(".") {
                PathBuf::from(&name)
            } else {
                self.config.output_dir.join(&name)
            };
            write_file(&path, contents.as_bytes())?;
            if self.announced.insert(path.clone()) && !self.config.quiet {
                announce_written(&path);
            }
        }
        Ok(())
    }

    /// Stage 6: Measures to every robot that is not removed.
    pub(super) fn send_sensors(&mut self) {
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
    pub(super) fn update_views(&mut self) {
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
    pub(super) fn schedule_autostart(&mut self) {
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
}
