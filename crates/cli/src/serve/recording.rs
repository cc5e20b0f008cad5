//! `serve --record FILE.json [--agent-map FILE]`: the run of the first robot that registers,
//! recorded from the simulator's side ([`crate::record::Recorder`]) whatever the agent is, and
//! written when the run ends (or is interrupted), for `ciberpath render`.
//!
//! The agent's map file, when `--agent-map` names one, is the recording's belief map: it is read
//! again whenever its modification time or size changes (checked after every step), and once
//! more at the end, so the recording's final walls are the final file's. A map file that does not
//! exist (yet) is simply no belief.
use std::path::PathBuf;
use std::time::SystemTime;

use ciberpath_proto::Actions;
use ciberpath_sim::Simulator;

use crate::error::{write_output, CliError};
use crate::record::Recorder;

/// The recording under way.
#[derive(Debug)]
pub(super) struct ServeRecording {
    /// `--record FILE`.
    path: PathBuf,
    /// `--agent-map FILE`.
    agent_map: Option<PathBuf>,
    /// Once a robot has registered.
    recorder: Option<Recorder>,
    /// The recorded robot's actions applied in this step.
    received: Vec<Actions>,
    /// The map file's (modification time, size) when last read.
    map_stamp: Option<(SystemTime, u64)>,
}

impl ServeRecording {
    pub(super) fn new(path: PathBuf, agent_map: Option<PathBuf>) -> ServeRecording {
        ServeRecording {
            path,
            agent_map,
            recorder: None,
            received: Vec::new(),
            map_stamp: None,
        }
    }

    /// The robot being recorded, once there is one.
    pub(super) fn robot(&self) -> Option<u32> {
        self.recorder.as_ref().map(Recorder::robot)
    }

    /// After the registrations: the first robot registered is the one recorded.
    pub(super) fn registered(&mut self, sim: &Simulator, robot: u32) {
        if self.recorder.is_none() {
            self.recorder = Recorder::new(sim, robot);
        }
    }

    /// An action of `robot` applied in this step.
    pub(super) fn applied(&mut self, robot: u32, actions: &Actions) {
        if self.robot() == Some(robot) {
            self.received.push(actions.clone());
        }
    }

    /// After the step: the frame, and the map file if it changed.
    pub(super) fn stepped(&mut self, sim: &Simulator) {
        let Some(recorder) = self.recorder.as_mut() else {
            return;
        };
        recorder.observe(sim, &self.received);
        self.received.clear();
        self.read_map(sim.time(), false);
    }

    /// Reads the agent's map file into the belief map when it changed (or `always`).
    fn read_map(&mut self, t: u32, always: bool) {
        let (Some(file), Some(recorder)) = (&self.agent_map, self.recorder.as_mut()) else {
            return;
        };
        let Ok(meta) = std::fs::metadata(file) else {
            return;
        };
        let stamp = (
            meta.modified().unwrap_or(SystemTime::UNIX_EPOCH),
            meta.len(),
        );
        if !always && self.map_stamp == Some(stamp) {
            return;
        }
        // A file being rewritten may be read half-way: the next change reads it again, and the
        // end of the run reads it once more.
        if let Ok(bytes) = std::fs::read(file) {
            self.map_stamp = Some(stamp);
            recorder.map_text(t, &String::from_utf8_lossy(&bytes));
        }
    }

    /// The end of the run: the map file read a last time, the recording written (and named on
    /// stderr). Without any robot there is nothing to record, which is said instead.
    pub(super) fn finish(&mut self, sim: &Simulator) -> Result<(), CliError> {
        self.read_map(sim.time(), true);
        let Some(recorder) = self.recorder.take() else {
            super::report::tell(&format!(
                "{} no robot registered: no recording written to {}",
                super::report::PREFIX,
                self.path.display()
            ));
            return Ok(());
        };
        let recording = recorder.finish();
        let json = serde_json::to_string(&recording)
            .map_err(|e| CliError::Usage(format!("cannot encode the recording: {e}")))?;
        write_output(&self.path, json.as_bytes())
    }
}
