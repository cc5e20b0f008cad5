//! The server's sockets: the receptionist on the well-known port and one fresh ephemeral socket
//! per accepted client (`protocol.md` §1.1), each with a queue of datagrams read but not yet
//! processed, so that "the rest stays queued for the next step" can be honoured.
use std::collections::VecDeque;
use std::io::ErrorKind;
use std::net::{IpAddr, SocketAddr};

use mio::net::UdpSocket;
use mio::{Interest, Registry, Token};

use crate::error::CliError;

/// The largest datagram read; anything longer than the protocol's limits is rejected anyway.
pub const RECV_BUFFER: usize = 65_536;
/// Registrations and actions: the original reads at most 1023 bytes (`protocol.md` §1.2).
pub const MAX_MESSAGE: usize = 1023;
/// Viewer commands: at most 63 bytes.
pub const MAX_VIEW_COMMAND: usize = 63;

/// One datagram as received.
#[derive(Debug, Clone)]
pub struct Datagram {
    /// The bytes.
    pub bytes: Vec<u8>,
    /// The sender.
    pub from: SocketAddr,
}

/// A socket with its queue.
#[derive(Debug)]
pub struct Endpoint {
    /// The non-blocking socket.
    pub socket: UdpSocket,
    /// Read, not yet processed.
    pub queue: VecDeque<Datagram>,
}

impl Endpoint {
    /// Binds a socket on `addr` (no `SO_REUSEADDR`: a port in use is an error) and registers it.
    pub fn bind(addr: SocketAddr, token: Token, registry: &Registry) -> Result<Endpoint, CliError> {
        let std_socket = std::net::UdpSocket::bind(addr).map_err(|source| CliError::Net {
            action: format!("cannot bind UDP {addr}"),
            source,
        })?;
        std_socket
            .set_nonblocking(true)
            .map_err(|source| CliError::Net {
                action: format!("cannot make UDP {addr} non-blocking"),
                source,
            })?;
        let mut socket = UdpSocket::from_std(std_socket);
        registry
            .register(&mut socket, token, Interest::READABLE)
            .map_err(|source| CliError::Net {
                action: format!("cannot poll UDP {addr}"),
                source,
            })?;
        Ok(Endpoint {
            socket,
            queue: VecDeque::new(),
        })
    }

    /// A fresh socket on an ephemeral port of `ip`.
    pub fn ephemeral(ip: IpAddr, token: Token, registry: &Registry) -> Result<Endpoint, CliError> {
        Endpoint::bind(SocketAddr::new(ip, 0), token, registry)
    }

    /// The bound address.
    pub fn local_addr(&self) -> Option<SocketAddr> {
        self.socket.local_addr().ok()
    }

    /// Reads every datagram waiting on the socket into the queue. Returns whether the socket
    /// was read to its end (`false` when a receive error stopped the reading first).
    pub fn drain(&mut self, buffer: &mut [u8]) -> bool {
        loop {
            match self.socket.recv_from(buffer) {
                Ok((n, from)) => {
                    self.queue.push_back(Datagram {
                        bytes: buffer[..n].to_vec(),
                        from,
                    });
                }
                Err(e) if e.kind() == ErrorKind::WouldBlock => return true,
                // ICMP errors (e.g. a client that went away) surface here on some systems;
                // they concern an earlier send and say nothing about this socket.
                Err(e) if e.kind() == ErrorKind::ConnectionRefused => continue,
                Err(e) if e.kind() == ErrorKind::Interrupted => continue,
                Err(e) => {
                    tracing::warn!(error = %e, "receive failed");
                    return false;
                }
            }
        }
    }

    /// Sends one datagram; failures are returned for the caller to record.
    pub fn send(&self, bytes: &[u8], to: SocketAddr) -> std::io::Result<()> {
        self.socket.send_to(bytes, to).map(|_| ())
    }

    /// Unregisters the socket from the poll.
    pub fn close(mut self, registry: &Registry) {
        let _ = registry.deregister(&mut self.socket);
    }
}

/// An accepted robot.
#[derive(Debug)]
pub struct RobotLink {
    /// The address that registered; only its datagrams are accepted.
    pub peer: SocketAddr,
    /// The robot's own socket.
    pub endpoint: Endpoint,
    /// Actions that arrived since the last Measures (for `--sync`).
    pub answered: bool,
    /// Actions held back one step by fault injection.
    pub late: Vec<ciberpath_proto::Actions>,
}

/// An accepted viewer (or panel).
#[derive(Debug)]
pub struct ViewerLink {
    /// The address that registered.
    pub peer: SocketAddr,
    /// The viewer's own socket.
    pub endpoint: Endpoint,
    /// Panels are accepted but receive nothing and their commands have no effect (§2.4).
    pub is_panel: bool,
}
