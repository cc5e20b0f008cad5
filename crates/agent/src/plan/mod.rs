//! Planning on the [`GridMap`](crate::map::GridMap): shortest cell paths, distance maps, the
//! nearest frontier, and the proof that the best token–start path is the shortest one; and the
//! command planner, from what the decision stage intends to the controller's commands.
//!
//! * The graph: the possible nodes of the map, 4-connected, one unit per cell step. A step is
//!   allowed through an Open wall, and through an Unknown one only when planning with
//!   [`UnknownAs::Open`] (optimistic); never through a Closed wall or into an impossible node.
//! * [`search`]: A* with the admissible and consistent Manhattan heuristic, BFS distance maps,
//!   and the nearest node satisfying a predicate; every queue has a total, documented order.
//! * [`proof`]: "proven shortest" as a computed fact (STYLE habit 7): the shortest token–start
//!   path with unknown walls Closed has the length of the one with unknown walls Open; and the
//!   seed's choice of where to explore after the token until that holds.
//! * [`doubt`]: the way out when the map holds out of reach what cannot be (no way home, no
//!   cell left to find a missing target in): the wall likeliest mapped wrong, looked at again.
//! * [`frontier`]: the next cell to explore before the token by the least expected moves to it.
//! * [`commands`]: an [`Intent`] (follow a path, look at a side, stop on a cell's centre) as
//!   Move / Arc / Rotate / Stop commands.
//!
//! Every path in this crate is a `Vec<Cell>` that starts at its origin and ends at its
//! destination, consecutive cells being 4-neighbours; its length in steps is `len() − 1`.
pub mod commands;
pub mod doubt;
pub mod frontier;
pub mod manoeuvre;
pub mod proof;
pub mod search;

pub use commands::{
    commands_for, Intent, ARC_START_MARGIN, MAX_CORNER_RADIUS, MIN_CORNER_RADIUS,
    UNVISITED_CORNER_RADIUS,
};
pub use doubt::{Doubts, DOUBT_LOOKS, DOUBT_MAX_LEAD};
pub use frontier::{next_target, next_target_for_return};
pub use manoeuvre::{cheapest_follow, nominal_cycles};
pub use proof::{after_token_target, after_token_target_with, prove, ProofStatus, TargetOrder};
pub use search::{
    astar, distances, doubted_path, doubted_path_where, lead, nearest_frontier, nearest_where,
    passable, straighten, straightest, DistanceMap, DOUBT_MOVES,
};

/// How a planner treats walls still `Unknown`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum UnknownAs {
    /// Optimistic: an unknown wall is a passage.
    Open,
    /// Pessimistic: an unknown wall is a wall (only known passages are used).
    Closed,
}
