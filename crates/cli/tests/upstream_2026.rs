//! Byte-exact against the 2026 upstream simulator (`../shared/golden/upstream-2026/README.md`):
//! `serve --compat 2026 --sync` on the pc-2425 C1 lab (diagonal walls, floor lines), with the
//! capture's parameters (CycleTime 20, the six noises 0, LineSensorTrueProb 1), driven over
//! loopback UDP by the scripted inputs B, sends the same bytes as the original for every
//! datagram: the Reply, both Measures of Time 0 (before and at Start) and cycles 1–300.
mod common;

use std::net::SocketAddr;
use std::path::Path;
use std::time::Duration;

use common::{shared, Client, ServeProcess};

/// How many times the exchange is tried: a loaded machine may hold the client back longer than
/// the 20 ms `--sync` waits for an answer, and the server then steps without it. An
/// implementation that is wrong differs in every attempt.
const ATTEMPTS: usize = 3;

/// One captured datagram: `Reply` or the Measures' Time, and its bytes (trailing NUL included).
#[derive(Debug, Clone, PartialEq)]
struct Datagram {
    label: String,
    bytes: Vec<u8>,
}

/// The bytes of a Python `bytes` repr `b'…'` (the escapes the capture uses).
fn unrepr(text: &str) -> Vec<u8> {
    let inner = text
        .strip_prefix("b'")
        .and_then(|t| t.strip_suffix('\''))
        .unwrap_or_else(|| panic!("not a bytes repr: {text}"));
    let mut out = Vec::new();
    let mut chars = inner.chars();
    while let Some(c) = chars.next() {
        if c != '\\' {
            let mut buf = [0u8; 4];
            out.extend_from_slice(c.encode_utf8(&mut buf).as_bytes());
            continue;
        }
        match chars.next() {
            Some('n') => out.push(b'\n'),
            Some('t') => out.push(b'\t'),
            Some('r') => out.push(b'\r'),
            Some('\\') => out.push(b'\\'),
            Some('\'') => out.push(b'\''),
            Some('"') => out.push(b'"'),
            Some('x') => {
                let hex: String = chars.by_ref().take(2).collect();
                out.push(u8::from_str_radix(&hex, 16).expect("two hex digits"));
            }
            other => panic!("unexpected escape {other:?} in {text}"),
        }
    }
    out
}

fn capture() -> Vec<Datagram> {
    let path = shared("golden/upstream-2026/real-pc2425-C1-inputsB-nonoise.txt");
    let text = std::fs::read_to_string(&path).expect("the capture");
    text.lines()
        .map(|line| {
            let (label, repr) = line.split_once(' ').expect("label and bytes");
            Datagram {
                label: label.to_string(),
                bytes: unrepr(repr),
            }
        })
        .collect()
}

/// Line k of inputs B: (left, right) for cycle k.
fn inputs() -> Vec<(f64, f64)> {
    let text =
        std::fs::read_to_string(shared("golden/upstream-2026/inputs-B.txt")).expect("the inputs");
    text.lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let mut numbers = l
                .split_whitespace()
                .map(|n| n.parse::<f64>().expect("number"));
            (
                numbers.next().expect("left"),
                numbers.next().expect("right"),
            )
        })
        .collect()
}

/// The capture's parameters: pc-2425's C1 config with CycleTime 20, the six noises 0 and
/// LineSensorTrueProb 1.
fn capture_params(dir: &Path) -> std::path::PathBuf {
    let mut text =
        std::fs::read_to_string(shared("labs/pc-2425/C1-config.xml")).expect("the C1 config");
    let set = |text: &mut String, name: &str, value: &str| {
        let key = format!("{name}=\"");
        let at = text
            .match_indices(&key)
            .find(|(i, _)| text[..*i].ends_with(char::is_whitespace))
            .unwrap_or_else(|| panic!("no {name}"))
            .0;
        let start = at + key.len();
        let end = start + text[start..].find('"').expect("closing quote");
        text.replace_range(start..end, value);
    };
    set(&mut text, "CycleTime", "20");
    for noise in [
        "MotorsNoise",
        "CompassNoise",
        "BeaconNoise",
        "ObstacleNoise",
        "GPSLinNoise",
        "GPSDirNoise",
    ] {
        set(&mut text, noise, "0");
    }
    let text = text.replacen("<Parameters ", "<Parameters LineSensorTrueProb=\"1\" ", 1);
    let path = dir.join("C1-config-nonoise.xml");
    std::fs::write(&path, text).expect("write the parameters");
    path
}

/// Our Reply with the Lab and Grid paths replaced as in the capture.
fn placeholders(reply: &[u8], lab: &Path, grid: &Path) -> Vec<u8> {
    String::from_utf8_lossy(reply)
        .replace(&format!("Lab=\"{}\"", lab.display()), "Lab=\"@LAB@\"")
        .replace(&format!("Grid=\"{}\"", grid.display()), "Grid=\"@GRID@\"")
        .into_bytes()
}

/// One exchange with a fresh server: every datagram, labelled like the capture's.
fn exchange(dir: &Path) -> Vec<Datagram> {
    let lab = shared("labs/pc-2425/C1-lab.xml");
    let grid = shared("labs/pc-2425/C1-grid.xml");
    let params = capture_params(dir);
    let server = ServeProcess::start(&[
        "--compat",
        "2026",
        "--sync",
        "--autostart",
        "1",
        "--lab",
        &lab.display().to_string(),
        "--grid",
        &grid.display().to_string(),
        "--param",
        &params.display().to_string(),
    ]);
    let mut client = Client::new();
    let registration = "<Robot Id=\"1\" Name=\"upstream\">\
        <IRSensor Id=\"0\" Angle=\"0.0\"/><IRSensor Id=\"1\" Angle=\"60.0\"/>\
        <IRSensor Id=\"2\" Angle=\"-60.0\"/><IRSensor Id=\"3\" Angle=\"180.0\"/></Robot>";
    client.send_to(registration.as_bytes(), server.addr);
    let (reply, from) = client
        .recv_within(Duration::from_secs(5))
        .expect("a Reply within 5 s");
    client.robot_addr = Some(from);
    let mut got = vec![Datagram {
        label: "Reply".into(),
        bytes: placeholders(&reply, &lab, &grid),
    }];
    let next = |client: &Client| -> Vec<u8> {
        let robot: SocketAddr = client.robot_addr.expect("registered");
        loop {
            let (bytes, from) = client
                .recv_within(Duration::from_secs(5))
                .expect("a Measures within 5 s");
            if from == robot {
                return bytes;
            }
        }
    };
    let label = |bytes: &[u8]| common::time_of(&String::from_utf8_lossy(bytes)).to_string();
    // Before the start: the Measures that differ from the one before, up to Start="On".
    loop {
        let bytes = next(&client);
        let started = String::from_utf8_lossy(&bytes).contains("Start=\"On\"");
        if got.last().map(|d| &d.bytes) != Some(&bytes) {
            got.push(Datagram {
                label: label(&bytes),
                bytes,
            });
        }
        if started {
            break;
        }
    }
    for (left, right) in inputs() {
        client.act(&format!(
            "<Actions LeftMotor=\"{left:?}\" RightMotor=\"{right:?}\"/>"
        ));
        let bytes = next(&client);
        got.push(Datagram {
            label: label(&bytes),
            bytes,
        });
    }
    drop(server);
    got
}

/// The first datagram that differs, as a readable message.
fn first_difference(got: &[Datagram], want: &[Datagram]) -> Option<String> {
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        if g != w {
            return Some(format!(
                "datagram {i} ({}) differs:\nours:     {:?}\nupstream: {:?}",
                w.label,
                String::from_utf8_lossy(&g.bytes),
                String::from_utf8_lossy(&w.bytes)
            ));
        }
    }
    (got.len() != want.len()).then(|| format!("{} datagrams, upstream {}", got.len(), want.len()))
}

#[test]
fn pc2425_c1_inputs_b_gives_the_upstream_bytes_for_every_datagram() {
    let want = capture();
    assert_eq!(
        want.len(),
        303,
        "Reply, two Measures of Time 0, cycles 1–300"
    );
    assert_eq!(inputs().len(), 300);
    let dir = tempfile::tempdir().expect("tmp");
    let mut difference = None;
    for _ in 0..ATTEMPTS {
        let got = exchange(dir.path());
        difference = first_difference(&got, &want);
        if difference.is_none() {
            break;
        }
    }
    if let Some(difference) = difference {
        panic!("{difference}");
    }
}
