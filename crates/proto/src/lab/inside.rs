//! The point-in-wall test of the 2026 upstream (`upstream-2026.md` §1.4; `cbWall::isInside`,
//! `cbwall.cpp:285-301`, and `cbLab::isInside`, `cblab.cpp:124-134`), used by the line sensor
//! and the line scorers.
//!
//! * **One polygon**: the even–odd crossing test. For each corner i, the edge from corner i−1
//!   (the last corner for i = 0) to corner i counts when exactly one of the two y values is
//!   greater than p.y and p.x is less than the x where the edge crosses the horizontal through p,
//!   `(x_{i−1} − x_i)·(p.y − y_i)/(y_{i−1} − y_i) + x_i` (the original's expression, in its
//!   order). p is inside when an odd number of edges count. For an axis-aligned rectangle this is
//!   the half-open [xmin, xmax) × [ymin, ymax); a wall without corners contains nothing.
//! * **A lab**: the OR over its walls. The heights are ignored, so 4-high walls count as much as
//!   lines. The simulator's border (its wall 0) is never part of a [`Lab`], so it is excluded, as
//!   the original excludes it.
use super::{Lab, Point, Wall};

impl Wall {
    /// Whether `p` lies inside this polygon by the even–odd rule (module documentation).
    pub fn is_inside(&self, p: Point) -> bool {
        let Some(&last) = self.corners.last() else {
            return false;
        };
        let mut inside = false;
        let mut previous = last;
        for &corner in &self.corners {
            let straddles = (corner.y > p.y) != (previous.y > p.y);
            if straddles
                && p.x
                    < (previous.x - corner.x) * (p.y - corner.y) / (previous.y - corner.y)
                        + corner.x
            {
                inside = !inside;
            }
            previous = corner;
        }
        inside
    }
}

impl Lab {
    /// Whether `p` lies inside any of the lab's walls, whatever their height (`upstream-2026.md`
    /// §1.4): the true reading of a line-sensor element.
    pub fn is_inside(&self, p: Point) -> bool {
        self.walls.iter().any(|wall| wall.is_inside(p))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wall(height: f64, corners: &[(f64, f64)]) -> Wall {
        Wall {
            height,
            corners: corners.iter().map(|&(x, y)| Point { x, y }).collect(),
        }
    }

    fn p(x: f64, y: f64) -> Point {
        Point { x, y }
    }

    #[test]
    fn a_rectangle_is_half_open() {
        let line = wall(0.0, &[(0.0, 9.9), (10.0, 9.9), (10.0, 10.1), (0.0, 10.1)]);
        assert!(line.is_inside(p(5.0, 10.0)));
        // Left and bottom edges inside, right and top edges outside.
        assert!(line.is_inside(p(0.0, 10.0)));
        assert!(line.is_inside(p(5.0, 9.9)));
        assert!(!line.is_inside(p(10.0, 10.0)));
        assert!(!line.is_inside(p(5.0, 10.1)));
        assert!(!line.is_inside(p(5.0, 10.2)));
        assert!(!line.is_inside(p(-0.1, 10.0)));
    }

    #[test]
    fn either_winding_and_a_diagonal_count() {
        // The '\' of a Row is listed clockwise: the even–odd rule does not care.
        let a = 0.1 * std::f64::consts::FRAC_PI_4.cos();
        let falling = wall(
            0.0,
            &[
                (4.0 - a, 10.0 - a),
                (4.0 + a, 10.0 + a),
                (6.0 + a, 8.0 + a),
                (6.0 - a, 8.0 - a),
            ],
        );
        assert!(falling.is_inside(p(5.0, 9.0)));
        assert!(falling.is_inside(p(5.05, 9.0)));
        assert!(!falling.is_inside(p(5.2, 9.0)));
        assert!(!falling.is_inside(p(4.5, 9.0)));
        assert!(!wall(4.0, &[]).is_inside(p(0.0, 0.0)));
    }

    #[test]
    fn a_lab_ors_its_walls_whatever_their_height() {
        let lab = Lab {
            walls: vec![
                wall(4.0, &[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]),
                wall(0.0, &[(2.0, 0.0), (3.0, 0.0), (3.0, 1.0), (2.0, 1.0)]),
            ],
            ..Lab::empty("t")
        };
        assert!(lab.is_inside(p(0.5, 0.5)));
        assert!(lab.is_inside(p(2.5, 0.5)));
        assert!(!lab.is_inside(p(1.5, 0.5)));
    }
}
