//! CiberRato text in, values out.
//!
//! This crate reads and writes every piece of text the CiberRato tools exchange, exactly as the
//! original simulator (nunolau/ciberRatoTools, `simulator/`) does:
//!
//! * the files: [`Lab`] (`<Lab>` with `<Row>` patterns or `<Wall>` polygons), [`Grid`] (start
//!   positions) and [`Params`] (`<Parameters>`), following `physics.md` §1 and §15 and
//!   `protocol.md` §3;
//! * the messages: robot registration, [`Reply`], [`Measures`], [`Actions`] and the viewer
//!   commands, following `protocol.md` §1–2, byte for byte where the original writes them.
//!
//! It has no sockets and no clock: parsers take text, writers return text. Parsers are strict and
//! return [`Error`] values that say where and what is wrong; nothing here panics on input.
#![deny(missing_docs)]

pub mod cfmt;
mod error;
pub mod grid;
pub mod lab;
pub mod log;
pub mod messages;
pub mod params;
mod xml;

pub use error::Error;
pub use grid::{Grid, GridPosition};
pub use lab::{Beacon, Lab, Point, Target, Wall};
pub use messages::*;
pub use params::Params;
