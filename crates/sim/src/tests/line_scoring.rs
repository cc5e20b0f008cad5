//! The line scores of modes 4–7 (`upstream-2026.md` §8.1, §8.4, §8.5, §8.8) cycle by cycle, with
//! the robot put at chosen poses on hand-made line labs: the loop points in order, −10 per cycle
//! off the loop, the tight-curve rule of mode 7, +10 per cycle off the lines in modes 5 and 6,
//! EndLed, and the reference files written at the start.
use super::common;
use crate::challenge_outputs::{
    line_loop_2022, line_loop_2023, line_mapping_out, line_planning_out,
};
use crate::test_labs::{line, p, with_beacons};
use crate::{RegistrationOutcome, ScoringMode, SimOptions, SimState, Simulator};
use ciberpath_proto::{
    Actions, Compat, Grid, GridPosition, Lab, Params, Point, Registration, RequestedId,
    RobotRegistration, RobotState, Wall,
};

fn lab(walls: Vec<Wall>) -> Lab {
    Lab {
        name: "lines".into(),
        width: 16.0,
        height: 16.0,
        beacons: vec![],
        targets: vec![],
        walls,
    }
}

/// A robot registered at `start`, the run started: Time 0, RUNNING, the reference made. No
/// noise, the score sensor on, no collision penalty.
fn running(lab: Lab, start: Point, scoring: ScoringMode) -> Simulator {
    let grid = Grid {
        positions: vec![GridPosition {
            x: start.x,
            y: start.y,
            dir_deg: 0.0,
        }],
    };
    let mut params = crate::noiseless(Params::default());
    params.collision_wall_penalty = 0;
    running_with(lab, grid, params, scoring)
}

/// Robot 1 registered on `grid`, the run started, with `params` (the score sensor forced on).
fn running_with(lab: Lab, grid: Grid, mut params: Params, scoring: ScoringMode) -> Simulator {
    params.score_sensor = true;
    let options = SimOptions {
        scoring,
        ..SimOptions::default()
    };
    let mut sim = Simulator::new(lab, grid, params, options).unwrap_or_else(|e| panic!("{e}"));
    let robot = Registration::Robot(RobotRegistration {
        id: RequestedId::Slot(1),
        name: Some("r".into()),
        ir_angles: vec![],
    });
    assert_eq!(sim.register(&robot), RegistrationOutcome::Robot(1));
    sim.step();
    sim.start();
    sim.step();
    assert_eq!(sim.state(), SimState::Running);
    sim
}

/// One cycle with the robot put at `at` (standing still), EndLed as given; the score after it.
fn score_at(sim: &mut Simulator, at: Point, end: bool) -> i64 {
    sim.begin_step();
    let actions = Actions {
        left_motor: Some(0.0),
        right_motor: Some(0.0),
        end_led: Some(end),
        ..Actions::default()
    };
    assert_eq!(sim.apply_actions(1, &actions), Ok(()));
    assert!(sim.place_robot(1, at.x, at.y, 0.0));
    sim.step();
    sim.measures(1)
        .and_then(|m| m.score)
        .expect("score sensor")
        .score
}

/// The square of lines (2,2)–(6,2)–(6,6)–(2,6).
fn square() -> Lab {
    lab(vec![
        line(p(2.0, 2.0), p(6.0, 2.0)),
        line(p(6.0, 2.0), p(6.0, 6.0)),
        line(p(6.0, 6.0), p(2.0, 6.0)),
        line(p(2.0, 6.0), p(2.0, 2.0)),
    ])
}

#[test]
fn mode_4_scores_loop_cells_in_order_and_minus_10_per_cycle_off_the_loop() {
    let start = p(2.0, 2.0);
    let path = line_loop_2022(&square(), start).expect("a loop");
    let mut sim = running(square(), start, ScoringMode::LineControl2022);
    // The next cell is path[1]: being on the start cell (a loop cell) scores nothing.
    assert_eq!(score_at(&mut sim, p(2.0, 2.0), false), 0);
    // Cells in order, anywhere within the cell's ±0.5: +10 each.
    assert_eq!(score_at(&mut sim, p(3.4, 1.6), false), 10);
    assert_eq!(score_at(&mut sim, p(3.6, 2.0), false), 20);
    // A loop cell out of order: nothing.
    assert_eq!(score_at(&mut sim, p(6.0, 5.0), false), 20);
    // Off every loop cell, the square's middle: −10 per cycle.
    assert_eq!(score_at(&mut sim, p(4.0, 4.0), false), 10);
    assert_eq!(score_at(&mut sim, p(4.0, 4.0), false), 0);
    assert_eq!(score_at(&mut sim, p(4.0, 4.0), false), -10);
    // Round the whole loop from path[3] on: +10 per cell, and the start cell closes the lap.
    for (k, &(x, y)) in path.iter().enumerate().skip(3) {
        let got = score_at(&mut sim, p(f64::from(x), f64::from(y)), false);
        assert_eq!(got, -10 + 10 * (k as i64 - 2), "cell {k} {:?}", (x, y));
    }
    let lap = -10 + 10 * (path.len() as i64 - 3);
    assert_eq!(score_at(&mut sim, start, false), lap + 10);
    assert_eq!(score_at(&mut sim, p(3.0, 2.0), false), lap + 20);
    // EndLed: the penalties only (none here), and the robot finishes.
    assert_eq!(score_at(&mut sim, p(4.0, 2.0), true), 0);
    assert_eq!(sim.robot(1).map(|r| r.state), Some(RobotState::Finished));
}

/// The triangle (2,2)–(6,2)–(4,4): a 135° turn at (6,2) and at the start (2,2).
fn triangle() -> Lab {
    lab(vec![
        line(p(2.0, 2.0), p(6.0, 2.0)),
        line(p(6.0, 2.0), p(4.0, 4.0)),
        line(p(4.0, 4.0), p(2.0, 2.0)),
    ])
}

/// A node of the mode-7 loop (doubled coordinates) in lab units.
fn node(n: (i32, i32)) -> Point {
    p(f64::from(n.0) / 2.0, f64::from(n.1) / 2.0)
}

#[test]
fn mode_7_loop_of_the_triangle_has_two_tight_curves() {
    let path = line_loop_2023(&triangle(), p(2.0, 2.0)).expect("a loop");
    let mut expected = vec![(4, 4)];
    expected.extend((5..=12).map(|x| (x, 4)));
    expected.extend([(11, 5), (10, 6), (9, 7), (8, 8), (7, 7), (6, 6), (5, 5)]);
    assert_eq!(path, expected);
}

#[test]
fn mode_7_tight_curve_may_be_cut_but_an_ordinary_node_may_not() {
    let start = p(2.0, 2.0);
    let path = line_loop_2023(&triangle(), start).expect("a loop");
    let mut sim = running(triangle(), start, ScoringMode::LineControl2023);
    // Along the bottom to path[7], +10 per half unit.
    for (k, &n) in path.iter().enumerate().take(8).skip(1) {
        assert_eq!(score_at(&mut sim, node(n), false), 10 * k as i64);
    }
    // path[8] = (6,2) is the tight 135° corner: path[7] and path[9] are 1 apart (L1, doubled).
    // Near path[9] and not near path[8] (exactly 0.5 away on x): +10, and path[10] is next.
    assert_eq!(path[8], (12, 4));
    assert_eq!(score_at(&mut sim, node(path[9]), false), 80);
    assert_eq!(score_at(&mut sim, node(path[10]), false), 90);
    assert_eq!(score_at(&mut sim, node(path[11]), false), 100);
    // path[12] = (4,4) turns by 90°: its neighbours are 2 apart, so skipping it scores nothing,
    // though path[13] is a loop node (no −10 either).
    assert_eq!(path[12], (8, 8));
    assert_eq!(score_at(&mut sim, node(path[13]), false), 100);
    assert_eq!(score_at(&mut sim, node(path[12]), false), 110);
    // Within 0.5 per axis of a node counts as near it: (3.26, 3.26) is near path[13] (7,7).
    assert_eq!(score_at(&mut sim, p(3.26, 3.26), false), 120);
    // Near no node at all: −10 per cycle.
    assert_eq!(score_at(&mut sim, p(4.0, 7.0), false), 110);
    assert_eq!(score_at(&mut sim, p(4.0, 7.0), false), 100);
    // path[14], then path[15], then the start node path[0] — also a tight curve (path[15] and
    // path[1] are 1 apart), so from path[15] the robot may go straight to path[1]: next wraps.
    assert_eq!(score_at(&mut sim, node(path[14]), false), 110);
    assert_eq!(score_at(&mut sim, node(path[15]), false), 120);
    assert_eq!(score_at(&mut sim, node(path[1]), false), 130);
    assert_eq!(score_at(&mut sim, node(path[2]), false), 140);
    assert_eq!(score_at(&mut sim, node(path[3]), true), 0);
}

/// Lines of the square, beacons (and targets) at two of its corners.
fn mapped_square() -> Lab {
    with_beacons(square(), &[(2.0, 2.0), (6.0, 6.0)])
}

#[test]
fn modes_5_and_6_add_10_per_cycle_more_than_half_a_unit_from_every_line() {
    for scoring in [ScoringMode::LineMapping, ScoringMode::LinePlanning] {
        let mut sim = running(mapped_square(), p(2.0, 2.0), scoring);
        // On a line, and 0.5 from its outline (0.6 from its middle): nothing.
        assert_eq!(score_at(&mut sim, p(4.0, 2.0), false), 0, "{scoring}");
        assert_eq!(score_at(&mut sim, p(4.0, 2.6), false), 0, "{scoring}");
        // More than 0.5 from every outline: +10 per cycle.
        assert_eq!(score_at(&mut sim, p(4.0, 2.61), false), 10, "{scoring}");
        assert_eq!(score_at(&mut sim, p(4.0, 4.0), false), 20, "{scoring}");
        // Within 0.5 of the border counts as on a line.
        assert_eq!(score_at(&mut sim, p(10.0, 0.4), false), 20, "{scoring}");
        assert_eq!(score_at(&mut sim, p(10.0, 1.0), false), 30, "{scoring}");
        // EndLed: the penalties, which are the score here.
        assert_eq!(score_at(&mut sim, p(10.0, 1.0), true), 40, "{scoring}");
        assert_eq!(sim.robot(1).map(|r| r.state), Some(RobotState::Finished));
    }
}

#[test]
fn modes_5_and_6_write_their_line_reference_at_the_start() {
    let start = p(2.0, 2.0);
    let mut sim = running(mapped_square(), start, ScoringMode::LineMapping);
    let map = line_mapping_out(&mapped_square(), start).expect("a map");
    assert_eq!(
        sim.take_reference_files(),
        vec![("mapping.out".to_string(), map)]
    );
    let mut sim = running(mapped_square(), start, ScoringMode::LinePlanning);
    let plan = line_planning_out(&mapped_square(), start).expect("a plan");
    assert!(plan.ends_with("\n 0 1 0\n16.000000\n"), "{plan}");
    assert_eq!(
        sim.take_reference_files(),
        vec![("planning.out".to_string(), plan)]
    );
    // Modes 4 and 7 write nothing.
    for scoring in [ScoringMode::LineControl2022, ScoringMode::LineControl2023] {
        let mut sim = running(square(), start, scoring);
        assert!(sim.take_reference_files().is_empty());
    }
}

#[test]
fn line_modes_refuse_labs_without_their_reference() {
    let grid = Grid {
        positions: vec![GridPosition {
            x: 3.0,
            y: 3.0,
            dir_deg: 0.0,
        }],
    };
    let new = |scoring| {
        let options = SimOptions {
            scoring,
            ..SimOptions::default()
        };
        Simulator::new(square(), grid.clone(), Params::default(), options)
            .err()
            .map(|e| e.to_string())
    };
    // (3,3) is off the lines: the loops' walks dead-end.
    let dead_end = Some(
        "grid position 1: Lab has no Loop! Does not fit for this challenge! (dead end at (4, 3))"
            .to_string(),
    );
    assert_eq!(new(ScoringMode::LineControl2022), dead_end);
    assert!(new(ScoringMode::LineControl2023).is_some_and(|e| e.contains("no Loop")));
    // A beacon off the nodes.
    let mut l = mapped_square();
    l.beacons[1].position = p(5.0, 6.0);
    let options = SimOptions {
        scoring: ScoringMode::LinePlanning,
        ..SimOptions::default()
    };
    let err = Simulator::new(l, grid.clone(), Params::default(), options).err();
    assert_eq!(
        err.map(|e| e.to_string()),
        Some(
            "grid position 1: line map: beacon 1 at (5, 6) is not at a node of the line graph"
                .into()
        )
    );
}

/// The scores of a straight drive at (0.1, 0.1) for `cycles` cycles, noise off, on the official
/// lab and config of `challenge` (e.g. "rmi-2223/C1") read at 2026; index t is the score after
/// Time t. The drive never collides (lines are not obstacles).
fn straight_drive(challenge: &str, scoring: ScoringMode, cycles: usize) -> Vec<i64> {
    let path = format!("{challenge}-lab.xml");
    let text = common::shared(&format!("labs/{path}"));
    let lab = Lab::parse_at(&text, &path, Compat::V2026).unwrap_or_else(|e| panic!("{e}"));
    let grid = common::grid(&format!("{challenge}-grid.xml"));
    let params = crate::noiseless(common::params(&format!("{challenge}-config.xml")));
    let mut sim = running_with(lab, grid, params, scoring);
    let go = Actions {
        left_motor: Some(0.1),
        right_motor: Some(0.1),
        ..Actions::default()
    };
    let mut scores = vec![0];
    for _ in 0..cycles {
        sim.begin_step();
        assert_eq!(sim.apply_actions(1, &go), Ok(()));
        sim.step();
        let score = sim.measures(1).and_then(|m| m.score).expect("score sensor");
        assert_eq!(score.collisions, 0, "the lines are not obstacles");
        scores.push(score.score);
    }
    scores
}

#[test]
fn rmi_2223_c1_straight_drive_scores_50_then_0_then_minus_50() {
    // The spec's verified run (`upstream-2026.md` §8.4): straight at (0.1, 0.1) from (5,10),
    // here with the noise off.
    let scores = straight_drive("rmi-2223/C1", ScoringMode::LineControl2022, 70);
    // +10 per cell along the line (cells 6..10, entered at x ≥ 5.5, 6.5, …), none lost.
    assert_eq!(scores[50], 50);
    assert!(scores[..=55].windows(2).all(|w| w[1] >= w[0]), "{scores:?}");
    // The line turns up at x = 10; from x ≥ 10.5 (cell 11, no loop cell) −10 per cycle.
    assert_eq!(scores[55], 50);
    assert_eq!(scores[60], 0);
    assert_eq!(scores[65], -50);
}

#[test]
fn rmi_2223_c2_straight_drive_scores_20_60_80_at_times_48_52_56() {
    // The spec's verified run of mode 5 (`upstream-2026.md` §8.5), from (4,10): on the line
    // y = 10 up to x = 8 and within 0.5 of the vertical at x = 8 (right edge 8.1) until
    // x > 8.6; then +10 per cycle until the vertical at x = 10 (left edge 9.9) is within 0.5.
    let scores = straight_drive("rmi-2223/C2", ScoringMode::LineMapping, 60);
    assert!(scores[..=46].iter().all(|&s| s == 0), "{scores:?}");
    assert_eq!(
        (scores[48], scores[52], scores[56]),
        (20, 60, 80),
        "{scores:?}"
    );
}

#[test]
fn line_modes_are_refused_at_compat_2022_and_the_maze_modes_are_not() {
    let grid = Grid {
        positions: vec![GridPosition {
            x: 2.0,
            y: 2.0,
            dir_deg: 0.0,
        }],
    };
    // Modes 1 and 3 are left out: their maze references (a loop of cells, beacons on cell
    // centres) do not fit this line lab, which is not what this test is about.
    let without_maze_references = ScoringMode::ALL
        .into_iter()
        .filter(|&m| !matches!(m, ScoringMode::Control | ScoringMode::Planning));
    for scoring in without_maze_references {
        let at = |compat| {
            let options = SimOptions {
                scoring,
                compat,
                ..SimOptions::default()
            };
            Simulator::new(mapped_square(), grid.clone(), Params::default(), options)
                .err()
                .map(|e| e.to_string())
        };
        assert_eq!(at(Compat::V2026), None, "{scoring} at 2026");
        let expected = (scoring.number() >= 4).then(|| {
            format!(
                "scoring {scoring} exists only from --compat 2026 on (the line challenges); it \
                 cannot run at --compat 2022"
            )
        });
        assert_eq!(at(Compat::V2022), expected, "{scoring} at 2022");
    }
    assert_eq!(
        ScoringMode::ALL.map(ScoringMode::number),
        [0, 1, 2, 3, 4, 5, 6, 7]
    );
    assert_eq!(
        ScoringMode::from_number(7),
        Some(ScoringMode::LineControl2023)
    );
    assert_eq!(ScoringMode::from_number(8), None);
    assert_eq!(
        ScoringMode::LineControl2022.to_string(),
        "4 (LineControl2022)"
    );
}
