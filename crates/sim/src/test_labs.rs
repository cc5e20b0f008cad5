//! Test support: small hand-made labs for the unit tests of the geometry, graph and challenge
//! outputs modules.
use ciberpath_proto::{Lab, Point, Wall};

/// A point.
pub fn p(x: f64, y: f64) -> Point {
    Point { x, y }
}

/// An axis-aligned rectangular wall of height 4, corners counter-clockwise.
pub fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Wall {
    Wall {
        height: 4.0,
        corners: vec![p(x0, y0), p(x1, y0), p(x1, y1), p(x0, y1)],
    }
}

/// A `width` × `height` lab with these walls and nothing else.
pub fn lab(width: f64, height: f64, walls: Vec<Wall>) -> Lab {
    Lab {
        name: "t".into(),
        width,
        height,
        beacons: vec![],
        targets: vec![],
        walls,
    }
}
