//! Developer tool: run the agent on generated mazes and the official PathFinder labs and print
//! one line per run plus a summary. `cargo run --release -p ciberpath --example eval -- N SEEDS`.
use ciberpath::run::{run, RunReport};
use ciberpath::scenario::{Scenario, ScenarioFiles};
use ciberpath_agent::testmaze::TestMaze;
use ciberpath_proto::{Grid, Lab, Params};

fn shared(p: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared")
        .join(p)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(10);
    let seeds: u32 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    let params_text =
        std::fs::read_to_string(shared("labs/pathfinder/PathFinderDefaultConfig.xml"))
            .expect("params");
    let params = Params::default()
        .parse_over(&params_text, "PathFinderDefaultConfig.xml")
        .expect("params");
    let mut cases: Vec<(String, Scenario)> = Vec::new();
    for (lab, grid) in [
        ("pathFinderDefault_lab.xml", "pathGrid0.xml"),
        ("pathFinderEval1.xml", "pathGridEval1.xml"),
        ("pathFinderEval2.xml", "pathGridEval1.xml"),
        ("pathFinderEval3.xml", "pathGridEval3.xml"),
        (
            "pathFinder_PC_Scenario1_lab.xml",
            "pathGridPC_Scenario1.xml",
        ),
        ("pathFinderCorridor.xml", "pathGrid0.xml"),
        ("pathFinderCorridor1.xml", "pathGrid0.xml"),
    ] {
        let files = ScenarioFiles {
            lab: Some(shared(&format!("labs/pathfinder/{lab}"))),
            grid: Some(shared(&format!("labs/pathfinder/{grid}"))),
            param: Some(shared("labs/pathfinder/PathFinderDefaultConfig.xml")),
        };
        cases.push((lab.to_string(), files.load().expect("official")));
    }
    for i in 0..n {
        let loops = if i % 2 == 0 { 0.0 } else { 0.15 };
        let maze = TestMaze::generate(1000 + i, loops);
        let heading = [0.0, 90.0, 180.0, -90.0][(i % 4) as usize];
        if let Ok(dir) = std::env::var("DUMP") {
            let _ = std::fs::write(
                format!("{dir}/gen{i}-lab.xml"),
                maze.to_lab_xml(&format!("gen{i}")),
            );
            let _ = std::fs::write(format!("{dir}/gen{i}-grid.xml"), maze.to_grid_xml(heading));
        }
        let lab = Lab::parse(&maze.to_lab_xml(&format!("gen{i}")), "gen").expect("lab");
        let grid = Grid::parse(&maze.to_grid_xml(heading), "gen").expect("grid");
        cases.push((
            format!("gen{i}"),
            Scenario {
                lab,
                grid,
                params: params.clone(),
                lab_source: format!("gen{i}"),
            },
        ));
    }
    let mut reports: Vec<(String, u32, RunReport)> = Vec::new();
    for (name, scenario) in &cases {
        for seed in 1..=seeds {
            let mut config = ciberpath_agent::AgentConfig::default();
            if std::env::var("EXPLORE").as_deref() == Ok("straight") {
                config.mission.explore_order =
                    ciberpath_agent::mission::ExploreOrder::StraightFirst;
            }
            if std::env::var("TARGET").as_deref() == Ok("lowh") {
                config.mission.target_order = ciberpath_agent::plan::TargetOrder::LowestH;
            }
            if let Some(v) = std::env::var("DOUBT").ok().and_then(|v| v.parse().ok()) {
                config.filter.command_doubt = v;
            }
            if let Some(v) = std::env::var("IRDIST").ok().and_then(|v| v.parse().ok()) {
                config.filter.ir_model_sigma = v;
            }
            let r = run(scenario, seed, 1, config).expect("run");
            if std::env::var("QUIET").is_err() {
                println!(
                "{name:>34} seed {seed}: {} cycles {:>5} token {:?}@{:?} proven {:?} ret {:?} return {}/{:?} opt {} coll {} err {:.3}/{:.3} hd {:.1} {}",
                if r.success { "ok  " } else { "FAIL" },
                r.cycles, r.token_cell, r.token_found_cycle, r.proven_cycle, r.returning_cycle,
                r.return_path_cells.len().saturating_sub(1), r.shortest_cells, r.return_optimal,
                r.collisions, r.pose_error_max, r.pose_error_rms, r.heading_error_max_deg, r.final_state
            );
            }
            if std::env::var("LOOKS").is_ok() {
                println!(
                    "{name} looks {} decisions {} cycles {}",
                    r.looks, r.decisions, r.cycles
                );
            }
            reports.push((name.clone(), seed, r));
        }
    }
    let ok = reports.iter().filter(|r| r.2.success).count();
    let opt = reports.iter().filter(|r| r.2.return_optimal).count();
    let coll = reports.iter().filter(|r| r.2.collisions > 0).count();
    let mut cycles: Vec<u32> = reports
        .iter()
        .filter(|r| r.2.success)
        .map(|r| r.2.cycles)
        .collect();
    cycles.sort_unstable();
    let median = cycles.get(cycles.len() / 2).copied().unwrap_or(0);
    let emax = reports
        .iter()
        .map(|r| r.2.pose_error_max)
        .fold(0.0, f64::max);
    let worst = reports
        .iter()
        .max_by(|a, b| a.2.pose_error_max.total_cmp(&b.2.pose_error_max))
        .map(|r| format!("{} seed {}", r.0, r.1));
    println!("worst pose error: {worst:?}");
    println!("runs {} success {ok} optimal {opt} collision-runs {coll} median cycles {median} max pose err {emax:.3}", reports.len());
}
