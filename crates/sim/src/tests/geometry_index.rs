//! The index answers every wall query exactly as the brute-force core does, bit for bit, in all
//! official labs (`physics.md` §4, §5, §8, §13): random poses, and poses snapped to the lattice of
//! wall faces and headings where the degenerate cases live. Every query kind: point distance and
//! the collision test, the IR sensor's walls (and the readings built on its estimate), free rays
//! above a height, beacon occlusion, and the lines of sight of the distance graph (a free
//! segment, one ending exactly on a wall corner, the robot's body to a tangent point).
use std::sync::OnceLock;

use ciberpath_proto::{Compat, Lab, Point};
use proptest::prelude::*;

use super::common;
use crate::cmath::{wrap1, PI};
use crate::geometry::{
    angle_to, distance, PointOps, Sight, SightLine, WallIndex, Walls, ROBOT_RADIUS,
};
use crate::kinematics::Pose;
use crate::rng::GlibcRand;
use crate::sensors::line::LineFloor;
use crate::sensors::{self, Latencies, Noise, SensorBank, World, DEFAULT_IR_ANGLES};

struct Indexed {
    lab: Lab,
    index: WallIndex,
}

impl Indexed {
    fn core(&self) -> &Walls {
        self.index.walls()
    }
}

fn labs() -> &'static Vec<Indexed> {
    static LABS: OnceLock<Vec<Indexed>> = OnceLock::new();
    LABS.get_or_init(|| {
        common::ALL_LABS
            .iter()
            .map(|path| {
                let lab = common::lab(path);
                let index = WallIndex::new(&lab);
                Indexed { lab, index }
            })
            .collect()
    })
}

/// Every query at robot pose (x, y, θ): collision, wall distance, the four IR sensors (their
/// rim points and axes as `cbIRSensor::update` computes them), a free ray, the beacons, and lines
/// of sight from the centre; `pick` chooses the wall corner a line of sight ends on.
fn check_pose(lab: &Indexed, x: f64, y: f64, theta: f64, free_dir: f64, pick: usize) {
    let (g, idx) = (lab.core(), &lab.index);
    let c = Point { x, y };
    let reference = g.wall_distance(c);
    assert_eq!(
        idx.wall_distance(c).to_bits(),
        reference.to_bits(),
        "wall distance at {c:?}"
    );
    assert_eq!(
        idx.wall_distance_below(c, 0.5),
        reference < 0.5,
        "collision at {c:?}"
    );
    for phi in DEFAULT_IR_ANGLES {
        let rim = phi + theta;
        let p = Point {
            x: x + 0.5 * rim.cos(),
            y: y + 0.5 * rim.sin(),
        };
        let psi = wrap1(theta + phi);
        let axis = Point {
            x: rim.cos(),
            y: rim.sin(),
        };
        let fast = idx.ir_walls(p, psi, axis);
        let slow = g.ir_walls(p, psi);
        assert_eq!(
            fast.to_bits(),
            slow.to_bits(),
            "IR at {p:?} ψ={psi}: {fast} vs {slow}"
        );
    }
    let d = Point {
        x: free_dir.cos(),
        y: free_dir.sin(),
    };
    for h in [None, Some(4.0), Some(5.0)] {
        let fast = idx.ray_distance(c, free_dir, d, h);
        let slow = g.ray_distance(c, free_dir, h);
        assert_eq!(
            fast.to_bits(),
            slow.to_bits(),
            "ray at {c:?} dir={free_dir} h={h:?}"
        );
    }
    for b in &lab.lab.beacons {
        let sight = SightLine::new(c, angle_to(c, b.position), b.position);
        assert_eq!(sight.length.to_bits(), distance(c, b.position).to_bits());
        let slow = g.ray_distance(c, sight.dir, Some(b.height));
        let expect = slow != -1.0 && slow < sight.length;
        assert_eq!(
            idx.ray_blocked(&sight, Some(b.height)),
            expect,
            "beacon {b:?} from {c:?}"
        );
    }
    check_lines_of_sight(lab, c, free_dir, pick);
}

/// The distance graph's queries from `c`: the end clearance, a free segment along `dir`, a
/// segment ending exactly on a wall corner, and the body's line to a tangent point of that
/// corner's circle.
fn check_lines_of_sight(lab: &Indexed, c: Point, dir: f64, pick: usize) {
    let (g, idx) = (lab.core(), &lab.index);
    let clearance = ROBOT_RADIUS * 0.999;
    assert_eq!(
        idx.wall_distance_below(c, clearance),
        g.wall_distance_below(c, clearance),
        "clearance at {c:?}"
    );
    let corner = g.corners[pick % g.corners.len()];
    let free_end = Point {
        x: c.x + (3.0 + 20.0 * (pick % 7) as f64 / 7.0) * dir.cos(),
        y: c.y + (3.0 + 20.0 * (pick % 7) as f64 / 7.0) * dir.sin(),
    };
    let to_corner = corner.minus(c);
    let r = ROBOT_RADIUS;
    let tangent_angle = (r / distance(c, corner)).acos();
    let tangent = corner.plus(
        c.minus(corner)
            .normalized()
            .rotated(if pick % 2 == 0 {
                tangent_angle
            } else {
                -tangent_angle
            })
            .scaled(r),
    );
    for end in [free_end, corner, tangent] {
        assert_eq!(
            idx.reachable(c, end),
            g.reachable(c, end),
            "line of sight {c:?} → {end:?}"
        );
        assert_eq!(
            idx.reachable_robot(c, end),
            g.reachable_robot(c, end),
            "body line {c:?} → {end:?}"
        );
    }
    // The corner's own bearing, with limits just short of, at and beyond it.
    let length = distance(c, corner);
    for limit in [length * (1.0 - 1e-12), length, length + 1e-9] {
        let sight = SightLine {
            length: limit,
            ..SightLine::new(c, crate::geometry::angle(to_corner), corner)
        };
        assert_eq!(
            idx.ray_blocked(&sight, None),
            g.ray_blocked(&sight, None),
            "towards corner {corner:?} from {c:?}, limit {limit}"
        );
    }
}

/// The IR readings of the sensor bank (cheap distances, exact only when the rounding could
/// depend on it) equal readings from the exact distances, with the same noise draws.
fn check_ir_readings(lab: &Indexed, x: f64, y: f64, theta: f64, seed: u32) {
    let world = World {
        walls: &lab.index,
        targets: &lab.lab.targets,
        beacons: &lab.lab.beacons,
        noise: Noise {
            compass: 0.03,
            beacon: 0.03,
            obstacle: 0.1,
            gps_lin: 0.0,
            gps_dir: 0.0,
            line_true_prob: 1.0,
        },
        aperture: PI,
        gps_offset: (0.0, 0.0),
        floor: &LineFloor::default(),
    };
    let pose = Pose { x, y, theta };
    // The default rim angles, and registration-style custom ones (degrees → radians).
    let custom = [90.0f64, -45.0, 170.0, 12.5].map(|deg| deg / 180.0 * PI);
    let angles = if seed % 2 == 0 {
        DEFAULT_IR_ANGLES
    } else {
        custom
    };
    let mut bank = SensorBank::new(Latencies::default(), lab.lab.beacons.len(), Compat::V2022);
    let mut rng = GlibcRand::new(seed);
    bank.update(pose, false, &angles, &[], &world, &mut rng);
    let mut exact_rng = GlibcRand::new(seed);
    let _compass = sensors::compass(theta, world.noise.compass, &mut exact_rng);
    for (i, &phi) in angles.iter().enumerate() {
        let d = sensors::ir_distance(pose, phi, &[], &world);
        let exact = sensors::ir_value(d, world.noise.obstacle, &mut exact_rng);
        assert_eq!(
            bank.ir_value(i).to_bits(),
            exact.to_bits(),
            "IR{i} at ({x}, {y}, {theta})"
        );
    }
}

fn lab_and_pose() -> impl Strategy<Value = (usize, f64, f64, f64, f64)> {
    let n = common::ALL_LABS.len();
    (0..n, 0.0..1.0f64, 0.0..1.0f64, -PI..PI, -PI..PI)
}

proptest! {
    // PROPTEST_CASES overrides the count for a deeper run.
    #![proptest_config(ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(3000),
        ..ProptestConfig::default()
    })]

    #[test]
    fn index_equals_brute_force_on_random_poses((k, fx, fy, theta, dir) in lab_and_pose()) {
        let lab = &labs()[k];
        let (x, y) = (fx * lab.lab.width, fy * lab.lab.height);
        check_pose(lab, x, y, theta, dir, (fy * 1e9) as usize);
        check_ir_readings(lab, x, y, theta, (fx * 1e9) as u32);
    }

    /// Poses on the 0.1 lattice (wall faces are at k ± 0.1, robots touch them at ±0.5) with
    /// headings on multiples of 15°, plus tiny offsets: the exact-decision and NaN paths.
    #[test]
    fn index_equals_brute_force_on_lattice_poses(
        k in 0..common::ALL_LABS.len(),
        ix in 0i32..=280,
        iy in 0i32..=140,
        heading in -12i32..=12,
        free in -12i32..=12,
        jitter in prop_oneof![Just(0.0), Just(1e-12), Just(-1e-12), Just(1e-9)],
    ) {
        let lab = &labs()[k];
        let x = f64::from(ix) * 0.1 * lab.lab.width / 28.0 + jitter;
        let y = f64::from(iy) * 0.1 * lab.lab.height / 14.0 - jitter;
        let theta = f64::from(heading) * PI / 12.0;
        let dir = f64::from(free) * PI / 12.0;
        check_pose(lab, x, y, theta, dir, (ix * 141 + iy) as usize);
        check_ir_readings(lab, x, y, theta, ix as u32 * 1000 + iy as u32);
    }
}

#[test]
fn all_official_labs_are_indexed() {
    assert_eq!(labs().len(), common::ALL_LABS.len());
    for lab in labs() {
        assert!(
            lab.core().edges.len() > 4,
            "{} has only the border",
            lab.lab.name
        );
    }
}
