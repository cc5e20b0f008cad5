//! The beacon sensors (`physics.md` §8, `cbsensor.cpp:207-280`): one per beacon, measured from
//! the robot's centre.
//!
//! Bearing Δ = wrap1(angle(c → b) − θ); hidden if the ray from c towards b meets a wall at least
//! as high as the beacon before it (no draw); else `v = wrap1(Δ + N(0, σ_b))`, visible iff
//! |v| ≤ aperture, value `rnd(v·180/π)`.
use ciberpath_proto::{Beacon, Point};

use super::World;
use crate::cmath::{rnd, wrap1, PI};
use crate::geometry::{angle_to, SightLine};
use crate::kinematics::Pose;
use crate::rng::GlibcRand;

/// A beacon reading: the `beaconMeasure` struct of the original.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BeaconMeasure {
    /// Visible (not hidden and inside the aperture).
    pub visible: bool,
    /// Degrees relative to the heading; the last visible value is kept while not visible.
    pub degrees: f64,
}

/// `cbBeaconSensor::update` for one beacon, updating its persistent measure.
pub fn beacon_update(
    measure: &mut BeaconMeasure,
    pose: Pose,
    beacon: &Beacon,
    world: &World<'_>,
    rng: &mut GlibcRand,
) {
    let center = Point {
        x: pose.x,
        y: pose.y,
    };
    // `angle(c → b)` is computed once; `|c − b|` is the length of the sight line (the squares
    // of opposite differences are equal).
    let sight = SightLine::new(center, angle_to(center, beacon.position), beacon.position);
    let delta = wrap1(sight.dir - pose.theta);
    let hidden = world.walls.ray_blocked(&sight, Some(beacon.height));
    if hidden {
        measure.visible = false;
        return;
    }
    measure.visible = true;
    let value = wrap1(delta + rng.normal(0.0, world.noise.beacon));
    if value.abs() <= world.aperture {
        measure.degrees = rnd(value * 180.0 / PI);
    } else {
        measure.visible = false;
    }
}
