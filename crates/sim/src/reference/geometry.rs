//! The original lab's wall geometry, as the reference computations see it (`physics.md` §1.3, §5).
//!
//! The reference outputs of `protocol.md` §4.2–4.4 and the distance graph of `physics.md` §13 are
//! built from three primitive queries of the original (`cbwall.cpp`, `cblab.cpp`):
//!
//! * the distance from a point to the nearest wall **edge** ([`Walls::distance`]);
//! * the distance from a point along a bearing to the first wall edge, or −1 for none
//!   ([`Walls::ray_distance`], `physics.md` §5 "Ray-to-wall distance");
//! * line of sight between two points ([`Walls::reachable`]) and its robot-wide variant
//!   ([`Walls::reachable_robot`]).
//!
//! They are reproduced operation for operation, including the angular edge test, the tangent-based
//! intersection and the way `NaN` propagates through C comparisons, because the reference files
//! must match byte for byte. **Invariants:** wall 0 is the zero-thickness border
//! (0,0)–(0,H)–(W,H)–(W,0) (`physics.md` §1.3), followed by `lab.walls` in file order; only polygon
//! edges are obstacles, never interiors.

use ciberpath_proto::{Lab, Point, Wall};
use std::f64::consts::{FRAC_PI_2, PI};

/// Robot radius, `physics.md` §1.2.
pub(crate) const ROBOT_RADIUS: f64 = 0.5;

/// Point arithmetic with the semantics of the original `cbPoint` (`physics.md` §1.1).
pub(crate) trait PointOps: Sized {
    /// Component-wise difference `self − other`.
    fn minus(self, other: Self) -> Self;
    /// Component-wise sum.
    fn plus(self, other: Self) -> Self;
    /// Both components multiplied by `s`.
    fn scaled(self, s: f64) -> Self;
    /// Unit vector in the same direction; the zero vector stays zero.
    fn normalized(self) -> Self;
    /// Rotated counter-clockwise by `angle` radians.
    fn rotated(self, angle: f64) -> Self;
    /// Bearing of this vector; exactly ±π/2 when x is exactly 0 (−π/2 for the zero vector).
    fn bearing(self) -> f64;
    /// Bearing from `self` to `p`, with the same special case for equal x.
    fn bearing_to(self, p: Self) -> f64;
    /// Euclidean distance.
    fn distance_to(self, p: Self) -> f64;
    /// Exact equality of both coordinates, as C `==` (so `NaN` never equals anything).
    fn same_as(self, p: Self) -> bool;
}

impl PointOps for Point {
    fn minus(self, other: Self) -> Self {
        Point {
            x: self.x - other.x,
            y: self.y - other.y,
        }
    }
    fn plus(self, other: Self) -> Self {
        Point {
            x: self.x + other.x,
            y: self.y + other.y,
        }
    }
    fn scaled(self, s: f64) -> Self {
        Point {
            x: self.x * s,
            y: self.y * s,
        }
    }
    fn normalized(self) -> Self {
        let norm2 = self.x * self.x + self.y * self.y;
        if norm2 == 0.0 {
            return self;
        }
        let size = norm2.sqrt();
        Point {
            x: self.x / size,
            y: self.y / size,
        }
    }
    fn rotated(self, angle: f64) -> Self {
        let (sin, cos) = (angle.sin(), angle.cos());
        Point {
            x: self.x * cos - self.y * sin,
            y: self.x * sin + self.y * cos,
        }
    }
    fn bearing(self) -> f64 {
        if self.x == 0.0 {
            return if self.y > 0.0 { FRAC_PI_2 } else { -FRAC_PI_2 };
        }
        self.y.atan2(self.x)
    }
    fn bearing_to(self, p: Self) -> f64 {
        if self.x == p.x {
            return if p.y > self.y { FRAC_PI_2 } else { -FRAC_PI_2 };
        }
        (p.y - self.y).atan2(p.x - self.x)
    }
    fn distance_to(self, p: Self) -> f64 {
        let dx = self.x - p.x;
        let dy = self.y - p.y;
        (dx * dx + dy * dy).sqrt()
    }
    fn same_as(self, p: Self) -> bool {
        self.x == p.x && self.y == p.y
    }
}

/// Distance from `p` to the nearest edge of one polygon (`cbwall.cpp` `distance(p)`).
///
/// A polygon without corners is not an obstacle (`+∞`); the original never holds one.
pub(crate) fn polygon_distance(corners: &[Point], p: Point) -> f64 {
    let Some(&last) = corners.last() else {
        return f64::INFINITY;
    };
    let mut a = last;
    let mut min = p.distance_to(a);
    for &b in corners {
        let ab_len = a.distance_to(b);
        let ab_norm_x = (b.x - a.x) / ab_len;
        let ab_norm_y = (b.y - a.y) / ab_len;
        let dist = if ab_norm_x * (p.x - a.x) + ab_norm_y * (p.y - a.y) < 0.0 {
            p.distance_to(a)
        } else if ab_norm_x * (p.x - b.x) + ab_norm_y * (p.y - b.y) > 0.0 {
            p.distance_to(b)
        } else {
            (ab_norm_y * (p.x - a.x) - ab_norm_x * (p.y - a.y)).abs()
        };
        if dist < min {
            min = dist;
        }
        a = b;
    }
    min
}

/// Distance from `p` along bearing `theta` to the first edge of one polygon, or −1 if the ray
/// meets none (`cbwall.cpp` `distance(p, theta)`, `physics.md` §5).
///
/// Edges are visited from (last → first) on. An edge counts when the bearing lies within the
/// angle the edge subtends from `p` (end points included); the distance is then to the
/// intersection of the two infinite lines, computed with `tan` exactly as the original does.
pub(crate) fn polygon_ray_distance(corners: &[Point], p: Point, theta: f64) -> f64 {
    let Some(&last) = corners.last() else {
        return -1.0;
    };
    let mut theta = theta;
    while theta > PI {
        theta -= 2.0 * PI;
    }
    while theta < -PI {
        theta += 2.0 * PI;
    }
    let mut a = last;
    let mut alpha = p.bearing_to(a);
    let mut dist_a = p.distance_to(a);
    let mut min = -1.0;
    for &b in corners {
        let beta = p.bearing_to(b);
        let dist_b = p.distance_to(b);
        let delta = beta - alpha;
        // The four skip conditions of the original, kept in its form.
        #[allow(clippy::manual_range_contains)]
        let misses = (delta > PI && theta > alpha && theta < beta)
            || (delta < -PI && theta > beta && theta < alpha)
            || (delta <= PI && delta > 0.0 && (theta < alpha || theta > beta))
            || (delta >= -PI && delta < 0.0 && (theta < beta || theta > alpha));
        let hit = if misses {
            None
        } else if alpha == beta {
            // p lies on the edge's line with both ends on the same side.
            (theta == alpha).then_some(if dist_a < dist_b { dist_a } else { dist_b })
        } else {
            let (x, y) = if theta == FRAC_PI_2 {
                let x = p.x;
                (x, ((b.y - a.y) / (b.x - a.x)) * (x - a.x) + a.y)
            } else if a.x == b.x {
                let x = a.x;
                (x, theta.tan() * (x - p.x) + p.y)
            } else {
                let m1 = theta.tan();
                let b1 = p.y - m1 * p.x;
                let m2 = (b.y - a.y) / (b.x - a.x);
                let b2 = a.y - m2 * a.x;
                ((b1 - b2) / (m2 - m1), (m2 * b1 - m1 * b2) / (m2 - m1))
            };
            Some(p.distance_to(Point { x, y }))
        };
        if let Some(dist) = hit {
            if min == -1.0 || dist < min {
                min = dist;
            }
        }
        a = b;
        alpha = beta;
        dist_a = dist_b;
    }
    min
}

/// All obstacles of a lab in the original's order: the border (wall 0), then `lab.walls`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Walls<'a> {
    border: [Point; 4],
    inner: &'a [Wall],
    width: f64,
    height: f64,
}

impl<'a> Walls<'a> {
    /// The walls of `lab`, with the implicit border prepended (`physics.md` §1.3).
    pub(crate) fn new(lab: &'a Lab) -> Self {
        let (w, h) = (lab.width, lab.height);
        Walls {
            border: [
                Point { x: 0.0, y: 0.0 },
                Point { x: 0.0, y: h },
                Point { x: w, y: h },
                Point { x: w, y: 0.0 },
            ],
            inner: &lab.walls,
            width: w,
            height: h,
        }
    }

    /// Number of walls, border included.
    pub(crate) fn len(&self) -> usize {
        self.inner.len() + 1
    }

    /// Corners of wall `index` (0 = border); empty past the end.
    pub(crate) fn corners(&self, index: usize) -> &[Point] {
        match index {
            0 => &self.border,
            i => self.inner.get(i - 1).map_or(&[], |w| &w.corners),
        }
    }

    /// The polygons in order, border first.
    pub(crate) fn iter(&self) -> impl Iterator<Item = &[Point]> + '_ {
        std::iter::once(&self.border[..]).chain(self.inner.iter().map(|w| &w.corners[..]))
    }

    /// Distance from `p` to the nearest wall edge; W + H when that is smaller
    /// (`cblab.cpp` `wallDistance(p)`).
    pub(crate) fn distance(&self, p: Point) -> f64 {
        let mut min = self.width + self.height;
        for corners in self.iter() {
            let dist = polygon_distance(corners, p);
            if dist < min {
                min = dist;
            }
        }
        min
    }

    /// Distance from `p` along `dir` to the nearest wall edge, −1 if none
    /// (`cblab.cpp` `wallDistance(p, dir)`).
    ///
    /// As in C, a `NaN` from the first wall that reports anything sticks (no later `dist < NaN`).
    pub(crate) fn ray_distance(&self, p: Point, dir: f64) -> f64 {
        let mut min = -1.0;
        for corners in self.iter() {
            let dist = polygon_ray_distance(corners, p, dir);
            if dist != -1.0 && (min == -1.0 || dist < min) {
                min = dist;
            }
        }
        min
    }

    /// Line of sight from `i` to `f` (`cblab.cpp:214-231`): false iff the ray from `i` towards
    /// `f` meets a wall edge strictly closer than `f`.
    pub(crate) fn reachable(&self, i: Point, f: Point) -> bool {
        let dir_if = f.minus(i).bearing();
        let dist_if = i.distance_to(f);
        let dist_wall = self.ray_distance(i, dir_if);
        !(dist_wall >= 0.0 && dist_wall < dist_if)
    }

    /// Line of sight for the robot's body (`cblab.cpp` `reachableRobot`): both ends at least
    /// 0.999·radius from every wall, and the centre line plus the two lines offset sideways by
    /// 0.999·radius all [`reachable`](Self::reachable).
    pub(crate) fn reachable_robot(&self, i: Point, f: Point) -> bool {
        let clearance = ROBOT_RADIUS * 0.999;
        if self.distance(i) < clearance || self.distance(f) < clearance {
            return false;
        }
        if !self.reachable(i, f) {
            return false;
        }
        let offset = f
            .minus(i)
            .normalized()
            .rotated(FRAC_PI_2)
            .scaled(ROBOT_RADIUS)
            .scaled(0.999);
        self.reachable(i.plus(offset), f.plus(offset))
            && self.reachable(i.minus(offset), f.minus(offset))
    }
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
    let mut angle =
        corners[after].minus(corners[c]).bearing() - corners[before].minus(corners[c]).bearing();
    if angle > PI {
        angle -= 2.0 * PI;
    }
    if angle < -PI {
        angle += 2.0 * PI;
    }
    Some(angle)
}

/// Whether corner `c` sticks out of its (counter-clockwise) polygon (`cbwall.cpp` `convexCorner`).
/// The border's corners, listed clockwise, are never convex.
pub(crate) fn is_convex_corner(corners: &[Point], c: usize) -> bool {
    corner_angle(corners, c).is_some_and(|a| a < 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> Point {
        Point { x, y }
    }

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Wall {
        Wall {
            height: 4.0,
            corners: vec![p(x0, y0), p(x1, y0), p(x1, y1), p(x0, y1)],
        }
    }

    fn lab(walls: Vec<Wall>) -> Lab {
        Lab {
            name: "t".into(),
            width: 28.0,
            height: 14.0,
            beacons: vec![],
            targets: vec![],
            walls,
        }
    }

    #[test]
    fn bearing_special_cases_follow_cbpoint() {
        assert_eq!(p(0.0, 2.0).bearing(), FRAC_PI_2);
        assert_eq!(p(0.0, -2.0).bearing(), -FRAC_PI_2);
        assert_eq!(p(0.0, 0.0).bearing(), -FRAC_PI_2);
        assert_eq!(p(1.0, 1.0).bearing_to(p(1.0, 1.0)), -FRAC_PI_2);
        assert_eq!(p(-2.0, 0.0).bearing(), PI);
    }

    #[test]
    fn ray_hits_the_near_face_of_a_rectangle() {
        let r = rect(3.9, 0.0, 4.1, 2.0);
        let d = polygon_ray_distance(&r.corners, p(1.0, 1.0), 0.0);
        assert!((d - 2.9).abs() < 1e-12, "{d}");
        assert_eq!(polygon_ray_distance(&r.corners, p(1.0, 1.0), PI), -1.0);
        assert_eq!(
            polygon_ray_distance(&r.corners, p(1.0, 1.0), FRAC_PI_2),
            -1.0
        );
    }

    #[test]
    fn border_is_one_unit_from_an_outer_cell_centre() {
        let l = lab(vec![]);
        let w = Walls::new(&l);
        assert_eq!(w.distance(p(1.0, 1.0)), 1.0);
        assert_eq!(w.ray_distance(p(1.0, 1.0), PI), 1.0);
        assert_eq!(w.ray_distance(p(1.0, 1.0), -FRAC_PI_2), 1.0);
        assert!(!w.reachable(p(1.0, 1.0), p(-1.0, 1.0)));
        assert!(!w.reachable(p(27.0, 13.0), p(27.0, 15.0)));
        assert!(w.reachable(p(1.0, 1.0), p(3.0, 1.0)));
    }

    #[test]
    fn reachable_is_blocked_only_by_a_wall_before_the_target() {
        // Vertical wall piece between cells 0 and 1 of row 0 (x ∈ [1.9, 2.1], y ∈ [0, 2]).
        let l = lab(vec![rect(1.9, 0.0, 2.1, 2.0)]);
        let w = Walls::new(&l);
        assert!(!w.reachable(p(1.0, 1.0), p(3.0, 1.0)));
        assert!(!w.reachable(p(3.0, 1.0), p(1.0, 1.0)));
        // A wall behind the target does not matter; neither does one beside the path.
        assert!(w.reachable(p(5.0, 1.0), p(3.0, 1.0)));
        assert!(w.reachable(p(1.0, 3.0), p(3.0, 3.0)));
        assert!(w.reachable(p(1.0, 1.0), p(1.0, 3.0)));
        // Stopping short of the face is fine; reaching into it is not.
        assert!(w.reachable(p(1.0, 1.0), p(1.9, 1.0)));
        assert!(!w.reachable(p(1.0, 1.0), p(1.95, 1.0)));
    }

    #[test]
    fn reachable_robot_needs_clearance_on_both_sides() {
        let l = lab(vec![rect(1.9, 0.0, 2.1, 2.0)]);
        let w = Walls::new(&l);
        // The centre line y = 2.3 clears the wall top (y = 2) but the body (radius 0.5) does not.
        assert!(w.reachable(p(1.0, 2.3), p(3.0, 2.3)));
        assert!(!w.reachable_robot(p(1.0, 2.3), p(3.0, 2.3)));
        assert!(w.reachable_robot(p(1.0, 2.6), p(3.0, 2.6)));
        // An end point too close to a wall fails at once.
        assert!(!w.reachable_robot(p(1.5, 5.0), p(1.5, 1.0)));
    }

    #[test]
    fn rectangle_corners_are_convex_and_border_corners_are_not() {
        let r = rect(1.9, 0.0, 2.1, 2.0);
        assert!((0..4).all(|c| is_convex_corner(&r.corners, c)));
        let l = lab(vec![r]);
        let w = Walls::new(&l);
        assert!((0..4).all(|c| !is_convex_corner(w.corners(0), c)));
        assert_eq!(w.len(), 2);
    }

    #[test]
    fn point_distance_uses_faces_and_corners() {
        let r = rect(1.9, 0.0, 2.1, 2.0);
        assert!((polygon_distance(&r.corners, p(1.0, 1.0)) - 0.9).abs() < 1e-12);
        let d = polygon_distance(&r.corners, p(2.1 + 0.3, 2.0 + 0.4));
        assert!((d - 0.5).abs() < 1e-12, "{d}");
    }
}
