//! The line challenges' outputs on small hand-made line labs (`upstream-2026.md` §8.6, §8.7):
//! every mark of the map, the digits and the tour of `planning.out`, the graph's diagonal
//! costs, and the errors where the original's behaviour is undefined.
use super::*;
use crate::test_labs::{lab, line, p, with_beacons};

/// A 16 × 16 lab (8 × 8 cells: a 25 × 25 map) with a triangle of lines (4,4)–(8,4)–(8,8)
/// and its diagonal back to (4,4), plus a `\` from (8,8) to (10,6).
fn triangle() -> Lab {
    let l = lab(
        16.0,
        16.0,
        vec![
            line(p(4.0, 4.0), p(8.0, 4.0)),
            line(p(8.0, 4.0), p(8.0, 8.0)),
            line(p(4.0, 4.0), p(8.0, 8.0)),
            line(p(8.0, 8.0), p(10.0, 6.0)),
        ],
    );
    with_beacons(l, &[(4.0, 4.0), (8.0, 8.0), (10.0, 6.0)])
}

#[test]
fn line_map_draws_every_mark_kind_centred_on_the_start() {
    // Each 2-unit segment gets one mark between its two nodes: the `/` from (4,4) to (8,8) has
    // the probes (4.5, 4.5) and (6.5, 6.5), the `\` from (8,8) to (10,6) the probe (8.5, 7.5).
    // The map is 25 × 25 (8 cells: (8−2)·4+1), node (2cx, 2cy) at line (cy−2)·2 + 12, column
    // (cx−2)·2 + 12, the top line written first.
    let got = line_mapping_out(&triangle(), p(4.0, 4.0)).expect("a map");
    let lines: Vec<&str> = got.lines().collect();
    assert_eq!(lines.len(), 25);
    assert!(lines.iter().all(|l| l.len() == 25));
    let at = |ly: usize, lx: usize| lines[24 - ly].as_bytes()[lx] as char;
    assert_eq!(at(12, 12), 'I');
    assert_eq!((at(12, 13), at(12, 15)), ('-', '-'));
    assert_eq!((at(13, 16), at(15, 16)), ('|', '|'));
    assert_eq!((at(13, 13), at(15, 15)), ('/', '/'));
    assert_eq!(at(15, 17), '\\');
    let marks = got.bytes().filter(|b| !b" \n".contains(b)).count();
    assert_eq!(marks, 1 + 2 + 2 + 2 + 1);
}

#[test]
fn line_planning_marks_targets_and_tours_with_diagonal_costs() {
    let got = line_planning_out(&triangle(), p(4.0, 4.0)).expect("beacons on nodes");
    let lines: Vec<&str> = got.lines().collect();
    let at = |ly: usize, lx: usize| lines[24 - ly].as_bytes()[lx] as char;
    assert_eq!(at(12, 12), '0');
    assert_eq!(at(16, 16), '1');
    assert_eq!(at(14, 18), '2');
    // 0 → 1 along the diagonal (2·2√2), 1 → 2 one `\` (2√2), 2 → 0 back through 1 (3·2√2).
    let d = 2.0 * std::f64::consts::SQRT_2;
    let length = d + d + d + d + d + d;
    assert_eq!(lines.len(), 27);
    assert_eq!(lines[25], " 0 1 2 0");
    assert_eq!(lines[26], format!("{length:.6}"));
    assert_eq!(lines[26], "16.970563");
}

#[test]
fn the_map_without_targets_equals_the_plan_without_the_tour() {
    let mut l = triangle();
    l.beacons.truncate(1);
    l.targets.truncate(1);
    let plan = line_planning_out(&l, p(4.0, 4.0)).expect("one beacon: no tour");
    let map = line_mapping_out(&l, p(4.0, 4.0)).expect("a map");
    assert_eq!(map.matches('I').count(), 1);
    assert_eq!(plan, map.replace('I', "0"));
}

#[test]
fn graph_distances_follow_the_lines_only() {
    let g = LineGraph::new(&triangle());
    let node = |x: f64, y: f64| g.find(p(x, y)).expect("a node");
    assert_eq!(g.dist(node(4.0, 4.0), node(8.0, 4.0)), 4.0);
    let d = 2.0 * std::f64::consts::SQRT_2;
    assert_eq!(g.dist(node(4.0, 4.0), node(8.0, 8.0)), d + d);
    assert_eq!(g.dist(node(8.0, 4.0), node(10.0, 6.0)), 4.0 + d);
    assert!(g.find(p(6.0, 4.0)).is_some());
    assert!(g.find(p(4.0, 6.0)).is_none());
    // Two separate lines: no path.
    let two = lab(
        16.0,
        16.0,
        vec![
            line(p(2.0, 2.0), p(4.0, 2.0)),
            line(p(8.0, 2.0), p(10.0, 2.0)),
        ],
    );
    let g = LineGraph::new(&two);
    let (a, b) = (g.find(p(2.0, 2.0)), g.find(p(10.0, 2.0)));
    assert_eq!(g.dist(a.expect("node"), b.expect("node")), UNREACHABLE);
}

#[test]
fn beacon_off_the_nodes_is_an_error() {
    let mut l = triangle();
    l.beacons[1].position = p(9.0, 7.0);
    assert_eq!(
        line_planning_out(&l, p(4.0, 4.0)),
        Err(LineMapError::BeaconOffNodes {
            beacon: 1,
            x: 9.0,
            y: 7.0
        })
    );
}

#[test]
fn start_too_near_the_edge_is_an_error_where_a_mark_leaves_the_map() {
    // A line at the top, y = 14 (cy = 7), and a start in cell row 0: the line would be drawn
    // on line (7 − 0)·2 + 12 = 26 of a 25-line map.
    let top = lab(16.0, 16.0, vec![line(p(2.0, 14.0), p(4.0, 14.0))]);
    assert_eq!(
        line_mapping_out(&top, p(3.0, 1.0)),
        Err(LineMapError::OutsideMap {
            mark: '-',
            x: 2.5,
            y: 14.0,
            start_col: 1,
            start_row: 0
        })
    );
    // One cell row higher it lands on the top line, 24.
    let got = line_mapping_out(&top, p(3.0, 3.0)).expect("fits");
    assert_eq!(got.lines().next().map(|l| l.as_bytes()[13]), Some(b'-'));
}

#[test]
fn lab_under_two_cells_has_no_map() {
    assert_eq!(
        line_mapping_out(&lab(3.0, 14.0, vec![]), p(1.0, 1.0)),
        Err(LineMapError::LabTooSmall {
            width: 3.0,
            height: 14.0
        })
    );
}
