//! Stage 5, CheckCollisions (`physics.md` §4; `cbsimulator.cpp:854-936`, `cbrobot.cpp:402-420`).
//!
//! * **Reset:** every robot that is not REMOVED has both flags cleared.
//! * **Walls:** a robot collides iff `cbLab::wallDistance(nextCenter) < 0.5` (border included),
//!   asked of the index (`WallIndex::wall_distance_below`).
//! * **Robots:** for a pair whose next centres are closer than 1.0, each robot that is
//!   [`moving_towards`] the other's *current* centre gets the robot-collision flag.
use ciberpath_proto::{Point, RobotState};

use super::Simulator;
use crate::cmath::PI;
use crate::geometry::{distance, ROBOT_RADIUS};

impl Simulator {
    /// CheckCollisions: reset, walls, then robot pairs.
    pub(super) fn check_collisions(&mut self) {
        for r in self.robots.iter_mut().flatten() {
            if r.state != RobotState::Removed {
                r.collision_wall = false;
                r.collision_robot = false;
            }
        }
        for r in self.robots.iter_mut().flatten() {
            if r.state == RobotState::Removed {
                continue;
            }
            let next = Point {
                x: r.next.x,
                y: r.next.y,
            };
            if self.walls.wall_distance_below(next, ROBOT_RADIUS) {
                r.collision_wall = true;
            }
        }
        let n = self.robots.len();
        for i in 0..n {
            for j in i + 1..n {
                let (Some(a), Some(b)) = (&self.robots[i], &self.robots[j]) else {
                    continue;
                };
                if a.state == RobotState::Removed || b.state == RobotState::Removed {
                    continue;
                }
                let a_next = Point {
                    x: a.next.x,
                    y: a.next.y,
                };
                let b_next = Point {
                    x: b.next.x,
                    y: b.next.y,
                };
                if !next_centres_overlap(a_next, b_next) {
                    continue;
                }
                let a_hits = moving_towards(a.center(), a.pose.theta, a.vel, b.center());
                let b_hits = moving_towards(b.center(), b.pose.theta, b.vel, a.center());
                if let (true, Some(a)) = (a_hits, self.robots[i].as_mut()) {
                    a.collision_robot = true;
                }
                if let (true, Some(b)) = (b_hits, self.robots[j].as_mut()) {
                    b.collision_robot = true;
                }
            }
        }
    }
}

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
}
