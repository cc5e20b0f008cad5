//! The distance field on hand-made labs, the cache, and the index against the core.
use super::*;

use crate::test_labs::{lab, p, rect};
use std::f64::consts::{FRAC_PI_2, PI};

#[test]
fn open_corridor_is_euclidean() {
    let l = lab(28.0, 2.0, vec![]);
    let field = DistanceField::new(&l, p(1.0, 1.0));
    assert_eq!(field.node_count(), 1, "the border has no convex corner");
    assert_eq!(field.distance(p(25.0, 1.0)), 24.0);
    assert_eq!(field.distance(p(1.0, 1.0)), 0.0);
    let d = field.distance(p(7.0, 1.3));
    assert!((d - (36.0f64 + 0.09).sqrt()).abs() < 1e-12, "{d}");
}

#[test]
fn path_around_a_wall_follows_tangents_and_arcs() {
    // A thin wall x ∈ [4.9, 5.1], y ∈ [0, 6] in a 10 × 10 room: from (3,1) to (7,1) the body
    // must go over the wall's top, keeping r = 0.5 from the corners (4.9,6) and (5.1,6).
    let l = lab(10.0, 10.0, vec![rect(4.9, 0.0, 5.1, 6.0)]);
    let field = DistanceField::new(&l, p(3.0, 1.0));
    let d = field.distance(p(7.0, 1.0));
    // Exact length, by symmetry twice the left side plus the 0.2 top: the tangent from
    // (3,1) to the circle of A = (4.9, 6), √(s² − r²), then the arc on A's circle from the
    // tangent point to straight up. The tangent point's direction from A is the direction
    // A→P turned clockwise by acos(r/s) (the far side from the wall).
    let r = 0.5;
    let (dx, dy) = (3.0 - 4.9, 1.0 - 6.0);
    let s = f64::hypot(dx, dy);
    let tangent = (s * s - r * r).sqrt();
    let tangent_dir = dy.atan2(dx) - (r / s).acos() + 2.0 * PI;
    let arc = (tangent_dir - FRAC_PI_2) * r;
    let expected = 2.0 * (tangent + arc) + 0.2;
    assert!((d - expected).abs() < 1e-9, "d = {d}, expected {expected}");
    assert!(d > 12.0 && d < 12.5, "{d}");
}

#[test]
fn enclosed_point_is_unreachable() {
    // A closed box of four walls; the inside cannot be reached from outside.
    let walls = vec![
        rect(4.0, 4.0, 8.0, 4.2),
        rect(4.0, 7.8, 8.0, 8.0),
        rect(4.0, 4.0, 4.2, 8.0),
        rect(7.8, 4.0, 8.0, 8.0),
    ];
    let l = lab(12.0, 12.0, walls);
    let field = DistanceField::new(&l, p(1.0, 1.0));
    assert_eq!(field.distance(p(6.0, 6.0)), UNREACHABLE);
    assert_eq!(UNREACHABLE, 3.4028234663852886e38);
    // In the open, the direct start → end link: the Euclidean distance.
    assert_eq!(field.distance(p(11.0, 1.0)), 10.0);
    // Around the box: longer than the straight line (through the box), shorter than the
    // detour along the two sides.
    let d = field.distance(p(11.0, 11.0));
    assert!(d > 200f64.sqrt() && d < 20.0, "{d}");
}

#[test]
fn cache_builds_each_lab_and_start_once() {
    let l = lab(10.0, 10.0, vec![rect(4.9, 0.0, 5.1, 6.0)]);
    let cache = DistanceFieldCache::new();
    let a = cache.get(&l, p(3.0, 1.0));
    let b = cache.clone().get(&l, p(3.0, 1.0));
    assert!(
        Arc::ptr_eq(&a, &b),
        "the second simulator gets the first one's field"
    );
    let other_start = cache.get(&l, p(7.0, 1.0));
    assert!(!Arc::ptr_eq(&a, &other_start));
    let other_lab = lab(10.0, 10.0, vec![rect(4.9, 4.0, 5.1, 10.0)]);
    let c = cache.get(&other_lab, p(3.0, 1.0));
    assert!(!Arc::ptr_eq(&a, &c));
    assert_eq!(cache.len(), 3);
    let fresh = DistanceField::new(&l, p(3.0, 1.0));
    assert_eq!(
        a.distance(p(7.0, 1.0)).to_bits(),
        fresh.distance(p(7.0, 1.0)).to_bits()
    );
    assert_ne!(
        a.distance(p(7.0, 1.0)).to_bits(),
        c.distance(p(7.0, 1.0)).to_bits(),
        "a different lab gives a different field"
    );
}

/// Both fields, one with the index's lines of sight and one with the core's, hold the same
/// graph and labels and give the same distances, bit for bit, at every cell centre and, with
/// `off_centre`, at points just off the cell lines.
fn assert_same_field(l: &Lab, from: Point, name: &str, off_centre: bool) {
    let fast = DistanceField::build(l, from, false);
    let plain = DistanceField::build(l, from, true);
    assert_eq!(fast.node_count(), plain.node_count(), "{name}");
    let bits = |f: &DistanceField| f.label.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&fast), bits(&plain), "{name}: labels");
    let mut reachable = 0;
    for i in 0..(l.width / 2.0).ceil() as i32 {
        for j in 0..(l.height / 2.0).ceil() as i32 {
            let (x, y) = (f64::from(2 * i + 1), f64::from(2 * j + 1));
            let points = [p(x, y), p(x + 0.37, y - 0.21), p(x - 0.5, y + 0.5)];
            for q in &points[..if off_centre { 3 } else { 1 }] {
                let d = fast.distance(*q);
                assert_eq!(d.to_bits(), plain.distance(*q).to_bits(), "{name}: {q:?}");
                reachable += usize::from(d < UNREACHABLE);
            }
        }
    }
    assert!(reachable > 0, "{name}: some point is reachable");
}

/// Official labs with a start each (the brute-force field takes seconds per lab).
const OFFICIAL_STARTS: [(&str, Point); 7] = [
    (
        "pathfinder/pathFinderDefault_lab.xml",
        Point { x: 5.0, y: 7.0 },
    ),
    ("pathfinder/pathFinderEval1.xml", Point { x: 3.0, y: 7.0 }),
    ("pathfinder/pathFinderEval3.xml", Point { x: 25.0, y: 9.0 }),
    (
        "pathfinder/pathFinder_PC_Scenario1_lab.xml",
        Point { x: 1.0, y: 1.0 },
    ),
    ("rmi-2122/C2-lab.xml", Point { x: 5.0, y: 7.0 }),
    ("rmi-2122/C3-lab.xml", Point { x: 1.0, y: 1.0 }),
    ("rmi-2122/C4-lab.xml", Point { x: 1.0, y: 3.0 }),
];

fn official(name: &str) -> Lab {
    let text = ciberpath_testdata::text(&format!("labs/{name}"));
    Lab::parse(&text, name).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn the_index_changes_no_distance() {
    // The PathFinder default lab (cell centres) and the small PC scenario (all points); every
    // official lab with `--ignored`. The lines of sight themselves are compared on all
    // official labs by `crate::tests::geometry_index`.
    let (name, from) = OFFICIAL_STARTS[0];
    assert_same_field(&official(name), from, name, false);
    let (name, from) = OFFICIAL_STARTS[3];
    assert_same_field(&official(name), from, name, true);
    // Hand-made: walls touching, overlapping and sharing lines, a start on a wall's line.
    let l = lab(
        28.0,
        14.0,
        vec![
            rect(3.9, 0.0, 4.1, 6.1),
            rect(3.9, 5.9, 12.1, 6.1),
            rect(11.9, 2.0, 12.1, 10.0),
            rect(16.0, 7.9, 24.0, 8.1),
            rect(20.0, 4.0, 22.0, 6.0),
        ],
    );
    assert_same_field(&l, p(1.0, 1.0), "hand-made", true);
    assert_same_field(&l, p(2.0, 6.1), "hand-made, start on a wall line", true);
}

#[test]
#[ignore = "about a minute: the brute-force field of every official lab"]
fn the_index_changes_no_distance_in_any_official_lab() {
    for (name, from) in OFFICIAL_STARTS {
        assert_same_field(&official(name), from, name, true);
    }
}

#[test]
fn queries_do_not_change_the_field() {
    let l = lab(10.0, 10.0, vec![rect(4.9, 0.0, 5.1, 6.0)]);
    let field = DistanceField::new(&l, p(3.0, 1.0));
    let first = field.distance(p(7.0, 1.0));
    let _ = field.distance(p(8.0, 2.0));
    assert_eq!(field.distance(p(7.0, 1.0)).to_bits(), first.to_bits());
}
