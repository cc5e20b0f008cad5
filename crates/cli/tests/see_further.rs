//! Walls read from a distance (issue 11, "see further"), end to end in process with the official
//! noise, judged against the truth every cycle:
//!
//! * the agent's map never holds a wrong wall ([`ciberpath::judge::wrong_walls`] of its map text
//!   against `mapping.out`, at every cycle, not only at the end);
//! * the sides of a cell are known early on the approach: for every first entry into a cell, the
//!   figures say whether all four sides were known with the robot's true centre 1.4, 1.0 (the
//!   cell's border) and 0.45 before the cell's centre, along the direction of entry.
//!
//! `cargo test` runs the official labs (seed 1) and a few generated mazes; the figures over 30
//! generated mazes × 2 seeds are `cargo test --release --test see_further -- --ignored
//! --nocapture`.
mod common;

use std::collections::BTreeMap;

use ciberpath::judge::count_wrong_walls;
use ciberpath::run::run_observed;
use ciberpath::scenario::Scenario;
use ciberpath_agent::map::{Cell, Dir, Wall};
use ciberpath_agent::AgentConfig;
use ciberpath_proto::Point;
use ciberpath_sim::challenge_outputs::mapping_out;
use common::{generated_pathfinder, official_pathfinder as official};

/// Distances before a cell's centre at which its sides are checked.
const CHECKS: [f64; 3] = [1.4, 1.0, 0.45];

/// A generated 14 × 7 maze with loops, start heading cycling through the four axes.
fn generated(i: u64) -> Scenario {
    let heading = [0.0, 90.0, 180.0, -90.0][(i % 4) as usize];
    generated_pathfinder(2000 + i, 0.1, heading, &format!("generated-{i}"))
}

/// What one run showed.
#[derive(Debug, Default)]
struct Seen {
    /// Cycles at which the map held a wrong wall, with how many.
    wrong: Vec<(u32, u32)>,
    /// First entries into a cell.
    entries: u32,
    /// Of those, how many had all sides known at each of [`CHECKS`].
    known_at: [u32; 3],
    /// At every look the agent turned for, its cell's unknown sides: ahead, left, right, behind
    /// (of the true heading), and how many looks were at the start cell.
    looks: [u32; 5],
    /// Of those, how many had the two sides across the way in known at each of [`CHECKS`].
    sides_known_at: [u32; 3],
    /// For entries whose two sides across the way in became known on the approach, how far
    /// before the centre.
    known_distance: Vec<f64>,
}

/// Runs the agent on `scenario` from position 1 and watches its map every cycle.
fn watch(scenario: &Scenario, seed: u32) -> Seen {
    let mut seen = Seen::default();
    // The true position relative to the start, per observed cycle.
    let mut track: Vec<(u32, [f64; 2])> = Vec::new();
    let mut first_known: BTreeMap<(Cell, Dir), u32> = BTreeMap::new();
    let mut reference = None;
    let mut looks_before = 0;
    let report = run_observed(scenario, seed, 1, AgentConfig::default(), |o| {
        let Some((x, y, heading)) = o.truth else {
            return;
        };
        let at = [x - o.origin.0, y - o.origin.1];
        let time = o.measures.time;
        track.push((time, at));
        let map = o.agent.map();
        let reference = reference.get_or_insert_with(|| {
            let (x, y) = o.origin;
            mapping_out(&scenario.lab, Point { x, y })
        });
        let wrong = count_wrong_walls(reference, &map.to_map_text());
        if wrong > 0 {
            seen.wrong.push((time, wrong));
        }
        let Some(here) = Cell::containing(at[0], at[1]) else {
            return;
        };
        let looks_now = o.agent.status().progress.looks;
        if looks_now > looks_before {
            looks_before = looks_now;
            let ahead = Dir::from_heading_deg(heading.to_degrees());
            for (k, side) in [ahead, ahead.left(), ahead.right(), ahead.opposite()]
                .into_iter()
                .enumerate()
            {
                seen.looks[k] += u32::from(map.wall(here, side) == Wall::Unknown);
            }
            seen.looks[4] += u32::from(here == Cell::START);
        }
        for dr in -2..=2 {
            for dc in -2..=2 {
                let cell = Cell::new(here.row + dr, here.col + dc);
                for dir in Dir::ALL {
                    if map.wall(cell, dir) != Wall::Unknown {
                        first_known.entry((cell, dir)).or_insert(time);
                    }
                }
            }
        }
    })
    .expect("runs");
    assert!(report.success, "{report:?}");
    assert_eq!(report.collisions, 0, "{report:?}");
    // First entries: the cycle index where the true cell changes to a cell not entered before.
    let cell_at = |i: usize| Cell::containing(track[i].1[0], track[i].1[1]);
    let mut entered = vec![Cell::START];
    for i in 1..track.len() {
        let (Some(from), Some(to)) = (cell_at(i - 1), cell_at(i)) else {
            continue;
        };
        if from == to || entered.contains(&to) {
            continue;
        }
        entered.push(to);
        let Some(dir) = from.dir_to(to) else { continue };
        let (cx, cy) = to.centre();
        let (dy, dx) = dir.delta();
        let before =
            |j: usize| (cx - track[j].1[0]) * f64::from(dx) + (cy - track[j].1[1]) * f64::from(dy);
        seen.entries += 1;
        // When the sides across the way in became known, and when all four were.
        let known_of = |dirs: &[Dir]| -> Option<u32> {
            dirs.iter()
                .map(|d| first_known.get(&(to, *d)).copied())
                .try_fold(0, |a: u32, t| t.map(|t| a.max(t)))
        };
        let lateral = known_of(&[dir.left(), dir.right()]);
        let known = known_of(&Dir::ALL);
        // The approach: the cycles in `from` up to the entry, then in `to`.
        let mut first = i;
        while first > 0 && cell_at(first - 1) == Some(from) {
            first -= 1;
        }
        let mut last = i;
        while last + 1 < track.len() && cell_at(last + 1) == Some(to) {
            last += 1;
        }
        for (k, check) in CHECKS.iter().enumerate() {
            // The last cycle of the approach with the robot at least `check` before the centre.
            let cycle = (first..=last)
                .find(|&j| before(j) < *check)
                .and_then(|j| j.checked_sub(1))
                .filter(|&j| j >= first)
                .map(|j| track[j].0);
            if let Some(cycle) = cycle {
                seen.known_at[k] += u32::from(known.is_some_and(|t| t <= cycle));
                seen.sides_known_at[k] += u32::from(lateral.is_some_and(|t| t <= cycle));
            }
        }
        if let Some(known) = lateral {
            if let Some(j) = (0..track.len()).find(|&j| track[j].0 == known) {
                if (0.0..=2.5).contains(&before(j)) {
                    seen.known_distance.push(before(j));
                }
            }
        }
    }
    seen
}

fn assert_no_wrong_wall(name: &str, seed: u32, seen: &Seen) {
    assert!(
        seen.wrong.is_empty(),
        "{name} seed {seed}: wrong walls at (cycle, count) {:?}",
        &seen.wrong[..seen.wrong.len().min(10)]
    );
}

/// The figures over many runs, printed: fractions of first entries with the two sides across
/// the way in known, and with all four known, at each check; the median distance before the
/// centre at which the two sides became known. Returns the two sides' fractions and that median.
fn figures(seen: &[Seen]) -> ([f64; 3], f64) {
    let entries: u32 = seen.iter().map(|s| s.entries).sum();
    let fraction = |of: &dyn Fn(&Seen) -> u32| {
        f64::from(seen.iter().map(of).sum::<u32>()) / f64::from(entries.max(1))
    };
    let sides = [0, 1, 2].map(|k| fraction(&|s: &Seen| s.sides_known_at[k]));
    let all = [0, 1, 2].map(|k| fraction(&|s: &Seen| s.known_at[k]));
    let mut distances: Vec<f64> = seen.iter().flat_map(|s| s.known_distance.clone()).collect();
    distances.sort_by(f64::total_cmp);
    let median = distances.get(distances.len() / 2).copied().unwrap_or(0.0);
    let looks = seen.iter().fold([0; 5], |mut a, s| {
        for (total, n) in a.iter_mut().zip(s.looks) {
            *total += n;
        }
        a
    });
    println!(
        "looks: unknown sides at each look (ahead, left, right, behind) {:?}, at the start {}",
        &looks[..4],
        looks[4]
    );
    println!(
        "{} runs, {entries} first entries; at {CHECKS:?} before the centre: both sides known {sides:.3?}, all four known {all:.3?}; median distance the sides became known on the approach {median:.2} ({} entries)",
        seen.len(),
        distances.len()
    );
    (sides, median)
}

#[test]
fn no_wrong_wall_ever_and_the_sides_ahead_known_on_the_approach() {
    let cases = [
        ("pathFinderDefault_lab.xml", "pathGrid0.xml"),
        ("pathFinderEval1.xml", "pathGridEval1.xml"),
        ("pathFinderEval3.xml", "pathGridEval3.xml"),
        ("pathFinderCorridor.xml", "pathGrid0.xml"),
    ];
    let mut all = Vec::new();
    for (lab, grid) in cases {
        let seen = watch(&official(lab, grid), 1);
        assert_no_wrong_wall(lab, 1, &seen);
        all.push(seen);
    }
    for i in 0..3 {
        let scenario = generated(i);
        let seen = watch(&scenario, 1 + i as u32);
        assert_no_wrong_wall(&scenario.lab_source, 1 + i as u32, &seen);
        all.push(seen);
    }
    let (sides, median) = figures(&all);
    // Measured: both sides known 0.45 before the centre on 100 % of first entries, at the
    // border on 12 %, median 0.75 before the centre (with the sides read only near the centre,
    // as on 5f34f40: 9.5 %, 9.5 %, median 0.13).
    assert!(
        sides[2] >= 0.95,
        "sides known 0.45 before the centre: {sides:?}"
    );
    assert!(median >= 0.7, "sides known {median:.2} before the centre");
}

#[test]
#[ignore = "the figures: 30 generated mazes × 2 seeds (about a minute in release)"]
fn figures_over_generated_mazes() {
    let mut all = Vec::new();
    for i in 0..30 {
        let scenario = generated(i);
        for seed in 1..=2 {
            let seen = watch(&scenario, seed);
            assert_no_wrong_wall(&scenario.lab_source, seed, &seen);
            all.push(seen);
        }
    }
    figures(&all);
}
