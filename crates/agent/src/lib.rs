//! The Pathfinder agent: `Measures` in, `Actions` out, never seeing the simulator's world.
//!
//! The cycle is a pipeline: estimate → map → mission → plan → control.
#![deny(missing_docs)]

mod agent;
pub mod control;
pub mod decision;
pub mod estimate;
pub mod ir_model;
pub mod known_map;
pub mod map;
pub mod mission;
pub mod perception;
pub mod plan;
pub mod scene;
pub use agent::{Agent, AgentConfig, Status};
#[doc(hidden)]
pub mod testmaze;
