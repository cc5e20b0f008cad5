//! Plane geometry exactly as the original computes it (`physics.md` §0, §1.1, §4, §5).
//!
//! Every function here is the formula of the C++ source (`cbpoint.cpp`, `cbwall.cpp`), evaluated
//! in the same order so that results are bit-identical on the same libm:
//!
//! * [`angle_to`] is `cbPoint::angle(p)`: `atan2` except that equal x coordinates give exactly
//!   ±π/2 (so coincident points give −π/2);
//! * [`wrap1`] is the one-shot wrap, [`normalize_loops`] the `while`-loop normalisation used only
//!   by the ray query, [`rnd`]/[`rnd1`] are `floor(v+0.5)` rounding;
//! * [`Edge`] holds one polygon side with the quantities the original derives from its two corners
//!   (unit direction, slope, intercept), computed once with the original's expressions:
//!   [`Edge::point_distance`] is the body of `cbWall::distance(p)`, [`Edge::ray_distance`] the
//!   body of `cbWall::distance(p, θ)` (angular edge test, `α == β` case, tan formulation);
//! * [`corner_in_cone`] is the test of `cbWall::cornerDistance`.
//!
//! The `classify_*` functions are fast, *conservative* pre-tests used by the spatial index: they
//! answer "certainly skipped", "certainly taken" or "borderline". Only a borderline answer needs the
//! exact `atan2`-based test; a certain answer is only given when the geometry is more than
//! [`ANGLE_TOLERANCE`] radians away from the decision boundary, far beyond `atan2`'s rounding.
use ciberpath_proto::Point;

/// `M_PI`.
pub const PI: f64 = std::f64::consts::PI;
/// `M_PI/2`, as the C expression rounds it.
pub const PI_2: f64 = PI / 2.0;
/// `M_PI/6`, as the C expression rounds it (not the correctly rounded π/6).
pub const PI_6: f64 = PI / 6.0;
/// `M_PI/3`, the default angle of IR sensors 1 and 2.
pub const PI_3: f64 = PI / 3.0;
/// `2*M_PI`.
pub const TWO_PI: f64 = 2.0 * PI;
/// `3.0*M_PI/2.0`.
pub const THREE_PI_2: f64 = 3.0 * PI / 2.0;

/// Angular distance (radians) from a decision boundary below which the fast pre-tests answer
/// "borderline" and the exact test is run. `atan2` is accurate to about 1e-16.
pub const ANGLE_TOLERANCE: f64 = 1e-9;

/// `cbPoint::angle(p)`: the bearing from `from` to `to`. Equal x coordinates give exactly
/// +π/2 when `to` is above and −π/2 otherwise (coincident points: −π/2).
#[inline]
pub fn angle_to(from: Point, to: Point) -> f64 {
    if from.x == to.x {
        if to.y > from.y {
            PI / 2.0
        } else {
            -PI / 2.0
        }
    } else {
        (to.y - from.y).atan2(to.x - from.x)
    }
}

/// `cbPoint::distance(p)`: `sqrt(dx² + dy²)` with `dx = self.x − p.x`.
#[inline]
pub fn distance(from: Point, to: Point) -> f64 {
    let dx = from.x - to.x;
    let dy = from.y - to.y;
    (dx * dx + dy * dy).sqrt()
}

/// `distance(p, q) < r` without the square root when the squares are clearly apart: the
/// correctly rounded square root is monotonic and moves by far less than the relative 1e-12
/// margin.
#[inline]
pub fn distance_below(p: Point, q: Point, r: f64) -> bool {
    let dx = p.x - q.x;
    let dy = p.y - q.y;
    let s = dx * dx + dy * dy;
    let r2 = r * r;
    if s < r2 * (1.0 - 1e-12) {
        true
    } else if s > r2 * (1.0 + 1e-12) {
        false
    } else {
        s.sqrt() < r
    }
}

/// The one-shot wrap: `a > π → a − 2π`, else `a < −π → a + 2π`.
#[inline]
pub fn wrap1(a: f64) -> f64 {
    if a > PI {
        a - TWO_PI
    } else if a < -PI {
        a + TWO_PI
    } else {
        a
    }
}

/// The `while`-loop normalisation of `cbWall::distance(p, θ)` into [−π, π].
#[inline]
pub fn normalize_loops(mut a: f64) -> f64 {
    while a > PI {
        a -= TWO_PI;
    }
    while a < -PI {
        a += TWO_PI;
    }
    a
}

/// `floor(v)`, exactly as C's, for every input (±0, NaN and ±∞ pass through). Written out
/// because `f64::floor` is a library call on baseline x86-64, and this one is on the hot path.
#[inline]
pub fn floor(v: f64) -> f64 {
    // 2⁵²: from here on every f64 is an integer.
    const INTEGRAL: f64 = 4_503_599_627_370_496.0;
    // `!(a < b)` keeps NaN on this branch.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    let passthrough = !(v.abs() < INTEGRAL) || v == 0.0;
    if passthrough {
        return v;
    }
    // |v| < 2⁵²: the conversion truncates exactly.
    let t = v as i64 as f64;
    if t > v {
        t - 1.0
    } else {
        t
    }
}

/// `floor(v + 0.5)`: halves round towards +∞ (`physics.md` §0).
#[inline]
pub fn rnd(v: f64) -> f64 {
    floor(v + 0.5)
}

/// `floor(10·v + 0.5) / 10`: rounding to 0.1 as the IR sensor and the GPS do.
#[inline]
pub fn rnd1(v: f64) -> f64 {
    floor(10.0 * v + 0.5) / 10.0
}

/// Degrees of a heading as `cbRobot::Degrees()` computes them: `θ·180/π`.
#[inline]
pub fn degrees(theta: f64) -> f64 {
    theta * 180.0 / PI
}

/// The answer of a conservative pre-test.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Class {
    /// The exact test certainly rejects.
    Out,
    /// The exact test certainly accepts.
    In,
    /// Too close to the decision boundary: run the exact test.
    Borderline,
}

/// One side `a → b` of a wall polygon, with the derived quantities of `cbwall.cpp`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Edge {
    /// Start corner.
    pub a: Point,
    /// End corner.
    pub b: Point,
    /// `(b.x − a.x)/|ab|` of `cbWall::distance(p)`.
    pub norm_x: f64,
    /// `(b.y − a.y)/|ab|`.
    pub norm_y: f64,
    /// `(b.y − a.y)/(b.x − a.x)`, the slope of the tan formulation (±∞ or NaN when vertical).
    pub slope: f64,
    /// `a.y − slope·a.x`.
    pub intercept: f64,
    /// Height of the wall the edge belongs to.
    pub height: f64,
    /// True for the first side of its wall (from the last corner to corner 0): its start corner
    /// is the initial minimum of `cbWall::distance(p)`.
    pub first_of_wall: bool,
}

impl Edge {
    /// Derives the edge data from its corners with the original's expressions.
    pub fn new(a: Point, b: Point, height: f64, first_of_wall: bool) -> Edge {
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
    pub fn point_distance(&self, p: Point) -> f64 {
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
    pub fn point_distance_below(&self, p: Point, r: f64) -> bool {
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
    /// already normalised by [`normalize_loops`]: `None` when the side is skipped.
    ///
    /// `tan_theta` must be `theta.tan()`.
    #[inline]
    pub fn ray_distance(&self, p: Point, theta: f64, tan_theta: f64) -> Option<f64> {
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
    pub fn line_intersection_distance(&self, p: Point, theta: f64, tan_theta: f64) -> f64 {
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

/// What the conservative ray pre-test needs of a side, packed for the spatial index.
///
/// The tolerances are scaled by `reach`, an upper bound of `|a − p|₁` and `|b − p|₁` for every
/// origin `p` the side will be tested from, so the test needs no norm of its own: a decision is
/// only taken when it is more than [`ANGLE_TOLERANCE`] radians away from the boundary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RaySide {
    /// Start corner.
    pub a: Point,
    /// `b − a`.
    pub e: Point,
    /// `ANGLE_TOLERANCE · reach`: below it an end is (nearly) on the ray's line.
    pub end_tol: f64,
    /// `ANGLE_TOLERANCE · |e|₁ · reach`: below it the origin is (nearly) on the side's line.
    pub line_tol: f64,
    /// `MIN_SIN_CROSSING · |e|`: below it the crossing is ill conditioned.
    pub min_cross: f64,
}

impl RaySide {
    /// The pre-test data of `edge` for origins within `reach` (L1) of both of its ends.
    pub fn new(edge: &Edge, reach: f64) -> RaySide {
        let e = Point {
            x: edge.b.x - edge.a.x,
            y: edge.b.y - edge.a.y,
        };
        RaySide {
            a: edge.a,
            e,
            end_tol: ANGLE_TOLERANCE * reach,
            line_tol: ANGLE_TOLERANCE * (e.x.abs() + e.y.abs()) * reach,
            min_cross: MIN_SIN_CROSSING * (e.x * e.x + e.y * e.y).sqrt(),
        }
    }

    /// Conservative pre-test of [`Edge::ray_distance`] for the ray from `p` along the unit
    /// vector `d` (the direction of `theta`, to within rounding); `p` must be within the
    /// `reach` given to [`RaySide::new`].
    ///
    /// [`RayTest::Hit`] means the side is certainly not skipped and `α ≠ β`, so the exact result
    /// is [`Edge::line_intersection_distance`]; it carries the distance computed the cheap way,
    /// `t = (a−p)×e / d×e`, and whether the crossing is well conditioned (the ray meets the side
    /// at more than [`MIN_SIN_CROSSING`]), in which case `t` is within [`APPROX_ERROR`] of the
    /// exact result for coordinates up to [`MAX_APPROX_COORD`]. [`RayTest::Out`] means certainly
    /// skipped; decisions too close to call are [`RayTest::Borderline`].
    #[inline]
    pub fn test(&self, p: Point, d: Point) -> RayTest {
        let ap = Point {
            x: self.a.x - p.x,
            y: self.a.y - p.y,
        };
        self.test_from(ap, d)
    }

    /// [`RaySide::test`] for three rays from the same origin.
    #[inline]
    pub fn test3(&self, p: Point, d: &[Point; 3]) -> [RayTest; 3] {
        let ap = Point {
            x: self.a.x - p.x,
            y: self.a.y - p.y,
        };
        [
            self.test_from(ap, d[0]),
            self.test_from(ap, d[1]),
            self.test_from(ap, d[2]),
        ]
    }

    /// [`RaySide::test`] given `ap = a − p`.
    #[inline]
    fn test_from(&self, ap: Point, d: Point) -> RayTest {
        let bp = Point {
            x: ap.x + self.e.x,
            y: ap.y + self.e.y,
        };
        // |ca| = |a − p|·sin(angle between d and a − p), likewise cb.
        let ca = d.x * ap.y - d.y * ap.x;
        let cb = d.x * bp.y - d.y * bp.x;
        // An end (nearly) on the ray's line: the angular test is decided by rounding.
        if ca.abs() <= self.end_tol || cb.abs() <= self.end_tol {
            return RayTest::Borderline;
        }
        // Both ends clearly on the same side: the directions to them do not bracket θ.
        if (ca > 0.0) == (cb > 0.0) {
            return RayTest::Out;
        }
        // The side crosses the ray's line; forward or backward? p's offset from the side's line
        // decides; near zero the directions to a and b are nearly opposite: borderline.
        let ce = ap.x * self.e.y - ap.y * self.e.x;
        if ce.abs() <= self.line_tol {
            return RayTest::Borderline;
        }
        // p + t·d = a + s·e  →  t = cross(ap, e) / cross(d, e), and cross(d, e) = cb − ca.
        let de = cb - ca;
        if (ce > 0.0) != (de > 0.0) {
            return RayTest::Out;
        }
        RayTest::Hit {
            approx: ce / de,
            well_conditioned: de.abs() >= self.min_cross,
        }
    }
}

/// Below this sine of the angle between a ray and a side the crossing is computed exactly.
pub const MIN_SIN_CROSSING: f64 = 0.01;

/// Largest coordinate magnitude for which [`APPROX_ERROR`] holds.
pub const MAX_APPROX_COORD: f64 = 100.0;

/// Bound on |cheap − exact| distance for a well-conditioned crossing with coordinates up to
/// [`MAX_APPROX_COORD`]. Both the cheap cross-product form and the original's tan formulation
/// err by about `ε·C/sin φ` with `C` of the order of the coordinates (≲ 1e3) and `sin φ ≥ 0.01`:
/// ≲ 3e-11. The bound keeps a factor 300 of margin.
pub const APPROX_ERROR: f64 = 1e-8;

/// The answer of [`RaySide::test`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RayTest {
    /// Certainly skipped by the exact test.
    Out,
    /// Certainly a crossing, at about `approx`.
    Hit {
        /// Distance along the ray, computed without the tan formulation.
        approx: f64,
        /// True when `approx` is within [`APPROX_ERROR`] of the exact result.
        well_conditioned: bool,
    },
    /// Too close to the decision boundary: run [`Edge::ray_distance`].
    Borderline,
}

/// The corner test of `cbWall::cornerDistance` (`cbwall.cpp:247-272`): is `corner` seen from `p`
/// within `margin` of direction `dir`? The difference is folded once (`2π − δ` when above π).
#[inline]
pub fn corner_in_cone(p: Point, dir: f64, margin: f64, corner: Point) -> bool {
    let theta = angle_to(p, corner);
    let mut delta = (theta - dir).abs();
    if delta > PI {
        delta = TWO_PI - delta;
    }
    // `if (delta > margin) continue;` — a NaN difference is taken, as in C.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    let seen = !(delta > margin);
    seen
}

/// cos²(π/6 − tolerance): above it (times |v|²) a corner is certainly inside the cone.
const COS2_IN: f64 = 0.750_000_000_866_025_4;
/// cos²(π/6 + tolerance): below it a corner is certainly outside the cone.
const COS2_OUT: f64 = 0.749_999_999_133_974_6;

/// Conservative pre-test of [`corner_in_cone`] with margin π/6, for a direction `dir` in [−π, π]
/// whose unit vector is `d`. With ψ the angle between `d` and `v = corner − p`,
/// cos ψ = d·v/|v|, so the comparisons are made on (d·v)² against cos²(π/6 ∓ tolerance)·|v|².
#[inline]
pub fn classify_corner(p: Point, d: Point, corner: Point) -> Class {
    let v = Point {
        x: corner.x - p.x,
        y: corner.y - p.y,
    };
    let n2 = v.x * v.x + v.y * v.y;
    if n2 == 0.0 {
        return Class::Borderline;
    }
    let dv = d.x * v.x + d.y * v.y;
    if dv > 0.0 && dv * dv > COS2_IN * n2 {
        Class::In
    } else if dv <= 0.0 || dv * dv < COS2_OUT * n2 {
        Class::Out
    } else {
        Class::Borderline
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pt(x: f64, y: f64) -> Point {
        Point { x, y }
    }

    #[test]
    fn angle_special_cases() {
        assert_eq!(angle_to(pt(1.0, 1.0), pt(1.0, 1.0)), -PI / 2.0);
        assert_eq!(angle_to(pt(1.0, 1.0), pt(1.0, 3.0)), PI / 2.0);
        assert_eq!(angle_to(pt(1.0, 1.0), pt(1.0, -3.0)), -PI / 2.0);
        assert_eq!(angle_to(pt(0.0, 0.0), pt(-1.0, 0.0)), PI);
        assert_eq!(angle_to(pt(0.0, 0.0), pt(1.0, 1.0)), PI / 4.0);
    }

    #[test]
    fn floor_matches_the_library_floor() {
        let mut values = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            2.5,
            -2.5,
            1e300,
            -1e300,
            4_503_599_627_370_495.5,
            -4_503_599_627_370_495.5,
            9_007_199_254_740_993.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
        ];
        let mut x = 0.123_456_789f64;
        for _ in 0..10_000 {
            x = (x * 7919.37).sin() * 1e3;
            values.push(x);
            values.push(x.trunc());
        }
        for v in values {
            assert_eq!(floor(v).to_bits(), v.floor().to_bits(), "{v}");
        }
        assert!(floor(f64::NAN).is_nan());
    }

    #[test]
    fn rounding_is_floor_half_up() {
        assert_eq!(rnd(-2.5), -2.0);
        assert_eq!(rnd(2.5), 3.0);
        assert_eq!(rnd(-0.4), -0.0);
        assert_eq!(rnd1(0.55555), 0.6);
        assert_eq!(rnd1(1.0 / 1.8), 0.6);
        assert_eq!(rnd1(-0.05), 0.0);
    }

    #[test]
    fn wraps() {
        assert_eq!(wrap1(PI + 0.5), PI + 0.5 - TWO_PI);
        assert_eq!(wrap1(-PI - 0.5), -PI - 0.5 + TWO_PI);
        assert_eq!(wrap1(PI), PI);
        // One shot only: 4π − 0.1 stays above π.
        assert!(wrap1(4.0 * PI - 0.1) > PI);
        assert!(normalize_loops(4.0 * PI - 0.1) <= PI);
    }

    #[test]
    fn distance_below_agrees_with_the_square_root() {
        let e = Edge::new(pt(0.0, 0.0), pt(2.0, 0.0), 4.0, false);
        let mut x = 0.37f64;
        for _ in 0..20_000 {
            x = (x * 4099.1).sin();
            let p = pt(2.2 * x, 0.5 * (x * 13.0).cos());
            for r in [
                0.5,
                0.5 + 1e-15,
                0.5 - 1e-15,
                p.y.abs(),
                (p.x - 2.0).hypot(p.y),
            ] {
                assert_eq!(
                    e.point_distance_below(p, r),
                    e.point_distance(p) < r,
                    "{p:?} {r}"
                );
            }
        }
    }

    #[test]
    fn point_distance_to_a_side() {
        let e = Edge::new(pt(0.0, 0.0), pt(2.0, 0.0), 4.0, false);
        assert_eq!(e.point_distance(pt(1.0, 0.5)), 0.5);
        assert_eq!(e.point_distance(pt(-3.0, 4.0)), 5.0);
        assert_eq!(e.point_distance(pt(5.0, -4.0)), 5.0);
    }

    #[test]
    fn ray_distance_basic_and_coincident() {
        // Vertical side at x = 2 from y = −1 to y = 1.
        let e = Edge::new(pt(2.0, -1.0), pt(2.0, 1.0), 4.0, false);
        let p = pt(0.0, 0.0);
        assert_eq!(e.ray_distance(p, 0.0, 0.0f64.tan()), Some(2.0));
        assert_eq!(e.ray_distance(p, PI, PI.tan()), None);
        let t = PI / 8.0;
        let d = e.ray_distance(p, t, t.tan()).expect("hit");
        assert!((d - 2.0 / t.cos()).abs() < 1e-12);
        // Collinear side ahead: α == β == 0, distance to the nearer end.
        let c = Edge::new(pt(3.0, 0.0), pt(5.0, 0.0), 4.0, false);
        assert_eq!(c.ray_distance(p, 0.0, 0.0), Some(3.0));
        assert_eq!(c.ray_distance(p, 0.1, 0.1f64.tan()), None);
    }

    #[test]
    fn classify_agrees_with_exact_test_on_clear_cases() {
        let e = Edge::new(pt(2.0, -1.0), pt(2.0, 1.0), 4.0, false);
        let p = pt(0.0, 0.0);
        for k in 0..360 {
            let theta = normalize_loops(f64::from(k) * PI / 180.0 + 0.001);
            let d = pt(theta.cos(), theta.sin());
            let exact = e.ray_distance(p, theta, theta.tan());
            match RaySide::new(&e, 10.0).test(p, d) {
                RayTest::Hit {
                    approx,
                    well_conditioned,
                } => {
                    let exact = exact.expect("hit");
                    if well_conditioned {
                        assert!((approx - exact).abs() <= APPROX_ERROR, "θ={theta}");
                    }
                }
                RayTest::Out => assert!(exact.is_none(), "θ={theta}"),
                RayTest::Borderline => {}
            }
        }
    }

    #[test]
    fn corner_cone_classification() {
        let p = pt(0.0, 0.0);
        let d = pt(1.0, 0.0);
        assert_eq!(classify_corner(p, d, pt(1.0, 0.0)), Class::In);
        assert_eq!(classify_corner(p, d, pt(1.0, 1.0)), Class::Out);
        assert_eq!(classify_corner(p, d, pt(-1.0, 0.0)), Class::Out);
        assert_eq!(classify_corner(p, d, p), Class::Borderline);
        let edge = pt(PI_6.cos(), PI_6.sin());
        assert_eq!(classify_corner(p, d, edge), Class::Borderline);
        assert!(corner_in_cone(p, 0.0, PI_6, pt(1.0, 0.5)));
        assert!(!corner_in_cone(p, 0.0, PI_6, pt(1.0, 0.6)));
    }
}
