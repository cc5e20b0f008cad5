//! The core: the lab's walls and the original's lab-wide wall queries, evaluated by brute force
//! (`physics.md` §1.3, §4, §5, §8, §13; `cblab.cpp`, `cbwall.cpp`).
//!
//! Wall 0 is the zero-thickness border polygon (0,0), (0,H), (W,H), (W,0), height 4.0; the lab's
//! own walls follow in file order. Only polygon edges are obstacles, never interiors. Each wall's
//! sides are stored in the order the original visits them: first the side from the last corner
//! to corner 0, then corner 0 → 1, and so on.
//!
//! The queries are the loops of `cbLab` transcribed one to one, including their NaN behaviour (a
//! NaN that arrives while the minimum is still "none" sticks). They define the results:
//! [`WallIndex`](super::WallIndex) computes the same numbers faster, and falls back to these
//! whenever it cannot prove it would.
use ciberpath_proto::{Lab, Point};

use super::edge::{corner_in_cone, Edge};
use super::plane::distance;
use super::sight::{Sight, SightLine};
use crate::cmath::{normalize_loops, PI_6};

/// Height of the border wall (`cbWall()` default).
const BORDER_HEIGHT: f64 = 4.0;

/// One wall: a range of [`Walls::edges`] and of [`Walls::corners`].
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct WallSpan {
    /// Wall height.
    pub(crate) height: f64,
    /// Index of the wall's first side in `edges`.
    first_edge: usize,
    /// Index of the wall's first corner in `corners`.
    first_corner: usize,
    /// Number of corners (= number of sides).
    len: usize,
}

/// All walls of a lab, border first, with per-side data precomputed.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Walls {
    /// Lab width.
    pub(crate) width: f64,
    /// Lab height.
    pub(crate) height: f64,
    /// Walls in the original's order (border = wall 0).
    pub(crate) walls: Vec<WallSpan>,
    /// All sides, wall by wall, each wall starting with its last-corner → corner-0 side.
    pub(crate) edges: Vec<Edge>,
    /// All corners, wall by wall, in corner order.
    pub(crate) corners: Vec<Point>,
}

impl Walls {
    /// The wall list of `lab`: the border polygon, then `lab.walls`. Walls with no corners are
    /// kept (they never answer a query), as the original would not create them.
    pub(crate) fn new(lab: &Lab) -> Walls {
        let (w, h) = (lab.width, lab.height);
        let border = [
            Point { x: 0.0, y: 0.0 },
            Point { x: 0.0, y: h },
            Point { x: w, y: h },
            Point { x: w, y: 0.0 },
        ];
        let mut walls = Walls {
            width: w,
            height: h,
            walls: Vec::with_capacity(lab.walls.len() + 1),
            edges: Vec::new(),
            corners: Vec::new(),
        };
        walls.push_wall(&border, BORDER_HEIGHT);
        for wall in &lab.walls {
            walls.push_wall(&wall.corners, wall.height);
        }
        walls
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
    fn wall_edges(&self, w: &WallSpan) -> &[Edge] {
        &self.edges[w.first_edge..w.first_edge + w.len]
    }

    /// The corners of wall `w`.
    fn wall_corners(&self, w: &WallSpan) -> &[Point] {
        &self.corners[w.first_corner..w.first_corner + w.len]
    }

    /// The corners of wall number `index` (0 = border), in corner order; empty past the end.
    pub(crate) fn corners_of(&self, index: usize) -> &[Point] {
        self.walls.get(index).map_or(&[], |w| self.wall_corners(w))
    }

    /// `cbLab::wallDistance(p)` (`cblab.cpp:99-110`): the distance from `p` to the nearest wall
    /// boundary, starting from the upper bound width + height.
    pub(crate) fn wall_distance(&self, p: Point) -> f64 {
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
    pub(crate) fn ray_distance(&self, p: Point, dir: f64, min_height: Option<f64>) -> f64 {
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
    pub(crate) fn ir_walls(&self, p: Point, psi: f64) -> f64 {
        let mut min = self.ray_distance(p, psi, None);
        let candidates = [
            self.ray_distance(p, psi + PI_6, None),
            self.ray_distance(p, psi - PI_6, None),
            self.corner_distance(p, psi, PI_6),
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
    pub(crate) fn corner_distance(&self, p: Point, dir: f64, range: f64) -> f64 {
        let mut min = -1.0;
        for wall in &self.walls {
            let mut wall_min = -1.0;
            for &corner in self.wall_corners(wall) {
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

impl Sight for Walls {
    fn walls(&self) -> &Walls {
        self
    }

    fn wall_distance_below(&self, p: Point, limit: f64) -> bool {
        self.wall_distance(p) < limit
    }

    fn ray_blocked(&self, sight: &SightLine, min_height: Option<f64>) -> bool {
        let hit = self.ray_distance(sight.origin, sight.dir, min_height);
        hit != -1.0 && hit < sight.length
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_labs::{lab, p, rect};
    use std::f64::consts::{FRAC_PI_2, PI};

    /// A 4 × 2 lab with one 0.2-thick wall at x = 2 over the bottom cell.
    fn small_lab() -> Lab {
        lab(4.0, 2.0, vec![rect(1.9, 0.0, 2.1, 1.0)])
    }

    #[test]
    fn border_is_wall_zero_and_sides_start_at_the_last_corner() {
        let g = Walls::new(&small_lab());
        assert_eq!(g.walls.len(), 2);
        assert_eq!(g.edges[0].a, p(4.0, 0.0));
        assert_eq!(g.edges[0].b, p(0.0, 0.0));
        assert!(g.edges[0].first_of_wall && !g.edges[1].first_of_wall);
        assert_eq!(g.edges[4].a, p(1.9, 1.0));
        assert_eq!(
            g.corners_of(0),
            &[p(0.0, 0.0), p(0.0, 2.0), p(4.0, 2.0), p(4.0, 0.0)]
        );
        assert!(g.corners_of(2).is_empty());
    }

    #[test]
    fn wall_distance_sees_the_thin_border_and_thick_walls() {
        let g = Walls::new(&small_lab());
        assert_eq!(g.wall_distance(p(1.0, 1.5)), 0.5);
        assert!((g.wall_distance(p(1.0, 0.5)) - 0.5).abs() < 1e-12);
        assert!((g.wall_distance(p(2.0, 1.5)) - 0.5).abs() < 1e-12);
        let open = Walls::new(&lab(28.0, 14.0, vec![]));
        assert_eq!(open.wall_distance(p(1.0, 1.0)), 1.0);
    }

    #[test]
    fn rays_hit_the_nearest_face() {
        let g = Walls::new(&small_lab());
        let d = g.ray_distance(p(1.0, 0.5), 0.0, None);
        assert!((d - 0.9).abs() < 1e-12, "{d}");
        let up = g.ray_distance(p(1.0, 0.5), FRAC_PI_2, None);
        assert!((up - 1.5).abs() < 1e-12, "{up}");
        // Walls of height 4 do not hide a beacon of height 5.
        assert_eq!(g.ray_distance(p(1.0, 0.5), 0.0, Some(5.0)), -1.0);
        // Bearings outside [−π, π] are folded first; a ray away from the wall meets the border.
        let folded = g.ray_distance(p(1.0, 0.5), 2.0 * PI, None);
        assert!((folded - 0.9).abs() < 1e-12, "{folded}");
        assert_eq!(g.ray_distance(p(1.0, 0.5), PI, None), 1.0);
        assert_eq!(g.ray_distance(p(1.0, 0.5), -FRAC_PI_2, None), 0.5);
    }

    #[test]
    fn corners_in_the_cone() {
        let g = Walls::new(&small_lab());
        let d = g.corner_distance(p(1.0, 0.5), 0.0, PI_6);
        // Corners (1.9, 1.0) and (1.9, 0.0) are at ±29.05° and 1.0296 away.
        assert!((d - (0.81f64 + 0.25).sqrt()).abs() < 1e-12, "{d}");
    }
}
