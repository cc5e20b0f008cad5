//! `ciberpath score`: the official offline score of one agent's map or path file, without gawk.
//!
//! The reference is what the simulator would write for the lab and the start (grid position
//! `--pos`, default 1): `mapping.out` (`protocol.md` §4.3) for a C2 map, `planning.out` (§4.4)
//! for a path and for a C4 map (`--against planning`). The scores are
//! [`ciberpath_sim::grading`]'s replicas of `mapping_score.awk` (§4.6) and `planning_score.awk`
//! (§4.7) at `--compat` (2026 by default, `upstream-2026.md` §9); stdout is exactly what the
//! script prints. A path that breaks the rules still prints its score (0): the exit code is 0
//! whenever the files could be scored, 2 when one cannot be read or the lab has no reference.
use std::path::{Path, PathBuf};

use ciberpath_proto::{Lab, Point};
use ciberpath_sim::{challenge_outputs, grading};
use clap::{Args, ValueEnum};

use crate::error::{read_file, CliError};
use crate::scenario::{Scenario, ScenarioFiles};

/// The reference a map file is compared with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Against {
    /// `mapping.out`, the C2 reference (start `I`).
    Mapping,
    /// `planning.out`, the C4 reference (target digits, no `I`).
    Planning,
}

/// `ciberpath score`'s flags (at least one of `--map` and `--path`).
#[derive(Debug, Args)]
#[command(group(clap::ArgGroup::new("file").required(true).multiple(true).args(["map", "path"])))]
pub struct ScoreArgs {
    /// The agent's map file (27 × 55) to score with mapping_score.awk's rules.
    #[arg(long, value_name = "FILE")]
    pub map: Option<PathBuf>,
    /// The agent's path file (`x y` per line) to score with planning_score.awk's rules, against
    /// planning.out (two or more beacons) or, in a Pathfinder lab (one target), against the tour
    /// start → token → start.
    #[arg(long, value_name = "FILE")]
    pub path: Option<PathBuf>,
    /// The lab the agent ran in.
    #[arg(long, value_name = "FILE")]
    pub lab: PathBuf,
    /// The lab's grid (default: X-grid.xml beside a lab named X-lab.xml).
    #[arg(long, value_name = "FILE")]
    pub grid: Option<PathBuf>,
    /// The grid position the agent started from.
    #[arg(long, default_value_t = 1, value_name = "N", value_parser = crate::args::at_least(1u32))]
    pub pos: u32,
    /// The map's reference: mapping.out (C2) or planning.out (C4).
    #[arg(long, value_enum, default_value = "mapping", value_name = "REF")]
    pub against: Against,
    /// The lab parser's and the scorers' version.
    #[command(flatten)]
    pub compat: crate::args::CompatArg,
}

/// Runs `ciberpath score`: prints each requested score report on stdout.
pub fn main(args: ScoreArgs) -> Result<(), CliError> {
    let scenario = ScenarioFiles {
        lab: Some(args.lab.clone()),
        grid: args.grid.clone(),
        param: None,
        compat: args.compat.compat,
    }
    .load()?;
    let start = start_of(&scenario, args.pos)?;
    if let Some(file) = &args.map {
        let map = text_of(file)?;
        let reference = match args.against {
            Against::Mapping => mapping_reference(&scenario.lab, start)?,
            Against::Planning => planning_reference(&scenario.lab, start)?,
        };
        let scored = grading::mapping_score_at(args.compat.compat, &reference, &map);
        crate::out::text(&scored.report())?;
    }
    if let Some(file) = &args.path {
        let path = text_of(file)?;
        let reference = path_reference(&scenario.lab, start)?;
        let scored = grading::planning_score_at(args.compat.compat, &reference, &path);
        crate::out::text(scored.report())?;
    }
    Ok(())
}

/// The start point of grid position `pos` (1-based).
pub fn start_of(scenario: &Scenario, pos: u32) -> Result<Point, CliError> {
    let count = scenario.grid.positions.len();
    let index = usize::try_from(pos).unwrap_or(usize::MAX).saturating_sub(1);
    let position = scenario.grid.positions.get(index).ok_or_else(|| {
        CliError::Usage(format!(
            "--pos {pos}: the grid has {count} position{}",
            if count == 1 { "" } else { "s" }
        ))
    })?;
    Ok(Point {
        x: position.x,
        y: position.y,
    })
}

/// `mapping.out` for a robot starting at `start`, or why the lab has none.
pub fn mapping_reference(lab: &Lab, start: Point) -> Result<String, CliError> {
    let reference = challenge_outputs::mapping_out(lab, start);
    if reference.is_empty() {
        return Err(no_reference(lab, "mapping.out"));
    }
    Ok(reference)
}

/// `planning.out` for a robot starting at `start`, or why the lab has none.
pub fn planning_reference(lab: &Lab, start: Point) -> Result<String, CliError> {
    let reference = challenge_outputs::planning_out(lab, start)
        .map_err(|e| CliError::Usage(format!("lab {:?}: no planning.out: {e}", lab.name)))?;
    if reference.is_empty() {
        return Err(no_reference(lab, "planning.out"));
    }
    Ok(reference)
}

/// The reference a path file is scored against: `planning.out` for a lab of two or more
/// beacons (C3–C5), else the Pathfinder planning reference, the start and the token as targets
/// 0 and 1 ([`challenge_outputs::pathfinder_planning_out`]).
pub fn path_reference(lab: &Lab, start: Point) -> Result<String, CliError> {
    if lab.beacons.len() >= 2 {
        return planning_reference(lab, start);
    }
    challenge_outputs::pathfinder_planning_out(lab, start)
        .map_err(|e| CliError::Usage(format!("lab {:?}: no planning reference: {e}", lab.name)))?
        .filter(|reference| !reference.is_empty())
        .ok_or_else(|| {
            CliError::Usage(format!(
                "lab {:?} has no target outside the start cell: a path file has nothing to be scored against",
                lab.name
            ))
        })
}

fn no_reference(lab: &Lab, file: &str) -> CliError {
    CliError::Usage(format!(
        "lab {:?} ({} × {}) is smaller than one cell: it has no {file}",
        lab.name, lab.width, lab.height
    ))
}

/// A text file read whole (lossy UTF-8, as awk reads bytes).
fn text_of(path: &Path) -> Result<String, CliError> {
    Ok(String::from_utf8_lossy(&read_file(path)?).into_owned())
}
