//! Lines of sight: `cbLab::reachable` and `reachableRobot` (`cblab.cpp:214-231`; `physics.md`
//! §13, `protocol.md` §4.2–4.4), written once over the two wall queries they rest on.
//!
//! [`Sight`] is implemented by the brute-force core ([`Walls`]) and by the index
//! ([`WallIndex`](super::WallIndex)), which answer the two primitive queries with the same
//! results; the challenge outputs and the distance graph use the index, their tests compare it
//! with the core.
use ciberpath_proto::Point;

use super::plane::{angle, PointOps};
use super::walls::Walls;
use super::ROBOT_RADIUS;
use std::f64::consts::FRAC_PI_2;

/// A segment of a ray: from `origin` along bearing `dir`, `length` long. `unit` is the direction
/// as a vector (to rounding), for the index's pre-tests; the original needs only `dir`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SightLine {
    /// Start point.
    pub(crate) origin: Point,
    /// Bearing, as the original computes it for this query.
    pub(crate) dir: f64,
    /// Unit vector along `dir`.
    pub(crate) unit: Point,
    /// Distance from `origin` to the end, `cbPoint::distance`.
    pub(crate) length: f64,
}

impl SightLine {
    /// From `origin` to `to` along `dir`, the bearing of `to` from `origin` in the form the
    /// query's original uses. The unit vector is `(to − origin)/length`, or the direction of
    /// `dir` when the two points coincide.
    pub(crate) fn new(origin: Point, dir: f64, to: Point) -> SightLine {
        let (dx, dy) = (to.x - origin.x, to.y - origin.y);
        let length = (dx * dx + dy * dy).sqrt();
        let unit = if length > 0.0 {
            Point {
                x: dx / length,
                y: dy / length,
            }
        } else {
            Point {
                x: dir.cos(),
                y: dir.sin(),
            }
        };
        SightLine {
            origin,
            dir,
            unit,
            length,
        }
    }

    /// From `origin` along `dir`, `length` long.
    #[cfg(test)]
    pub(crate) fn along(origin: Point, dir: f64, length: f64) -> SightLine {
        SightLine {
            origin,
            dir,
            unit: Point {
                x: dir.cos(),
                y: dir.sin(),
            },
            length,
        }
    }
}

/// The wall queries of lines of sight; see the module documentation.
pub(crate) trait Sight {
    /// The walls (for their corners).
    fn walls(&self) -> &Walls;

    /// `cbLab::wallDistance(p) < limit` (`cblab.cpp:99-110`).
    fn wall_distance_below(&self, p: Point, limit: f64) -> bool;

    /// Whether `cbLab::wallDistance(origin, dir)` — over the walls at least `min_height` high
    /// when given (`wallDistanceAboveHeight`, `cblab.cpp:137-151`) — is a hit nearer than
    /// `sight.length`: `d != −1 && d < length`.
    fn ray_blocked(&self, sight: &SightLine, min_height: Option<f64>) -> bool;

    /// Line of sight from `i` to `f` (`cblab.cpp:214-231`): false iff the ray from `i` towards
    /// `f` meets a wall edge (border included) strictly closer than `f`. Touching `f` exactly
    /// still counts as reachable; a wall behind `f` does not matter.
    fn reachable(&self, i: Point, f: Point) -> bool {
        !self.ray_blocked(&SightLine::new(i, angle(f.minus(i)), f), None)
    }

    /// Line of sight for the robot's body (`cblab.cpp` `reachableRobot`): both ends at least
    /// 0.999·radius from every wall, and the centre line plus the two lines offset sideways by
    /// 0.999·radius all [`reachable`](Self::reachable).
    ///
    /// The tests are pure, so they run cheapest-to-fail first: the centre line, then the ends.
    fn reachable_robot(&self, i: Point, f: Point) -> bool {
        let clearance = ROBOT_RADIUS * 0.999;
        if !self.reachable(i, f) {
            return false;
        }
        if self.wall_distance_below(i, clearance) || self.wall_distance_below(f, clearance) {
            return false;
        }
        let offset = f
            .minus(i)
            .normalized()
            .rotated(FRAC_PI_2)
            .scaled(ROBOT_RADIUS)
            .scaled(0.999);
        self.reachable(i.plus(offset), f.plus(offset))
            && self.reachable(i.minus(offset), f.minus(offset))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::WallIndex;
    use crate::test_labs::{lab, p, rect};
    use ciberpath_proto::Lab;

    /// Both implementations of [`Sight`] of `l`.
    fn both(l: &Lab) -> (Walls, WallIndex) {
        (Walls::new(l), WallIndex::new(l))
    }

    fn check(l: &Lab, test: impl Fn(&dyn Sight)) {
        let (core, index) = both(l);
        test(&core);
        test(&index);
    }

    #[test]
    fn the_border_blocks_the_way_out() {
        check(&lab(28.0, 14.0, vec![]), |w| {
            assert!(!w.reachable(p(1.0, 1.0), p(-1.0, 1.0)));
            assert!(!w.reachable(p(27.0, 13.0), p(27.0, 15.0)));
            assert!(w.reachable(p(1.0, 1.0), p(3.0, 1.0)));
        });
    }

    #[test]
    fn reachable_is_blocked_only_by_a_wall_before_the_target() {
        // Vertical wall piece between cells 0 and 1 of row 0 (x ∈ [1.9, 2.1], y ∈ [0, 2]).
        check(&lab(28.0, 14.0, vec![rect(1.9, 0.0, 2.1, 2.0)]), |w| {
            assert!(!w.reachable(p(1.0, 1.0), p(3.0, 1.0)));
            assert!(!w.reachable(p(3.0, 1.0), p(1.0, 1.0)));
            // A wall behind the target does not matter; neither does one beside the path.
            assert!(w.reachable(p(5.0, 1.0), p(3.0, 1.0)));
            assert!(w.reachable(p(1.0, 3.0), p(3.0, 3.0)));
            assert!(w.reachable(p(1.0, 1.0), p(1.0, 3.0)));
            // Stopping short of the face is fine; reaching into it is not.
            assert!(w.reachable(p(1.0, 1.0), p(1.9, 1.0)));
            assert!(!w.reachable(p(1.0, 1.0), p(1.95, 1.0)));
        });
    }

    #[test]
    fn reachable_robot_needs_clearance_on_both_sides() {
        check(&lab(28.0, 14.0, vec![rect(1.9, 0.0, 2.1, 2.0)]), |w| {
            // The centre line y = 2.3 clears the wall top (y = 2) but the body (radius 0.5)
            // does not.
            assert!(w.reachable(p(1.0, 2.3), p(3.0, 2.3)));
            assert!(!w.reachable_robot(p(1.0, 2.3), p(3.0, 2.3)));
            assert!(w.reachable_robot(p(1.0, 2.6), p(3.0, 2.6)));
            // An end point too close to a wall fails at once.
            assert!(!w.reachable_robot(p(1.5, 5.0), p(1.5, 1.0)));
        });
    }

    #[test]
    fn a_sight_line_between_coincident_points_points_along_its_bearing() {
        let s = SightLine::new(p(1.0, 1.0), -FRAC_PI_2, p(1.0, 1.0));
        assert_eq!(s.length, 0.0);
        assert_eq!(s.unit, p((-FRAC_PI_2).cos(), -1.0));
        let t = SightLine::new(p(1.0, 1.0), 0.0, p(4.0, 5.0));
        assert_eq!((t.length, t.unit), (5.0, p(0.6, 0.8)));
    }
}
