//! Random grid mazes for CiberRato, as `ciberpath gen` writes them and the agent's tests run
//! them: seeded generation, and the official Row-pattern Lab and Grid files (`physics.md` §1.5,
//! `protocol.md` §3.1.2, §3.2) through `ciberpath_proto`'s writers.
//!
//! * [`SplitMix64`] (module `rng`): the one seeded generator, a [`rand::RngCore`];
//! * [`Maze`] (module `maze`): a rectangular maze of absolute [`Cell`]s with a start and a token,
//!   its generation (a random spanning tree, then loops), its shortest paths in cell steps, and
//!   its files ([`ciberpath_proto::RowLab`], [`ciberpath_proto::Grid`]);
//! * [`generate`] (module `set`): a numbered set of mazes from one seed, with names and start
//!   headings;
//! * [`ChallengeLab`] and [`generate_challenge_labs`] (module `challenge`): labs in the style of
//!   the rmi-2122 challenges, a closed corridor loop (C1) or a maze with several targets (C2–C5).
//!
//! It knows nothing of the simulator or the agent: a maze is what a lab file says, and the
//! agent's tests compare what the agent believes with it.
//!
//! ```
//! use ciberpath_maze::{Maze, MIN_TOKEN_DISTANCE};
//! use ciberpath_proto::{Grid, Lab};
//!
//! let maze = Maze::generate(7, 0.1);
//! assert!(maze.true_shortest_len().is_some_and(|steps| steps >= MIN_TOKEN_DISTANCE));
//! let lab = Lab::parse(&maze.to_lab_xml("seven"), "seven")?;
//! assert_eq!((lab.width, lab.height), (28.0, 14.0));
//! assert_eq!(Maze::from_lab(&lab, maze.start(), maze.token()), maze);
//! let grid = Grid::parse(&maze.to_grid_xml(90.0), "seven")?;
//! assert_eq!(grid.positions[0].dir_deg, 90.0);
//! # Ok::<(), ciberpath_proto::Error>(())
//! ```
#![deny(missing_docs)]

mod cell;
mod challenge;
mod maze;
mod rng;
mod set;

pub use cell::{Cell, Dir};
pub use challenge::{
    generate_challenge_labs, ChallengeLab, GeneratedChallengeLab, LabPlan, LOOP_CELLS,
    MAX_BUMP_DRAWS,
};
pub use maze::{Maze, MAZE_COLS, MAZE_ROWS, MIN_TOKEN_DISTANCE};
pub use rng::SplitMix64;
pub use set::{
    generate, GenError, GenOptions, GeneratedMaze, Heading, DEFAULT_LOOPS, HEADINGS, HEADING_SALT,
    MAX_ATTEMPTS, MAX_DISTANCE,
};
