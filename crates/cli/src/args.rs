//! What the command line parses beyond clap's own types: value parsers whose errors read like a
//! sentence (`--seeds must be at least 1`, instead of clap's `0 is not in 1..=4294967295`), and
//! the enum-like flags as [`clap::ValueEnum`]s ([`Scoring`], [`Challenge`], [`Strategy`]).
//!
//! Each parser returns a closure clap accepts as `value_parser = …`; clap prefixes the message
//! with the flag and the value (`invalid value '0' for '--seeds <N>': must be at least 1`).
//!
//! [`CompatArg`] is the `--compat 2022|2026` flag of `serve`, `trace`, `run` and `bench`: the one
//! place the command line reads the compatibility level (`upstream-2026.md`), which then travels
//! with the scenario ([`crate::scenario::ScenarioFiles::compat`]).
use std::fmt::Display;
use std::str::FromStr;

use ciberpath_agent::mission::{ExploreOrder, MissionOptions};
use ciberpath_proto::Compat;
use ciberpath_sim::ScoringMode;
use serde::Serialize;

use crate::serve::LinkFaults;

/// `serve --scoring N`: the original's scoring modes by number (`protocol.md` §4,
/// `upstream-2026.md` §8 for 4–7).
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
    /// 4: [`ScoringMode::LineControl2022`].
    #[value(name = "4", help = "line control 2022 (2026 only)")]
    LineControl2022,
    /// 5: [`ScoringMode::LineMapping`].
    #[value(name = "5", help = "line mapping (mapping.out 21 × 49; 2026 only)")]
    LineMapping,
    /// 6: [`ScoringMode::LinePlanning`].
    #[value(name = "6", help = "line planning (planning.out; 2026 only)")]
    LinePlanning,
    /// 7: [`ScoringMode::LineControl2023`].
    #[value(name = "7", help = "line control 2023, 45° lines (2026 only)")]
    LineControl2023,
}

impl From<Scoring> for ScoringMode {
    fn from(scoring: Scoring) -> ScoringMode {
        match scoring {
            Scoring::Competitive => ScoringMode::Competitive,
            Scoring::Control => ScoringMode::Control,
            Scoring::Mapping => ScoringMode::Mapping,
            Scoring::Planning => ScoringMode::Planning,
            Scoring::LineControl2022 => ScoringMode::LineControl2022,
            Scoring::LineMapping => ScoringMode::LineMapping,
            Scoring::LinePlanning => ScoringMode::LinePlanning,
            Scoring::LineControl2023 => ScoringMode::LineControl2023,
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
            ScoringMode::LineControl2022 => Scoring::LineControl2022,
            ScoringMode::LineMapping => Scoring::LineMapping,
            ScoringMode::LinePlanning => Scoring::LinePlanning,
            ScoringMode::LineControl2023 => Scoring::LineControl2023,
        }
    }
}

/// `--challenge c1..c5`: the five challenges of the rmi-2122 assignments (`protocol.md` §3.4,
/// §4.2–4.5), each with its scoring mode, sensors and noise ([`crate::challenge`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, clap::ValueEnum)]
pub enum Challenge {
    /// C1, control: lap the closed loop (scoring 1).
    #[value(
        name = "c1",
        help = "control: lap the loop (scoring 1, no GPS, no compass)"
    )]
    C1,
    /// C2, mapping with GPS (scoring 2).
    #[value(name = "c2", help = "mapping: the .map (scoring 2, GPS, compass)")]
    C2,
    /// C3, planning with GPS (scoring 3).
    #[value(
        name = "c3",
        help = "planning: the .path of the best tour (scoring 3, GPS, compass)"
    )]
    C3,
    /// C4, map and tour without GPS (scoring 3, compass noise 2°).
    #[value(
        name = "c4",
        help = "map and tour (scoring 3, no GPS, compass noise 2°)"
    )]
    C4,
    /// C5, as C4 with the beacon sensor instead of the compass.
    #[value(
        name = "c5",
        help = "map and tour (scoring 3, no GPS, no compass, beacon sensor 90°)"
    )]
    C5,
}

/// `--strategy`: how our agent explores before the token ([`ExploreOrder`]), flag of `agent`,
/// `run` and `bench`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Strategy {
    /// [`ExploreOrder::NorthEastSouthWest`]: the seed's rule.
    #[value(help = "the seed's: first unknown neighbour N, E, S, W, else the nearest")]
    Seed,
    /// [`ExploreOrder::StraightFirst`].
    #[value(help = "as seed, the neighbour straight ahead first")]
    Straight,
    /// [`ExploreOrder::LeastExpectedMoves`].
    #[value(help = "least expected moves to token and home (pockets, shortcuts home)")]
    Expected,
}

impl Strategy {
    /// The strategy of the mission's default options: the flags' default.
    pub fn default_of_mission() -> Strategy {
        Strategy::from(MissionOptions::default().explore_order)
    }

    /// The name on the command line and in the bench JSON.
    pub fn name(self) -> &'static str {
        match self {
            Strategy::Seed => "seed",
            Strategy::Straight => "straight",
            Strategy::Expected => "expected",
        }
    }
}

impl From<Strategy> for ExploreOrder {
    fn from(strategy: Strategy) -> ExploreOrder {
        match strategy {
            Strategy::Seed => ExploreOrder::NorthEastSouthWest,
            Strategy::Straight => ExploreOrder::StraightFirst,
            Strategy::Expected => ExploreOrder::LeastExpectedMoves,
        }
    }
}

impl From<ExploreOrder> for Strategy {
    fn from(order: ExploreOrder) -> Strategy {
        match order {
            ExploreOrder::NorthEastSouthWest => Strategy::Seed,
            ExploreOrder::StraightFirst => Strategy::Straight,
            ExploreOrder::LeastExpectedMoves => Strategy::Expected,
        }
    }
}

/// `--strategy seed|straight|expected`, flattened into a command's arguments.
#[derive(Debug, Clone, Copy, clap::Args)]
pub struct StrategyArg {
    /// How the agent explores before the token is found.
    #[arg(long, value_enum, value_name = "STRATEGY",
          default_value_t = Strategy::default_of_mission())]
    pub strategy: Strategy,
}

/// `--drop-actions P --late-actions P --fault-seed S`: the faults of the robots' link to the
/// simulator, over UDP in `serve`, drawn the same way in process by `run` and `bench`
/// ([`crate::run::run_linked`]).
#[derive(Debug, Clone, Copy, clap::Args)]
pub struct LinkArgs {
    /// Lose this fraction of the robots' action datagrams (fault injection): the motors keep their
    /// last inputs for that cycle.
    #[arg(long, default_value_t = LinkFaults::NONE.drop_actions, value_name = "P",
          value_parser = between(0.0f64, 1.0))]
    pub drop_actions: f64,
    /// Apply this fraction of the robots' action datagrams one cycle late (fault injection):
    /// before the next cycle's own, which overwrites them.
    #[arg(long, default_value_t = LinkFaults::NONE.late_actions, value_name = "P",
          value_parser = between(0.0f64, 1.0))]
    pub late_actions: f64,
    /// Seed of the fault-injection generator (separate from the physics generator); in a
    /// `bench`, the run with noise seed N draws from S + N − 1.
    #[arg(long, default_value_t = LinkFaults::NONE.fault_seed, value_name = "S")]
    pub fault_seed: u64,
}

impl LinkArgs {
    /// The link's faults.
    pub fn faults(&self) -> LinkFaults {
        LinkFaults {
            drop_actions: self.drop_actions,
            late_actions: self.late_actions,
            fault_seed: self.fault_seed,
        }
    }
}

/// `--compat 2022|2026`, flattened into a command's arguments.
#[derive(Debug, Clone, Copy, clap::Args)]
pub struct CompatArg {
    /// The original simulator to follow: 2026, the maintained upstream (line sensor in every
    /// Measures, 7 more draws per robot per step, line labs, the viewers' Reset), or 2022,
    /// v2.2.7 (the Pathfinder challenge's version).
    #[arg(long, value_name = "2022|2026", default_value_t = Compat::V2026,
          value_parser = compat_level)]
    pub compat: Compat,
}

/// A compatibility level: `2022` or `2026`.
fn compat_level(text: &str) -> Result<Compat, String> {
    text.parse::<Compat>()
        .map_err(|_| "must be 2022 or 2026".to_string())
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
    fn strategies_are_the_explore_orders_both_ways_and_default_to_the_missions() {
        use clap::ValueEnum as _;
        for strategy in Strategy::value_variants() {
            assert_eq!(Strategy::from(ExploreOrder::from(*strategy)), *strategy);
            assert_eq!(Strategy::from_str(strategy.name(), false), Ok(*strategy));
        }
        assert_eq!(
            ExploreOrder::from(Strategy::default_of_mission()),
            MissionOptions::default().explore_order
        );
        assert!(Strategy::from_str("nearest", false).is_err());
    }

    #[test]
    fn scoring_numbers_are_the_originals_modes_both_ways() {
        use clap::ValueEnum as _;
        for (n, mode) in ["0", "1", "2", "3", "4", "5", "6", "7"]
            .into_iter()
            .zip(ScoringMode::ALL)
        {
            let scoring = Scoring::from_str(n, false).expect(n);
            assert_eq!(ScoringMode::from(scoring), mode);
            assert_eq!(Scoring::from(mode), scoring);
        }
        assert!(Scoring::from_str("8", false).is_err());
    }

    #[test]
    fn compat_accepts_the_two_years_only() {
        assert_eq!(compat_level("2022"), Ok(Compat::V2022));
        assert_eq!(compat_level("2026"), Ok(Compat::V2026));
        assert_eq!(
            compat_level("2024"),
            Err("must be 2022 or 2026".to_string())
        );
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
