//! The IR (obstacle) sensors (`physics.md` §5, `cbsensor.cpp:300-399`).
//!
//! Sensor i at rim angle φ: origin `p = c + 0.5·(cos(φ+θ), sin(φ+θ))`, axis `ψ = wrap1(θ + φ)`;
//! `d = min(rays ψ, ψ±π/6; corners within ±π/6; other robots)`; value
//! `rnd1((d > 0.01 ? 1/d : 100) + N(0, σ_o))`, unclamped.
//!
//! The wall distance is first taken from
//! [`WallIndex::ir_walls_estimate`](crate::geometry::WallIndex::ir_walls_estimate) (within
//! [`APPROX_ERROR`] of the exact value); when every distance that close gives the same rounded
//! reading for the drawn noise, that reading is the original's; otherwise the exact distance is
//! computed. `crate::tests::geometry_index` compares the readings with the exact path.
use ciberpath_proto::Point;

use super::World;
use crate::cmath::{angle_between, floor, rnd1, wrap1, PI_6};
use crate::geometry::{angle_to, distance, IrScratch, WallEstimate, APPROX_ERROR, ROBOT_RADIUS};
use crate::kinematics::{Pose, Trig};
use crate::rng::GlibcRand;

/// IR distances at or below this read as 100.
const IR_SATURATION_DISTANCE: f64 = 0.01;

/// The ideal distance of the IR sensor at rim angle `phi` (`cbIRSensor::update`,
/// `cbsensor.cpp:311-393`), before the 1/d conversion: exact.
#[cfg(test)]
pub fn ir_distance(pose: Pose, phi: f64, others: &[Point], world: &World<'_>) -> f64 {
    let (p, psi, axis) = ir_origin(pose, phi);
    let walls = world.walls.ir_walls(p, psi, axis);
    with_robots(walls, p, psi, others)
}

/// An IR sensor's rim point, axis angle ψ and axis unit vector.
#[derive(Debug, Clone, Copy)]
pub(super) struct IrOrigin {
    pub(super) p: Point,
    pub(super) psi: f64,
    pub(super) axis: Point,
}

/// Rim point, axis angle ψ and axis unit vector of the IR sensor at rim angle `phi`.
pub(super) fn ir_origin(pose: Pose, phi: f64) -> (Point, f64, Point) {
    let rim = phi + pose.theta;
    let axis = Point {
        x: rim.cos(),
        y: rim.sin(),
    };
    (rim_point(pose, axis), wrap1(pose.theta + phi), axis)
}

/// `(x + 0.5·cos, y + 0.5·sin)`: the rim point in the direction `axis`.
pub(super) fn rim_point(pose: Pose, axis: Point) -> Point {
    Point {
        x: pose.x + ROBOT_RADIUS * axis.x,
        y: pose.y + ROBOT_RADIUS * axis.y,
    }
}

/// The other robots part of the IR minimum, combined with the walls' minimum `min`.
fn with_robots(mut min: f64, p: Point, psi: f64, others: &[Point]) -> f64 {
    for &other in others {
        let dist = robot_in_cone_distance(p, psi, other);
        if dist != -1.0 && (min == -1.0 || dist < min) {
            min = dist;
        }
    }
    min
}

/// One IR reading: the draw and the value of `cbIRSensor::update`, with the wall distance first
/// taken from [`WallIndex::ir_walls_estimate`](crate::geometry::WallIndex::ir_walls_estimate).
/// The exact distance is computed only when the estimate's error bound could change the rounded
/// value; otherwise the value is provably the one the exact distance gives.
pub(super) fn ir_reading(
    origin: &IrOrigin,
    others: &[Point],
    world: &World<'_>,
    rng: &mut GlibcRand,
    scratch: &mut IrScratch,
) -> f64 {
    // The estimate draws no random numbers, so the noise may be drawn first.
    let noise = rng.normal(0.0, world.noise.obstacle);
    ir_reading_with_noise(origin, others, world, noise, scratch)
}

/// [`ir_reading`] with the noise already drawn.
fn ir_reading_with_noise(
    origin: &IrOrigin,
    others: &[Point],
    world: &World<'_>,
    noise: f64,
    scratch: &mut IrScratch,
) -> f64 {
    let IrOrigin { p, psi, axis } = *origin;
    let estimate = world.walls.ir_walls_estimate(p, psi, axis, scratch);
    finish_reading(origin, others, world, noise, estimate)
}

/// The reading from an estimate at the original's rim point: the estimate when provably the
/// same, else the exact distance.
fn finish_reading(
    origin: &IrOrigin,
    others: &[Point],
    world: &World<'_>,
    noise: f64,
    estimate: WallEstimate,
) -> f64 {
    let IrOrigin { p, psi, axis } = *origin;
    if !estimate.exact {
        let d = with_robots(estimate.value, p, psi, others);
        if let Some(value) = ir_value_if_certain(d, noise, APPROX_ERROR) {
            return value;
        }
    }
    let d = if estimate.exact {
        with_robots(estimate.value, p, psi, others)
    } else {
        let walls = world.walls.ir_walls(p, psi, axis);
        with_robots(walls, p, psi, others)
    };
    ir_value_from(d, noise)
}

/// An IR reading with no other robot around, first from a rim point rotated from the heading's
/// sin/cos instead of `cos(φ+θ)`, `sin(φ+θ)` (saving two libm calls). The rotated point is within
/// 1e-14 of the original's; when the estimate from it is clean (`WallEstimate::clean`) it is
/// within 2·[`APPROX_ERROR`] of the exact distance, and the reading is used when that cannot
/// change it. Otherwise the sensor is evaluated from the original's rim point.
#[allow(clippy::too_many_arguments)]
pub(super) fn ir_reading_rotated(
    pose: Pose,
    phi: f64,
    heading: Trig,
    sin_phi: f64,
    cos_phi: f64,
    world: &World<'_>,
    rng: &mut GlibcRand,
    scratch: &mut IrScratch,
) -> f64 {
    let axis = Point {
        x: heading.cos * cos_phi - heading.sin * sin_phi,
        y: heading.sin * cos_phi + heading.cos * sin_phi,
    };
    let p = rim_point(pose, axis);
    let psi = wrap1(pose.theta + phi);
    let estimate = world.walls.ir_walls_estimate(p, psi, axis, scratch);
    let noise = rng.normal(0.0, world.noise.obstacle);
    if estimate.clean && !estimate.exact {
        if let Some(value) = ir_value_if_certain(estimate.value, noise, 2.0 * APPROX_ERROR) {
            return value;
        }
    }
    let (p, psi, axis) = ir_origin(pose, phi);
    ir_reading_with_noise(&IrOrigin { p, psi, axis }, &[], world, noise, scratch)
}

/// The IR value of distance `d`, when every distance within `e` of `d` gives the same value;
/// `None` otherwise.
fn ir_value_if_certain(d: f64, noise: f64, e: f64) -> Option<f64> {
    if d < IR_SATURATION_DISTANCE - 2.0 * e {
        // Every candidate reads 100.
        return Some(ir_value_from(d, noise));
    }
    if !d.is_finite() || d <= IR_SATURATION_DISTANCE + 2.0 * e {
        return None;
    }
    // 1/d moves by at most e/(d(d−e)); the rounding argument 10(1/d + n) + 0.5 by ten times
    // that, plus a margin for the rounding of the operations themselves. `v` is computed exactly
    // as `rnd1(1/d + n)` computes its argument.
    let inv = 1.0 / d;
    let v = 10.0 * (inv + noise) + 0.5;
    // e/(d(d−e)) = e·inv²/(1 − e·inv) and e·inv < 1e-6 here, so 1% of slack covers it.
    let spread = 10.0 * e * inv * inv * 1.01 + 1e-9 * (1.0 + v.abs());
    let low = floor(v);
    let fraction = v - low;
    if fraction > spread && fraction < 1.0 - spread {
        Some(low / 10.0)
    } else {
        None
    }
}

/// The distance at which the IR cone at `p` along `psi` meets the disc of the robot centred at
/// `other`, or −1 (`cbsensor.cpp:349-392`).
pub fn robot_in_cone_distance(p: Point, psi: f64, other: Point) -> f64 {
    let phi = angle_to(p, other);
    let delta = angle_between(psi, phi);
    let big_d = distance(p, other);
    let margin = (ROBOT_RADIUS / big_d).asin();
    if delta > PI_6 + margin {
        -1.0
    } else if delta <= PI_6 {
        big_d - ROBOT_RADIUS
    } else {
        let psi_edge = delta - PI_6;
        let l2 = big_d * psi_edge.sin();
        big_d * psi_edge.cos() - (ROBOT_RADIUS * ROBOT_RADIUS - l2 * l2).sqrt()
    }
}

/// `cbIRSensor::update(distance)`: 1/d (100 at or below 0.01, or with no hit) plus noise, rounded
/// to 0.1.
#[cfg(test)]
pub fn ir_value(distance: f64, noise: f64, rng: &mut GlibcRand) -> f64 {
    ir_value_from(distance, rng.normal(0.0, noise))
}

/// The value for a distance and an already drawn noise.
fn ir_value_from(distance: f64, noise: f64) -> f64 {
    let ideal = if distance > IR_SATURATION_DISTANCE {
        1.0 / distance
    } else {
        100.0
    };
    rnd1(ideal + noise)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pt(x: f64, y: f64) -> Point {
        Point { x, y }
    }

    #[test]
    fn ir_value_saturates_and_rounds() {
        let mut rng = GlibcRand::new(1);
        assert_eq!(ir_value(1.8, 0.0, &mut rng), 0.6);
        assert_eq!(ir_value(0.01, 0.0, &mut rng), 100.0);
        assert_eq!(ir_value(-1.0, 0.0, &mut rng), 100.0);
        assert_eq!(ir_value(0.4, 0.0, &mut rng), 2.5);
    }

    #[test]
    fn robot_seen_in_the_cone() {
        // Straight ahead at 2: 2 − 0.5.
        assert_eq!(robot_in_cone_distance(pt(0.0, 0.0), 0.0, pt(2.0, 0.0)), 1.5);
        // Far outside the cone.
        assert_eq!(
            robot_in_cone_distance(pt(0.0, 0.0), 0.0, pt(0.0, 2.0)),
            -1.0
        );
        // Centre outside the cone by less than asin(0.5/D): the edge ray meets the disc.
        let a = PI_6 + 0.1;
        let d = robot_in_cone_distance(pt(0.0, 0.0), 0.0, pt(2.0 * a.cos(), 2.0 * a.sin()));
        let expect = 2.0 * 0.1f64.cos() - (0.25 - (2.0 * 0.1f64.sin()).powi(2)).sqrt();
        assert_eq!(d, expect);
    }
}
