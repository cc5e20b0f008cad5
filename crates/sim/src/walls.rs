//! The lab's walls as the simulator sees them, and the original's lab-wide queries evaluated by
//! brute force (`physics.md` §1.3–1.5, §4, §5, §8; `cblab.cpp`, `cbwall.cpp`).
//!
//! Wall 0 is the zero-thickness border polygon (0,0), (0,H), (W,H), (W,0), height 4.0; the lab's
//! own walls follow in creation order. Each wall's sides are stored in the order the original
//! visits them: first the side from the last corner to corner 0, then corner 0 → 1, and so on.
//!
//! The `*_reference` functions are the loops of `cbLab` transcribed one to one, including their
//! NaN behaviour (a NaN that arrives while the minimum is still "none" sticks). They define the
//! results; [`crate::spatial`] computes the same numbers faster.
use ciberpath_proto::{Lab, Point};

use crate::geometry::{corner_in_cone, distance, normalize_loops, Edge, PI_6};

/// Height of the border wall (`cbWall()` default).
pub const BORDER_HEIGHT: f64 = 4.0;

/// One wall: a range of [`LabGeometry::edges`] and of [`LabGeometry::corners`].
#[derive(Debug, Clone, PartialEq)]
pub struct WallSpan {
    /// Wall height.
    pub height: f64,
    /// Index of the wall's first side in `edges`.
    pub first_edge: usize,
    /// Index of the wall's first corner in `corners`.
    pub first_corner: usize,
    /// Number of corners (= number of sides).
    pub len: usize,
}

/// All walls of a lab, border first, with per-side data precomputed.
#[derive(Debug, Clone, PartialEq)]
pub struct LabGeometry {
    /// Lab width.
    pub width: f64,
    /// Lab height.
    pub height: f64,
    /// Walls in the original's order (border = wall 0).
    pub walls: Vec<WallSpan>,
    /// All sides, wall by wall, each wall starting with its last-corner → corner-0 side.
    pub edges: Vec<Edge>,
    /// All corners, wall by wall, in corner order.
    pub corners: Vec<Point>,
}

impl LabGeometry {
    /// Builds the wall list of `lab`: the border polygon, then `lab.walls`. Walls with no corners
    /// are kept (they never answer a query), as the original would not create them.
    pub fn new(lab: &Lab) -> LabGeometry {
        let (w, h) = (lab.width, lab.height);
        let border = [
            Point { x: 0.0, y: 0.0 },
            Point { x: 0.0, y: h },
            Point { x: w, y: h },
            Point { x: w, y: 0.0 },
        ];
        let mut geometry = LabGeometry {
            width: w,
            height: h,
            walls: Vec::with_capacity(lab.walls.len() + 1),
            edges: Vec::new(),
            corners: Vec::new(),
        };
        geometry.push_wall(&border, BORDER_HEIGHT);
        for wall in &lab.walls {
            geometry.push_wall(&wall.corners, wall.height);
        }
        geometry
    }

    fn push_wall(&mut self, corners: &[Point], height: f64) {
        let span = WallSpan {
            height,
            first_edge: self.edges.len(),
            first_corner: self.corners.len(),
            len: corners.len(),
        };
        if let Some(&last) = corners.last() {
            let mut a = last;
            for (i, &b) in corners.iter().enumerate() {
                self.edges.push(Edge::new(a, b, height, i == 0));
                a = b;
            }
        }
        self.corners.extend_from_slice(corners);
        self.walls.push(span);
    }

    /// The sides of wall `w`.
    pub fn wall_edges(&self, w: &WallSpan) -> &[Edge] {
        &self.edges[w.first_edge..w.first_edge + w.len]
    }

    /// `cbLab::wallDistance(p)` (`cblab.cpp:99-110`): the distance from `p` to the nearest wall
    /// boundary, starting from the upper bound width + height.
    pub fn wall_distance_reference(&self, p: Point) -> f64 {
        let mut min = self.width + self.height;
        for wall in &self.walls {
            let edges = self.wall_edges(wall);
            let Some(first) = edges.first() else {
                continue;
            };
            // cbWall::distance(p): starts from the distance to the last corner.
            let mut wall_min = distance(p, first.a);
            for edge in edges {
                let dist = edge.point_distance(p);
                if dist < wall_min {
                    wall_min = dist;
                }
            }
            if wall_min < min {
                min = wall_min;
            }
        }
        min
    }

    /// `cbLab::wallDistance(p, dir)` (`cblab.cpp:117-129`), or `wallDistanceAboveHeight` when
    /// `min_height` is given (walls lower than it are skipped): the nearest hit along the ray, or
    /// −1 when no side qualifies.
    pub fn ray_distance_reference(&self, p: Point, dir: f64, min_height: Option<f64>) -> f64 {
        let theta = normalize_loops(dir);
        let tan_theta = theta.tan();
        let mut min = -1.0;
        for wall in &self.walls {
            if let Some(h) = min_height {
                if wall.height < h {
                    continue;
                }
            }
            // cbWall::distance(p, θ).
            let mut wall_min = -1.0;
            for edge in self.wall_edges(wall) {
                if let Some(dist) = edge.ray_distance(p, theta, tan_theta) {
                    if wall_min == -1.0 || dist < wall_min {
                        wall_min = dist;
                    }
                }
            }
            let dist = wall_min;
            if dist != -1.0 && (min == -1.0 || dist < min) {
                min = dist;
            }
        }
        min
    }

    /// The wall part of an IR sensor at `p` with axis `psi` (`cbsensor.cpp:332-346`): rays at ψ,
    /// ψ+π/6, ψ−π/6, then the corners within ±π/6, combined with `dist != −1 && (min == −1 ||
    /// dist < min)`.
    pub fn ir_walls_reference(&self, p: Point, psi: f64) -> f64 {
        let mut min = self.ray_distance_reference(p, psi, None);
        let candidates = [
            self.ray_distance_reference(p, psi + PI_6, None),
            self.ray_distance_reference(p, psi - PI_6, None),
            self.corner_distance_reference(p, psi, PI_6),
        ];
        for dist in candidates {
            if dist != -1.0 && (min == -1.0 || dist < min) {
                min = dist;
            }
        }
        min
    }

    /// `cbLab::cornerDistance(p, dir, range)` (`cblab.cpp:159-169`): the nearest wall corner seen
    /// within ±`range` of `dir`, or −1.
    pub fn corner_distance_reference(&self, p: Point, dir: f64, range: f64) -> f64 {
        let mut min = -1.0;
        for wall in &self.walls {
            let corners = &self.corners[wall.first_corner..wall.first_corner + wall.len];
            let mut wall_min = -1.0;
            for &corner in corners {
                if !corner_in_cone(p, dir, range, corner) {
                    continue;
                }
                let dist = distance(p, corner);
                if wall_min == -1.0 || dist < wall_min {
                    wall_min = dist;
                }
            }
            let dist = wall_min;
            if dist != -1.0 && (min == -1.0 || dist < min) {
                min = dist;
            }
        }
        min
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ciberpath_proto::Wall;

    fn pt(x: f64, y: f64) -> Point {
        Point { x, y }
    }

    /// A 4 × 2 lab with one 0.2-thick wall at x = 2 over the bottom cell.
    fn small_lab() -> Lab {
        Lab {
            name: "t".into(),
            width: 4.0,
            height: 2.0,
            beacons: vec![],
            targets: vec![],
            walls: vec![Wall {
                height: 4.0,
                corners: vec![pt(1.9, 0.0), pt(2.1, 0.0), pt(2.1, 1.0), pt(1.9, 1.0)],
            }],
        }
    }

    #[test]
    fn border_is_wall_zero_and_sides_start_at_the_last_corner() {
        let g = LabGeometry::new(&small_lab());
        assert_eq!(g.walls.len(), 2);
        assert_eq!(g.edges[0].a, pt(4.0, 0.0));
        assert_eq!(g.edges[0].b, pt(0.0, 0.0));
        assert!(g.edges[0].first_of_wall && !g.edges[1].first_of_wall);
        assert_eq!(g.edges[4].a, pt(1.9, 1.0));
    }

    #[test]
    fn wall_distance_sees_the_thin_border_and_thick_walls() {
        let g = LabGeometry::new(&small_lab());
        assert_eq!(g.wall_distance_reference(pt(1.0, 1.5)), 0.5);
        assert!((g.wall_distance_reference(pt(1.0, 0.5)) - 0.5).abs() < 1e-12);
        assert!((g.wall_distance_reference(pt(2.0, 1.5)) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn rays_hit_the_nearest_face() {
        let g = LabGeometry::new(&small_lab());
        let d = g.ray_distance_reference(pt(1.0, 0.5), 0.0, None);
        assert!((d - 0.9).abs() < 1e-12, "{d}");
        let up = g.ray_distance_reference(pt(1.0, 0.5), std::f64::consts::FRAC_PI_2, None);
        assert!((up - 1.5).abs() < 1e-12, "{up}");
        // Walls of height 4 do not hide a beacon of height 5.
        assert_eq!(g.ray_distance_reference(pt(1.0, 0.5), 0.0, Some(5.0)), -1.0);
    }

    #[test]
    fn corners_in_the_cone() {
        let g = LabGeometry::new(&small_lab());
        let d = g.corner_distance_reference(pt(1.0, 0.5), 0.0, crate::geometry::PI_6);
        // Corners (1.9, 1.0) and (1.9, 0.0) are at ±29.05° and 1.0296 away.
        assert!((d - (0.81f64 + 0.25).sqrt()).abs() < 1e-12, "{d}");
    }
}
