//! The challenge outputs: what the original computes from the lab when a run of the C1–C5
//! challenges starts, for their offline scoring (`protocol.md` §4.2–4.4) — the control loop
//! (scoring 1), `mapping.out` (scoring 2) and `planning.out` (scoring 3) — and the same for the
//! line challenges of 2026 (`upstream-2026.md` §8.4–8.8): the line loops (scoring 4 and 7),
//! the line `mapping.out` (5) and `planning.out` (6).
//!
//! The maze outputs rest on one primitive, [`reachable`]: the line of sight between two points
//! as `cblab.cpp:214-231` computes it — a ray from `a` towards `b` against every wall edge (the
//! zero-thickness border is wall 0, `physics.md` §1.3), blocked iff the nearest hit is strictly
//! closer than `b`. The line outputs rest on `Lab::is_inside` (`upstream-2026.md` §1.4). The functions here are pure: they
//! return the file contents, and the caller decides where to write them.
//!
//! ```
//! use ciberpath_proto::{Lab, Point};
//! use ciberpath_sim::challenge_outputs;
//!
//! // One open 2 × 1-cell room: the loop is impossible, the map shows both cells.
//! let lab = Lab { name: "room".into(), width: 4.0, height: 2.0,
//!                 beacons: vec![], targets: vec![], walls: vec![] };
//! let start = Point { x: 1.0, y: 1.0 };
//! assert!(challenge_outputs::reachable(&lab, start, Point { x: 3.0, y: 1.0 }));
//! assert!(!challenge_outputs::reachable(&lab, start, Point { x: 1.0, y: 3.0 }));
//! assert!(challenge_outputs::control_loop(&lab, start, ciberpath_proto::Compat::V2026).is_err());
//! assert_eq!(challenge_outputs::mapping_out(&lab, start), "   - - \n  |IXX|\n   - - \n");
//! ```

mod cells;
mod control;
mod lab_map;
mod line_loop;
mod line_map;
mod pathfinder;
#[cfg(test)]
mod tests;

pub use cells::{shortest_cell_path, CellGraph, UNREACHABLE};
pub use control::{control_loop, turn_order, NoLoop, MAX_LOOP_CELLS};
pub use lab_map::{mapping_out, planning_out, PlanningError, MAX_TOUR_BEACONS};
pub use line_loop::{
    line_cell, line_loop_2022, line_loop_2023, line_node, LineLoopError, MAX_LINE_LOOP_2022,
    MAX_LINE_LOOP_2023,
};
pub use line_map::{line_mapping_out, line_planning_out, LineGraph, LineMapError};
pub use pathfinder::pathfinder_planning_out;

use crate::geometry::{Sight, WallIndex};
use ciberpath_proto::{Lab, Point};

/// Whether the straight line from `a` to `b` is free of walls (`cblab.cpp:214-231`,
/// `protocol.md` §4.2): false iff a wall edge (border included) crosses the ray from `a` towards
/// `b` strictly before `b`. Touching `b` exactly still counts as reachable; a wall behind `b` does
/// not matter. Not symmetric in degenerate cases (the ray starts at `a`).
pub fn reachable(lab: &Lab, a: Point, b: Point) -> bool {
    WallIndex::new(lab).reachable(a, b)
}
