//! Criterion benchmark "step": [`Simulator::begin_step`] + one `<Actions>` + [`Simulator::step`]
//! for one robot driving around the 14 × 7 maze `../shared/labs/rmi-2122/C2-lab.xml` with every
//! sensor on and the C2 noise (target: ≥ 500 000 steps/s on one core, i.e. ≤ 2 µs per step).
//!
//! The robot follows a trivial reactive rule on its own (noisy) front IR reading so that it keeps
//! moving, turning and touching walls.
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};

use ciberpath_proto::{
    Actions, Compat, Grid, Lab, Params, Registration, RequestedId, RobotRegistration,
};
use ciberpath_sim::{RegistrationOutcome, SimOptions, SimState, Simulator};

fn shared(path: &str) -> String {
    ciberpath_testdata::text(path)
}

fn running_simulator(compat: Compat) -> Simulator {
    let lab = Lab::parse(&shared("labs/rmi-2122/C2-lab.xml"), "C2-lab.xml").expect("C2 lab");
    let grid = Grid::parse(&shared("labs/rmi-2122/C2-grid.xml"), "C2-grid.xml").expect("C2 grid");
    let mut params = Params::default()
        .parse_over(&shared("labs/rmi-2122/C2-config.xml"), "C2-config.xml")
        .expect("C2 config");
    params.sim_time = 0; // untimed: the bench never reaches FINISHED
    params.gps = true;
    params.beacon_sensor = true;
    params.compass_sensor = true;
    params.compass_noise = 2.0;
    let options = SimOptions {
        compat,
        ..SimOptions::default()
    };
    let mut sim = Simulator::new(lab, grid, params, options).expect("simulator");
    let robot = Registration::Robot(RobotRegistration {
        id: RequestedId::Auto,
        name: Some("bench".into()),
        ir_angles: vec![],
    });
    assert_eq!(sim.register(&robot), RegistrationOutcome::Robot(1));
    sim.step();
    sim.start();
    sim.step();
    assert_eq!(sim.state(), SimState::Running);
    sim
}

fn bench_step(c: &mut Criterion) {
    // `step` at 2022 (the figure the README has always given), `step_2026` with the line
    // sensor's 7 draws and floor tests.
    for (name, compat) in [("step", Compat::V2022), ("step_2026", Compat::V2026)] {
        bench_step_at(c, name, compat);
    }
}

fn bench_step_at(c: &mut Criterion, name: &str, compat: Compat) {
    let mut sim = running_simulator(compat);
    let forward = Actions {
        left_motor: Some(0.15),
        right_motor: Some(0.14),
        ..Actions::default()
    };
    let turn = Actions {
        left_motor: Some(0.05),
        right_motor: Some(-0.05),
        ..Actions::default()
    };
    c.bench_function(name, |b| {
        b.iter(|| {
            let front = sim.ir_value(1, 0).unwrap_or(0.0);
            let actions = if front > 1.6 { &turn } else { &forward };
            sim.begin_step();
            let _ = sim.apply_actions(1, actions);
            sim.step();
            black_box(sim.time())
        })
    });
    let (x, y, _) = sim.true_pose(1).unwrap_or_default();
    eprintln!(
        "bench robot ended at ({x:.2}, {y:.2}) after {} cycles",
        sim.time()
    );
}

// The macro defines an undocumented `benches` function.
#[allow(missing_docs)]
mod group {
    use super::*;
    criterion_group!(benches, bench_step);
}
criterion_main!(group::benches);
