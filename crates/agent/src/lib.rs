//! The Pathfinder agent: `Measures` in, `Actions` out, never seeing the simulator's world.
//!
//! The cycle ([`Agent::tick`]) is a pipeline of stages, each handing the next a typed value:
//! [`estimate`] → [`Estimate`](estimate::Estimate), [`perception`] →
//! [`Sighting`](map::Sighting), the [`map`] update → [`MapUpdate`](map::MapUpdate), the
//! [`decision`] stage (with the [`mission`]) → [`Intent`](plan::Intent), the command planner
//! ([`plan::commands`]) → [`Command`](control::Command)s, and [`control`] →
//! [`Wheels`](control::Wheels) → `Actions`.
//!
//! ```
//! use ciberpath_agent::{Agent, AgentConfig};
//! use ciberpath_proto::Measures;
//!
//! let mut agent = Agent::new(AgentConfig::default());
//! // Before the simulator's Start the agent only estimates: motors off, LEDs off.
//! let actions = agent.tick(&Measures { compass: Some(90.0), ..Measures::default() });
//! assert_eq!((actions.left_motor, actions.right_motor), (Some(0.0), Some(0.0)));
//! assert_eq!(actions.end_led, Some(false));
//! assert!(agent.status().pose.is_some_and(|p| (p.theta - 90f64.to_radians()).abs() < 1e-9));
//! ```
#![deny(missing_docs)]

mod agent;
pub mod control;
pub mod decision;
pub mod estimate;
pub mod ir_model;
pub mod known_map;
pub mod lap;
pub mod map;
pub mod mission;
pub mod perception;
pub mod plan;
pub mod planning;
pub mod race;
pub mod racing_line;
pub mod scene;
pub mod survey;
pub mod tour;
pub mod transit;
pub use agent::{Agent, AgentConfig, Assignment, Status};
