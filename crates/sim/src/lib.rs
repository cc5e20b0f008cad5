//! A deterministic, headless re-implementation of the CiberRato simulator.
//!
//! [`Simulator::step`] is the sequence of `physics.md` §2. No I/O, no clock, no global state: one
//! explicitly seeded glibc-compatible generator drives all noise, in the original's draw order,
//! so runs are reproducible bit for bit.
//!
//! The public surface is what a server, a batch runner or a test harness needs: the
//! [`Simulator`] with its options and outcomes, the scripted [`run_trace`], the return score's
//! [`graph::DistanceField`] and its shared [`graph::DistanceFieldCache`], the C1–C5
//! [`challenge_outputs`], and the cycles lower bound of a known maze ([`bound`]). Everything else is internal, one concept per module:
//!
//! * `simulator` — the state, and one file per stage of `physics.md` §2 (`robot_actions`, `log`,
//!   `check_in`, `view_commands`, `next_positions`, `check_collisions`, `commit`,
//!   `update_sensors`, `update_scores`, `send_sensors`, `update_views`, `update_state`);
//! * `geometry` — the walls, written once: a brute-force core that follows `physics.md` and one
//!   index that answers every query (collisions, IR, beacons, lines of sight) with the core's
//!   results, faster;
//! * `dijkstra` — the one shortest-path search, shared by `graph` and `bound`;
//! * `motor`, `kinematics` (§3), `sensors` (§5–§11), `latency` (§11), `robot`, `scoring` (§13),
//!   `rng` (§12), `cmath` (the C arithmetic of §0), `trace` (the golden-trace format).
//!
//! ```
//! use ciberpath_proto::{Actions, Grid, GridPosition, Lab, Params, Registration, RequestedId,
//!                       RobotRegistration};
//! use ciberpath_sim::{RegistrationOutcome, SimOptions, SimState, Simulator};
//!
//! let lab = Lab { name: "room".into(), width: 6.0, height: 2.0,
//!                 beacons: vec![], targets: vec![], walls: vec![] };
//! let grid = Grid { positions: vec![GridPosition { x: 1.0, y: 1.0, dir_deg: 0.0 }] };
//! let mut sim = Simulator::new(lab, grid, Params::default(), SimOptions::default()).unwrap();
//! let robot = Registration::Robot(RobotRegistration {
//!     id: RequestedId::Auto, name: Some("r".into()), ir_angles: vec![] });
//! assert_eq!(sim.register(&robot), RegistrationOutcome::Robot(1));
//! sim.step();                       // INIT → STOPPED
//! sim.start();
//! sim.step();                       // STOPPED → RUNNING
//! assert_eq!(sim.state(), SimState::Running);
//! for _ in 0..10 {
//!     sim.begin_step();
//!     let go = Actions { left_motor: Some(0.1), right_motor: Some(0.1), ..Actions::default() };
//!     sim.apply_actions(1, &go).unwrap();
//!     sim.step();
//! }
//! let (x, _, _) = sim.true_pose(1).unwrap();
//! assert!(x > 1.5 && sim.time() == 10);
//! assert_eq!(sim.measures(1).unwrap().time, 10);
//! ```
#![deny(missing_docs)]

pub mod bound;
pub mod challenge_outputs;
mod cmath;
mod dijkstra;
mod error;
mod geometry;
pub mod grading;
pub mod graph;
mod kinematics;
mod latency;
mod motor;
mod rng;
mod robot;
mod scoring;
mod sensors;
mod simulator;
#[cfg(test)]
mod test_labs;
#[cfg(test)]
mod tests;
mod trace;

pub use error::{ActionError, Error};
pub use geometry::physical_lab;
pub use motor::MAX_POWER;
pub use simulator::{
    RefusalReason, RegistrationOutcome, RobotOutcome, ScoringMode, SimOptions, SimState, Simulator,
};
pub use trace::{noiseless, run_trace};
