//! `ciberpath bench`: an agent — ours in process, or any CiberRato agent as an external process
//! with `--agent CMD` ([`crate::external`]) — on many cases (lab + grid + start position),
//! several noise seeds each, in parallel, with a summary, a lower bound per case, JSON / CSV
//! output, and shards that merge back into the unsharded result.
//!
//! * Cases, in this order: the `X-lab.xml` / `X-grid.xml` pairs of `--labs DIR` (sorted by `X`),
//!   every `--case LAB,GRID[,POS]` as given, then the `--generate N` mazes of `--seed S` (the
//!   mazes of `ciberpath gen --seed S --count N` with the same maze options). A case's index in
//!   that list is its `case_index`.
//! * Each case runs with noise seeds 1..=K (`--seeds K`) through [`crate::run::run`], with the
//!   parameters of `--param` or, without it, [`crate::scenario::pathfinder_params`] of the effective defaults
//!   (the official noise and the Pathfinder's 5000 cycles). The lab and grid of a parameter file
//!   are not used: every case names its own.
//! * `--challenge c1..c5` (with `--agent`, or our agent in process) runs the
//!   rmi-2122 challenge instead: its scoring mode and parameters ([`crate::challenge`]; a
//!   `--param` file is read over them), its official lab when no case is given, `gen
//!   --challenge` labs for `--generate`, and per run the challenge's figures (lap points, map and
//!   path scores, targets, success: [`crate::judge::challenge`]) with a summary of them.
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
//!   `noise_seed`, `bound_cycles` ([`ciberpath_sim::bound::lower_bound`]) and `ratio` (`cycles / bound_cycles`).
//!   An external agent's run has the same fields, computed by [`crate::judge`] from the
//!   simulator's truth (`null` where only our agent knows the value: its pose errors, proof,
//!   looks, decisions, mission state), plus `end_reason`, `agent_exit` and `wall_s`.
//!   The fields are written in alphabetical order, the same whether a run was just measured or
//!   read back from a shard (floats are read back exactly: serde_json's `float_roundtrip`).
//!   The file reads `{"bench": {...}, "shard": "I/N" or null, "runs": [...], "summary": {...}}`
//!   with one run per line.
pub mod args;
pub mod cases;
pub mod progress;
pub mod report;
pub mod shard;
pub mod summary;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use ciberpath_agent::mission::ExploreOrder;
use ciberpath_agent::AgentConfig;
use rayon::prelude::*;

use crate::error::{read_file, write_output, CliError};
use crate::external::{self, ExternalAgent};
use crate::output::Requested;
use crate::run::{judge_our_run, run_linked, Judged, RunReport};
use crate::serve::LinkFaults;
pub use args::{BenchArgs, BenchCommand, BenchRunArgs, MergeArgs, Plan};
pub use cases::{labs_in, parse_case, Case, CaseSpec};
use ciberpath_sim::bound::LowerBound;
use progress::{Progress, ProgressMode};
pub use report::{BenchReport, BenchRun, RunFacts};
pub use shard::{parse_shard, BenchIdentity, Shard};
pub use summary::Summary;

/// How to run the cases.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOptions {
    /// Noise seeds 1..=`seeds` per case.
    pub seeds: u32,
    /// Threads (`None`: one per core).
    pub jobs: Option<usize>,
    /// How the progress is shown on stderr.
    pub progress: ProgressMode,
    /// `--agent`: the external agent (`None`: ours in process).
    pub agent: Option<ExternalAgent>,
    /// `--record-dir`: where every run's recording goes.
    pub record_dir: Option<PathBuf>,
    /// `--challenge`: the rmi-2122 challenge the runs play (`None`: the Pathfinder). Its runs
    /// have no Pathfinder bound, and the judge adds the challenge's figures
    /// ([`crate::judge::challenge`]).
    pub challenge: Option<crate::args::Challenge>,
    /// `--strategy`: how our agent explores before the token.
    pub explore_order: ExploreOrder,
    /// `--drop-actions`, `--late-actions`, `--fault-seed`: the link's faults, the run with noise
    /// seed N drawing them from fault seed S + N − 1 ([`LinkFaults::for_noise_seed`]), in
    /// process as over UDP.
    pub link: LinkFaults,
}

/// The recording file of a run under `--record-dir DIR`: DIR/CASE/seed-S.json.
pub fn recording_file(dir: &Path, case: &str, seed: u32) -> PathBuf {
    external::RunFiles::new(dir, case, seed)
        .dir
        .with_extension("json")
}

/// Our agent in process on one run, recorded under `record_dir` when given. At `challenge`
/// ([`crate::run::challenge_config`], the challenge's scoring mode) the recording carries the
/// challenge's layer and verdict, as `run --challenge --record` writes it.
fn run_ours(
    case: &Case,
    seed: u32,
    record_dir: Option<&Path>,
    explore_order: ExploreOrder,
    challenge: Option<crate::args::Challenge>,
    link: LinkFaults,
) -> Result<(RunReport, Option<Judged>), CliError> {
    let link = link.for_noise_seed(seed);
    let (position, scenario) = (case.position, &case.scenario);
    if let Some(challenge) = challenge {
        let config = crate::run::challenge_config(challenge, scenario)
            .ok_or_else(|| CliError::Internal("a challenge without a configuration".into()))?;
        let Some(dir) = record_dir else {
            let scoring = challenge.scoring();
            let report = run_linked(scenario, seed, position, config, scoring, link, |_| {})?;
            let judged = judge_our_run(challenge, scenario, position, &report);
            return Ok((report, Some(judged)));
        };
        let (report, recording, scores, success) =
            crate::run::record_challenge_run(challenge, scenario, seed, position, config, link)?;
        write_recording(dir, &case.name, seed, &recording)?;
        return Ok((report, Some((scores, success))));
    }
    let mut config = AgentConfig::from_params(&scenario.params);
    config.mission.explore_order = explore_order;
    let Some(dir) = record_dir else {
        let scoring = ciberpath_sim::ScoringMode::Competitive;
        let report = run_linked(scenario, seed, position, config, scoring, link, |_| {})?;
        return Ok((report, None));
    };
    let (report, recording) =
        crate::render::record_run_with(scenario, seed, position, config, link)?;
    write_recording(dir, &case.name, seed, &recording)?;
    Ok((report, None))
}

/// Writes `recording` as DIR/CASE/seed-S.json ([`recording_file`]).
fn write_recording(
    dir: &Path,
    case: &str,
    seed: u32,
    recording: &crate::record::Recording,
) -> Result<(), CliError> {
    let file = recording_file(dir, case, seed);
    if let Some(folder) = file.parent() {
        external::make_folder(folder)?;
    }
    let outputs = crate::render::Outputs {
        record: Some(file),
        ..Default::default()
    };
    outputs.write(recording)
}

/// Runs every case with every noise seed; the runs come back in (`case_index`, `noise_seed`)
/// order whatever the number of threads. The first error (in that order) stops the bench.
pub fn run_cases(cases: &[Case], options: &RunOptions) -> Result<Vec<BenchRun>, CliError> {
    let bounds: Vec<Option<LowerBound>> = cases
        .iter()
        .map(|case| case.lower_bound().filter(|_| options.challenge.is_none()))
        .collect();
    let jobs: Vec<(usize, u32)> = (0..cases.len())
        .flat_map(|c| (1..=options.seeds).map(move |s| (c, s)))
        .collect();
    let threads = options.jobs.unwrap_or(0);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| CliError::Mission(format!("cannot start {threads} threads: {e}")))?;
    let progress = Progress::new(jobs.len(), options.progress);
    let slots = options
        .agent
        .as_ref()
        .map(|_| external::Slots::new(pool.current_num_threads()));
    let results: Vec<Result<BenchRun, CliError>> = progress.around(options.progress, || {
        pool.install(|| {
            jobs.par_iter()
                .map(|&(c, seed)| {
                    let case = &cases[c];
                    let result = match (&options.agent, &slots) {
                        (Some(agent), Some(slots)) => agent
                            .run(case, seed, slots, options.record_dir.as_deref())
                            .and_then(|run| {
                                BenchRun::judged(run, case, seed, bounds[c], options.challenge)
                            }),
                        _ => run_ours(
                            case,
                            seed,
                            options.record_dir.as_deref(),
                            options.explore_order,
                            options.challenge,
                            options.link,
                        )
                        .and_then(|(report, judged)| {
                            let challenge = options.challenge.zip(judged);
                            BenchRun::ours(&report, case, seed, bounds[c], challenge)
                        }),
                    };
                    progress.done(result.as_ref().is_ok_and(|r| r.facts.success));
                    result
                })
                .collect()
        })
    });
    results.into_iter().collect()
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
    let link = args.link.faults();
    let agent = args.external.agent()?.map(|agent| ExternalAgent {
        challenge: args.challenge,
        link,
        ..agent
    });
    let options = RunOptions {
        seeds: args.seeds,
        jobs: args.jobs,
        progress: ProgressMode::for_stderr(Duration::from_secs_f64(args.progress_every)),
        agent,
        record_dir: args.record_dir.clone(),
        challenge: args.challenge,
        explore_order: args.strategy.strategy.into(),
        link,
    };
    if options.agent.is_some() {
        external::stop_on_ctrl_c();
    }
    let runs = run_cases(&plan.cases, &options)?;
    let report = BenchReport::new(plan.identity, plan.shard, runs);
    let elapsed = began.elapsed();
    let threads = options.jobs.unwrap_or_else(rayon::current_num_threads);
    finish(&report, args.json.as_deref(), args.csv.as_deref())?;
    if let (Some(k), Some(dir)) = (args.worst, &args.record_dir) {
        draw_worst(&report.runs, k, dir)?;
    }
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

/// `--worst K`: the picture and the replay page of the `k` worst runs ([`summary::worst`]),
/// beside their recordings.
fn draw_worst(runs: &[BenchRun], k: usize, dir: &Path) -> Result<(), CliError> {
    for run in summary::worst(runs, k) {
        let recording = recording_file(dir, &run.case, run.noise_seed);
        let rec = crate::render::load(&recording)?;
        let outputs = crate::render::Outputs {
            render: Some(recording.with_extension("svg")),
            replay: Some(recording.with_extension("html")),
            ..Default::default()
        };
        outputs.write(&rec)?;
    }
    Ok(())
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
