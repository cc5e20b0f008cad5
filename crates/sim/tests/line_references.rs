//! The reference files and loops of the line challenges on the official 2022/23 and 2023/24
//! labs (`upstream-2026.md` §8.4, §8.6–8.8, §13), against the numbers and the file the spec
//! verified on the upstream simulator.
//!
//! The labs are read from `../shared/labs/`; a missing file fails the test.

mod common;

use ciberpath_proto::{Compat, Lab, Point};
use ciberpath_sim::challenge_outputs::{self, LineGraph};

/// A line lab of `../shared/labs/`, read by the 2026 Row parser.
fn line_lab(path: &str) -> Lab {
    let text = common::shared(&format!("labs/{path}"));
    Lab::parse_at(&text, path, Compat::V2026).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Grid position 1 of a grid file of `../shared/labs/`.
fn start(grid: &str) -> Point {
    let grid = common::grid(grid);
    let first = grid.positions.first().expect("a position");
    Point {
        x: first.x,
        y: first.y,
    }
}

/// `planning.out` of rmi-2324/C4 as the upstream simulator wrote it (`upstream-2026.md` §8.7,
/// verified): 21 lines of 49 characters, trailing spaces included, then the tour.
const RMI_2324_C4_PLANNING: &str = concat!(
    "                                                 \n",
    "                                                 \n",
    "                                                 \n",
    "                                                 \n",
    "                                                 \n",
    "                                                 \n",
    "                                                 \n",
    "                                                 \n",
    "                               - - -     -1      \n",
    "                             /      |   |  \\     \n",
    "                        0- -     - -             \n",
    "                        |  \\     \\  |  /    |    \n",
    "                                     - - - -     \n",
    "                        |    \\   /  | |      \\   \n",
    "                         - - - - -   -       -   \n",
    "                       /       /  |         |    \n",
    "                           - -         -     -   \n",
    "                       \\  |       |  /  |     |  \n",
    "                         -         -     -2- -   \n",
    "                                                 \n",
    "                                                 \n",
    " 0 1 2 0\n",
    "71.798990\n",
);

#[test]
fn rmi_2324_c4_planning_out_is_the_verified_file() {
    let lab = line_lab("rmi-2324/C4-lab.xml");
    let got = challenge_outputs::line_planning_out(&lab, start("rmi-2324/C4-grid.xml"))
        .expect("the C4 beacons sit on nodes");
    assert_eq!(got, RMI_2324_C4_PLANNING);
}

#[test]
fn rmi_2223_c3_tour_is_0_1_2_0_of_length_84() {
    let lab = line_lab("rmi-2223/C3-lab.xml");
    let got = challenge_outputs::line_planning_out(&lab, start("rmi-2223/C3-grid.xml"))
        .expect("the C3 beacons sit on nodes");
    assert!(got.ends_with("\n 0 1 2 0\n84.000000\n"), "{got}");
    let map: Vec<&str> = got.lines().take(21).collect();
    assert!(map.iter().all(|l| l.len() == 49), "{got}");
    // Target 0 is the start (4,10): its digit replaces the centre's `I`.
    assert_eq!(map[10].as_bytes()[24], b'0');
    // Targets 1 (16,2) and 2 (18,10), at 2 map units per 2 lab units from the start.
    assert_eq!(map[20 - 2].as_bytes()[24 + 12], b'1');
    assert_eq!(map[10].as_bytes()[24 + 14], b'2');
}

#[test]
fn line_mapping_out_is_21_by_49_with_the_start_in_the_middle() {
    for (lab, grid) in [
        ("rmi-2223/C2-lab.xml", "rmi-2223/C2-grid.xml"),
        ("rmi-2223/C2a-lab.xml", "rmi-2223/C2a-grid.xml"),
        ("rmi-2324/C2-lab.xml", "rmi-2324/C2-grid.xml"),
    ] {
        let got = challenge_outputs::line_mapping_out(&line_lab(lab), start(grid))
            .unwrap_or_else(|e| panic!("{lab}: {e}"));
        let lines: Vec<&str> = got.lines().collect();
        assert_eq!(lines.len(), 21, "{lab}");
        assert!(lines.iter().all(|l| l.len() == 49), "{lab}");
        assert_eq!(lines[10].as_bytes()[24], b'I', "{lab}");
        assert!(got.ends_with('\n'));
        // Only the marks of the line graph.
        assert!(
            got.bytes().all(|b| b" |-/\\I\n".contains(&b)),
            "{lab}:\n{got}"
        );
    }
}

#[test]
fn the_c4_map_is_the_planning_map_with_i_instead_of_target_0() {
    let lab = line_lab("rmi-2324/C4-lab.xml");
    let map =
        challenge_outputs::line_mapping_out(&lab, start("rmi-2324/C4-grid.xml")).expect("a map");
    let expected: String = RMI_2324_C4_PLANNING
        .lines()
        .take(21)
        .map(|l| l.replace('0', "I").replace(['1', '2'], " ") + "\n")
        .collect();
    // The digits sit on nodes, which the plain map leaves blank (but for the start's `I`).
    assert_eq!(map, expected);
}

#[test]
fn the_line_graph_of_rmi_2223_c3_links_nodes_two_apart() {
    let lab = line_lab("rmi-2223/C3-lab.xml");
    let graph = LineGraph::new(&lab);
    let at = |x: f64, y: f64| graph.find(Point { x, y }).expect("a node");
    // The start (4,10) and its neighbour (6,10) along the line of row 9.
    assert_eq!(graph.dist(at(4.0, 10.0), at(6.0, 10.0)), 2.0);
    assert_eq!(graph.dist(at(4.0, 10.0), at(4.0, 10.0)), 0.0);
    // The tour legs add up to 84.
    let (b0, b1, b2) = (at(4.0, 10.0), at(16.0, 2.0), at(18.0, 10.0));
    let total = graph.dist(b0, b1) + graph.dist(b1, b2) + graph.dist(b2, b0);
    assert_eq!(total, 84.0);
    assert!(graph.find(Point { x: 5.0, y: 10.0 }).is_none());
}

#[test]
fn rmi_2223_c1_loop_runs_along_the_line_from_the_start() {
    let lab = line_lab("rmi-2223/C1-lab.xml");
    let path = challenge_outputs::line_loop_2022(&lab, start("rmi-2223/C1-grid.xml"))
        .expect("C1 has a loop");
    // From (5,10) east along y = 10 to x = 10, where the line turns up.
    assert_eq!(
        &path[..7],
        &[
            (5, 10),
            (6, 10),
            (7, 10),
            (8, 10),
            (9, 10),
            (10, 10),
            (10, 11)
        ]
    );
    assert!(!path.contains(&(11, 10)));
    // A closed walk: each cell one unit from the next, the last one from the first.
    for (a, b) in path.iter().zip(path.iter().cycle().skip(1)) {
        assert_eq!((a.0 - b.0).abs() + (a.1 - b.1).abs(), 1, "{a:?} → {b:?}");
    }
}

#[test]
fn rmi_2324_c1_loops_close_in_half_units() {
    for lab in ["rmi-2324/C1-lab.xml", "rmi-2324/C1a-lab.xml"] {
        let path = challenge_outputs::line_loop_2023(&line_lab(lab), start("rmi-2324/C1-grid.xml"))
            .unwrap_or_else(|e| panic!("{lab}: {e}"));
        assert_eq!(path[0], (8, 20), "{lab}");
        assert_eq!(path[1], (9, 20), "{lab}");
        for (a, b) in path.iter().zip(path.iter().cycle().skip(1)) {
            let step = ((a.0 - b.0).abs(), (a.1 - b.1).abs());
            assert!(
                matches!(step, (1, 0) | (0, 1) | (1, 1)),
                "{lab}: {a:?} → {b:?}"
            );
        }
        // Some step is diagonal: the lab has 45° lines.
        assert!(
            path.iter()
                .zip(path.iter().cycle().skip(1))
                .any(|(a, b)| a.0 != b.0 && a.1 != b.1),
            "{lab}"
        );
    }
}
