//! A uniform-grid spatial index over the lab's wall sides and corners that answers the queries of
//! [`crate::walls`] with the same results, faster (`physics.md` §4, §5, §8).
//!
//! **Exactness.** The index only decides *which* sides and corners are evaluated; each one that
//! is evaluated goes through the original's formula ([`crate::geometry::Edge::point_distance`],
//! [`crate::geometry::Edge::ray_distance`], [`corner_in_cone`]). Culling is conservative:
//!
//! * every side and corner is registered in every cell its bounding box touches, grown by
//!   [`REGISTRATION_MARGIN`];
//! * rays walk the cells they cross in order (Amanatides–Woo) and stop only once the nearest hit
//!   found is closer than the entry of the next cell by [`STOP_MARGIN`], which is far more than
//!   the rounding error of the tan formulation;
//! * inside a cell, [`crate::geometry::Edge::classify_ray`] / [`classify_corner`] reject only what the exact
//!   angular tests certainly reject, and send borderline cases to the exact test.
//!
//! The minimum of the evaluated values is therefore the minimum the brute-force loops compute.
//! The one order-dependent behaviour of those loops — a NaN distance that becomes sticky when it
//! arrives first — is handled by falling back to the brute-force loop whenever a NaN appears, as
//! it does for points outside the indexed area, non-finite input, or a cone direction outside
//! [−π, π]. `tests/spatial_index.rs` checks index == brute force bit for bit on random poses in
//! all official labs.
use ciberpath_proto::Point;

use crate::geometry::{
    angle_to, classify_corner, corner_in_cone, distance, normalize_loops, Class, PI, PI_6,
};
use crate::walls::LabGeometry;

/// Side length of a grid cell, in lab units.
const CELL: f64 = 1.0;
/// Growth of each bounding box when registering it, in lab units (relative to coordinate size).
const REGISTRATION_MARGIN: f64 = 1e-6;
/// How much closer than the next cell's entry a hit must be before a ray stops walking.
const STOP_MARGIN: f64 = 0.01;
/// Upper bound on the number of cells (larger labs get larger cells).
const MAX_CELLS: usize = 1 << 20;

/// The index: for every cell, the sides and the corners that may lie in it.
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialIndex {
    x0: f64,
    y0: f64,
    cell: f64,
    nx: usize,
    ny: usize,
    /// CSR offsets into `edge_ids`, one per cell plus one.
    edge_start: Vec<u32>,
    edge_ids: Vec<u32>,
    /// CSR offsets into `corner_ids`.
    corner_start: Vec<u32>,
    corner_ids: Vec<u32>,
    /// False when the geometry is not finite: every query then uses the brute-force loops.
    usable: bool,
}

/// Result of walking one ray through the index.
enum Walk {
    /// The nearest hit (−1 = none), equal to the brute-force result.
    Done(f64),
    /// The index cannot answer exactly: use the brute-force loop.
    Fallback,
}

impl SpatialIndex {
    /// Builds the index of `geometry`.
    pub fn new(geometry: &LabGeometry) -> SpatialIndex {
        let finite = geometry
            .corners
            .iter()
            .all(|c| c.x.is_finite() && c.y.is_finite())
            && geometry.width.is_finite()
            && geometry.height.is_finite();
        if !finite {
            return SpatialIndex::unusable();
        }
        let (mut xmin, mut ymin) = (0.0f64.min(geometry.width), 0.0f64.min(geometry.height));
        let (mut xmax, mut ymax) = (0.0f64.max(geometry.width), 0.0f64.max(geometry.height));
        for c in &geometry.corners {
            xmin = xmin.min(c.x);
            ymin = ymin.min(c.y);
            xmax = xmax.max(c.x);
            ymax = ymax.max(c.y);
        }
        let (x0, y0) = (xmin - 1.0, ymin - 1.0);
        let (w, h) = (xmax + 1.0 - x0, ymax + 1.0 - y0);
        let mut cell = CELL;
        while (w / cell).ceil() * (h / cell).ceil() > MAX_CELLS as f64 {
            cell *= 2.0;
        }
        let nx = ((w / cell).ceil() as usize).max(1);
        let ny = ((h / cell).ceil() as usize).max(1);
        let mut index = SpatialIndex {
            x0,
            y0,
            cell,
            nx,
            ny,
            edge_start: Vec::new(),
            edge_ids: Vec::new(),
            corner_start: Vec::new(),
            corner_ids: Vec::new(),
            usable: true,
        };
        let margin = REGISTRATION_MARGIN
            * (1.0 + xmax.abs().max(xmin.abs()).max(ymax.abs()).max(ymin.abs()));
        let edge_boxes: Vec<(f64, f64, f64, f64)> = geometry
            .edges
            .iter()
            .map(|e| {
                (
                    e.a.x.min(e.b.x),
                    e.a.y.min(e.b.y),
                    e.a.x.max(e.b.x),
                    e.a.y.max(e.b.y),
                )
            })
            .collect();
        let corner_boxes: Vec<(f64, f64, f64, f64)> = geometry
            .corners
            .iter()
            .map(|c| (c.x, c.y, c.x, c.y))
            .collect();
        let (s, ids) = index.bucket(&edge_boxes, margin);
        index.edge_start = s;
        index.edge_ids = ids;
        let (s, ids) = index.bucket(&corner_boxes, margin);
        index.corner_start = s;
        index.corner_ids = ids;
        index
    }

    fn unusable() -> SpatialIndex {
        SpatialIndex {
            x0: 0.0,
            y0: 0.0,
            cell: CELL,
            nx: 0,
            ny: 0,
            edge_start: vec![0],
            edge_ids: Vec::new(),
            corner_start: vec![0],
            corner_ids: Vec::new(),
            usable: false,
        }
    }

    /// Cell range `(cx0, cy0, cx1, cy1)` (inclusive, clamped) covering a box.
    fn cell_range(
        &self,
        xmin: f64,
        ymin: f64,
        xmax: f64,
        ymax: f64,
    ) -> (usize, usize, usize, usize) {
        let clamp = |v: f64, n: usize| -> usize {
            if v <= 0.0 {
                0
            } else {
                (v as usize).min(n - 1)
            }
        };
        (
            clamp(((xmin - self.x0) / self.cell).floor(), self.nx),
            clamp(((ymin - self.y0) / self.cell).floor(), self.ny),
            clamp(((xmax - self.x0) / self.cell).floor(), self.nx),
            clamp(((ymax - self.y0) / self.cell).floor(), self.ny),
        )
    }

    /// Counting sort of items into the cells their grown boxes touch (CSR).
    fn bucket(&self, boxes: &[(f64, f64, f64, f64)], margin: f64) -> (Vec<u32>, Vec<u32>) {
        let cells = self.nx * self.ny;
        let mut count = vec![0u32; cells + 1];
        let ranges: Vec<_> = boxes
            .iter()
            .map(|&(x0, y0, x1, y1)| {
                self.cell_range(x0 - margin, y0 - margin, x1 + margin, y1 + margin)
            })
            .collect();
        for &(cx0, cy0, cx1, cy1) in &ranges {
            for cy in cy0..=cy1 {
                for cx in cx0..=cx1 {
                    count[cy * self.nx + cx + 1] += 1;
                }
            }
        }
        for i in 0..cells {
            count[i + 1] += count[i];
        }
        let mut fill = count.clone();
        let mut ids = vec![0u32; count[cells] as usize];
        for (item, &(cx0, cy0, cx1, cy1)) in ranges.iter().enumerate() {
            for cy in cy0..=cy1 {
                for cx in cx0..=cx1 {
                    let c = cy * self.nx + cx;
                    ids[fill[c] as usize] = item as u32;
                    fill[c] += 1;
                }
            }
        }
        (count, ids)
    }

    #[inline]
    fn cell_edges(&self, c: usize) -> &[u32] {
        &self.edge_ids[self.edge_start[c] as usize..self.edge_start[c + 1] as usize]
    }

    #[inline]
    fn cell_corners(&self, c: usize) -> &[u32] {
        &self.corner_ids[self.corner_start[c] as usize..self.corner_start[c + 1] as usize]
    }

    /// True when `p` is finite and inside the indexed area.
    #[inline]
    fn covers(&self, p: Point) -> bool {
        self.usable
            && p.x > self.x0
            && p.y > self.y0
            && p.x < self.x0 + self.nx as f64 * self.cell
            && p.y < self.y0 + self.ny as f64 * self.cell
    }

    /// `cbLab::wallDistance(p) < radius`, the wall-collision test of `physics.md` §4.
    pub fn collides(&self, geometry: &LabGeometry, p: Point, radius: f64) -> bool {
        if !self.covers(p) || !radius.is_finite() {
            return geometry.wall_distance_reference(p) < radius;
        }
        if geometry.width + geometry.height < radius {
            return true;
        }
        let reach = radius + REGISTRATION_MARGIN;
        let (cx0, cy0, cx1, cy1) =
            self.cell_range(p.x - reach, p.y - reach, p.x + reach, p.y + reach);
        for cy in cy0..=cy1 {
            for cx in cx0..=cx1 {
                for &e in self.cell_edges(cy * self.nx + cx) {
                    let edge = &geometry.edges[e as usize];
                    if edge.point_distance(p) < radius
                        || (edge.first_of_wall && distance(p, edge.a) < radius)
                    {
                        return true;
                    }
                }
            }
        }
        false
    }

    /// `cbLab::wallDistance(p)`: searches rings of cells around `p` until no unvisited side can be
    /// nearer than the best found.
    pub fn wall_distance(&self, geometry: &LabGeometry, p: Point) -> f64 {
        if !self.covers(p) {
            return geometry.wall_distance_reference(p);
        }
        let mut min = geometry.width + geometry.height;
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
                    for &e in self.cell_edges(y * self.nx + x) {
                        let edge = &geometry.edges[e as usize];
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

    /// `cbLab::wallDistance(p, dir)` / `wallDistanceAboveHeight` (−1 = no hit), equal to
    /// [`LabGeometry::ray_distance_reference`]. `d` is the unit vector of `dir` (to rounding).
    pub fn ray_distance(
        &self,
        geometry: &LabGeometry,
        p: Point,
        dir: f64,
        d: Point,
        min_height: Option<f64>,
    ) -> f64 {
        match self.walk(geometry, p, dir, d, min_height, None) {
            Walk::Done(v) => v,
            Walk::Fallback => geometry.ray_distance_reference(p, dir, min_height),
        }
    }

    /// The beacon occlusion test (`cbsensor.cpp:252-254`): is there a hit, on walls at least
    /// `min_height` high, nearer than `limit`? Same answer as
    /// `h = ray_distance_reference(..); h != −1 && h < limit`.
    pub fn ray_blocked(
        &self,
        geometry: &LabGeometry,
        p: Point,
        dir: f64,
        d: Point,
        min_height: f64,
        limit: f64,
    ) -> bool {
        let hit = match self.walk(geometry, p, dir, d, Some(min_height), Some(limit)) {
            Walk::Done(v) => v,
            Walk::Fallback => geometry.ray_distance_reference(p, dir, Some(min_height)),
        };
        hit != -1.0 && hit < limit
    }

    /// Walks the cells crossed by the ray. Stops once the best hit is nearer than the next cell's
    /// entry (minus [`STOP_MARGIN`]); with `enough`, also as soon as `hit < enough` is decided
    /// (the returned value is then only good for that comparison).
    fn walk(
        &self,
        geometry: &LabGeometry,
        p: Point,
        dir: f64,
        d: Point,
        min_height: Option<f64>,
        enough: Option<f64>,
    ) -> Walk {
        if !self.covers(p) || !dir.is_finite() || !d.x.is_finite() || !d.y.is_finite() {
            return Walk::Fallback;
        }
        let theta = normalize_loops(dir);
        let tan_theta = theta.tan();
        let mut cx = ((p.x - self.x0) / self.cell) as usize;
        let mut cy = ((p.y - self.y0) / self.cell) as usize;
        let (step_x, mut t_max_x, t_delta_x) = axis_setup(p.x, d.x, self.x0, self.cell, cx);
        let (step_y, mut t_max_y, t_delta_y) = axis_setup(p.y, d.y, self.y0, self.cell, cy);
        let mut best = -1.0f64;
        loop {
            for &e in self.cell_edges(cy * self.nx + cx) {
                let edge = &geometry.edges[e as usize];
                if let Some(h) = min_height {
                    if edge.height < h {
                        continue;
                    }
                }
                let dist = match edge.classify_ray(p, d) {
                    Class::Out => continue,
                    Class::In => edge.line_intersection_distance(p, theta, tan_theta),
                    Class::Borderline => match edge.ray_distance(p, theta, tan_theta) {
                        Some(v) => v,
                        None => continue,
                    },
                };
                if dist.is_nan() {
                    return Walk::Fallback;
                }
                if best == -1.0 || dist < best {
                    best = dist;
                }
            }
            let t_exit = t_max_x.min(t_max_y);
            if best != -1.0 && best <= t_exit - STOP_MARGIN {
                return Walk::Done(best);
            }
            if let Some(limit) = enough {
                // Only `hit < limit` is asked: decided once a hit is below it, or once nothing
                // unvisited can be.
                if (best != -1.0 && best < limit) || t_exit - STOP_MARGIN > limit {
                    return Walk::Done(best);
                }
            }
            if t_max_x < t_max_y {
                if step_x > 0 {
                    cx += 1;
                    if cx >= self.nx {
                        return Walk::Done(best);
                    }
                } else {
                    if cx == 0 {
                        return Walk::Done(best);
                    }
                    cx -= 1;
                }
                t_max_x += t_delta_x;
            } else {
                if t_max_y == f64::INFINITY {
                    return Walk::Done(best);
                }
                if step_y > 0 {
                    cy += 1;
                    if cy >= self.ny {
                        return Walk::Done(best);
                    }
                } else {
                    if cy == 0 {
                        return Walk::Done(best);
                    }
                    cy -= 1;
                }
                t_max_y += t_delta_y;
            }
        }
    }

    /// The wall part of one IR sensor (`cbsensor.cpp:332-346`): the minimum of the rays at ψ,
    /// ψ+π/6 and ψ−π/6 and of the corners within ±π/6, combined with the original's `−1`/`<`
    /// logic. `d` is the unit vector of `psi`.
    pub fn ir_walls(&self, geometry: &LabGeometry, p: Point, psi: f64, d: Point) -> f64 {
        // Unit vectors of ψ ± π/6 by rotation (only used by the conservative pre-tests).
        let (s, c) = (0.5f64, 0.866_025_403_784_438_6f64);
        let d_plus = Point {
            x: d.x * c - d.y * s,
            y: d.x * s + d.y * c,
        };
        let d_minus = Point {
            x: d.x * c + d.y * s,
            y: -d.x * s + d.y * c,
        };
        let mut min = self.ray_distance(geometry, p, psi, d, None);
        let dist = self.ray_distance(geometry, p, psi + PI_6, d_plus, None);
        if dist != -1.0 && (min == -1.0 || dist < min) {
            min = dist;
        }
        let dist = self.ray_distance(geometry, p, psi - PI_6, d_minus, None);
        if dist != -1.0 && (min == -1.0 || dist < min) {
            min = dist;
        }
        // Corners only matter when nearer than the rays' minimum.
        if min.is_nan() {
            return min;
        }
        if min == -1.0 || !self.covers(p) || !(-PI..=PI).contains(&psi) || !d.x.is_finite() {
            let dist = geometry.corner_distance_reference(p, psi, PI_6);
            if dist != -1.0 && (min == -1.0 || dist < min) {
                min = dist;
            }
            return min;
        }
        if let Some(dist) = self.nearest_corner_below(geometry, p, psi, d, d_plus, d_minus, min) {
            if dist < min {
                min = dist;
            }
        }
        min
    }

    /// The nearest corner within ±π/6 of `psi` that is nearer than `limit`, if any.
    #[allow(clippy::too_many_arguments)]
    fn nearest_corner_below(
        &self,
        geometry: &LabGeometry,
        p: Point,
        psi: f64,
        d: Point,
        d_plus: Point,
        d_minus: Point,
        limit: f64,
    ) -> Option<f64> {
        // Bounding box of the circular sector of radius `limit` and half-angle π/6.
        let r = limit * (1.0 + 1e-9) + REGISTRATION_MARGIN;
        let (mut xmin, mut ymin, mut xmax, mut ymax) = (p.x, p.y, p.x, p.y);
        let mut include = |u: Point| {
            xmin = xmin.min(p.x + r * u.x);
            xmax = xmax.max(p.x + r * u.x);
            ymin = ymin.min(p.y + r * u.y);
            ymax = ymax.max(p.y + r * u.y);
        };
        include(d_plus);
        include(d_minus);
        const COS_CONE: f64 = 0.866_025_403_784_438_6 - 1e-6;
        for axis in [
            Point { x: 1.0, y: 0.0 },
            Point { x: -1.0, y: 0.0 },
            Point { x: 0.0, y: 1.0 },
            Point { x: 0.0, y: -1.0 },
        ] {
            if d.x * axis.x + d.y * axis.y >= COS_CONE {
                include(axis);
            }
        }
        let m = REGISTRATION_MARGIN;
        let (cx0, cy0, cx1, cy1) = self.cell_range(xmin - m, ymin - m, xmax + m, ymax + m);
        let mut best: Option<f64> = None;
        for cy in cy0..=cy1 {
            for cx in cx0..=cx1 {
                for &k in self.cell_corners(cy * self.nx + cx) {
                    let corner = geometry.corners[k as usize];
                    let seen = match classify_corner(p, d, corner) {
                        Class::Out => false,
                        Class::In => true,
                        Class::Borderline => corner_in_cone(p, psi, PI_6, corner),
                    };
                    if seen {
                        let dist = distance(p, corner);
                        if dist < limit && best.is_none_or(|b| dist < b) {
                            best = Some(dist);
                        }
                    }
                }
            }
        }
        best
    }

    /// The bearing from `from` to `to` and its unit vector, for queries towards a point.
    pub fn bearing(from: Point, to: Point) -> (f64, Point) {
        let dir = angle_to(from, to);
        let (dx, dy) = (to.x - from.x, to.y - from.y);
        let n = (dx * dx + dy * dy).sqrt();
        let d = if n > 0.0 {
            Point {
                x: dx / n,
                y: dy / n,
            }
        } else {
            Point {
                x: dir.cos(),
                y: dir.sin(),
            }
        };
        (dir, d)
    }
}

/// DDA set-up along one axis: (step, t at the first boundary, t per cell).
#[inline]
fn axis_setup(p: f64, d: f64, origin: f64, cell: f64, c: usize) -> (i32, f64, f64) {
    if d > 0.0 {
        let boundary = origin + (c + 1) as f64 * cell;
        (1, (boundary - p) / d, cell / d)
    } else if d < 0.0 {
        let boundary = origin + c as f64 * cell;
        (-1, (boundary - p) / d, -cell / d)
    } else {
        (0, f64::INFINITY, f64::INFINITY)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ciberpath_proto::{Lab, Wall};

    fn pt(x: f64, y: f64) -> Point {
        Point { x, y }
    }

    fn lab() -> Lab {
        let rect = |x0: f64, y0: f64, x1: f64, y1: f64| Wall {
            height: 4.0,
            corners: vec![pt(x0, y0), pt(x1, y0), pt(x1, y1), pt(x0, y1)],
        };
        Lab {
            name: "t".into(),
            width: 8.0,
            height: 4.0,
            beacons: vec![],
            targets: vec![],
            walls: vec![
                rect(1.9, 0.0, 2.1, 2.0),
                rect(4.0, 1.9, 8.0, 2.1),
                rect(5.9, 2.0, 6.1, 4.0),
            ],
        }
    }

    #[test]
    fn index_equals_brute_force_on_a_sweep() {
        let g = LabGeometry::new(&lab());
        let idx = SpatialIndex::new(&g);
        let mut k = 0u32;
        for ix in 0..40 {
            for iy in 0..20 {
                let p = pt(0.05 + f64::from(ix) * 0.2, 0.05 + f64::from(iy) * 0.2);
                k += 1;
                assert_eq!(
                    idx.wall_distance(&g, p).to_bits(),
                    g.wall_distance_reference(p).to_bits(),
                    "{p:?}"
                );
                assert_eq!(idx.collides(&g, p, 0.5), g.wall_distance_reference(p) < 0.5);
                for j in 0..16 {
                    let dir = -PI + f64::from(j) * PI / 8.0 + f64::from(k % 7) * 0.01;
                    let d = pt(dir.cos(), dir.sin());
                    assert_eq!(
                        idx.ray_distance(&g, p, dir, d, None).to_bits(),
                        g.ray_distance_reference(p, dir, None).to_bits(),
                        "{p:?} {dir}"
                    );
                    let mut expect = g.ray_distance_reference(p, dir, None);
                    for extra in [dir + PI_6, dir - PI_6] {
                        let v = g.ray_distance_reference(p, extra, None);
                        if v != -1.0 && (expect == -1.0 || v < expect) {
                            expect = v;
                        }
                    }
                    let c = g.corner_distance_reference(p, dir, PI_6);
                    if c != -1.0 && (expect == -1.0 || c < expect) {
                        expect = c;
                    }
                    assert_eq!(
                        idx.ir_walls(&g, p, dir, d).to_bits(),
                        expect.to_bits(),
                        "{p:?} {dir}"
                    );
                }
            }
        }
    }
}
