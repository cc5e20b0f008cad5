//! `ciberpath gen`: random 14 × 7 mazes as Lab + Grid files in the official Row-pattern format
//! (`protocol.md` §3.1.2, `physics.md` §1.5), which our `proto` and the original simulator load.
//!
//! Each maze is [`TestMaze::generate_with`]: a random spanning tree (depth-first backtracking),
//! then each remaining inner wall removed with probability `--loops`, a random start cell and the
//! token (beacon and target, radius 1, as in the PathFinder labs) in a random cell at least
//! `--min-distance` steps away. The grid holds one position, the start cell's centre, with the
//! `--heading`.
//!
//! Seeds: maze `i` of `--seed S` is built from the `i`-th output of SplitMix64 seeded with `S`
//! (so the same `S` gives the same mazes, and a longer `--count` only appends). When that maze
//! has no two cells `--min-distance` apart, the next candidate seed is the first output of
//! SplitMix64 seeded with the rejected one, up to [`MAX_ATTEMPTS`] candidates. A random heading is
//! drawn from SplitMix64 seeded with the maze's seed XOR [`HEADING_SALT`], so it never shifts the
//! maze's own draws. Files are `NAME-lab.xml` and `NAME-grid.xml`, `NAME = gen-sS-III` (the
//! index zero-padded to at least 3 digits); the lab's `Name` is `NAME`.
//!
//! The command checks its flags before anything is generated (`--count` at least 1, `--loops`
//! from 0 to 1, `--min-distance` from 1 to [`MAX_DISTANCE`], `--out` a folder it can create),
//! names both files of each maze on stderr (`wrote DIR/NAME-lab.xml and DIR/NAME-grid.xml`),
//! prints one line per maze on stdout ([`describe`]), and says when the folder holds other labs
//! too (which `bench --labs DIR` would run with these).
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use ciberpath_agent::testmaze::{SplitMix64, TestMaze, MIN_TOKEN_DISTANCE};
use ciberpath_proto::{Grid, Lab, Params};

use crate::args::{at_least, between};
use crate::error::{write_file, CliError};
use crate::human;
use crate::scenario::Scenario;

/// The largest `--min-distance`: a path through all 14 × 7 = 98 cells takes 97 steps.
pub const MAX_DISTANCE: usize = 97;
/// Candidate seeds tried per maze before `--min-distance` is declared out of reach.
pub const MAX_ATTEMPTS: usize = 64;
/// Mixed into a maze's seed to draw its random heading ("HEADING!" in ASCII).
pub const HEADING_SALT: u64 = 0x4845_4144_494E_4721;
/// The headings a maze can start with, degrees.
pub const HEADINGS: [f64; 4] = [0.0, 90.0, 180.0, -90.0];

/// The start heading of generated mazes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Heading {
    /// One of [`HEADINGS`], drawn per maze.
    Random,
    /// This one, degrees.
    Fixed(f64),
}

/// Parses `random`, `0`, `90`, `180` or `-90` (clap value parser).
pub fn parse_heading(text: &str) -> Result<Heading, String> {
    match text {
        "random" => Ok(Heading::Random),
        "0" => Ok(Heading::Fixed(0.0)),
        "90" => Ok(Heading::Fixed(90.0)),
        "180" => Ok(Heading::Fixed(180.0)),
        "-90" => Ok(Heading::Fixed(-90.0)),
        _ => Err(format!(
            "`{text}` is not a heading: use random, 0, 90, 180 or -90"
        )),
    }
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

/// The default `--loops`.
pub const DEFAULT_LOOPS: f64 = 0.1;

/// One generated maze with its name and start heading.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneratedMaze {
    /// `gen-sS-III`.
    pub name: String,
    /// The seed [`TestMaze::generate_with`] was called with.
    pub maze_seed: u64,
    /// The maze.
    pub maze: TestMaze,
    /// Start heading, degrees.
    pub heading_deg: f64,
}

impl GeneratedMaze {
    /// The Lab file text.
    pub fn lab_xml(&self) -> String {
        self.maze.to_lab_xml(&self.name)
    }

    /// The Grid file text.
    pub fn grid_xml(&self) -> String {
        self.maze.to_grid_xml(self.heading_deg)
    }

    /// The maze as a scenario with the given parameters (parsed back from its own XML, exactly
    /// as the files would load).
    pub fn scenario(&self, params: Params) -> Result<Scenario, CliError> {
        Ok(Scenario {
            lab: Lab::parse(&self.lab_xml(), &self.name)?,
            grid: Grid::parse(&self.grid_xml(), &self.name)?,
            params,
            lab_source: self.name.clone(),
            distance_fields: Default::default(),
            compat: Default::default(),
        })
    }
}

/// The mazes of `options` (module documentation for the seeds and names).
pub fn generate(options: &GenOptions) -> Result<Vec<GeneratedMaze>, CliError> {
    if !(0.0..=1.0).contains(&options.loops) {
        return Err(CliError::Usage(format!(
            "--loops {} is not a fraction from 0 to 1",
            options.loops
        )));
    }
    if !(1..=MAX_DISTANCE).contains(&options.min_distance) {
        return Err(CliError::Usage(format!(
            "--min-distance {} is not from 1 to {MAX_DISTANCE} (the token outside the start cell, at most {MAX_DISTANCE} steps away in 98 cells)",
            options.min_distance
        )));
    }
    let width = options.count.saturating_sub(1).to_string().len().max(3);
    let mut seeds = SplitMix64::new(options.seed);
    (0..options.count)
        .map(|i| {
            let first = seeds.next_u64();
            let name = format!("gen-s{}-{i:0width$}", options.seed);
            let (maze_seed, maze) = first_that_fits(first, options)
                .ok_or_else(|| CliError::Usage(format!(
                    "{name}: none of {MAX_ATTEMPTS} candidate mazes (loops {}) has its start and token {} steps apart; lower --min-distance (or --loops: loops shorten the distances)",
                    options.loops, options.min_distance
                )))?;
            let heading_deg = match options.heading {
                Heading::Fixed(deg) => deg,
                Heading::Random => {
                    HEADINGS[SplitMix64::new(maze_seed ^ HEADING_SALT).below(HEADINGS.len())]
                }
            };
            Ok(GeneratedMaze {
                name,
                maze_seed,
                maze,
                heading_deg,
            })
        })
        .collect()
}

/// The first candidate seed from `first` whose maze holds the distance.
fn first_that_fits(first: u64, options: &GenOptions) -> Option<(u64, TestMaze)> {
    let mut seed = first;
    for _ in 0..MAX_ATTEMPTS {
        if let Some(maze) = TestMaze::generate_with(seed, options.loops, options.min_distance) {
            return Some((seed, maze));
        }
        seed = SplitMix64::new(seed).next_u64();
    }
    None
}

/// Creates the folder `dir` (and its parents) for the files. A path that cannot be made a folder
/// is bad input (exit 2), found before anything is generated.
pub fn prepare(dir: &Path) -> Result<(), CliError> {
    if dir.exists() && !dir.is_dir() {
        return Err(CliError::Usage(format!(
            "--out {}: not a folder (it is a file)",
            dir.display()
        )));
    }
    std::fs::create_dir_all(dir).map_err(|e| {
        CliError::Usage(format!(
            "--out {}: cannot create the folder: {e}",
            dir.display()
        ))
    })
}

/// Writes `NAME-lab.xml` and `NAME-grid.xml` of `maze` into `dir`; returns both paths.
pub fn write(dir: &Path, maze: &GeneratedMaze) -> Result<(PathBuf, PathBuf), CliError> {
    let lab = dir.join(format!("{}-lab.xml", maze.name));
    let grid = dir.join(format!("{}-grid.xml", maze.name));
    write_file(&lab, maze.lab_xml().as_bytes())?;
    write_file(&grid, maze.grid_xml().as_bytes())?;
    Ok((lab, grid))
}

/// The maze on one line: `gen-s1-000: start [2, 2] heading 90°, token [3, 11], 16 steps, 113
/// passages` (steps: the shortest start–token path; passages: open sides between cells, 97 in
/// a maze without loops).
pub fn describe(maze: &GeneratedMaze) -> String {
    let cell = |c: ciberpath_agent::map::Cell| human::cell([c.row, c.col]);
    format!(
        "{}: start {} heading {}°, token {}, {} steps, {} passages",
        maze.name,
        cell(maze.maze.start()),
        maze.heading_deg,
        cell(maze.maze.token()),
        human::maybe(maze.maze.true_shortest_len()),
        maze.maze.passages()
    )
}

/// How many `NAME-lab.xml` files of `dir` are not among `written` (`bench --labs` runs them
/// all).
fn other_labs(dir: &Path, written: &BTreeSet<String>) -> usize {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    entries
        .filter_map(Result::ok)
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            name.strip_suffix("-lab.xml").map(str::to_string)
        })
        .filter(|x| !written.contains(x))
        .count()
}

/// The maze options of `gen` (`bench` has the same flags, for `--generate`).
#[derive(Debug, Clone, clap::Args)]
pub struct MazeArgs {
    /// Fraction of the spanning tree's remaining inner walls removed, for loops, from 0
    /// (perfect mazes) to 1.
    #[arg(long, default_value_t = DEFAULT_LOOPS, value_name = "FRACTION",
          value_parser = between(0.0, 1.0), allow_negative_numbers = true)]
    pub loops: f64,
    /// Least token–start distance, in cell steps, from 1 to 97.
    #[arg(long, default_value_t = MIN_TOKEN_DISTANCE, value_name = "CELLS",
          value_parser = between(1, MAX_DISTANCE), allow_negative_numbers = true)]
    pub min_distance: usize,
    /// Start heading: random (one of 0, 90, 180, -90 per maze) or one of them for all.
    #[arg(long, default_value = "random", value_parser = parse_heading, allow_hyphen_values = true)]
    pub heading: Heading,
}

impl MazeArgs {
    /// The options for `count` mazes of set `seed`.
    pub fn options(&self, seed: u64, count: usize) -> GenOptions {
        GenOptions {
            seed,
            count,
            loops: self.loops,
            min_distance: self.min_distance,
            heading: self.heading,
        }
    }
}

/// `ciberpath gen`.
#[derive(Debug, Clone, clap::Args)]
pub struct GenArgs {
    /// Seed of the set: the same seed gives the same mazes.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Number of mazes.
    #[arg(long, default_value_t = 1, value_name = "N", value_parser = at_least(1usize),
          allow_negative_numbers = true)]
    pub count: usize,
    /// The maze options.
    #[command(flatten)]
    pub maze: MazeArgs,
    /// Directory for NAME-lab.xml and NAME-grid.xml (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// Runs `ciberpath gen`: writes the files, names both files of each maze on stderr and prints
/// one line per maze ([`describe`]) on stdout.
pub fn main(args: GenArgs) -> Result<(), CliError> {
    let options = args.maze.options(args.seed, args.count);
    prepare(&args.out)?;
    let mazes = generate(&options)?;
    for maze in &mazes {
        let (lab, grid) = write(&args.out, maze)?;
        eprintln!("wrote {} and {}", lab.display(), grid.display());
        crate::out::line(&describe(maze))?;
    }
    let written: BTreeSet<String> = mazes.iter().map(|m| m.name.clone()).collect();
    let others = other_labs(&args.out, &written);
    if others > 0 {
        let files = if others == 1 { "file" } else { "files" };
        eprintln!(
            "note: {} also holds {others} other NAME-lab.xml {files}, which `ciberpath bench --labs {}` runs too",
            args.out.display(),
            args.out.display()
        );
    }
    Ok(())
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
    fn impossible_options_are_usage_errors() {
        for options in [
            GenOptions {
                loops: 1.5,
                ..GenOptions::default()
            },
            GenOptions {
                min_distance: 0,
                ..GenOptions::default()
            },
            GenOptions {
                min_distance: 98,
                ..GenOptions::default()
            },
        ] {
            let err = generate(&options).expect_err("refused");
            assert_eq!(err.exit_code(), 2, "{err}");
        }
    }

    #[test]
    fn headings_parse() {
        assert_eq!(parse_heading("random"), Ok(Heading::Random));
        assert_eq!(parse_heading("-90"), Ok(Heading::Fixed(-90.0)));
        assert!(parse_heading("45").is_err());
    }
}
