//! The line sensor's place in the draw order (`upstream-2026.md` §2.2): a seeded trace with
//! every noise on and `LineSensorTrueProb` 0.5, against a replica of the generator that predicts
//! each step's compass, GPS and line readings from the draws in their order (motors 2 normals,
//! compass 1, IR 4, GPS 3, line 7 uniforms; no beacon in the lab). At 2022 the same replica
//! without the 7 uniforms predicts the same sensors: no extra draws.
use ciberpath_proto::{Compat, Grid, Lab, Params};

use crate::cmath::{degrees, rnd, rnd1, wrap1, PI};
use crate::rng::GlibcRand;
use crate::trace::run_trace;

/// A lab with one floor line, y ∈ [9.9, 10.1], under the robot's start (5, 10, 0°), and no
/// beacon (so no draw depends on occlusion).
const LAB: &str = r#"<Lab Name="line" Width="28" Height="14">
    <Target X="25" Y="7" Radius="1"/>
    <Wall Height="0">
        <Corner X="2" Y="9.9"/><Corner X="8" Y="9.9"/><Corner X="8" Y="10.1"/><Corner X="2" Y="10.1"/>
    </Wall>
</Lab>"#;
const GRID: &str = r#"<Grid><Position X="5" Y="10" Dir="0"/></Grid>"#;
const SEED: u32 = 4242;
const CYCLES: usize = 60;

fn params() -> Params {
    Params {
        motors_noise: 1.5,
        compass_noise: 5.0,
        obstacle_noise: 0.1,
        gps_lin_noise: 0.5,
        gps_dir_noise: 3.0,
        gps: true,
        line_sensor_true_prob: 0.5,
        ..Params::default()
    }
}

/// The trace lines: the robot stands still (inputs 0), so its pose and the line's truth stay.
fn trace(compat: Compat) -> Vec<String> {
    let lab = Lab::parse(LAB, "line lab").expect("lab");
    let grid = Grid::parse(GRID, "grid").expect("grid");
    let mut out = Vec::new();
    let inputs = vec![(0.0, 0.0); CYCLES];
    run_trace(lab, grid, params(), &inputs, SEED, compat, &mut out).expect("trace runs");
    String::from_utf8(out)
        .expect("utf-8")
        .lines()
        .map(str::to_string)
        .collect()
}

fn field<'a>(line: &'a str, name: &str) -> Option<&'a str> {
    line.split(' ')
        .find_map(|f| f.strip_prefix(name)?.strip_prefix('='))
}

/// What the replica predicts for one step: "compass gps line" as the trace prints them.
fn predict(
    rng: &mut GlibcRand,
    p: &Params,
    compat: Compat,
    offsets: (f64, f64),
) -> (String, String, Option<String>) {
    rng.normal(0.0, 1.0); // right motor
    rng.normal(0.0, 1.0); // left motor
    let compass = rnd(degrees(wrap1(
        rng.normal(0.0, p.compass_noise * PI / 180.0),
    )));
    for _ in 0..4 {
        rng.normal(0.0, p.obstacle_noise);
    }
    let x = rnd1(5.0 + rng.normal(0.0, p.gps_lin_noise) + offsets.0);
    let y = rnd1(10.0 + rng.normal(0.0, p.gps_lin_noise) + offsets.1);
    let mut dir = rnd(rng.normal(0.0, p.gps_dir_noise));
    if dir > 180.0 {
        dir -= 360.0;
    }
    let line = (compat == Compat::V2026).then(|| {
        let truth = "0011100";
        truth
            .chars()
            .map(|t| {
                let keep = rng.uniform(0.0, 1.0) < p.line_sensor_true_prob;
                match (t, keep) {
                    ('1', true) | ('0', false) => '1',
                    _ => '0',
                }
            })
            .collect()
    });
    let g = ciberpath_proto::cfmt::g;
    (g(compass), format!("{},{},{}", g(x), g(y), g(dir)), line)
}

fn check(compat: Compat) {
    let lines = trace(compat);
    assert_eq!(lines.len(), CYCLES);
    let p = params();
    // The GPS offsets: the first two draws of an unseeded generator.
    let mut startup = GlibcRand::default();
    let offsets = (startup.uniform(0.0, 1000.0), startup.uniform(0.0, 1000.0));
    let mut replica = GlibcRand::new(SEED);
    let mut flipped = 0;
    for (t, line) in lines.iter().enumerate() {
        let (compass, gps, bits) = predict(&mut replica, &p, compat, offsets);
        assert!(
            line.contains("pos=(5.000000000,10.000000000,0.000000)"),
            "{line}"
        );
        assert_eq!(
            field(line, "compass"),
            Some(compass.as_str()),
            "cycle {}",
            t + 1
        );
        assert_eq!(field(line, "gps"), Some(gps.as_str()), "cycle {}", t + 1);
        assert_eq!(field(line, "line"), bits.as_deref(), "cycle {}", t + 1);
        flipped += usize::from(field(line, "line").is_some_and(|b| b != "0011100"));
    }
    if compat == Compat::V2026 {
        assert!(
            flipped > CYCLES / 2,
            "with p = 0.5 most readings have a flipped bit"
        );
    }
}

#[test]
fn the_seven_uniforms_come_right_after_the_gps_at_2026() {
    check(Compat::V2026);
}

#[test]
fn there_are_no_line_draws_at_2022() {
    check(Compat::V2022);
}

/// The floor test with its box shortcut answers as [`Lab::is_inside`] everywhere on the official
/// line labs (diagonals included), and the true reading at (5, 10, 0°) on rmi-2223 C1 is the
/// upstream's `0011100` (`upstream-2026.md` §6.2).
#[test]
fn the_floor_test_is_the_labs_inside_test_on_the_line_labs() {
    use crate::kinematics::Pose;
    use crate::sensors::line::LineFloor;
    for path in [
        "rmi-2223/C1-lab.xml",
        "rmi-2324/C1-lab.xml",
        "pc-2425/C1-lab.xml",
    ] {
        let text = super::common::shared(&format!("labs/{path}"));
        let lab = Lab::parse_at(&text, path, Compat::V2026).expect("a 2026 lab");
        let floor = LineFloor::new(&lab);
        let mut inside = 0;
        for i in 0..=280 * 4 {
            for j in 0..=140 * 4 {
                // A 0.025 grid, offset so points also fall on the lines' edges (0.1 multiples).
                let p = ciberpath_proto::Point {
                    x: f64::from(i) * 0.025,
                    y: f64::from(j) * 0.025,
                };
                assert_eq!(floor.is_inside(p), lab.is_inside(p), "{path} at {p:?}");
                inside += usize::from(lab.is_inside(p));
            }
        }
        assert!(inside > 1000, "{path}: the lines cover some of the floor");
    }
    let text = super::common::shared("labs/rmi-2223/C1-lab.xml");
    let lab = Lab::parse_at(&text, "rmi-2223 C1", Compat::V2026).expect("a 2026 lab");
    let reading = LineFloor::new(&lab).true_reading(Pose {
        x: 5.0,
        y: 10.0,
        theta: 0.0,
    });
    assert_eq!(reading.value_text(), "0011100");
}
