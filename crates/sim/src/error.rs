//! The errors of this crate.
use crate::challenge_outputs::{NoLoop, PlanningError};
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
