//! Differential-drive kinematics (`physics.md` §3.3, `cbrobot.cpp:321-338`).
//!
//! ```text
//! lin = (outR + outL)/2,   rot = (outR − outL)/(2·0.5)
//! x' = x + lin·cos θ,  y' = y + lin·sin θ,  θ' = wrap1(θ + rot)
//! ```
//!
//! The right motor is stepped (and draws its noise) before the left one, as GCC evaluates the
//! original expression.
use crate::cmath::wrap1;
use crate::geometry::ROBOT_RADIUS;
use crate::motor::Motor;
use crate::rng::GlibcRand;

/// A position and heading (radians, counter-clockwise from +x).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pose {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// Heading in radians.
    pub theta: f64,
}

/// The result of one motor step: the proposed next pose and the linear velocity `vel`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    /// Proposed pose (not committed yet).
    pub next: Pose,
    /// `(outR + outL)/2`, whose sign the robot–robot collision rule uses.
    pub vel: f64,
}

/// sin and cos of an angle already computed elsewhere (the IR sensor at rim angle 0 evaluates
/// them for the heading), so the next motion step need not call libm again.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trig {
    /// The angle's bits.
    pub angle_bits: u64,
    /// sin(angle).
    pub sin: f64,
    /// cos(angle).
    pub cos: f64,
}

/// `cbRobot::computeNextPosition`: steps both motors (right first) and moves from `pose`.
/// `known` may carry sin/cos of some angle; they are used only when it is exactly `pose.theta`.
pub fn next_pose(
    pose: Pose,
    left: &mut Motor,
    right: &mut Motor,
    rng: &mut GlibcRand,
    noise_percent: f64,
    known: Option<Trig>,
) -> Motion {
    let out_r = right.step(rng, noise_percent);
    let out_l = left.step(rng, noise_percent);
    let vel = (out_r + out_l) / 2.0;
    let rot = (out_r - out_l) / (2.0 * ROBOT_RADIUS);
    let theta = pose.theta;
    let (sin, cos) = match known {
        Some(t) if t.angle_bits == theta.to_bits() => (t.sin, t.cos),
        _ => (theta.sin(), theta.cos()),
    };
    let next = Pose {
        x: pose.x + vel * cos,
        y: pose.y + vel * sin,
        theta: wrap1(theta + rot),
    };
    Motion { next, vel }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn translation_uses_the_old_heading_and_rotation_is_the_difference() {
        let mut rng = GlibcRand::new(1);
        let (mut l, mut r) = (Motor::default(), Motor::default());
        l.set_input(-0.1);
        r.set_input(0.1);
        let m = next_pose(Pose::default(), &mut l, &mut r, &mut rng, 0.0, None);
        assert_eq!(m.vel, 0.0);
        assert_eq!(
            m.next,
            Pose {
                x: 0.0,
                y: 0.0,
                theta: 0.1
            }
        );
        l.set_input(0.15);
        r.set_input(0.15);
        let start = Pose {
            x: 1.0,
            y: 1.0,
            theta: 0.5,
        };
        let m = next_pose(start, &mut l, &mut r, &mut rng, 0.0, None);
        // Filter: left 0.5·0.15 + 0.5·(−0.05) = 0.05, right 0.5·0.15 + 0.5·0.05 = 0.1.
        assert_eq!(
            (l.output, r.output),
            (0.5 * 0.15 + 0.5 * -0.05, 0.5 * 0.15 + 0.5 * 0.05)
        );
        assert_eq!(m.vel, (r.output + l.output) / 2.0);
        assert_eq!(m.next.x, 1.0 + m.vel * 0.5f64.cos());
        assert_eq!(m.next.y, 1.0 + m.vel * 0.5f64.sin());
        assert_eq!(m.next.theta, 0.5 + (r.output - l.output));
    }
}
