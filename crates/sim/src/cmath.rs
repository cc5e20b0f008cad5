//! The C arithmetic of the original that results depend on bit for bit (`physics.md` §0, §1.1).
//!
//! * the `M_PI` constants as the C expressions round them ([`PI_6`] is `M_PI/6`, not the correctly
//!   rounded π/6);
//! * [`floor`], and the rounding [`rnd`] / [`rnd1`] (`floor(v + 0.5)`: halves go up);
//! * the two angle normalisations: [`wrap1`], the one-shot wrap of headings and bearings, and
//!   [`normalize_loops`], the `while`-loop form used only by the ray query; [`angle_between`], the
//!   once-folded absolute difference of the IR cone tests; [`degrees`].
//!
//! Each is written once here; every stage of the simulator uses these.

/// `M_PI`.
pub(crate) const PI: f64 = std::f64::consts::PI;
/// `M_PI/6`, as the C expression rounds it (not the correctly rounded π/6).
pub(crate) const PI_6: f64 = PI / 6.0;
/// `M_PI/3`, the default angle of IR sensors 1 and 2.
pub(crate) const PI_3: f64 = PI / 3.0;
/// `2*M_PI`.
pub(crate) const TWO_PI: f64 = 2.0 * PI;

/// The one-shot wrap: `a > π → a − 2π`, else `a < −π → a + 2π`.
#[inline]
pub(crate) fn wrap1(a: f64) -> f64 {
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
pub(crate) fn normalize_loops(mut a: f64) -> f64 {
    while a > PI {
        a -= TWO_PI;
    }
    while a < -PI {
        a += TWO_PI;
    }
    a
}

/// `|a − b|`, replaced by `2π − |a − b|` when above π: the angle between two directions as the
/// corner test (`cbwall.cpp:247-272`) and the robot test of the IR sensor (`cbsensor.cpp:349-392`)
/// fold it, once.
#[inline]
pub(crate) fn angle_between(a: f64, b: f64) -> f64 {
    let delta = (a - b).abs();
    if delta > PI {
        TWO_PI - delta
    } else {
        delta
    }
}

/// `floor(v)`, exactly as C's, for every input (±0, NaN and ±∞ pass through). Written out
/// because `f64::floor` is a library call on baseline x86-64, and this one is on the hot path.
#[inline]
pub(crate) fn floor(v: f64) -> f64 {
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
pub(crate) fn rnd(v: f64) -> f64 {
    floor(v + 0.5)
}

/// `floor(10·v + 0.5) / 10`: rounding to 0.1 as the IR sensor and the GPS do.
#[inline]
pub(crate) fn rnd1(v: f64) -> f64 {
    floor(10.0 * v + 0.5) / 10.0
}

/// Degrees of a heading as `cbRobot::Degrees()` computes them: `θ·180/π`.
#[inline]
pub(crate) fn degrees(theta: f64) -> f64 {
    theta * 180.0 / PI
}

#[cfg(test)]
mod tests {
    use super::*;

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
    fn the_fold_is_symmetric_and_once() {
        assert_eq!(angle_between(0.1, -0.1), 0.2);
        assert_eq!(angle_between(-0.1, 0.1), 0.2);
        assert_eq!(angle_between(3.0, -3.0), TWO_PI - 6.0);
        assert!(angle_between(f64::NAN, 0.0).is_nan());
    }
}
