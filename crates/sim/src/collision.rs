//! Collisions and the commit of the next pose (`physics.md` §4, `cbsimulator.cpp:854-953`,
//! `cbrobot.cpp:346-358, 402-420`).
//!
//! * **Walls:** a robot collides iff `cbLab::wallDistance(nextCenter) < 0.5` (border included);
//!   see `WallIndex::wall_distance_below`.
//! * **Robots:** for a pair whose next centres are closer than 1.0, each robot that is
//!   [`moving_towards`] the other's *current* centre gets the robot-collision flag.
//! * **Commit:** STOPPED and FINISHED robots keep their pose; a colliding robot keeps x, y and
//!   takes only the new heading; otherwise the next pose is taken ([`commit`]).
use ciberpath_proto::Point;

use crate::cmath::PI;
use crate::geometry::{distance, ROBOT_RADIUS};
use crate::kinematics::Pose;

/// `d ≥ 2·radius` between next centres: no robot–robot collision.
#[inline]
pub fn next_centres_overlap(a: Point, b: Point) -> bool {
    // `if (d >= 2R) continue;`: a NaN distance counts as overlapping, as in C.
    !matches!(
        distance(a, b).partial_cmp(&(2.0 * ROBOT_RADIUS)),
        Some(std::cmp::Ordering::Greater | std::cmp::Ordering::Equal)
    )
}

/// `cbRobot::isMovingTowards(p)`: false for identical centres or `vel == 0`; otherwise, with
/// α = |atan2(Δy, Δx) − θ| (no wrap), forward motion needs α < π/2 or α > 3π/2 and backward
/// motion π/2 < α < 3π/2.
pub fn moving_towards(center: Point, theta: f64, vel: f64, other: Point) -> bool {
    if center == other {
        return false;
    }
    let alpha = ((other.y - center.y).atan2(other.x - center.x) - theta).abs();
    if vel > 0.0 {
        // Written as in C so that a NaN α is "not towards".
        #[allow(clippy::manual_range_contains)]
        let towards = alpha < PI / 2.0 || alpha > 3.0 * PI / 2.0;
        towards
    } else if vel < 0.0 {
        alpha > PI / 2.0 && alpha < 3.0 * PI / 2.0
    } else {
        false
    }
}

/// `cbRobot::commitNextPosition`: the pose after the commit stage.
pub fn commit(current: Pose, next: Pose, blocked: bool, collided: bool) -> Pose {
    if blocked {
        current
    } else if collided {
        Pose {
            theta: next.theta,
            ..current
        }
    } else {
        next
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pt(x: f64, y: f64) -> Point {
        Point { x, y }
    }

    #[test]
    fn moving_towards_rule() {
        let c = pt(0.0, 0.0);
        let ahead = pt(1.0, 0.0);
        assert!(moving_towards(c, 0.0, 0.1, ahead));
        assert!(!moving_towards(c, 0.0, -0.1, ahead));
        assert!(moving_towards(c, PI, -0.1, ahead));
        assert!(!moving_towards(c, 0.0, 0.0, ahead));
        assert!(!moving_towards(c, 0.0, 0.1, c));
        // No wrap: heading 3 rad, other at bearing −3 rad: α = 6 > 3π/2, counts as "towards".
        let behind_left = pt((-3.0f64).cos(), (-3.0f64).sin());
        assert!(moving_towards(c, 3.0, 0.1, behind_left));
        // Exactly sideways: α = π/2 is neither.
        assert!(!moving_towards(c, 0.0, 0.1, pt(0.0, 1.0)));
    }

    #[test]
    fn overlap_is_strictly_below_one() {
        assert!(next_centres_overlap(pt(0.0, 0.0), pt(0.999, 0.0)));
        assert!(!next_centres_overlap(pt(0.0, 0.0), pt(1.0, 0.0)));
    }

    #[test]
    fn commit_rules() {
        let cur = Pose {
            x: 1.0,
            y: 2.0,
            theta: 0.0,
        };
        let next = Pose {
            x: 1.1,
            y: 2.0,
            theta: 0.2,
        };
        assert_eq!(commit(cur, next, true, false), cur);
        assert_eq!(commit(cur, next, true, true), cur);
        assert_eq!(
            commit(cur, next, false, true),
            Pose {
                x: 1.0,
                y: 2.0,
                theta: 0.2
            }
        );
        assert_eq!(commit(cur, next, false, false), next);
    }
}
