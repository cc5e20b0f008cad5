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
//!
//! `--challenge c1..c5` makes labs in the style of that rmi-2122 challenge instead
//! ([`ciberpath_maze::generate_challenge_labs`] with [`Challenge::lab_plan`]): for `c1` one closed
//! corridor loop (`--loops` and `--min-distance` do not apply and are refused), for `c2`–`c5` a
//! maze with `--loops` and the challenge's targets, each at least `--min-distance` steps from the
//! start and from the others. Each lab gets a third file, `NAME-config.xml`, the challenge's
//! parameters ([`crate::challenge::config_xml`]); names are `gen-cN-sS-III`.
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use ciberpath_maze::{GenError, MIN_TOKEN_DISTANCE};
pub use ciberpath_maze::{
    GenOptions, GeneratedChallengeLab, GeneratedMaze, Heading, DEFAULT_LOOPS, MAX_DISTANCE,
};
use ciberpath_proto::{Compat, Grid, Lab, Params};

use crate::args::{at_least, between, Challenge};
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
        compat: Default::default(),
    })
}

/// A challenge lab as a scenario with the given parameters and level (parsed back from its own
/// XML, exactly as the files would load).
pub fn challenge_scenario(
    lab: &GeneratedChallengeLab,
    params: Params,
    compat: Compat,
) -> Result<Scenario, CliError> {
    Ok(Scenario {
        lab: Lab::parse_at(&lab.lab_xml(), &lab.name, compat)?,
        grid: Grid::parse(&lab.grid_xml(), &lab.name)?,
        params,
        lab_source: lab.name.clone(),
        distance_fields: Default::default(),
        compat,
    })
}

/// A generator's refusal in terms of the flags (exit 2).
fn usage(e: GenError) -> CliError {
    CliError::Usage(match e {
        GenError::Loops(loops) => format!("--loops {loops} is not a fraction from 0 to 1"),
        GenError::MinDistance(d) => format!(
            "--min-distance {d} is not from 1 to {MAX_DISTANCE} (the token outside the start cell, at most {MAX_DISTANCE} steps away in 98 cells)"
        ),
        out_of_reach @ GenError::OutOfReach { .. } => format!(
            "{out_of_reach}; lower --min-distance (or --loops: loops shorten the distances)"
        ),
        out_of_reach @ GenError::TargetsOutOfReach { .. } => format!(
            "{out_of_reach}; lower --min-distance (or --loops: loops shorten the distances)"
        ),
    })
}

/// The mazes of `options` ([`ciberpath_maze::generate`]); options that cannot make them are bad
/// input (exit 2), said in terms of the flags.
pub fn generate(options: &GenOptions) -> Result<Vec<GeneratedMaze>, CliError> {
    ciberpath_maze::generate(options).map_err(usage)
}

/// The labs of `challenge` for the set `options` ([`ciberpath_maze::generate_challenge_labs`],
/// named `gen-cN-sS-III`); bad options are bad input (exit 2).
pub fn generate_challenge(
    challenge: Challenge,
    options: &GenOptions,
) -> Result<Vec<GeneratedChallengeLab>, CliError> {
    let plan = challenge.lab_plan(options.loops, options.min_distance);
    ciberpath_maze::generate_challenge_labs(&plan, options, challenge.name()).map_err(usage)
}

/// For `--challenge c1` (a corridor loop), the maze flags that would change nothing are refused.
pub fn refuse_loop_flags(
    challenge: Challenge,
    loops: Option<f64>,
    min_distance: Option<usize>,
) -> Result<(), CliError> {
    let given = [
        ("--loops", loops.is_some()),
        ("--min-distance", min_distance.is_some()),
    ];
    match given.iter().find(|(_, given)| *given) {
        Some((flag, _)) if challenge == Challenge::C1 => Err(CliError::Usage(format!(
            "{flag} does not apply to --challenge c1: its lab is one corridor loop, with no other passages and no targets to place"
        ))),
        _ => Ok(()),
    }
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

/// Writes `NAME-lab.xml`, `NAME-grid.xml` and `NAME-config.xml` (the challenge's parameters) of
/// `lab` into `dir`; returns the three paths.
pub fn write_challenge(
    dir: &Path,
    lab: &GeneratedChallengeLab,
    challenge: Challenge,
) -> Result<[PathBuf; 3], CliError> {
    let file = |kind: &str| dir.join(format!("{}-{kind}.xml", lab.name));
    let (lab_file, grid_file, config_file) = (file("lab"), file("grid"), file("config"));
    write_file(&lab_file, lab.lab_xml().as_bytes())?;
    write_file(&grid_file, lab.grid_xml().as_bytes())?;
    let n_beacons = lab.lab.targets().len();
    let config = crate::challenge::config_xml(&challenge.params(), n_beacons);
    write_file(&config_file, config.as_bytes())?;
    Ok([lab_file, grid_file, config_file])
}

/// A challenge lab on one line: `gen-c1-s1-000: start [5, 1] heading 0°, loop of 40 cells` or
/// `gen-c4-s1-000: start [2, 3] heading 90°, targets 1 [0, 7], 2 [6, 12], 3 [3, 1], 110 passages`.
pub fn describe_challenge(lab: &GeneratedChallengeLab) -> String {
    let cell = |c: ciberpath_maze::Cell| human::cell([c.row, c.col]);
    let head = format!(
        "{}: start {} heading {}°",
        lab.name,
        cell(lab.lab.start()),
        lab.heading_deg
    );
    if !lab.lab.loop_cells().is_empty() {
        return format!("{head}, loop of {} cells", lab.lab.loop_cells().len());
    }
    let targets: Vec<String> = lab.lab.targets()[1..]
        .iter()
        .enumerate()
        .map(|(i, &t)| format!("{} {}", i + 1, cell(t)))
        .collect();
    let targets = if targets.is_empty() {
        "no target but the start's".to_string()
    } else {
        format!("targets {}", targets.join(", "))
    };
    format!("{head}, {targets}, {} passages", lab.lab.maze().passages())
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
    /// (perfect mazes) to 1 [default: 0.1].
    #[arg(long, value_name = "FRACTION", value_parser = between(0.0, 1.0),
          allow_negative_numbers = true)]
    pub loops: Option<f64>,
    /// Least token–start distance, in cell steps, from 1 to 97 (with --challenge c2..c5: of
    /// every target from the start and from the others) [default: 6].
    #[arg(long, value_name = "CELLS", value_parser = between(1, MAX_DISTANCE),
          allow_negative_numbers = true)]
    pub min_distance: Option<usize>,
    /// Start heading: random (one of 0, 90, 180, -90 per maze) or one of them for all
    /// [default: random; 0 with --challenge c1 or c5, which have no compass].
    #[arg(long, value_parser = parse_heading, allow_hyphen_values = true)]
    pub heading: Option<Heading>,
}

impl MazeArgs {
    /// The options for `count` mazes of set `seed`, the labs of `challenge` if one is given
    /// (its [`Challenge::default_heading`] when `--heading` is not).
    pub fn options(&self, seed: u64, count: usize, challenge: Option<Challenge>) -> GenOptions {
        GenOptions {
            seed,
            count,
            loops: self.loops.unwrap_or(DEFAULT_LOOPS),
            min_distance: self.min_distance.unwrap_or(MIN_TOKEN_DISTANCE),
            heading: self.heading.unwrap_or(default_heading(challenge)),
        }
    }
}

/// The start heading when none is given: random, or the challenge's
/// ([`Challenge::default_heading`]).
pub fn default_heading(challenge: Option<Challenge>) -> Heading {
    challenge.map_or(Heading::Random, Challenge::default_heading)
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
    /// Labs in the style of this rmi-2122 challenge (c1: a closed corridor loop; c2..c5: a maze
    /// with the challenge's targets), each with its NAME-config.xml.
    #[arg(long, value_name = "c1..c5")]
    pub challenge: Option<Challenge>,
    /// Directory for NAME-lab.xml and NAME-grid.xml (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// Runs `ciberpath gen`: writes the files, names both files of each maze on stderr and prints
/// one line per maze ([`describe`]) on stdout.
pub fn main(args: GenArgs) -> Result<(), CliError> {
    let options = args.maze.options(args.seed, args.count, args.challenge);
    if let Some(challenge) = args.challenge {
        refuse_loop_flags(challenge, args.maze.loops, args.maze.min_distance)?;
    }
    prepare(&args.out)?;
    let written: BTreeSet<String> = match args.challenge {
        None => {
            let mazes = generate(&options)?;
            for maze in &mazes {
                let (lab, grid) = write(&args.out, maze)?;
                eprintln!("wrote {} and {}", lab.display(), grid.display());
                crate::out::line(&describe(maze))?;
            }
            mazes.iter().map(|m| m.name.clone()).collect()
        }
        Some(challenge) => {
            let labs = generate_challenge(challenge, &options)?;
            for lab in &labs {
                let [lab_file, grid, config] = write_challenge(&args.out, lab, challenge)?;
                eprintln!(
                    "wrote {}, {} and {}",
                    lab_file.display(),
                    grid.display(),
                    config.display()
                );
                crate::out::line(&describe_challenge(lab))?;
            }
            labs.iter().map(|l| l.name.clone()).collect()
        }
    };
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
    fn a_c1_lab_is_the_simulators_control_loop_at_both_levels() {
        use ciberpath_proto::{LabCell, Point};
        let options = GenOptions {
            count: 20,
            ..GenOptions::default()
        };
        for lab in generate_challenge(Challenge::C1, &options).expect("generates") {
            let expected: Vec<LabCell> = lab
                .lab
                .loop_cells()
                .iter()
                .map(|c| LabCell::new(c.row, c.col))
                .collect();
            for compat in [Compat::V2022, Compat::V2026] {
                let scenario =
                    challenge_scenario(&lab, Challenge::C1.params(), compat).expect("loads");
                let p = scenario.grid.positions[0];
                let start = Point { x: p.x, y: p.y };
                let walk =
                    ciberpath_sim::challenge_outputs::control_loop(&scenario.lab, start, compat);
                assert_eq!(
                    walk.as_deref(),
                    Ok(&expected[..]),
                    "{} at {compat:?}",
                    lab.name
                );
            }
        }
    }

    #[test]
    fn the_simulator_has_the_references_of_every_generated_target_lab() {
        use ciberpath_proto::Point;
        use ciberpath_sim::challenge_outputs::planning_out;
        let options = GenOptions {
            count: 10,
            ..GenOptions::default()
        };
        for challenge in [Challenge::C3, Challenge::C4, Challenge::C5] {
            for lab in generate_challenge(challenge, &options).expect("generates") {
                let scenario =
                    challenge_scenario(&lab, challenge.params(), Compat::V2026).expect("loads");
                let p = scenario.grid.positions[0];
                let start = Point { x: p.x, y: p.y };
                let planning = planning_out(&scenario.lab, start).expect("a planning.out");
                let tour: Vec<&str> = planning
                    .lines()
                    .nth(27)
                    .expect("a tour")
                    .split_whitespace()
                    .collect();
                // Target 0 at both ends, every other target once.
                let mut ids: Vec<&str> = tour[1..tour.len() - 1].to_vec();
                ids.sort_unstable();
                assert_eq!((tour[0], tour[tour.len() - 1]), ("0", "0"), "{}", lab.name);
                let expected: Vec<String> = (1..lab.lab.targets().len())
                    .map(|i| i.to_string())
                    .collect();
                assert_eq!(ids, expected, "{}", lab.name);
                let scores = crate::judge::challenge::challenge_scores(
                    challenge,
                    &scenario.lab,
                    (p.x, p.y),
                    Compat::V2026,
                    None,
                    None,
                );
                let marks = planning
                    .lines()
                    .take(27)
                    .flat_map(str::chars)
                    .filter(|c| !c.is_whitespace())
                    .count();
                let expected_max = (challenge != Challenge::C3).then_some(10.0 * marks as f64);
                assert_eq!(scores.map_score_max, expected_max, "{}", lab.name);
            }
        }
    }

    #[test]
    fn the_written_challenge_files_load_back_as_the_same_lab() {
        let dir = tempfile::tempdir().expect("dir");
        let options = GenOptions {
            count: 2,
            ..GenOptions::default()
        };
        for challenge in crate::challenge::ALL {
            for lab in generate_challenge(challenge, &options).expect("generates") {
                let [lab_file, grid_file, config_file] =
                    write_challenge(dir.path(), &lab, challenge).expect("writes");
                let files = crate::scenario::ScenarioFiles {
                    lab: Some(lab_file),
                    grid: Some(grid_file),
                    param: Some(config_file),
                    compat: Compat::V2022,
                };
                let loaded = files.load().expect("loads");
                let made =
                    challenge_scenario(&lab, challenge.params(), Compat::V2022).expect("loads");
                assert_eq!(loaded.lab, made.lab, "{}", lab.name);
                assert_eq!(loaded.grid, made.grid);
                let mut params = loaded.params.clone();
                (params.lab, params.grid) = (None, None);
                assert_eq!(params, challenge.params(), "{}", lab.name);
                assert_eq!(made.lab.targets.len(), lab.lab.targets().len());
            }
        }
    }

    #[test]
    fn headings_parse() {
        assert_eq!(parse_heading("random"), Ok(Heading::Random));
        assert_eq!(parse_heading("-90"), Ok(Heading::Fixed(-90.0)));
        assert!(parse_heading("45").is_err());
    }

    #[test]
    fn compass_less_challenges_face_east_unless_told() {
        let args = |heading| MazeArgs {
            loops: None,
            min_distance: None,
            heading,
        };
        for challenge in crate::challenge::ALL {
            let compass = challenge.params().compass_sensor;
            let expected = if compass {
                Heading::Random
            } else {
                Heading::Fixed(0.0)
            };
            let options = args(None).options(1, 3, Some(challenge));
            assert_eq!(options.heading, expected, "{challenge:?}");
            assert_eq!(
                !compass,
                matches!(challenge, Challenge::C1 | Challenge::C5),
                "{challenge:?}"
            );
            // An explicit heading wins.
            let told = args(Some(Heading::Fixed(90.0))).options(1, 3, Some(challenge));
            assert_eq!(told.heading, Heading::Fixed(90.0));
            // The drawn headings of the labs follow.
            let labs = generate_challenge(challenge, &options).expect("labs");
            if !compass {
                assert!(
                    labs.iter().all(|lab| lab.heading_deg == 0.0),
                    "{challenge:?}"
                );
            }
        }
        assert_eq!(args(None).options(1, 3, None).heading, Heading::Random);
    }
}
