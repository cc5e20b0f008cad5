//! The bench JSON: one [`BenchRun`] per run (the `run --json` fields of the agent in process,
//! or the judge's fields of an external agent, and the bench's own), the [`BenchReport`] that
//! holds them with the summary, and `bench merge`'s combination of shard files.
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use super::shard::{self, BenchIdentity, Shard};
use super::{Case, Summary};
use crate::args::Challenge;
use crate::error::CliError;
use crate::external::ExternalRun;
use crate::judge::challenge::{challenge_scores, challenge_success, ChallengeScores};
use crate::judge::{file_scores, wrong_walls};
use crate::run::{Judged, RunReport};
use ciberpath_sim::bound::LowerBound;

/// The `run --json` fields only our agent in process can fill (its belief and its mission):
/// `null` in an external agent's run.
const AGENT_INTERNALS: [&str; 7] = [
    "proven_cycle",
    "pose_error_rms",
    "pose_error_max",
    "heading_error_max_deg",
    "final_state",
    "looks",
    "decisions",
];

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
    /// `pose_error_max` (`None` for an external agent, whose belief is not known).
    pub pose_error_max: Option<f64>,
}

impl RunFacts {
    pub(crate) fn of(report: &Map<String, Value>) -> Result<RunFacts, String> {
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
            pose_error_max: match field("pose_error_max")? {
                Value::Null => None,
                value => Some(value.as_f64().ok_or("`pose_error_max` is not a number")?),
            },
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

/// The error of a run's report that cannot be encoded.
fn encode(case: &Case, e: &dyn std::fmt::Display) -> CliError {
    CliError::encoding(format!("the report of {}", case.name), e)
}

/// A report as a JSON object.
fn object_of(report: &impl Serialize, case: &Case) -> Result<Map<String, Value>, CliError> {
    match serde_json::to_value(report).map_err(|e| encode(case, &e))? {
        Value::Object(map) => Ok(map),
        other => Err(encode(case, &format!("not an object: {other}"))),
    }
}

impl BenchRun {
    /// A run from its report.
    pub fn new(
        report: &RunReport,
        case: &Case,
        noise_seed: u32,
        bound: Option<LowerBound>,
    ) -> Result<BenchRun, CliError> {
        BenchRun::ours(report, case, noise_seed, bound, None)
    }

    /// A run of our agent from its report, at a challenge with the challenge's figures
    /// ([`our_challenge_fields`]) from the judge's verdict on it
    /// ([`crate::run::judge_our_run`]).
    pub fn ours(
        report: &RunReport,
        case: &Case,
        noise_seed: u32,
        bound: Option<LowerBound>,
        challenge: Option<(Challenge, Judged)>,
    ) -> Result<BenchRun, CliError> {
        let mut object = object_of(report, case)?;
        if let Some((challenge, judged)) = challenge {
            // C1 scores no file; C2 the map ([`crate::run::c2_scores`]); C3 the path, C4 both
            // ([`crate::run::planning_scores`]).
            object.extend(our_challenge_fields(challenge, report, case, judged));
            return BenchRun::of_report(object, case, noise_seed, bound)
                .map_err(|e| encode(case, &e));
        }
        let start = case.start().map_or((0.0, 0.0), |p| (p.x, p.y));
        let (map_score, path_score) = file_scores(
            &case.scenario.lab,
            start,
            case.scenario.compat,
            Some(&report.map_text),
            Some(&report.path_text),
        );
        object.insert("map_score".into(), map_score.into());
        object.insert("path_score".into(), path_score.into());
        let wrong = wrong_walls(&case.scenario.lab, start, Some(&report.map_text));
        object.insert("wrong_walls".into(), wrong.into());
        BenchRun::of_report(object, case, noise_seed, bound).map_err(|e| encode(case, &e))
    }

    /// An external agent's run, its fields from the judge ([`crate::judge`]); at a challenge
    /// with the challenge's figures ([`challenge_fields`]).
    pub fn judged(
        run: ExternalRun,
        case: &Case,
        noise_seed: u32,
        bound: Option<LowerBound>,
        challenge: Option<Challenge>,
    ) -> Result<BenchRun, CliError> {
        let mut report = object_of(&run.verdict, case)?;
        if let Some(challenge) = challenge {
            report.extend(challenge_fields(challenge, &run, case));
        }
        report.insert("lab".into(), case.scenario.lab_source.clone().into());
        report.insert("seed".into(), noise_seed.into());
        report.insert("end_reason".into(), run.end_reason.as_str().into());
        report.insert("agent_exit".into(), run.agent_exit.into());
        report.insert("wall_s".into(), run.wall_s.into());
        report.insert("map_score".into(), run.map_score.into());
        report.insert("path_score".into(), run.path_score.into());
        for only_ours in AGENT_INTERNALS {
            report.insert(only_ours.into(), Value::Null);
        }
        // Counted from the map text of an in-process run only.
        report.insert("wrong_walls".into(), Value::Null);
        BenchRun::of_report(report, case, noise_seed, bound).map_err(|e| encode(case, &e))
    }

    fn of_report(
        report: Map<String, Value>,
        case: &Case,
        noise_seed: u32,
        bound: Option<LowerBound>,
    ) -> Result<BenchRun, String> {
        let facts = RunFacts::of(&report)?;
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

/// The fields a challenge run adds (or, for `success`, replaces): `challenge`, `success` (the
/// challenge solved in full), `lap_points` (C1: the simulator's mode-1 score), `map_score_max`,
/// `targets`, `targets_visited` and `all_targets_cycle` ([`crate::judge::challenge`]).
pub fn challenge_fields(
    challenge: Challenge,
    run: &ExternalRun,
    case: &Case,
) -> Map<String, Value> {
    let lab = &case.scenario.lab;
    let start = case.start().map_or((0.0, 0.0), |p| (p.x, p.y));
    let reference = challenge_scores(challenge, lab, start, case.scenario.compat, None, None);
    let scores = ChallengeScores {
        map_score: run.map_score,
        path_score: run.path_score,
        ..reference
    };
    let verdict = &run.verdict;
    let success = challenge_success(challenge, verdict, run.end_reason, &scores);
    let lap_points = (challenge == Challenge::C1).then_some(verdict.score);
    let mut fields = Map::new();
    fields.insert("challenge".into(), challenge.name().into());
    fields.insert("success".into(), success.into());
    fields.insert("lap_points".into(), lap_points.into());
    fields.insert("map_score_max".into(), scores.map_score_max.into());
    fields.insert("targets".into(), lab.targets.len().into());
    fields.insert("targets_visited".into(), verdict.targets_visited.into());
    fields.insert("all_targets_cycle".into(), verdict.all_targets_cycle.into());
    fields
}

/// The fields [`challenge_fields`] adds, and `map_score` and `path_score`, for a run of our
/// agent in process (it plays C1, which scores no file, C2, which scores the map, C3, which
/// scores the path, and C4 and C5, which score both): `success` is the judge's (`judged`, from
/// [`crate::run::judge_our_run`]), `lap_points` the simulator's mode-1 score at C1,
/// `map_score`, `map_score_max` and `path_score` the judge's where the challenge scores them
/// (else `null`); `targets_visited` and `all_targets_cycle` are the judge's at C3 and C4, `null`
/// at C1 and C2.
pub fn our_challenge_fields(
    challenge: Challenge,
    report: &RunReport,
    case: &Case,
    (mapping, success): Judged,
) -> Map<String, Value> {
    let c1 = challenge == Challenge::C1;
    let planning = challenge.scores_path();
    let mut fields = Map::new();
    fields.insert("challenge".into(), challenge.name().into());
    fields.insert("success".into(), success.into());
    fields.insert("lap_points".into(), c1.then_some(report.score).into());
    fields.insert("map_score".into(), mapping.and_then(|s| s.map_score).into());
    fields.insert(
        "map_score_max".into(),
        mapping.and_then(|s| s.map_score_max).into(),
    );
    fields.insert(
        "path_score".into(),
        mapping.and_then(|s| s.path_score).into(),
    );
    fields.insert("targets".into(), case.scenario.lab.targets.len().into());
    let (visited, all_cycle) = match planning {
        true => (
            report.targets_visited.into(),
            report.all_targets_cycle.into(),
        ),
        false => (Value::Null, Value::Null),
    };
    fields.insert("targets_visited".into(), visited);
    fields.insert("all_targets_cycle".into(), all_cycle);
    fields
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
