//! The corner check of a `<Wall>` polygon (`physics.md` §1.4, `protocol.md` §3.1.1;
//! the original's `cbWall::orderCornersAntiClockwise`).
//!
//! Walking the polygon, the turn at each corner is the direction of the next edge measured from
//! the direction of the previous one (a rotation of the edge vector by minus the previous
//! direction, then its angle). The turns of a simple polygon add up to +2π when it is
//! counter-clockwise and −2π when it is clockwise. With fewer than 3 corners, or a sum further than
//! 0.001 from ±2π, the wall is discarded; a clockwise polygon is reversed. The arithmetic is done
//! in the original's order, so the decision is the same for borderline polygons.
use std::f64::consts::PI;

use super::Point;

/// What the check decided.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Orientation {
    /// Already counter-clockwise: keep the order.
    CounterClockwise,
    /// Clockwise: reverse the order.
    Clockwise,
    /// Not a valid polygon: discard the wall.
    Invalid,
}

/// Classifies the corner list (`cbwall.cpp:313-341`).
pub(crate) fn orientation(corners: &[Point]) -> Orientation {
    let n = corners.len();
    if n < 3 {
        return Orientation::Invalid;
    }
    let edge = |from: Point, to: Point| Point {
        x: to.x - from.x,
        y: to.y - from.y,
    };
    let mut heading = vector_angle(edge(corners[n - 1], corners[0]));
    let mut turning_sum = 0.0;
    for pair in corners.windows(2) {
        let e = edge(pair[0], pair[1]);
        turning_sum += vector_angle(rotate(e, -heading));
        heading = vector_angle(e);
    }
    turning_sum += vector_angle(rotate(edge(corners[n - 1], corners[0]), -heading));

    if (turning_sum - 2.0 * PI).abs() < 0.001 {
        Orientation::CounterClockwise
    } else if (turning_sum + 2.0 * PI).abs() < 0.001 {
        Orientation::Clockwise
    } else {
        Orientation::Invalid
    }
}

/// The original's vector angle: `atan2(y, x)`, except that x == 0 gives ±π/2 by the sign of y
/// (−π/2 for the zero vector).
fn vector_angle(v: Point) -> f64 {
    if v.x == 0.0 {
        if v.y > 0.0 {
            PI / 2.0
        } else {
            -PI / 2.0
        }
    } else {
        v.y.atan2(v.x)
    }
}

/// Rotation by `angle` radians, counter-clockwise.
fn rotate(v: Point, angle: f64) -> Point {
    Point {
        x: v.x * angle.cos() - v.y * angle.sin(),
        y: v.x * angle.sin() + v.y * angle.cos(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(list: &[(f64, f64)]) -> Vec<Point> {
        list.iter().map(|&(x, y)| Point { x, y }).collect()
    }

    #[test]
    fn counter_clockwise_square_is_kept() {
        let square = pts(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]);
        assert_eq!(orientation(&square), Orientation::CounterClockwise);
    }

    #[test]
    fn clockwise_triangle_is_reversed() {
        let triangle = pts(&[(0.0, 0.0), (0.0, 2.0), (3.0, 0.0)]);
        assert_eq!(orientation(&triangle), Orientation::Clockwise);
    }

    #[test]
    fn too_few_corners_or_a_bow_tie_are_invalid() {
        assert_eq!(
            orientation(&pts(&[(0.0, 0.0), (1.0, 0.0)])),
            Orientation::Invalid
        );
        // A self-crossing "bow tie": the turns cancel out.
        let bow_tie = pts(&[(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)]);
        assert_eq!(orientation(&bow_tie), Orientation::Invalid);
    }

    #[test]
    fn concave_polygon_counter_clockwise() {
        // An L shape.
        let l_shape = pts(&[
            (0.0, 0.0),
            (2.0, 0.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 2.0),
            (0.0, 2.0),
        ]);
        assert_eq!(orientation(&l_shape), Orientation::CounterClockwise);
        let mut reversed = l_shape;
        reversed.reverse();
        assert_eq!(orientation(&reversed), Orientation::Clockwise);
    }
}
