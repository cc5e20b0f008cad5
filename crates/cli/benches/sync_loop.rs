//! The UDP `--sync` loop: a minimal client that answers every Measures at once, against the real
//! server on loopback. One iteration = one full cycle (Measures out, Actions back, one step).
#![allow(missing_docs)] // criterion_group! generates undocumented functions
use std::net::UdpSocket;
use std::time::{Duration, Instant};

use ciberpath::scenario::ScenarioFiles;
use ciberpath::serve::{ServeConfig, Server};
use ciberpath_sim::SimOptions;
use criterion::{criterion_group, criterion_main, Criterion, Throughput};

fn recv_text(socket: &UdpSocket, buf: &mut [u8]) -> String {
    let (n, _) = socket.recv_from(buf).expect("a datagram");
    String::from_utf8_lossy(&buf[..n]).into_owned()
}

fn sync_loop(c: &mut Criterion) {
    let mut scenario = ScenarioFiles::default().load().expect("default maze");
    scenario.params.sim_time = 0; // untimed: the run never ends during the benchmark
    let config = ServeConfig {
        port: 0,
        sync: true,
        autostart: Some(1),
        ..ServeConfig::default()
    };
    let server = Server::new(scenario, SimOptions::default(), config).expect("server");
    let addr = server.local_addr().expect("bound");
    std::thread::spawn(move || server.run());

    let client = UdpSocket::bind("127.0.0.1:0").expect("client");
    client
        .set_read_timeout(Some(Duration::from_secs(5)))
        .expect("timeout");
    client
        .send_to(br#"<Robot Id="1" Name="bench"/>"#, addr)
        .expect("register");
    let mut buf = vec![0u8; 65536];
    let (_, robot_port) = client.recv_from(&mut buf).expect("reply");
    // Wait for the run to start.
    while !recv_text(&client, &mut buf).contains("Time=\"1\"") {}
    let action = br#"<Actions LeftMotor="0.1" RightMotor="-0.1"/>"#;
    client.send_to(action, robot_port).expect("act");

    let mut group = c.benchmark_group("serve_sync");
    group.throughput(Throughput::Elements(1));
    group.bench_function("udp_cycle", |b| {
        b.iter_custom(|iters| {
            let start = Instant::now();
            for _ in 0..iters {
                let _ = client.recv_from(&mut buf).expect("measures");
                client.send_to(action, robot_port).expect("act");
            }
            start.elapsed()
        })
    });
    group.finish();
}

criterion_group!(benches, sync_loop);
criterion_main!(benches);
