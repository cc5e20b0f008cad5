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
//! * Every case of the whole list is loaded and checked (files exist and parse, the position is
//!   in the grid) and every output file is checked writable before the first run, whatever the
//!   shard: bad input is reported at once with exit 2, not after a long run.
//! * Runs execute on a rayon pool of `--jobs` threads; the results are collected and kept in
//!   (`case_index`, `noise_seed`) order, so the output never depends on `--jobs`. The progress
//!   goes to stderr ([`progress`]): a bar on a terminal, a line every few seconds otherwise.
//! * `--shard I/N` (0 ≤ I < N) runs only the cases whose index is I modulo N. Every bench JSON
//!   records its shard and the identity of the whole bench ([`shard`]); `bench merge` checks
//!   that its files are every shard of one bench exactly once, concatenates them, sorts by
//!   (`case_index`, `noise_seed`) and recomputes the summary, which gives byte for byte the JSON
//!   of the unsharded run (`"shard": null` included).
//! * Each run of the JSON has the fields of `ciberpath run --json` plus `case`, `case_index`,
//!   `noise_seed`, `bound_cycles` ([`ciberpath_sim::bound::lower_bound`]) and `ratio`
//!   (`cycles / bound_cycles`). The fields are written in alphabetical order, the same whether a run was just measured or
//!   read back from a shard (floats are read back exactly: serde_json's `float_roundtrip`).
//!   The file reads `{"bench": {...}, "shard": "I/N" or null, "runs": [...], "summary": {...}}`
//!   with one run per line.
pub mod cases;
pub mod progress;
pub mod shard;
pub mod summary;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use ciberpath_agent::AgentConfig;
use ciberpath_proto::Params;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use crate::args::{at_least, between};
use crate::error::{read_file, write_output, CliError};
use crate::gen::{self, GenOptions, Heading, MAX_DISTANCE};
use crate::output::Requested;
use crate::run::{run, RunReport};
use crate::scenario::pathfinder_params;
pub use cases::{labs_in, parse_case, Case, CaseSpec};
use ciberpath_sim::bound::LowerBound;
use progress::{Progress, ProgressMode};
pub use shard::{parse_shard, BenchIdentity, Shard};
pub use summary::Summary;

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
    /// [`ciberpath_sim::bound::lower_bound`] in cycles; `None` when the token is walled off.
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
            CliError::encoding(format!("the report of {}", case.name), e)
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

/// The bench JSON: `{"bench": {...}, "shard": ..., "runs": [...], "summary": {...}}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BenchReport {
    /// The whole bench these runs belong to ([`shard`]).
    pub bench: BenchIdentity,
    /// The shard of the bench these runs are; `None` for the whole bench.
    pub shard: Option<Shard>,
    /// Every run, in (`case_index`, `noise_seed`) order.
    pub runs: Vec<BenchRun>,
    /// Over all runs.
    pub summary: Summary,
}

impl BenchReport {
    /// The report of `runs` (sorted here) of shard `shard` of bench `bench`.
    pub fn new(bench: BenchIdentity, shard: Option<Shard>, mut runs: Vec<BenchRun>) -> BenchReport {
        runs.sort_by_key(BenchRun::order_key);
        let summary = Summary::of(&runs);
        BenchReport {
            bench,
            shard,
            runs,
            summary,
        }
    }

    /// Reads a bench JSON file (`name` for messages). A file without `bench` and `shard`
    /// (written before they were recorded) is refused: its shard cannot be known.
    pub fn parse(text: &str, name: &str) -> Result<BenchReport, CliError> {
        let not_bench = |why: &dyn std::fmt::Display| {
            CliError::Usage(format!("{name}: not a bench JSON file: {why}"))
        };
        let value: Value = serde_json::from_str(text).map_err(|e| not_bench(&e))?;
        let Some(object) = value.as_object() else {
            return Err(not_bench(&"not a JSON object"));
        };
        if !(object.contains_key("runs") && object.contains_key("summary")) {
            return Err(not_bench(&"no `runs` and `summary`"));
        }
        if !(object.contains_key("bench") && object.contains_key("shard")) {
            return Err(CliError::Usage(format!(
                "{name}: this bench JSON does not say which bench and shard it is (written by an older ciberpath); run the bench (or shard) again"
            )));
        }
        let mut report: BenchReport = serde_json::from_value(value).map_err(|e| not_bench(&e))?;
        for (i, run) in report.runs.iter_mut().enumerate() {
            run.facts = RunFacts::of(&run.report)
                .map_err(|e| CliError::Usage(format!("{name}: run {i}: {e}")))?;
        }
        Ok(report)
    }

    /// Files (with their names) merged into the whole bench: they must be every shard of one
    /// bench once, each with exactly its runs, or one whole bench ([`shard::check_set`],
    /// [`shard::check_runs`]); the runs are sorted and the summary recomputed.
    pub fn merge(files: Vec<(String, BenchReport)>) -> Result<BenchReport, CliError> {
        let parts: Vec<shard::Part> = files
            .iter()
            .map(|(file, report)| shard::Part {
                file,
                identity: &report.bench,
                shard: report.shard,
            })
            .collect();
        shard::check_set(&parts)?;
        for (part, (_, report)) in parts.iter().zip(&files) {
            let keys: Vec<(usize, u32)> = report.runs.iter().map(BenchRun::order_key).collect();
            shard::check_runs(part, &keys)?;
        }
        let Some(bench) = files.first().map(|(_, r)| r.bench.clone()) else {
            return Err(CliError::Usage("bench merge: no files given".into()));
        };
        let runs = files.into_iter().flat_map(|(_, r)| r.runs).collect();
        Ok(BenchReport::new(bench, None, runs))
    }

    /// The JSON text: the bench and the shard, one run per line, then the summary.
    pub fn to_json(&self) -> Result<String, CliError> {
        let encode = |e: serde_json::Error| CliError::encoding("the bench report", e);
        let mut out = String::from("{\"bench\": ");
        out.push_str(&serde_json::to_string(&self.bench).map_err(encode)?);
        out.push_str(",\n\"shard\": ");
        out.push_str(&serde_json::to_string(&self.shard).map_err(encode)?);
        out.push_str(",\n\"runs\": [\n");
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
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunOptions {
    /// Noise seeds 1..=`seeds` per case.
    pub seeds: u32,
    /// Threads (`None`: one per core).
    pub jobs: Option<usize>,
    /// How the progress is shown on stderr.
    pub progress: ProgressMode,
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
    let progress = Progress::new(jobs.len(), options.progress);
    let results: Vec<Result<BenchRun, CliError>> = progress.around(options.progress, || {
        pool.install(|| {
            jobs.par_iter()
                .map(|&(c, seed)| {
                    let case = &cases[c];
                    let result = run(
                        &case.scenario,
                        seed,
                        case.position,
                        AgentConfig::from_params(&case.scenario.params),
                    )
                    .and_then(|report| BenchRun::new(&report, case, seed, bounds[c]));
                    progress.done(result.as_ref().is_ok_and(|r| r.facts.success));
                    result
                })
                .collect()
        })
    });
    results.into_iter().collect()
}

/// A bench ready to run: this shard's cases, checked, and what the report records.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The cases of this shard (all of them without `--shard`).
    pub cases: Vec<Case>,
    /// The number of cases of the whole bench.
    pub all_cases: usize,
    /// The whole bench.
    pub identity: BenchIdentity,
    /// `--shard`.
    pub shard: Option<Shard>,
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
    /// Combine the shard files of one bench (every shard once) into the JSON of the whole bench.
    Merge(MergeArgs),
    /// Compare two bench results run by run (paired by case and noise seed).
    Compare(crate::compare::CompareArgs),
}

/// `ciberpath bench merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// Shard JSON files written by `bench --shard I/N --json FILE`, every I from 0 to N−1 once.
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
    /// Every NAME-lab.xml of DIR with its NAME-grid.xml.
    #[arg(long, value_name = "DIR")]
    pub labs: Option<PathBuf>,
    /// A case LAB,GRID or LAB,GRID,POS (grid position, default 1); repeatable.
    #[arg(long = "case", value_name = "LAB,GRID[,POS]", value_parser = parse_case)]
    pub cases: Vec<CaseSpec>,
    /// Generate N mazes (as `ciberpath gen --seed S --count N`).
    #[arg(long, value_name = "N", value_parser = at_least(1usize),
          allow_negative_numbers = true)]
    pub generate: Option<usize>,
    /// With --generate: seed of the set (not a noise seed: those are 1..=--seeds) [default: 1].
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// With --generate: fraction of the spanning tree's remaining inner walls removed, for
    /// loops, from 0 (perfect mazes) to 1 [default: 0.1].
    #[arg(long, value_name = "FRACTION", value_parser = between(0.0, 1.0),
          allow_negative_numbers = true)]
    pub loops: Option<f64>,
    /// With --generate: least token–start distance, in cell steps, from 1 to 97 [default: 6].
    #[arg(long, value_name = "CELLS", value_parser = between(1, MAX_DISTANCE),
          allow_negative_numbers = true)]
    pub min_distance: Option<usize>,
    /// With --generate: start heading, random (one of 0, 90, 180, -90 per maze) or one of them
    /// for all [default: random].
    #[arg(long, value_parser = gen::parse_heading, allow_hyphen_values = true)]
    pub heading: Option<Heading>,
    /// Parameters file (default: the effective defaults with SimTime 5000); its Lab= and Grid=
    /// are not used, every case names its own.
    #[arg(long, value_name = "FILE")]
    pub param: Option<PathBuf>,
    /// `--compat`.
    #[command(flatten)]
    pub compat: crate::args::CompatArg,
    /// Noise seeds per case (1..=K).
    #[arg(long, value_name = "K", default_value_t = 3, value_parser = at_least(1u32),
          allow_negative_numbers = true)]
    pub seeds: u32,
    /// Threads (default: one per core).
    #[arg(long, value_name = "N", value_parser = at_least(1usize),
          allow_negative_numbers = true)]
    pub jobs: Option<usize>,
    /// Write {"bench": ..., "shard": ..., "runs": [...], "summary": {...}} here.
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Write one CSV line per run here.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Run only the cases whose index is I modulo N (0 ≤ I < N); the JSON records it for
    /// `bench merge`.
    #[arg(long, value_name = "I/N", value_parser = parse_shard)]
    pub shard: Option<Shard>,
    /// Seconds between two progress lines when stderr is not a terminal.
    #[arg(long, value_name = "SECONDS", hide = true, default_value_t = 5.0,
          value_parser = between(0.01, 86_400.0))]
    pub progress_every: f64,
}

impl BenchRunArgs {
    /// The `--generate` options; the maze flags without `--generate` are refused (they would
    /// change nothing).
    fn generation(&self) -> Result<Option<GenOptions>, CliError> {
        let Some(count) = self.generate else {
            let given = [
                ("--seed", self.seed.is_some()),
                ("--loops", self.loops.is_some()),
                ("--min-distance", self.min_distance.is_some()),
                ("--heading", self.heading.is_some()),
            ];
            if let Some((flag, _)) = given.iter().find(|(_, given)| *given) {
                return Err(CliError::Usage(format!(
                    "{flag} describes the mazes of --generate N, and no --generate was given (the noise seeds are 1..=--seeds)"
                )));
            }
            return Ok(None);
        };
        let defaults = GenOptions::default();
        Ok(Some(GenOptions {
            seed: self.seed.unwrap_or(defaults.seed),
            count,
            loops: self.loops.unwrap_or(defaults.loops),
            min_distance: self.min_distance.unwrap_or(defaults.min_distance),
            heading: self.heading.unwrap_or(defaults.heading),
        }))
    }

    /// The case list (unloaded), in case-index order.
    pub fn specs(&self) -> Result<Vec<CaseSpec>, CliError> {
        let generation = self.generation()?;
        let mut specs = Vec::new();
        if let Some(dir) = &self.labs {
            specs.extend(labs_in(dir)?);
        }
        specs.extend(self.cases.iter().cloned());
        if let Some(options) = generation {
            let mazes = gen::generate(&options)?;
            specs.extend(mazes.into_iter().map(CaseSpec::Generated));
        }
        if specs.is_empty() {
            return Err(CliError::Usage(
                "nothing to run: give --labs DIR, --case LAB,GRID or --generate N".into(),
            ));
        }
        Ok(specs)
    }

    /// Loads and checks every case, keeps this shard's, and records the bench's identity.
    pub fn plan(&self) -> Result<Plan, CliError> {
        let param_bytes = self.param.as_deref().map(read_file).transpose()?;
        let params = match (&self.param, &param_bytes) {
            (Some(path), Some(bytes)) => Params::default()
                .parse_over(&String::from_utf8_lossy(bytes), &path.display().to_string())?,
            _ => pathfinder_params(Params::default()),
        };
        let specs = self.specs()?;
        let mut cases = specs
            .iter()
            .enumerate()
            .map(|(i, spec)| spec.load(i, &params, self.compat.compat))
            .collect::<Result<Vec<Case>, CliError>>()?;
        let identity = BenchIdentity {
            cases: specs.len(),
            case_list: cases::case_list_digest(&specs)?,
            param: param_bytes.map(|b| shard::Digest::default().field(&b).text()),
            seeds: self.seeds,
        };
        if let Some(shard) = self.shard {
            cases.retain(|case| shard.holds(case.index));
        }
        Ok(Plan {
            cases,
            all_cases: specs.len(),
            identity,
            shard: self.shard,
        })
    }
}

/// Runs `ciberpath bench` or `ciberpath bench merge`.
pub fn main(args: BenchArgs) -> Result<(), CliError> {
    match args.command {
        Some(BenchCommand::Merge(merge)) => merge_main(merge),
        Some(BenchCommand::Compare(compare)) => crate::compare::main(compare),
        None => run_main(args.run),
    }
}

fn run_main(args: BenchRunArgs) -> Result<(), CliError> {
    check_outputs(args.json.as_deref(), args.csv.as_deref())?;
    let plan = args.plan()?;
    if let (Some(shard), true) = (plan.shard, plan.cases.is_empty()) {
        eprintln!(
            "bench: shard {shard} holds no cases (the bench has {}); its report has no runs",
            plan.all_cases
        );
    }
    let began = Instant::now();
    let options = RunOptions {
        seeds: args.seeds,
        jobs: args.jobs,
        progress: ProgressMode::for_stderr(Duration::from_secs_f64(args.progress_every)),
    };
    let runs = run_cases(&plan.cases, &options)?;
    let report = BenchReport::new(plan.identity, plan.shard, runs);
    let elapsed = began.elapsed();
    let threads = options.jobs.unwrap_or_else(rayon::current_num_threads);
    finish(&report, args.json.as_deref(), args.csv.as_deref())?;
    let cases = match plan.shard {
        Some(shard) => format!(
            "{} (shard {shard} of {})",
            plural(plan.cases.len(), "case"),
            plan.all_cases
        ),
        None => plural(plan.cases.len(), "case"),
    };
    crate::out::line(&format!(
        "{cases} × {} in {:.1} s on {}",
        plural(args.seeds as usize, "seed"),
        elapsed.as_secs_f64(),
        plural(threads, "thread")
    ))?;
    verdict(&report)
}

fn merge_main(args: MergeArgs) -> Result<(), CliError> {
    check_outputs(args.json.as_deref(), args.csv.as_deref())?;
    let files = args
        .shards
        .iter()
        .map(|path| {
            let name = path.display().to_string();
            let text = String::from_utf8_lossy(&read_file(path)?).into_owned();
            Ok((name.clone(), BenchReport::parse(&text, &name)?))
        })
        .collect::<Result<Vec<_>, CliError>>()?;
    let report = BenchReport::merge(files)?;
    finish(&report, args.json.as_deref(), args.csv.as_deref())?;
    verdict(&report)
}

/// Refuses, before anything runs, output files that could not be written (`crate::output`):
/// a folder, a file in a folder that does not exist, a file without write permission, `--json`
/// and `--csv` the same.
fn check_outputs(json: Option<&Path>, csv: Option<&Path>) -> Result<(), CliError> {
    let requested: Vec<Requested<'_>> = [("--json", json), ("--csv", csv)]
        .into_iter()
        .filter_map(|(flag, path)| {
            path.map(|path| Requested {
                flag,
                path,
                extensions: &[],
            })
        })
        .collect();
    crate::output::check(&requested, &[])
}

/// Writes the files (each named on stderr) and prints the table and the worst runs.
fn finish(report: &BenchReport, json: Option<&Path>, csv: Option<&Path>) -> Result<(), CliError> {
    if let Some(path) = json {
        write_output(path, report.to_json()?.as_bytes())?;
    }
    if let Some(path) = csv {
        write_output(path, summary::csv(&report.runs).as_bytes())?;
    }
    crate::out::text(&report.summary.table())?;
    if !report.runs.is_empty() {
        crate::out::line(&summary::worst_line(&report.runs, 5))?;
    }
    Ok(())
}

/// `1 run`, `3 runs`.
pub(crate) fn plural(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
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
    use clap::Args as _;

    #[test]
    fn the_maze_flags_document_the_generator_defaults() {
        let command = BenchRunArgs::augment_args(clap::Command::new("bench"));
        let help = |id: &str| {
            command
                .get_arguments()
                .find(|a| a.get_id() == id)
                .and_then(|a| a.get_help())
                .map(|h| h.to_string())
                .unwrap_or_default()
        };
        let defaults = GenOptions::default();
        assert!(help("seed").contains(&format!("[default: {}]", defaults.seed)));
        assert!(help("loops").contains(&format!("[default: {}]", defaults.loops)));
        assert!(help("min_distance").contains(&format!("[default: {}]", defaults.min_distance)));
        assert_eq!(defaults.heading, Heading::Random);
        assert!(help("heading").contains("[default: random]"));
    }

    #[test]
    fn json_and_csv_on_one_file_are_refused() {
        let dir = tempfile::tempdir().expect("dir");
        let fresh = dir.path().join("fresh.json");
        assert!(check_outputs(Some(&fresh), None).is_ok());
        let same = check_outputs(Some(&fresh), Some(&fresh)).expect_err("refused");
        assert_eq!(same.exit_code(), 2);
        assert!(same.to_string().contains("both name"), "{same}");
    }
}
