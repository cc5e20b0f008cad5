//! Points, bearings and distances as `cbPoint` computes them (`physics.md` §1.1, `cbpoint.cpp`).
//!
//! * [`angle_to`] is `cbPoint::angle(p)`, the bearing from one point to another, and [`angle`]
//!   the vector form `cbPoint::angle()`: `atan2`, except that equal x coordinates (a zero x
//!   component) give exactly ±π/2, so coincident points give −π/2;
//! * [`distance`] is `cbPoint::distance(p)`; [`distance_below`] decides `distance(p, q) < r`
//!   without the square root when the squares are clearly apart;
//! * [`PointOps`] is the vector arithmetic of `cbPoint` that the distance graph builds its
//!   tangents with.
use ciberpath_proto::Point;

use crate::cmath::PI;

/// `cbPoint::angle(p)`: the bearing from `from` to `to`. Equal x coordinates give exactly
/// +π/2 when `to` is above and −π/2 otherwise (coincident points: −π/2).
#[inline]
pub(crate) fn angle_to(from: Point, to: Point) -> f64 {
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

/// `cbPoint::angle()`: the bearing of the vector `v`, exactly ±π/2 when its x component is 0
/// (−π/2 for the zero vector). For finite points `angle(to − from)` equals `angle_to(from, to)`;
/// each query uses the form its original uses.
#[inline]
pub(crate) fn angle(v: Point) -> f64 {
    if v.x == 0.0 {
        if v.y > 0.0 {
            PI / 2.0
        } else {
            -PI / 2.0
        }
    } else {
        v.y.atan2(v.x)
    }
}

/// `cbPoint::distance(p)`: `sqrt(dx² + dy²)` with `dx = self.x − p.x`.
#[inline]
pub(crate) fn distance(from: Point, to: Point) -> f64 {
    let dx = from.x - to.x;
    let dy = from.y - to.y;
    (dx * dx + dy * dy).sqrt()
}

/// `distance(p, q) < r` without the square root when the squares are clearly apart: the
/// correctly rounded square root is monotonic and moves by far less than the relative 1e-12
/// margin.
#[inline]
pub(crate) fn distance_below(p: Point, q: Point, r: f64) -> bool {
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

/// The vector arithmetic of `cbPoint` (`physics.md` §1.1), for the distance graph's tangents.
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
    fn same_as(self, p: Self) -> bool {
        self.x == p.x && self.y == p.y
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_labs::p;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn bearings_follow_cbpoint() {
        assert_eq!(angle_to(p(1.0, 1.0), p(1.0, 1.0)), -PI / 2.0);
        assert_eq!(angle_to(p(1.0, 1.0), p(1.0, 3.0)), PI / 2.0);
        assert_eq!(angle_to(p(1.0, 1.0), p(1.0, -3.0)), -PI / 2.0);
        assert_eq!(angle_to(p(0.0, 0.0), p(-1.0, 0.0)), PI);
        assert_eq!(angle_to(p(0.0, 0.0), p(1.0, 1.0)), PI / 4.0);
        assert_eq!(angle(p(0.0, 2.0)), FRAC_PI_2);
        assert_eq!(angle(p(0.0, -2.0)), -FRAC_PI_2);
        assert_eq!(angle(p(0.0, 0.0)), -FRAC_PI_2);
        assert_eq!(angle(p(-2.0, 0.0)), PI);
    }

    #[test]
    fn both_bearing_forms_agree_on_finite_points() {
        let mut x = 0.37f64;
        for _ in 0..10_000 {
            x = (x * 4099.1).sin();
            let a = p(3.0 * x, (x * 13.0).cos());
            let b = p((x * 7.0).sin(), if x > 0.5 { a.y } else { 2.0 * x });
            let b = if x < -0.5 { p(a.x, b.y) } else { b };
            assert_eq!(
                angle_to(a, b).to_bits(),
                angle(b.minus(a)).to_bits(),
                "{a:?} {b:?}"
            );
        }
    }

    #[test]
    fn distance_below_agrees_with_the_square_root() {
        let mut x = 0.37f64;
        for _ in 0..20_000 {
            x = (x * 4099.1).sin();
            let q = p(2.2 * x, 0.5 * (x * 13.0).cos());
            for r in [0.5, 0.5 + 1e-15, 0.5 - 1e-15, q.y.abs(), q.x.hypot(q.y)] {
                assert_eq!(
                    distance_below(q, p(0.0, 0.0), r),
                    distance(q, p(0.0, 0.0)) < r,
                    "{q:?} {r}"
                );
            }
        }
    }
}
