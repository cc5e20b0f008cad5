//! The scripted 200-cycle C2 runs of `../shared/golden/trace-*.txt`, reproduced line for line
//! (`physics.md` §18). To re-bless, never edit the golden files: they come from the original
//! simulator's sources.
mod common;

use ciberpath_proto::Compat;
use ciberpath_sim::{noiseless, run_trace};

/// The script of the golden README: (left, right) for cycles 1–200.
fn script() -> Vec<(f64, f64)> {
    (1..=200)
        .map(|t| match t {
            1..=80 => (0.1, 0.1),
            81..=110 => (-0.05, 0.05),
            111..=150 => (0.15, 0.15),
            _ => (0.15, -0.15),
        })
        .collect()
}

fn trace(params: ciberpath_proto::Params, seed: u32) -> String {
    let mut out = Vec::new();
    let result = run_trace(
        common::lab("rmi-2122/C2-lab.xml"),
        common::grid("rmi-2122/C2-grid.xml"),
        params,
        &script(),
        seed,
        Compat::V2022,
        &mut out,
    );
    if let Err(e) = result {
        panic!("trace failed: {e}");
    }
    String::from_utf8_lossy(&out).into_owned()
}

fn assert_same_lines(got: &str, golden: &str) {
    let (got, want): (Vec<_>, Vec<_>) = (got.lines().collect(), golden.lines().collect());
    for (i, (g, w)) in got.iter().zip(&want).enumerate() {
        assert_eq!(g, w, "first difference at line {}", i + 1);
    }
    assert_eq!(got.len(), want.len(), "number of lines");
}

#[test]
fn trace_c2_without_noise() {
    let params = noiseless(common::params("rmi-2122/C2-config.xml"));
    let got = trace(params, 1);
    assert_same_lines(&got, &common::shared("golden/trace-C2-nonoise.txt"));
}

#[test]
fn trace_c2_seed_12345() {
    // C2-config noise as the golden README states it: motors 1.5 %, compass 2°, beacon 2°,
    // IR 0.1, GPS 0.
    let mut params = common::params("rmi-2122/C2-config.xml");
    params.motors_noise = 1.5;
    params.compass_noise = 2.0;
    params.beacon_noise = 2.0;
    params.obstacle_noise = 0.1;
    params.gps_lin_noise = 0.0;
    params.gps_dir_noise = 0.0;
    let got = trace(params, 12345);
    assert_same_lines(&got, &common::shared("golden/trace-C2-seed12345.txt"));
}
