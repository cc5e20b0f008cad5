//! What a run simulates: the lab, the grid and the parameters, from files or the defaults
//! (`physics.md` §15 "How defaults arise").
//!
//! The parameters start from the effective defaults; a `--param` file is parsed over them; then
//! `--lab` / `--grid` override the file's `Lab=` / `Grid=` attributes. A lab or grid named by
//! neither is the project's own built-in default maze (not an official file).
use std::path::{Path, PathBuf};

use ciberpath_proto::{Grid, Lab, Params};
use ciberpath_sim::graph::DistanceFieldCache;

use crate::error::{read_file, CliError};
use crate::gen::{GenOptions, Heading};

/// The built-in default maze: a 14 × 7 lab with loops, token 12 cell steps from the start, made
/// by `ciberpath gen --seed 38 --loops 0.15 --min-distance 12 --heading 0` with the lab renamed
/// "ciberpath default maze" ([`DEFAULT_MAZE_GEN`]; a test regenerates it).
pub const DEFAULT_LAB_XML: &str = include_str!("default_maze/lab.xml");
/// The built-in default grid: the generated maze's one start position, heading 0.
pub const DEFAULT_GRID_XML: &str = include_str!("default_maze/grid.xml");
/// The lab `Name` of the built-in default maze.
pub const DEFAULT_LAB_NAME: &str = "ciberpath default maze";
/// The `ciberpath gen` options that made the built-in default maze.
pub const DEFAULT_MAZE_GEN: GenOptions = GenOptions {
    seed: 38,
    count: 1,
    loops: 0.15,
    min_distance: 12,
    heading: Heading::Fixed(0.0),
};

/// The Pathfinder challenge's time limit, in cycles (`Labs/PathFinder` configurations).
pub const PATHFINDER_SIM_TIME: u32 = 5000;

/// The parameters `run` and `bench` use when no `--param` is given: the original's effective
/// defaults (their noise is the official Pathfinder noise) with the Pathfinder challenge's time
/// limit instead of the built-in 1800 cycles.
pub fn pathfinder_params(mut params: Params) -> Params {
    params.sim_time = PATHFINDER_SIM_TIME;
    params
}

/// A loaded lab, grid and parameter set.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The maze.
    pub lab: Lab,
    /// Start positions.
    pub grid: Grid,
    /// Parameters, with `lab` / `grid` set to the files actually loaded.
    pub params: Params,
    /// Where the lab came from ("built-in default maze" or the path).
    pub lab_source: String,
    /// The return score's distance fields, built by the first run that needs one and shared by
    /// every run of this scenario (and of its clones), e.g. the noise seeds of a bench case.
    pub distance_fields: DistanceFieldCache,
}

/// The files named on a command line.
#[derive(Debug, Clone, Default)]
pub struct ScenarioFiles {
    /// `--lab`.
    pub lab: Option<PathBuf>,
    /// `--grid`.
    pub grid: Option<PathBuf>,
    /// `--param`.
    pub param: Option<PathBuf>,
}

impl ScenarioFiles {
    /// Loads the files, applying the original's precedence rules.
    pub fn load(&self) -> Result<Scenario, CliError> {
        let mut params = Params::default();
        if let Some(path) = &self.param {
            let text = text_of(path)?;
            params = params.parse_over(&text, &path.display().to_string())?;
        }
        let lab_path = self
            .lab
            .clone()
            .or_else(|| params.lab.clone().map(PathBuf::from));
        let grid_path = self
            .grid
            .clone()
            .or_else(|| params.grid.clone().map(PathBuf::from));
        let (lab, lab_source) = match &lab_path {
            Some(path) => {
                let bytes = read_file(path)?;
                let name = path.display().to_string();
                (Lab::parse_bytes(&bytes, &name)?, name)
            }
            None => (
                Lab::parse(DEFAULT_LAB_XML, "built-in default lab")?,
                "built-in default maze".to_string(),
            ),
        };
        let grid = match &grid_path {
            Some(path) => Grid::parse(&text_of(path)?, &path.display().to_string())?,
            None => Grid::parse(DEFAULT_GRID_XML, "built-in default grid")?,
        };
        params.lab = lab_path.map(|p| p.display().to_string());
        params.grid = grid_path.map(|p| p.display().to_string());
        Ok(Scenario {
            lab,
            grid,
            params,
            lab_source,
            distance_fields: Default::default(),
        })
    }
}

fn text_of(path: &Path) -> Result<String, CliError> {
    let bytes = read_file(path)?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_maze_is_a_full_14_by_7_lab_with_one_target() {
        let scenario = ScenarioFiles::default().load().expect("defaults load");
        assert_eq!((scenario.lab.width, scenario.lab.height), (28.0, 14.0));
        assert_eq!(scenario.lab.targets.len(), 1);
        assert_eq!(scenario.lab.beacons.len(), 1);
        assert_eq!(scenario.grid.positions.len(), 1);
        assert!(scenario.lab.walls.len() > 40, "a maze has many walls");
        assert_eq!(scenario.params.lab, None);
        assert_eq!(scenario.params.sim_time, 1800);
    }

    #[test]
    fn default_maze_is_what_the_generator_makes() {
        let mazes = crate::gen::generate(&DEFAULT_MAZE_GEN).expect("generates");
        let [maze] = &mazes[..] else {
            panic!("one maze, got {}", mazes.len())
        };
        let lab = maze.lab_xml();
        let renamed = lab.replacen(
            &format!("Name=\"{}\"", maze.name),
            &format!("Name=\"{DEFAULT_LAB_NAME}\""),
            1,
        );
        assert_ne!(renamed, lab, "the generated lab names itself {}", maze.name);
        assert_eq!(DEFAULT_LAB_XML, renamed);
        assert_eq!(DEFAULT_GRID_XML, maze.grid_xml());
        // The token is the promised distance from the start.
        let scenario = ScenarioFiles::default().load().expect("defaults load");
        assert_eq!(scenario.lab.name, DEFAULT_LAB_NAME);
        let steps = maze
            .maze
            .true_shortest_len()
            .expect("the token is reachable");
        assert!(steps >= 12, "{steps}");
    }

    #[test]
    fn missing_file_names_the_path() {
        let files = ScenarioFiles {
            lab: Some(PathBuf::from("/nonexistent/lab.xml")),
            ..Default::default()
        };
        let err = files.load().expect_err("must fail");
        assert!(err.to_string().contains("/nonexistent/lab.xml"), "{err}");
        assert_eq!(err.exit_code(), 2);
    }
}
