//! Criterion benchmark "distance_field": the competitive return score's shortest-path field
//! (`physics.md` §13) on the 14 × 7 maze `../shared/labs/pathfinder/pathFinderDefault_lab.xml`:
//! building it from the start (once per run, shared by the runs of one maze) and one distance
//! query (once per read of a RETURNING robot's score).
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};

use ciberpath_proto::{Lab, Point};
use ciberpath_sim::graph::DistanceField;

fn shared(path: &str) -> String {
    ciberpath_testdata::text(path)
}

fn bench(c: &mut Criterion) {
    let name = "labs/pathfinder/pathFinderDefault_lab.xml";
    let lab = Lab::parse(&shared(name), name).expect("PathFinder default lab");
    let start = Point { x: 5.0, y: 7.0 };
    c.bench_function("distance_field_build", |b| {
        b.iter(|| DistanceField::new(black_box(&lab), black_box(start)))
    });
    let field = DistanceField::new(&lab, start);
    // Cell centres all over the maze, in turn.
    let points: Vec<Point> = (0..14)
        .flat_map(|i| (0..7).map(move |j| (i, j)))
        .map(|(i, j)| Point {
            x: f64::from(2 * i + 1),
            y: f64::from(2 * j + 1),
        })
        .collect();
    let mut k = 0;
    c.bench_function("distance_field_query", |b| {
        b.iter(|| {
            k = (k + 1) % points.len();
            field.distance(black_box(points[k]))
        })
    });
}

mod group {
    use super::*;
    criterion_group!(benches, bench);
}
criterion_main!(group::benches);
