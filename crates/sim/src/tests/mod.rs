//! Tests that look inside the simulator: the index against the core on the official labs, the
//! noise-free sensor values of the golden poses, and the simulator's behaviour with robots put at
//! chosen poses. They read the official files of
//! `../shared/` through the integration tests' helpers (`tests/common/mod.rs`, one list of labs
//! for both).
#[path = "../../tests/common/mod.rs"]
mod common;

mod geometry_index;
mod golden_poses;
mod line_draws;
mod line_scoring;
mod simulator_behaviour;
