//! Localisation at the rmi-2122 challenge C5 (issue 13): no GPS, **no compass**, the beacon
//! sensor on with an aperture of ±90° (`protocol.md` §3.4, `physics.md` §8). Our agent plays the
//! C2 survey ([`Assignment::Survey`]) with the C5 configuration, so that its pose is kept by the
//! motor model, the walls and the beacon bearings alone, on the official C5 lab and on labs
//! `gen --challenge c5` makes; the map is scored against the `mapping.out` of the lab and start
//! (`protocol.md` §4.3), every wall.
//!
//! Claimed and checked for every run: EndLed lit, 0 collisions, the `.map`
//! scoring the maximum (no wall wrong, none missing), and the pose error against the simulator's
//! truth, over every running cycle, within the bounds below. The figures are printed
//! (`--nocapture`).
//!
//! Then C5 itself, C4's mission ([`Assignment::SurveyTour`]) localised this way: on the official
//! C5 lab, 5 seeds, the map scoring 3130 (`planning.out`'s most), the path 1, every target,
//! EndLed at the start, 0 collisions, in at most 1.2 × the cycles C4's run of the same seed takes
//! on the official C4 lab (the same maze); and the binary's `run --challenge c5` and `agent
//! --assignment rmi2122 -c 5` over UDP against `serve --sync`, and in real time with lost and late
//! actions.
use ciberpath::challenge::Challenge;
use ciberpath::gen::{challenge_scenario, generate_challenge};
use ciberpath::run::{c2_scores, c2_success, challenge_config, run_scored};
use ciberpath::scenario::Scenario;
use ciberpath_agent::estimate::{is_running, wrap};
use ciberpath_agent::{AgentConfig, Assignment};
use ciberpath_maze::{GenOptions, Heading};

mod common;

/// The largest pose error allowed in any cycle of a run: position (lab units) and heading
/// (degrees). Measured on the official lab, 5 seeds: 0.122 (seed 4) and 4.32° since a run of
/// readings of a wall of unknown thickness weighs as a bias (`ciberpath_agent::estimate`,
/// 2026-12-24; 0.096 and 4.35° before, 0.084 and 4.34° counting every wall reading once).
const OFFICIAL_MAX_ERRORS: (f64, f64) = (0.15, 6.0);
/// The same on the generated labs of the test below, 10 labs × 3 seeds: 0.173 and 5.43° (0.169
/// and 5.55° before the bias of 2026-12-24; 0.165 and 6.52° when strong readings were first
/// counted twice (gen-c5-s1-000 seed 2 and gen-c5-s1-001 seed 2; counting
/// every reading once, 0.309 and 12.5°, both in gen-c5-s1-000 seed 3 after a long run west with
/// no beacon known in view)).
const GENERATED_MAX_ERRORS: (f64, f64) = (0.25, 10.0);

/// What one run showed: its cycles and its pose errors, one per cycle from the robot's first
/// move (before it, without a compass, the start heading may not be settled yet).
struct Figures {
    cycles: u32,
    position_errors: Vec<f64>,
    heading_errors_deg: Vec<f64>,
}

/// The median and the maximum of `values`.
fn median_max(values: &[f64]) -> (f64, f64) {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    (sorted[sorted.len() / 2], sorted[sorted.len() - 1])
}

/// Runs the survey with the C5 configuration on `scenario` from its first position with noise
/// `seed`, checks the claims of the module documentation with the pose errors within
/// `max_errors` (position, heading in degrees) and returns the figures.
fn surveyed(scenario: &Scenario, seed: u32, max_errors: (f64, f64)) -> Figures {
    assert!(
        !scenario.params.gps && !scenario.params.compass_sensor && scenario.params.beacon_sensor,
        "the C5 sensors"
    );
    let config = AgentConfig {
        assignment: Assignment::Survey,
        ..Challenge::C5.agent_config(AgentConfig::from_params(&scenario.params))
    };
    let mut position_errors = Vec::new();
    let mut heading_errors_deg = Vec::new();
    let mut moved = false;
    let report = run_scored(scenario, seed, 1, config, Challenge::C2.scoring(), |seen| {
        let (Some(truth), Some(belief)) = (seen.truth, seen.agent.status().pose) else {
            return;
        };
        let counted = moved && is_running(seen.measures);
        moved |= seen.actions.left_motor != Some(0.0) || seen.actions.right_motor != Some(0.0);
        if !counted {
            return;
        }
        let (x, y) = (truth.0 - seen.origin.0, truth.1 - seen.origin.1);
        position_errors.push((belief.x - x).hypot(belief.y - y));
        heading_errors_deg.push(wrap(belief.theta - truth.2).abs().to_degrees());
    })
    .expect("runs");
    // The C2 scorer: the map against the lab's `mapping.out`.
    let scores = c2_scores(scenario, 1, &report);
    let label = format!("{} seed {seed}", scenario.lab_source);
    let (position_median, position_max) = median_max(&position_errors);
    let (heading_median, heading_max) = median_max(&heading_errors_deg);
    println!(
        "{label}: {} cycles, map score {:?} of {:?}, collisions {}, position error median {position_median:.3} max {position_max:.3}, heading error median {heading_median:.2}° max {heading_max:.2}°",
        report.cycles, scores.map_score, scores.map_score_max, report.collisions,
    );
    // EndLed lit, the map scoring its maximum.
    assert!(
        c2_success(&report, &scores),
        "{label}:\n{}",
        report.map_text
    );
    assert_eq!(report.final_state, "Done", "{label}");
    assert_eq!(report.collisions, 0, "{label}");
    assert!(position_max <= max_errors.0, "{label}");
    assert!(heading_max <= max_errors.1, "{label}");
    Figures {
        cycles: report.cycles,
        position_errors,
        heading_errors_deg,
    }
}

/// Prints the figures of a set of runs: cycles, and the pose errors over all their cycles.
fn summary(what: &str, runs: &[Figures]) {
    let all = |f: fn(&Figures) -> &Vec<f64>| runs.iter().flat_map(f).copied().collect::<Vec<_>>();
    let (position_median, position_max) = median_max(&all(|f| &f.position_errors));
    let (heading_median, heading_max) = median_max(&all(|f| &f.heading_errors_deg));
    let mut cycles: Vec<u32> = runs.iter().map(|f| f.cycles).collect();
    cycles.sort_unstable();
    println!(
        "{what}: {} runs, cycles median {} max {}; position error median {position_median:.3} max {position_max:.3}; heading error median {heading_median:.2}° max {heading_max:.2}°",
        runs.len(),
        cycles[cycles.len() / 2],
        cycles[cycles.len() - 1],
    );
}

#[test]
fn the_official_c5_lab_is_surveyed_by_the_beacons_on_five_seeds() {
    let scenario = common::official_scenario("C5");
    let runs: Vec<Figures> = (1..=5)
        .map(|seed| surveyed(&scenario, seed, OFFICIAL_MAX_ERRORS))
        .collect();
    summary("official C5 lab", &runs);
}

/// The labs of `gen --challenge c5`, with its random start headings (one of the four quarter
/// turns per lab: the start beacon's first readings give it).
#[test]
fn generated_c5_labs_are_surveyed_by_the_beacons_on_three_seeds() {
    let options = GenOptions {
        count: 10,
        heading: Heading::Random,
        ..GenOptions::default()
    };
    let labs = generate_challenge(Challenge::C5, &options).expect("generates");
    let mut headings: Vec<f64> = labs.iter().map(|lab| lab.heading_deg).collect();
    headings.sort_by(f64::total_cmp);
    headings.dedup();
    assert_eq!(
        headings,
        [-90.0, 0.0, 90.0, 180.0],
        "every start heading is tried"
    );
    let mut runs = Vec::new();
    for lab in &labs {
        let scenario =
            challenge_scenario(lab, Challenge::C5.params(), Default::default()).expect("loads");
        for seed in 1..=3 {
            runs.push(surveyed(&scenario, seed, GENERATED_MAX_ERRORS));
        }
    }
    summary("generated C5 labs", &runs);
}

/// The most cycles a run of C5 may take, as a multiple of C4's on the same seed (the issue's
/// target).
const C5_OVER_C4: f64 = 1.2;

#[test]
fn the_official_c5_lab_is_mapped_and_toured_perfectly_on_five_seeds_within_1_2_c4() {
    let c4 = common::official_scenario("C4");
    let c5 = common::official_scenario("C5");
    let config = challenge_config(Challenge::C5, &c5).expect("C5 is played");
    assert_eq!(
        (config.assignment, config.use_gps, config.targets),
        (Assignment::SurveyTour, false, 4)
    );
    for seed in 1..=5 {
        let (c4_report, _) = common::toured(Challenge::C4, &c4, seed, 4, u32::MAX);
        let most = (f64::from(c4_report.cycles) * C5_OVER_C4) as u32;
        let (report, scores) = common::toured(Challenge::C5, &c5, seed, 4, most);
        assert_eq!(
            (scores.map_score, scores.map_score_max),
            (Some(3130.0), Some(3130.0)),
            "seed {seed}:\n{}",
            report.map_text
        );
        println!(
            "seed {seed}: C5 {} cycles, C4 {} cycles",
            report.cycles, c4_report.cycles
        );
    }
}

/// Generated C5 labs where the estimate once went wrong and a wall with it
/// (`PoseFilter::update_ir_or_doubt_position`), the labs of `bench --challenge c5 --generate 50
/// --seed S`: on gen-c5-s13-042 and gen-c5-s15-041 at noise seed 1 it drifted across a
/// corridor with the readings that showed it rejected (before: map 3000 of 3150, the estimate
/// 0.65 out; map 2955, 2 collisions, 0.94 out); on gen-c5-s23-042 at noise seed 2 a reading
/// of a wall the map held Closed where it is open moved it 0.32 at once (map 1467, path 0, 92
/// collisions). Each is now mapped and toured perfectly.
#[test]
fn generated_c5_labs_where_the_estimate_once_went_wrong_and_a_wall_with_it() {
    for (set, index, seed) in [(13, 42, 1), (15, 41, 1), (23, 42, 2)] {
        let options = GenOptions {
            seed: set,
            count: index + 1,
            heading: Challenge::C5.default_heading(),
            ..GenOptions::default()
        };
        let labs = generate_challenge(Challenge::C5, &options).expect("generates");
        let lab = &labs[index];
        assert_eq!(lab.name, format!("gen-c5-s{set}-{index:03}"));
        let scenario =
            challenge_scenario(lab, Challenge::C5.params(), Default::default()).expect("loads");
        let (report, scores) = common::toured(Challenge::C5, &scenario, seed, 4, u32::MAX);
        assert_eq!(
            scores.map_score, scores.map_score_max,
            "{}:\n{}",
            lab.name, report.map_text
        );
    }
}

/// The binary: `run --challenge c5 --json` solves the official lab; over UDP against `serve
/// --sync --exit-on-finish --scoring 3`, `agent --assignment rmi2122 -c 5 -f BASENAME` ends with
/// EndLed (exit 0, no collision) and leaves a `.map` scoring 3130 and a `.path` scoring 1
/// against the golden `planning.out`.
#[test]
fn the_binary_plays_c5_in_process_and_over_udp() {
    let dir = tempfile::tempdir().expect("dir");
    let report = common::run_json(dir.path(), &["--challenge", "c5", "--json"]);
    assert_eq!(report["challenge"], "c5");
    assert_eq!(report["success"], true);
    assert_eq!(report["map_score"], 3130.0);
    assert_eq!(report["path_score"], 1.0);
    assert_eq!(report["collisions"], 0);

    let (stdout, robot) =
        common::rmi2122_over_udp(dir.path(), "C5", 5, 3, common::Pacing::Lockstep);
    common::assert_finished_at_start(&robot);
    assert!(stdout.contains("success: C5 mapped and toured"), "{stdout}");
    // The C5 lab is the C4 lab's maze with its targets in the same cells (only the beacons'
    // heights differ): the same `planning.out`.
    common::assert_c4_files(dir.path(), "udp");
}

/// Over UDP against `serve` in real time (CycleTime 20 ms) with 5 % of the actions lost and 5 %
/// late, as C4's test does (`challenge_c4.rs`): since C5 weighs a lost command too
/// (`ciberpath_agent::estimate::lost::BLIND_LOSSY_LINK`), `agent --assignment rmi2122 -c 5`
/// maps and tours the official lab perfectly, EndLed at the start, no collision (the in-process
/// twin of this run, `lossy_link.rs`'s fault seed 1: 2421 cycles, none colliding; the filter
/// alone 2415; 2446 and 2441 before the way home was raced on its racing line, 2026-12-25).
#[test]
fn over_udp_in_real_time_with_lost_and_late_actions_c5_is_mapped_and_toured_perfectly() {
    common::assert_toured_perfectly_over_a_lossy_real_time_link("C5", 5);
}
