//! C `printf` number formatting in the C locale (`protocol.md` §0.2).
//!
//! The original simulator builds every message with `sprintf`, and its log with `ostream <<`,
//! whose default double format is the same as `%g`. These functions reproduce glibc's output
//! byte for byte:
//!
//! * [`g`]: `%g` — 6 significant digits, trailing zeros and a trailing point removed, the
//!   exponent form `d.ddddde±XX` (at least two exponent digits) when the decimal exponent X of
//!   the rounded value is < −4 or ≥ 6; [`g_prec`] is `%.Pg`;
//! * [`f`]: `%f` — 6 decimals;
//! * [`d`] and [`u`]: `%d` and `%u` of a 32-bit C integer holding the value, i.e. the value
//!   wrapped to `i32` or `u32` (so `u(-5)` is `"4294967291"`, 2³² − 5).
//!
//! Signs follow C: `-0.0` prints `-0` (`%g`) and `-0.000000` (`%f`), a negative value that rounds
//! to zero keeps its minus sign, infinities are `inf`/`-inf`, and a NaN is `nan`, or `-nan` when
//! its sign bit is set (glibc prints the sign of a NaN; `0.0/0.0` on x86-64 is such a `-nan`).
//!
//! Rounding: Rust's exact float formatting rounds the exact binary value half-to-even, as glibc
//! does in the default rounding mode. The tests compare against a table printed by glibc
//! (`tests/data/cfmt_table.txt`, generator beside it).

/// `%g`: 6 significant digits.
///
/// ```
/// use ciberpath_proto::cfmt::g;
/// assert_eq!(g(843.2), "843.2");
/// assert_eq!(g(1234567.0), "1.23457e+06");
/// assert_eq!(g(0.00001), "1e-05");
/// assert_eq!(g(-0.0), "-0");
/// ```
pub fn g(v: f64) -> String {
    g_prec(v, 6)
}

/// `%.Pg`: `precision` significant digits (0 is treated as 1, as C does).
pub fn g_prec(v: f64, precision: usize) -> String {
    if let Some(special) = non_finite(v) {
        return special;
    }
    let p = precision.max(1);
    let sign = if v.is_sign_negative() { "-" } else { "" };
    let a = v.abs();
    if a == 0.0 {
        return format!("{sign}0");
    }
    // The exponent X is the one of the %e conversion at precision P−1 (after rounding).
    let sci = format!("{:.*e}", p - 1, a);
    let (mantissa, exp) = split_exponent(&sci);
    let p_i = i64::try_from(p).unwrap_or(i64::MAX);
    if exp < -4 || exp >= p_i {
        let mantissa = strip_fraction_zeros(mantissa);
        let exp_sign = if exp < 0 { '-' } else { '+' };
        format!("{sign}{mantissa}e{exp_sign}{:02}", exp.unsigned_abs())
    } else {
        // Here −4 ≤ X < P, so P − 1 − X is in 0..=P+3.
        let decimals = usize::try_from(p_i - 1 - exp).unwrap_or(0);
        let fixed = format!("{a:.decimals$}");
        format!("{sign}{}", strip_fraction_zeros(&fixed))
    }
}

/// `%f`: 6 decimals.
///
/// ```
/// use ciberpath_proto::cfmt::f;
/// assert_eq!(f(std::f64::consts::PI), "3.141593");
/// assert_eq!(f(-0.0), "-0.000000");
/// ```
pub fn f(v: f64) -> String {
    if let Some(special) = non_finite(v) {
        return special;
    }
    let sign = if v.is_sign_negative() { "-" } else { "" };
    format!("{sign}{:.6}", v.abs())
}

/// `%d` of the value stored in a C `int` (wrapped to 32 bits).
pub fn d(v: i64) -> String {
    // Truncation to the low 32 bits is the C conversion being reproduced.
    (v as i32).to_string()
}

/// `%u` of the value stored in a C `unsigned int` (wrapped to 32 bits): −k prints as 2³² − k.
///
/// ```
/// use ciberpath_proto::cfmt::u;
/// assert_eq!(u(-5), "4294967291");
/// assert_eq!(u(400), "400");
/// ```
pub fn u(v: i64) -> String {
    // Truncation to the low 32 bits is the C conversion being reproduced.
    (v as u32).to_string()
}

/// `inf`, `-inf`, `nan`, `-nan` as glibc prints them, or `None` for a finite value.
fn non_finite(v: f64) -> Option<String> {
    if v.is_nan() {
        Some(if v.is_sign_negative() { "-nan" } else { "nan" }.to_string())
    } else if v.is_infinite() {
        Some(if v < 0.0 { "-inf" } else { "inf" }.to_string())
    } else {
        None
    }
}

/// Splits Rust's `d.ddde-5` form into the mantissa text and the exponent.
fn split_exponent(sci: &str) -> (&str, i64) {
    match sci.split_once('e') {
        Some((mantissa, exp)) => (mantissa, exp.parse().unwrap_or(0)),
        None => (sci, 0),
    }
}

/// Removes trailing zeros of a fraction, and the point if nothing is left after it.
fn strip_fraction_zeros(text: &str) -> &str {
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.')
    } else {
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The glibc table: bits, %g, %.1g, %.3g, %.10g, %.17g, %f.
    const C_TABLE: &str = include_str!("../tests/data/cfmt_table.txt");

    #[test]
    fn matches_every_glibc_line_of_the_table() {
        let mut checked = 0;
        for line in C_TABLE.lines() {
            let fields: Vec<&str> = line.split('\t').collect();
            assert_eq!(fields.len(), 7, "malformed table line {line:?}");
            let bits = u64::from_str_radix(fields[0], 16).expect("hex bits");
            let v = f64::from_bits(bits);
            assert_eq!(g(v), fields[1], "%g of {v:e} ({bits:016x})");
            assert_eq!(g_prec(v, 1), fields[2], "%.1g of {v:e}");
            assert_eq!(g_prec(v, 3), fields[3], "%.3g of {v:e}");
            assert_eq!(g_prec(v, 10), fields[4], "%.10g of {v:e}");
            assert_eq!(g_prec(v, 17), fields[5], "%.17g of {v:e}");
            if fields[6] != "-" {
                assert_eq!(f(v), fields[6], "%f of {v:e}");
            }
            checked += 1;
        }
        assert!(checked > 6000, "the table has {checked} lines");
    }

    #[test]
    #[allow(
        clippy::approx_constant,
        reason = "1.5708 is the literal of the C5 config"
    )]
    fn known_c_outputs_from_the_spec() {
        let cases = [
            (843.2, "843.2"),
            (1000.05, "1000.05"),
            (1234567.0, "1.23457e+06"),
            (0.0001, "0.0001"),
            (0.00001, "1e-05"),
            (3.78146, "3.78146"),
            (100.0, "100"),
            (-0.965477, "-0.965477"),
            (10.9952, "10.9952"),
            (1e6, "1e+06"),
            (999999.0, "999999"),
            (999999.5, "1e+06"),
            (-0.0, "-0"),
            (1e100, "1e+100"),
        ];
        for (v, text) in cases {
            assert_eq!(g(v), text, "%g of {v}");
        }
        assert_eq!(f(std::f64::consts::PI), "3.141593");
        assert_eq!(f(1.5708), "1.570800");
        assert_eq!(g(f64::INFINITY), "inf");
        assert_eq!(g(f64::NEG_INFINITY), "-inf");
        assert_eq!(g(f64::NAN), "nan");
        assert_eq!(g(-f64::NAN), "-nan");
    }

    #[test]
    fn integers_wrap_like_32_bit_c_integers() {
        assert_eq!(d(-5), "-5");
        assert_eq!(d(4_294_967_295), "-1");
        assert_eq!(u(-1), "4294967295");
        assert_eq!(u(-5), "4294967291");
        assert_eq!(u(4_294_967_296), "0");
        assert_eq!(d(i64::from(i32::MIN)), "-2147483648");
    }

    proptest! {
        /// %g keeps 6 significant digits: reading it back is within half a unit of the 6th
        /// digit, and the text has no trailing zeros in a fraction.
        #[test]
        fn g_reads_back_within_rounding(v in prop::num::f64::NORMAL | prop::num::f64::SUBNORMAL) {
            let text = g(v);
            let back: f64 = text.parse().expect("%g output parses");
            let scale = 10f64.powi(v.abs().log10().floor() as i32 - 5);
            prop_assert!((back - v).abs() <= scale * 0.5 * (1.0 + 1e-9) + f64::MIN_POSITIVE,
                "{v:e} -> {text}");
            let mantissa = text.split('e').next().unwrap_or("");
            prop_assert!(!(mantissa.contains('.') && mantissa.ends_with('0')), "{text}");
            prop_assert!(!mantissa.ends_with('.'), "{text}");
        }

        /// %f has exactly 6 decimals and reads back within 5e-7.
        #[test]
        fn f_has_six_decimals(v in -1e12f64..1e12) {
            let text = f(v);
            let (_, frac) = text.split_once('.').expect("a point");
            prop_assert_eq!(frac.len(), 6);
            let back: f64 = text.parse().expect("parses");
            prop_assert!((back - v).abs() <= 5e-7 * (1.0 + 1e-9) + v.abs() * 1e-15);
        }
    }
}
