//! The Pathfinder agent: `Measures` in, `Actions` out, never seeing the simulator's world.
//!
//! The cycle is a pipeline: estimate → map → mission → plan → control.
#![deny(missing_docs)]

pub mod map;
pub mod mission;
pub mod plan;
pub mod estimate;
pub mod ir_model;
pub mod control;
pub mod perception;
mod agent;
pub use agent::{Agent, AgentConfig, Status};
#[doc(hidden)]
pub mod testmaze;
