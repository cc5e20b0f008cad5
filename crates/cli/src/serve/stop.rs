//! Stopping a running server from another thread: `main` installs a Ctrl-C handler that calls
//! [`StopHandle::stop`]; the flag is read by the server's loop, and the [`Waker`] registered in
//! its socket poll wakes it at once instead of at the next cycle.
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use mio::Waker;

/// Stops a [`Server::run`](super::Server::run) from another thread (`main` calls it on Ctrl-C): the server wakes at
/// once, ends the run as interrupted (telling each robot's outcome, completing `--log` and
/// `--json`) and returns.
#[derive(Debug, Clone)]
pub struct StopHandle {
    requested: Arc<AtomicBool>,
    waker: Arc<Waker>,
}

impl StopHandle {
    /// A handle that wakes `waker` (registered in the server's poll) when stopped.
    pub(super) fn new(waker: Waker) -> StopHandle {
        StopHandle {
            requested: Arc::new(AtomicBool::new(false)),
            waker: Arc::new(waker),
        }
    }

    /// Asks the server to stop; returns `false` if it had been asked already.
    pub fn stop(&self) -> bool {
        let first = !self.requested.swap(true, Ordering::SeqCst);
        // A failed wake only delays the stop to the next poll timeout (at most one cycle).
        let _ = self.waker.wake();
        first
    }

    pub(super) fn requested(&self) -> bool {
        self.requested.load(Ordering::SeqCst)
    }
}
