//! Every official lab, grid and parameters file (`../shared/labs/`) parses, with the contents the
//! spec lists (`physics.md` §15–16); the Lab and Grid dumps equal the original's bytes
//! (`protocol.md` §3.1.4, §3.2; golden probe); broken copies fail with the place named.
#![allow(
    clippy::approx_constant,
    reason = "3.141593 and 1.5708 are the literals of the shipped files"
)]
mod common;

use ciberpath_proto::{frame, Compat, Error, Grid, GridPosition, Lab, Params, Point};
use common::{probe_section, shared_bytes, shared_listing, shared_text, show};

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Lab,
    Grid,
    Params,
}

fn kind_of(name: &str) -> Kind {
    if name.contains("Grid") || name.contains("grid") {
        Kind::Grid
    } else if name.contains("onfig") {
        Kind::Params
    } else {
        Kind::Lab
    }
}

fn all_files() -> Vec<(String, Kind)> {
    let mut files = Vec::new();
    for dir in ["labs/rmi-2122", "labs/pathfinder"] {
        for name in shared_listing(dir) {
            if name.ends_with(".xml") {
                let kind = kind_of(&name);
                files.push((format!("{dir}/{name}"), kind));
            }
        }
    }
    files
}

fn lab(relative: &str) -> Lab {
    Lab::parse_bytes(&shared_bytes(relative), relative)
        .unwrap_or_else(|e| panic!("{relative}: {e}"))
}

#[test]
fn every_official_file_parses_as_its_kind() {
    let files = all_files();
    let count = |k: Kind| files.iter().filter(|(_, kind)| *kind == k).count();
    assert_eq!(
        (count(Kind::Lab), count(Kind::Grid), count(Kind::Params)),
        (15, 9, 10),
        "{files:?}"
    );
    for (path, kind) in &files {
        let bytes = shared_bytes(path);
        match kind {
            Kind::Lab => {
                let (lab, warnings) =
                    Lab::parse_bytes_with_warnings(&bytes, path).unwrap_or_else(|e| panic!("{e}"));
                assert!(warnings.is_empty(), "{path}: {warnings:?}");
                assert_eq!((lab.width, lab.height), (28.0, 14.0), "{path}");
                assert!(!lab.walls.is_empty(), "{path}");
                assert_eq!(lab.beacons.len(), lab.targets.len(), "{path}");
                for wall in &lab.walls {
                    assert_eq!((wall.height, wall.corners.len()), (4.0, 4), "{path}");
                }
            }
            Kind::Grid => {
                let grid = Grid::parse(&String::from_utf8_lossy(&bytes), path)
                    .unwrap_or_else(|e| panic!("{e}"));
                assert!(!grid.positions.is_empty(), "{path}");
            }
            Kind::Params => {
                Params::default()
                    .parse_over(&String::from_utf8_lossy(&bytes), path)
                    .unwrap_or_else(|e| panic!("{e}"));
            }
        }
    }
}

#[test]
fn beacons_and_targets_are_the_spec_table() {
    // physics.md §16: beacon (x, y, height) = target (x, y) with radius 1.
    type Beacons = &'static [(f64, f64, f64)];
    let table: [(&str, Beacons); 14] = [
        (
            "rmi-2122/C1-lab.xml",
            &[(3.0, 11.0, 4.0), (17.0, 9.0, 4.0), (9.0, 5.0, 4.0)],
        ),
        ("rmi-2122/C2-lab.xml", &[(3.0, 11.0, 4.0)]),
        ("rmi-2122/C2-lab-min.xml", &[(3.0, 11.0, 4.0)]),
        (
            "rmi-2122/C3-lab.xml",
            &[(3.0, 11.0, 4.0), (17.0, 9.0, 4.0), (9.0, 5.0, 4.0)],
        ),
        (
            "rmi-2122/C3-lab-2.xml",
            &[
                (3.0, 11.0, 4.0),
                (17.0, 9.0, 4.0),
                (9.0, 5.0, 4.0),
                (25.0, 9.0, 4.0),
                (3.0, 3.0, 4.0),
            ],
        ),
        (
            "rmi-2122/C3-lab-min.xml",
            &[(3.0, 11.0, 4.0), (1.0, 11.0, 4.0), (7.0, 11.0, 4.0)],
        ),
        (
            "rmi-2122/C4-lab.xml",
            &[
                (3.0, 11.0, 4.0),
                (17.0, 7.0, 4.0),
                (3.0, 3.0, 4.0),
                (25.0, 9.0, 4.0),
            ],
        ),
        (
            "rmi-2122/C5-lab.xml",
            &[
                (3.0, 11.0, 5.0),
                (17.0, 7.0, 3.0),
                (3.0, 3.0, 3.0),
                (25.0, 9.0, 3.0),
            ],
        ),
        ("pathfinder/pathFinderDefault_lab.xml", &[(25.0, 7.0, 4.0)]),
        ("pathfinder/pathFinderCorridor.xml", &[(25.0, 7.0, 4.0)]),
        ("pathfinder/pathFinderCorridor1.xml", &[(25.0, 7.0, 4.0)]),
        ("pathfinder/pathFinderEval1.xml", &[(23.0, 3.0, 4.0)]),
        ("pathfinder/pathFinderEval3.xml", &[(19.0, 5.0, 4.0)]),
        (
            "pathfinder/pathFinder_PC_Scenario1_lab.xml",
            &[(23.0, 7.0, 4.0)],
        ),
    ];
    for (file, expected) in table {
        let lab = lab(&format!("labs/{file}"));
        let beacons: Vec<(f64, f64, f64)> = lab
            .beacons
            .iter()
            .map(|b| (b.position.x, b.position.y, b.height))
            .collect();
        assert_eq!(beacons, expected, "{file}");
        for (target, beacon) in lab.targets.iter().zip(&lab.beacons) {
            assert_eq!(
                (target.position, target.radius),
                (beacon.position, 1.0),
                "{file}"
            );
        }
    }
}

#[test]
fn c1_lab_walls_begin_as_in_the_original_dump() {
    let lab = lab("labs/rmi-2122/C1-lab.xml");
    assert_eq!(lab.name, "RMI-2122 C1 Lab");
    assert_eq!((lab.beacons.len(), lab.targets.len()), (3, 3));
    // The first walls of the LabReq dump of the original (probe LAB section).
    let expected: [[(f64, f64); 4]; 4] = [
        [(7.9, 12.0), (8.1, 12.0), (8.1, 14.0), (7.9, 14.0)],
        [(17.9, 12.0), (18.1, 12.0), (18.1, 14.0), (17.9, 14.0)],
        [(0.0, 11.9), (8.0, 11.9), (8.0, 12.1), (0.0, 12.1)],
        [(10.0, 11.9), (16.0, 11.9), (16.0, 12.1), (10.0, 12.1)],
    ];
    for (wall, corners) in lab.walls.iter().zip(expected) {
        for (p, (x, y)) in wall.corners.iter().zip(corners) {
            assert!(
                (p.x - x).abs() < 1e-12 && (p.y - y).abs() < 1e-12,
                "{p:?} vs ({x}, {y})"
            );
        }
    }
}

#[test]
fn c1_lab_dump_equals_the_original_byte_for_byte() {
    let lab = lab("labs/rmi-2122/C1-lab.xml");
    let ours = frame(&lab.to_xml());
    let theirs = probe_section("LAB");
    assert_eq!(theirs.len(), 6364);
    assert_eq!(show(&ours), show(&theirs));
    assert_eq!(ours, theirs);
}

#[test]
fn the_lab_dumps_are_the_same_bytes_at_2026() {
    // upstream-2026.md §1.2: the LabReq dumps of rmi-2122/C1 and of the default lab are
    // byte-identical between the 2022 and the 2026 builds.
    for path in [
        "labs/rmi-2122/C1-lab.xml",
        "labs/pathfinder/pathFinderDefault_lab.xml",
    ] {
        let bytes = shared_bytes(path);
        let new =
            Lab::parse_bytes_at(&bytes, path, Compat::V2026).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(frame(&new.to_xml()), frame(&lab(path).to_xml()), "{path}");
    }
    let c1 = Lab::parse_bytes_at(
        &shared_bytes("labs/rmi-2122/C1-lab.xml"),
        "C1",
        Compat::V2026,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(frame(&c1.to_xml()), probe_section("LAB"));
}

#[test]
fn default_lab_dump_has_the_verified_size() {
    // protocol.md §3.1.4: the built-in default lab's dump is 7462 bytes; the PathFinder file is
    // its intact copy.
    let lab = lab("labs/pathfinder/pathFinderDefault_lab.xml");
    assert_eq!(lab.name, "Default LAB");
    assert_eq!(frame(&lab.to_xml()).len(), 7462);
}

#[test]
fn c1_grid_dump_equals_the_original() {
    let grid =
        Grid::parse(&shared_text("labs/rmi-2122/C1-grid.xml"), "C1-grid.xml").expect("valid");
    assert_eq!(
        grid.positions,
        vec![GridPosition {
            x: 3.0,
            y: 11.0,
            dir_deg: 0.0
        }]
    );
    assert_eq!(frame(&grid.to_xml()), probe_section("GRID"));
}

#[test]
fn grids_are_the_spec_table() {
    let positions = |file: &str| -> Vec<(f64, f64, f64)> {
        Grid::parse(&shared_text(&format!("labs/{file}")), file)
            .expect("valid")
            .positions
            .iter()
            .map(|p| (p.x, p.y, p.dir_deg))
            .collect()
    };
    assert_eq!(
        positions("pathfinder/pathGrid0.xml"),
        vec![
            (5.0, 7.0, 0.0),
            (9.0, 11.0, 0.0),
            (7.0, 9.0, 0.0),
            (7.0, 5.0, 0.0),
            (9.0, 3.0, 0.0)
        ]
    );
    assert_eq!(
        positions("pathfinder/pathGridPC_Scenario1.xml"),
        vec![
            (1.0, 7.0, 0.0),
            (3.0, 7.0, 0.0),
            (7.0, 7.0, 0.0),
            (15.0, 7.0, 0.0)
        ]
    );
    assert_eq!(
        positions("pathfinder/pathGridEval3.xml"),
        vec![(3.0, 13.0, 0.0)]
    );
    for c in 1..=5 {
        assert_eq!(
            positions(&format!("rmi-2122/C{c}-grid.xml")),
            vec![(3.0, 11.0, 0.0)]
        );
    }
}

#[test]
fn configs_are_the_spec_table() {
    // physics.md §15 "Shipped configs": SimTime, KeyTime, CompassNoise, GPS, GPSLinNoise,
    // BeaconSensor, CompassSensor, BeaconAperture, CollisionWallPenalty, CollisionRobotPenalty.
    type Row = (
        &'static str,
        u32,
        u32,
        f64,
        bool,
        f64,
        bool,
        bool,
        f64,
        i32,
        i32,
    );
    let table: [Row; 10] = [
        (
            "rmi-2122/C1-config.xml",
            5000,
            5000,
            0.0,
            false,
            0.0,
            false,
            false,
            3.141593,
            5,
            0,
        ),
        (
            "rmi-2122/C2-config.xml",
            5000,
            5000,
            0.0,
            true,
            0.0,
            false,
            true,
            3.141593,
            0,
            0,
        ),
        (
            "rmi-2122/C2-config-min.xml",
            1500,
            5000,
            0.0,
            true,
            0.0,
            false,
            true,
            3.141593,
            0,
            0,
        ),
        (
            "rmi-2122/C3-config.xml",
            5000,
            5000,
            0.0,
            true,
            0.0,
            false,
            true,
            3.141593,
            0,
            0,
        ),
        (
            "rmi-2122/C3-config-min.xml",
            1500,
            5000,
            0.0,
            true,
            0.0,
            false,
            true,
            3.141593,
            0,
            0,
        ),
        (
            "rmi-2122/C4-config.xml",
            5000,
            5000,
            2.0,
            false,
            0.0,
            false,
            true,
            3.141593,
            0,
            0,
        ),
        (
            "rmi-2122/C5-config.xml",
            5000,
            5000,
            2.0,
            false,
            0.0,
            true,
            false,
            1.5708,
            0,
            0,
        ),
        (
            "pathfinder/PathFinderDefaultConfig.xml",
            5000,
            4000,
            2.0,
            false,
            0.5,
            false,
            true,
            3.141593,
            2,
            2,
        ),
        (
            "pathfinder/RMI_Challenge_3_Config.xml",
            5000,
            4000,
            2.0,
            false,
            0.5,
            false,
            true,
            3.141593,
            2,
            2,
        ),
        (
            "pathfinder/PC_Scenario1_Config.xml",
            5000,
            4000,
            5.0,
            true,
            0.5,
            true,
            true,
            3.141593,
            2,
            2,
        ),
    ];
    for (file, sim, key, compass_noise, gps, gps_lin, beacon, compass, aperture, wall, robot) in
        table
    {
        let p = Params::default()
            .parse_over(&shared_text(&format!("labs/{file}")), file)
            .expect("valid");
        assert_eq!(
            (
                p.sim_time,
                p.key_time,
                p.compass_noise,
                p.gps,
                p.gps_lin_noise,
                p.beacon_sensor,
                p.compass_sensor,
                p.beacon_aperture,
                p.collision_wall_penalty,
                p.collision_robot_penalty
            ),
            (
                sim,
                key,
                compass_noise,
                gps,
                gps_lin,
                beacon,
                compass,
                aperture,
                wall,
                robot
            ),
            "{file}"
        );
        assert_eq!(p.n_requests_per_cycle, 0, "{file}");
        assert!(
            p.show_actions && p.lab.is_none() && p.grid.is_none(),
            "{file}"
        );
    }
}

#[test]
fn every_lab_dump_reads_back_to_the_same_dump() {
    for (path, kind) in all_files() {
        if kind != Kind::Lab {
            continue;
        }
        let first = lab(&path);
        let dump = first.to_xml();
        let second = Lab::parse(&dump, "dump").unwrap_or_else(|e| panic!("{path}: {e}"));
        assert_eq!(second.walls.len(), first.walls.len(), "{path}");
        assert_eq!(second.to_xml(), dump, "{path}");
    }
}

#[test]
fn broken_copies_of_c1_name_line_element_attribute_and_value() {
    let text = shared_text("labs/rmi-2122/C1-lab.xml");
    let line_of = |needle: &str| {
        text.lines()
            .position(|l| l.contains(needle))
            .map(|i| i + 1)
            .expect("needle in C1")
    };

    let bad_number = text.replacen("X=\"17\"", "X=\"seventeen\"", 1);
    let err = Lab::parse(&bad_number, "C1-lab.xml").expect_err("bad number");
    assert_eq!(
        err,
        Error::InvalidValue {
            source_name: "C1-lab.xml".into(),
            line: line_of("X=\"17\""),
            element: "Beacon".into(),
            attribute: "X".into(),
            value: "seventeen".into(),
            problem: "expected a finite number",
        }
    );
    assert_eq!(
        err.to_string(),
        format!(
            "C1-lab.xml:{}: <Beacon X=\"seventeen\">: expected a finite number",
            line_of("X=\"17\"")
        )
    );

    let no_pattern = text.replacen("Pattern=", "Patern=", 1);
    let err = Lab::parse(&no_pattern, "C1-lab.xml").expect_err("no pattern");
    assert_eq!(
        err,
        Error::MissingAttribute {
            source_name: "C1-lab.xml".into(),
            line: line_of("Pattern="),
            element: "Row".into(),
            attribute: "Pattern".into(),
        }
    );

    let truncated = &text[..text.find("Pos=\"5\"").expect("row 5")];
    let err = Lab::parse(truncated, "C1-lab.xml").expect_err("truncated");
    assert!(matches!(err, Error::Xml { .. }), "{err}");

    let grid = shared_text("labs/rmi-2122/C1-grid.xml").replace("Y=\"11.0\"", "Y=\"11,0\"");
    let err = Grid::parse(&grid, "C1-grid.xml").expect_err("bad grid");
    assert!(
        matches!(&err, Error::InvalidValue { line: 2, element, attribute, value, .. }
            if element == "Position" && attribute == "Y" && value == "11,0"),
        "{err}"
    );

    let config =
        shared_text("labs/rmi-2122/C1-config.xml").replace("KeyTime=\"5000\"", "KeyTime=\"soon\"");
    let err = Params::default()
        .parse_over(&config, "C1-config.xml")
        .expect_err("bad config");
    assert!(
        matches!(&err, Error::InvalidValue { line: 1, element, attribute, value, .. }
            if element == "Parameters" && attribute == "KeyTime" && value == "soon"),
        "{err}"
    );
}

#[test]
fn c1_first_beacon_is_home() {
    let lab = lab("labs/rmi-2122/C1-lab.xml");
    assert_eq!(lab.targets[0].position, Point { x: 3.0, y: 11.0 });
}
