//! The Pathfinder over a lossy link, in process (`bench --drop-actions 0.05 --late-actions 0.05`,
//! the faults `serve` draws): on fault seeds 1, 2 and 4, every run of 100 generated mazes
//! succeeds.
//!
//! Before 2026-12-24, 7 of the 100 runs of fault seed 1 and 9 of fault seed 4 ended frozen at
//! the token (8 of fault seed 2, 9 of fault seed 3): the one Actions that lit VisitingLed there
//! was lost, so the simulator never marked the token visited, then refused the ReturningLed and
//! finished the robot (`physics.md` §13; competitive score 200, the penalty of an unvisited
//! token). The robot now holds still until the Measures report the LED
//! (`ciberpath_agent::decision`), and the way home is planned again once a wall of the proven
//! path turns Closed (`ciberpath_agent::mission`; two runs of fault seeds 2 and 3 had pushed
//! against such a wall until SimTime): fault seeds 1–4 went from 362 successes of 400 to 395,
//! none frozen (backing away from collisions the estimate cannot explain, `Decider::react`,
//! keeps 395 and takes the collisions from 257 to 105). With one-sided wall readings
//! (`ciberpath_agent::perception`, 2026-12-24) 397 of 400 succeeded, the 3 failing (fault seeds
//! 2 and 3) the estimate's: the pose 0.38 and 0.48 out, or lost, and a wall mapped wrong in each.
//! With the IR fusion's pose test and the collisions while backing seen behind the robot
//! (`ciberpath_agent::estimate`, `ciberpath_agent::perception`, 2026-12-24) 399 of 400 succeed;
//! the one failing (fault seed 2, gen-s1-046) is out of time on the way home, the pose 0.46 out.
//! That run had bumped with the pose out, so the wall mapped Closed by the collision was the
//! wrong one and the map held no way home: the robot stood still until SimTime. Since the
//! mission then goes to look again at the wall likeliest mapped wrong
//! (`ciberpath_agent::plan::doubted_path`, 2026-12-24), it gets home (2334 cycles), and all 400
//! succeed; fault seed 2 is checked here too.
use std::process::Command;

mod common;

#[test]
fn every_generated_maze_over_a_lossy_link_succeeds() {
    let dir = tempfile::tempdir().expect("temp dir");
    for fault_seed in ["1", "2", "4"] {
        let json = dir.path().join(format!("faults-{fault_seed}.json"));
        let status = Command::new(env!("CARGO_BIN_EXE_ciberpath"))
            .args(["bench", "--generate", "100", "--seed", "1", "--seeds", "1"])
            .args(["--drop-actions", "0.05", "--late-actions", "0.05"])
            .args(["--fault-seed", fault_seed, "--json"])
            .arg(&json)
            .env("CIBERPATH_SHARED", ciberpath_testdata::shared_dir().0)
            .stdout(std::process::Stdio::null())
            .status()
            .expect("bench runs");
        assert!(status.success(), "bench failed: {status}");
        let text = std::fs::read_to_string(&json).expect("bench JSON");
        let bench: serde_json::Value = serde_json::from_str(&text).expect("JSON");
        let runs = bench["runs"].as_array().expect("runs");
        assert_eq!(runs.len(), 100);
        for run in runs {
            let case = format!("fault seed {fault_seed}, {}", run["case"]);
            assert_eq!(run["success"], true, "{case}: {run}");
            let faults = run["actions_dropped"].as_u64().unwrap_or(0)
                + run["actions_late"].as_u64().unwrap_or(0);
            assert!(faults > 0, "{case}: no fault drawn");
        }
    }
}
