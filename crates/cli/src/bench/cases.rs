//! The cases of a bench: where they come from (`--labs DIR`, `--case LAB,GRID[,POS]`,
//! `--generate N`, the official lab of `--challenge`), how they load, and the digest of the case list that tells its shards apart
//! from another bench's ([`super::shard`]).
//!
//! Loading is strict and complete before anything runs: every lab and grid file must exist and
//! parse, every position must be in its grid, every lab must have a token (a target outside the
//! start cell) unless the bench plays a challenge (C2's lab has only the start's target). Errors
//! name the case and the file.
use std::path::{Path, PathBuf};

use ciberpath_proto::{Compat, Grid, Lab, Params, Point, Target};

use super::shard::Digest;
use crate::args::Challenge;
use crate::error::{read_file, CliError};
use crate::gen;
use crate::scenario::Scenario;
use ciberpath_sim::bound::{self, LowerBound};

/// One case: what to run, and its name in the reports.
#[derive(Debug, Clone)]
pub struct Case {
    /// Name in the reports (`X` of `X-lab.xml`, the lab file's stem, or the generated name).
    pub name: String,
    /// Index in the unsharded case list.
    pub index: usize,
    /// Lab, grid and parameters.
    pub scenario: Scenario,
    /// Grid position (1-based) the robot starts from.
    pub position: u32,
}

impl Case {
    /// The start point of the case, if the grid has its position.
    pub fn start(&self) -> Option<Point> {
        let start = self
            .scenario
            .grid
            .positions
            .get((self.position as usize).checked_sub(1)?)?;
        Some(Point {
            x: start.x,
            y: start.y,
        })
    }

    /// The token as [`crate::run`] judges it: the first target outside the start cell.
    pub fn token(&self) -> Option<&Target> {
        let start = self.start()?;
        self.scenario
            .lab
            .targets
            .iter()
            .find(|t| Lab::cell_of(t.position) != Lab::cell_of(start))
    }

    /// [`bound::lower_bound`] of the case, from the grid position to [`Case::token`].
    pub fn lower_bound(&self) -> Option<LowerBound> {
        bound::lower_bound(&self.scenario.lab, self.start()?, self.token()?)
    }
}

/// Where a case comes from, before it is loaded.
#[derive(Debug, Clone)]
pub enum CaseSpec {
    /// A lab file and a grid file, from position `position`.
    Files {
        /// Name in the reports.
        name: String,
        /// The lab file.
        lab: PathBuf,
        /// The grid file.
        grid: PathBuf,
        /// Grid position (1-based).
        position: u32,
    },
    /// A generated maze (position 1 of its one-position grid).
    Generated(gen::GeneratedMaze),
    /// A generated challenge lab, `gen --challenge` (position 1 of its one-position grid).
    GeneratedChallenge(gen::GeneratedChallengeLab),
}

impl CaseSpec {
    /// The case's name.
    pub fn name(&self) -> &str {
        match self {
            CaseSpec::Files { name, .. } => name,
            CaseSpec::Generated(maze) => &maze.name,
            CaseSpec::GeneratedChallenge(lab) => &lab.name,
        }
    }

    /// Loads the case with `params` (their `lab` / `grid` set to the files loaded) for the
    /// Pathfinder. Errors name the case.
    pub fn load(&self, index: usize, params: &Params, compat: Compat) -> Result<Case, CliError> {
        self.load_for(index, params, compat, None)
    }

    /// [`CaseSpec::load`] for a bench of `challenge` (`None`: the Pathfinder, whose lab needs
    /// a token).
    pub fn load_for(
        &self,
        index: usize,
        params: &Params,
        compat: Compat,
        challenge: Option<Challenge>,
    ) -> Result<Case, CliError> {
        let in_case = |e: CliError| CliError::Usage(format!("case {}: {e}", self.name()));
        let (scenario, position) = match self {
            CaseSpec::Files {
                lab,
                grid,
                position,
                ..
            } => {
                let lab_name = lab.display().to_string();
                let grid_name = grid.display().to_string();
                let lab_value =
                    Lab::parse_bytes_at(&read_file(lab).map_err(in_case)?, &lab_name, compat)
                        .map_err(|e| in_case(e.into()))?;
                let grid_text =
                    String::from_utf8_lossy(&read_file(grid).map_err(in_case)?).into_owned();
                let grid_value =
                    Grid::parse(&grid_text, &grid_name).map_err(|e| in_case(e.into()))?;
                let mut params = params.clone();
                params.lab = Some(lab_name.clone());
                params.grid = Some(grid_name);
                let scenario = Scenario {
                    lab: lab_value,
                    grid: grid_value,
                    params,
                    lab_source: lab_name,
                    distance_fields: Default::default(),
                    compat,
                };
                (scenario, *position)
            }
            CaseSpec::Generated(maze) => {
                let mut scenario = gen::scenario(maze, params.clone())?;
                scenario.compat = compat;
                (scenario, 1)
            }
            CaseSpec::GeneratedChallenge(lab) => {
                (gen::challenge_scenario(lab, params.clone(), compat)?, 1)
            }
        };
        let positions = scenario.grid.positions.len();
        if position == 0 || position as usize > positions {
            return Err(CliError::Usage(format!(
                "case {}: grid position {position} does not exist (the grid has {positions})",
                self.name()
            )));
        }
        let case = Case {
            name: self.name().to_string(),
            index,
            scenario,
            position,
        };
        if challenge.is_none() && case.token().is_none() {
            return Err(CliError::Usage(format!(
                "case {}: the lab has no target outside the start cell, so there is no token to find",
                case.name
            )));
        }
        Ok(case)
    }

    /// Adds what the case's runs depend on to the case-list digest: the name, the lab and grid
    /// as named in the reports and their bytes, the position ([`super::shard`]).
    pub fn feed(&self, digest: &mut Digest) -> Result<(), CliError> {
        match self {
            CaseSpec::Files {
                name,
                lab,
                grid,
                position,
            } => {
                digest
                    .field(name.as_bytes())
                    .field(lab.display().to_string().as_bytes())
                    .field(&read_file(lab)?)
                    .field(grid.display().to_string().as_bytes())
                    .field(&read_file(grid)?)
                    .field(&position.to_le_bytes());
            }
            CaseSpec::Generated(maze) => {
                let name = maze.name.as_bytes();
                digest
                    .field(name)
                    .field(name)
                    .field(maze.lab_xml().as_bytes())
                    .field(name)
                    .field(maze.grid_xml().as_bytes())
                    .field(&1u32.to_le_bytes());
            }
            CaseSpec::GeneratedChallenge(lab) => {
                let name = lab.name.as_bytes();
                digest
                    .field(name)
                    .field(name)
                    .field(lab.lab_xml().as_bytes())
                    .field(name)
                    .field(lab.grid_xml().as_bytes())
                    .field(&1u32.to_le_bytes());
            }
        }
        Ok(())
    }
}

/// The digest of a case list ([`super::shard`]).
pub fn case_list_digest(specs: &[CaseSpec]) -> Result<String, CliError> {
    let mut digest = Digest::default();
    digest.field(&(specs.len() as u64).to_le_bytes());
    for spec in specs {
        spec.feed(&mut digest)?;
    }
    Ok(digest.text())
}

/// Parses `LAB,GRID` or `LAB,GRID,POS` (clap value parser). The name is the lab file's stem,
/// without a trailing `-lab`, with `@POS` when a position is given.
pub fn parse_case(text: &str) -> Result<CaseSpec, String> {
    let parts: Vec<&str> = text.split(',').collect();
    let (lab, grid, position) = match parts[..] {
        [lab, grid] => (lab, grid, None),
        [lab, grid, pos] => {
            let pos = pos.trim();
            let position = pos.parse::<u32>().map_err(|_| {
                format!("`{text}`: the grid position `{pos}` is not a whole number")
            })?;
            if position == 0 {
                return Err(format!(
                    "`{text}`: the grid position must be at least 1 (positions count from 1)"
                ));
            }
            (lab, grid, Some(position))
        }
        _ => {
            return Err(format!(
                "`{text}` is not a case LAB,GRID or LAB,GRID,POS (a lab file, its grid file and optionally a grid position, separated by commas)"
            ))
        }
    };
    if lab.is_empty() || grid.is_empty() {
        return Err(format!(
            "`{text}`: a case needs both a lab file and a grid file (LAB,GRID[,POS])"
        ));
    }
    let lab = PathBuf::from(lab);
    let stem = lab
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| lab.display().to_string());
    let stem = stem.strip_suffix("-lab").unwrap_or(&stem).to_string();
    let name = match position {
        Some(p) => format!("{stem}@{p}"),
        None => stem,
    };
    Ok(CaseSpec::Files {
        name,
        lab,
        grid: PathBuf::from(grid),
        position: position.unwrap_or(1),
    })
}

/// The `X-lab.xml` + `X-grid.xml` pairs of `dir`, sorted by `X`. Every lab needs its grid.
pub fn labs_in(dir: &Path) -> Result<Vec<CaseSpec>, CliError> {
    let unreadable = |e: std::io::Error| {
        CliError::Usage(format!(
            "--labs {}: cannot read the folder: {e}",
            dir.display()
        ))
    };
    let mut names = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(unreadable)? {
        let file = entry.map_err(unreadable)?.file_name();
        if let Some(x) = file.to_string_lossy().strip_suffix("-lab.xml") {
            names.push(x.to_string());
        }
    }
    names.sort();
    if names.is_empty() {
        return Err(CliError::Usage(format!(
            "--labs {}: no NAME-lab.xml files in the folder (`ciberpath gen --out DIR` writes NAME-lab.xml and NAME-grid.xml)",
            dir.display()
        )));
    }
    let lone: Vec<String> = names
        .iter()
        .filter(|x| !dir.join(format!("{x}-grid.xml")).is_file())
        .map(|x| format!("{x}-lab.xml"))
        .collect();
    if !lone.is_empty() {
        return Err(CliError::Usage(format!(
            "--labs {}: every NAME-lab.xml needs its NAME-grid.xml beside it; missing for {}",
            dir.display(),
            lone.join(", ")
        )));
    }
    Ok(names
        .into_iter()
        .map(|x| CaseSpec::Files {
            lab: dir.join(format!("{x}-lab.xml")),
            grid: dir.join(format!("{x}-grid.xml")),
            name: x,
            position: 1,
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cases_parse() {
        let CaseSpec::Files {
            name,
            lab,
            grid,
            position,
        } = parse_case("labs/pathFinderEval1.xml,labs/pathGridEval1.xml").expect("parses")
        else {
            panic!("files");
        };
        assert_eq!(name, "pathFinderEval1");
        assert_eq!(lab, PathBuf::from("labs/pathFinderEval1.xml"));
        assert_eq!(grid, PathBuf::from("labs/pathGridEval1.xml"));
        assert_eq!(position, 1);
        let with_pos = parse_case("d/m-lab.xml,d/m-grid.xml,4").expect("parses");
        assert_eq!(with_pos.name(), "m@4");
        for bad in ["a.xml", "a.xml,", "a,b,0", "a,b,x", "a,b,1,2"] {
            assert!(parse_case(bad).is_err(), "{bad}");
        }
        let message = |text| parse_case(text).expect_err("refused");
        assert!(message("a,b,0").contains("must be at least 1"));
        assert!(message("a,b,x").contains("`x` is not a whole number"));
        assert!(message("a.xml,").contains("both a lab file and a grid file"));
    }

    #[test]
    fn the_case_list_digest_follows_names_contents_and_positions() {
        let dir = tempfile::tempdir().expect("dir");
        let file = |name: &str, text: &str| {
            let path = dir.path().join(name);
            std::fs::write(&path, text).expect("writes");
            path
        };
        let (lab, grid) = (file("m-lab.xml", "lab"), file("m-grid.xml", "grid"));
        let spec = |position| CaseSpec::Files {
            name: "m".into(),
            lab: lab.clone(),
            grid: grid.clone(),
            position,
        };
        let one = case_list_digest(&[spec(1)]).expect("reads");
        assert_eq!(one, case_list_digest(&[spec(1)]).expect("reads"));
        assert_ne!(
            one,
            case_list_digest(&[spec(2)]).expect("reads"),
            "position"
        );
        assert_ne!(one, case_list_digest(&[spec(1), spec(1)]).expect("reads"));
        file("m-lab.xml", "another lab");
        assert_ne!(
            one,
            case_list_digest(&[spec(1)]).expect("reads"),
            "contents"
        );
    }
}
