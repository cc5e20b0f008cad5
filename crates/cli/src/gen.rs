//! `ciberpath gen`: random 14 × 7 mazes as Lab + Grid files in the official Row-pattern format
//! (`protocol.md` §3.1.2, `physics.md` §1.5), which our `proto` and the original simulator load.
//!
//! The mazes, their seeds, names and headings are [`ciberpath_maze::generate`]'s: a random
//! spanning tree, then each remaining inner wall removed with probability `--loops`, a random
//! start cell and the token (beacon and target of radius 1, as in the PathFinder labs) in a
//! random cell at least `--min-distance` steps away; the grid holds the start cell's centre with
//! the `--heading`. This module is the command around them: flags, files and exit codes. Files
//! are `NAME-lab.xml` and `NAME-grid.xml`, `NAME = gen-sS-III`; the lab's `Name` is `NAME`.
//!
//! The command checks its flags before anything is generated (`--count` at least 1, `--loops`
//! from 0 to 1, `--min-distance` from 1 to [`MAX_DISTANCE`], `--out` a folder it can create),
//! names both files of each maze on stderr (`wrote DIR/NAME-lab.xml and DIR/NAME-grid.xml`),
//! prints one line per maze on stdout ([`describe`]), and says when the folder holds other labs
//! too (which `bench --labs DIR` would run with these).
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use ciberpath_maze::{GenError, MIN_TOKEN_DISTANCE};
pub use ciberpath_maze::{GenOptions, GeneratedMaze, Heading, DEFAULT_LOOPS, MAX_DISTANCE};
use ciberpath_proto::{Grid, Lab, Params};

use crate::args::{at_least, between};
use crate::error::{write_file, CliError};
use crate::human;
use crate::scenario::Scenario;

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

/// The maze as a scenario with the given parameters (parsed back from its own XML, exactly as
/// the files would load).
pub fn scenario(maze: &GeneratedMaze, params: Params) -> Result<Scenario, CliError> {
    Ok(Scenario {
        lab: Lab::parse(&maze.lab_xml(), &maze.name)?,
        grid: Grid::parse(&maze.grid_xml(), &maze.name)?,
        params,
        lab_source: maze.name.clone(),
        distance_fields: Default::default(),
    })
}

/// The mazes of `options` ([`ciberpath_maze::generate`]); options that cannot make them are bad
/// input (exit 2), said in terms of the flags.
pub fn generate(options: &GenOptions) -> Result<Vec<GeneratedMaze>, CliError> {
    ciberpath_maze::generate(options).map_err(|e| CliError::Usage(match e {
        GenError::Loops(loops) => format!("--loops {loops} is not a fraction from 0 to 1"),
        GenError::MinDistance(d) => format!(
            "--min-distance {d} is not from 1 to {MAX_DISTANCE} (the token outside the start cell, at most {MAX_DISTANCE} steps away in 98 cells)"
        ),
        out_of_reach @ GenError::OutOfReach { .. } => format!(
            "{out_of_reach}; lower --min-distance (or --loops: loops shorten the distances)"
        ),
    }))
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
    let cell = |c: ciberpath_maze::Cell| human::cell([c.row, c.col]);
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
            GenOptions {
                min_distance: 97,
                ..GenOptions::default()
            },
        ] {
            let err = generate(&options).expect_err("refused");
            assert_eq!(err.exit_code(), 2, "{err}");
        }
        // Said in terms of the flags.
        let message = |options| generate(&options).expect_err("refused").to_string();
        let d = GenOptions::default();
        assert!(message(GenOptions { loops: 1.5, ..d }).contains("--loops 1.5 is not a fraction"));
        assert!(message(GenOptions {
            min_distance: 0,
            ..d
        })
        .contains("--min-distance 0 is not from 1 to 97"));
        assert!(message(GenOptions {
            min_distance: 97,
            ..d
        })
        .ends_with(
            "97 steps apart; lower --min-distance (or --loops: loops shorten the distances)"
        ));
    }

    #[test]
    fn headings_parse() {
        assert_eq!(parse_heading("random"), Ok(Heading::Random));
        assert_eq!(parse_heading("-90"), Ok(Heading::Fixed(-90.0)));
        assert!(parse_heading("45").is_err());
    }
}
