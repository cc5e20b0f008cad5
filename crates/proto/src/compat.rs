//! The simulator version whose behaviour is reproduced.
//!
//! `V2022` is the original at v2.2.7.rmi, the version `physics.md` and `protocol.md` describe
//! and the Pathfinder challenge used. `V2026` is the maintained upstream at 528480e
//! (`upstream-2026.md`): the line sensor, the rewritten `Row` parser, scoring modes 4–7,
//! `<Reset/>`. The default is `V2026`, what a user installing the current tools runs.
//!
//! Every place that behaves differently asks this value; nothing else carries a version flag.

use std::fmt;
use std::str::FromStr;

/// Which version of the original simulator to follow.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub enum Compat {
    /// v2.2.7.rmi (2022): `physics.md`, `protocol.md`.
    V2022,
    /// The maintained upstream of 2026 (528480e): `upstream-2026.md`.
    #[default]
    V2026,
}

impl Compat {
    /// Both levels, oldest first.
    pub const ALL: [Compat; 2] = [Compat::V2022, Compat::V2026];

    /// The year as the command line spells it: `"2022"` or `"2026"`.
    pub fn year(self) -> &'static str {
        match self {
            Compat::V2022 => "2022",
            Compat::V2026 => "2026",
        }
    }
}

impl fmt::Display for Compat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.year())
    }
}

/// A compatibility level that is neither `2022` nor `2026`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownCompat(pub String);

impl fmt::Display for UnknownCompat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "unknown compatibility level {:?}: expected 2022 or 2026",
            self.0
        )
    }
}

impl std::error::Error for UnknownCompat {}

impl FromStr for Compat {
    type Err = UnknownCompat;

    fn from_str(text: &str) -> Result<Compat, UnknownCompat> {
        Compat::ALL
            .into_iter()
            .find(|level| level.year() == text.trim())
            .ok_or_else(|| UnknownCompat(text.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn years_parse_to_their_level_and_back() {
        for level in Compat::ALL {
            assert_eq!(level.year().parse::<Compat>(), Ok(level));
            assert_eq!(level.to_string(), level.year());
        }
        assert_eq!(Compat::default(), Compat::V2026);
        assert_eq!(
            "2024".parse::<Compat>(),
            Err(UnknownCompat("2024".to_string()))
        );
    }
}
