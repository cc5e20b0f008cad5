//! The few awk semantics the official scorers lean on (POSIX awk as gawk implements it), so that
//! [`super::mapping`] and [`super::planning`] read like the rules of `protocol.md` §4.6–4.7 and
//! not like an interpreter:
//!
//! * records: the text split at `\n`, a final newline ending the last record rather than opening
//!   an empty one;
//! * fields with the default `FS`: runs of blanks (space, tab) separate them, leading and trailing
//!   blanks are dropped (so a `\r` stays glued to the last field, as in gawk);
//! * a field's numeric value: its longest decimal prefix (`strtod`), 0 when there is none;
//! * whether a field "looks numeric" (a *strnum*): the whole field, blanks around it aside, is a
//!   decimal number. A strnum compares with a number numerically, any other string compares as a
//!   string (so `x != 0` holds for the field `"abc"` but not for `"0.0"` nor `"0\r"`);
//! * numbers printed by `print` and string concatenation: an integral value as an integer, any
//!   other through `%.6g` (`OFMT`/`CONVFMT`).

use ciberpath_proto::cfmt;

/// The records of `text` with awk's default `RS` (`"\n"`).
pub(crate) fn records(text: &str) -> Vec<&str> {
    let mut lines: Vec<&str> = text.split('\n').collect();
    if lines.last() == Some(&"") {
        lines.pop();
    }
    lines
}

/// The fields of a record with awk's default `FS` (`" "`: runs of spaces and tabs).
pub(crate) fn fields(record: &str) -> Vec<&str> {
    record
        .split([' ', '\t'])
        .filter(|field| !field.is_empty())
        .collect()
}

/// The length of the longest prefix of `s` that `strtod` reads as a decimal number (sign,
/// digits, an optional fraction, an optional exponent), 0 when there is none.
fn decimal_prefix(s: &str) -> usize {
    let b = s.as_bytes();
    let digits = |mut i: usize| {
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        i
    };
    let mut i = usize::from(matches!(b.first(), Some(b'+' | b'-')));
    let int_end = digits(i);
    let mut end = int_end;
    let mut mantissa = int_end > i;
    i = int_end;
    if b.get(i) == Some(&b'.') {
        let frac_end = digits(i + 1);
        if frac_end > i + 1 || mantissa {
            mantissa = true;
            end = frac_end;
        }
    }
    if !mantissa {
        return 0;
    }
    if matches!(b.get(end), Some(b'e' | b'E')) {
        let mut j = end + 1;
        if matches!(b.get(j), Some(b'+' | b'-')) {
            j += 1;
        }
        let exp_end = digits(j);
        if exp_end > j {
            end = exp_end;
        }
    }
    end
}

/// awk's numeric value of a string: its leading blanks skipped, then its longest decimal prefix;
/// 0 when it has none.
pub(crate) fn number(s: &str) -> f64 {
    let s = s.trim_start_matches([' ', '\t', '\n', '\r', '\x0b', '\x0c']);
    let n = decimal_prefix(s);
    s[..n].parse().unwrap_or(0.0)
}

/// Whether a field looks numeric (a strnum): a decimal number with only blanks around it.
pub(crate) fn looks_numeric(s: &str) -> bool {
    let s = s.trim_matches([' ', '\t', '\n', '\r', '\x0b', '\x0c']);
    !s.is_empty() && decimal_prefix(s) == s.len()
}

/// awk's `field != 0` for a field. A missing or empty field is the empty string, which is not a
/// strnum, so it compares as a string with `"0"` and differs (gawk: `print ($1 != 0)` on an empty
/// record prints 1).
pub(crate) fn differs_from_zero(field: &str) -> bool {
    if looks_numeric(field) {
        number(field) != 0.0
    } else {
        field != "0"
    }
}

/// A number as `print` and concatenation write it: integral values as integers, others `%.6g`.
pub(crate) fn format_number(v: f64) -> String {
    if v.is_finite() && v == v.trunc() && v.abs() < 1e16 {
        // `-0` prints as `-0` in gawk too (it takes the integer path with the sign kept).
        if v == 0.0 && v.is_sign_negative() {
            return "-0".to_string();
        }
        format!("{}", v as i64)
    } else {
        cfmt::g(v)
    }
}

/// `x^n` for a positive integer `n` as gawk computes it (`calc_exp_posint`: by squaring), so the
/// last bit, and with it a `%.6g` rounding, is gawk's: `3110 * 0.85^2` prints `2246.97`.
pub(crate) fn power(x: f64, n: u32) -> f64 {
    let (mut x, mut n, mut mult) = (x, n, 1.0);
    if n == 0 {
        return 1.0;
    }
    while n > 1 {
        if n & 1 == 1 {
            mult *= x;
        }
        x *= x;
        n /= 2;
    }
    mult * x
}

/// An awk array subscript made from a number: the integer's decimal text when it is integral,
/// `None` otherwise (a `%.6g` key such as `"14.5"`, which the scorers' integer-keyed arrays never
/// hold).
pub(crate) fn integer_subscript(v: f64) -> Option<i64> {
    (v.is_finite() && v == v.trunc() && v.abs() < 1e15).then_some(v as i64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_end_at_a_final_newline() {
        assert_eq!(records("a\nb\n"), vec!["a", "b"]);
        assert_eq!(records("a\nb"), vec!["a", "b"]);
        assert_eq!(records("a\n\n"), vec!["a", ""]);
        assert!(records("").is_empty());
    }

    #[test]
    fn fields_split_at_blanks_and_keep_carriage_returns() {
        assert_eq!(fields("  2\t-4  # 1"), vec!["2", "-4", "#", "1"]);
        assert_eq!(fields("0 0\r"), vec!["0", "0\r"]);
        assert!(fields("   ").is_empty());
    }

    #[test]
    fn numbers_are_decimal_prefixes() {
        assert_eq!(number("76.000000"), 76.0);
        assert_eq!(number(" -2abc"), -2.0);
        assert_eq!(number("1e2x"), 100.0);
        assert_eq!(number("1e"), 1.0);
        assert_eq!(number(".5"), 0.5);
        assert_eq!(number("abc"), 0.0);
        assert_eq!(number("-"), 0.0);
        assert!(looks_numeric("0\r") && looks_numeric("-2.5e1") && looks_numeric("3."));
        assert!(!looks_numeric("3a") && !looks_numeric("") && !looks_numeric("."));
    }

    #[test]
    fn comparison_with_zero_is_numeric_only_for_strnums() {
        assert!(!differs_from_zero("0"));
        assert!(!differs_from_zero("0.0"));
        assert!(!differs_from_zero("-0"));
        assert!(differs_from_zero(""));
        assert!(differs_from_zero("abc"));
        assert!(differs_from_zero("0x0"));
        assert!(differs_from_zero("2"));
    }

    #[test]
    fn numbers_print_as_integers_or_six_digits() {
        assert_eq!(format_number(3110.0), "3110");
        assert_eq!(format_number(3110.0 * power(0.85, 2)), "2246.97");
        assert_eq!(format_number(1.0 / 3.0), "0.333333");
        assert_eq!(format_number(-5.0), "-5");
        assert_eq!(integer_subscript(14.0), Some(14));
        assert_eq!(integer_subscript(14.5), None);
    }
}
