//! The errors of this crate.
use crate::challenge_outputs::{LineLoopError, LineMapError, NoLoop, PlanningError};
use crate::simulator::RefusalReason;

/// What can go wrong when building or driving a simulator.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A sensor latency is too large to allocate its FIFO.
    #[error("{sensor} latency {latency} is larger than the supported {max} steps")]
    LatencyTooLarge {
        /// Parameter name.
        sensor: &'static str,
        /// The value given.
        latency: u32,
        /// The largest accepted value.
        max: u32,
    },
    /// Control scoring needs a loop from every grid position; the original exits when a robot
    /// starts from a position without one.
    #[error("grid position {slot}: {source}")]
    NoControlLoop {
        /// 1-based grid position.
        slot: usize,
        /// Why there is no loop.
        source: NoLoop,
    },
    /// Planning scoring cannot compute `planning.out` for this lab (the original aborts).
    #[error("planning reference: {0}")]
    Planning(#[from] PlanningError),
    /// Scoring 4 or 7 needs a line loop from every grid position; the original hangs on a
    /// dead end (headless) or exits.
    #[error("grid position {slot}: {source}")]
    NoLineLoop {
        /// 1-based grid position.
        slot: usize,
        /// Why there is no loop.
        source: LineLoopError,
    },
    /// Scoring 5 or 6 cannot compute its line `mapping.out` / `planning.out` from this grid
    /// position.
    #[error("grid position {slot}: line map: {source}")]
    LineMap {
        /// 1-based grid position.
        slot: usize,
        /// Why.
        source: LineMapError,
    },
    /// The scoring mode does not exist at the chosen compatibility level.
    #[error(
        "scoring {mode} exists only from --compat {since} on (the line challenges); \
         it cannot run at --compat {compat}"
    )]
    ScoringNeedsCompat {
        /// The mode asked for.
        mode: crate::ScoringMode,
        /// The oldest level that has it.
        since: ciberpath_proto::Compat,
        /// The level asked for.
        compat: ciberpath_proto::Compat,
    },
    /// The trace's robot was refused.
    #[error("the trace robot was refused: {0:?}")]
    TraceRefused(RefusalReason),
    /// Writing the trace failed.
    #[error("writing the trace: {0}")]
    Io(#[from] std::io::Error),
    /// An action was rejected.
    #[error(transparent)]
    Action(#[from] ActionError),
}

/// A rejected `<Actions>` datagram.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ActionError {
    /// No robot is registered with this id.
    #[error("no robot with id {0} is registered")]
    UnknownRobot(u32),
}
