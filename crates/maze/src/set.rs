//! Numbered sets of mazes from one seed, as `ciberpath gen` and `ciberpath bench --generate`
//! make them: names, candidate seeds and start headings.
//!
//! Maze `i` of set `S` is built from the `i`-th output of [`SplitMix64`] seeded with `S` (so the
//! same `S` gives the same mazes, and a longer count only appends). When that maze has no two
//! cells the least distance apart, the next candidate seed is the first output of SplitMix64
//! seeded with the rejected one, up to [`MAX_ATTEMPTS`] candidates. A random heading is drawn from
//! SplitMix64 seeded with the maze's seed XOR [`HEADING_SALT`], so it never shifts the maze's own
//! draws. Maze `i` is named `gen-sS-III` (the index zero-padded to at least 3 digits).
use std::fmt;

use rand::RngCore;

use crate::{Maze, SplitMix64, MIN_TOKEN_DISTANCE};

/// The largest least distance: a path through all 14 × 7 = 98 cells takes 97 steps.
pub const MAX_DISTANCE: usize = 97;
/// Candidate seeds tried per maze before the least distance is declared out of reach.
pub const MAX_ATTEMPTS: usize = 64;
/// Mixed into a maze's seed to draw its random heading ("HEADING!" in ASCII).
pub const HEADING_SALT: u64 = 0x4845_4144_494E_4721;
/// The headings a maze can start with, degrees.
pub const HEADINGS: [f64; 4] = [0.0, 90.0, 180.0, -90.0];
/// The default loop fraction.
pub const DEFAULT_LOOPS: f64 = 0.1;

/// The start heading of generated mazes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Heading {
    /// One of [`HEADINGS`], drawn per maze.
    Random,
    /// This one, degrees.
    Fixed(f64),
}

/// What to generate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GenOptions {
    /// The set's seed.
    pub seed: u64,
    /// How many mazes.
    pub count: usize,
    /// Fraction of the spanning tree's remaining inner walls removed (0: perfect mazes).
    pub loops: f64,
    /// Least token–start distance, cell steps.
    pub min_distance: usize,
    /// Start heading.
    pub heading: Heading,
}

impl Default for GenOptions {
    fn default() -> Self {
        GenOptions {
            seed: 1,
            count: 1,
            loops: DEFAULT_LOOPS,
            min_distance: MIN_TOKEN_DISTANCE,
            heading: Heading::Random,
        }
    }
}

/// Options that cannot make a set of mazes.
#[derive(Debug, Clone, PartialEq)]
pub enum GenError {
    /// The loop fraction is not from 0 to 1.
    Loops(f64),
    /// The least distance is not from 1 to [`MAX_DISTANCE`].
    MinDistance(usize),
    /// None of [`MAX_ATTEMPTS`] candidates for maze `name` has its start and token `min_distance`
    /// steps apart.
    OutOfReach {
        /// The maze's name.
        name: String,
        /// The loop fraction asked for.
        loops: f64,
        /// The least distance asked for.
        min_distance: usize,
    },
    /// None of [`MAX_ATTEMPTS`] candidates for challenge lab `name` has room for `targets`
    /// targets `min_distance` steps from the start and from each other.
    TargetsOutOfReach {
        /// The lab's name.
        name: String,
        /// The loop fraction asked for.
        loops: f64,
        /// The targets besides the start's.
        targets: usize,
        /// The least distance asked for.
        min_distance: usize,
    },
}

impl fmt::Display for GenError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GenError::Loops(loops) => write!(f, "loop fraction {loops} is not from 0 to 1"),
            GenError::MinDistance(d) => {
                write!(f, "least distance {d} is not from 1 to {MAX_DISTANCE}")
            }
            GenError::OutOfReach {
                name,
                loops,
                min_distance,
            } => write!(
                f,
                "{name}: none of {MAX_ATTEMPTS} candidate mazes (loops {loops}) has its start and \
                 token {min_distance} steps apart"
            ),
            GenError::TargetsOutOfReach {
                name,
                loops,
                targets,
                min_distance,
            } => write!(
                f,
                "{name}: none of {MAX_ATTEMPTS} candidate mazes (loops {loops}) has {targets} \
                 targets {min_distance} steps from the start and from each other"
            ),
        }
    }
}

impl std::error::Error for GenError {}

/// One maze of a set, with its name and start heading.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneratedMaze {
    /// `gen-sS-III`.
    pub name: String,
    /// The seed [`Maze::generate_with`] was called with.
    pub maze_seed: u64,
    /// The maze.
    pub maze: Maze,
    /// Start heading, degrees.
    pub heading_deg: f64,
}

impl GeneratedMaze {
    /// The Lab file text; the lab's `Name` is the maze's name.
    pub fn lab_xml(&self) -> String {
        self.maze.to_lab_xml(&self.name)
    }

    /// The Grid file text.
    pub fn grid_xml(&self) -> String {
        self.maze.to_grid_xml(self.heading_deg)
    }
}

/// The mazes of `options` (module documentation for the seeds and names).
pub fn generate(options: &GenOptions) -> Result<Vec<GeneratedMaze>, GenError> {
    check_options(options.loops, options.min_distance)?;
    let width = options.count.saturating_sub(1).to_string().len().max(3);
    let mut seeds = SplitMix64::new(options.seed);
    (0..options.count)
        .map(|i| {
            let first = seeds.next_u64();
            let name = format!("gen-s{}-{i:0width$}", options.seed);
            let Some((maze_seed, maze)) = first_that_fits(first, options) else {
                return Err(GenError::OutOfReach {
                    name,
                    loops: options.loops,
                    min_distance: options.min_distance,
                });
            };
            Ok(GeneratedMaze {
                name,
                maze_seed,
                maze,
                heading_deg: heading_of(options.heading, maze_seed),
            })
        })
        .collect()
}

/// The loop fraction from 0 to 1 and the least distance from 1 to [`MAX_DISTANCE`].
pub(crate) fn check_options(loops: f64, min_distance: usize) -> Result<(), GenError> {
    if !(0.0..=1.0).contains(&loops) {
        return Err(GenError::Loops(loops));
    }
    if !(1..=MAX_DISTANCE).contains(&min_distance) {
        return Err(GenError::MinDistance(min_distance));
    }
    Ok(())
}

/// The start heading of the maze of `seed`: the fixed one, or one of [`HEADINGS`] drawn from
/// SplitMix64 seeded with `seed` XOR [`HEADING_SALT`].
pub(crate) fn heading_of(heading: Heading, seed: u64) -> f64 {
    match heading {
        Heading::Fixed(deg) => deg,
        Heading::Random => HEADINGS[SplitMix64::new(seed ^ HEADING_SALT).below(HEADINGS.len())],
    }
}

/// The first candidate seed from `first` whose maze holds the distance.
fn first_that_fits(first: u64, options: &GenOptions) -> Option<(u64, Maze)> {
    let mut seed = first;
    for _ in 0..MAX_ATTEMPTS {
        if let Some(maze) = Maze::generate_with(seed, options.loops, options.min_distance) {
            return Some((seed, maze));
        }
        seed = SplitMix64::new(seed).next_u64();
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_same_seed_gives_the_same_mazes_and_a_longer_count_appends() {
        let options = GenOptions {
            count: 5,
            ..GenOptions::default()
        };
        let a = generate(&options).expect("generates");
        assert_eq!(a, generate(&options).expect("generates"));
        let longer = generate(&GenOptions {
            count: 8,
            ..options
        })
        .expect("generates");
        assert_eq!(a[..], longer[..5]);
        let other = generate(&GenOptions { seed: 2, ..options }).expect("generates");
        assert!(a.iter().zip(&other).all(|(x, y)| x.maze != y.maze));
        assert_eq!(a[3].name, "gen-s1-003");
        let many = generate(&GenOptions {
            count: 1001,
            ..options
        })
        .expect("generates");
        assert_eq!(many[7].name, "gen-s1-0007");
    }

    #[test]
    fn options_are_honoured() {
        let options = GenOptions {
            seed: 9,
            count: 20,
            loops: 0.0,
            min_distance: 25,
            heading: Heading::Fixed(-90.0),
        };
        for m in generate(&options).expect("generates") {
            assert_eq!(m.maze.passages(), 97, "perfect");
            assert!(m.maze.true_shortest_len().expect("connected") >= 25);
            assert_eq!(m.heading_deg, -90.0);
        }
        let random = generate(&GenOptions {
            count: 40,
            ..GenOptions::default()
        })
        .expect("generates");
        for h in HEADINGS {
            assert!(random.iter().any(|m| m.heading_deg == h), "{h} drawn");
        }
    }

    #[test]
    fn impossible_options_are_refused_with_what_was_asked() {
        let refused = |options: GenOptions| generate(&options).expect_err("refused");
        let d = GenOptions::default();
        assert_eq!(
            refused(GenOptions { loops: 1.5, ..d }),
            GenError::Loops(1.5)
        );
        assert_eq!(
            refused(GenOptions {
                min_distance: 0,
                ..d
            }),
            GenError::MinDistance(0)
        );
        assert_eq!(
            refused(GenOptions {
                min_distance: 98,
                ..d
            }),
            GenError::MinDistance(98)
        );
        // 97 steps is a Hamiltonian path from start to token: no random maze has one.
        let err = refused(GenOptions {
            min_distance: 97,
            ..d
        });
        assert_eq!(
            err,
            GenError::OutOfReach {
                name: "gen-s1-000".into(),
                loops: 0.1,
                min_distance: 97
            }
        );
        assert_eq!(
            err.to_string(),
            "gen-s1-000: none of 64 candidate mazes (loops 0.1) has its start and token 97 steps apart"
        );
    }
}
