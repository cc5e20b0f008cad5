//! `ciberpath bench compare A.json B.json`: two bench results, run by run. This is how a change
//! to an agent is shown to be better: the same cases and noise seeds, before (A) and after (B).
//!
//! * **Pairing.** A run is named by its case and noise seed (`case`, `noise_seed` of the bench
//!   JSON); the runs of A and B with the same name are a pair. Runs only one file has are
//!   counted and listed, never compared. A file that names one run twice is refused.
//! * **Side by side**: successes, runs with collisions and collisions in all, over the pairs.
//! * **Per metric** (cycles, cycles ÷ bound, and the challenges' `lap_points` / `map_score` /
//!   `path_score` and `wall_s` when both files have them), over the pairs where both runs succeeded and both
//!   values are there: the median of B/A (the lower middle value of an even count, as the bench
//!   summary's medians; pairs with A = 0 left out of the ratio), and how many pairs each file
//!   wins (lower is better, except the scores) and how many are equal.
//! * **The runs where only one succeeded**, by name.
//! * `--plot FILE` (.png or .svg, [`plot`]): the cycles of A against those of B, one point per
//!   pair, the diagonal drawn, failures marked.
//!
//! The files are read as JSON values, so bench files of any agent (with or without the fields
//! our own agent adds) compare; only `case`, `noise_seed`, `success`, `cycles` and
//! `collisions` are required of each run.
pub mod plot;

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::Serialize;
use serde_json::Value;

use crate::error::{read_file, CliError};

/// `ciberpath bench compare`.
#[derive(Debug, clap::Args)]
pub struct CompareArgs {
    /// The reference bench JSON (before).
    #[arg(value_name = "A.json")]
    pub a: PathBuf,
    /// The bench JSON compared with it (after).
    #[arg(value_name = "B.json")]
    pub b: PathBuf,
    /// Draw the cycles of A against B, one point per paired run: .png or .svg.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// Print the comparison as one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// One run of a bench file, as far as the comparison reads it.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// Whether the mission succeeded.
    pub success: bool,
    /// The run's cycles.
    pub cycles: f64,
    /// Collisions counted by the simulator.
    pub collisions: f64,
    /// The other numeric fields the metrics read, when present (`ratio`, `map_score`, …).
    pub values: BTreeMap<&'static str, f64>,
}

/// A run's name: its case and noise seed.
pub type RunKey = (String, u64);

/// A metric: its field, its name in the table, and whether higher is better.
const METRICS: [(&str, &str, bool); 6] = [
    ("cycles", "cycles", false),
    ("ratio", "cycles ÷ bound", false),
    ("lap_points", "lap points", true),
    ("map_score", "map score", true),
    ("path_score", "path score", true),
    ("wall_s", "wall seconds", false),
];

/// One metric compared over the pairs where both succeeded.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MetricComparison {
    /// The field of the bench JSON.
    pub metric: String,
    /// Pairs compared (both succeeded, both have the value).
    pub pairs: usize,
    /// Median of B/A over those pairs with A ≠ 0.
    pub median_ratio: Option<f64>,
    /// Pairs where B is better.
    pub b_wins: usize,
    /// Pairs where A is better.
    pub a_wins: usize,
    /// Pairs where they are equal.
    pub ties: usize,
}

/// Counts over one file's paired runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
pub struct Counts {
    /// Runs that succeeded.
    pub successes: usize,
    /// Runs with at least one collision.
    pub collision_runs: usize,
    /// Collisions in all.
    pub collisions: u64,
}

/// The whole comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// Pairs.
    pub pairs: usize,
    /// Names of the runs only A has.
    pub only_in_a: Vec<RunKey>,
    /// Names of the runs only B has.
    pub only_in_b: Vec<RunKey>,
    /// A's counts over the pairs.
    pub a: Counts,
    /// B's counts over the pairs.
    pub b: Counts,
    /// Per metric.
    pub metrics: Vec<MetricComparison>,
    /// Pairs where only A succeeded.
    pub only_a_succeeded: Vec<RunKey>,
    /// Pairs where only B succeeded.
    pub only_b_succeeded: Vec<RunKey>,
}

/// The runs of a bench JSON text by name (`name` for messages).
pub fn runs_of(text: &str, name: &str) -> Result<BTreeMap<RunKey, Run>, CliError> {
    let bad = |why: String| CliError::Usage(format!("{name}: {why}"));
    let value: Value = serde_json::from_str(text).map_err(|e| bad(format!("not JSON: {e}")))?;
    let runs = value
        .get("runs")
        .and_then(Value::as_array)
        .ok_or_else(|| bad("not a bench JSON file: no `runs` array".into()))?;
    let mut out = BTreeMap::new();
    for (i, run) in runs.iter().enumerate() {
        let field = |key: &str| {
            run.get(key)
                .ok_or_else(|| bad(format!("run {i}: no `{key}`")))
        };
        let number = |key: &str| {
            field(key)?
                .as_f64()
                .ok_or_else(|| bad(format!("run {i}: `{key}` is not a number")))
        };
        let case = field("case")?
            .as_str()
            .ok_or_else(|| bad(format!("run {i}: `case` is not a string")))?
            .to_string();
        let seed = field("noise_seed")?
            .as_u64()
            .ok_or_else(|| bad(format!("run {i}: `noise_seed` is not a whole number")))?;
        let success = field("success")?
            .as_bool()
            .ok_or_else(|| bad(format!("run {i}: `success` is not true or false")))?;
        let values = METRICS
            .iter()
            .filter_map(|(key, _, _)| run.get(*key).and_then(Value::as_f64).map(|v| (*key, v)))
            .collect();
        let parsed = Run {
            success,
            cycles: number("cycles")?,
            collisions: number("collisions")?,
            values,
        };
        if out.insert((case.clone(), seed), parsed).is_some() {
            return Err(bad(format!(
                "run {i}: case {case} with noise seed {seed} appears twice"
            )));
        }
    }
    Ok(out)
}

/// The lower middle value of `values` (sorted here), `None` when empty.
fn median(mut values: Vec<f64>) -> Option<f64> {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    (n > 0).then(|| values[n.div_ceil(2) - 1])
}

/// Compares B with A. See the module documentation.
pub fn compare(a: &BTreeMap<RunKey, Run>, b: &BTreeMap<RunKey, Run>) -> Comparison {
    let pairs: Vec<(&RunKey, &Run, &Run)> = a
        .iter()
        .filter_map(|(key, ra)| b.get(key).map(|rb| (key, ra, rb)))
        .collect();
    let counts = |runs: Vec<&Run>| {
        let mut c = Counts::default();
        for run in runs {
            c.successes += usize::from(run.success);
            c.collision_runs += usize::from(run.collisions > 0.0);
            c.collisions += run.collisions.max(0.0) as u64;
        }
        c
    };
    let mut metrics = Vec::new();
    for (key, _, higher_better) in METRICS {
        let values: Vec<(f64, f64)> = pairs
            .iter()
            .filter(|(_, ra, rb)| ra.success && rb.success)
            .filter_map(|(_, ra, rb)| Some((metric(ra, key)?, metric(rb, key)?)))
            .collect();
        if values.is_empty() && key != "cycles" {
            continue;
        }
        let (mut b_wins, mut a_wins, mut ties) = (0, 0, 0);
        for &(va, vb) in &values {
            let b_better = if higher_better { vb > va } else { vb < va };
            let a_better = if higher_better { va > vb } else { va < vb };
            match (b_better, a_better) {
                (true, _) => b_wins += 1,
                (_, true) => a_wins += 1,
                _ => ties += 1,
            }
        }
        let ratios = values
            .iter()
            .filter(|(va, _)| *va != 0.0)
            .map(|(va, vb)| vb / va)
            .collect();
        metrics.push(MetricComparison {
            metric: key.to_string(),
            pairs: values.len(),
            median_ratio: median(ratios),
            b_wins,
            a_wins,
            ties,
        });
    }
    let only = |x: &BTreeMap<RunKey, Run>, y: &BTreeMap<RunKey, Run>| {
        x.keys().filter(|k| !y.contains_key(*k)).cloned().collect()
    };
    let one_succeeded = |want_a: bool| {
        pairs
            .iter()
            .filter(|(_, ra, rb)| ra.success != rb.success && ra.success == want_a)
            .map(|(k, _, _)| (*k).clone())
            .collect()
    };
    Comparison {
        pairs: pairs.len(),
        only_in_a: only(a, b),
        only_in_b: only(b, a),
        a: counts(pairs.iter().map(|p| p.1).collect()),
        b: counts(pairs.iter().map(|p| p.2).collect()),
        metrics,
        only_a_succeeded: one_succeeded(true),
        only_b_succeeded: one_succeeded(false),
    }
}

/// A run's value of a metric.
fn metric(run: &Run, key: &str) -> Option<f64> {
    if key == "cycles" {
        Some(run.cycles)
    } else {
        run.values.get(key).copied()
    }
}

/// The name of a run for people: `gen-s1-004 seed 2`.
fn run_name(key: &RunKey) -> String {
    format!("{} seed {}", key.0, key.1)
}

/// Names of runs, at most `limit` of them, then how many more.
fn names(keys: &[RunKey], limit: usize) -> String {
    if keys.is_empty() {
        return "none".into();
    }
    let mut text: Vec<String> = keys.iter().take(limit).map(run_name).collect();
    if keys.len() > limit {
        text.push(format!("and {} more", keys.len() - limit));
    }
    text.join(", ")
}

/// The comparison as people read it (`a` and `b` name the files).
pub fn table(c: &Comparison, a: &str, b: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "A = {a}\nB = {b}");
    let _ = writeln!(
        s,
        "{} paired by case and noise seed; only in A: {}; only in B: {}",
        c.pairs,
        c.only_in_a.len(),
        c.only_in_b.len()
    );
    let _ = writeln!(s, "\n| | A | B |\n|---|---:|---:|");
    for (label, va, vb) in [
        ("successes", c.a.successes as u64, c.b.successes as u64),
        (
            "runs with collisions",
            c.a.collision_runs as u64,
            c.b.collision_runs as u64,
        ),
        ("collisions", c.a.collisions, c.b.collisions),
    ] {
        let _ = writeln!(s, "| {label} | {va} | {vb} |");
    }
    let _ = writeln!(
        s,
        "\n| metric (both succeeded) | pairs | median B/A | B better | A better | equal |\n|---|---:|---:|---:|---:|---:|"
    );
    for m in &c.metrics {
        let label = METRICS
            .iter()
            .find(|(key, _, _)| *key == m.metric)
            .map_or(m.metric.as_str(), |(_, label, _)| label);
        let ratio = m
            .median_ratio
            .map_or("—".to_string(), |r| format!("{r:.3}"));
        let _ = writeln!(
            s,
            "| {label} | {} | {ratio} | {} | {} | {} |",
            m.pairs, m.b_wins, m.a_wins, m.ties
        );
    }
    let _ = writeln!(s, "\nonly A succeeded: {}", names(&c.only_a_succeeded, 20));
    let _ = writeln!(s, "only B succeeded: {}", names(&c.only_b_succeeded, 20));
    s
}

/// Reads a bench file's runs.
fn load(path: &Path) -> Result<BTreeMap<RunKey, Run>, CliError> {
    let text = String::from_utf8_lossy(&read_file(path)?).into_owned();
    runs_of(&text, &path.display().to_string())
}

/// Runs `ciberpath bench compare`.
pub fn main(args: CompareArgs) -> Result<(), CliError> {
    if let Some(path) = &args.plot {
        crate::output::check(
            &[crate::output::Requested {
                flag: "--plot",
                path,
                extensions: plot::EXTENSIONS,
            }],
            &[args.a.as_path(), args.b.as_path()],
        )?;
    }
    let (a, b) = (load(&args.a)?, load(&args.b)?);
    let comparison = compare(&a, &b);
    if comparison.pairs == 0 {
        return Err(CliError::Usage(format!(
            "{} and {} have no run in common (same case and noise seed): nothing to compare",
            args.a.display(),
            args.b.display()
        )));
    }
    if args.json {
        let text = serde_json::to_string_pretty(&comparison)
            .map_err(|e| CliError::Usage(format!("cannot encode the comparison: {e}")))?;
        crate::out::line(&text)?;
    } else {
        crate::out::text(&table(
            &comparison,
            &args.a.display().to_string(),
            &args.b.display().to_string(),
        ))?;
    }
    if let Some(path) = &args.plot {
        let svg = plot::svg(&a, &b);
        let bytes = if path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("svg"))
        {
            svg.into_bytes()
        } else {
            crate::render::plot::rasterize(&svg)?
        };
        crate::error::write_output(path, &bytes)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A bench JSON of C1 runs: (case, seed, lap points).
    fn c1_bench(runs: &[(&str, u64, i64)]) -> String {
        let runs: Vec<Value> = runs
            .iter()
            .map(|(case, seed, points)| {
                serde_json::json!({"case": case, "noise_seed": seed, "success": true,
                    "cycles": 5000, "collisions": 0, "challenge": "c1", "lap_points": points})
            })
            .collect();
        serde_json::json!({ "runs": runs }).to_string()
    }

    #[test]
    fn lap_points_compare_higher_is_better() {
        let a = runs_of(
            &c1_bench(&[("C1", 1, 3150), ("C1", 2, 3180), ("C1", 3, 3200)]),
            "a",
        )
        .expect("a");
        let b = runs_of(
            &c1_bench(&[("C1", 1, 3180), ("C1", 2, 3180), ("C1", 3, 3100)]),
            "b",
        )
        .expect("b");
        let c = compare(&a, &b);
        let laps = c
            .metrics
            .iter()
            .find(|m| m.metric == "lap_points")
            .expect("a lap points metric");
        assert_eq!(
            (laps.pairs, laps.b_wins, laps.a_wins, laps.ties),
            (3, 1, 1, 1)
        );
        // B/A: 3100/3200, 1, 3180/3150; the middle one is 1.
        assert_eq!(laps.median_ratio, Some(1.0));
        assert!(table(&c, "a", "b").contains("| lap points |"));
    }
}
