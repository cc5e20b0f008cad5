//! The log writers reproduce the original's `--log` file
//! (`golden/sim-outputs/sample-log-C1-allsensors.log`, `protocol.md` §3.5) from values: the header
//! from the C1 files and the all-sensors parameters, and LogInfo blocks from constructed robots.
mod common;

use ciberpath_proto::log::{log_header, log_info, LOG_FOOTER};
use ciberpath_proto::{
    Actions, BeaconReading, BeaconValue, Buttons, GpsReading, Grid, IrReading, Lab, Leds, LogRobot,
    Measures, Params, RobotState, RobotView,
};
use common::{shared_bytes, shared_text};

fn sample() -> String {
    shared_text("golden/sim-outputs/sample-log-C1-allsensors.log")
}

/// The `<LogInfo Time="t">` … `</LogInfo>\n` block of the sample.
fn sample_block(time: u32) -> String {
    let text = sample();
    let start_tag = format!("<LogInfo Time=\"{time}\">\n");
    let start = text.find(&start_tag).expect("block in sample");
    let end = start + text[start..].find("</LogInfo>\n").expect("block end") + "</LogInfo>\n".len();
    text[start..end].to_string()
}

/// The run's parameters: C1-config, then the sample's overrides (every sensor on, 25 cycles of
/// 20 ms) and the relative lab/grid paths of `startC1`, each parsed over the previous.
fn all_sensors_params() -> Params {
    let c1 = Params::default()
        .parse_over(&shared_text("labs/rmi-2122/C1-config.xml"), "C1-config.xml")
        .expect("valid");
    c1.parse_over(
        "<Parameters SimTime=\"25\" CycleTime=\"20\" GPS=\"On\" BeaconSensor=\"On\" \
         CompassSensor=\"On\" ScoreSensor=\"On\" Lab=\"../Labs/rmi-2122/C1-lab.xml\" \
         Grid=\"../Labs/rmi-2122/C1-grid.xml\"/>",
        "all-sensors overrides",
    )
    .expect("valid")
}

fn beacons(first: f64) -> Vec<BeaconReading> {
    vec![
        BeaconReading {
            id: 0,
            value: BeaconValue::Visible(first),
        },
        BeaconReading {
            id: 1,
            value: BeaconValue::NotVisible,
        },
        BeaconReading {
            id: 2,
            value: BeaconValue::NotVisible,
        },
    ]
}

fn ir(values: [f64; 4]) -> Vec<IrReading> {
    (0u32..)
        .zip(values)
        .map(|(id, value)| IrReading { id, value })
        .collect()
}

#[test]
fn header_is_regenerated_from_the_c1_files() {
    let lab =
        Lab::parse_bytes(&shared_bytes("labs/rmi-2122/C1-lab.xml"), "C1-lab.xml").expect("lab");
    let grid = Grid::parse(&shared_text("labs/rmi-2122/C1-grid.xml"), "C1-grid.xml").expect("grid");
    let header = log_header(
        "Sun Dec 13 07:30:38 2026",
        &all_sensors_params(),
        lab.beacons.len(),
        &lab,
        &grid,
    );
    let text = sample();
    let expected = &text[..text.find("<LogInfo").expect("first LogInfo")];
    assert_eq!(header, expected);
}

#[test]
fn a_running_block_is_regenerated_from_values() {
    let robot = LogRobot {
        view: RobotView {
            name: "libRobSock".into(),
            id: 1,
            time: 1,
            score: 400,
            arrival_time: 1,
            returning_time: 0,
            collisions: 0,
            collision: false,
            visited_mask: "000".into(),
            state: RobotState::Running,
            x: 3.06979,
            y: 11.0,
            dir_deg: -0.66384,
        },
        action: Some(Actions {
            left_motor: Some(0.15),
            right_motor: Some(0.13),
            ..Actions::default()
        }),
        measures: Measures {
            time: 1,
            collision: Some(false),
            compass: Some(-1.0),
            ground: Some(0),
            ir: ir([0.6, 2.2, 2.2, 0.7]),
            beacons: beacons(180.0),
            gps: Some(GpsReading {
                x: 843.3,
                y: 405.4,
                dir: None,
            }),
            line: None,
            messages: vec![],
            score: None,
            leds: Leds::default(),
            buttons: Buttons {
                start: true,
                stop: false,
            },
        },
    };
    assert_eq!(log_info(1, &[robot]), sample_block(1));
}

#[test]
fn the_last_block_has_no_action_and_both_buttons_off() {
    let robot = LogRobot {
        view: RobotView {
            name: "libRobSock".into(),
            id: 1,
            time: 25,
            score: 405,
            arrival_time: 25,
            returning_time: 0,
            collisions: 1,
            collision: true,
            visited_mask: "000".into(),
            state: RobotState::Running,
            x: 5.32654,
            y: 10.6234,
            dir_deg: -28.0712,
        },
        action: None,
        measures: Measures {
            time: 25,
            collision: Some(true),
            compass: Some(-28.0),
            ground: Some(-1),
            ir: ir([3.1, 0.9, 42.1, 1.0]),
            beacons: beacons(-160.0),
            gps: Some(GpsReading {
                x: 845.5,
                y: 405.0,
                dir: None,
            }),
            buttons: Buttons::default(),
            ..Measures::default()
        },
    };
    assert_eq!(log_info(25, &[robot]), sample_block(25));
    assert!(sample().ends_with(&format!("</LogInfo>\n{LOG_FOOTER}")));
}
