//! The agent's UDP link to the simulator (`protocol.md` §1.1–1.6): resolving HOST:PORT, the
//! registration and its Reply from the per-robot port, then batches of queued datagrams from
//! that port only, and the Actions sent back.
use std::net::{IpAddr, Ipv4Addr, SocketAddr, ToSocketAddrs, UdpSocket};
use std::time::{Duration, Instant};

use ciberpath_agent::AgentConfig;
use ciberpath_proto::{
    latin1, Measures, Registration, Reply, ReplyParams, RequestedId, RobotRegistration,
};

use super::AgentOptions;
use crate::error::CliError;

/// How often an unanswered registration is sent again while waiting for the Reply.
const REGISTRATION_RESEND: Duration = Duration::from_millis(250);

/// Largest datagram read (the original builds Measures in 16 KiB, `protocol.md` §1.2).
const MAX_DATAGRAM: usize = 65536;

/// The first IPv4 address of `host:port` (the protocol is IPv4, `protocol.md` §1.1).
fn resolve(host: &str, port: u16) -> Result<SocketAddr, CliError> {
    let addrs = (host, port)
        .to_socket_addrs()
        .map_err(|e| CliError::Usage(format!("-h {host}: cannot resolve the host: {e}")))?;
    addrs
        .into_iter()
        .find(SocketAddr::is_ipv4)
        .ok_or_else(|| CliError::Usage(format!("-h {host}: no IPv4 address")))
}

/// The socket, and where the robot's traffic goes.
pub(super) struct Link {
    socket: UdpSocket,
    /// The per-robot port: the Reply's source.
    pub(super) robot: SocketAddr,
    buffer: Vec<u8>,
}

/// Registers and waits for the Reply (`protocol.md` §1.4).
pub(super) fn register(
    options: &AgentOptions,
    config: &AgentConfig,
    simulator: &str,
) -> Result<(Link, ReplyParams), CliError> {
    let server = resolve(&options.host, options.port)?;
    let local: IpAddr = if server.ip().is_loopback() {
        Ipv4Addr::LOCALHOST.into()
    } else {
        Ipv4Addr::UNSPECIFIED.into()
    };
    let net = |action: String| move |source| CliError::Net { action, source };
    let socket = UdpSocket::bind((local, 0)).map_err(net(format!("cannot bind UDP {local}:0")))?;
    let registration = Registration::Robot(RobotRegistration {
        id: if options.position == 0 {
            RequestedId::Auto
        } else {
            RequestedId::Slot(options.position)
        },
        name: Some(options.name.clone()),
        ir_angles: (0u32..).zip(config.ir_angles_deg).collect(),
    });
    let registration = latin1(&registration.to_xml());
    let send_registration = || {
        socket
            .send_to(&registration, server)
            .map(|_| ())
            .map_err(net(format!("cannot send the registration to {simulator}")))
    };
    send_registration()?;
    let mut buffer = vec![0u8; MAX_DATAGRAM];
    let deadline = Instant::now() + options.reply_timeout;
    // A simulator started a moment before the agent (`serve … &` then `agent`) may not listen
    // yet: the registration is sent again every REGISTRATION_RESEND until a Reply comes. Only for
    // an explicit position: a second copy of it is refused as a duplicate (after the first was
    // accepted), while a second `Id="0"` would register a second robot.
    let resend = options.position != 0;
    let mut next_send = Instant::now() + REGISTRATION_RESEND;
    let no_answer = || CliError::Net {
        action: format!("no simulator answered at {simulator}"),
        source: std::io::Error::new(
            std::io::ErrorKind::TimedOut,
            format!(
                "no Reply within {:.1} s to the registration",
                options.reply_timeout.as_secs_f64()
            ),
        ),
    };
    loop {
        let now = Instant::now();
        if now >= deadline {
            return Err(no_answer());
        }
        if resend && now >= next_send {
            send_registration()?;
            next_send = now + REGISTRATION_RESEND;
        }
        let wake = if resend {
            deadline.min(next_send)
        } else {
            deadline
        };
        socket
            .set_read_timeout(Some(
                wake.saturating_duration_since(now)
                    .max(Duration::from_millis(1)),
            ))
            .map_err(net("cannot set a socket timeout".into()))?;
        let (n, from) = match socket.recv_from(&mut buffer) {
            Ok(received) => received,
            Err(e) if is_timeout(&e) || e.kind() == std::io::ErrorKind::Interrupted => continue,
            // ICMP port unreachable, where the OS reports it: nothing listens there (yet).
            Err(e) if is_refused(&e) && resend => continue,
            Err(e) if is_refused(&e) => return Err(no_answer()),
            Err(source) => {
                return Err(CliError::Net {
                    action: format!("waiting for the Reply from {simulator}"),
                    source,
                })
            }
        };
        let Some(bytes) = buffer.get(..n) else {
            continue;
        };
        match Reply::parse(bytes) {
            Ok(Reply::Ok(params)) => {
                tracing::info!(%from, id = options.position, "registered");
                return Ok((
                    Link {
                        socket,
                        robot: from,
                        buffer,
                    },
                    params,
                ));
            }
            Ok(Reply::Refused) => {
                return Err(CliError::Mission(format!(
                    "the simulator at {simulator} refused robot {} {:?} (the id is taken, \
                     beyond the grid's positions, or the grid is full)",
                    options.position, options.name
                )))
            }
            Err(e) => tracing::warn!(%from, "not a Reply, ignored: {e}"),
        }
    }
}

fn is_timeout(e: &std::io::Error) -> bool {
    matches!(
        e.kind(),
        std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
    )
}

fn is_refused(e: &std::io::Error) -> bool {
    matches!(
        e.kind(),
        std::io::ErrorKind::ConnectionRefused | std::io::ErrorKind::ConnectionReset
    )
}

/// The newest usable Measures of what was queued, and the counts.
#[derive(Debug, Default)]
pub(super) struct Batch {
    /// The newest Measures of the batch.
    pub(super) newest: Option<Measures>,
    /// Measures datagrams in the batch.
    pub(super) measures: u64,
    /// Datagrams that were not Measures.
    pub(super) malformed: u64,
}

impl Link {
    /// Waits up to `silence` for a datagram from the robot's port, then drains the queue.
    /// `None` when nothing came.
    pub(super) fn next_batch(&mut self, silence: Duration) -> Result<Option<Batch>, CliError> {
        let deadline = Instant::now() + silence;
        let mut batch = Batch::default();
        let mut got_any = false;
        loop {
            let now = Instant::now();
            if !got_any && now >= deadline {
                return Ok(None);
            }
            let result = if got_any {
                self.socket.recv_from(&mut self.buffer)
            } else {
                self.set_timeout(Some(deadline - now))?;
                self.socket.recv_from(&mut self.buffer)
            };
            match result {
                Ok((n, from)) => {
                    if from != self.robot {
                        tracing::debug!(%from, "datagram from another address, ignored");
                        continue;
                    }
                    if !got_any {
                        got_any = true;
                        self.set_nonblocking(true)?;
                    }
                    let bytes = self.buffer.get(..n).unwrap_or_default();
                    match Measures::parse(bytes) {
                        Ok(m) => {
                            batch.measures += 1;
                            batch.newest = Some(m);
                        }
                        Err(e) => {
                            batch.malformed += 1;
                            tracing::warn!("malformed datagram skipped: {e}");
                        }
                    }
                }
                Err(e) if got_any && e.kind() == std::io::ErrorKind::WouldBlock => {
                    self.set_nonblocking(false)?;
                    return Ok(Some(batch));
                }
                Err(e)
                    if is_timeout(&e)
                        || is_refused(&e)
                        || e.kind() == std::io::ErrorKind::Interrupted =>
                {
                    continue
                }
                Err(source) => {
                    return Err(CliError::Net {
                        action: format!("receiving from {}", self.robot),
                        source,
                    })
                }
            }
        }
    }

    pub(super) fn set_timeout(&self, timeout: Option<Duration>) -> Result<(), CliError> {
        self.socket
            .set_read_timeout(timeout.map(|t| t.max(Duration::from_millis(1))))
            .map_err(|source| CliError::Net {
                action: "cannot set a socket timeout".into(),
                source,
            })
    }

    pub(super) fn set_nonblocking(&self, on: bool) -> Result<(), CliError> {
        self.socket
            .set_nonblocking(on)
            .map_err(|source| CliError::Net {
                action: "cannot switch the socket mode".into(),
                source,
            })
    }

    pub(super) fn send(&self, text: &str) -> Result<(), CliError> {
        match self.socket.send_to(&latin1(text), self.robot) {
            Ok(_) => Ok(()),
            // A refused send means the simulator's port closed: the silence timer will tell.
            Err(e) if is_refused(&e) || is_timeout(&e) => Ok(()),
            Err(source) => Err(CliError::Net {
                action: format!("cannot send the actions to {}", self.robot),
                source,
            }),
        }
    }
}
