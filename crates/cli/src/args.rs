//! Value parsers for the command line whose errors read like a sentence: `--seeds must be at
//! least 1`, `--scoring must be from 0 to 3`, instead of clap's `0 is not in 1..=4294967295`.
//!
//! Each returns a closure clap accepts as `value_parser = …`; clap prefixes the message with the
//! flag and the value (`invalid value '0' for '--seeds <N>': must be at least 1`).
use std::fmt::Display;
use std::str::FromStr;

/// A number of type `T` no smaller than `min`.
pub fn at_least<T>(min: T) -> impl Fn(&str) -> Result<T, String> + Clone + Send + Sync + 'static
where
    T: FromStr + PartialOrd + Display + Copy + Send + Sync + 'static,
{
    move |text| {
        let value = number::<T>(text)?;
        if value < min {
            return Err(format!("must be at least {min}"));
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
        let value = number::<T>(text)?;
        // `!(a <= b)` rather than `a > b`, so a NaN is refused too.
        if !(min <= value && value <= max) {
            return Err(format!("must be from {min} to {max}"));
        }
        Ok(value)
    }
}

fn number<T: FromStr>(text: &str) -> Result<T, String> {
    text.trim()
        .parse::<T>()
        .map_err(|_| format!("{text:?} is not a number of the kind expected here"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn at_least_accepts_the_bound_and_refuses_below_it_in_words() {
        let parse = at_least(1u32);
        assert_eq!(parse("1"), Ok(1));
        assert_eq!(parse("40"), Ok(40));
        assert_eq!(parse("0"), Err("must be at least 1".to_string()));
        assert!(parse("-3").is_err());
        assert!(parse("x").unwrap_err().contains("\"x\""));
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
