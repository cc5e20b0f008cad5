//! One wall side and one wall corner as `cbWall` computes them (`physics.md` §4, §5;
//! `cbwall.cpp`), evaluated in the original's order so that results are bit-identical:
//!
//! * [`Edge`] holds one polygon side with the quantities the original derives from its two
//!   corners (unit direction, slope, intercept), computed once with the original's expressions:
//!   [`Edge::point_distance`] is the body of `cbWall::distance(p)`, [`Edge::ray_distance`] the
//!   body of `cbWall::distance(p, θ)` (angular edge test, `α == β` case, tan formulation);
//! * [`corner_in_cone`] is the test of `cbWall::cornerDistance`;
//! * [`corner_angle`] / [`is_convex_corner`] are `cbWall::cornerAngle` / `convexCorner`, which
//!   pick the corners the distance graph goes round (`physics.md` §13).
use ciberpath_proto::Point;

use super::plane::{angle, angle_to, distance, distance_below, PointOps};
use crate::cmath::{angle_between, wrap1, PI};

/// One side `a → b` of a wall polygon, with the derived quantities of `cbwall.cpp`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Edge {
    /// Start corner.
    pub(crate) a: Point,
    /// End corner.
    pub(crate) b: Point,
    /// `(b.x − a.x)/|ab|` of `cbWall::distance(p)`.
    norm_x: f64,
    /// `(b.y − a.y)/|ab|`.
    norm_y: f64,
    /// `(b.y − a.y)/(b.x − a.x)`, the slope of the tan formulation (±∞ or NaN when vertical).
    slope: f64,
    /// `a.y − slope·a.x`.
    intercept: f64,
    /// Height of the wall the edge belongs to.
    pub(crate) height: f64,
    /// True for the first side of its wall (from the last corner to corner 0): its start corner
    /// is the initial minimum of `cbWall::distance(p)`.
    pub(crate) first_of_wall: bool,
}

impl Edge {
    /// Derives the edge data from its corners with the original's expressions.
    pub(crate) fn new(a: Point, b: Point, height: f64, first_of_wall: bool) -> Edge {
        let ab_len = distance(a, b);
        let slope = (b.y - a.y) / (b.x - a.x);
        Edge {
            a,
            b,
            norm_x: (b.x - a.x) / ab_len,
            norm_y: (b.y - a.y) / ab_len,
            slope,
            intercept: a.y - slope * a.x,
            height,
            first_of_wall,
        }
    }

    /// Distance from `p` to this side (one iteration of `cbWall::distance(p)`, `cbwall.cpp:81-121`):
    /// the nearer end when the projection falls outside, else the perpendicular distance.
    #[inline]
    pub(crate) fn point_distance(&self, p: Point) -> f64 {
        let (a, b) = (self.a, self.b);
        if self.norm_x * (p.x - a.x) + self.norm_y * (p.y - a.y) < 0.0 {
            distance(p, a)
        } else if self.norm_x * (p.x - b.x) + self.norm_y * (p.y - b.y) > 0.0 {
            distance(p, b)
        } else {
            (self.norm_y * (p.x - a.x) - self.norm_x * (p.y - a.y)).abs()
        }
    }

    /// `self.point_distance(p) < r`, decided on squared distances unless they are within a
    /// relative 1e-12 of r² (then the square root is taken, as the original does).
    #[inline]
    pub(crate) fn point_distance_below(&self, p: Point, r: f64) -> bool {
        let (a, b) = (self.a, self.b);
        if self.norm_x * (p.x - a.x) + self.norm_y * (p.y - a.y) < 0.0 {
            distance_below(p, a, r)
        } else if self.norm_x * (p.x - b.x) + self.norm_y * (p.y - b.y) > 0.0 {
            distance_below(p, b, r)
        } else {
            (self.norm_y * (p.x - a.x) - self.norm_x * (p.y - a.y)).abs() < r
        }
    }

    /// One iteration of `cbWall::distance(p, θ)` (`cbwall.cpp:142-239`) for a direction `theta`
    /// already normalised by [`normalize_loops`](crate::cmath::normalize_loops): `None` when the
    /// side is skipped.
    ///
    /// `tan_theta` must be `theta.tan()`.
    #[inline]
    pub(crate) fn ray_distance(&self, p: Point, theta: f64, tan_theta: f64) -> Option<f64> {
        let alpha = angle_to(p, self.a);
        let beta = angle_to(p, self.b);
        let delta = beta - alpha;
        let skipped = (delta > PI && theta > alpha && theta < beta)
            || (delta < -PI && theta > beta && theta < alpha)
            || (delta <= PI && delta > 0.0 && (theta < alpha || theta > beta))
            || ((-PI..0.0).contains(&delta) && (theta < beta || theta > alpha));
        if skipped {
            return None;
        }
        if alpha == beta {
            if theta == alpha {
                let dist_a = distance(p, self.a);
                let dist_b = distance(p, self.b);
                Some(if dist_a < dist_b { dist_a } else { dist_b })
            } else {
                None
            }
        } else {
            Some(self.line_intersection_distance(p, theta, tan_theta))
        }
    }

    /// Distance from `p` to where the line through `p` along `theta` meets this side's line, in
    /// the original's tan formulation (special cases: θ == π/2, vertical side).
    #[inline]
    pub(crate) fn line_intersection_distance(&self, p: Point, theta: f64, tan_theta: f64) -> f64 {
        let (a, b) = (self.a, self.b);
        let (x, y);
        if theta == PI / 2.0 {
            x = p.x;
            y = self.slope * (x - a.x) + a.y;
        } else if a.x == b.x {
            x = a.x;
            y = tan_theta * (x - p.x) + p.y;
        } else {
            let m1 = tan_theta;
            let b1 = p.y - m1 * p.x;
            let m2 = self.slope;
            let b2 = self.intercept;
            x = (b1 - b2) / (m2 - m1);
            y = (m2 * b1 - m1 * b2) / (m2 - m1);
        }
        distance(p, Point { x, y })
    }
}

/// The corner test of `cbWall::cornerDistance` (`cbwall.cpp:247-272`): is `corner` seen from `p`
/// within `margin` of direction `dir`? The difference is folded once ([`angle_between`]).
#[inline]
pub(crate) fn corner_in_cone(p: Point, dir: f64, margin: f64, corner: Point) -> bool {
    let delta = angle_between(angle_to(p, corner), dir);
    // `if (delta > margin) continue;` — a NaN difference is taken, as in C.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    let seen = !(delta > margin);
    seen
}

/// Signed turning angle at corner `c` of a polygon, folded once into [−π, π]
/// (`cbwall.cpp` `cornerAngle`); `None` for polygons with fewer than 3 corners.
pub(crate) fn corner_angle(corners: &[Point], c: usize) -> Option<f64> {
    let n = corners.len();
    if n <= 2 || c >= n {
        return None;
    }
    let before = if c == 0 { n - 1 } else { c - 1 };
    let after = if c == n - 1 { 0 } else { c + 1 };
    Some(wrap1(
        angle(corners[after].minus(corners[c])) - angle(corners[before].minus(corners[c])),
    ))
}

/// Whether corner `c` sticks out of its (counter-clockwise) polygon (`cbwall.cpp` `convexCorner`).
/// The border's corners, listed clockwise, are never convex.
pub(crate) fn is_convex_corner(corners: &[Point], c: usize) -> bool {
    corner_angle(corners, c).is_some_and(|a| a < 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cmath::PI_6;
    use crate::test_labs::{p, rect};

    #[test]
    fn point_distance_to_a_side() {
        let e = Edge::new(p(0.0, 0.0), p(2.0, 0.0), 4.0, false);
        assert_eq!(e.point_distance(p(1.0, 0.5)), 0.5);
        assert_eq!(e.point_distance(p(-3.0, 4.0)), 5.0);
        assert_eq!(e.point_distance(p(5.0, -4.0)), 5.0);
    }

    #[test]
    fn point_distance_below_agrees_with_the_square_root() {
        let e = Edge::new(p(0.0, 0.0), p(2.0, 0.0), 4.0, false);
        let mut x = 0.37f64;
        for _ in 0..20_000 {
            x = (x * 4099.1).sin();
            let q = p(2.2 * x, 0.5 * (x * 13.0).cos());
            for r in [
                0.5,
                0.5 + 1e-15,
                0.5 - 1e-15,
                q.y.abs(),
                (q.x - 2.0).hypot(q.y),
            ] {
                assert_eq!(
                    e.point_distance_below(q, r),
                    e.point_distance(q) < r,
                    "{q:?} {r}"
                );
            }
        }
    }

    #[test]
    fn ray_distance_basic_and_coincident() {
        // Vertical side at x = 2 from y = −1 to y = 1.
        let e = Edge::new(p(2.0, -1.0), p(2.0, 1.0), 4.0, false);
        let o = p(0.0, 0.0);
        assert_eq!(e.ray_distance(o, 0.0, 0.0f64.tan()), Some(2.0));
        assert_eq!(e.ray_distance(o, PI, PI.tan()), None);
        let t = PI / 8.0;
        let d = e.ray_distance(o, t, t.tan()).expect("hit");
        assert!((d - 2.0 / t.cos()).abs() < 1e-12);
        // Collinear side ahead: α == β == 0, distance to the nearer end.
        let c = Edge::new(p(3.0, 0.0), p(5.0, 0.0), 4.0, false);
        assert_eq!(c.ray_distance(o, 0.0, 0.0), Some(3.0));
        assert_eq!(c.ray_distance(o, 0.1, 0.1f64.tan()), None);
    }

    #[test]
    fn corners_in_the_cone() {
        assert!(corner_in_cone(p(0.0, 0.0), 0.0, PI_6, p(1.0, 0.5)));
        assert!(!corner_in_cone(p(0.0, 0.0), 0.0, PI_6, p(1.0, 0.6)));
    }

    #[test]
    fn rectangle_corners_are_convex_and_clockwise_corners_are_not() {
        let r = rect(1.9, 0.0, 2.1, 2.0);
        assert!((0..4).all(|c| is_convex_corner(&r.corners, c)));
        let border = [p(0.0, 0.0), p(0.0, 14.0), p(28.0, 14.0), p(28.0, 0.0)];
        assert!((0..4).all(|c| !is_convex_corner(&border, c)));
        assert_eq!(corner_angle(&border[..2], 0), None);
    }
}
