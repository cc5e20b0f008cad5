//! What `ciberpath agent` reports at the end: how the run ended ([`Ending`]), the `--json`
//! summary ([`AgentSummary`]) and its final line (see "Cycles in the summary" in the parent
//! module for what the cycle fields count).
use std::path::PathBuf;

use serde::Serialize;

use super::Challenge;
use crate::human::maybe;

/// How the run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Ending {
    /// EndLed was seen in the Measures.
    EndLed,
    /// The simulator finished the run (both buttons Off) without EndLed.
    RunEnded,
    /// No datagram for the silence limit.
    SimulatorLost,
}

/// What `--json` writes (and what [`run`](super::run) returns on success). The cycle fields: see
/// "Cycles in the summary" in the parent module's documentation.
#[derive(Debug, Clone, Serialize)]
pub struct AgentSummary {
    /// EndLed was seen.
    pub success: bool,
    /// How the run ended.
    pub ending: Ending,
    /// One sentence about the ending.
    pub message: String,
    /// The simulator, `host:port` as given.
    pub simulator: String,
    /// The robot's per-robot simulator address (the Reply's source).
    pub robot_address: String,
    /// The robot id asked for.
    pub robot_id: u32,
    /// The challenge played.
    pub challenge: Challenge,
    /// The simulator's side: the Time of the Measures that showed EndLed (the cycle the simulator
    /// lit it, `serve --json`'s `end_led_cycle`), else of the last Measures.
    pub cycles: u32,
    /// The agent's side: the Time of the Measures in which it first saw the token.
    pub token_found_cycle: Option<u32>,
    /// The agent's side: the Time of the Measures after which the return path was proven.
    pub proven_cycle: Option<u32>,
    /// The agent's side: the Time of the Measures it answered with ReturningLed on (the
    /// simulator lights it in the next cycle).
    pub returning_cycle: Option<u32>,
    /// The agent's side: the Time of the Measures it answered with EndLed on; the simulator
    /// lights it in the next cycle, so this is normally `cycles − 1`.
    pub end_cycle: Option<u32>,
    /// The final mission state.
    pub final_state: String,
    /// Measures datagrams received (ticked or skipped).
    pub measures_received: u64,
    /// Measures skipped because a newer one was already queued (or older than one ticked).
    pub measures_skipped: u64,
    /// Datagrams that were not Measures.
    pub malformed_datagrams: u64,
    /// The map file.
    pub map_file: PathBuf,
    /// The path file.
    pub path_file: PathBuf,
    /// Both files were written at the end.
    pub files_written: bool,
}

impl AgentSummary {
    /// The line printed at the end of the run, e.g. `ciberpath agent: success: EndLed at cycle
    /// 1724 (token found at cycle 602, path proven at 1203, ReturningLed at 1290)`; for a failure
    /// the [`message`](AgentSummary::message).
    pub fn final_line(&self) -> String {
        if !self.success
            || matches!(
                self.challenge,
                Challenge::Control
                    | Challenge::Mapping
                    | Challenge::Touring
                    | Challenge::TourMapping
                    | Challenge::BeaconTourMapping
            )
        {
            return format!("ciberpath agent: {}", self.message);
        }
        format!(
            "ciberpath agent: success: EndLed at cycle {} (token found at cycle {}, path proven \
             at {}, ReturningLed at {})",
            self.cycles,
            maybe(self.token_found_cycle),
            maybe(self.proven_cycle),
            maybe(self.returning_cycle),
        )
    }
}
