//! The numbers a bench reports over its runs, the table it prints and the CSV it writes.
//!
//! Rates are fractions of all runs. Percentiles are nearest-rank over all runs (a failed run
//! counts with its last cycle): the p-th percentile of n sorted values is the value at rank
//! ⌈p·n⌉, so the median of an even count is the lower middle value. Everything here is computed
//! from the sorted runs alone, so it never depends on `--jobs` or on how the runs were sharded.
//!
//! A bench of a challenge (its runs carry `challenge`) has the challenge's figures instead of the
//! Pathfinder's in its table: lap points, map and path scores (median and least, over the runs
//! that have them) and how many maps and paths were perfect (`map_score == map_score_max`,
//! `path_score == 1`); they are in the summary JSON only then, so a Pathfinder bench's JSON is
//! as before. The CSV gains the challenge's columns in the same way.
use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use super::BenchRun;
use crate::human::{self, ABSENT};

/// The `summary` object of the bench JSON.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Number of runs.
    pub runs: usize,
    /// Fraction of runs that succeeded.
    pub success_rate: Option<f64>,
    /// Number of runs with at least one collision.
    pub collision_runs: usize,
    /// Fraction of runs that came home along a shortest path.
    pub optimal_rate: Option<f64>,
    /// Median cycles.
    pub cycles_median: Option<u32>,
    /// 90th percentile of the cycles.
    pub cycles_p90: Option<u32>,
    /// Most cycles.
    pub cycles_max: Option<u32>,
    /// Largest position error of any run.
    pub pose_error_max: Option<f64>,
    /// Median of `cycles / bound_cycles` over the runs that have a bound.
    pub ratio_median: Option<f64>,
    /// Largest `cycles / bound_cycles`.
    pub ratio_max: Option<f64>,
    /// Median `cells_moved` ([`crate::judge`]).
    pub cells_moved_median: Option<u32>,
    /// Median `cells_to_token` over the runs that found the token.
    pub cells_to_token_median: Option<u32>,
    /// Median `distinct_cells_to_token` over the runs that found the token.
    pub distinct_cells_to_token_median: Option<u32>,
    /// Median `cycles_per_cell` over the runs that moved.
    pub cycles_per_cell_median: Option<f64>,
    /// Median `limit_cycles / cells_moved` over the runs that moved: the cycles per cell of the
    /// same trajectories driven at the wheel limit ([`crate::judge`]).
    #[serde(default)]
    pub limit_cycles_per_cell_median: Option<f64>,
    /// Median `arc_cycles / cells_moved` over the runs that moved: the cycles per cell of the
    /// same cell routes on their centre line's arcs without a stop ([`crate::judge`]).
    #[serde(default)]
    pub arc_cycles_per_cell_median: Option<f64>,
    /// Median `quarter_turns / cells_moved` over the runs that moved.
    #[serde(default)]
    pub quarter_turns_per_cell_median: Option<f64>,
    /// Median `stops` ([`crate::judge`]: how many times the robot became still after moving).
    #[serde(default)]
    pub stops_median: Option<u32>,
    /// Median `spin_cycles` (the cycles spent turning in place).
    #[serde(default)]
    pub spin_cycles_median: Option<u32>,
    /// The challenge of the runs (`--challenge`), absent for the Pathfinder.
    #[serde(flatten, default, skip_serializing_if = "Option::is_none")]
    pub challenge: Option<ChallengeSummary>,
}

/// The challenge figures of a summary (module documentation).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChallengeSummary {
    /// `c1` … `c5`.
    pub challenge: String,
    /// Median `lap_points` (C1).
    pub lap_points_median: Option<i64>,
    /// Least `lap_points`.
    pub lap_points_min: Option<i64>,
    /// Median `map_score` over the runs with a scored map.
    pub map_score_median: Option<f64>,
    /// Least `map_score`.
    pub map_score_min: Option<f64>,
    /// Runs whose map scored `map_score_max`.
    pub perfect_maps: usize,
    /// Median `path_score` over the runs with a scored path.
    pub path_score_median: Option<f64>,
    /// Least `path_score`.
    pub path_score_min: Option<f64>,
    /// Runs whose path scored 1.
    pub perfect_paths: usize,
}

impl ChallengeSummary {
    /// The challenge figures of `runs`, `None` when they are not a challenge's.
    fn of(runs: &[BenchRun]) -> Option<ChallengeSummary> {
        let challenge = runs.first()?.report.get("challenge")?.as_str()?.to_string();
        let numbers = |field: &str| {
            let mut values: Vec<f64> = runs
                .iter()
                .filter_map(|r| r.report.get(field)?.as_f64())
                .collect();
            values.sort_by(f64::total_cmp);
            values
        };
        let mut laps: Vec<i64> = runs
            .iter()
            .filter_map(|r| r.report.get("lap_points")?.as_i64())
            .collect();
        laps.sort_unstable();
        let (maps, paths) = (numbers("map_score"), numbers("path_score"));
        let perfect_maps = runs
            .iter()
            .filter(|r| {
                let score = r.report.get("map_score").and_then(|v| v.as_f64());
                score.is_some() && score == r.report.get("map_score_max").and_then(|v| v.as_f64())
            })
            .count();
        Some(ChallengeSummary {
            challenge,
            lap_points_median: percentile(&laps, 0.5),
            lap_points_min: laps.first().copied(),
            map_score_median: percentile(&maps, 0.5),
            map_score_min: maps.first().copied(),
            perfect_maps,
            path_score_median: percentile(&paths, 0.5),
            path_score_min: paths.first().copied(),
            perfect_paths: paths.iter().filter(|&&p| p == 1.0).count(),
        })
    }
}

/// The sorted values of a whole-number field over the runs that have it.
fn counts(runs: &[BenchRun], field: &str) -> Vec<u32> {
    let mut values: Vec<u32> = runs
        .iter()
        .filter_map(|r| r.report.get(field)?.as_u64())
        .filter_map(|v| u32::try_from(v).ok())
        .collect();
    values.sort_unstable();
    values
}

/// The value at nearest rank ⌈p·n⌉ of sorted `values`.
fn percentile<T: Copy>(sorted: &[T], p: f64) -> Option<T> {
    let n = sorted.len();
    let rank = ((p * n as f64).ceil() as usize).clamp(1, n.max(1));
    sorted.get(rank - 1).copied()
}

impl Summary {
    /// The summary of `runs`.
    pub fn of(runs: &[BenchRun]) -> Summary {
        let n = runs.len();
        let rate = |count: usize| (n > 0).then(|| count as f64 / n as f64);
        let mut cycles: Vec<u32> = runs.iter().map(|r| r.facts.cycles).collect();
        cycles.sort_unstable();
        let mut ratios: Vec<f64> = runs.iter().filter_map(|r| r.ratio).collect();
        ratios.sort_by(f64::total_cmp);
        let mut per_cell: Vec<f64> = runs
            .iter()
            .filter_map(|r| r.report.get("cycles_per_cell")?.as_f64())
            .collect();
        per_cell.sort_by(f64::total_cmp);
        let per_cell_of = |field: &str| {
            let mut values: Vec<f64> = runs
                .iter()
                .filter_map(|r| {
                    let cells = r.report.get("cells_moved")?.as_f64()?;
                    let value = r.report.get(field)?.as_f64()?;
                    (cells > 0.0).then_some(value / cells)
                })
                .collect();
            values.sort_by(f64::total_cmp);
            percentile(&values, 0.5)
        };
        Summary {
            runs: n,
            success_rate: rate(runs.iter().filter(|r| r.facts.success).count()),
            collision_runs: runs.iter().filter(|r| r.facts.collisions > 0).count(),
            optimal_rate: rate(runs.iter().filter(|r| r.facts.return_optimal).count()),
            cycles_median: percentile(&cycles, 0.5),
            cycles_p90: percentile(&cycles, 0.9),
            cycles_max: cycles.last().copied(),
            pose_error_max: runs
                .iter()
                .filter_map(|r| r.facts.pose_error_max)
                .max_by(f64::total_cmp),
            ratio_median: percentile(&ratios, 0.5),
            ratio_max: ratios.last().copied(),
            cells_moved_median: percentile(&counts(runs, "cells_moved"), 0.5),
            cells_to_token_median: percentile(&counts(runs, "cells_to_token"), 0.5),
            distinct_cells_to_token_median: percentile(
                &counts(runs, "distinct_cells_to_token"),
                0.5,
            ),
            cycles_per_cell_median: percentile(&per_cell, 0.5),
            limit_cycles_per_cell_median: per_cell_of("limit_cycles"),
            arc_cycles_per_cell_median: per_cell_of("arc_cycles"),
            quarter_turns_per_cell_median: per_cell_of("quarter_turns"),
            stops_median: percentile(&counts(runs, "stops"), 0.5),
            spin_cycles_median: percentile(&counts(runs, "spin_cycles"), 0.5),
            challenge: ChallengeSummary::of(runs),
        }
    }

    /// The summary as two markdown tables (header, rule, one row each): the mission figures,
    /// then the medians of the efficiency figures.
    pub fn table(&self) -> String {
        let num = |v: Option<u32>| human::maybe(v);
        let fixed =
            |v: Option<f64>, digits: usize| v.map_or(ABSENT.into(), |v| format!("{v:.digits$}"));
        if let Some(c) = &self.challenge {
            let score = |v: Option<f64>| v.map_or(ABSENT.into(), |v| format!("{v}"));
            return format!(
                "| challenge | runs | success | runs with collisions | cycles median / p90 / max | lap points median / min | map score median / min | perfect maps | path score median / min | perfect paths |\n\
                 |---|---|---|---|---|---|---|---|---|---|\n\
                 | {} | {} | {} | {} | {} / {} / {} | {} / {} | {} / {} | {} | {} / {} | {} |\n",
                c.challenge.to_uppercase(),
                self.runs,
                pct(self.success_rate),
                self.collision_runs,
                num(self.cycles_median),
                num(self.cycles_p90),
                num(self.cycles_max),
                human::maybe(c.lap_points_median),
                human::maybe(c.lap_points_min),
                score(c.map_score_median),
                score(c.map_score_min),
                c.perfect_maps,
                score(c.path_score_median),
                score(c.path_score_min),
                c.perfect_paths,
            );
        }
        format!(
            "| runs | success | runs with collisions | optimal return | cycles median / p90 / max | cycles ÷ bound median / max | pose error max |\n\
             |---|---|---|---|---|---|---|\n\
             | {} | {} | {} | {} | {} / {} / {} | {} / {} | {} |\n",
            self.runs,
            pct(self.success_rate),
            self.collision_runs,
            pct(self.optimal_rate),
            num(self.cycles_median),
            num(self.cycles_p90),
            num(self.cycles_max),
            fixed(self.ratio_median, 2),
            fixed(self.ratio_max, 2),
            fixed(self.pose_error_max, 3),
        ) + &format!(
            "\n| cells moved median | cells to token median | distinct cells to token median | cycles per cell median | the same at the wheel limit | the route on arcs | quarter turns per cell median | stops median | cycles turning in place median |\n\
             |---|---|---|---|---|---|---|---|---|\n\
             | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            num(self.cells_moved_median),
            num(self.cells_to_token_median),
            num(self.distinct_cells_to_token_median),
            fixed(self.cycles_per_cell_median, 1),
            fixed(self.limit_cycles_per_cell_median, 1),
            fixed(self.arc_cycles_per_cell_median, 1),
            fixed(self.quarter_turns_per_cell_median, 2),
            num(self.stops_median),
            num(self.spin_cycles_median),
        )
    }
}

/// A share of all runs: `100 %`, `66.7 %`.
fn pct(r: Option<f64>) -> String {
    match r {
        Some(r) if (r * 100.0).fract() == 0.0 => format!("{:.0} %", r * 100.0),
        Some(r) => format!("{:.1} %", r * 100.0),
        None => ABSENT.into(),
    }
}

/// The `k` worst runs: failures first, then runs with collisions, then non-optimal returns,
/// then, for challenge runs, the lowest score (C1 lap points; else the map score as a share of its
/// maximum plus the path score) and the most cycles, else the highest
/// `cycles / bound_cycles`; ties in run order.
pub fn worst(runs: &[BenchRun], k: usize) -> Vec<&BenchRun> {
    let mut sorted: Vec<&BenchRun> = runs.iter().collect();
    sorted.sort_by(|a, b| {
        let key = |r: &BenchRun| {
            (
                r.facts.success,
                r.facts.collisions == 0,
                r.facts.return_optimal,
            )
        };
        let merit = |r: &BenchRun| challenge_merit(r).unwrap_or(0.0);
        let challenge_cycles =
            |r: &BenchRun| r.report.contains_key("challenge").then_some(r.facts.cycles);
        key(a)
            .cmp(&key(b))
            .then(merit(a).total_cmp(&merit(b)))
            .then(challenge_cycles(b).cmp(&challenge_cycles(a)))
            .then(
                b.ratio
                    .unwrap_or(f64::INFINITY)
                    .total_cmp(&a.ratio.unwrap_or(f64::INFINITY)),
            )
            .then(a.order_key().cmp(&b.order_key()))
    });
    sorted.truncate(k);
    sorted
}

/// How well a challenge run scored, higher is better: C1's lap points; else the map score as a
/// share of its maximum plus the path score, each where the challenge scores it (a missing
/// score counts 0). `None` for a Pathfinder run.
fn challenge_merit(r: &BenchRun) -> Option<f64> {
    let challenge = r.report.get("challenge")?.as_str()?;
    let number = |name: &str| r.report.get(name).and_then(|v| v.as_f64());
    if challenge == "c1" {
        return Some(number("lap_points").unwrap_or(0.0));
    }
    let mut merit = 0.0;
    if let Some(max) = number("map_score_max").filter(|max| *max > 0.0) {
        merit += number("map_score").unwrap_or(0.0) / max;
    }
    if challenge != "c2" {
        merit += number("path_score").unwrap_or(0.0);
    }
    Some(merit)
}

/// One line naming the worst runs and why.
pub fn worst_line(runs: &[BenchRun], k: usize) -> String {
    let items: Vec<String> = worst(runs, k)
        .into_iter()
        .map(|r| {
            let why = if r.report.contains_key("challenge") {
                challenge_why(r)
            } else if !r.facts.success {
                failure(r)
            } else if r.facts.collisions > 0 {
                format!("{} collisions", r.facts.collisions)
            } else if !r.facts.return_optimal {
                "return not shortest".to_string()
            } else {
                match r.ratio {
                    Some(ratio) => format!("{} cycles, {ratio:.2} × bound", r.facts.cycles),
                    None => format!("{} cycles, no bound", r.facts.cycles),
                }
            };
            format!("{} seed {} ({why})", r.case, r.noise_seed)
        })
        .collect();
    format!("worst: {}", items.join("; "))
}

/// Why a run failed, from its report: `failed: token never found, 5000 cycles`.
fn failure(r: &BenchRun) -> String {
    let has = |field: &str| r.report.get(field).is_some_and(|v| !v.is_null());
    let what = if !has("token_found_cycle") {
        "token never found"
    } else if !has("returning_cycle") {
        "token found, never turned home from it"
    } else {
        "not back in the start cell with EndLed"
    };
    format!("failed: {what}, {} cycles", r.facts.cycles)
}

/// How a challenge run went, in words: `failed: EndLed lit, the lap points lost, 812 cycles`,
/// `1250 lap points`, `map 3110 of 3110, path 1, 2400 cycles`.
fn challenge_why(r: &BenchRun) -> String {
    let field = |name: &str| r.report.get(name).filter(|v| !v.is_null());
    let number = |name: &str| match field(name) {
        Some(v) if v.is_i64() || v.is_u64() => v.to_string(),
        Some(v) => v.as_f64().map_or(v.to_string(), |x| x.to_string()),
        None => ABSENT.to_string(),
    };
    let cycles = r.facts.cycles;
    if r.report.get("challenge").and_then(|c| c.as_str()) == Some("c1") {
        let laps = number("lap_points");
        return match (r.facts.success, field("end_led_cycle").is_some()) {
            (true, _) => format!("{laps} lap points"),
            (false, true) => format!("failed: EndLed lit, the lap points lost, {cycles} cycles"),
            (false, false) => format!("failed: {laps} lap points, ended at cycle {cycles}"),
        };
    }
    let mut parts = Vec::new();
    if field("map_score_max").is_some() {
        parts.push(format!(
            "map {} of {}",
            number("map_score"),
            number("map_score_max")
        ));
    }
    if r.report.get("challenge").and_then(|c| c.as_str()) != Some("c2") {
        parts.push(format!("path {}", number("path_score")));
        parts.push(format!(
            "{} of {} targets",
            number("targets_visited"),
            number("targets")
        ));
    }
    if field("end_led_cycle").is_none() {
        parts.push("no EndLed".into());
    }
    parts.push(format!("{cycles} cycles"));
    let what = parts.join(", ");
    if r.facts.success {
        what
    } else {
        format!("failed: {what}")
    }
}

/// The runs as CSV: one header line, one line per run; a challenge bench's runs have the
/// challenge's columns at the end (module documentation).
pub fn csv(runs: &[BenchRun]) -> String {
    let challenge = runs.iter().any(|r| r.report.contains_key("challenge"));
    let mut out = String::from(
        "case,case_index,noise_seed,success,cycles,bound_cycles,ratio,collisions,return_optimal,shortest_cells,pose_error_max,token_found_cycle,proven_cycle,returning_cycle,score,final_state,cells_moved,cells_to_token,distinct_cells_to_token,cycles_per_cell,quarter_turns,limit_cycles,arc_cycles,stops,spin_cycles,distance,end_reason,agent_exit,wall_s,map_score,path_score",
    );
    if challenge {
        out.push(',');
        out.push_str(&CHALLENGE_COLUMNS.join(","));
    }
    out.push('\n');
    let opt = |v: Option<&serde_json::Value>| match v {
        None | Some(serde_json::Value::Null) => String::new(),
        Some(serde_json::Value::String(s)) => csv_field(s),
        Some(other) => other.to_string(),
    };
    for r in runs {
        let field = |name: &str| opt(r.report.get(name));
        // Writing to a String cannot fail.
        let _ = write!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            csv_field(&r.case),
            r.case_index,
            r.noise_seed,
            r.facts.success,
            r.facts.cycles,
            r.bound_cycles.map_or(String::new(), |b| b.to_string()),
            r.ratio.map_or(String::new(), |x| x.to_string()),
            r.facts.collisions,
            r.facts.return_optimal,
            field("shortest_cells"),
            r.facts
                .pose_error_max
                .map_or(String::new(), |v| v.to_string()),
            field("token_found_cycle"),
            field("proven_cycle"),
            field("returning_cycle"),
            field("score"),
            field("final_state"),
            field("cells_moved"),
            field("cells_to_token"),
            field("distinct_cells_to_token"),
            field("cycles_per_cell"),
            field("quarter_turns"),
            field("limit_cycles"),
            field("arc_cycles"),
            field("stops"),
            field("spin_cycles"),
            field("distance"),
            field("end_reason"),
            field("agent_exit"),
            field("wall_s"),
            field("map_score"),
            field("path_score"),
        );
        if challenge {
            for column in CHALLENGE_COLUMNS {
                out.push(',');
                out.push_str(&field(column));
            }
        }
        out.push('\n');
    }
    out
}

/// The CSV columns of a challenge bench's runs, after the Pathfinder's.
const CHALLENGE_COLUMNS: [&str; 6] = [
    "challenge",
    "lap_points",
    "map_score_max",
    "targets",
    "targets_visited",
    "all_targets_cycle",
];

/// A CSV field, quoted when it holds a comma, a quote or a line break.
fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_rank_percentiles() {
        let v = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10];
        assert_eq!(percentile(&v, 0.5), Some(5));
        assert_eq!(percentile(&v, 0.9), Some(9));
        assert_eq!(percentile(&v[..1], 0.9), Some(1));
        assert_eq!(percentile(&[1, 2, 3], 0.5), Some(2));
        assert_eq!(percentile::<u32>(&[], 0.5), None);
    }

    fn run(case: &str, report: serde_json::Value, ratio: Option<f64>) -> BenchRun {
        let serde_json::Value::Object(report) = report else {
            panic!("an object")
        };
        let facts = super::super::RunFacts::of(&report).expect("facts");
        BenchRun {
            report,
            case: case.into(),
            case_index: 0,
            noise_seed: 1,
            bound_cycles: ratio.map(|_| 100),
            ratio,
            facts,
        }
    }

    #[test]
    fn the_worst_runs_say_why_in_words() {
        let facts = |success: bool, cycles: u32, collisions: i64| {
            serde_json::json!({"success": success, "cycles": cycles, "collisions": collisions,
                "return_optimal": success, "pose_error_max": 0.1,
                "token_found_cycle": null, "returning_cycle": null})
        };
        let mut found = facts(false, 5000, 0);
        found["token_found_cycle"] = 900.into();
        let runs = [
            run("good", facts(true, 800, 0), Some(8.0)),
            run("lost", facts(false, 5000, 0), None),
            run("stuck", found, None),
            run("bumpy", facts(true, 900, 2), Some(9.0)),
            run("open", facts(true, 700, 0), None),
        ];
        assert_eq!(
            worst_line(&runs, 5),
            "worst: lost seed 1 (failed: token never found, 5000 cycles); \
             stuck seed 1 (failed: token found, never turned home from it, 5000 cycles); \
             bumpy seed 1 (2 collisions); open seed 1 (700 cycles, no bound); \
             good seed 1 (800 cycles, 8.00 × bound)"
        );
        let summary = Summary::of(&runs[..1]);
        assert!(summary
            .table()
            .contains("| 1 | 100 % | 0 | 100 % | 800 / 800 / 800 | 8.00 / 8.00 | 0.100 |\n"));
        let empty = Summary::of(&[]).table();
        assert!(
            empty.contains("| 0 | – | 0 | – | – / – / – | – / – | – |\n"),
            "{empty}"
        );
        assert!(empty.ends_with("| – | – | – | – |\n"), "{empty}");
    }

    #[test]
    fn the_worst_successful_challenge_runs_are_the_lowest_scores_then_the_longest() {
        let lap = |case: &str, points: i64| {
            let report = serde_json::json!({"success": true, "cycles": 5000, "collisions": 0,
                "return_optimal": false, "pose_error_max": null, "challenge": "c1",
                "lap_points": points});
            run(case, report, None)
        };
        let runs = [lap("a", 3220), lap("b", 3050), lap("c", 3140)];
        let names = |runs: &[BenchRun]| -> Vec<String> {
            worst(runs, 3).iter().map(|r| r.case.clone()).collect()
        };
        assert_eq!(names(&runs), ["b", "c", "a"]);
        let map = |case: &str, score: f64, cycles: u32| {
            let report = serde_json::json!({"success": score == 3110.0, "cycles": cycles,
                "collisions": 0, "return_optimal": false, "pose_error_max": null, "challenge": "c2",
                "map_score": score, "map_score_max": 3110.0});
            run(case, report, None)
        };
        let runs = [
            map("quick", 3110.0, 1500),
            map("slow", 3110.0, 2500),
            map("middle", 3110.0, 2000),
        ];
        assert_eq!(names(&runs), ["slow", "middle", "quick"]);
        // A lower score among failures comes first too.
        let runs = [map("near", 3100.0, 1500), map("far", 2000.0, 1500)];
        assert_eq!(names(&runs), ["far", "near"]);
    }

    #[test]
    fn a_challenge_bench_summarises_its_scores_and_says_why_in_words() {
        let challenge_run = |case: &str, extra: serde_json::Value| {
            let mut report = serde_json::json!({"success": false, "cycles": 2400, "collisions": 0,
                "return_optimal": false, "pose_error_max": null, "challenge": "c4",
                "end_led_cycle": 2400, "map_score_max": 3130.0, "targets": 4,
                "targets_visited": 4, "lap_points": null});
            for (k, v) in extra.as_object().expect("an object") {
                report[k] = v.clone();
            }
            run(case, report, None)
        };
        let runs = [
            challenge_run(
                "best",
                serde_json::json!({"success": true, "map_score": 3130.0, "path_score": 1.0}),
            ),
            challenge_run(
                "wrong",
                serde_json::json!({"map_score": 3115.0, "path_score": 0.5, "targets_visited": 3,
                    "end_led_cycle": null}),
            ),
        ];
        let summary = Summary::of(&runs);
        let c = summary.challenge.as_ref().expect("a challenge bench");
        assert_eq!(
            (c.map_score_median, c.map_score_min),
            (Some(3115.0), Some(3115.0))
        );
        assert_eq!((c.perfect_maps, c.perfect_paths), (1, 1));
        assert_eq!(
            (c.path_score_median, c.lap_points_median),
            (Some(0.5), None)
        );
        assert!(summary.table().contains(
            "| C4 | 2 | 50 % | 0 | 2400 / 2400 / 2400 | – / – | 3115 / 3115 | 1 | 0.5 / 0.5 | 1 |"
        ));
        assert_eq!(
            worst_line(&runs, 2),
            "worst: wrong seed 1 (failed: map 3115 of 3130, path 0.5, 3 of 4 targets, no EndLed, \
             2400 cycles); best seed 1 (map 3130 of 3130, path 1, 4 of 4 targets, 2400 cycles)"
        );
        let csv = csv(&runs);
        let header = csv.lines().next().expect("a header");
        assert!(header.ends_with(",path_score,challenge,lap_points,map_score_max,targets,targets_visited,all_targets_cycle"));
        assert!(
            csv.lines()
                .nth(1)
                .expect("a run")
                .ends_with(",3130.0,1.0,c4,,3130.0,4,4,"),
            "{csv}"
        );
        // A Pathfinder bench has neither the figures nor the columns.
        let plain = [run(
            "good",
            serde_json::json!({"success": true, "cycles": 800,
            "collisions": 0, "return_optimal": true, "pose_error_max": 0.1}),
            None,
        )];
        assert_eq!(Summary::of(&plain).challenge, None);
        let json = serde_json::to_string(&Summary::of(&plain)).expect("JSON");
        assert!(
            json.ends_with(
                "\"cycles_per_cell_median\":null,\"limit_cycles_per_cell_median\":null,\
                 \"arc_cycles_per_cell_median\":null,\"quarter_turns_per_cell_median\":null,\"stops_median\":null,\
                 \"spin_cycles_median\":null}"
            ),
            "{json}"
        );
        assert!(super::csv(&plain)
            .lines()
            .next()
            .expect("header")
            .ends_with(",path_score"));
    }

    #[test]
    fn csv_fields_are_quoted_when_needed() {
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("say \"x\""), "\"say \"\"x\"\"\"");
        assert_eq!(csv_field("plain"), "plain");
    }
}
