//! The messages our writers produce equal the bytes captured from the original simulator
//! (`golden/sim-outputs/probe1-C1-registration-cycle.txt`, `protocol.md` §1.9 and §2.1), and every
//! captured datagram is read and rewritten to the same bytes.
mod common;

use ciberpath_proto::{
    frame, reply_ok, BeaconReading, BeaconValue, Buttons, GpsReading, HeardMessage, IrReading,
    Leds, Measures, Params, Registration, Reply, RequestedId, RobotRegistration, RobotState,
    RobotView, ScoreReport, REPLY_REFUSED,
};
use common::{probe, probe_section, python_bytes, shared_text, show};

/// C1 as `startC1` runs it: the config file, then `--lab`/`--grid` with relative paths.
fn c1_params() -> Params {
    let mut params = Params::default()
        .parse_over(&shared_text("labs/rmi-2122/C1-config.xml"), "C1-config.xml")
        .expect("valid");
    params.lab = Some("../Labs/rmi-2122/C1-lab.xml".into());
    params.grid = Some("../Labs/rmi-2122/C1-grid.xml".into());
    params
}

fn ir(values: [f64; 4]) -> Vec<IrReading> {
    (0u32..)
        .zip(values)
        .map(|(id, value)| IrReading { id, value })
        .collect()
}

#[test]
fn c1_reply_is_the_captured_815_bytes() {
    let ours = frame(&reply_ok(&c1_params(), 3));
    let theirs = probe_section("ROBOT-REPLY");
    assert_eq!(show(&ours), show(&theirs));
    assert_eq!(ours, theirs);
    assert_eq!(ours.len(), 815);
    // Viewers get the same Reply.
    assert_eq!(probe_section("VIEW-REPLY"), theirs);
    // Without the two paths it is 741 bytes (protocol.md §1.2).
    let mut no_paths = c1_params();
    no_paths.lab = None;
    no_paths.grid = None;
    assert_eq!(frame(&reply_ok(&no_paths, 3)).len(), 741);
}

#[test]
fn the_captured_reply_reads_back() {
    let Ok(Reply::Ok(reply)) = Reply::parse(&probe_section("ROBOT-REPLY")) else {
        panic!("an Ok reply");
    };
    assert_eq!(reply.n_beacons, 3);
    let mut expected = c1_params();
    expected.beacon_aperture = "3.141593".parse().expect("number"); // %f in the Reply
    assert_eq!(reply.params, expected);
}

#[test]
fn refusals_are_the_captured_bytes() {
    for section in ["DUP-REPLY", "ID7-REPLY", "AUTO-REPLY"] {
        assert_eq!(frame(REPLY_REFUSED), probe_section(section), "{section}");
        assert_eq!(Reply::parse(&probe_section(section)), Ok(Reply::Refused));
    }
}

#[test]
fn the_captured_registration_parses() {
    assert_eq!(
        Registration::parse(&probe_section("ROBOT-REG-SENT")),
        Ok(Registration::Robot(RobotRegistration {
            id: RequestedId::Slot(1),
            name: Some("pClient1".into()),
            ir_angles: vec![(0, 0.0), (1, 60.0), (2, -60.0), (3, 180.0)],
        }))
    );
}

#[test]
fn c1_first_measures_built_from_values() {
    let m = Measures {
        time: 0,
        collision: Some(false),
        compass: None,
        ground: Some(0),
        ir: ir([0.5, 1.9, 2.2, 0.6]),
        buttons: Buttons {
            start: false,
            stop: true,
        },
        ..Measures::default()
    };
    assert_eq!(frame(&m.to_xml()), probe_section("MEASURES-1"));
}

#[test]
fn say_sample_built_from_values() {
    let m = Measures {
        time: 6,
        collision: Some(false),
        ground: Some(-1),
        ir: ir([0.6, 2.1, 2.2, 0.6]),
        messages: vec![HeardMessage {
            from: 1,
            text: "hello".into(),
        }],
        buttons: Buttons {
            start: true,
            stop: false,
        },
        ..Measures::default()
    };
    assert_eq!(frame(&m.to_xml()), probe_section("MEAS-say-0"));
}

#[test]
fn all_sensors_sample_of_section_1_9() {
    let theirs = python_bytes(
        r#"b'<Measures Time="3">\n\t<Sensors Collision="No" Compass="-2" Ground="0">\n\t\t<IRSensor Id="0" Value="0.7"/>\n\t\t<IRSensor Id="1" Value="2.1"/>\n\t\t<IRSensor Id="2" Value="2.3"/>\n\t\t<IRSensor Id="3" Value="0.6"/>\n\t\t<BeaconSensor Id="0" Value="-177"/>\n\t\t<BeaconSensor Id="1" Value="NotVisible"/>\n\t\t<BeaconSensor Id="2" Value="NotVisible"/>\n\t\t<GPS X="843.5" Y="405.4" />\n\t\t<Score Score="400" ArrivalTime="3" ReturningTime="0" Collisions="0" Collision="False" VisitedMask="000" />\n\t</Sensors>\n\t<Leds EndLed="Off" ReturningLed="Off" VisitingLed="Off"/>\n\t<Buttons Start="On" Stop="Off"/>\n</Measures>\n\x00'"#,
    );
    let m = Measures {
        time: 3,
        collision: Some(false),
        compass: Some(-2.0),
        ground: Some(0),
        ir: ir([0.7, 2.1, 2.3, 0.6]),
        beacons: vec![
            BeaconReading {
                id: 0,
                value: BeaconValue::Visible(-177.0),
            },
            BeaconReading {
                id: 1,
                value: BeaconValue::NotVisible,
            },
            BeaconReading {
                id: 2,
                value: BeaconValue::NotVisible,
            },
        ],
        gps: Some(GpsReading {
            x: 843.5,
            y: 405.4,
            dir: None,
        }),
        line: None,
        messages: vec![],
        score: Some(ScoreReport {
            score: 400,
            arrival_time: 3,
            returning_time: 0,
            collisions: 0,
            collision: false,
            visited_mask: "000".into(),
        }),
        leds: Leds::default(),
        buttons: Buttons {
            start: true,
            stop: false,
        },
    };
    assert_eq!(show(&frame(&m.to_xml())), show(&theirs));
    assert_eq!(frame(&m.to_xml()), theirs);
    assert_eq!(Measures::parse(&theirs), Ok(m));
}

#[test]
fn requestable_nothing_sample_of_section_1_9() {
    let theirs = python_bytes(
        r#"b'<Measures Time="0">\n\t<Sensors>\n\t</Sensors>\n\t<Leds EndLed="Off" ReturningLed="Off" VisitingLed="Off"/>\n\t<Buttons Start="Off" Stop="On"/>\n</Measures>\n\x00'"#,
    );
    let m = Measures {
        buttons: Buttons {
            start: false,
            stop: true,
        },
        ..Measures::default()
    };
    assert_eq!(frame(&m.to_xml()), theirs);
}

#[test]
fn every_captured_measures_reads_and_rewrites_to_the_same_bytes() {
    let mut count = 0;
    for (name, bytes) in probe() {
        if !name.starts_with("MEAS") {
            continue;
        }
        let m = Measures::parse(&bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(show(&frame(&m.to_xml())), show(&bytes), "{name}");
        count += 1;
    }
    assert_eq!(count, 16);
}

#[test]
fn the_led_is_echoed() {
    let m = Measures::parse(&probe_section("MEAS-led-0")).expect("valid");
    assert_eq!(
        m.leds,
        Leds {
            end: false,
            returning: false,
            visiting: true
        }
    );
}

#[test]
fn viewer_updates_built_from_values() {
    let first = RobotView {
        name: "pClient1".into(),
        id: 1,
        time: 0,
        score: 0,
        arrival_time: 0,
        returning_time: 0,
        collisions: 0,
        collision: false,
        visited_mask: "000".into(),
        state: RobotState::Stopped,
        x: 3.0,
        y: 11.0,
        dir_deg: 0.0,
    };
    assert_eq!(frame(&first.to_xml()), probe_section("VIEW-ROBOT"));
    let last = RobotView {
        time: 10,
        state: RobotState::Running,
        x: 3.78146,
        y: 10.9952,
        dir_deg: -0.965477,
        ..first
    };
    assert_eq!(frame(&last.to_xml()), probe_section("VIEW-ROBOT-LAST"));
    for section in ["VIEW-ROBOT", "VIEW-ROBOT-LAST"] {
        let bytes = probe_section(section);
        let view = RobotView::parse(&bytes).expect("valid");
        assert_eq!(frame(&view.to_xml()), bytes, "{section}");
    }
}

#[test]
fn the_qt_viewer_registration() {
    assert_eq!(frame(&Registration::View.to_xml()), b"<View/>\n\0".to_vec());
    assert_eq!(Registration::parse(b"<View/>\n\0"), Ok(Registration::View));
}
