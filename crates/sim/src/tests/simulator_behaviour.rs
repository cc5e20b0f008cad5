//! The simulator's states, registration, step order, sensors delivery and scoring, checked with
//! the numbers of `physics.md` §2–§13 and `protocol.md` §1.3–1.8, §4, through the public API and
//! the one test hook that puts a robot at a pose.
use super::common;

use crate::{RefusalReason, RegistrationOutcome, ScoringMode, SimOptions, SimState, Simulator};
use ciberpath_proto::{
    Actions, BeaconValue, Compat, Grid, GridPosition, Lab, Params, Registration, RequestedId,
    RobotBeaconRegistration, RobotRegistration, RobotState, Target,
};

fn robot(id: RequestedId) -> Registration {
    Registration::Robot(RobotRegistration {
        id,
        name: Some("r".into()),
        ir_angles: vec![],
    })
}

fn grid(positions: &[(f64, f64, f64)]) -> Grid {
    Grid {
        positions: positions
            .iter()
            .map(|&(x, y, dir_deg)| GridPosition { x, y, dir_deg })
            .collect(),
    }
}

/// An open 20 × 10 room (border only) with one target.
fn room() -> Lab {
    Lab {
        name: "room".into(),
        width: 20.0,
        height: 10.0,
        beacons: vec![],
        targets: vec![Target {
            position: ciberpath_proto::Point { x: 3.0, y: 5.0 },
            radius: 1.0,
        }],
        walls: vec![],
    }
}

fn new_sim(lab: Lab, grid: Grid, params: Params, scoring: ScoringMode) -> Simulator {
    match Simulator::new(
        lab,
        grid,
        params,
        SimOptions {
            scoring,
            seed: 7,
            compat: Compat::V2022,
        },
    ) {
        Ok(sim) => sim,
        Err(e) => panic!("{e}"),
    }
}

fn motors(l: f64, r: f64) -> Actions {
    Actions {
        left_motor: Some(l),
        right_motor: Some(r),
        ..Actions::default()
    }
}

/// One server cycle: stage 1 with the given actions, then the step.
fn cycle(sim: &mut Simulator, actions: &[(u32, Actions)]) {
    sim.begin_step();
    for (id, a) in actions {
        assert_eq!(sim.apply_actions(*id, a), Ok(()));
    }
    sim.step();
}

/// Registers robots 1..=n, steps to STOPPED, starts, steps to RUNNING.
fn running(mut sim: Simulator, n: u32) -> Simulator {
    for k in 1..=n {
        assert_eq!(
            sim.register(&robot(RequestedId::Slot(k))),
            RegistrationOutcome::Robot(k)
        );
    }
    cycle(&mut sim, &[]);
    sim.start();
    cycle(&mut sim, &[]);
    assert_eq!(sim.state(), SimState::Running);
    sim
}

fn noiseless() -> Params {
    crate::noiseless(Params::default())
}

#[test]
fn registration_slots_and_refusals() {
    let mut sim = new_sim(
        room(),
        grid(&[(3.0, 5.0, 0.0), (6.0, 5.0, 0.0)]),
        noiseless(),
        ScoringMode::Competitive,
    );
    assert_eq!(sim.state(), SimState::Init);
    assert_eq!(
        sim.register(&robot(RequestedId::Slot(2))),
        RegistrationOutcome::Robot(2)
    );
    // The first registration moves INIT to STOPPED at the end of the step.
    assert_eq!(
        (sim.state(), sim.next_state()),
        (SimState::Init, SimState::Stopped)
    );
    assert_eq!(
        sim.register(&robot(RequestedId::Auto)),
        RegistrationOutcome::Robot(1)
    );
    let refused = |r| RegistrationOutcome::Refused(r);
    assert_eq!(
        sim.register(&robot(RequestedId::Auto)),
        refused(RefusalReason::GridFull)
    );
    assert_eq!(
        sim.register(&robot(RequestedId::Slot(1))),
        refused(RefusalReason::SlotTaken)
    );
    assert_eq!(
        sim.register(&robot(RequestedId::Slot(3))),
        refused(RefusalReason::IdOutOfRange)
    );
    assert_eq!(
        sim.register(&robot(RequestedId::Invalid("x".into()))),
        refused(RefusalReason::InvalidId)
    );
    sim.step();
    assert_eq!(sim.state(), SimState::Stopped);
    // Robot 2 starts at grid position 2.
    assert_eq!(sim.true_pose(2), Some((6.0, 5.0, 0.0)));
}

#[test]
fn robot_beacon_is_refused_when_the_lab_has_beacons_and_panels_do_not_leave_init() {
    let mut sim = new_sim(
        common::lab("rmi-2122/C1-lab.xml"),
        common::grid("rmi-2122/C1-grid.xml"),
        noiseless(),
        ScoringMode::Competitive,
    );
    assert_eq!(
        sim.register(&Registration::Panel),
        RegistrationOutcome::Panel
    );
    assert_eq!(sim.next_state(), SimState::Init);
    let rb = Registration::RobotBeacon(RobotBeaconRegistration {
        id: RequestedId::Auto,
        name: Some("b".into()),
        height: 2.0,
    });
    assert_eq!(
        sim.register(&rb),
        RegistrationOutcome::Refused(RefusalReason::BeaconInLab)
    );
    // That refusal happens before the INIT → STOPPED rule; a viewer then moves it.
    assert_eq!(sim.next_state(), SimState::Init);
    assert_eq!(
        sim.register(&Registration::View),
        RegistrationOutcome::Viewer
    );
    assert_eq!(sim.next_state(), SimState::Stopped);
}

#[test]
fn start_and_buttons_follow_the_next_state() {
    let mut sim = new_sim(
        room(),
        grid(&[(3.0, 5.0, 0.0)]),
        noiseless(),
        ScoringMode::Competitive,
    );
    assert_eq!(
        sim.register(&robot(RequestedId::Auto)),
        RegistrationOutcome::Robot(1)
    );
    cycle(&mut sim, &[(1, motors(0.1, 0.1))]);
    let m = sim.measures(1).expect("measures after registration");
    assert_eq!((m.time, m.buttons.start, m.buttons.stop), (0, false, true));
    sim.start();
    cycle(&mut sim, &[]);
    let m = sim.measures(1).expect("measures");
    // The step in which Start is processed: Time still 0, Start shown On.
    assert_eq!((m.time, m.buttons.start, m.buttons.stop), (0, true, false));
    assert_eq!(
        sim.true_pose(1),
        Some((3.0, 5.0, 0.0)),
        "no motion before Time 1"
    );
    cycle(&mut sim, &[]);
    assert_eq!(sim.time(), 1);
    // Motor commands sent before Start act from cycle 1, through the filter starting at 0.
    assert_eq!(sim.true_pose(1).map(|p| p.0), Some(3.0 + 0.05));
    sim.stop();
    cycle(&mut sim, &[]);
    assert_eq!((sim.state(), sim.time()), (SimState::Stopped, 2));
    let x = sim.true_pose(1).map(|p| p.0);
    cycle(&mut sim, &[]);
    assert_eq!(
        (sim.time(), sim.true_pose(1).map(|p| p.0)),
        (2, x),
        "stopped: no motion"
    );
}

#[test]
fn time_limit_finishes_the_run_and_measures_keep_coming() {
    let mut params = noiseless();
    params.sim_time = 3;
    let mut sim = running(
        new_sim(
            room(),
            grid(&[(3.0, 5.0, 0.0)]),
            params,
            ScoringMode::Competitive,
        ),
        1,
    );
    for t in 1..=3 {
        cycle(&mut sim, &[(1, motors(0.1, 0.1))]);
        assert_eq!(sim.time(), t);
    }
    // Time = SimTime was the last moving cycle (its Measures still showed Start=On).
    assert_eq!(sim.measures(1).map(|m| m.buttons.start), Some(true));
    assert_eq!(sim.state(), SimState::Finished);
    assert!(sim.is_over());
    let pose = sim.true_pose(1);
    cycle(&mut sim, &[(1, motors(0.15, 0.15))]);
    let m = sim.measures(1).expect("measures after the end");
    assert_eq!((m.time, m.buttons.start, m.buttons.stop), (3, false, false));
    assert_eq!(sim.true_pose(1), pose);
    sim.start();
    cycle(&mut sim, &[]);
    assert_eq!(sim.state(), SimState::Finished, "no restart after FINISHED");
}

/// Five robots, default noise, scripted commands: the same seed gives bit-identical runs.
fn run_five(seed: u32) -> Vec<(u64, u64, u64)> {
    let lab = common::lab("pathfinder/pathFinderDefault_lab.xml");
    let grid = common::grid("pathfinder/pathGrid0.xml");
    let params = Params {
        sim_time: 0,
        ..Params::default()
    };
    let mut sim = match Simulator::new(
        lab,
        grid,
        params,
        SimOptions {
            scoring: ScoringMode::Competitive,
            seed,
            compat: Compat::V2022,
        },
    ) {
        Ok(sim) => sim,
        Err(e) => panic!("{e}"),
    };
    for _ in 0..5 {
        assert!(matches!(
            sim.register(&robot(RequestedId::Auto)),
            RegistrationOutcome::Robot(_)
        ));
    }
    cycle(&mut sim, &[]);
    sim.start();
    cycle(&mut sim, &[]);
    let mut trace = Vec::new();
    for t in 0..1000u32 {
        let actions: Vec<(u32, Actions)> = (1..=5)
            .map(|id| {
                let phase = f64::from((t / 40 + id) % 4);
                (id, motors(0.05 * phase - 0.02, 0.15 - 0.04 * phase))
            })
            .collect();
        cycle(&mut sim, &actions);
        for id in 1..=5 {
            let (x, y, th) = sim.true_pose(id).expect("pose");
            trace.push((x.to_bits(), y.to_bits(), th.to_bits()));
        }
    }
    trace
}

#[test]
fn seeded_runs_are_bit_identical() {
    let a = run_five(42);
    let b = run_five(42);
    assert_eq!(a.len(), 5000);
    assert!(a == b, "two runs with seed 42 differ");
    assert!(a != run_five(43), "the seed has no effect");
}

#[test]
fn robot_collision_flags_only_the_robot_moving_towards_the_other() {
    // Robot 1 at x = 3 drives east into robot 2 at x = 4.2 (next centres closer than 1).
    let mut sim = running(
        new_sim(
            room(),
            grid(&[(3.0, 5.0, 0.0), (4.2, 5.0, 0.0)]),
            noiseless(),
            ScoringMode::Competitive,
        ),
        2,
    );
    let mut hit = None;
    for _ in 0..20 {
        cycle(&mut sim, &[(1, motors(0.15, 0.15))]);
        if sim.measures(1).and_then(|m| m.collision) == Some(true) {
            hit = sim.true_pose(1);
            break;
        }
    }
    let (x, _, _) = hit.expect("robot 1 never collided");
    assert!(x > 3.0 && x < 4.2 - 0.85, "x = {x}");
    assert_eq!(
        sim.measures(2).and_then(|m| m.collision),
        Some(false),
        "robot 2 was not moving"
    );
    // The colliding robot keeps x, y from now on.
    cycle(&mut sim, &[(1, motors(0.15, 0.15))]);
    assert_eq!(sim.true_pose(1).map(|p| p.0), Some(x));
    // Backing away is not "towards": the flag clears and it moves.
    cycle(&mut sim, &[(1, motors(-0.15, -0.15))]);
    cycle(&mut sim, &[(1, motors(-0.15, -0.15))]);
    assert_eq!(sim.measures(1).and_then(|m| m.collision), Some(false));
}

#[test]
fn latency_delays_the_compass_by_whole_steps() {
    let mut params = noiseless();
    params.compass_latency = 2;
    let mut sim = running(
        new_sim(
            room(),
            grid(&[(10.0, 5.0, 0.0)]),
            params,
            ScoringMode::Competitive,
        ),
        1,
    );
    let mut headings = Vec::new();
    let mut readings = Vec::new();
    for _ in 0..10 {
        cycle(&mut sim, &[(1, motors(-0.1, 0.1))]);
        let th = sim.true_pose(1).map_or(0.0, |p| p.2);
        headings.push((th.to_degrees() + 0.5).floor());
        readings.push(sim.measures(1).and_then(|m| m.compass).unwrap_or(f64::NAN));
    }
    // The registration and start steps filled the FIFO; from then on each reading is the
    // heading of two updates before.
    for t in 2..10 {
        assert_eq!(readings[t], headings[t - 2], "t={t}");
    }
}

#[test]
fn requestable_sensors_are_sent_only_when_requested_within_the_limit() {
    let mut params = noiseless();
    params.obstacle_requestable = true;
    params.compass_requestable = true;
    params.ground_requestable = true;
    params.n_requests_per_cycle = 2;
    let mut sim = running(
        new_sim(
            room(),
            grid(&[(3.0, 5.0, 0.0)]),
            params,
            ScoringMode::Competitive,
        ),
        1,
    );
    let request = Actions {
        sensor_requests: vec![
            "Bogus".into(),
            "IRSensor0".into(),
            "Compass".into(),
            "Ground".into(),
        ],
        ..Actions::default()
    };
    cycle(&mut sim, &[(1, request)]);
    let m = sim.measures(1).expect("measures");
    assert_eq!(m.ir.iter().map(|r| r.id).collect::<Vec<_>>(), vec![0]);
    assert!(m.compass.is_some(), "second request granted");
    assert_eq!(m.ground, None, "third request over NRequestsPerCycle");
    assert_eq!(m.collision, Some(false), "not requestable: always sent");
    cycle(&mut sim, &[]);
    let m = sim.measures(1).expect("measures");
    assert!(
        m.ir.is_empty() && m.compass.is_none(),
        "requests last one step"
    );
}

#[test]
fn say_is_heard_within_eight_units_by_everyone_including_the_sender() {
    let mut sim = running(
        new_sim(
            room(),
            grid(&[(2.0, 5.0, 0.0), (7.0, 5.0, 0.0), (18.0, 5.0, 0.0)]),
            noiseless(),
            ScoringMode::Competitive,
        ),
        3,
    );
    let say = |text: &str| Actions {
        say: Some(text.into()),
        ..Actions::default()
    };
    cycle(&mut sim, &[(1, say("hello"))]);
    let heard = |sim: &Simulator, id| {
        sim.measures(id).map(|m| {
            m.messages
                .iter()
                .map(|h| (h.from, h.text.clone()))
                .collect::<Vec<_>>()
        })
    };
    assert_eq!(heard(&sim, 1), Some(vec![(1, "hello".to_string())]));
    assert_eq!(heard(&sim, 2), Some(vec![(1, "hello".to_string())]));
    assert_eq!(heard(&sim, 3), Some(vec![]));
    cycle(&mut sim, &[]);
    assert_eq!(heard(&sim, 2), Some(vec![]), "messages last one step");
    cycle(&mut sim, &[(1, say(&"x".repeat(101)))]);
    assert_eq!(
        heard(&sim, 1),
        Some(vec![]),
        "more than 100 characters is ignored"
    );
}

fn c1(scoring: ScoringMode, params: Params) -> Simulator {
    let sim = new_sim(
        common::lab("rmi-2122/C1-lab.xml"),
        common::grid("rmi-2122/C1-grid.xml"),
        params,
        scoring,
    );
    running(sim, 1)
}

fn score_params() -> Params {
    let mut p = noiseless();
    p.score_sensor = true;
    p.collision_wall_penalty = 2;
    p
}

fn score(sim: &Simulator) -> (i64, i64, String) {
    let s = sim.measures(1).and_then(|m| m.score).expect("score sensor");
    (s.score, s.collisions, s.visited_mask)
}

#[test]
fn competitive_penalties_start_at_100_per_target_plus_100() {
    let mut sim = c1(ScoringMode::Competitive, score_params());
    cycle(&mut sim, &[]);
    assert_eq!(score(&sim), (400, 0, "000".into()));
}

#[test]
fn collisions_count_once_per_rising_edge() {
    // C1 starts at (3, 11) facing +x with a wall 0.9 ahead of... drive into it and stay.
    let mut sim = c1(ScoringMode::Competitive, score_params());
    for _ in 0..80 {
        cycle(&mut sim, &[(1, motors(0.15, 0.15))]);
    }
    let (s, collisions, _) = score(&sim);
    assert_eq!(collisions, 1, "continuous contact counts once");
    assert_eq!(s, 400 + 2);
    // Back off, come back: a second edge.
    for _ in 0..10 {
        cycle(&mut sim, &[(1, motors(-0.15, -0.15))]);
    }
    for _ in 0..40 {
        cycle(&mut sim, &[(1, motors(0.15, 0.15))]);
    }
    assert_eq!(score(&sim).1, 2);
    assert_eq!(score(&sim).0, 404);
}

#[test]
fn visiting_led_marks_the_target_and_costs_five_per_cycle_off_targets() {
    let mut sim = c1(ScoringMode::Competitive, score_params());
    let visiting = Actions {
        visiting_led: Some(true),
        ..Actions::default()
    };
    // The robot starts on target 0.
    cycle(&mut sim, &[(1, visiting)]);
    assert_eq!(score(&sim), (100 + 300, 0, "100".into()));
    // Still on target 0: already visited, no change.
    cycle(&mut sim, &[]);
    assert_eq!(score(&sim).0, 400);
    // Move off the target (radius 1, margin 0.5): +5 per cycle there.
    assert!(sim.place_robot(1, 5.0, 11.0, 0.0));
    cycle(&mut sim, &[]);
    assert_eq!(score(&sim).0, 100 + 305);
    cycle(&mut sim, &[]);
    assert_eq!(score(&sim).0, 100 + 310);
}

#[test]
fn end_led_finishes_the_robot_which_still_gets_measures() {
    let mut sim = c1(ScoringMode::Competitive, score_params());
    cycle(&mut sim, &[(1, motors(0.1, 0.1))]);
    let end = Actions {
        end_led: Some(true),
        ..Actions::default()
    };
    cycle(&mut sim, &[(1, end)]);
    let finished_at = sim.time();
    let outcome = &sim.robot_outcomes()[0];
    assert_eq!(
        (outcome.state, outcome.end_led_cycle),
        (RobotState::Finished, Some(finished_at))
    );
    let pose = sim.true_pose(1);
    cycle(&mut sim, &[]);
    assert_eq!(sim.true_pose(1), pose, "a FINISHED robot never moves");
    let m = sim.measures(1).expect("measures for a finished robot");
    assert!(m.leds.end);
    assert!(sim.is_over());
    assert_eq!(sim.robot_outcomes()[0].cycles, finished_at);
}

#[test]
fn returning_led_off_target_ends_the_run_on_target_with_all_visited_returns() {
    let mut sim = c1(ScoringMode::Competitive, score_params());
    let returning = Actions {
        returning_led: Some(true),
        ..Actions::default()
    };
    cycle(&mut sim, &[(1, returning)]);
    assert_eq!(
        sim.robot_outcomes()[0].state,
        RobotState::Finished,
        "not all targets visited"
    );

    let mut sim = c1(ScoringMode::Competitive, score_params());
    let lab = sim.lab().clone();
    let visiting = Actions {
        visiting_led: Some(true),
        ..Actions::default()
    };
    for t in &lab.targets {
        assert!(sim.place_robot(1, t.position.x, t.position.y, 0.0));
        cycle(&mut sim, &[(1, visiting.clone())]);
    }
    assert_eq!(score(&sim).2, "111");
    let returning = Actions {
        visiting_led: Some(false),
        returning_led: Some(true),
        ..Actions::default()
    };
    cycle(&mut sim, &[(1, returning)]);
    assert_eq!(sim.robot_outcomes()[0].state, RobotState::Returning);
}

#[test]
fn control_scoring_adds_ten_per_loop_cell_and_subtracts_collisions() {
    let mut params = score_params();
    params.collision_wall_penalty = 5;
    let mut sim = c1(ScoringMode::Control, params);
    cycle(&mut sim, &[]);
    assert_eq!(
        score(&sim).0,
        0,
        "no initial penalties outside competitive scoring"
    );
    // The loop's second cell is one cell to +x of the start cell (1, 5): (2, 5).
    assert!(sim.place_robot(1, 5.0, 11.0, 0.0));
    cycle(&mut sim, &[]);
    assert_eq!(score(&sim).0, 10);
    // Staying in that cell scores nothing more; a wall hit subtracts the penalty once.
    assert!(sim.place_robot(1, 5.0, 11.3, std::f64::consts::FRAC_PI_2));
    for _ in 0..10 {
        cycle(&mut sim, &[(1, motors(0.15, 0.15))]);
    }
    assert_eq!(score(&sim), (10 - 5, 1, "000".into()));
}

#[test]
fn mapping_scoring_writes_the_reference_map_at_start() {
    let sim = new_sim(
        common::lab("rmi-2122/C2-lab.xml"),
        common::grid("rmi-2122/C2-grid.xml"),
        noiseless(),
        ScoringMode::Mapping,
    );
    let mut sim = running(sim, 1);
    let files = sim.take_reference_files();
    assert_eq!(files.len(), 1);
    assert_eq!(files[0].0, "mapping.out");
    assert_eq!(
        files[0].1,
        common::shared("golden/sim-outputs/C2-mapping.out")
    );
    assert!(sim.take_reference_files().is_empty());
}

#[test]
fn removed_robots_get_no_measures_but_stay_in_the_views() {
    let mut sim = running(
        new_sim(
            room(),
            grid(&[(3.0, 5.0, 0.0), (8.0, 5.0, 0.0)]),
            noiseless(),
            ScoringMode::Competitive,
        ),
        2,
    );
    sim.remove_robot(2);
    cycle(&mut sim, &[]);
    // Removal takes effect at the end of the step: that step's Measures were still sent.
    assert!(sim.measures(2).is_some());
    cycle(&mut sim, &[]);
    assert!(sim.measures(2).is_none());
    let views = sim.robot_views();
    assert_eq!(views.len(), 2);
    assert_eq!(views[1].state, RobotState::Removed);
    assert!(!sim.is_over(), "robot 1 is still running");
}

#[test]
fn late_registration_while_running_starts_moving_next_step() {
    let mut sim = running(
        new_sim(
            room(),
            grid(&[(3.0, 5.0, 0.0), (3.0, 8.0, 0.0)]),
            noiseless(),
            ScoringMode::Competitive,
        ),
        1,
    );
    assert_eq!(
        sim.register(&robot(RequestedId::Slot(2))),
        RegistrationOutcome::Robot(2)
    );
    cycle(&mut sim, &[(2, motors(0.1, 0.1))]);
    assert_eq!(
        sim.true_pose(2),
        Some((3.0, 8.0, 0.0)),
        "STOPPED in its first step"
    );
    cycle(&mut sim, &[(2, motors(0.1, 0.1))]);
    assert!(sim.true_pose(2).is_some_and(|p| p.0 > 3.0));
}

#[test]
fn beacon_readings_are_relative_to_the_heading() {
    let mut params = noiseless();
    params.beacon_sensor = true;
    let lab = common::lab("rmi-2122/C2-lab.xml");
    let mut sim = running(
        new_sim(
            lab,
            common::grid("rmi-2122/C2-grid.xml"),
            params,
            ScoringMode::Competitive,
        ),
        1,
    );
    cycle(&mut sim, &[]);
    // At the start (3, 11) the beacon (3, 11) is at the robot's own centre: angle −90°.
    let m = sim.measures(1).expect("measures");
    assert_eq!(
        m.beacons.first().map(|b| b.value),
        Some(BeaconValue::Visible(-90.0))
    );
}

#[test]
fn planning_scoring_writes_the_reference_with_the_best_tour() {
    for (lab, golden) in [
        ("rmi-2122/C3-lab.xml", "golden/sim-outputs/C3-planning.out"),
        ("rmi-2122/C4-lab.xml", "golden/sim-outputs/C4-planning.out"),
    ] {
        let sim = new_sim(
            common::lab(lab),
            common::grid("rmi-2122/C3-grid.xml"),
            noiseless(),
            ScoringMode::Planning,
        );
        let mut sim = running(sim, 1);
        let files = sim.take_reference_files();
        assert_eq!(files.len(), 1, "{lab}");
        assert_eq!(files[0].0, "planning.out");
        assert_eq!(files[0].1, common::shared(golden), "{lab}");
    }
}

#[test]
fn log_records_exist_only_while_running_and_show_the_received_actions() {
    let mut sim = new_sim(
        room(),
        grid(&[(3.0, 5.0, 0.0)]),
        noiseless(),
        ScoringMode::Competitive,
    );
    assert_eq!(
        sim.register(&robot(RequestedId::Auto)),
        RegistrationOutcome::Robot(1)
    );
    cycle(&mut sim, &[]);
    assert!(sim.log_robots().is_none(), "no log record while stopped");
    sim.start();
    cycle(&mut sim, &[]);
    sim.begin_step();
    assert_eq!(sim.apply_actions(1, &motors(0.3, 0.1)), Ok(()));
    let records = sim.log_robots().expect("a record while running");
    let action = records[0].action.clone().expect("motors arrived");
    // Motors are logged clamped.
    assert_eq!(
        (action.left_motor, action.right_motor),
        (Some(0.15), Some(0.1))
    );
    assert_eq!(records[0].view.time, 0);
    sim.step();
    sim.begin_step();
    let visiting_only = Actions {
        visiting_led: Some(true),
        ..Actions::default()
    };
    assert_eq!(sim.apply_actions(1, &visiting_only), Ok(()));
    let records = sim.log_robots().expect("record");
    assert!(
        records[0].action.is_none(),
        "VisitingLed alone does not make an <Action>"
    );
    assert_eq!(
        sim.apply_actions(9, &visiting_only),
        Err(crate::ActionError::UnknownRobot(9))
    );
}

#[test]
fn returning_score_is_penalties_plus_the_shortest_path_ratio_and_fifteen_at_the_end() {
    let mut params = score_params();
    params.sim_time = 40;
    let mut sim = c1(ScoringMode::Competitive, params);
    let lab = sim.lab().clone();
    let visiting = Actions {
        visiting_led: Some(true),
        ..Actions::default()
    };
    // Visit targets 0, 1, 2 (the last one far from the start), then signal the return there.
    for t in &lab.targets {
        assert!(sim.place_robot(1, t.position.x, t.position.y, 0.0));
        cycle(&mut sim, &[(1, visiting.clone())]);
    }
    let returning = Actions {
        visiting_led: Some(false),
        returning_led: Some(true),
        ..Actions::default()
    };
    cycle(&mut sim, &[(1, returning)]);
    // penalties: 400 − 3·100 − 100 = 0; d = d₀, so ⌊100·(float)d/d₀⌋ is 100 (or 99 by the float).
    let (s, _, mask) = score(&sim);
    assert_eq!(mask, "111");
    assert!(s == 100 || s == 99, "score {s}");
    assert_eq!(sim.robot_outcomes()[0].state, RobotState::Returning);
    // Back at the start the ratio is 0.
    let start = common::grid("rmi-2122/C1-grid.xml").positions[0];
    assert!(sim.place_robot(1, start.x, start.y, 0.0));
    cycle(&mut sim, &[]);
    assert_eq!(score(&sim).0, 0);
    // Still RETURNING at Time = SimTime without EndLed: +15.
    while sim.time() < 40 {
        cycle(&mut sim, &[]);
    }
    assert_eq!(score(&sim).0, 15);
    assert_eq!(sim.state(), SimState::Finished);
}

#[test]
fn return_score_is_the_ratio_at_the_position_of_its_step_whoever_reads_it() {
    use crate::graph::{DistanceField, DistanceFieldCache};
    use ciberpath_proto::Point;
    let lab = common::lab("rmi-2122/C1-lab.xml");
    let start = common::grid("rmi-2122/C1-grid.xml").positions[0];
    let field = DistanceField::new(
        &lab,
        Point {
            x: start.x,
            y: start.y,
        },
    );
    let last = lab.targets[lab.targets.len() - 1].position;
    let d0 = field.distance(last);
    let expected = |at: Point| (f64::from(100.0f32 * field.distance(at) as f32) / d0) as u32;
    let cache = DistanceFieldCache::new();
    let mut sims: Vec<Simulator> = (0..3)
        .map(|k| {
            let mut sim = c1(ScoringMode::Competitive, score_params());
            if k > 0 {
                sim.share_distance_fields(cache.clone());
            }
            sim
        })
        .collect();
    let visiting = Actions {
        visiting_led: Some(true),
        ..Actions::default()
    };
    let returning = Actions {
        visiting_led: Some(false),
        returning_led: Some(true),
        ..Actions::default()
    };
    // Cell centres the disc can reach, closer to the start than the last target: some ways back.
    let cells = (0..14).flat_map(|i| (0..7).map(move |j| (i, j)));
    let along: Vec<Point> = cells
        .map(|(i, j)| Point {
            x: f64::from(2 * i + 1),
            y: f64::from(2 * j + 1),
        })
        .filter(|&at| {
            let d = field.distance(at);
            d > 0.05 * d0 && d < 0.95 * d0
        })
        .step_by(5)
        .take(6)
        .collect();
    assert!(along.len() >= 4, "{along:?}");
    for sim in &mut sims {
        for t in &lab.targets {
            assert!(sim.place_robot(1, t.position.x, t.position.y, 0.0));
            cycle(sim, &[(1, visiting.clone())]);
        }
        cycle(sim, &[(1, returning.clone())]);
        assert_eq!(sim.robot_outcomes()[0].state, RobotState::Returning);
        for &at in &along {
            assert!(sim.place_robot(1, at.x, at.y, 0.0));
            cycle(sim, &[]);
            // Moving the robot after the step does not change that step's score.
            assert!(sim.place_robot(1, start.x, start.y, 0.0));
            let want = i64::from(expected(at));
            assert!(want > 0 && want < 100, "a point on the way back: {want}");
            assert_eq!(score(sim).0, want, "score sensor at {at:?}");
            assert_eq!(sim.robot_views()[0].score, want, "viewer");
            assert_eq!(sim.robot_outcomes()[0].score, want, "outcome");
            assert!(sim.place_robot(1, at.x, at.y, 0.0));
        }
    }
    assert_eq!(cache.len(), 1, "the two sharing simulators built one field");
}

#[test]
fn registration_after_the_end_is_accepted_and_never_moves() {
    let mut params = noiseless();
    params.sim_time = 2;
    let mut sim = running(
        new_sim(
            room(),
            grid(&[(3.0, 5.0, 0.0), (3.0, 8.0, 0.0)]),
            params,
            ScoringMode::Competitive,
        ),
        1,
    );
    cycle(&mut sim, &[]);
    cycle(&mut sim, &[]);
    assert_eq!(sim.state(), SimState::Finished);
    assert_eq!(
        sim.register(&robot(RequestedId::Auto)),
        RegistrationOutcome::Robot(2)
    );
    for _ in 0..5 {
        cycle(&mut sim, &[(2, motors(0.15, 0.15))]);
    }
    assert_eq!(sim.true_pose(2), Some((3.0, 8.0, 0.0)));
    assert_eq!(sim.measures(2).map(|m| m.time), Some(2));
}

#[test]
fn control_end_led_leaves_only_the_penalties() {
    let mut sim = c1(ScoringMode::Control, score_params());
    assert!(sim.place_robot(1, 5.0, 11.0, 0.0));
    cycle(&mut sim, &[]);
    assert_eq!(score(&sim).0, 10);
    let end = Actions {
        end_led: Some(true),
        ..Actions::default()
    };
    cycle(&mut sim, &[(1, end)]);
    assert_eq!(score(&sim).0, 0, "lap points are lost with EndLed");
    assert_eq!(sim.robot_outcomes()[0].state, RobotState::Finished);
}
