//! Point queries of the index: `cbLab::wallDistance(p)` and its comparison with a radius, the
//! wall-collision test (`physics.md` §4) and the end-point clearance of `reachableRobot` (§13).
use ciberpath_proto::Point;

use super::{WallIndex, REGISTRATION_MARGIN};
#[cfg(test)]
use crate::geometry::plane::distance;
use crate::geometry::plane::distance_below;

impl WallIndex {
    /// `cbLab::wallDistance(p) < radius`: only the cells within `radius` of `p` are looked at,
    /// and the first side nearer than `radius` decides (equal to
    /// [`Walls::wall_distance`](crate::geometry::Walls::wall_distance)`(p) < radius`).
    pub(crate) fn wall_distance_below(&self, p: Point, radius: f64) -> bool {
        if !self.covers(p) || !radius.is_finite() {
            return self.exact_wall_distance(p) < radius;
        }
        if self.walls.width + self.walls.height < radius {
            return true;
        }
        let reach = radius + REGISTRATION_MARGIN;
        let (cx0, cy0, cx1, cy1) =
            self.cell_range(p.x - reach, p.y - reach, p.x + reach, p.y + reach);
        for cy in cy0..=cy1 {
            for cx in cx0..=cx1 {
                for &e in self.cell_edge_ids(cy * self.nx + cx) {
                    let edge = &self.walls.edges[e as usize];
                    if edge.point_distance_below(p, radius)
                        || (edge.first_of_wall && distance_below(p, edge.a, radius))
                    {
                        return true;
                    }
                }
            }
        }
        false
    }

    /// The core's point distance, when the index cannot give it.
    #[cold]
    #[inline(never)]
    fn exact_wall_distance(&self, p: Point) -> f64 {
        self.walls.wall_distance(p)
    }

    /// `cbLab::wallDistance(p)`: searches rings of cells around `p` until no unvisited side can be
    /// nearer than the best found. (The simulator needs only [`Self::wall_distance_below`]; the
    /// tests check this one too.)
    #[cfg(test)]
    pub(crate) fn wall_distance(&self, p: Point) -> f64 {
        if !self.covers(p) {
            return self.walls.wall_distance(p);
        }
        let mut min = self.walls.width + self.walls.height;
        let cx = ((p.x - self.x0) / self.cell) as usize;
        let cy = ((p.y - self.y0) / self.cell) as usize;
        let mut ring = 0usize;
        loop {
            let (lo_x, hi_x) = (cx.saturating_sub(ring), (cx + ring).min(self.nx - 1));
            let (lo_y, hi_y) = (cy.saturating_sub(ring), (cy + ring).min(self.ny - 1));
            for y in lo_y..=hi_y {
                for x in lo_x..=hi_x {
                    let on_ring = x == lo_x || x == hi_x || y == lo_y || y == hi_y;
                    if !on_ring {
                        continue;
                    }
                    for &e in self.cell_edge_ids(y * self.nx + x) {
                        let edge = &self.walls.edges[e as usize];
                        let d = edge.point_distance(p);
                        if d < min {
                            min = d;
                        }
                        if edge.first_of_wall {
                            let d = distance(p, edge.a);
                            if d < min {
                                min = d;
                            }
                        }
                    }
                }
            }
            let whole = lo_x == 0 && lo_y == 0 && hi_x == self.nx - 1 && hi_y == self.ny - 1;
            // Everything outside the block of rings 0..=ring is at least `clear` away.
            let clear = (p.x - (self.x0 + lo_x as f64 * self.cell))
                .min(self.x0 + (hi_x + 1) as f64 * self.cell - p.x)
                .min(p.y - (self.y0 + lo_y as f64 * self.cell))
                .min(self.y0 + (hi_y + 1) as f64 * self.cell - p.y)
                - REGISTRATION_MARGIN;
            if whole || min <= clear {
                return min;
            }
            ring += 1;
        }
    }
}
