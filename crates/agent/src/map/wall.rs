//! What the agent knows about one wall, the evidence behind it, and what an observation did.
//!
//! * [`Wall`]: `Unknown`, `Open` or `Closed` (STYLE habit 6).
//! * [`Evidence`]: how many observations said Open and how many said Closed; its
//!   [`Evidence::majority`] is the state a majority resolution would choose.
//! * [`Observation`] and [`Resolution`]: the answers of the map's only wall writers,
//!   [`GridMap::observe`](super::GridMap::observe) and
//!   [`GridMap::resolve_by_majority`](super::GridMap::resolve_by_majority); see [`super::grid`].
/// What the agent knows about one wall.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum Wall {
    /// Not observed and not inferred.
    #[default]
    Unknown,
    /// A passage.
    Open,
    /// A wall (observed, or the maze border inferred from the maximum size).
    Closed,
}

/// How many observations said Open and how many said Closed (saturating counts).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub struct Evidence {
    /// Observations of `Open`.
    pub open: u32,
    /// Observations of `Closed`.
    pub closed: u32,
}

impl Evidence {
    /// The state with strictly more votes, or `None` on a tie.
    pub fn majority(self) -> Option<Wall> {
        match self.open.cmp(&self.closed) {
            std::cmp::Ordering::Greater => Some(Wall::Open),
            std::cmp::Ordering::Less => Some(Wall::Closed),
            std::cmp::Ordering::Equal => None,
        }
    }
}

/// The outcome of [`GridMap::observe`](super::GridMap::observe).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Observation {
    /// The wall was unknown and now has the observed state.
    New,
    /// The wall already had the observed state; evidence added.
    Confirmed,
    /// The observation contradicts the known state, which is kept; evidence added.
    Conflict {
        /// The state the map keeps.
        known: Wall,
        /// What was observed.
        observed: Wall,
        /// The evidence after this observation.
        evidence: Evidence,
    },
    /// `Wall::Unknown` was "observed": nothing recorded.
    Ignored,
    /// The cell is outside the node grid: nothing recorded.
    OutOfGrid,
}

/// A change made by [`GridMap::resolve_by_majority`](super::GridMap::resolve_by_majority).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Resolution {
    /// The effective state before.
    pub from: Wall,
    /// The effective state after.
    pub to: Wall,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_majority_needs_strictly_more_votes() {
        assert_eq!(Evidence { open: 2, closed: 1 }.majority(), Some(Wall::Open));
        assert_eq!(
            Evidence { open: 0, closed: 1 }.majority(),
            Some(Wall::Closed)
        );
        assert_eq!(Evidence { open: 3, closed: 3 }.majority(), None);
        assert_eq!(Evidence::default().majority(), None);
        assert_eq!(Wall::default(), Wall::Unknown);
    }
}
