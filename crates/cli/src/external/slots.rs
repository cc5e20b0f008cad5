//! The addresses of concurrent external runs: each run holds its own loopback address
//! `127.0.0.(k+2)` on the CiberRato port 6000 while it lasts, so stock clients — port 6000
//! hard-coded, only the host given — run side by side without root (Linux routes all of
//! 127.0.0.0/8 to the loopback interface). When a slot's address is busy (another bench on the
//! same machine, e.g. shards run side by side), the run takes the first free one of
//! 127.0.0.2 … 127.0.0.254 instead. Where none can be bound (another system), the run gets a
//! free port on 127.0.0.1, and the bench says so once: agents must then take the port from
//! `{port}`.
use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

/// The CiberRato receptionist port stock clients expect.
pub const CIBERRATO_PORT: u16 = 6000;
/// Addresses 127.0.0.2 … 127.0.0.254.
const MOST_SLOTS: usize = 253;

/// The slots of one bench: `count` addresses, each held by at most one run at a time.
#[derive(Debug)]
pub struct Slots {
    free: Mutex<Vec<usize>>,
    fallback_told: AtomicBool,
}

/// A slot held by a run; given back on drop.
#[derive(Debug)]
pub struct Slot<'a> {
    slots: &'a Slots,
    index: usize,
}

impl Slots {
    /// Slots for `count` concurrent runs.
    pub fn new(count: usize) -> Slots {
        let count = count.clamp(1, MOST_SLOTS);
        Slots {
            free: Mutex::new((0..count).rev().collect()),
            fallback_told: AtomicBool::new(false),
        }
    }

    /// Takes the lowest free slot (a run per thread: there is always one).
    pub fn take(&self) -> Slot<'_> {
        let index = self
            .free
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
            .pop()
            .unwrap_or(MOST_SLOTS - 1);
        Slot { slots: self, index }
    }
}

/// The address of slot `index`: 127.0.0.(index + 2), port 6000.
fn loopback(index: usize) -> SocketAddr {
    let last = u8::try_from(index + 2).unwrap_or(254);
    SocketAddr::new(IpAddr::V4(Ipv4Addr::new(127, 0, 0, last)), CIBERRATO_PORT)
}

impl Slot<'_> {
    /// The loopback address of this slot, on port 6000.
    pub fn preferred(&self) -> SocketAddr {
        loopback(self.index)
    }

    /// The addresses to try serving this run on, in order: [`Slot::preferred`], then the other
    /// addresses of 127.0.0.2 … 127.0.0.254, then 127.0.0.1 port 0 (the server picks a free
    /// port). The caller binds each in turn until one binds: probing first and binding later
    /// would race with another bench binding the same address in between.
    pub fn candidates(&self) -> impl Iterator<Item = SocketAddr> + '_ {
        let preferred = self.preferred();
        std::iter::once(preferred)
            .chain(
                (0..MOST_SLOTS)
                    .map(loopback)
                    .filter(move |a| *a != preferred),
            )
            .chain(std::iter::once(SocketAddr::new(
                IpAddr::V4(Ipv4Addr::LOCALHOST),
                0,
            )))
    }

    /// Says once per bench that a run fell back to a free port on 127.0.0.1, with the error
    /// the preferred address gave.
    pub fn tell_fallback(&self, error: &dyn std::fmt::Display) {
        if !self.slots.fallback_told.swap(true, Ordering::SeqCst) {
            crate::serve::report::tell(&format!(
                "ciberpath bench: cannot bind {} ({error}) nor any other 127.0.0.x on port {CIBERRATO_PORT}; runs that cannot have \
                 their own loopback address on port {CIBERRATO_PORT} get a free port on \
                 127.0.0.1 instead: the agent must take it from {{port}}",
                self.preferred()
            ));
        }
    }
}

/// Whether `error` says the address is taken (or cannot be had here), so that the next
/// candidate address is worth trying: the server reports those as [`CliError::Bind`]
/// (`serve::startup::explain_bind_error`), every other socket error as `Net`.
///
/// [`CliError::Bind`]: crate::error::CliError::Bind
pub fn address_unavailable(error: &crate::error::CliError) -> bool {
    matches!(error, crate::error::CliError::Bind { .. })
}

impl Drop for Slot<'_> {
    fn drop(&mut self) {
        let mut free = self
            .slots
            .free
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        free.push(self.index);
        free.sort_unstable_by(|a, b| b.cmp(a));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::net::UdpSocket;

    #[test]
    fn slots_are_the_lowest_free_addresses_and_come_back() {
        let slots = Slots::new(2);
        let a = slots.take();
        let b = slots.take();
        assert_eq!(a.preferred().to_string(), "127.0.0.2:6000");
        assert_eq!(b.preferred().to_string(), "127.0.0.3:6000");
        drop(a);
        let c = slots.take();
        assert_eq!(c.preferred().to_string(), "127.0.0.2:6000");
    }

    #[test]
    fn a_busy_address_gives_way_to_a_free_one() {
        // Addresses no other test uses.
        let slots = Slots::new(1);
        let slot = Slot {
            slots: &slots,
            index: 150,
        };
        let Ok(_holder) = UdpSocket::bind(slot.preferred()) else {
            panic!("127.0.0.152:6000 is busy: this test needs it free");
        };
        let instead = slot
            .candidates()
            .find(|addr| UdpSocket::bind(addr).is_ok())
            .expect("a free loopback address");
        assert_ne!(instead, slot.preferred());
        assert_eq!(instead.port(), CIBERRATO_PORT);
        let all: Vec<SocketAddr> = slot.candidates().collect();
        assert_eq!(
            all.len(),
            MOST_SLOTS + 1,
            "each address once, then the fallback"
        );
        assert_eq!(all[0], slot.preferred());
        assert_eq!(all[MOST_SLOTS].to_string(), "127.0.0.1:0");
        assert!(!slots.fallback_told.load(Ordering::SeqCst));
    }
}
