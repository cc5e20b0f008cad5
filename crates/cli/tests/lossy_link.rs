//! Our agent at C4 and C5 over a lossy link, in process and deterministic
//! ([`ciberpath::run::run_linked`]): the simulator and the agent stepped in one loop that loses
//! 5 % of the actions and applies 5 % a cycle late, as `serve --drop-actions 0.05 --late-actions
//! 0.05` does (a late action is applied before the
//! next step's own, which overwrites it; `physics.md` §2: without an action the previous motor
//! inputs go on being used). As in `serve`, the fate of every action is drawn, from the first,
//! with `serve`'s generator (`--fault-seed`): fault seed 1 with noise seed 1 is the run of the
//! real-time test in `challenge_c4.rs` when every answer is in time.
//!
//! Claimed and checked, on the official C4 lab over the fault seeds 1–20: the robot Finishes
//! (EndLed) on every one without a collision; on none does the lost-command hypothesis
//! (`ciberpath_agent::estimate::lost`) collide more than the filter alone, which collides on
//! fault seeds 18 and 20 (2 and 4 collisions; 2 and 3 before the way home was raced on its
//! racing line, 2026-12-25, `ciberpath_agent::transit`). Until the IR fusion's pose test of 2026-12-24
//! (`ciberpath_agent::estimate`) the filter alone collided on fault seed 8 (12 collisions: a
//! start lost twice, a command dropped and the next one late, put the estimate 0.24 ahead in a
//! corridor whose walls were still unknown; the hypothesis weighed until a wall ahead is mapped
//! tells it); over fault seeds 1–140 it now collides on 18, 20, 69 and 109, the weighed filter
//! on none of those. And on the fault seeds 21–60 (13–60 drawn after the hypothesis was
//! settled), without a collision either (counting every reading once and dropping the
//! alternative after 6 cycles, as before 2026-12-24: 11 collisions in 6 of the 48 runs of
//! 13–60). The pose test applies while no alternative is weighed: applied throughout, it left
//! the readings of a wall just mapped unfused on fault seed 45, and the alternative that had
//! kept the lost brake went untold (3 collisions). Measured with strong readings counted twice
//! (`ciberpath_agent::perception::Learning::StrongTwice`, without the GPS too). Without faults
//! the same run ends within [`C4_CYCLES`]. The real-time test over UDP is in `challenge_c4.rs`.
//! Fault seed 4 collided once (cycle 256, with the filter alone too) until the decision stage
//! stopped for a wall read Closed that the map held Open (`ciberpath_agent::decision`): the
//! first action lost and two late ones had put the estimate 0.27 out along the first corridor,
//! 0.34 across after the turn South (cycle 64), so that 8 readings called Open a wall that is
//! Closed (cycles 99–115); at cycle 250, the pose right to 0.012, the front sensor read it
//! Closed on every cycle while the robot drove on at full speed, the majority still Open. It
//! now stops on the cell's centre at the first such reading and looks until the majority turns
//! (cycle 258).
//!
//! C5, without a compass, weighs a lost command too since 2026-12-24 (at a prior of one in a
//! thousand, each reading's weight in the comparison capped lower,
//! `ciberpath_agent::estimate::lost::BLIND_LOSSY_LINK`). Claimed and checked over the fault
//! seeds 1–20: 19 successes (every target, the map and the path perfect, EndLed at the start),
//! 2 runs with collisions (4 before the early way back of 2026-12-24, `Decider::ahead`); the
//! filter alone, 15 and 10 (11 and 10 before). The one failing is fault seed 18 (7 collisions; 11 before the way home was raced);
//! before the early way back it mapped two walls Closed wrongly after a collision, sealing off
//! the cells of three targets, and went home.
use ciberpath::challenge::Challenge;
use ciberpath::judge::EndReason;
use ciberpath::run::{challenge_config, judge_our_run, run_linked};
use ciberpath::serve::LinkFaults;

mod common;

/// The fraction of actions lost, and of the rest applied a cycle late.
const FAULTS: f64 = 0.05;
/// The most cycles the run without faults takes: 2465 measured (issue 13 asks ≤ 2500).
const C4_CYCLES: u32 = 2500;

/// How one run ended.
#[derive(Debug)]
struct Outcome {
    /// The robot lit EndLed (it is Finished).
    finished: bool,
    /// The challenge's verdict (C4, C5: every target, the map and the path perfect, home).
    success: bool,
    collisions: i64,
    faults: usize,
    /// The cycle EndLed was lit at.
    end: Option<u32>,
}

/// Our agent at `challenge` on its official lab from position 1, noise seed 1 (`serve`'s
/// default), the actions going through the faults drawn from `fault_seed` (`faults` of them lost,
/// as many late); `weighed`: with the challenge's lost-command hypothesis (else the filter
/// alone).
fn over_a_link(challenge: Challenge, faults: f64, fault_seed: u64, weighed: bool) -> Outcome {
    let scenario = common::official_scenario(challenge.official_stem());
    let mut config = challenge_config(challenge, &scenario).expect("a challenge our agent plays");
    if !weighed {
        config.filter.command_loss = 0.0;
    }
    let link = LinkFaults {
        drop_actions: faults,
        late_actions: faults,
        fault_seed,
    };
    let report = run_linked(&scenario, 1, 1, config, challenge.scoring(), link, |_| {})
        .expect("the official lab runs");
    let (_, success) = judge_our_run(challenge, &scenario, 1, &report);
    Outcome {
        finished: report.end_reason == EndReason::Finished,
        success,
        collisions: report.collisions,
        faults: report
            .link
            .map_or(0, |l| (l.actions_dropped + l.actions_late) as usize),
        end: report.end_led_cycle,
    }
}

/// [`over_a_link`] losing [`FAULTS`] of the actions and delaying as many.
fn over_a_lossy_link(challenge: Challenge, fault_seed: u64, weighed: bool) -> Outcome {
    over_a_link(challenge, FAULTS, fault_seed, weighed)
}

#[test]
fn c4_over_a_lossy_link_finishes_on_twenty_fault_seeds_without_a_collision() {
    let mut failed = Vec::new();
    let mut mended = Vec::new();
    for fault_seed in 1..=20 {
        let weighed = over_a_lossy_link(Challenge::C4, fault_seed, true);
        let alone = over_a_lossy_link(Challenge::C4, fault_seed, false);
        println!("C4 fault seed {fault_seed}: {weighed:?}, the filter alone {alone:?}");
        assert!(weighed.faults > 150, "{weighed:?}: the faults are drawn");
        if weighed.collisions > 0 || !weighed.finished {
            failed.push((fault_seed, weighed));
        } else if alone.collisions > 0 {
            mended.push(fault_seed);
        }
    }
    assert!(failed.is_empty(), "{failed:?}");
    assert!(
        !mended.is_empty(),
        "the filter alone collides on fault seeds 18 and 20: {mended:?}"
    );
}

#[test]
fn c4_over_a_lossy_link_finishes_on_forty_more_fault_seeds_without_a_collision() {
    let failed: Vec<(u64, Outcome)> = (21..=60)
        .map(|fault_seed| {
            (
                fault_seed,
                over_a_lossy_link(Challenge::C4, fault_seed, true),
            )
        })
        .filter(|(_, run)| run.collisions > 0 || !run.finished)
        .collect();
    assert!(failed.is_empty(), "{failed:?}");
}

#[test]
fn c5_over_a_lossy_link_succeeds_on_nineteen_of_twenty_fault_seeds() {
    let mut weighed_ok = 0;
    let mut alone_ok = 0;
    let mut weighed_colliding = 0;
    let mut alone_colliding = 0;
    for fault_seed in 1..=20 {
        let weighed = over_a_lossy_link(Challenge::C5, fault_seed, true);
        let alone = over_a_lossy_link(Challenge::C5, fault_seed, false);
        println!("C5 fault seed {fault_seed}: {weighed:?}, the filter alone {alone:?}");
        assert!(weighed.faults > 100, "{weighed:?}: the faults are drawn");
        weighed_ok += usize::from(weighed.success);
        alone_ok += usize::from(alone.success);
        weighed_colliding += usize::from(weighed.collisions > 0);
        alone_colliding += usize::from(alone.collisions > 0);
    }
    println!(
        "C5 over fault seeds 1-20: weighed {weighed_ok} successes, {weighed_colliding} colliding; \
         the filter alone {alone_ok}, {alone_colliding}"
    );
    assert!(weighed_ok >= 19, "{weighed_ok} of 20");
    assert!(weighed_colliding <= 4, "{weighed_colliding} runs collide");
    assert!(
        alone_ok < weighed_ok && alone_colliding > weighed_colliding,
        "the filter alone: {alone_ok} successes, {alone_colliding} colliding"
    );
}

#[test]
fn c4_without_faults_finishes_within_its_target() {
    let run = over_a_link(Challenge::C4, 0.0, 1, true);
    println!("C4 without faults: {run:?}");
    assert_eq!((run.finished, run.collisions, run.faults), (true, 0, 0));
    let end = run.end.expect("EndLed lit");
    assert!(end <= C4_CYCLES, "{end} cycles");
}
