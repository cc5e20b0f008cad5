//! Test support: small hand-made labs for the unit tests of the geometry, graph and challenge
//! outputs modules, and the line labs of the line scores.
use ciberpath_proto::{Beacon, Lab, Point, Target, Wall};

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

/// A 0.2-wide floor line (height 0) from `a` to `b`, its ends cut square at `a` and `b`, as the
/// 2026 Row parser makes them (`upstream-2026.md` §1.2).
pub fn line(a: Point, b: Point) -> Wall {
    let len = ((b.x - a.x).powi(2) + (b.y - a.y).powi(2)).sqrt();
    let (nx, ny) = (-(b.y - a.y) / len * 0.1, (b.x - a.x) / len * 0.1);
    Wall {
        height: 0.0,
        corners: vec![
            p(a.x - nx, a.y - ny),
            p(b.x - nx, b.y - ny),
            p(b.x + nx, b.y + ny),
            p(a.x + nx, a.y + ny),
        ],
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

/// `l` with a beacon (height 4) and a target (radius 1) at each point, in order.
pub fn with_beacons(mut l: Lab, at: &[(f64, f64)]) -> Lab {
    for &(x, y) in at {
        l.beacons.push(Beacon {
            position: p(x, y),
            height: 4.0,
        });
        l.targets.push(Target {
            position: p(x, y),
            radius: 1.0,
        });
    }
    l
}
