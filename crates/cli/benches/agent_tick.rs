//! `Agent::tick`: one cycle of the agent (estimate, map, mission, plan, control), on the Measures
//! of a whole recorded mission on the built-in default maze with the official noise.
//!
//! Reports criterion's per-tick time, then the worst single tick over the whole run (printed).
#![allow(missing_docs)] // criterion_group! generates undocumented functions
use std::time::{Duration, Instant};

use ciberpath::run::run_observed;
use ciberpath::scenario::{pathfinder_params, ScenarioFiles};
use ciberpath_agent::{Agent, AgentConfig};
use ciberpath_proto::Measures;
use criterion::{criterion_group, criterion_main, Criterion};

fn recording() -> Vec<Measures> {
    let mut scenario = ScenarioFiles::default().load().expect("default maze");
    scenario.params = pathfinder_params(scenario.params);
    let mut measures = Vec::new();
    let report = run_observed(&scenario, 1, 1, AgentConfig::default(), |o| {
        measures.push(o.measures.clone())
    })
    .expect("runs");
    assert!(report.success, "the recorded mission succeeds");
    measures
}

fn tick(c: &mut Criterion) {
    let measures = recording();
    // The worst cycle over whole runs (a few repetitions to steady the machine).
    let mut ticks = Vec::new();
    for _ in 0..5 {
        let mut agent = Agent::new(AgentConfig::default());
        for m in &measures {
            let t = Instant::now();
            std::hint::black_box(agent.tick(m));
            ticks.push(t.elapsed());
        }
    }
    ticks.sort_unstable();
    let micros = |d: Duration| d.as_secs_f64() * 1e6;
    println!(
        "agent_tick: {} ticks of a {}-cycle mission (5 runs): median {:.1} µs, worst {:.1} µs",
        ticks.len(),
        measures.len(),
        micros(ticks[ticks.len() / 2]),
        micros(ticks[ticks.len() - 1])
    );
    c.bench_function("agent_tick", |b| {
        b.iter_custom(|iters| {
            let mut agent = Agent::new(AgentConfig::default());
            let mut i = 0;
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                if i == measures.len() {
                    agent = Agent::new(AgentConfig::default());
                    i = 0;
                }
                let t = Instant::now();
                std::hint::black_box(agent.tick(&measures[i]));
                total += t.elapsed();
                i += 1;
            }
            total
        })
    });
}

criterion_group!(benches, tick);
criterion_main!(benches);
