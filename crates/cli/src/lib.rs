//! The `ciberpath` command's library half: everything that touches files, sockets, clocks and
//! threads lives here (and in `main.rs`), so the `proto` and `sim` crates stay pure.
//!
//! * [`scenario`] loads the lab, grid and parameter files (or the built-in defaults);
//! * [`serve`] is the UDP simulator server (`protocol.md` §1–2) in real-time or lock-step mode;
//! * [`trace`] runs the scripted single-robot trace of the golden files;
//! * [`agent_cmd`] is the Pathfinder agent over UDP against any CiberRato simulator;
//! * [`outcome`] is the JSON the server writes at the end of a run;
//! * [`gen`] writes random mazes as official Lab + Grid files;
//! * [`bench`](mod@bench) runs the agent on many cases in parallel, with a lower bound per case;
//!   [`external`] runs any CiberRato agent there as a process, and [`judge`] measures every
//!   agent's runs from the simulator's truth; [`compare`] sets two bench results side by side,
//!   run by run;
//! * [`run`] and [`render`] are the in-process mission and its pictures;
//! * [`score`] scores an agent's map and path files as the official gawk scripts do;
//!   [`challenge`] holds the rmi-2122 challenges C1–C5 as data (scoring, parameters, scores);
//! * [`args`], [`output`], [`out`] and [`human`] are what every command shares: value parsers
//!   whose errors read as sentences, output paths checked before any work, stdout where a closed
//!   pipe is quiet, and values printed for people.
#![deny(missing_docs)]

pub mod agent_cmd;
pub mod args;
pub mod bench;
pub mod challenge;
pub mod compare;
pub mod error;
pub mod external;
pub mod gen;
pub mod human;
pub mod judge;
pub mod out;
pub mod outcome;
pub mod output;
pub mod record;
pub mod render;
pub mod run;
pub mod scenario;
pub mod score;
pub mod serve;
pub mod trace;

pub use error::CliError;
