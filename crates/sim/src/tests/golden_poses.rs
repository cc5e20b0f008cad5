//! Noise-free sensor values at fixed poses (`../shared/golden/poses-*.txt`, `physics.md` §18),
//! and the §18 sample table.
use ciberpath_proto::cfmt::{d, f, g};
use ciberpath_proto::{Params, Registration, RequestedId, RobotRegistration};

use super::common;
use crate::geometry::{WallIndex, Walls};
use crate::{noiseless, RegistrationOutcome, SimOptions, Simulator};

/// A stopped simulator with robot 1 registered, every sensor sent, no noise, GPS offsets 0.
fn simulator(lab: &str, mut params: Params) -> Simulator {
    params.gps = true;
    params.beacon_sensor = true;
    params.compass_sensor = true;
    let mut sim = match Simulator::new(
        common::lab(lab),
        common::grid("rmi-2122/C2-grid.xml"),
        noiseless(params),
        SimOptions::default(),
    ) {
        Ok(sim) => sim,
        Err(e) => panic!("{e}"),
    };
    let robot = Registration::Robot(RobotRegistration {
        id: RequestedId::Slot(1),
        name: Some("poses".into()),
        ir_angles: vec![],
    });
    assert_eq!(sim.register(&robot), RegistrationOutcome::Robot(1));
    sim.set_gps_offset(0.0, 0.0);
    sim
}

/// Parses `pose=(x,y,deg)` at the start of a golden line.
fn pose_of(line: &str) -> (f64, f64, f64) {
    let inner = line
        .strip_prefix("pose=(")
        .and_then(|rest| rest.split_once(')'))
        .map(|(inner, _)| inner);
    let numbers: Vec<f64> = inner
        .map(|s| s.split(',').filter_map(|v| v.parse().ok()).collect())
        .unwrap_or_default();
    assert_eq!(numbers.len(), 3, "bad golden line {line:?}");
    (numbers[0], numbers[1], numbers[2])
}

/// The golden line for the robot at `(x, y, deg)`.
fn line_at(sim: &mut Simulator, geometry: &Walls, pose: (f64, f64, f64)) -> String {
    let (x, y, deg) = pose;
    assert!(sim.place_robot(1, x, y, (deg * std::f64::consts::PI) / 180.0));
    sim.begin_step();
    sim.step();
    let r = sim.robot(1).expect("robot 1");
    let s = &r.sensors;
    let p = ciberpath_proto::Point { x, y };
    let wall = geometry.wall_distance(p);
    let index = WallIndex::new(sim.lab());
    assert_eq!(index.wall_distance(p).to_bits(), wall.to_bits());
    let ir: Vec<String> = (0..4).map(|i| g(s.ir_value(i))).collect();
    let gps = s.gps_value();
    let mut line = format!(
        "pose=({},{},{}) wallDist={} compass={} ir={} gps={},{},{} ground={}",
        g(x),
        g(y),
        g(deg),
        f(wall),
        g(s.compass_value()),
        ir.join(","),
        g(gps.x),
        g(gps.y),
        g(gps.degrees),
        d(i64::from(s.ground_value()))
    );
    for b in 0..s.beacons.len() {
        let m = s.beacon_value(b);
        line.push_str(&format!(
            " b{b}={}",
            if m.visible { g(m.degrees) } else { "NV".into() }
        ));
    }
    line
}

fn check_file(lab: &str, golden: &str, params: Params) {
    let mut sim = simulator(lab, params);
    let geometry = Walls::new(sim.lab());
    let text = common::shared(golden);
    let mut n = 0;
    for want in text.lines().filter(|l| !l.trim().is_empty()) {
        let got = line_at(&mut sim, &geometry, pose_of(want));
        assert_eq!(got, want);
        n += 1;
    }
    assert!(n >= 5, "{golden} has only {n} poses");
}

#[test]
fn poses_c2_without_noise() {
    check_file(
        "rmi-2122/C2-lab.xml",
        "golden/poses-C2-nonoise.txt",
        common::params("rmi-2122/C2-config.xml"),
    );
}

#[test]
fn poses_c5_beacon_heights_with_aperture_pi() {
    let mut params = common::params("rmi-2122/C5-config.xml");
    params.beacon_aperture = std::f64::consts::PI;
    check_file(
        "rmi-2122/C5-lab.xml",
        "golden/poses-C5-nonoise-aperturePi.txt",
        params,
    );
}

/// `physics.md` §18 sample table: (pose, IR front/left/right/back).
#[test]
fn physics_sample_table() {
    let table: [((f64, f64, f64), [f64; 4]); 6] = [
        ((3.0, 11.0, 0.0), [0.6, 2.1, 2.1, 0.6]),
        ((3.0, 11.0, 90.0), [2.5, 1.3, 1.3, 2.5]),
        ((9.0, 11.0, 0.0), [2.5, 1.3, 1.3, 0.6]),
        ((9.4, 11.0, 0.0), [100.0, 3.5, 3.5, 0.6]),
        ((27.0, 1.0, 0.0), [2.0, 1.2, 1.8, 0.6]),
        ((3.0, 11.4, 0.0), [0.4, 14.9, 1.2, 1.0]),
    ];
    let mut sim = simulator(
        "rmi-2122/C2-lab.xml",
        common::params("rmi-2122/C2-config.xml"),
    );
    for ((x, y, deg), ir) in table {
        assert!(sim.place_robot(1, x, y, deg.to_radians()));
        sim.begin_step();
        sim.step();
        let m = sim.measures(1).expect("measures");
        let got: Vec<f64> = m.ir.iter().map(|r| r.value).collect();
        assert_eq!(got, ir.to_vec(), "pose ({x}, {y}, {deg}°)");
        if (x, y) == (3.0, 11.0) && deg == 0.0 {
            assert_eq!(m.ground, Some(0));
        }
    }
}
