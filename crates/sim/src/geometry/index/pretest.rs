//! The index's conservative pre-tests (`physics.md` §5): fast answers "certainly skipped",
//! "certainly taken" or "borderline" to the exact tests of [`Edge::ray_distance`] and
//! [`corner_in_cone`](crate::geometry::edge::corner_in_cone).
//!
//! Only a borderline answer needs the exact `atan2`-based test; a certain answer is only given
//! when the geometry is more than [`ANGLE_TOLERANCE`] radians away from the decision boundary,
//! far beyond `atan2`'s rounding. A certain ray hit carries a cheap distance
//! `t = (a−p)×e / d×e`, within [`APPROX_ERROR`] of the exact one when the crossing is well
//! conditioned.
use ciberpath_proto::Point;

use crate::geometry::edge::Edge;

/// Angular distance (radians) from a decision boundary below which the fast pre-tests answer
/// "borderline" and the exact test is run. `atan2` is accurate to about 1e-16.
pub(crate) const ANGLE_TOLERANCE: f64 = 1e-9;

/// The answer of a conservative pre-test.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Class {
    /// The exact test certainly rejects.
    Out,
    /// The exact test certainly accepts.
    In,
    /// Too close to the decision boundary: run the exact test.
    Borderline,
}

/// What the conservative ray pre-test needs of a side, packed for the index.
///
/// The tolerances are scaled by `reach`, an upper bound of `|a − p|₁` and `|b − p|₁` for every
/// origin `p` the side will be tested from, so the test needs no norm of its own: a decision is
/// only taken when it is more than [`ANGLE_TOLERANCE`] radians away from the boundary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RaySide {
    /// Start corner.
    pub(crate) a: Point,
    /// `b − a`.
    pub(crate) e: Point,
    /// `ANGLE_TOLERANCE · reach`: below it an end is (nearly) on the ray's line.
    end_tol: f64,
    /// `ANGLE_TOLERANCE · |e|₁ · reach`: below it the origin is (nearly) on the side's line.
    line_tol: f64,
    /// `MIN_SIN_CROSSING · |e|`: below it the crossing is ill conditioned.
    min_cross: f64,
}

impl RaySide {
    /// The pre-test data of `edge` for origins within `reach` (L1) of both of its ends.
    pub(crate) fn new(edge: &Edge, reach: f64) -> RaySide {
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
    pub(crate) fn test(&self, p: Point, d: Point) -> RayTest {
        let ap = Point {
            x: self.a.x - p.x,
            y: self.a.y - p.y,
        };
        self.test_from(ap, d)
    }

    /// [`RaySide::test`] for three rays from the same origin.
    #[inline]
    pub(crate) fn test3(&self, p: Point, d: &[Point; 3]) -> [RayTest; 3] {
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

    /// Whether `p` is within the tolerance of this side's line, where the original's
    /// intersection can be NaN or ill conditioned for a ray along the line.
    #[inline]
    pub(crate) fn near_line(&self, p: Point) -> bool {
        let ap = Point {
            x: self.a.x - p.x,
            y: self.a.y - p.y,
        };
        (ap.x * self.e.y - ap.y * self.e.x).abs() <= self.line_tol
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
pub(crate) const MIN_SIN_CROSSING: f64 = 0.01;

/// Largest coordinate magnitude for which [`APPROX_ERROR`] holds.
pub(crate) const MAX_APPROX_COORD: f64 = 100.0;

/// Bound on |cheap − exact| distance for a well-conditioned crossing with coordinates up to
/// [`MAX_APPROX_COORD`]. Both the cheap cross-product form and the original's tan formulation
/// err by about `ε·C/sin φ` with `C` of the order of the coordinates (≲ 1e3) and `sin φ ≥ 0.01`:
/// ≲ 3e-11. The bound keeps a factor 300 of margin.
pub(crate) const APPROX_ERROR: f64 = 1e-8;

/// The answer of [`RaySide::test`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum RayTest {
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

/// cos²(π/6 − tolerance): above it (times |v|²) a corner is certainly inside the cone.
const COS2_IN: f64 = 0.750_000_000_866_025_4;
/// cos²(π/6 + tolerance): below it a corner is certainly outside the cone.
const COS2_OUT: f64 = 0.749_999_999_133_974_6;

/// Conservative pre-test of [`corner_in_cone`](crate::geometry::edge::corner_in_cone) with
/// margin π/6, for a direction `dir` in [−π, π] whose unit vector is `d`. With ψ the angle
/// between `d` and `v = corner − p`, cos ψ = d·v/|v|, so the comparisons are made on (d·v)²
/// against cos²(π/6 ∓ tolerance)·|v|².
#[inline]
pub(crate) fn classify_corner(p: Point, d: Point, corner: Point) -> Class {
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
    use crate::cmath::{normalize_loops, PI, PI_6};
    use crate::geometry::edge::corner_in_cone;
    use crate::test_labs::p as pt;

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
