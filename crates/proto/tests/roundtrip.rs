//! Round trips: for values the text can carry exactly (numbers with at most 5 significant
//! digits for `%g`, 6 decimals for `%f`, text without NUL or CR), `parse(to_xml(x)) == x` for every
//! message and file type.
use ciberpath_proto::{
    frame, reply_ok, Actions, Beacon, BeaconReading, BeaconValue, Buttons, GpsReading, Grid,
    GridPosition, HeardMessage, IrReading, Lab, Leds, Measures, Params, Point, Registration, Reply,
    ReplyParams, RequestedId, RobotBeaconRegistration, RobotRegistration, RobotState, RobotView,
    ScoreReport, Target, ViewCommand, Wall,
};
use proptest::prelude::*;

/// A number `%g` writes exactly: k / 10^e with |k| < 10^5.
fn g_exact() -> impl Strategy<Value = f64> {
    (-99_999i32..=99_999, 0i32..=4).prop_map(|(k, e)| f64::from(k) / 10f64.powi(e))
}

/// A number `%f` writes exactly.
fn f_exact() -> impl Strategy<Value = f64> {
    (0i64..=10_000_000).prop_map(|k| k as f64 / 1e6)
}

/// Text for attribute values, which survives XML: no control characters (NUL ends a datagram;
/// TAB, CR and LF are normalised to spaces in attributes), markup characters included.
fn attr_text() -> impl Strategy<Value = String> {
    "[a-zA-Z0-9 <>&'\"\\]\\[!?.,·é€-]{0,30}"
}

fn bools3() -> impl Strategy<Value = (bool, bool, bool)> {
    (any::<bool>(), any::<bool>(), any::<bool>())
}

fn measures() -> impl Strategy<Value = Measures> {
    let sensors = (
        any::<u32>(),
        proptest::option::of(any::<bool>()),
        proptest::option::of((-180i32..=180).prop_map(f64::from)),
        proptest::option::of(-1i32..8),
    );
    let ir = prop::collection::vec(
        (0u32..4, (-10i32..1000).prop_map(|k| f64::from(k) / 10.0))
            .prop_map(|(id, value)| IrReading { id, value }),
        0..5,
    );
    let beacons = prop::collection::vec(
        (
            0u32..6,
            proptest::option::of((-180i32..=180).prop_map(f64::from)),
        )
            .prop_map(|(id, deg)| BeaconReading {
                id,
                value: deg.map_or(BeaconValue::NotVisible, BeaconValue::Visible),
            }),
        0..4,
    );
    let gps = proptest::option::of(
        (g_exact(), g_exact(), proptest::option::of(g_exact()))
            .prop_map(|(x, y, dir)| GpsReading { x, y, dir }),
    );
    let messages = prop::collection::vec(
        (0..=i32::MAX as u32, "[a-z <>&\\]]{1,20}")
            .prop_map(|(from, text)| HeardMessage { from, text }),
        0..3,
    );
    let score = proptest::option::of(
        (
            any::<i32>(),
            any::<i32>(),
            any::<i32>(),
            any::<i32>(),
            any::<bool>(),
            "[01]{0,5}",
        )
            .prop_map(|(s, a, r, c, collision, mask)| ScoreReport {
                score: i64::from(s),
                arrival_time: i64::from(a),
                returning_time: i64::from(r),
                collisions: i64::from(c),
                collision,
                visited_mask: mask,
            }),
    );
    (
        sensors,
        ir,
        beacons,
        gps,
        messages,
        score,
        bools3(),
        any::<(bool, bool)>(),
    )
        .prop_map(
            |(
                (time, collision, compass, ground),
                ir,
                beacons,
                gps,
                messages,
                score,
                leds,
                buttons,
            )| {
                Measures {
                    time,
                    collision,
                    compass,
                    ground,
                    ir,
                    beacons,
                    gps,
                    messages,
                    score,
                    leds: Leds {
                        end: leds.0,
                        returning: leds.1,
                        visiting: leds.2,
                    },
                    buttons: Buttons {
                        start: buttons.0,
                        stop: buttons.1,
                    },
                }
            },
        )
}

fn actions() -> impl Strategy<Value = Actions> {
    let finite = any::<f64>().prop_filter("finite", |v| v.is_finite());
    let names = prop::sample::select(vec![
        "Collision",
        "Ground",
        "Compass",
        "IRSensor0",
        "IRSensor3",
        "GPS",
        "Beacon0",
        "Beacon12",
    ]);
    (
        proptest::option::of(finite.clone()),
        proptest::option::of(finite),
        proptest::option::of(any::<bool>()),
        proptest::option::of(any::<bool>()),
        proptest::option::of(any::<bool>()),
        prop::collection::vec(names.prop_map(str::to_string), 0..6),
        proptest::option::of("[a-zA-Z0-9 <>&\\]\\n]{1,120}"),
    )
        .prop_map(
            |(
                left_motor,
                right_motor,
                end_led,
                returning_led,
                visiting_led,
                sensor_requests,
                say,
            )| {
                Actions {
                    left_motor,
                    right_motor,
                    end_led,
                    returning_led,
                    visiting_led,
                    sensor_requests,
                    say,
                }
            },
        )
}

fn requested_id() -> impl Strategy<Value = RequestedId> {
    prop_oneof![
        Just(RequestedId::Auto),
        (1u32..).prop_map(RequestedId::Slot),
        "[a-z.+-][a-z0-9.]{0,5}".prop_map(RequestedId::Invalid),
    ]
}

fn registration() -> impl Strategy<Value = Registration> {
    let name = || proptest::option::of(attr_text());
    let angles = prop::collection::vec(
        (0u32..8, (-1800i32..=1800).prop_map(|k| f64::from(k) / 10.0)),
        0..5,
    );
    prop_oneof![
        (requested_id(), name(), angles).prop_map(|(id, name, ir_angles)| {
            Registration::Robot(RobotRegistration {
                id,
                name,
                ir_angles,
            })
        }),
        (requested_id(), name(), g_exact()).prop_map(|(id, name, height)| {
            Registration::RobotBeacon(RobotBeaconRegistration { id, name, height })
        }),
        Just(Registration::View),
        Just(Registration::Panel),
    ]
}

fn robot_view() -> impl Strategy<Value = RobotView> {
    (
        // Ids print with %d, like the original: above i32::MAX they would come back negative.
        (attr_text(), 0..=i32::MAX as u32, any::<u32>()),
        (any::<u32>(), any::<u32>(), any::<u32>(), any::<u32>()),
        (
            any::<bool>(),
            "[01]{0,6}",
            prop::sample::select(RobotState::ALL.to_vec()),
        ),
        (g_exact(), g_exact(), g_exact()),
    )
        .prop_map(
            |(
                (name, id, time),
                (score, arrival, returning, collisions),
                (collision, mask, state),
                (x, y, dir),
            )| {
                RobotView {
                    name,
                    id,
                    time,
                    score: i64::from(score),
                    arrival_time: i64::from(arrival),
                    returning_time: i64::from(returning),
                    collisions: i64::from(collisions),
                    collision,
                    visited_mask: mask,
                    state,
                    x,
                    y,
                    dir_deg: dir,
                }
            },
        )
}

fn lab() -> impl Strategy<Value = Lab> {
    let point = || (g_exact(), g_exact()).prop_map(|(x, y)| Point { x, y });
    // Axis-aligned rectangles in counter-clockwise order: kept as they are.
    let wall =
        (0i32..500, 0i32..500, 1i32..300, 1i32..300, 0i32..100).prop_map(|(x, y, w, h, height)| {
            let tenths = |k: i32| f64::from(k) / 10.0;
            let (x0, y0, x1, y1) = (tenths(x), tenths(y), tenths(x + w), tenths(y + h));
            let height = f64::from(height);
            Wall {
                height,
                corners: vec![
                    Point { x: x0, y: y0 },
                    Point { x: x1, y: y0 },
                    Point { x: x1, y: y1 },
                    Point { x: x0, y: y1 },
                ],
            }
        });
    (
        attr_text(),
        g_exact(),
        g_exact(),
        prop::collection::vec(
            (point(), g_exact()).prop_map(|(position, height)| Beacon { position, height }),
            0..4,
        ),
        prop::collection::vec(
            (point(), g_exact()).prop_map(|(position, radius)| Target { position, radius }),
            0..4,
        ),
        prop::collection::vec(wall, 0..6),
    )
        .prop_map(|(name, width, height, beacons, targets, walls)| Lab {
            name,
            width,
            height,
            beacons,
            targets,
            walls,
        })
}

fn params() -> impl Strategy<Value = Params> {
    let noises = (
        g_exact(),
        g_exact(),
        g_exact(),
        g_exact(),
        g_exact(),
        g_exact(),
    );
    let flags = (any::<[bool; 4]>(), any::<[bool; 5]>(), any::<bool>());
    let counts = (
        any::<[u32; 3]>(),
        0i32..=i32::MAX,
        any::<[u32; 5]>(),
        any::<[i32; 6]>(),
    );
    let paths = (
        proptest::option::of("[a-zA-Z0-9./_-]{1,30}"),
        proptest::option::of("[a-zA-Z0-9./_-]{1,30}"),
    );
    (noises, flags, counts, f_exact(), paths).prop_map(
        |(
            n,
            (sensors, requestable, show_actions),
            (times, requests, latencies, scores),
            aperture,
            (lab, grid),
        )| {
            Params {
                sim_time: times[0],
                cycle_time: times[1],
                key_time: times[2],
                compass_noise: n.0,
                beacon_noise: n.1,
                obstacle_noise: n.2,
                motors_noise: n.3,
                gps: sensors[0],
                gps_lin_noise: n.4,
                gps_dir_noise: n.5,
                beacon_sensor: sensors[1],
                compass_sensor: sensors[2],
                score_sensor: sensors[3],
                show_actions,
                n_requests_per_cycle: requests,
                obstacle_requestable: requestable[0],
                beacon_requestable: requestable[1],
                compass_requestable: requestable[2],
                ground_requestable: requestable[3],
                collision_requestable: requestable[4],
                // Latencies print with %d: values above i32::MAX would come back negative.
                obstacle_latency: latencies[0] / 2,
                beacon_latency: latencies[1] / 2,
                compass_latency: latencies[2] / 2,
                ground_latency: latencies[3] / 2,
                collision_latency: latencies[4] / 2,
                beacon_aperture: aperture,
                return_time_penalty: scores[0],
                arrival_time_penalty: scores[1],
                collision_wall_penalty: scores[2],
                collision_robot_penalty: scores[3],
                target_reward: scores[4],
                home_reward: scores[5],
                lab,
                grid,
                // Never written (upstream-2026.md §5): what a reader gets back is the default.
                line_sensor_true_prob: Params::default().line_sensor_true_prob,
            }
        },
    )
}

proptest! {
    #[test]
    fn measures_round_trip(m in measures()) {
        prop_assert_eq!(Measures::parse(&frame(&m.to_xml())), Ok(m));
    }

    #[test]
    fn actions_round_trip(a in actions()) {
        prop_assert_eq!(Actions::parse(&frame(&a.to_xml())), Ok(a));
    }

    #[test]
    fn registration_round_trip(r in registration()) {
        prop_assert_eq!(Registration::parse(r.to_xml().as_bytes()), Ok(r));
    }

    #[test]
    fn view_command_round_trip(id in any::<u32>(), which in 0usize..5) {
        let c = [ViewCommand::Start, ViewCommand::Stop, ViewCommand::LabReq, ViewCommand::GridReq,
            ViewCommand::RemoveRobot(id)][which];
        prop_assert_eq!(ViewCommand::parse(&frame(&c.to_xml())), Ok(c));
    }

    #[test]
    fn robot_view_round_trip(v in robot_view()) {
        prop_assert_eq!(RobotView::parse(v.to_xml().as_bytes()), Ok(v));
    }

    #[test]
    fn lab_round_trip(lab in lab()) {
        let (back, warnings) = Lab::parse_with_warnings(&lab.to_xml(), "dump").expect("valid");
        prop_assert!(warnings.is_empty());
        prop_assert_eq!(back, lab);
    }

    #[test]
    fn grid_round_trip(positions in prop::collection::vec((g_exact(), g_exact(), g_exact()), 0..6)) {
        let grid = Grid {
            positions: positions
                .into_iter()
                .map(|(x, y, dir_deg)| GridPosition { x, y, dir_deg })
                .collect(),
        };
        prop_assert_eq!(Grid::parse(&grid.to_xml(), "dump"), Ok(grid));
    }

    #[test]
    fn reply_round_trip(p in params(), n in any::<u32>().prop_map(|n| n / 2)) {
        let reply = Reply::parse(&frame(&reply_ok(&p, n as usize)));
        prop_assert_eq!(reply, Ok(Reply::Ok(ReplyParams { params: p, n_beacons: n })));
    }

    /// A Reply's `<Parameters>` read as a file: everything comes back except what files do not
    /// carry (ShowActions, and the collision latency, spelled `CollisionLatency` there).
    #[test]
    fn params_text_read_as_a_file(p in params()) {
        let back = Params::default().parse_over(&p.to_xml(1), "p.xml").expect("valid");
        let expected = Params {
            show_actions: true,
            collision_latency: 0,
            ..p
        };
        prop_assert_eq!(back, expected);
    }
}
