//! The official offline scores of an agent's files, as the teachers' gawk scripts compute them:
//! the map file by `mapping_score.awk` (`protocol.md` §4.6) and the path file by
//! `planning_score.awk` (§4.7), against the reference the simulator writes for the lab —
//! [`crate::challenge_outputs::mapping_out`] (C2) or [`crate::challenge_outputs::planning_out`]
//! (C3, C4; also the C4 map's reference). Both compatibility levels: the 2026 scripts
//! (`upstream-2026.md` §9) change the map scorer's warning and the path scorer's length, cap and
//! error handling.
//!
//! Pure functions on text: the caller reads the files. The result carries the score, how it was
//! reached and the exact text the script prints ([`MappingScore::report`],
//! [`PlanningScore::report`]). The maze scripts' frame is fixed, [`MAP_WIDTH`] × [`MAP_LINES`];
//! the 49 × 21 line-lab variants of 2022–2024 are not implemented.
//!
//! ```
//! use ciberpath_proto::{Compat, Lab, Point};
//! use ciberpath_sim::{challenge_outputs, grading};
//!
//! // An empty 28 × 14 lab, the robot in its bottom-left cell.
//! let lab = Lab { name: "hall".into(), width: 28.0, height: 14.0,
//!                 beacons: vec![], targets: vec![], walls: vec![] };
//! let reference = challenge_outputs::mapping_out(&lab, Point { x: 1.0, y: 1.0 });
//! // A map that copies the reference scores 10 per character that is not a space.
//! let scored = grading::mapping_score_at(Compat::V2026, &reference, &reference);
//! assert_eq!(scored.score, 10.0 * reference.chars().filter(|c| !c.is_whitespace()).count() as f64);
//! ```

mod awk;
mod mapping;
mod planning;

pub use mapping::{mapping_score_at, MappingScore};
pub use planning::{planning_score_at, PathError, PlanningScore};

use ciberpath_proto::Compat;

/// The width, in characters, of a maze map line (`mapping.out`, `planning.out`, agents' maps).
pub const MAP_WIDTH: usize = 55;
/// The number of lines of a maze map.
pub const MAP_LINES: usize = 27;

/// [`mapping_score_at`] with the default compatibility level (2026).
pub fn mapping_score(reference: &str, map: &str) -> MappingScore {
    mapping_score_at(Compat::default(), reference, map)
}

/// [`planning_score_at`] with the default compatibility level (2026).
pub fn planning_score(reference: &str, path: &str) -> PlanningScore {
    planning_score_at(Compat::default(), reference, path)
}
