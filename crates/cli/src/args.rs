//! What the command line parses beyond clap's own types: value parsers whose errors read like a
//! sentence (`--seeds must be at least 1`, instead of clap's `0 is not in 1..=4294967295`), and
//! the enum-like flags as [`clap::ValueEnum`]s ([`Scoring`]).
//!
//! Each parser returns a closure clap accepts as `value_parser = …`; clap prefixes the message
//! with the flag and the value (`invalid value '0' for '--seeds <N>': must be at least 1`).
use std::fmt::Display;
use std::str::FromStr;

use ciberpath_sim::ScoringMode;

/// `serve --scoring N`: the original's scoring modes by number (`protocol.md` §4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Scoring {
    /// 0: [`ScoringMode::Competitive`].
    #[value(name = "0", help = "competitive")]
    Competitive,
    /// 1: [`ScoringMode::Control`].
    #[value(name = "1", help = "control (C1)")]
    Control,
    /// 2: [`ScoringMode::Mapping`].
    #[value(name = "2", help = "mapping (C2: mapping.out)")]
    Mapping,
    /// 3: [`ScoringMode::Planning`].
    #[value(name = "3", help = "planning (C3–C5: planning.out)")]
    Planning,
}

impl From<Scoring> for ScoringMode {
    fn from(scoring: Scoring) -> ScoringMode {
        match scoring {
            Scoring::Competitive => ScoringMode::Competitive,
            Scoring::Control => ScoringMode::Control,
            Scoring::Mapping => ScoringMode::Mapping,
            Scoring::Planning => ScoringMode::Planning,
        }
    }
}

impl From<ScoringMode> for Scoring {
    fn from(mode: ScoringMode) -> Scoring {
        match mode {
            ScoringMode::Competitive => Scoring::Competitive,
            ScoringMode::Control => Scoring::Control,
            ScoringMode::Mapping => Scoring::Mapping,
            ScoringMode::Planning => Scoring::Planning,
        }
    }
}

/// A number of type `T` no smaller than `min`.
pub fn at_least<T>(min: T) -> impl Fn(&str) -> Result<T, String> + Clone + Send + Sync + 'static
where
    T: FromStr + PartialOrd + Display + Copy + Send + Sync + 'static,
{
    move |text| {
        let range = format!("at least {min}");
        let value = number::<T>(text, &range)?;
        if value < min {
            return Err(format!("must be {range}"));
        }
        Ok(value)
    }
}

/// A number of type `T` from `min` to `max`, both included.
pub fn between<T>(
    min: T,
    max: T,
) -> impl Fn(&str) -> Result<T, String> + Clone + Send + Sync + 'static
where
    T: FromStr + PartialOrd + Display + Copy + Send + Sync + 'static,
{
    move |text| {
        let range = format!("from {min} to {max}");
        let value = number::<T>(text, &range)?;
        // `!(a <= b)` rather than `a > b`, so a NaN is refused too.
        if !(min <= value && value <= max) {
            return Err(format!("must be {range}"));
        }
        Ok(value)
    }
}

/// `text` as a `T`; when it is not one, the message says why in terms of `range` ("at least 1"):
/// a fraction where a whole number is wanted, a negative or too large number for the type, or no
/// number at all.
fn number<T: FromStr>(text: &str, range: &str) -> Result<T, String> {
    let text = text.trim();
    if let Ok(value) = text.parse::<T>() {
        return Ok(value);
    }
    match text.parse::<f64>() {
        Ok(x) if x.fract() != 0.0 => Err(format!("must be a whole number, {range}")),
        Ok(x) if x < 0.0 => Err(format!("must be {range}")),
        Ok(_) => Err(format!("is too large: it must be {range}")),
        Err(_) => Err(format!("`{text}` is not a number: it must be {range}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scoring_numbers_are_the_originals_modes_both_ways() {
        use clap::ValueEnum as _;
        for (n, mode) in [
            ("0", ScoringMode::Competitive),
            ("1", ScoringMode::Control),
            ("2", ScoringMode::Mapping),
            ("3", ScoringMode::Planning),
        ] {
            let scoring = Scoring::from_str(n, false).expect(n);
            assert_eq!(ScoringMode::from(scoring), mode);
            assert_eq!(Scoring::from(mode), scoring);
        }
        assert!(Scoring::from_str("4", false).is_err());
    }

    #[test]
    fn at_least_accepts_the_bound_and_refuses_below_it_in_words() {
        let parse = at_least(1u32);
        assert_eq!(parse("1"), Ok(1));
        assert_eq!(parse("40"), Ok(40));
        assert_eq!(parse("0"), Err("must be at least 1".to_string()));
        assert_eq!(parse("-3"), Err("must be at least 1".to_string()));
        assert_eq!(
            parse("2.5"),
            Err("must be a whole number, at least 1".to_string())
        );
        assert_eq!(
            parse("x"),
            Err("`x` is not a number: it must be at least 1".to_string())
        );
        assert_eq!(
            parse("99999999999"),
            Err("is too large: it must be at least 1".to_string())
        );
    }

    #[test]
    fn between_includes_both_ends_and_refuses_nan() {
        let parse = between(0.0f64, 1.0);
        assert_eq!(parse("0"), Ok(0.0));
        assert_eq!(parse("1"), Ok(1.0));
        assert_eq!(parse("1.5"), Err("must be from 0 to 1".to_string()));
        assert!(parse("NaN").is_err());
        assert_eq!(between(0u8, 3)("4"), Err("must be from 0 to 3".to_string()));
    }
}
