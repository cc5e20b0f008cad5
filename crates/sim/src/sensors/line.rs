//! The line sensor of the 2026 level (`upstream-2026.md` §2.2, §4.3–4.4; `cbsensor.cpp:458-533`,
//! `cbwall.cpp:285-301`, `cblab.cpp:124-134`): seven floor detectors in a row across the front
//! of the robot, each reporting whether its point is inside a wall polygon.
//!
//! This file is the one place that decides whether the sensor exists: [`LineSensor::at`] gives
//! one at the 2026 level and none at 2022. A robot without it draws nothing for it, sends no
//! `<LineSensor>` and logs none; a robot with it draws 7 uniforms per update, element 0 first,
//! right after the GPS, in every state and whatever `LineSensorTrueProb` is.
//!
//! * Element i sits at robot-frame (0.438, (−i)·0.08 + 3·0.08): element 0 is the leftmost
//!   (+0.24), element 6 the rightmost. Its world position is the centre plus that offset
//!   rotated by the heading, `(x·cosθ − y·sinθ, x·sinθ + y·cosθ)`.
//! * "Inside" is [`Lab::is_inside`], the even–odd crossing test per polygon OR'ed over the lab's
//!   own walls: the border (wall 0) is left out and heights are ignored ([`LineFloor`]).
//! * Noise: for each element, `u = U()`; the bit is the true one if `u < p`, otherwise its
//!   inverse, with `p = LineSensorTrueProb`.
//! * Latency 0, not requestable: the request id `LineSensor` counts against
//!   `NRequestsPerCycle` and changes nothing else ([`REQUEST_ID`]).
use ciberpath_proto::{Compat, Lab, LineReading, Point, Wall, LINE_ELEMENTS};

use crate::kinematics::Pose;
use crate::latency::Latency;
use crate::rng::GlibcRand;

/// Distance of the detectors ahead of the centre (`cbrobot.cpp:98`).
const AHEAD: f64 = 0.438;
/// Lateral spacing of the detectors (`LINESENSORELDIST`).
const SPACING: f64 = 0.08;
/// The request id of the line sensor (`cbrobot.cpp:93`).
pub const REQUEST_ID: &str = "LineSensor";

/// The robot-frame offset of element `i`: (0.438, (−i)·0.08 + 3·0.08), as the original
/// computes it.
fn element_offset(i: usize) -> Point {
    Point {
        x: AHEAD,
        y: -(i as f64) * SPACING + (LINE_ELEMENTS / 2) as f64 * SPACING,
    }
}

/// The world positions of the seven elements at `pose`, element 0 first.
pub fn element_positions(pose: Pose) -> [Point; LINE_ELEMENTS] {
    let (sin, cos) = (pose.theta.sin(), pose.theta.cos());
    std::array::from_fn(|i| {
        let offset = element_offset(i);
        Point {
            x: pose.x + (offset.x * cos - offset.y * sin),
            y: pose.y + (offset.x * sin + offset.y * cos),
        }
    })
}

/// One wall of the floor test, with the box (min, max) of its corners when they are all finite.
#[derive(Debug, Clone, PartialEq)]
struct Polygon {
    wall: Wall,
    bounds: Option<(Point, Point)>,
}

/// A point this far right of a polygon's box is certainly right of every crossing, whatever
/// the rounding of the crossing's x.
const BOX_MARGIN: f64 = 1e-6;

impl Polygon {
    fn new(wall: &Wall) -> Polygon {
        let corners = &wall.corners;
        let finite = corners.iter().all(|c| c.x.is_finite() && c.y.is_finite());
        let bounds = corners.first().filter(|_| finite).map(|&first| {
            corners.iter().fold((first, first), |(lo, hi), c| {
                (
                    Point {
                        x: lo.x.min(c.x),
                        y: lo.y.min(c.y),
                    },
                    Point {
                        x: hi.x.max(c.x),
                        y: hi.y.max(c.y),
                    },
                )
            })
        });
        Polygon {
            wall: wall.clone(),
            bounds,
        }
    }

    /// [`Wall::is_inside`], answered from the box where it certainly says no: outside the box's
    /// rows no edge has exactly one end above `p`, and right of the box `p` is right of every
    /// crossing.
    fn contains(&self, p: Point) -> bool {
        if let Some((lo, hi)) = self.bounds {
            if p.y < lo.y || p.y >= hi.y || p.x > hi.x + BOX_MARGIN {
                return false;
            }
        }
        self.wall.is_inside(p)
    }
}

/// What the line sensor tests against: every wall of the lab file, whatever its height (the
/// border, wall 0 of the simulator, is not among them).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LineFloor {
    polygons: Vec<Polygon>,
}

impl LineFloor {
    /// The floor test of `lab`.
    pub fn new(lab: &Lab) -> LineFloor {
        LineFloor {
            polygons: lab.walls.iter().map(Polygon::new).collect(),
        }
    }

    /// [`Lab::is_inside`] (`cbLab::isInside`): whether `p` is inside any of the walls.
    pub fn is_inside(&self, p: Point) -> bool {
        self.polygons.iter().any(|polygon| polygon.contains(p))
    }

    /// The noiseless reading at `pose`: element i is on when its point is inside a wall.
    pub fn true_reading(&self, pose: Pose) -> LineReading {
        LineReading(element_positions(pose).map(|p| self.is_inside(p)))
    }
}

/// A robot's line sensor: its (latency 0) FIFO.
#[derive(Debug, Clone)]
pub struct LineSensor {
    fifo: Latency<LineReading>,
}

impl LineSensor {
    /// The line sensor a robot has at `compat`: one at 2026, none at 2022.
    pub fn at(compat: Compat) -> Option<LineSensor> {
        match compat {
            Compat::V2022 => None,
            Compat::V2026 => Some(LineSensor {
                fifo: Latency::new(0),
            }),
        }
    }

    /// `cbLineSensor::update`: the true reading at `pose`, then for each element one uniform
    /// draw `u`, keeping the bit when `u < true_prob` and inverting it otherwise.
    pub(crate) fn update(
        &mut self,
        pose: Pose,
        floor: &LineFloor,
        true_prob: f64,
        rng: &mut GlibcRand,
    ) {
        let truth = floor.true_reading(pose);
        let reading = LineReading(truth.0.map(|on| {
            if rng.uniform(0.0, 1.0) < true_prob {
                on
            } else {
                !on
            }
        }));
        self.fifo.push(reading);
    }

    /// The reported reading (an empty FIFO reads all 0).
    pub fn value(&self) -> LineReading {
        self.fifo.read().unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pt(x: f64, y: f64) -> Point {
        Point { x, y }
    }

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64, height: f64) -> Wall {
        Wall {
            height,
            corners: vec![pt(x0, y0), pt(x1, y0), pt(x1, y1), pt(x0, y1)],
        }
    }

    fn floor(walls: Vec<Wall>) -> LineFloor {
        LineFloor::new(&Lab {
            name: "test".into(),
            width: 28.0,
            height: 14.0,
            beacons: Vec::new(),
            targets: Vec::new(),
            walls,
        })
    }

    fn bits(text: &str) -> LineReading {
        LineReading::from_value_text(text).expect("7 bits")
    }

    fn pose(x: f64, y: f64, degrees: f64) -> Pose {
        Pose {
            x,
            y,
            theta: degrees.to_radians(),
        }
    }

    #[test]
    fn elements_run_from_left_to_right_across_the_front() {
        let at = element_positions(pose(5.0, 10.0, 0.0));
        for (i, p) in at.iter().enumerate() {
            assert!((p.x - 5.438).abs() < 1e-15, "{i}: {p:?}");
            assert!(
                (p.y - (10.24 - 0.08 * i as f64)).abs() < 1e-12,
                "{i}: {p:?}"
            );
        }
        // Facing +y, the left is −x.
        let up = element_positions(pose(5.0, 10.0, 90.0));
        assert!((up[0].x - 4.76).abs() < 1e-12 && (up[0].y - 10.438).abs() < 1e-12);
        assert!((up[6].x - 5.24).abs() < 1e-12);
        // Every element is within 0.49945 of the centre, inside the robot (radius 0.5).
        for p in at {
            assert!(((p.x - 5.0).hypot(p.y - 10.0)) < 0.49945);
        }
    }

    #[test]
    fn the_upstream_example_reads_0011100_on_a_horizontal_line() {
        // `upstream-2026.md` §4.3: at (5,10,0°) on the 0.2-wide line y ∈ [9.9, 10.1].
        let line = floor(vec![rect(2.0, 9.9, 8.0, 10.1, 0.0)]);
        assert_eq!(line.true_reading(pose(5.0, 10.0, 0.0)), bits("0011100"));
        // Turned by 90° the detectors lie along the line's width: none ahead on it.
        assert_eq!(line.true_reading(pose(5.0, 10.5, -90.0)), bits("1111111"));
        assert_eq!(line.true_reading(pose(5.0, 11.0, 0.0)), bits("0000000"));
        // The robot left of the line, half over it: the right-hand elements see it.
        assert_eq!(line.true_reading(pose(5.0, 10.16, 0.0)), bits("0000111"));
    }

    #[test]
    fn heights_are_ignored_and_the_border_is_not_a_wall() {
        // A 4-high wall counts like a line.
        let tall = floor(vec![rect(5.3, 9.0, 6.0, 11.0, 4.0)]);
        assert_eq!(tall.true_reading(pose(5.0, 10.0, 0.0)), bits("1111111"));
        // The lab border (0,0)–(28,14) is not part of the floor: a robot anywhere reads 0.
        let empty = floor(Vec::new());
        assert_eq!(empty.true_reading(pose(5.0, 10.0, 0.0)), bits("0000000"));
        assert!(!empty.is_inside(pt(1.0, 1.0)));
    }

    #[test]
    fn rectangles_are_half_open_and_diagonals_are_tested_exactly() {
        let r = floor(vec![rect(1.0, 1.0, 2.0, 2.0, 0.0)]);
        assert!(r.is_inside(pt(1.0, 1.0)), "bottom-left corner is inside");
        assert!(r.is_inside(pt(1.0, 1.5)), "left edge is inside");
        assert!(!r.is_inside(pt(2.0, 1.5)), "right edge is outside");
        assert!(!r.is_inside(pt(1.5, 2.0)), "top edge is outside");
        assert!(r.is_inside(pt(1.999, 1.999)));
        // A `/` diagonal line of rmi-2324/C1 (row 10, col 33), `%g` corners of §1.6.
        let diagonal = floor(vec![Wall {
            height: 0.0,
            corners: vec![
                pt(21.9293, 10.0707),
                pt(22.0707, 9.92929),
                pt(24.0707, 11.9293),
                pt(23.9293, 12.0707),
            ],
        }]);
        assert!(diagonal.is_inside(pt(23.0, 11.0)));
        assert!(diagonal.is_inside(pt(22.05, 10.0)));
        assert!(!diagonal.is_inside(pt(23.0, 11.2)));
        assert!(!diagonal.is_inside(pt(22.0, 11.0)));
        // No corners: never inside.
        let none = floor(vec![Wall {
            height: 0.0,
            corners: Vec::new(),
        }]);
        assert!(!none.is_inside(pt(0.0, 0.0)));
    }

    #[test]
    fn noise_inverts_a_bit_when_its_draw_is_not_below_the_probability() {
        let line = floor(vec![rect(2.0, 9.9, 8.0, 10.1, 0.0)]);
        let at = pose(5.0, 10.0, 0.0);
        for (p, expected) in [(1.0, "0011100"), (0.0, "1100011"), (-1.0, "1100011")] {
            let mut sensor = LineSensor::at(Compat::V2026).expect("2026 has one");
            let mut rng = GlibcRand::new(3);
            sensor.update(at, &line, p, &mut rng);
            assert_eq!(sensor.value(), bits(expected), "p = {p}");
        }
        // p = 0.5: each bit follows its own draw, element 0 first.
        let mut replica = GlibcRand::new(11);
        let truth = bits("0011100");
        let expected = LineReading(std::array::from_fn(|i| {
            (replica.uniform(0.0, 1.0) < 0.5) == truth.0[i]
        }));
        let mut rng = GlibcRand::new(11);
        let mut sensor = LineSensor::at(Compat::V2026).expect("2026 has one");
        sensor.update(at, &line, 0.5, &mut rng);
        assert_eq!(sensor.value(), expected);
        assert_eq!(rng.rand(), replica.rand(), "exactly 7 draws");
        assert!(LineSensor::at(Compat::V2022).is_none());
    }
}
