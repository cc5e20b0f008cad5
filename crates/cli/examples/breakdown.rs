//! Scratch: where the cycles go.
use std::collections::BTreeMap;

use ciberpath::gen;
use ciberpath::run::run_observed;
use ciberpath::scenario::pathfinder_params;
use ciberpath_agent::control::Command;
use ciberpath_agent::AgentConfig;
use ciberpath_maze::GenOptions;
use ciberpath_proto::Params;

fn main() {
    let count: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(30);
    let options = GenOptions {
        count,
        ..GenOptions::default()
    };
    let mazes = gen::generate(&options).unwrap();
    let mut totals: BTreeMap<String, u64> = BTreeMap::new();
    let mut all = 0u64;
    for maze in &mazes {
        let scenario = gen::scenario(maze, pathfinder_params(Params::default())).unwrap();
        for seed in 1..=2 {
            let params = scenario.params.clone();
            let mut last: Option<(f64, f64)> = None;
            let mut cells: Vec<((i32, i32), u32)> = Vec::new();
            let mut flags: Vec<(bool, bool)> = Vec::new();
            let report = run_observed(&scenario, seed, 1, AgentConfig::from_params(&params), |o| {
                let Some((x, y, _)) = o.truth else { return };
                let speed = last.map(|(lx, ly)| (x - lx).hypot(y - ly)).unwrap_or(0.0);
                last = Some((x, y));
                let cell = ((x / 2.0).floor() as i32, (y / 2.0).floor() as i32);
                if o.measures.buttons.start || o.measures.time > 0 {
                    if cells.last().map(|c| c.0) != Some(cell) {
                        cells.push((cell, o.measures.time));
                        flags.push((false, false));
                    }
                    if let Some(f) = flags.last_mut() {
                        if matches!(o.agent.command(), Some(Command::Arc { .. })) {
                            f.0 = true;
                        }
                        if speed < 0.01 {
                            f.1 = true;
                        }
                    }
                }
                if !o.measures.buttons.start && o.measures.time == 0 {
                    return;
                }
                let kind = match o.agent.command() {
                    Some(Command::Move {
                        stop_at_target: true,
                        ..
                    }) => "move-stop",
                    Some(Command::Move {
                        stop_at_target: false,
                        ..
                    }) => "move-through",
                    Some(Command::Rotate { .. }) => "rotate",
                    Some(Command::Arc { .. }) => "arc",
                    Some(Command::Stop) => "stop",
                    None => "none",
                };
                let band = if speed > 0.13 {
                    "fast"
                } else if speed > 0.07 {
                    "mid"
                } else if speed > 0.01 {
                    "slow"
                } else {
                    "still"
                };
                *totals.entry(format!("{kind:13} {band}")).or_default() += 1;
                all += 1;
            })
            .unwrap();
            *totals.entry("~looks".into()).or_default() += u64::from(report.looks);
            // Time spent in cell i (entry to exit), by how it was crossed.
            for (i, w) in cells.windows(3).enumerate() {
                let (arc, stopped) = flags[i + 1];
                let (a, b, c) = (w[0].0, w[1].0, w[2].0);
                let d_in = (b.0 - a.0, b.1 - a.1);
                let d_out = (c.0 - b.0, c.1 - b.1);
                let kind0 = if d_in == d_out {
                    "straight"
                } else if d_in.0 == -d_out.0 && d_in.1 == -d_out.1 {
                    "uturn"
                } else {
                    "turn"
                };
                let kind = format!(
                    "{kind0}{}{}",
                    if arc { "+arc" } else { "" },
                    if stopped { "+stop" } else { "" }
                );
                let dt = w[2].1 - w[1].1;
                *totals.entry(format!("~cell {kind} n")).or_default() += 1;
                *totals.entry(format!("~cell {kind} cycles")).or_default() += u64::from(dt);
            }
            let _ = report.cycles;
        }
    }
    for (k, v) in &totals {
        println!("{k:22} {v:8} {:5.1} %", 100.0 * *v as f64 / all as f64);
    }
    println!("cycles {all}");
}
