//! The reference files against those the original simulator wrote (`protocol.md` §4.3–4.4,
//! `../shared/golden/sim-outputs/`), and the reference loop and distance field on the official
//! labs (`protocol.md` §4.2, `physics.md` §13).
//!
//! The official files are read from `../shared/` beside the workspace; a missing file fails the
//! test with the one message of `ciberpath_testdata::Missing`.

use ciberpath_proto::{Compat, Grid, Lab, LabCell, Point};
use ciberpath_sim::challenge_outputs;
use ciberpath_sim::graph::{DistanceField, UNREACHABLE};

fn read(relative: &str) -> String {
    ciberpath_testdata::text(relative)
}

fn lab(challenge: &str) -> Lab {
    let name = format!("labs/rmi-2122/{challenge}-lab.xml");
    Lab::parse(&read(&name), &name).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Grid position 1 of the challenge's grid file.
fn start(challenge: &str) -> Point {
    let name = format!("labs/rmi-2122/{challenge}-grid.xml");
    let grid = Grid::parse(&read(&name), &name).unwrap_or_else(|e| panic!("{name}: {e}"));
    let first = grid
        .positions
        .first()
        .unwrap_or_else(|| panic!("{name} has no position"));
    Point {
        x: first.x,
        y: first.y,
    }
}

#[test]
fn c2_mapping_out_is_byte_exact() {
    let got = challenge_outputs::mapping_out(&lab("C2"), start("C2"));
    assert_eq!(start("C2"), Point { x: 3.0, y: 11.0 });
    assert_eq!(got, read("golden/sim-outputs/C2-mapping.out"));
    assert_eq!(got.lines().count(), 27);
    assert!(got.lines().all(|l| l.len() == 55));
    assert_eq!(
        got.lines().nth(13).and_then(|l| l.chars().nth(27)),
        Some('I')
    );
}

#[test]
fn c3_planning_out_is_byte_exact() {
    let got =
        challenge_outputs::planning_out(&lab("C3"), start("C3")).expect("C3 beacons are on cells");
    assert_eq!(got, read("golden/sim-outputs/C3-planning.out"));
    assert!(got.ends_with("\n 0 1 2 0\n76.000000\n"));
}

#[test]
fn c4_planning_out_is_byte_exact() {
    let got =
        challenge_outputs::planning_out(&lab("C4"), start("C4")).expect("C4 beacons are on cells");
    assert_eq!(got, read("golden/sim-outputs/C4-planning.out"));
    assert!(got.ends_with("\n 0 1 3 2 0\n116.000000\n"));
}

#[test]
fn c1_control_loop_is_closed_and_steps_between_open_neighbours() {
    let l = lab("C1");
    let s = start("C1");
    let path = challenge_outputs::control_loop(&l, s, Compat::V2022).expect("C1 has a loop");
    // The 2026 order (straight first, `upstream-2026.md` §8.2) walks the same 40 cells here.
    assert_eq!(path.len(), 40);
    assert_eq!(
        challenge_outputs::control_loop(&l, s, Compat::V2026).as_ref(),
        Ok(&path)
    );
    assert_eq!(path[0], Lab::cell_of_truncating(s));
    assert_eq!(path[1], LabCell::new(path[0].row(), path[0].col() + 1));
    // Consecutive cells (wrapping back to the start) are 4-neighbours with a free passage.
    let centre = |c: LabCell| Point {
        x: f64::from(2 * c.col() + 1),
        y: f64::from(2 * c.row() + 1),
    };
    for (k, &cell) in path.iter().enumerate().skip(1) {
        let next = path[(k + 1) % path.len()];
        assert_eq!(
            (cell.col() - next.col()).abs() + (cell.row() - next.row()).abs(),
            1,
            "{cell:?} → {next:?}"
        );
        assert!(
            challenge_outputs::reachable(&l, centre(cell), centre(next)),
            "{cell:?} → {next:?}"
        );
    }
    // Scored points come every cell (protocol.md §4.2 [verified]: 10, 20, 30 at t = 8, 21, 35
    // for a robot driving the loop), so the loop has far more than three cells.
    assert!(path.len() > 3);
}

#[test]
fn distance_field_on_c2_is_a_robot_path_no_shorter_than_the_line() {
    let l = lab("C2");
    let s = start("C2");
    let field = DistanceField::new(&l, s);
    assert_eq!(field.distance(s), 0.0);
    let mut finite = 0;
    for col in 0..14 {
        for row in 0..7 {
            let q = Point {
                x: f64::from(2 * col + 1),
                y: f64::from(2 * row + 1),
            };
            let d = field.distance(q);
            if d == UNREACHABLE {
                continue;
            }
            finite += 1;
            let straight = ((q.x - s.x).powi(2) + (q.y - s.y).powi(2)).sqrt();
            assert!(d >= straight - 1e-9, "{q:?}: {d} < {straight}");
            // A robot path between cell centres is never longer than the cell path (cost 2 per
            // cell step).
            let cells = challenge_outputs::shortest_cell_path(
                &l,
                Lab::cell_of_truncating(s),
                LabCell::new(row, col),
            );
            if let Some(steps) = cells {
                assert!(d <= 2.0 * steps as f64 + 1e-9, "{q:?}: {d} > {steps} steps");
            }
        }
    }
    assert!(finite > 50, "most C2 cells are reachable, got {finite}");
}

#[test]
fn c2_map_from_another_start_is_the_same_map_shifted() {
    // The frame is centred on the start cell, so starting in the far corner cell (12, 0) of the
    // same maze shifts every character by 2 × (cell offset): 10 lines down, 22 columns left.
    let l = lab("C2");
    let from_start: Vec<Vec<u8>> = challenge_outputs::mapping_out(&l, start("C2"))
        .lines()
        .rev()
        .map(|line| line.replace('I', "X").into_bytes())
        .collect();
    let from_corner: Vec<Vec<u8>> = challenge_outputs::mapping_out(&l, Point { x: 25.0, y: 1.0 })
        .lines()
        .rev()
        .map(|line| line.replace('I', "X").into_bytes())
        .collect();
    assert_eq!(from_corner.len(), 27);
    let (dy, dx) = (2 * (0 - 5), 2 * (12 - 1));
    for (ly, line) in from_corner.iter().enumerate() {
        for (lx, &c) in line.iter().enumerate() {
            let (ly1, lx1) = (ly as i64 + dy, lx as i64 + dx);
            let expected = usize::try_from(ly1)
                .ok()
                .zip(usize::try_from(lx1).ok())
                .and_then(|(y, x)| from_start.get(y)?.get(x).copied())
                .unwrap_or(b' ');
            assert_eq!(c, expected, "line {ly} (from the bottom), column {lx}");
        }
    }
}
