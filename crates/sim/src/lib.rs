//! A deterministic, headless re-implementation of the CiberRato simulator.
//!
//! `Simulator::step` is the sequence of `physics.md` §2. No I/O, no clock, no global state: one
//! explicitly seeded glibc-compatible generator drives all noise.
#![deny(missing_docs)]

pub mod geometry;
pub mod graph;
pub mod reference;
pub mod rng;
pub mod spatial;
pub mod walls;
