//! The robot's sensors and their update in the fixed order Collision, Ground, Compass,
//! IRSensor0..3, GPS, LineSensor (2026 only), Beacon0..B−1 (`physics.md` §5–§11, `cbsensor.cpp`,
//! `cbrobot.cpp:50-89`; `upstream-2026.md` §2.1).
//!
//! Random draws per update, in this order (`physics.md` §12, `upstream-2026.md` §2.2): compass 1,
//! each IR 1, GPS 3 (x, y, direction), the line sensor 7 uniforms when the robot has one
//! ([`line`]), each beacon 1 unless a wall hides it. They happen whether or not the sensor is
//! enabled, requested or noisy.
//!
//! Formulas (σ's in the units of [`Noise`]):
//!
//! * Compass: `rnd(wrap1(θ + N(0, σ_c))·180/π)` (degrees).
//! * IR i at rim angle φ: origin `p = c + 0.5·(cos(φ+θ), sin(φ+θ))`, axis `ψ = wrap1(θ + φ)`;
//!   `d = min(rays ψ, ψ±π/6; corners within ±π/6; other robots)`;
//!   value `rnd1((d > 0.01 ? 1/d : 100) + N(0, σ_o))`, unclamped.
//! * GPS: `rnd1(x + N(0, σ_l) + offset_x)`, same for y, `rnd(θ·180/π + N(0, σ_d))` wrapped into
//!   [−180, 180] with loops.
//! * Beacon: bearing Δ = wrap1(angle(c → b) − θ); hidden if the ray from c towards b meets a wall
//!   at least as high as the beacon before it (no draw); else `v = wrap1(Δ + N(0, σ_b))`, visible
//!   iff |v| ≤ aperture, value `rnd(v·180/π)`.
//!
//!
//! The IR sensors are in [`ir`], the beacon sensors in [`beacon`], the line sensor in [`line`];
//! the compass, ground and GPS, a few lines each, are here.
mod beacon;
mod ir;
pub(crate) mod line;

use ciberpath_proto::{Beacon, Compat, LineReading, Point, Target};

use beacon::beacon_update;
pub use beacon::BeaconMeasure;
#[cfg(test)]
pub(crate) use ir::{ir_distance, ir_value};
use ir::{ir_origin, ir_reading, ir_reading_rotated, rim_point, IrOrigin};
use line::{LineFloor, LineSensor};

use crate::cmath::{degrees, rnd, rnd1, wrap1, PI, PI_3};
use crate::geometry::{distance, IrScratch, WallIndex, ROBOT_RADIUS};
use crate::kinematics::{Pose, Trig};
use crate::latency::Latency;
use crate::rng::GlibcRand;

/// Number of IR sensors.
pub const NUM_IR_SENSORS: usize = 4;
/// Default rim angles of the IR sensors: 0, +60°, −60°, 180° (`cbrobot.h:43`).
pub const DEFAULT_IR_ANGLES: [f64; NUM_IR_SENSORS] = [0.0, PI_3, -PI_3, PI];

/// The noise standard deviations in the units the sensor code uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Noise {
    /// Compass σ in radians (`CompassNoise·π/180`).
    pub compass: f64,
    /// Beacon σ in radians (`BeaconNoise·π/180`).
    pub beacon: f64,
    /// IR σ on the 1/d scale.
    pub obstacle: f64,
    /// GPS position σ in lab units.
    pub gps_lin: f64,
    /// GPS direction σ in degrees.
    pub gps_dir: f64,
    /// `LineSensorTrueProb`: the probability that a line-sensor element reports the truth.
    pub line_true_prob: f64,
}

/// A GPS reading (x, y include the constant offsets; degrees is never sent).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GpsValue {
    /// X.
    pub x: f64,
    /// Y.
    pub y: f64,
    /// Direction in degrees.
    pub degrees: f64,
}

/// What the sensors read from the world.
#[derive(Debug, Clone, Copy)]
pub(crate) struct World<'a> {
    /// The walls, indexed.
    pub walls: &'a WallIndex,
    /// Targets (ground sensor).
    pub targets: &'a [Target],
    /// Beacons.
    pub beacons: &'a [Beacon],
    /// Noise levels.
    pub noise: Noise,
    /// Beacon half-aperture in radians.
    pub aperture: f64,
    /// GPS offsets (x, y).
    pub gps_offset: (f64, f64),
    /// What the line sensor tests against.
    pub floor: &'a LineFloor,
}

/// One robot's sensors: their latency FIFOs and the persistent beacon measures.
#[derive(Debug, Clone)]
pub struct SensorBank {
    /// Collision flag FIFO.
    pub collision: Latency<bool>,
    /// Ground FIFO.
    pub ground: Latency<i32>,
    /// Compass (degrees) FIFO.
    pub compass: Latency<f64>,
    /// IR value FIFOs.
    pub ir: [Latency<f64>; NUM_IR_SENSORS],
    /// GPS FIFO (latency always 0).
    pub gps: Latency<GpsValue>,
    /// The line sensor, at the levels that have one ([`LineSensor::at`]).
    pub line: Option<LineSensor>,
    /// Beacon FIFOs, one per beacon the lab had when the robot registered.
    pub beacons: Vec<Latency<BeaconMeasure>>,
    /// The beacon sensors' persistent measure structs.
    beacon_state: Vec<BeaconMeasure>,
    /// Working memory of the IR queries.
    scratch: IrScratch,
    /// sin/cos of the heading computed in the last update (reused by the next motion step).
    pub heading_trig: Option<Trig>,
    /// (bits, sin, cos) of each IR rim angle, computed once.
    rim_trig: [(u64, f64, f64); NUM_IR_SENSORS],
}

/// Latencies in steps, per sensor class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Latencies {
    /// Collision.
    pub collision: usize,
    /// Ground.
    pub ground: usize,
    /// Compass.
    pub compass: usize,
    /// IR.
    pub obstacle: usize,
    /// Beacons.
    pub beacon: usize,
}

impl SensorBank {
    /// Sensors for a robot in a lab with `n_beacons` beacons, at the level `compat`.
    pub fn new(latencies: Latencies, n_beacons: usize, compat: Compat) -> SensorBank {
        SensorBank {
            collision: Latency::new(latencies.collision),
            ground: Latency::new(latencies.ground),
            compass: Latency::new(latencies.compass),
            ir: std::array::from_fn(|_| Latency::new(latencies.obstacle)),
            gps: Latency::new(0),
            line: LineSensor::at(compat),
            beacons: (0..n_beacons)
                .map(|_| Latency::new(latencies.beacon))
                .collect(),
            beacon_state: vec![BeaconMeasure::default(); n_beacons],
            scratch: IrScratch::default(),
            heading_trig: None,
            rim_trig: [(u64::MAX, 0.0, 0.0); NUM_IR_SENSORS],
        }
    }

    /// Reported collision (empty: false).
    pub fn collision_value(&self) -> bool {
        self.collision.read().unwrap_or(false)
    }

    /// Reported ground (empty: −1).
    pub fn ground_value(&self) -> i32 {
        self.ground.read().unwrap_or(-1)
    }

    /// Reported compass degrees (empty: 0).
    pub fn compass_value(&self) -> f64 {
        self.compass.read().unwrap_or(0.0)
    }

    /// Reported IR value (empty: 0).
    pub fn ir_value(&self, i: usize) -> f64 {
        self.ir[i].read().unwrap_or(0.0)
    }

    /// Reported GPS (empty: 0, 0, 0).
    pub fn gps_value(&self) -> GpsValue {
        self.gps.read().unwrap_or_default()
    }

    /// Reported line sensor, `None` at a level without one.
    pub fn line_value(&self) -> Option<LineReading> {
        self.line.as_ref().map(LineSensor::value)
    }

    /// Reported beacon `b` (empty: not visible).
    pub fn beacon_value(&self, b: usize) -> BeaconMeasure {
        self.beacons[b].read().unwrap_or_default()
    }

    /// `cbRobot::updateSensors`: updates every sensor in the fixed order.
    ///
    /// `collided` is the robot's collision flag; `others` are the centres of the other robots
    /// that are not REMOVED, in slot order.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn update(
        &mut self,
        pose: Pose,
        collided: bool,
        ir_angles: &[f64; NUM_IR_SENSORS],
        others: &[Point],
        world: &World<'_>,
        rng: &mut GlibcRand,
    ) {
        let center = Point {
            x: pose.x,
            y: pose.y,
        };
        self.collision.push(collided);
        self.ground.push(ground(world.targets, center));
        self.compass
            .push(compass(pose.theta, world.noise.compass, rng));
        // sin/cos of the heading: exact, shared with the next motion step.
        let theta = pose.theta;
        let trig = Trig {
            angle_bits: theta.to_bits(),
            sin: theta.sin(),
            cos: theta.cos(),
        };
        self.heading_trig = Some(trig);
        for (i, (fifo, &phi)) in self.ir.iter_mut().zip(ir_angles).enumerate() {
            let reading = if (phi + theta).to_bits() == theta.to_bits() {
                // The rim angle is the heading itself: its sin/cos are `trig`.
                let axis = Point {
                    x: trig.cos,
                    y: trig.sin,
                };
                let origin = IrOrigin {
                    p: rim_point(pose, axis),
                    psi: wrap1(theta + phi),
                    axis,
                };
                ir_reading(&origin, others, world, rng, &mut self.scratch)
            } else if others.is_empty() && phi.abs() <= 4.0 * PI {
                if self.rim_trig[i].0 != phi.to_bits() {
                    self.rim_trig[i] = (phi.to_bits(), phi.sin(), phi.cos());
                }
                let (_, sin_phi, cos_phi) = self.rim_trig[i];
                ir_reading_rotated(
                    pose,
                    phi,
                    trig,
                    sin_phi,
                    cos_phi,
                    world,
                    rng,
                    &mut self.scratch,
                )
            } else {
                let (p, psi, axis) = ir_origin(pose, phi);
                let origin = IrOrigin { p, psi, axis };
                ir_reading(&origin, others, world, rng, &mut self.scratch)
            };
            fifo.push(reading);
        }
        self.gps.push(gps(pose, world, rng));
        if let Some(line) = &mut self.line {
            line.update(pose, world.floor, world.noise.line_true_prob, rng);
        }
        for (b, fifo) in self.beacons.iter_mut().enumerate() {
            if let Some(beacon) = world.beacons.get(b) {
                beacon_update(&mut self.beacon_state[b], pose, beacon, world, rng);
            }
            fifo.push(self.beacon_state[b]);
        }
    }
}

/// `cbGroundSensor::update`: the last target containing the robot with margin 0.5, or −1.
pub fn ground(targets: &[Target], center: Point) -> i32 {
    let mut value = -1;
    for (i, t) in targets.iter().enumerate() {
        if target_contains(t, center) {
            value = i as i32;
        }
    }
    value
}

/// `cbTarget::contains(p, ROBOT_RADIUS)`: |c − p| ≤ radius − 0.5.
pub fn target_contains(target: &Target, p: Point) -> bool {
    let reach = target.radius - ROBOT_RADIUS;
    let (dx, dy) = (target.position.x - p.x, target.position.y - p.y);
    let s = dx * dx + dy * dy;
    // Clearly inside or outside on the squares (the rounded square root is monotonic and moves
    // far less than the relative 1e-12); the original's comparison otherwise.
    if reach > 0.0 && s < reach * reach * (1.0 - 1e-12) {
        true
    } else if reach >= 0.0 && s > reach * reach * (1.0 + 1e-12) {
        false
    } else {
        distance(target.position, p) <= reach
    }
}

/// `cbCompassSensor::update`: noisy heading in whole degrees.
pub fn compass(theta: f64, noise_rad: f64, rng: &mut GlibcRand) -> f64 {
    let value = wrap1(theta + rng.normal(0.0, noise_rad));
    rnd(degrees(value))
}

/// `cbGPSSensor::update`.
pub fn gps(pose: Pose, world: &World<'_>, rng: &mut GlibcRand) -> GpsValue {
    let x = pose.x + rng.normal(0.0, world.noise.gps_lin) + world.gps_offset.0;
    let y = pose.y + rng.normal(0.0, world.noise.gps_lin) + world.gps_offset.1;
    let d = degrees(pose.theta) + rng.normal(0.0, world.noise.gps_dir) + 0.0;
    let mut deg = rnd(d);
    while deg > 180.0 {
        deg -= 360.0;
    }
    while deg < -180.0 {
        deg += 360.0;
    }
    GpsValue {
        x: rnd1(x),
        y: rnd1(y),
        degrees: deg,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pt(x: f64, y: f64) -> Point {
        Point { x, y }
    }

    #[test]
    fn ground_takes_the_last_containing_target() {
        let t = |x: f64| Target {
            position: pt(x, 0.0),
            radius: 1.0,
        };
        let targets = [t(0.0), t(0.2), t(5.0)];
        assert_eq!(ground(&targets, pt(0.1, 0.0)), 1);
        assert_eq!(ground(&targets, pt(0.6, 0.0)), 1);
        assert_eq!(ground(&targets, pt(0.71, 0.0)), -1);
        assert_eq!(ground(&[], pt(0.0, 0.0)), -1);
    }

    #[test]
    fn target_containment_matches_the_square_root_comparison() {
        let t = Target {
            position: pt(3.0, 11.0),
            radius: 1.0,
        };
        let mut x = 0.1f64;
        for _ in 0..20_000 {
            x = (x * 7717.3).sin();
            let p = pt(3.0 + 0.6 * x, 11.0 + 0.6 * (x * 31.0).cos());
            assert_eq!(
                target_contains(&t, p),
                distance(t.position, p) <= 0.5,
                "{p:?}"
            );
        }
        assert!(target_contains(&t, pt(3.5, 11.0)));
        assert!(target_contains(
            &Target {
                position: pt(0.0, 0.0),
                radius: 0.5
            },
            pt(0.0, 0.0)
        ));
        assert!(!target_contains(
            &Target {
                position: pt(0.0, 0.0),
                radius: 0.4
            },
            pt(0.0, 0.0)
        ));
    }

    #[test]
    fn compass_rounds_to_whole_degrees() {
        let mut rng = GlibcRand::new(1);
        assert_eq!(compass(0.5f64.to_radians(), 0.0, &mut rng), 1.0);
        assert_eq!(compass(-0.5f64.to_radians(), 0.0, &mut rng), 0.0);
        assert_eq!(compass(PI, 0.0, &mut rng), 180.0);
    }
}
