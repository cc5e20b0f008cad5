//! The lab's geometry, written once: one brute-force core that follows `physics.md`, and one
//! index that answers the same queries faster (`physics.md` §1, §4, §5, §8, §13).
//!
//! * [`plane`]: points, bearings and distances (`cbPoint`);
//! * [`edge`]: one wall side and one corner (`cbWall`);
//! * [`walls`]: **the core** — the lab's walls, border first, and the original's lab-wide
//!   queries (`cbLab`) by brute force: point distance, ray distance (optionally above a height),
//!   the IR sensor's wall minimum and corner distance. These define the results;
//! * [`sight`]: `reachable` and `reachableRobot`, written once over two primitive queries that
//!   both the core and the index answer ([`Sight`]);
//! * [`solid`]: which walls are physical at a compatibility level (floor lines are not, at
//!   2026): the simulator's geometry is built from [`physical_lab`];
//! * [`index`]: **the index** ([`WallIndex`]) — a uniform grid that answers every query the
//!   sensors, the collisions, the distance graph and the challenge outputs need, each fast path
//!   equal bit for bit to the core (checked by `crate::tests::geometry_index`), falling back to
//!   the core whenever it cannot prove it.
pub(crate) mod edge;
pub(crate) mod index;
pub(crate) mod plane;
pub(crate) mod sight;
pub(crate) mod solid;
pub(crate) mod walls;

pub(crate) use index::{IrScratch, WallEstimate, WallIndex, APPROX_ERROR};
pub(crate) use plane::{angle, angle_to, distance, PointOps};
pub(crate) use sight::{Sight, SightLine};
pub use solid::physical_lab;
pub(crate) use walls::Walls;

/// The robot is a disc of this radius (`ROBOT_RADIUS`, `physics.md` §1.2); the wheel base is
/// twice it.
pub(crate) const ROBOT_RADIUS: f64 = 0.5;
