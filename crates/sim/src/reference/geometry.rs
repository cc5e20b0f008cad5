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

mod far_walls;

use ciberpath_proto::{Lab, Point, Wall};
pub(crate) use far_walls::FarWalls;
use std::borrow::Cow;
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

/// A ray from `p` along bearing `theta`, normalised into [−π, π] as the original does, with the
/// unit direction the miss test uses.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Ray {
    p: Point,
    theta: f64,
    ux: f64,
    uy: f64,
    /// Whether the miss test may be used (finite input).
    prunable: bool,
}

impl Ray {
    pub(crate) fn new(p: Point, theta: f64) -> Self {
        let mut theta = theta;
        while theta > PI {
            theta -= 2.0 * PI;
        }
        while theta < -PI {
            theta += 2.0 * PI;
        }
        let (uy, ux) = theta.sin_cos();
        let prunable = p.x.is_finite() && p.y.is_finite() && theta.is_finite();
        Ray {
            p,
            theta,
            ux,
            uy,
            prunable,
        }
    }

    /// Where corner `q` lies with respect to the ray: clearly left of its line, clearly right,
    /// or near it; and whether clearly behind `p`. "Clearly" means by more than 10⁻⁹ relative to
    /// |q − p|, far above the rounding of the bearings the original compares.
    fn side(&self, q: Point) -> (i8, bool) {
        if !self.prunable {
            return (0, false);
        }
        let (cross, margin) = self.signed_offset(q);
        let along = self.along(q);
        let side = if cross > margin {
            1
        } else if cross < -margin {
            -1
        } else {
            0
        };
        (side, along < -margin)
    }
}

/// The ray misses segment a–b for sure: both ends clearly on the same side of its line, or both
/// clearly behind its origin. Then the segment's subtended angle (< π) excludes the bearing by a
/// wide margin, so the original's angular test skips the edge too.
fn clearly_missed(a: (i8, bool), b: (i8, bool)) -> bool {
    (a.0 == b.0 && a.0 != 0) || (a.1 && b.1)
}

/// The original's treatment of one edge a→b, given the bearings α, β and distances of its ends
/// from the ray origin: `None` when the edge is skipped, else the distance to the intersection.
#[allow(clippy::too_many_arguments)]
fn edge_hit(
    ray: &Ray,
    a: Point,
    alpha: f64,
    dist_a: f64,
    b: Point,
    beta: f64,
    dist_b: f64,
) -> Option<f64> {
    let (p, theta) = (ray.p, ray.theta);
    let delta = beta - alpha;
    // The four skip conditions of the original, kept in its form.
    #[allow(clippy::manual_range_contains)]
    let misses = (delta > PI && theta > alpha && theta < beta)
        || (delta < -PI && theta > beta && theta < alpha)
        || (delta <= PI && delta > 0.0 && (theta < alpha || theta > beta))
        || (delta >= -PI && delta < 0.0 && (theta < beta || theta > alpha));
    if misses {
        return None;
    }
    if alpha == beta {
        // p lies on the edge's line with both ends on the same side.
        return (theta == alpha).then_some(if dist_a < dist_b { dist_a } else { dist_b });
    }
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
}

/// Distance from `p` along bearing `theta` to the first edge of one polygon, or −1 if the ray
/// meets none (`cbwall.cpp` `distance(p, theta)`, `physics.md` §5).
///
/// Edges are visited from (last → first) on. An edge counts when the bearing lies within the
/// angle the edge subtends from `p` (end points included); the distance is then to the
/// intersection of the two infinite lines, computed with `tan` exactly as the original does.
///
/// Speed-up with the same result: edges (and whole polygons) that [`clearly_missed`] the ray are
/// skipped before their bearings (`atan2`) are computed; the test
/// `ray_miss_test_changes_nothing` compares this with the unpruned loop.
pub(crate) fn polygon_ray_distance(corners: &[Point], ray: &Ray) -> f64 {
    let Some(&last) = corners.last() else {
        return -1.0;
    };
    let p = ray.p;
    let first_side = ray.side(corners[0]);
    if first_side.0 != 0 && corners.iter().all(|&q| ray.side(q).0 == first_side.0) {
        return -1.0;
    }
    if corners.iter().all(|&q| ray.side(q).1) {
        return -1.0;
    }
    let mut a = last;
    let mut side_a = ray.side(a);
    // Bearing and distance of `a`, computed when first needed (pure, so recomputing is exact).
    let mut polar_a: Option<(f64, f64)> = None;
    let mut min = -1.0;
    for &b in corners {
        let side_b = ray.side(b);
        if clearly_missed(side_a, side_b) {
            a = b;
            side_a = side_b;
            polar_a = None;
            continue;
        }
        let (alpha, dist_a) = polar_a.unwrap_or_else(|| (p.bearing_to(a), p.distance_to(a)));
        let (beta, dist_b) = (p.bearing_to(b), p.distance_to(b));
        if let Some(dist) = edge_hit(ray, a, alpha, dist_a, b, beta, dist_b) {
            if min == -1.0 || dist < min {
                min = dist;
            }
        }
        a = b;
        side_a = side_b;
        polar_a = Some((beta, dist_b));
    }
    min
}

/// [`polygon_ray_distance`] without the miss test: the original's loop, for tests.
#[cfg(test)]
pub(crate) fn polygon_ray_distance_unpruned(corners: &[Point], ray: &Ray) -> f64 {
    let Some(&last) = corners.last() else {
        return -1.0;
    };
    let p = ray.p;
    let mut a = last;
    let mut alpha = p.bearing_to(a);
    let mut dist_a = p.distance_to(a);
    let mut min = -1.0;
    for &b in corners {
        let beta = p.bearing_to(b);
        let dist_b = p.distance_to(b);
        if let Some(dist) = edge_hit(ray, a, alpha, dist_a, b, beta, dist_b) {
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
///
/// The two early-exit queries skip walls that cannot change their answer ([`far_walls`]).
#[derive(Debug, Clone)]
pub(crate) struct Walls<'a> {
    border: [Point; 4],
    inner: &'a [Wall],
    width: f64,
    height: f64,
    /// What the far-wall skip knows of the walls (built here, or prepared once by the caller).
    far: Cow<'a, FarWalls>,
}

impl<'a> Walls<'a> {
    /// The walls of `lab`, with the implicit border prepended (`physics.md` §1.3).
    pub(crate) fn new(lab: &'a Lab) -> Self {
        Self::with_far(lab, Cow::Owned(FarWalls::new(lab)))
    }

    /// [`Walls::new`] with the far-wall data prepared once for many queries
    /// ([`FarWalls::new`] of the same lab).
    pub(crate) fn prepared(lab: &'a Lab, far: &'a FarWalls) -> Self {
        Self::with_far(lab, Cow::Borrowed(far))
    }

    fn with_far(lab: &'a Lab, far: Cow<'a, FarWalls>) -> Self {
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
            far,
        }
    }

    /// The same walls, always visited one by one (to compare with the far-wall skip).
    pub(crate) fn without_skip(mut self) -> Self {
        self.far.to_mut().skip = false;
        self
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
    /// (`cblab.cpp` `wallDistance(p)`). The queries use the early-exit forms
    /// [`distance_below`](Self::distance_below) and
    /// [`ray_blocked_before`](Self::ray_blocked_before); the full forms check them in tests.
    #[cfg(test)]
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
    #[cfg(test)]
    pub(crate) fn ray_distance(&self, p: Point, dir: f64) -> f64 {
        let ray = Ray::new(p, dir);
        let mut min = -1.0;
        for corners in self.iter() {
            let dist = polygon_ray_distance_unpruned(corners, &ray);
            if dist != -1.0 && (min == -1.0 || dist < min) {
                min = dist;
            }
        }
        min
    }

    /// Whether [`distance`](Self::distance)`(p) < limit`, stopping at the first wall that
    /// proves it (the minimum is below `limit` iff W + H or some wall is; `NaN`s never count).
    /// Far walls are skipped (see the type's documentation).
    pub(crate) fn distance_below(&self, p: Point, limit: f64) -> bool {
        if self.width + self.height < limit || polygon_distance(&self.border, p) < limit {
            return true;
        }
        self.inner_distance_below(p, limit)
    }

    /// Whether [`ray_distance`](Self::ray_distance)`(p, dir)` is a hit closer than `limit`,
    /// i.e. `d >= 0 && d < limit`, stopping as soon as the answer is fixed. Far walls are
    /// skipped (see the type's documentation).
    pub(crate) fn ray_blocked_before(&self, p: Point, dir: f64, limit: f64) -> bool {
        let ray = Ray::new(p, dir);
        self.ray_blocked_skipping(&ray, limit)
            .unwrap_or_else(|| self.ray_blocked_every_wall(&ray, limit))
    }

    /// [`ray_blocked_before`](Self::ray_blocked_before) visiting every wall in order: the running
    /// minimum never grows, and once it is `NaN` it stays `NaN` (not a hit).
    fn ray_blocked_every_wall(&self, ray: &Ray, limit: f64) -> bool {
        let mut min = -1.0;
        for corners in self.iter() {
            let dist = polygon_ray_distance(corners, ray);
            if dist != -1.0 && (min == -1.0 || dist < min) {
                min = dist;
                if min.is_nan() {
                    return false;
                }
                if min >= 0.0 && min < limit {
                    return true;
                }
            }
        }
        min >= 0.0 && min < limit
    }

    /// Line of sight from `i` to `f` (`cblab.cpp:214-231`): false iff the ray from `i` towards
    /// `f` meets a wall edge strictly closer than `f`.
    pub(crate) fn reachable(&self, i: Point, f: Point) -> bool {
        let dir_if = f.minus(i).bearing();
        let dist_if = i.distance_to(f);
        !self.ray_blocked_before(i, dir_if, dist_if)
    }

    /// Line of sight for the robot's body (`cblab.cpp` `reachableRobot`): both ends at least
    /// 0.999·radius from every wall, and the centre line plus the two lines offset sideways by
    /// 0.999·radius all [`reachable`](Self::reachable).
    ///
    /// The tests are pure, so they run cheapest-to-fail first: the centre line, then the ends.
    pub(crate) fn reachable_robot(&self, i: Point, f: Point) -> bool {
        let clearance = ROBOT_RADIUS * 0.999;
        if !self.reachable(i, f) {
            return false;
        }
        if self.distance_below(i, clearance) || self.distance_below(f, clearance) {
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
        let ray = |theta| Ray::new(p(1.0, 1.0), theta);
        let d = polygon_ray_distance(&r.corners, &ray(0.0));
        assert!((d - 2.9).abs() < 1e-12, "{d}");
        assert_eq!(polygon_ray_distance(&r.corners, &ray(PI)), -1.0);
        assert_eq!(polygon_ray_distance(&r.corners, &ray(FRAC_PI_2)), -1.0);
        // Bearings outside [−π, π] are folded first.
        let d_folded = polygon_ray_distance(&r.corners, &ray(2.0 * PI));
        assert!((d_folded - 2.9).abs() < 1e-12, "{d_folded}");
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
    fn early_exit_queries_agree_with_the_full_minimum() {
        // A C3-like jumble of pieces; probe a deterministic spread of points and bearings,
        // including points on edges and corners (where NaN and coincidences arise).
        let l = lab(vec![
            rect(1.9, 0.0, 2.1, 2.0),
            rect(0.0, 3.9, 6.0, 4.1),
            rect(5.9, 2.0, 6.1, 4.0),
            rect(9.9, 5.9, 14.1, 6.1),
        ]);
        let w = Walls::new(&l);
        let mut checked = 0;
        for xi in 0..=56 {
            for yi in 0..=28 {
                let q = p(
                    f64::from(xi) * 0.5 - 0.1 * f64::from(xi % 3),
                    f64::from(yi) * 0.5,
                );
                for limit in [0.4995, 0.9, 2.0] {
                    assert_eq!(w.distance_below(q, limit), w.distance(q) < limit, "{q:?}");
                }
                for k in 0..16 {
                    let dir = f64::from(k) * PI / 8.0 - PI;
                    let d = w.ray_distance(q, dir);
                    for limit in [0.5, 2.0, 7.0] {
                        let expected = d >= 0.0 && d < limit;
                        assert_eq!(w.ray_blocked_before(q, dir, limit), expected, "{q:?} {dir}");
                        checked += 1;
                    }
                }
            }
        }
        assert_eq!(checked, 57 * 29 * 16 * 3);
    }

    #[test]
    fn ray_miss_test_changes_nothing() {
        // Rays from a grid of origins (on edges, corners, inside walls and in the open) in 64
        // bearings plus the exact bearing of every corner (rays through corners and along edges,
        // where the original's coincidence branches act): pruned and unpruned agree bit for bit.
        let walls = [
            rect(1.9, 0.0, 2.1, 2.0),
            rect(0.0, 3.9, 6.0, 4.1),
            Wall {
                height: 4.0,
                corners: vec![p(8.0, 1.0), p(11.0, 2.5), p(9.0, 5.0)],
            },
        ];
        let l = lab(walls.to_vec());
        let w = Walls::new(&l);
        let all_corners: Vec<Point> = w.iter().flatten().copied().collect();
        let mut compared = 0;
        for xi in 0..=40 {
            for yi in 0..=24 {
                let q = p(f64::from(xi) * 0.3, f64::from(yi) * 0.25);
                let bearings = (0..64)
                    .map(|k| f64::from(k) * PI / 32.0 - PI)
                    .chain(all_corners.iter().map(|&c| q.bearing_to(c)))
                    .chain([PI, -PI, FRAC_PI_2, -FRAC_PI_2]);
                for theta in bearings {
                    let ray = Ray::new(q, theta);
                    for corners in w.iter() {
                        let pruned = polygon_ray_distance(corners, &ray);
                        let full = polygon_ray_distance_unpruned(corners, &ray);
                        assert_eq!(pruned.to_bits(), full.to_bits(), "{q:?} θ={theta}");
                        compared += 1;
                    }
                }
            }
        }
        assert!(compared > 100_000, "{compared}");
    }

    #[test]
    fn point_distance_uses_faces_and_corners() {
        let r = rect(1.9, 0.0, 2.1, 2.0);
        assert!((polygon_distance(&r.corners, p(1.0, 1.0)) - 0.9).abs() < 1e-12);
        let d = polygon_distance(&r.corners, p(2.1 + 0.3, 2.0 + 0.4));
        assert!((d - 0.5).abs() < 1e-12, "{d}");
    }
}
