//! Tests that look inside the simulator: the index against the core on the official labs, and
//! the noise-free sensor values of the golden poses. They read the official files of
//! `../shared/` through the integration tests' helpers (`tests/common/mod.rs`, one list of labs
//! for both).
#[path = "../../tests/common/mod.rs"]
mod common;

mod geometry_index;
mod golden_poses;
