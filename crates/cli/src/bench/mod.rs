//! `ciberpath bench`: the agent in process on many cases (lab + grid + start position), several
//! noise seeds each, in parallel, with a summary, a lower bound per case, JSON / CSV output, and
//! shards that merge back into the unsharded result.
//!
//! * Cases, in this order: the `X-lab.xml` / `X-grid.xml` pairs of `--labs DIR` (sorted by `X`),
//!   every `--case LAB,GRID[,POS]` as given, then the `--generate N` mazes of `--seed S` (the
//!   mazes of `ciberpath gen --seed S --count N` with the same maze options). A case's index in
//!   that list is its `case_index`.
//! * Each case runs with noise seeds 1..=K (`--seeds K`) through [`crate::run::run`], with the
//!   parameters of `--param` or, without it, [`pathfinder_params`] of the effective defaults
//!   (the official noise and the Pathfinder's 5000 cycles). The lab and grid of a parameter file
//!   are not used: every case names its own.
//! * Runs execute on a rayon pool of `--jobs` threads; the results are collected and kept in
//!   (`case_index`, `noise_seed`) order, so the output never depends on `--jobs`. A progress bar
//!   (cases done, successes, ETA) goes to stderr when it is a terminal.
//! * `--shard I/N` (0 ≤ I < N) runs only the cases whose index is I modulo N. `bench merge`
//!   concatenates shard files, sorts by (`case_index`, `noise_seed`) and recomputes the summary,
//!   which gives byte for byte the JSON of the unsharded run.
//! * Each run of the JSON has the fields of `ciberpath run --json` plus `case`, `case_index`,
//!   `noise_seed`, `bound_cycles` ([`bound::lower_bound`]) and `ratio` (`cycles / bound_cycles`).
//!   The fields are written in alphabetical order, the same whether a run was just measured or
//!   read back from a shard (floats are read back exactly: serde_json's `float_roundtrip`).
pub mod bound;
pub mod summary;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use ciberpath_agent::AgentConfig;
use ciberpath_proto::{Grid, Lab, Params, Point};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use crate::error::{read_file, write_file, CliError};
use crate::gen::{self, MazeArgs};
use crate::run::{run, RunReport};
use crate::scenario::{pathfinder_params, Scenario};
use bound::LowerBound;
pub use summary::Summary;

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
}

impl CaseSpec {
    /// The case's name.
    pub fn name(&self) -> &str {
        match self {
            CaseSpec::Files { name, .. } => name,
            CaseSpec::Generated(maze) => &maze.name,
        }
    }

    /// Loads the case with `params` (their `lab` / `grid` set to the files loaded).
    pub fn load(&self, index: usize, params: &Params) -> Result<Case, CliError> {
        let (scenario, position) = match self {
            CaseSpec::Files {
                lab,
                grid,
                position,
                ..
            } => {
                let lab_name = lab.display().to_string();
                let grid_name = grid.display().to_string();
                let lab_value = Lab::parse_bytes(&read_file(lab)?, &lab_name)?;
                let grid_text = String::from_utf8_lossy(&read_file(grid)?).into_owned();
                let grid_value = Grid::parse(&grid_text, &grid_name)?;
                let mut params = params.clone();
                params.lab = Some(lab_name.clone());
                params.grid = Some(grid_name);
                let scenario = Scenario {
                    lab: lab_value,
                    grid: grid_value,
                    params,
                    lab_source: lab_name,
                    distance_fields: Default::default(),
                };
                (scenario, *position)
            }
            CaseSpec::Generated(maze) => (maze.scenario(params.clone())?, 1),
        };
        let positions = scenario.grid.positions.len();
        if position == 0 || position as usize > positions {
            return Err(CliError::Usage(format!(
                "case {}: grid position {position} does not exist (the grid has {positions})",
                self.name()
            )));
        }
        Ok(Case {
            name: self.name().to_string(),
            index,
            scenario,
            position,
        })
    }
}

/// `--shard I/N`: the cases whose index is `I` modulo `N`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, `0..count`.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// Whether case `case_index` belongs to this shard.
    pub fn holds(&self, case_index: usize) -> bool {
        case_index % self.count == self.index
    }
}

/// Parses `I/N` with `0 ≤ I < N` (clap value parser).
pub fn parse_shard(text: &str) -> Result<Shard, String> {
    let bad = || format!("`{text}` is not a shard I/N with 0 ≤ I < N (e.g. 0/4)");
    let (i, n) = text.split_once('/').ok_or_else(bad)?;
    let index: usize = i.trim().parse().map_err(|_| bad())?;
    let count: usize = n.trim().parse().map_err(|_| bad())?;
    if count == 0 || index >= count {
        return Err(bad());
    }
    Ok(Shard { index, count })
}

/// Parses `LAB,GRID` or `LAB,GRID,POS` (clap value parser). The name is the lab file's stem,
/// without a trailing `-lab`, with `@POS` when a position is given.
pub fn parse_case(text: &str) -> Result<CaseSpec, String> {
    let parts: Vec<&str> = text.split(',').collect();
    let bad = || format!("`{text}` is not a case LAB,GRID or LAB,GRID,POS");
    let (lab, grid, position) = match parts[..] {
        [lab, grid] => (lab, grid, None),
        [lab, grid, pos] => (
            lab,
            grid,
            Some(
                pos.trim()
                    .parse::<u32>()
                    .ok()
                    .filter(|&p| p >= 1)
                    .ok_or_else(bad)?,
            ),
        ),
        _ => return Err(bad()),
    };
    if lab.is_empty() || grid.is_empty() {
        return Err(bad());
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
    let entries = std::fs::read_dir(dir).map_err(|source| CliError::File {
        action: crate::error::READ,
        path: dir.to_path_buf(),
        source,
    })?;
    let mut names = Vec::new();
    for entry in entries {
        let entry = entry.map_err(|source| CliError::File {
            action: crate::error::READ,
            path: dir.to_path_buf(),
            source,
        })?;
        let file = entry.file_name().to_string_lossy().into_owned();
        if let Some(x) = file.strip_suffix("-lab.xml") {
            names.push(x.to_string());
        }
    }
    names.sort();
    if names.is_empty() {
        return Err(CliError::Usage(format!(
            "{}: no X-lab.xml files",
            dir.display()
        )));
    }
    names
        .into_iter()
        .map(|x| {
            let grid = dir.join(format!("{x}-grid.xml"));
            if !grid.is_file() {
                return Err(CliError::Usage(format!(
                    "{}: {x}-lab.xml has no {x}-grid.xml beside it",
                    dir.display()
                )));
            }
            Ok(CaseSpec::Files {
                lab: dir.join(format!("{x}-lab.xml")),
                grid,
                name: x,
                position: 1,
            })
        })
        .collect()
}

/// What a run's success, collisions and the summary are computed from, read from its report.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RunFacts {
    /// `success`.
    pub success: bool,
    /// `cycles`.
    pub cycles: u32,
    /// `collisions`.
    pub collisions: i64,
    /// `return_optimal`.
    pub return_optimal: bool,
    /// `pose_error_max`.
    pub pose_error_max: f64,
}

impl RunFacts {
    fn of(report: &Map<String, Value>) -> Result<RunFacts, String> {
        let field = |name: &str| report.get(name).ok_or(format!("no `{name}`"));
        let boolean = |name: &str| {
            field(name)?
                .as_bool()
                .ok_or(format!("`{name}` is not true/false"))
        };
        let int = |name: &str| {
            field(name)?
                .as_i64()
                .ok_or(format!("`{name}` is not an integer"))
        };
        let cycles = field("cycles")?
            .as_u64()
            .and_then(|c| u32::try_from(c).ok())
            .ok_or("`cycles` is not a cycle count")?;
        Ok(RunFacts {
            success: boolean("success")?,
            cycles,
            collisions: int("collisions")?,
            return_optimal: boolean("return_optimal")?,
            pose_error_max: field("pose_error_max")?
                .as_f64()
                .ok_or("`pose_error_max` is not a number")?,
        })
    }
}

/// One run of a bench: the `run --json` fields and the bench's own.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BenchRun {
    /// The fields of `ciberpath run --json`.
    #[serde(flatten)]
    pub report: Map<String, Value>,
    /// The case's name.
    pub case: String,
    /// The case's index in the unsharded case list.
    pub case_index: usize,
    /// The simulator's noise seed.
    pub noise_seed: u32,
    /// [`bound::lower_bound`] in cycles; `None` when the token is walled off.
    pub bound_cycles: Option<u32>,
    /// `cycles / bound_cycles`.
    pub ratio: Option<f64>,
    /// The facts the summary uses, read from `report`.
    #[serde(skip)]
    pub facts: RunFacts,
}

impl BenchRun {
    /// A run from its report.
    pub fn new(
        report: &RunReport,
        case: &Case,
        noise_seed: u32,
        bound: Option<LowerBound>,
    ) -> Result<BenchRun, CliError> {
        let encode = |e: &dyn std::fmt::Display| {
            CliError::Mission(format!("cannot encode the report of {}: {e}", case.name))
        };
        let report = match serde_json::to_value(report).map_err(|e| encode(&e))? {
            Value::Object(map) => map,
            other => return Err(encode(&format!("not an object: {other}"))),
        };
        let facts = RunFacts::of(&report).map_err(|e| encode(&e))?;
        let bound_cycles = bound.map(|b| b.cycles);
        Ok(BenchRun {
            report,
            case: case.name.clone(),
            case_index: case.index,
            noise_seed,
            bound_cycles,
            ratio: bound_cycles
                .filter(|&b| b > 0)
                .map(|b| f64::from(facts.cycles) / f64::from(b)),
            facts,
        })
    }

    /// The order of runs in every report.
    pub fn order_key(&self) -> (usize, u32) {
        (self.case_index, self.noise_seed)
    }
}

/// The bench JSON: `{"runs": [...], "summary": {...}}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BenchReport {
    /// Every run, in (`case_index`, `noise_seed`) order.
    pub runs: Vec<BenchRun>,
    /// Over all runs.
    pub summary: Summary,
}

impl BenchReport {
    /// The report of `runs` (sorted here).
    pub fn new(mut runs: Vec<BenchRun>) -> BenchReport {
        runs.sort_by_key(BenchRun::order_key);
        let summary = Summary::of(&runs);
        BenchReport { runs, summary }
    }

    /// Reads a bench JSON file (`name` for messages).
    pub fn parse(text: &str, name: &str) -> Result<BenchReport, CliError> {
        let mut report: BenchReport = serde_json::from_str(text)
            .map_err(|e| CliError::Usage(format!("{name}: not a bench JSON file: {e}")))?;
        for (i, run) in report.runs.iter_mut().enumerate() {
            run.facts = RunFacts::of(&run.report)
                .map_err(|e| CliError::Usage(format!("{name}: run {i}: {e}")))?;
        }
        Ok(report)
    }

    /// Shards (with their file names) merged: runs sorted, a run present in two shards kept
    /// once if identical and refused if not, the summary recomputed.
    pub fn merge(shards: Vec<(String, BenchReport)>) -> Result<BenchReport, CliError> {
        let mut runs: Vec<(String, BenchRun)> = shards
            .into_iter()
            .flat_map(|(name, report)| report.runs.into_iter().map(move |r| (name.clone(), r)))
            .collect();
        runs.sort_by_key(|(_, r)| r.order_key());
        let mut merged: Vec<BenchRun> = Vec::with_capacity(runs.len());
        let mut last_file = String::new();
        for (file, run) in runs {
            if let Some(previous) = merged.last() {
                if previous.order_key() == run.order_key() {
                    if *previous != run {
                        return Err(CliError::Usage(format!(
                            "{last_file} and {file} hold different results for case {} (index {}) seed {}",
                            run.case, run.case_index, run.noise_seed
                        )));
                    }
                    continue;
                }
            }
            last_file = file;
            merged.push(run);
        }
        Ok(BenchReport::new(merged))
    }

    /// The JSON text: one run per line, then the summary.
    pub fn to_json(&self) -> Result<String, CliError> {
        let encode = |e: serde_json::Error| {
            CliError::Mission(format!("cannot encode the bench report: {e}"))
        };
        let mut out = String::from("{\"runs\": [\n");
        for (i, run) in self.runs.iter().enumerate() {
            out.push_str(&serde_json::to_string(run).map_err(encode)?);
            out.push_str(if i + 1 < self.runs.len() { ",\n" } else { "\n" });
        }
        out.push_str("],\n\"summary\": ");
        out.push_str(&serde_json::to_string(&self.summary).map_err(encode)?);
        out.push_str("}\n");
        Ok(out)
    }

    /// Number of runs that did not succeed.
    pub fn failures(&self) -> usize {
        self.runs.iter().filter(|r| !r.facts.success).count()
    }
}

/// How to run the cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunOptions {
    /// Noise seeds 1..=`seeds` per case.
    pub seeds: u32,
    /// Threads (`None`: one per core).
    pub jobs: Option<usize>,
    /// Draw a progress bar on stderr (only when it is a terminal).
    pub progress: bool,
}

impl Case {
    /// [`bound::lower_bound`] of the case, with the start and the token as [`crate::run`] judges
    /// them: the start is the grid position, the token the first target outside the start cell.
    pub fn lower_bound(&self) -> Option<LowerBound> {
        let lab = &self.scenario.lab;
        let start = self
            .scenario
            .grid
            .positions
            .get((self.position as usize).checked_sub(1)?)?;
        let start = Point {
            x: start.x,
            y: start.y,
        };
        let cell = |p: Point| ((p.x / 2.0).floor(), (p.y / 2.0).floor());
        let token = lab
            .targets
            .iter()
            .find(|t| cell(t.position) != cell(start))?;
        bound::lower_bound(lab, start, token)
    }
}

/// Runs every case with every noise seed; the runs come back in (`case_index`, `noise_seed`)
/// order whatever the number of threads. The first error (in that order) stops the bench.
pub fn run_cases(cases: &[Case], options: &RunOptions) -> Result<Vec<BenchRun>, CliError> {
    let bounds: Vec<Option<LowerBound>> = cases.iter().map(Case::lower_bound).collect();
    let jobs: Vec<(usize, u32)> = (0..cases.len())
        .flat_map(|c| (1..=options.seeds).map(move |s| (c, s)))
        .collect();
    let threads = options.jobs.unwrap_or(0);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| CliError::Mission(format!("cannot start {threads} threads: {e}")))?;
    let progress = Progress::new(cases.len(), jobs.len(), options.seeds, options.progress);
    let results: Vec<Result<BenchRun, CliError>> = pool.install(|| {
        jobs.par_iter()
            .map(|&(c, seed)| {
                let case = &cases[c];
                let result = run(&case.scenario, seed, case.position, AgentConfig::default())
                    .and_then(|report| BenchRun::new(&report, case, seed, bounds[c]));
                progress.done(c, result.as_ref().is_ok_and(|r| r.facts.success));
                result
            })
            .collect()
    });
    progress.finish();
    results.into_iter().collect()
}

/// The progress bar: runs done of all, cases whose every seed is done, successes, ETA.
struct Progress {
    bar: indicatif::ProgressBar,
    seeds_left: Vec<AtomicUsize>,
    cases_done: AtomicUsize,
    successes: AtomicUsize,
    cases: usize,
}

impl Progress {
    fn new(cases: usize, runs: usize, seeds: u32, draw: bool) -> Progress {
        let bar = if draw {
            indicatif::ProgressBar::with_draw_target(
                Some(runs as u64),
                indicatif::ProgressDrawTarget::stderr(),
            )
        } else {
            indicatif::ProgressBar::hidden()
        };
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{bar:30} {pos}/{len} runs · {msg} · {elapsed} elapsed, ETA {eta}",
        ) {
            bar.set_style(style);
        }
        bar.set_message(format!("0/{cases} cases, 0 successes"));
        Progress {
            bar,
            seeds_left: (0..cases)
                .map(|_| AtomicUsize::new(seeds as usize))
                .collect(),
            cases_done: AtomicUsize::new(0),
            successes: AtomicUsize::new(0),
            cases,
        }
    }

    fn done(&self, case: usize, success: bool) {
        let successes = self
            .successes
            .fetch_add(usize::from(success), Ordering::Relaxed)
            + usize::from(success);
        let case_done = self.seeds_left[case].fetch_sub(1, Ordering::Relaxed) == 1;
        let cases_done = self
            .cases_done
            .fetch_add(usize::from(case_done), Ordering::Relaxed)
            + usize::from(case_done);
        self.bar.set_message(format!(
            "{cases_done}/{} cases, {successes} successes",
            self.cases
        ));
        self.bar.inc(1);
    }

    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

/// `ciberpath bench`.
#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct BenchArgs {
    /// `merge`.
    #[command(subcommand)]
    pub command: Option<BenchCommand>,
    /// Running cases.
    #[command(flatten)]
    pub run: BenchRunArgs,
}

/// `ciberpath bench` subcommands.
#[derive(Debug, clap::Subcommand)]
pub enum BenchCommand {
    /// Combine shard JSON files into the JSON of the whole bench.
    Merge(MergeArgs),
}

/// `ciberpath bench merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// Shard JSON files written by `bench --shard I/N --json FILE`.
    #[arg(required = true, value_name = "SHARD.json")]
    pub shards: Vec<PathBuf>,
    /// Write the merged JSON here.
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Write the merged runs as CSV here.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
}

/// Options of `ciberpath bench` (without a subcommand).
#[derive(Debug, clap::Args)]
pub struct BenchRunArgs {
    /// Every X-lab.xml of DIR with its X-grid.xml.
    #[arg(long, value_name = "DIR")]
    pub labs: Option<PathBuf>,
    /// A case LAB,GRID or LAB,GRID,POS (grid position, default 1); repeatable.
    #[arg(long = "case", value_name = "LAB,GRID[,POS]", value_parser = parse_case)]
    pub cases: Vec<CaseSpec>,
    /// Generate N mazes (as `ciberpath gen --seed S --count N`).
    #[arg(long, value_name = "N")]
    pub generate: Option<usize>,
    /// Seed of the generated set.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The maze options.
    #[command(flatten)]
    pub maze: MazeArgs,
    /// Parameters file (default: the effective defaults with SimTime 5000).
    #[arg(long, value_name = "FILE")]
    pub param: Option<PathBuf>,
    /// Noise seeds per case (1..=K).
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..))]
    pub seeds: u32,
    /// Threads (default: one per core).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub jobs: Option<u64>,
    /// Write {"runs": [...], "summary": {...}} here.
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Write one CSV line per run here.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Run only the cases whose index is I modulo N (0 ≤ I < N).
    #[arg(long, value_name = "I/N", value_parser = parse_shard)]
    pub shard: Option<Shard>,
}

impl BenchRunArgs {
    /// The case list (unloaded), in case-index order.
    pub fn specs(&self) -> Result<Vec<CaseSpec>, CliError> {
        let mut specs = Vec::new();
        if let Some(dir) = &self.labs {
            specs.extend(labs_in(dir)?);
        }
        specs.extend(self.cases.iter().cloned());
        if let Some(n) = self.generate {
            let mazes = gen::generate(&self.maze.options(self.seed, n))?;
            specs.extend(mazes.into_iter().map(CaseSpec::Generated));
        }
        if specs.is_empty() {
            return Err(CliError::Usage(
                "nothing to run: give --labs DIR, --case LAB,GRID or --generate N".into(),
            ));
        }
        Ok(specs)
    }

    /// The parameters every case runs with.
    pub fn params(&self) -> Result<Params, CliError> {
        match &self.param {
            Some(path) => {
                let text = String::from_utf8_lossy(&read_file(path)?).into_owned();
                Ok(Params::default().parse_over(&text, &path.display().to_string())?)
            }
            None => Ok(pathfinder_params(Params::default())),
        }
    }

    /// Loads this shard's cases.
    pub fn load(&self) -> Result<Vec<Case>, CliError> {
        let params = self.params()?;
        self.specs()?
            .iter()
            .enumerate()
            .filter(|(i, _)| self.shard.is_none_or(|s| s.holds(*i)))
            .map(|(i, spec)| spec.load(i, &params))
            .collect()
    }
}

/// Runs `ciberpath bench` or `ciberpath bench merge`.
pub fn main(args: BenchArgs) -> Result<(), CliError> {
    match args.command {
        Some(BenchCommand::Merge(merge)) => merge_main(merge),
        None => run_main(args.run),
    }
}

fn run_main(args: BenchRunArgs) -> Result<(), CliError> {
    let cases = args.load()?;
    let began = Instant::now();
    let options = RunOptions {
        seeds: args.seeds,
        jobs: args.jobs.map(|j| j as usize),
        progress: true,
    };
    let report = BenchReport::new(run_cases(&cases, &options)?);
    let elapsed = began.elapsed();
    let threads = options.jobs.unwrap_or_else(rayon::current_num_threads);
    finish(&report, args.json.as_deref(), args.csv.as_deref())?;
    println!(
        "{} cases × {} seeds in {:.1} s on {threads} threads",
        cases.len(),
        args.seeds,
        elapsed.as_secs_f64()
    );
    verdict(&report)
}

fn merge_main(args: MergeArgs) -> Result<(), CliError> {
    let shards = args
        .shards
        .iter()
        .map(|path| {
            let name = path.display().to_string();
            let text = String::from_utf8_lossy(&read_file(path)?).into_owned();
            Ok((name.clone(), BenchReport::parse(&text, &name)?))
        })
        .collect::<Result<Vec<_>, CliError>>()?;
    let report = BenchReport::merge(shards)?;
    finish(&report, args.json.as_deref(), args.csv.as_deref())?;
    verdict(&report)
}

/// Writes the files and prints the table and the worst runs.
fn finish(report: &BenchReport, json: Option<&Path>, csv: Option<&Path>) -> Result<(), CliError> {
    if let Some(path) = json {
        write_file(path, report.to_json()?.as_bytes())?;
    }
    if let Some(path) = csv {
        write_file(path, summary::csv(&report.runs).as_bytes())?;
    }
    print!("{}", report.summary.table());
    if !report.runs.is_empty() {
        println!("{}", summary::worst_line(&report.runs, 5));
    }
    Ok(())
}

/// Exit 1 when a run failed.
fn verdict(report: &BenchReport) -> Result<(), CliError> {
    match report.failures() {
        0 => Ok(()),
        n => Err(CliError::Mission(format!(
            "{n} of {} runs failed",
            report.runs.len()
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_partition() {
        assert_eq!(parse_shard("1/4"), Ok(Shard { index: 1, count: 4 }));
        for bad in ["4/4", "1/0", "x/2", "1", "-1/3", "1/2/3"] {
            assert!(parse_shard(bad).is_err(), "{bad}");
        }
        let shards: Vec<Shard> = (0..3).map(|index| Shard { index, count: 3 }).collect();
        for case in 0..20 {
            assert_eq!(shards.iter().filter(|s| s.holds(case)).count(), 1);
        }
    }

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
    }
}
