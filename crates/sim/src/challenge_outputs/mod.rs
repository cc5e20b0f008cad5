//! The challenge outputs: what the original computes from the lab when a run of the C1–C5
//! challenges starts, for their offline scoring (`protocol.md` §4.2–4.4) — the control loop
//! (scoring 1), `mapping.out` (scoring 2) and `planning.out` (scoring 3).
//!
//! All of them rest on one primitive, [`reachable`]: the line of sight between two points as
//! `cblab.cpp:214-231` computes it — a ray from `a` towards `b` against every wall edge (the
//! zero-thickness border is wall 0, `physics.md` §1.3), blocked iff the nearest hit is strictly
//! closer than `b`. The functions here are pure: they return the file contents, and the caller
//! decides where to write them.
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

pub use cells::{shortest_cell_path, CellGraph, UNREACHABLE};
pub use control::{cell_of, control_loop, turn_order, NoLoop, MAX_LOOP_CELLS};
pub use lab_map::{mapping_out, planning_out, PlanningError, MAX_TOUR_BEACONS};

use crate::geometry::{Sight, WallIndex};
use ciberpath_proto::{Lab, Point};

/// Whether the straight line from `a` to `b` is free of walls (`cblab.cpp:214-231`,
/// `protocol.md` §4.2): false iff a wall edge (border included) crosses the ray from `a` towards
/// `b` strictly before `b`. Touching `b` exactly still counts as reachable; a wall behind `b` does
/// not matter. Not symmetric in degenerate cases (the ray starts at `a`).
pub fn reachable(lab: &Lab, a: Point, b: Point) -> bool {
    WallIndex::new(lab).reachable(a, b)
}
