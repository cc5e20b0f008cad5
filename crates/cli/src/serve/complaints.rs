//! Bad input from the network is logged once per (sender, kind of problem), then only counted,
//! so a flood of garbage cannot flood the log either. The server never stops for bad input
//! (STYLE.md habit 5: lenient with the network).
use std::collections::BTreeMap;
use std::net::SocketAddr;

/// What was wrong with a datagram.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Complaint {
    /// A registration that did not parse.
    BadRegistration,
    /// A registration datagram over 1023 bytes (the original truncates and fails to parse).
    OversizedRegistration,
    /// A registration the simulator refused (taken, unknown or invalid id, grid full).
    RefusedRegistration,
    /// An action datagram that did not parse.
    BadActions,
    /// An action datagram over 1023 bytes.
    OversizedActions,
    /// Actions the simulator rejected (e.g. a sensor request over the limit).
    RejectedActions,
    /// A datagram on a robot's or viewer's port from an address that did not register there.
    ForeignSender,
    /// A viewer command that did not parse or was over 63 bytes.
    BadViewCommand,
    /// A datagram could not be sent.
    SendFailed,
}

/// The tally of complaints.
#[derive(Debug, Default)]
pub struct Complaints {
    seen: BTreeMap<(SocketAddr, Complaint), u64>,
}

impl Complaints {
    /// Records one complaint; logs it (with `detail`) the first time this sender has this problem.
    pub fn record(&mut self, from: SocketAddr, kind: Complaint, detail: &str) {
        let count = self.seen.entry((from, kind)).or_insert(0);
        *count += 1;
        if *count == 1 {
            tracing::warn!(%from, ?kind, "{detail} (dropped; further ones from this sender are counted, not logged)");
        }
    }

    /// How many complaints of `kind` were recorded, from all senders.
    pub fn count(&self, kind: Complaint) -> u64 {
        self.seen
            .iter()
            .filter(|((_, k), _)| *k == kind)
            .map(|(_, n)| n)
            .sum()
    }

    /// Logs a one-line summary of everything recorded.
    pub fn log_summary(&self) {
        for ((from, kind), n) in &self.seen {
            if *n > 1 {
                tracing::info!(%from, ?kind, count = n, "bad datagrams dropped in total");
            }
        }
    }
}
