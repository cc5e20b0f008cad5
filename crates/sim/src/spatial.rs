//! A uniform-grid spatial index over the lab's wall sides and corners that answers the queries of
//! [`crate::walls`] with the same results, faster (`physics.md` §4, §5, §8).
//!
//! **Exactness.** The index only decides *which* sides and corners matter; every value it returns
//! comes from the original's formulas ([`crate::geometry::Edge::point_distance`],
//! [`crate::geometry::Edge::ray_distance`] / `line_intersection_distance`, [`corner_in_cone`]).
//!
//! * Every side and corner is registered in every cell its bounding box touches, grown by
//!   `REGISTRATION_MARGIN` (1e-6).
//! * Rays walk the cells they cross in order (Amanatides–Woo) and stop only once the nearest hit
//!   found is closer than the entry of the next cell by `STOP_MARGIN` (0.01), far more than any
//!   rounding error involved.
//! * Inside a cell, [`crate::geometry::RaySide::test`] / [`classify_corner`] reject only what the
//!   exact angular tests certainly reject and send borderline cases to the exact test. A certain
//!   hit carries a cheap distance `t = (a−p)×e / d×e`, within
//!   [`crate::geometry::APPROX_ERROR`] of the exact one when the crossing is well conditioned
//!   (else the exact one is computed at once). A scan keeps every hit within twice that bound of
//!   its best, and only those get the exact tan-formulation value at the end
//!   (`Scan::resolve`), so the minimum is the brute-force minimum.
//! * An IR query tests the sides of the sensor's own cell once for its three rays, walks on only
//!   the rays that may still matter, each no farther than the nearest hit so far, and searches
//!   corners only within that distance. [`SpatialIndex::ir_walls_estimate`] stops before the
//!   exact evaluation; the IR sensor uses it when the rounded reading provably does not depend
//!   on the difference (`crate::sensors`).
//!
//! The one order-dependent behaviour of the original loops — a NaN distance that becomes sticky
//! when it arrives first — is handled by falling back to the brute-force loop whenever a NaN
//! appears, as for points outside the indexed area, non-finite input, more near-equal hits than
//! a scan keeps, or a cone direction outside [−π, π]. `tests/spatial_index.rs` checks index ==
//! brute force bit for bit on random and lattice poses in all official labs.
use ciberpath_proto::Point;

use crate::geometry::{
    angle_to, classify_corner, corner_in_cone, distance, distance_below, normalize_loops, Class,
    RaySide, RayTest, APPROX_ERROR, MAX_APPROX_COORD, PI, PI_6,
};
use crate::walls::LabGeometry;

/// Side length of a grid cell, in lab units (half a maze cell; measured fastest on the official
/// mazes against 0.5, 0.75, 1.5 and 2).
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
    inv_cell: f64,
    nx: usize,
    ny: usize,
    /// CSR offsets into `edge_ids` / `cell_edges`, one per cell plus one.
    edge_start: Vec<u32>,
    edge_ids: Vec<u32>,
    /// The sides of each cell, copied inline in CSR order (no indirection in the ray walk).
    cell_edges: Vec<CellEdge>,
    /// Coordinates are small enough for the cheap crossing distances ([`APPROX_ERROR`]).
    approx_ok: bool,
    /// CSR offsets into `near_corner_points` / `near_corner_gap`.
    near_corner_start: Vec<u32>,
    /// For each entry of `near_corner_points`, a lower bound of the distance from any point of
    /// its cell to the corner; each cell's entries are sorted by it.
    near_corner_gap: Vec<f64>,
    /// For each cell, every corner within [`CORNER_REACH`] (L∞) of it, copied inline.
    near_corner_points: Vec<Point>,
    /// CSR offsets into `corner_points`.
    corner_start: Vec<u32>,
    /// The corners of each cell, copied inline in CSR order.
    corner_points: Vec<Point>,
    /// False when the geometry is not finite: every query then uses the brute-force loops.
    usable: bool,
}

/// A side as stored in a cell.
#[derive(Debug, Clone, Copy, PartialEq)]
struct CellEdge {
    side: RaySide,
    height: f64,
    id: u32,
}

/// Most candidates a ray scan keeps within `2·APPROX_ERROR` of its best; more → brute force.
const MAX_NEAR: usize = 4;

/// One hit found by a ray scan.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Candidate {
    /// The exact distance, or the cheap one (within [`APPROX_ERROR`]).
    value: f64,
    id: u32,
    exact: bool,
}

/// The outcome of walking one ray: its best (cheap) hit distance and every hit that may be the
/// exact minimum, i.e. within `2·APPROX_ERROR` of it.
#[derive(Debug, Clone, Copy)]
struct Scan {
    /// Smallest candidate value, +∞ when nothing was hit.
    best: f64,
    near: [Candidate; MAX_NEAR],
    n: usize,
    /// Normalised direction and its tangent (computed on first need).
    theta: f64,
    tan_theta: Option<f64>,
    /// No hit needed an exact evaluation (every decision had a margin; see `WallEstimate`).
    clean: bool,
}

impl Scan {
    fn new(theta: f64) -> Scan {
        Scan {
            best: f64::INFINITY,
            near: [Candidate {
                id: 0,
                value: 0.0,
                exact: true,
            }; MAX_NEAR],
            n: 0,
            theta,
            tan_theta: None,
            clean: true,
        }
    }

    /// Empties the scan for a new ray (the candidate slots are not cleared: `n` is what counts).
    #[inline]
    fn reset(&mut self, theta: f64) {
        self.best = f64::INFINITY;
        self.n = 0;
        self.theta = theta;
        self.tan_theta = None;
        self.clean = true;
    }

    fn tan(&mut self) -> f64 {
        *self.tan_theta.get_or_insert_with(|| self.theta.tan())
    }

    /// Adds a hit; `false` when too many near-equal hits accumulate (use brute force). A side
    /// met again in a later cell gives the same value and is kept once.
    #[inline]
    fn offer(&mut self, c: Candidate) -> bool {
        if c.value > self.best + 2.0 * APPROX_ERROR {
            return true;
        }
        if self.near[..self.n].iter().any(|k| k.id == c.id) {
            return true;
        }
        if c.value < self.best {
            self.best = c.value;
            let keep = self.best + 2.0 * APPROX_ERROR;
            let mut k = 0;
            for i in 0..self.n {
                if self.near[i].value <= keep {
                    self.near[k] = self.near[i];
                    k += 1;
                }
            }
            self.n = k;
        }
        if self.n == MAX_NEAR {
            return false;
        }
        self.near[self.n] = c;
        self.n += 1;
        true
    }

    /// True when the ray hit something.
    #[inline]
    fn hit(&self) -> bool {
        self.best < f64::INFINITY
    }

    /// The exact minimum (−1 when nothing was hit): the exact values of the near candidates.
    fn resolve(&mut self, geometry: &LabGeometry, p: Point) -> f64 {
        if !self.hit() {
            return -1.0;
        }
        let mut min = f64::INFINITY;
        for i in 0..self.n {
            let c = self.near[i];
            let v = if c.exact {
                c.value
            } else {
                let tan = self.tan();
                geometry.edges[c.id as usize].line_intersection_distance(p, self.theta, tan)
            };
            if v < min {
                min = v;
            }
        }
        min
    }
}

/// A ray's start point with its cell and the distances to that cell's sides.
#[derive(Debug, Clone, Copy)]
struct Origin {
    p: Point,
    cx: usize,
    cy: usize,
    to_left: f64,
    to_right: f64,
    to_bottom: f64,
    to_top: f64,
}

/// The three rays of an IR sensor: ψ+π/6, ψ−π/6 (walked first: usually the nearer) and ψ.
#[derive(Debug, Clone, Copy)]
struct Cone {
    psi: f64,
    /// Unit vectors, by rotation of the axis (only used by the conservative pre-tests).
    units: [Point; 3],
    /// The directions, normalised as `cbWall::distance(p, θ)` does.
    thetas: [f64; 3],
}

impl Cone {
    fn new(psi: f64, d: Point) -> Cone {
        let (s, c) = (0.5f64, 0.866_025_403_784_438_6f64);
        let d_plus = Point {
            x: d.x * c - d.y * s,
            y: d.x * s + d.y * c,
        };
        let d_minus = Point {
            x: d.x * c + d.y * s,
            y: -d.x * s + d.y * c,
        };
        Cone {
            psi,
            units: [d_plus, d_minus, d],
            thetas: [
                normalize_loops(psi + PI_6),
                normalize_loops(psi - PI_6),
                normalize_loops(psi),
            ],
        }
    }
}

/// Combines the three ray scans and the nearest corner into the exact IR wall minimum: only the
/// rays whose cheap best may be the minimum are resolved exactly.
fn finish_ir(
    geometry: &LabGeometry,
    p: Point,
    scans: &mut [Scan; 3],
    approx_min: f64,
    corner: Option<f64>,
) -> f64 {
    let cutoff = corner.map_or(approx_min, |c| c.min(approx_min)) + 2.0 * APPROX_ERROR;
    let mut min = corner.unwrap_or(f64::INFINITY);
    for scan in scans.iter_mut() {
        if scan.hit() && scan.best <= cutoff {
            let v = scan.resolve(geometry, p);
            if v < min {
                min = v;
            }
        }
    }
    min
}

/// The IR wall query before its final exact evaluation.
enum IrScan {
    /// Answered exactly (by the brute-force loops).
    Exact(f64),
    /// The three ray scans are in the caller's array; their cheap minimum, the nearest corner
    /// below it, and whether every decision had its margin (no exact test was needed).
    Scanned {
        approx_min: f64,
        corner: Option<f64>,
        clean: bool,
    },
}

/// Working memory of [`SpatialIndex::ir_walls_estimate`], kept by the caller so a query does not
/// re-initialise it.
#[derive(Debug, Clone)]
pub struct IrScratch {
    scans: [Scan; 3],
}

impl Default for IrScratch {
    fn default() -> IrScratch {
        IrScratch {
            scans: [Scan::new(0.0); 3],
        }
    }
}

/// The result of [`SpatialIndex::ir_walls_estimate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallEstimate {
    /// The distance (−1 = nothing, only when exact).
    pub value: f64,
    /// False when `value` may differ from the exact result by up to [`APPROX_ERROR`].
    pub exact: bool,
    /// Every decision was taken with its full margin, without an exact angular test or exact
    /// distance: then an origin moved by less than 1e-14 gives an estimate within another 1e-10
    /// of this one (the decisions are the same, distances move by at most 100× the offset).
    pub clean: bool,
}

impl Origin {
    /// Whether the ray along `d` is still in the origin's cell at distance `t` (`t ≤ t_exit`, or
    /// `t < t_exit` when `strict`), decided with products instead of divisions by `d`;
    /// the callers' margins dwarf the difference.
    #[inline]
    fn holds(&self, d: Point, t: f64, strict: bool) -> bool {
        if !t.is_finite() {
            return false;
        }
        let (sx, sy) = (t * d.x, t * d.y);
        let within = |s: f64, lo: f64, hi: f64| {
            if strict {
                s < hi && s > lo
            } else {
                s <= hi && s >= lo
            }
        };
        within(sx, self.to_left, self.to_right) && within(sy, self.to_bottom, self.to_top)
    }
}

/// A ray direction: its unit vector and the reciprocals of its components (for the cell walk).
#[derive(Debug, Clone, Copy)]
struct RayDir {
    d: Point,
    inv: Point,
}

impl RayDir {
    #[inline]
    fn new(d: Point) -> RayDir {
        RayDir {
            d,
            inv: Point {
                x: 1.0 / d.x,
                y: 1.0 / d.y,
            },
        }
    }
}

/// The nearest of `corners` within ±π/6 of the cone's axis that is nearer than `limit`, if any
/// (`cbWall::cornerDistance`); `clean` is cleared when a corner needed the exact angular test.
#[inline]
fn nearest_corner_of(
    corners: &[Point],
    p: Point,
    cone: &Cone,
    limit: f64,
    clean: &mut bool,
) -> Option<f64> {
    let d = cone.units[2];
    // Corners certainly not nearer than `limit` are skipped on their squared distance.
    let far2 = limit * limit * (1.0 + 1e-9);
    let mut best: Option<f64> = None;
    for &corner in corners {
        let (vx, vy) = (corner.x - p.x, corner.y - p.y);
        if vx * vx + vy * vy > far2 {
            continue;
        }
        let seen = match classify_corner(p, d, corner) {
            Class::Out => false,
            Class::In => true,
            Class::Borderline => {
                *clean = false;
                corner_in_cone(p, cone.psi, PI_6, corner)
            }
        };
        if seen {
            let dist = distance(p, corner);
            if dist < limit && best.is_none_or(|b| dist < b) {
                best = Some(dist);
            }
        }
    }
    best
}

/// Reach of the per-cell corner neighbourhood lists, in lab units.
const CORNER_REACH: f64 = 1.5;

/// How far a ray walk must go.
#[derive(Debug, Clone, Copy)]
enum Bound {
    /// To the nearest hit.
    None,
    /// Hits beyond this distance do not matter.
    Upto(f64),
    /// Only `hit < limit` matters.
    Below(f64),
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
        let mut cell = CELL;
        while ((xmax - xmin) / cell + 3.0) * ((ymax - ymin) / cell + 3.0) > MAX_CELLS as f64 {
            cell *= 2.0;
        }
        // One spare cell on each side, boundaries on multiples of the cell size.
        let (x0, y0) = (
            (xmin / cell).floor() * cell - cell,
            (ymin / cell).floor() * cell - cell,
        );
        let (w, h) = (xmax + cell - x0, ymax + cell - y0);
        let nx = ((w / cell).ceil() as usize).max(1);
        let ny = ((h / cell).ceil() as usize).max(1);
        let mut index = SpatialIndex {
            x0,
            y0,
            cell,
            inv_cell: 1.0 / cell,
            nx,
            ny,
            edge_start: Vec::new(),
            edge_ids: Vec::new(),
            cell_edges: Vec::new(),
            approx_ok: xmin.abs().max(xmax.abs()).max(ymin.abs()).max(ymax.abs())
                <= MAX_APPROX_COORD,
            near_corner_start: Vec::new(),
            near_corner_gap: Vec::new(),
            near_corner_points: Vec::new(),
            corner_start: Vec::new(),
            corner_points: Vec::new(),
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
        // Every ray origin (inside the grid) and every corner lie in the grid's box, so the L1
        // distance between them is at most its width plus its height.
        let reach = (nx + ny) as f64 * cell;
        index.cell_edges = ids
            .iter()
            .map(|&id| {
                let edge = &geometry.edges[id as usize];
                CellEdge {
                    side: RaySide::new(edge, reach),
                    height: edge.height,
                    id,
                }
            })
            .collect();
        index.edge_ids = ids;
        let (s, ids) = index.bucket(&corner_boxes, margin);
        index.corner_start = s;
        index.corner_points = ids.iter().map(|&k| geometry.corners[k as usize]).collect();
        let (s, ids) = index.bucket(&corner_boxes, margin + CORNER_REACH);
        index.near_corner_start = s;
        index.sort_near_corners(geometry, &ids);
        index
    }

    /// Fills `near_corner_points` / `near_corner_gap` from the CSR ids, each cell's corners
    /// sorted by their distance to the cell (a hair less, so it stays a lower bound).
    fn sort_near_corners(&mut self, geometry: &LabGeometry, ids: &[u32]) {
        let mut points = Vec::with_capacity(ids.len());
        let mut gaps = Vec::with_capacity(ids.len());
        let mut entries: Vec<(f64, Point)> = Vec::new();
        for c in 0..self.nx * self.ny {
            let (cx, cy) = (c % self.nx, c / self.nx);
            let (left, bottom) = (
                self.x0 + cx as f64 * self.cell,
                self.y0 + cy as f64 * self.cell,
            );
            let (start, end) = (
                self.near_corner_start[c] as usize,
                self.near_corner_start[c + 1] as usize,
            );
            entries.clear();
            for &k in &ids[start..end] {
                let q = geometry.corners[k as usize];
                let dx = (left - q.x).max(q.x - (left + self.cell)).max(0.0);
                let dy = (bottom - q.y).max(q.y - (bottom + self.cell)).max(0.0);
                let gap =
                    ((dx * dx + dy * dy).sqrt() * (1.0 - 1e-9) - REGISTRATION_MARGIN).max(0.0);
                entries.push((gap, q));
            }
            entries.sort_by(|a, b| a.0.total_cmp(&b.0));
            for &(gap, q) in &entries {
                gaps.push(gap);
                points.push(q);
            }
        }
        self.near_corner_points = points;
        self.near_corner_gap = gaps;
    }

    fn unusable() -> SpatialIndex {
        SpatialIndex {
            x0: 0.0,
            y0: 0.0,
            cell: CELL,
            inv_cell: 1.0 / CELL,
            nx: 0,
            ny: 0,
            edge_start: vec![0],
            edge_ids: Vec::new(),
            cell_edges: Vec::new(),
            approx_ok: false,
            near_corner_start: vec![0],
            near_corner_gap: Vec::new(),
            near_corner_points: Vec::new(),
            corner_start: vec![0],
            corner_points: Vec::new(),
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
            // Truncation is the floor for the non-negative values that are kept.
            clamp((xmin - self.x0) * self.inv_cell, self.nx),
            clamp((ymin - self.y0) * self.inv_cell, self.ny),
            clamp((xmax - self.x0) * self.inv_cell, self.nx),
            clamp((ymax - self.y0) * self.inv_cell, self.ny),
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
    fn cell_edge_ids(&self, c: usize) -> &[u32] {
        &self.edge_ids[self.edge_start[c] as usize..self.edge_start[c + 1] as usize]
    }

    #[inline]
    fn cell_corners(&self, c: usize) -> &[Point] {
        &self.corner_points[self.corner_start[c] as usize..self.corner_start[c + 1] as usize]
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
                for &e in self.cell_edge_ids(cy * self.nx + cx) {
                    let edge = &geometry.edges[e as usize];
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
                    for &e in self.cell_edge_ids(y * self.nx + x) {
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
        let mut scan = Scan::new(normalize_loops(dir));
        match self.origin(p) {
            Some(o)
                if self.walk(
                    geometry,
                    &o,
                    &RayDir::new(d),
                    min_height,
                    Bound::None,
                    &mut scan,
                    false,
                ) =>
            {
                scan.resolve(geometry, p)
            }
            _ => geometry.ray_distance_reference(p, dir, min_height),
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
        let mut scan = Scan::new(normalize_loops(dir));
        let walked = self.origin(p).is_some_and(|o| {
            self.walk(
                geometry,
                &o,
                &RayDir::new(d),
                Some(min_height),
                Bound::Below(limit),
                &mut scan,
                false,
            )
        });
        let hit = if walked {
            if !scan.hit() {
                return false;
            }
            // Decided without exact values unless the best hit is within the error bound.
            if scan.best < limit - 2.0 * APPROX_ERROR {
                return true;
            }
            if scan.best > limit + 2.0 * APPROX_ERROR {
                return false;
            }
            scan.resolve(geometry, p)
        } else {
            geometry.ray_distance_reference(p, dir, Some(min_height))
        };
        hit != -1.0 && hit < limit
    }

    /// The cell of `p` and its boundaries, shared by every ray from `p`; `None` when `p` is not
    /// finite or not inside the indexed area.
    #[inline]
    fn origin(&self, p: Point) -> Option<Origin> {
        if !self.covers(p) {
            return None;
        }
        let cx = ((p.x - self.x0) * self.inv_cell) as usize;
        let cy = ((p.y - self.y0) * self.inv_cell) as usize;
        let left = self.x0 + cx as f64 * self.cell;
        let bottom = self.y0 + cy as f64 * self.cell;
        Some(Origin {
            p,
            cx,
            cy,
            to_left: left - p.x,
            to_right: left + self.cell - p.x,
            to_bottom: bottom - p.y,
            to_top: bottom + self.cell - p.y,
        })
    }

    /// Walks the cells crossed by the ray from `o.p` along `d` (the direction `scan.theta`),
    /// collecting its hits into `scan`. Stops once the best hit is nearer than the next cell's
    /// entry (minus [`STOP_MARGIN`]), or earlier as `bound` allows. Returns false when only the
    /// brute-force loop can answer (a NaN distance, too many near-equal hits, a non-finite
    /// direction).
    // The walk's inputs are all independent knobs of one loop; bundling them would only hide it.
    #[allow(clippy::too_many_arguments)]
    fn walk(
        &self,
        geometry: &LabGeometry,
        o: &Origin,
        ray: &RayDir,
        min_height: Option<f64>,
        bound: Bound,
        scan: &mut Scan,
        skip_first: bool,
    ) -> bool {
        let d = ray.d;
        if !scan.theta.is_finite() || !d.x.is_finite() || !d.y.is_finite() {
            return false;
        }
        let p = o.p;
        let mut skip = skip_first;
        let min_height = min_height.unwrap_or(f64::NEG_INFINITY);
        // Walking stops beyond `t_cap`; with `Below`, also once a hit is certainly below it.
        let (t_cap, below) = match bound {
            Bound::None => (f64::INFINITY, f64::NEG_INFINITY),
            Bound::Upto(limit) => (limit + STOP_MARGIN, f64::NEG_INFINITY),
            Bound::Below(limit) => (limit + STOP_MARGIN, limit - 2.0 * APPROX_ERROR),
        };
        let (mut cx, mut cy) = (o.cx, o.cy);
        // Amanatides–Woo set-up: t of the first boundary and per cell along each axis.
        let (step_x, mut t_max_x, t_delta_x) = if d.x > 0.0 {
            (1isize, o.to_right * ray.inv.x, self.cell * ray.inv.x)
        } else if d.x < 0.0 {
            (-1isize, o.to_left * ray.inv.x, -self.cell * ray.inv.x)
        } else {
            (0isize, f64::INFINITY, f64::INFINITY)
        };
        let (step_y, mut t_max_y, t_delta_y) = if d.y > 0.0 {
            (1isize, o.to_top * ray.inv.y, self.cell * ray.inv.y)
        } else if d.y < 0.0 {
            (-1isize, o.to_bottom * ray.inv.y, -self.cell * ray.inv.y)
        } else {
            (0isize, f64::INFINITY, f64::INFINITY)
        };
        let mut c = cy * self.nx + cx;
        loop {
            let cell_edges = match self.edge_start.get(c..c + 2) {
                Some(&[start, end]) if !skip => self.cell_edges.get(start as usize..end as usize),
                _ => None,
            };
            skip = false;
            for cell_edge in cell_edges.unwrap_or_default() {
                if cell_edge.height < min_height {
                    continue;
                }
                if !self.offer_test(geometry, p, cell_edge, cell_edge.side.test(p, d), scan) {
                    return false;
                }
            }
            let x_next = t_max_x < t_max_y;
            let t_exit = if x_next { t_max_x } else { t_max_y };
            if scan.best <= t_exit - STOP_MARGIN || t_exit > t_cap || scan.best < below {
                return true;
            }
            if x_next {
                if (step_x > 0 && cx + 1 >= self.nx) || (step_x < 0 && cx == 0) {
                    return true;
                }
                cx = cx.wrapping_add_signed(step_x);
                c = c.wrapping_add_signed(step_x);
                t_max_x += t_delta_x;
            } else {
                if step_y == 0 || (step_y > 0 && cy + 1 >= self.ny) || (step_y < 0 && cy == 0) {
                    return true;
                }
                cy = cy.wrapping_add_signed(step_y);
                c = c.wrapping_add_signed(step_y * self.nx as isize);
                t_max_y += t_delta_y;
            }
        }
    }

    /// Tests the sides of the origin's cell against the three rays of `cone`, sharing the
    /// origin-dependent arithmetic. False when only the brute-force loops can answer.
    fn first_cell(
        &self,
        geometry: &LabGeometry,
        o: &Origin,
        cone: &Cone,
        scans: &mut [Scan; 3],
    ) -> bool {
        if cone
            .units
            .iter()
            .any(|u| !u.x.is_finite() || !u.y.is_finite())
            || cone.thetas.iter().any(|t| !t.is_finite())
        {
            return false;
        }
        let c = o.cy * self.nx + o.cx;
        let cell_edges = match self.edge_start.get(c..c + 2) {
            Some(&[start, end]) => self.cell_edges.get(start as usize..end as usize),
            _ => None,
        };
        for cell_edge in cell_edges.unwrap_or_default() {
            let tests = cell_edge.side.test3(o.p, &cone.units);
            for (scan, test) in scans.iter_mut().zip(tests) {
                if !self.offer_test(geometry, o.p, cell_edge, test, scan) {
                    return false;
                }
            }
        }
        true
    }

    /// Offers one edge's ray test to a scan: a well-conditioned hit as its cheap value when the
    /// fast path is allowed, anything else through [`Self::offer_exact`]. `false` when the scan
    /// is decided and the walk can stop.
    fn offer_test(
        &self,
        geometry: &LabGeometry,
        p: Point,
        cell_edge: &CellEdge,
        test: RayTest,
        scan: &mut Scan,
    ) -> bool {
        match test {
            RayTest::Out => true,
            RayTest::Hit {
                approx,
                well_conditioned: true,
            } if self.approx_ok => scan.offer(Candidate {
                id: cell_edge.id,
                value: approx,
                exact: false,
            }),
            test => self.offer_exact(geometry, p, cell_edge, test, scan),
        }
    }

    /// The slow path of a ray test: the exact distance of a borderline or ill-conditioned side,
    /// offered to `scan`. False when it is NaN or the scan overflows (brute force needed).
    #[cold]
    #[inline(never)]
    fn offer_exact(
        &self,
        geometry: &LabGeometry,
        p: Point,
        cell_edge: &CellEdge,
        test: RayTest,
        scan: &mut Scan,
    ) -> bool {
        let edge = &geometry.edges[cell_edge.id as usize];
        if test != RayTest::Out {
            scan.clean = false;
        }
        let value = match test {
            RayTest::Out => return true,
            RayTest::Hit { .. } => {
                let tan = scan.tan();
                edge.line_intersection_distance(p, scan.theta, tan)
            }
            RayTest::Borderline => {
                let tan = scan.tan();
                match edge.ray_distance(p, scan.theta, tan) {
                    Some(value) => value,
                    None => return true,
                }
            }
        };
        !value.is_nan()
            && scan.offer(Candidate {
                id: cell_edge.id,
                value,
                exact: true,
            })
    }

    /// The wall part of one IR sensor (`cbsensor.cpp:332-346`): the minimum of the rays at ψ,
    /// ψ+π/6 and ψ−π/6 and of the corners within ±π/6, combined with the original's `−1`/`<`
    /// logic; equal to [`LabGeometry::ir_walls_reference`]. `d` is the unit vector of `psi`.
    ///
    /// Only the minimum matters, so each ray is walked only as far as the nearest hit found so
    /// far (the side rays, usually the nearer, go first), corners are searched only within that
    /// distance, and only the rays whose cheap distance may be the minimum get exact values
    /// (about one tan per sensor).
    pub fn ir_walls(&self, geometry: &LabGeometry, p: Point, psi: f64, d: Point) -> f64 {
        let mut scans = [Scan::new(0.0); 3];
        match self.ir_scan(geometry, p, psi, d, &mut scans) {
            IrScan::Exact(v) => v,
            IrScan::Scanned {
                approx_min, corner, ..
            } => finish_ir(geometry, p, &mut scans, approx_min, corner),
        }
    }

    /// [`SpatialIndex::ir_walls`] without the final exact evaluation: the result is either
    /// exact, or a non-negative value within [`APPROX_ERROR`] of the exact one (the minimum of
    /// the cheap crossing distances and the exact corner distances).
    pub fn ir_walls_estimate(
        &self,
        geometry: &LabGeometry,
        p: Point,
        psi: f64,
        d: Point,
        scratch: &mut IrScratch,
    ) -> WallEstimate {
        match self.ir_scan(geometry, p, psi, d, &mut scratch.scans) {
            IrScan::Exact(value) => WallEstimate {
                value,
                exact: true,
                clean: false,
            },
            IrScan::Scanned {
                approx_min,
                corner,
                clean,
            } => WallEstimate {
                value: corner.map_or(approx_min, |c| c.min(approx_min)),
                exact: false,
                clean,
            },
        }
    }

    /// The walks and the corner search of [`SpatialIndex::ir_walls`].
    fn ir_scan(
        &self,
        geometry: &LabGeometry,
        p: Point,
        psi: f64,
        d: Point,
        scans: &mut [Scan; 3],
    ) -> IrScan {
        let Some(o) = self.origin(p) else {
            return IrScan::Exact(geometry.ir_walls_reference(p, psi));
        };
        if !(-PI..=PI).contains(&psi) || !d.x.is_finite() || !d.y.is_finite() {
            return IrScan::Exact(geometry.ir_walls_reference(p, psi));
        }
        let cone = Cone::new(psi, d);
        for (scan, &theta) in scans.iter_mut().zip(&cone.thetas) {
            scan.reset(theta);
        }
        // The three rays start in the same cell: its sides are tested once for all of them.
        if !self.first_cell(geometry, &o, &cone, scans) {
            return IrScan::Exact(geometry.ir_walls_reference(p, psi));
        }
        let mut approx_min = scans.iter().fold(f64::INFINITY, |m, s| m.min(s.best));
        for (scan, &unit) in scans.iter_mut().zip(&cone.units) {
            // Done: the best hit is in the cell by the stop margin, or the cell holds the ray
            // beyond every distance that can still matter.
            let done = o.holds(unit, scan.best + STOP_MARGIN, false)
                || (approx_min.is_finite()
                    && o.holds(unit, approx_min + 2.0 * APPROX_ERROR + STOP_MARGIN, true));
            if done {
                continue;
            }
            let ray = &RayDir::new(unit);
            let bound = if approx_min.is_finite() {
                Bound::Upto(approx_min + 2.0 * APPROX_ERROR)
            } else {
                Bound::None
            };
            if !self.walk(geometry, &o, ray, None, bound, scan, true) {
                return IrScan::Exact(geometry.ir_walls_reference(p, psi));
            }
            if scan.best < approx_min {
                approx_min = scan.best;
            }
        }
        if approx_min == f64::INFINITY {
            // No ray hit anything (outside the lab): let the loops decide.
            return IrScan::Exact(geometry.ir_walls_reference(p, psi));
        }
        let limit = approx_min + 2.0 * APPROX_ERROR;
        // Tiny limits leave no room for the corner margins: not clean.
        let mut clean = scans.iter().all(|s| s.clean) && limit > 1e-4;
        let corner = if limit < CORNER_REACH {
            // Every corner nearer than `limit` is in the origin cell's neighbourhood list.
            // Sorted by their distance to the cell: those at `limit` or beyond cannot be nearer.
            let c = o.cy * self.nx + o.cx;
            let (points, gaps) = match self.near_corner_start.get(c..c + 2) {
                Some(&[start, end]) => (
                    self.near_corner_points.get(start as usize..end as usize),
                    self.near_corner_gap.get(start as usize..end as usize),
                ),
                _ => (None, None),
            };
            let (points, gaps) = (points.unwrap_or_default(), gaps.unwrap_or_default());
            let k = gaps.iter().take_while(|&&gap| gap < limit).count();
            nearest_corner_of(
                points.get(..k).unwrap_or(points),
                p,
                &cone,
                limit,
                &mut clean,
            )
        } else {
            let range = self.sector_cells(p, &cone, limit);
            self.nearest_corner_in(p, &cone, range, limit, &mut clean)
        };
        IrScan::Scanned {
            approx_min,
            corner,
            clean,
        }
    }

    /// Cells covering the circular sector of `cone` with radius `radius` around `p`.
    fn sector_cells(&self, p: Point, cone: &Cone, radius: f64) -> (usize, usize, usize, usize) {
        let r = radius * (1.0 + 1e-9) + REGISTRATION_MARGIN;
        let (mut xmin, mut ymin, mut xmax, mut ymax) = (p.x, p.y, p.x, p.y);
        let mut include = |u: Point| {
            xmin = xmin.min(p.x + r * u.x);
            xmax = xmax.max(p.x + r * u.x);
            ymin = ymin.min(p.y + r * u.y);
            ymax = ymax.max(p.y + r * u.y);
        };
        include(cone.units[0]);
        include(cone.units[1]);
        const COS_CONE: f64 = 0.866_025_403_784_438_6 - 1e-6;
        let d = cone.units[2];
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
        self.cell_range(xmin - m, ymin - m, xmax + m, ymax + m)
    }

    /// The nearest corner of the cells in `range` within ±π/6 of the cone's axis that is nearer
    /// than `limit`, if any (`cbWall::cornerDistance`).
    fn nearest_corner_in(
        &self,
        p: Point,
        cone: &Cone,
        range: (usize, usize, usize, usize),
        limit: f64,
        clean: &mut bool,
    ) -> Option<f64> {
        let (cx0, cy0, cx1, cy1) = range;
        let mut best: Option<f64> = None;
        for cy in cy0..=cy1 {
            for cx in cx0..=cx1 {
                let corners = self.cell_corners(cy * self.nx + cx);
                if let Some(dist) = nearest_corner_of(corners, p, cone, limit, clean) {
                    if best.is_none_or(|b| dist < b) {
                        best = Some(dist);
                    }
                }
            }
        }
        best
    }

    /// The bearing from `from` to `to` (`cbPoint::angle`), its unit vector, and the distance
    /// `|from − to|` (`cbPoint::distance`, the same value as the vector's norm).
    pub fn bearing(from: Point, to: Point) -> (f64, Point, f64) {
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
        (dir, d, n)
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
                    let expect = g.ir_walls_reference(p, dir);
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
