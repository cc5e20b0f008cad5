//! What a run simulates: the lab, the grid and the parameters, from files or the defaults
//! (`physics.md` §15 "How defaults arise").
//!
//! The parameters start from the effective defaults; a `--param` file is parsed over them; then
//! `--lab` / `--grid` override the file's `Lab=` / `Grid=` attributes. A lab and its grid go
//! together (see [`ScenarioFiles`] for the rule): naming neither is the project's own built-in
//! default maze with its grid (not an official file).
use std::path::{Path, PathBuf};

use ciberpath_proto::{Compat, Grid, Lab, Params};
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
    /// The version of the original the lab was read for and the runs follow (`--compat`).
    pub compat: Compat,
}

/// The files named on a command line, and the rule that pairs a lab with its grid.
///
/// A lab and a grid are named by `--lab` / `--grid` or by the parameter file's `Lab=` / `Grid=`
/// (the flags win); both count the same. Then:
///
/// * neither named: the built-in default maze and its grid;
/// * both named: those two files;
/// * a lab without a grid: the lab's obvious grid if it has one, else an error saying to add
///   `--grid`. A lab file named `X-lab.xml` has the obvious grid `X-grid.xml` in the same folder
///   (the naming of `ciberpath gen` and of the official `rmi-2122` labs); when that file exists it
///   is used and stderr says so (`grid: …/X-grid.xml (beside the lab)`);
/// * a grid without a lab: an error saying to add `--lab` (a grid's positions mean nothing in
///   another maze, and the built-in maze would run silently).
///
/// A named file is read and checked (a grid must have at least one start position) before the
/// pairing, so a broken file is reported as such.
#[derive(Debug, Clone, Default)]
pub struct ScenarioFiles {
    /// `--lab`.
    pub lab: Option<PathBuf>,
    /// `--grid`.
    pub grid: Option<PathBuf>,
    /// `--param`.
    pub param: Option<PathBuf>,
    /// `--compat`: how the lab is read and what the simulator does.
    pub compat: Compat,
}

/// Where a lab or grid file was named: for the error that says what to add.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Named<'a> {
    /// By `--lab` / `--grid`.
    Flag,
    /// By `Lab=` / `Grid=` in this parameter file.
    ParamFile(&'a Path),
}

impl ScenarioFiles {
    /// Loads the files, applying the original's precedence rules and the pairing rule above.
    pub fn load(&self) -> Result<Scenario, CliError> {
        let mut params = Params::default();
        if let Some(path) = &self.param {
            let text = text_of(path)?;
            params = params.parse_over(&text, &path.display().to_string())?;
        }
        let named = |flag: &Option<PathBuf>, attribute: &Option<String>| match (flag, &self.param) {
            (Some(path), _) => Some((path.clone(), Named::Flag)),
            (None, Some(param)) => attribute
                .as_ref()
                .map(|p| (PathBuf::from(p), Named::ParamFile(param))),
            (None, None) => None,
        };
        // Each named file is read and checked before the pairing.
        let lab = named(&self.lab, &params.lab)
            .map(|(path, named)| load_lab(&path, self.compat).map(|lab| (lab, path, named)))
            .transpose()?;
        let grid = named(&self.grid, &params.grid)
            .map(|(path, named)| load_grid(&path).map(|grid| (grid, path, named)))
            .transpose()?;
        let (lab, lab_path, grid, grid_path) = match (lab, grid) {
            (None, None) => (
                Lab::parse(DEFAULT_LAB_XML, "built-in default lab")?,
                None,
                Grid::parse(DEFAULT_GRID_XML, "built-in default grid")?,
                None,
            ),
            (Some((lab, lab_path, _)), Some((grid, grid_path, _))) => {
                (lab, Some(lab_path), grid, Some(grid_path))
            }
            (Some((lab, lab_path, named)), None) => {
                let Some(grid_path) = obvious_grid(&lab_path) else {
                    return Err(lab_without_grid(&lab_path, named));
                };
                let grid = load_grid(&grid_path)?;
                eprintln!("grid: {} (beside the lab)", grid_path.display());
                (lab, Some(lab_path), grid, Some(grid_path))
            }
            (None, Some((_, grid_path, named))) => {
                return Err(grid_without_lab(&grid_path, named));
            }
        };
        let lab_source = lab_path.as_ref().map_or_else(
            || "built-in default maze".to_string(),
            |p| p.display().to_string(),
        );
        params.lab = lab_path.map(|p| p.display().to_string());
        params.grid = grid_path.map(|p| p.display().to_string());
        Ok(Scenario {
            lab,
            grid,
            params,
            lab_source,
            distance_fields: Default::default(),
            compat: self.compat,
        })
    }
}

/// The grid a lab file's name promises: `X-grid.xml` beside `X-lab.xml`, whether it exists or
/// not; `None` for a lab not named `X-lab.xml`.
fn grid_name_beside(lab: &Path) -> Option<PathBuf> {
    let name = lab.file_name()?.to_str()?;
    let stem = name.strip_suffix("-lab.xml").filter(|s| !s.is_empty())?;
    Some(lab.with_file_name(format!("{stem}-grid.xml")))
}

/// The obvious grid of a lab (see [`ScenarioFiles`]): `X-grid.xml` in the folder of `X-lab.xml`,
/// when that file exists.
pub fn obvious_grid(lab: &Path) -> Option<PathBuf> {
    grid_name_beside(lab).filter(|grid| grid.is_file())
}

/// Reads and parses a lab file with the `Row` parser of `compat` (`upstream-2026.md` §1.2).
pub fn load_lab(path: &Path, compat: Compat) -> Result<Lab, CliError> {
    let bytes = read_file(path)?;
    Ok(Lab::parse_bytes_at(
        &bytes,
        &path.display().to_string(),
        compat,
    )?)
}

/// Reads and parses a grid file; a grid without any start position is an error naming the file.
pub fn load_grid(path: &Path) -> Result<Grid, CliError> {
    let grid = Grid::parse(&text_of(path)?, &path.display().to_string())?;
    if grid.positions.is_empty() {
        return Err(CliError::Usage(format!(
            "{}: the grid has no start positions (no <Position X=\"…\" Y=\"…\" Dir=\"…\"/> element)",
            path.display()
        )));
    }
    Ok(grid)
}

/// The error for a lab named without a grid it can use.
fn lab_without_grid(lab: &Path, named: Named<'_>) -> CliError {
    let why = match grid_name_beside(lab) {
        Some(beside) => format!("there is no {} beside it", beside.display()),
        None => "only a lab named X-lab.xml finds its grid (X-grid.xml beside it) by itself".into(),
    };
    let (what, add) = match named {
        Named::Flag => (
            format!("the lab {}", lab.display()),
            "add --grid FILE".to_string(),
        ),
        Named::ParamFile(param) => (
            format!("the lab {} (Lab= in {})", lab.display(), param.display()),
            "add --grid FILE or Grid= to the parameter file".to_string(),
        ),
    };
    CliError::Usage(format!(
        "{what} needs its grid (the start positions): {add}; {why}"
    ))
}

/// The error for a grid named without a lab.
fn grid_without_lab(grid: &Path, named: Named<'_>) -> CliError {
    let (what, add) = match named {
        Named::Flag => (
            format!("the grid {}", grid.display()),
            "add --lab FILE".to_string(),
        ),
        Named::ParamFile(param) => (
            format!("the grid {} (Grid= in {})", grid.display(), param.display()),
            "add --lab FILE or Lab= to the parameter file".to_string(),
        ),
    };
    CliError::Usage(format!(
        "{what} needs its lab (the maze its positions belong to): {add}; without --lab and --grid the built-in default maze runs with its own grid"
    ))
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

    const OPEN_LAB: &str = "<Lab Name=\"open\" Height=\"14\" Width=\"28\">\n<Target X=\"21\" Y=\"7\" Radius=\"1\"/>\n</Lab>\n";
    const TWO_POSITIONS: &str =
        "<Grid>\n<Position X=\"5\" Y=\"7\" Dir=\"0\"/>\n<Position X=\"1\" Y=\"1\" Dir=\"90\"/>\n</Grid>\n";

    fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
        let path = dir.join(name);
        std::fs::write(&path, text).expect("write test file");
        path
    }

    fn lab_only(lab: PathBuf) -> ScenarioFiles {
        ScenarioFiles {
            lab: Some(lab),
            ..Default::default()
        }
    }

    #[test]
    fn a_lab_named_x_lab_takes_the_x_grid_beside_it() {
        let dir = tempfile::tempdir().expect("temp dir");
        let lab = write(dir.path(), "maze7-lab.xml", OPEN_LAB);
        let grid = write(dir.path(), "maze7-grid.xml", TWO_POSITIONS);
        let scenario = lab_only(lab.clone())
            .load()
            .expect("the grid beside the lab");
        assert_eq!(scenario.grid.positions.len(), 2);
        assert_eq!(scenario.params.grid, Some(grid.display().to_string()));
        assert_eq!(scenario.params.lab, Some(lab.display().to_string()));
        assert_eq!(scenario.lab_source, lab.display().to_string());
    }

    #[test]
    fn a_lab_without_its_grid_is_an_error_saying_to_add_grid() {
        let dir = tempfile::tempdir().expect("temp dir");
        // Named X-lab.xml, but no X-grid.xml beside it.
        let lab = write(dir.path(), "maze7-lab.xml", OPEN_LAB);
        let err = lab_only(lab).load().expect_err("no grid");
        assert_eq!(err.exit_code(), 2);
        let text = err.to_string();
        assert!(text.contains("add --grid FILE"), "{text}");
        assert!(text.contains("maze7-grid.xml beside it"), "{text}");
        // Named otherwise (as the official pathFinderEval1.xml): never a grid by itself, even
        // with a grid file of a similar name in the folder.
        let lab = write(dir.path(), "pathFinderEval1.xml", OPEN_LAB);
        write(dir.path(), "pathFinderEval1-grid.xml", TWO_POSITIONS);
        let err = lab_only(lab.clone()).load().expect_err("no grid");
        let text = err.to_string();
        assert!(text.contains(&lab.display().to_string()), "{text}");
        assert!(text.contains("add --grid FILE"), "{text}");
        assert!(text.contains("only a lab named X-lab.xml"), "{text}");
    }

    #[test]
    fn a_grid_without_its_lab_is_an_error_saying_to_add_lab() {
        let dir = tempfile::tempdir().expect("temp dir");
        let grid = write(dir.path(), "five-grid.xml", TWO_POSITIONS);
        let files = ScenarioFiles {
            grid: Some(grid.clone()),
            ..Default::default()
        };
        let err = files.load().expect_err("no lab");
        assert_eq!(err.exit_code(), 2);
        let text = err.to_string();
        assert!(text.contains(&grid.display().to_string()), "{text}");
        assert!(text.contains("add --lab FILE"), "{text}");
    }

    #[test]
    fn a_parameter_files_lab_and_grid_count_like_the_flags() {
        let dir = tempfile::tempdir().expect("temp dir");
        let lab = write(dir.path(), "open.xml", OPEN_LAB);
        let grid = write(dir.path(), "two.xml", TWO_POSITIONS);
        let param_with = |attributes: String| ScenarioFiles {
            param: Some(write(
                dir.path(),
                "params.xml",
                &format!("<Parameters {attributes}/>\n"),
            )),
            ..Default::default()
        };
        let both = param_with(format!(
            "Lab=\"{}\" Grid=\"{}\"",
            lab.display(),
            grid.display()
        ));
        let scenario = both.load().expect("Lab= and Grid=");
        assert_eq!(scenario.grid.positions.len(), 2);
        assert_eq!(scenario.lab.name, "open");
        let err = param_with(format!("Lab=\"{}\"", lab.display()))
            .load()
            .expect_err("Lab= alone");
        let text = err.to_string();
        assert!(text.contains("Lab= in "), "{text}");
        assert!(text.contains("Grid= to the parameter file"), "{text}");
        let err = param_with(format!("Grid=\"{}\"", grid.display()))
            .load()
            .expect_err("Grid= alone");
        assert!(
            err.to_string().contains("Lab= to the parameter file"),
            "{err}"
        );
        // A flag completes the file's half.
        let mut lab_from_flag = param_with(format!("Grid=\"{}\"", grid.display()));
        lab_from_flag.lab = Some(lab);
        assert_eq!(lab_from_flag.load().expect("loads").grid.positions.len(), 2);
    }

    #[test]
    fn a_grid_without_positions_is_an_error_naming_the_file() {
        let dir = tempfile::tempdir().expect("temp dir");
        let lab = write(dir.path(), "open.xml", OPEN_LAB);
        let grid = write(dir.path(), "empty-grid.xml", "<Grid>\n</Grid>\n");
        let files = ScenarioFiles {
            lab: Some(lab),
            grid: Some(grid.clone()),
            ..Default::default()
        };
        let err = files.load().expect_err("no positions");
        assert_eq!(err.exit_code(), 2);
        let text = err.to_string();
        assert!(text.contains(&grid.display().to_string()), "{text}");
        assert!(text.contains("no start positions"), "{text}");
        // Checked before the pairing: the empty grid alone says so too.
        let files = ScenarioFiles {
            grid: Some(grid),
            ..Default::default()
        };
        assert!(files
            .load()
            .expect_err("empty")
            .to_string()
            .contains("no start positions"));
    }
}
