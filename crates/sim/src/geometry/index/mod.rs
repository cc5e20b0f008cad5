//! The index: a uniform grid over the lab's wall sides and corners that answers every wall
//! query of the simulator — collisions (`physics.md` §4), the IR sensors (§5), beacon occlusion
//! (§8) and the lines of sight of the distance graph and the challenge outputs (§13) — with the
//! core's results ([`Walls`]), bit for bit, faster.
//!
//! **Exactness.** The index only decides *which* sides and corners matter; every value it returns
//! comes from the core's formulas ([`Edge::point_distance`](super::edge::Edge::point_distance),
//! [`Edge::ray_distance`](super::edge::Edge::ray_distance) / `line_intersection_distance`,
//! [`corner_in_cone`](super::edge::corner_in_cone)).
//!
//! * Every side and corner is registered in every cell its bounding box touches, grown by
//!   `REGISTRATION_MARGIN` (1e-6).
//! * Point queries ([`point`]) look at the cells within the radius, or at rings of cells until no
//!   unvisited side can be nearer.
//! * Rays ([`ray`]) walk the cells they cross in order (Amanatides–Woo) and stop only once the
//!   nearest hit found is closer than the entry of the next cell by `STOP_MARGIN` (0.01), far
//!   more than any rounding error involved. Inside a cell, the pre-tests ([`pretest`]) reject
//!   only what the exact angular tests certainly reject and send borderline cases to the exact
//!   test. A certain hit carries a cheap distance `t = (a−p)×e / d×e`, within [`APPROX_ERROR`]
//!   of the exact one when the crossing is well conditioned (else the exact one is computed at
//!   once). A scan keeps every hit within twice that bound of its best, and only those get the
//!   exact tan-formulation value at the end, so the minimum is the brute-force minimum.
//! * An IR query ([`ir`]) tests the sides of the sensor's own cell once for its three rays,
//!   walks on only the rays that may still matter, each no farther than the nearest hit so far,
//!   and searches corners only within that distance. [`WallIndex::ir_walls_estimate`] stops
//!   before the exact evaluation; the IR sensor uses it when the rounded reading provably does
//!   not depend on the difference (`crate::sensors`).
//!
//! The one order-dependent behaviour of the original loops — a NaN distance that becomes sticky
//! when it arrives first — is handled by falling back to the core whenever a NaN appears, as for
//! points outside the indexed area, non-finite input, more near-equal hits than a scan keeps, or
//! a cone direction outside [−π, π]. A NaN, or an ill-conditioned "hit" that may lie anywhere
//! along the ray — even nearer than the true one — needs a ray running (nearly) along a side's
//! line, wherever that side is; such rays are asked of the core ([`WallIndex::along_a_side`]).
//! The property tests of `crate::tests::geometry_index` compare every query with the core bit
//! for bit on random and lattice poses in all official labs; `tests` adds hand-made labs with
//! slanted walls and rays along far sides.
mod ir;
mod point;
pub(crate) mod pretest;
mod ray;

use ciberpath_proto::{Compat, Lab, Point};

use super::edge::Edge;
use super::sight::{Sight, SightLine};
use super::solid::{floor_walls, physical_lab};
use super::walls::Walls;
pub(crate) use ir::{IrScratch, WallEstimate};
pub(crate) use pretest::APPROX_ERROR;
use pretest::{RaySide, ANGLE_TOLERANCE, MAX_APPROX_COORD};

/// Side length of a grid cell, in lab units (half a maze cell; measured fastest on the official
/// mazes against 0.5, 0.75, 1.5 and 2).
const CELL: f64 = 1.0;
/// Growth of each bounding box when registering it, in lab units (relative to coordinate size).
const REGISTRATION_MARGIN: f64 = 1e-6;
/// How much closer than the next cell's entry a hit must be before a ray stops walking.
const STOP_MARGIN: f64 = 0.01;
/// Upper bound on the number of cells (larger labs get larger cells).
const MAX_CELLS: usize = 1 << 20;
/// The sign bit of an `f64`.
const SIGN_BIT: u64 = 1 << 63;
/// Reach of the per-cell corner neighbourhood lists, in lab units.
const CORNER_REACH: f64 = 1.5;

/// The core's walls and, for every cell, the sides and the corners that may lie in it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct WallIndex {
    /// The walls the index is built over; every fallback asks them.
    walls: Walls,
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
    /// The y of every horizontal side and the x of every vertical one, sorted, and how near a
    /// ray's origin must be to one of them for [`WallIndex::along_a_side`].
    horizontal_ys: Vec<f64>,
    vertical_xs: Vec<f64>,
    axis_line_tol: f64,
    /// The sides that are neither horizontal nor vertical (none in Row-pattern labs).
    slanted: Vec<RaySide>,
    /// False when the geometry is not finite: every query then uses the core.
    usable: bool,
    /// The walls left out because they are not physical (floor lines, `super::solid`), behind
    /// the border of a core of their own; asked only whether they hide a beacon. `None` when
    /// there are none.
    floor: Option<Box<Walls>>,
}

/// A side as stored in a cell.
#[derive(Debug, Clone, Copy, PartialEq)]
struct CellEdge {
    side: RaySide,
    height: f64,
    id: u32,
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

impl WallIndex {
    /// The walls of `lab` (border first, [`Walls::new`]) and their index: every wall is an
    /// obstacle, as at 2022.
    pub(crate) fn new(lab: &Lab) -> WallIndex {
        WallIndex::of(Walls::new(lab))
    }

    /// The geometry of `lab` at `compat` (`super::solid`): the index of its physical walls, and
    /// the others kept aside for beacon occlusion. At 2022, and for a lab without lines, this
    /// is [`WallIndex::new`].
    pub(crate) fn at(lab: &Lab, compat: Compat) -> WallIndex {
        let mut index = WallIndex::new(&physical_lab(lab, compat));
        let floor = floor_walls(lab, compat);
        if !floor.is_empty() {
            let floor_lab = Lab {
                name: String::new(),
                width: lab.width,
                height: lab.height,
                beacons: Vec::new(),
                targets: Vec::new(),
                walls: floor,
            };
            index.floor = Some(Box::new(Walls::new(&floor_lab)));
        }
        index
    }

    /// Whether a floor line at least `min_height` high meets the ray before `sight.length`
    /// (`wallDistanceAboveHeight` keeps walls of height ≥ h: a line hides a beacon of height
    /// ≤ 0). The floor's core repeats the border, which the index has already answered for,
    /// so the union is the original's minimum over all walls.
    fn floor_hides(&self, sight: &SightLine, min_height: Option<f64>) -> bool {
        match (&self.floor, min_height) {
            (Some(floor), Some(_)) => Sight::ray_blocked(floor.as_ref(), sight, min_height),
            _ => false,
        }
    }

    /// The index of `walls`.
    fn of(walls: Walls) -> WallIndex {
        let finite = walls
            .corners
            .iter()
            .all(|c| c.x.is_finite() && c.y.is_finite())
            && walls.width.is_finite()
            && walls.height.is_finite();
        if !finite {
            return WallIndex::unusable(walls);
        }
        let (mut xmin, mut ymin) = (0.0f64.min(walls.width), 0.0f64.min(walls.height));
        let (mut xmax, mut ymax) = (0.0f64.max(walls.width), 0.0f64.max(walls.height));
        for c in &walls.corners {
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
        let edge_boxes: Vec<(f64, f64, f64, f64)> = walls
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
        let corner_boxes: Vec<(f64, f64, f64, f64)> =
            walls.corners.iter().map(|c| (c.x, c.y, c.x, c.y)).collect();
        let mut index = WallIndex {
            walls,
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
            horizontal_ys: Vec::new(),
            vertical_xs: Vec::new(),
            axis_line_tol: 0.0,
            slanted: Vec::new(),
            usable: true,
            floor: None,
        };
        let margin = REGISTRATION_MARGIN
            * (1.0 + xmax.abs().max(xmin.abs()).max(ymax.abs()).max(ymin.abs()));
        let (s, ids) = index.bucket(&edge_boxes, margin);
        index.edge_start = s;
        // Every ray origin (inside the grid) and every corner lie in the grid's box, so the L1
        // distance between them is at most its width plus its height.
        let reach = (nx + ny) as f64 * cell;
        index.cell_edges = ids
            .iter()
            .map(|&id| {
                let edge = &index.walls.edges[id as usize];
                CellEdge {
                    side: RaySide::new(edge, reach),
                    height: edge.height,
                    id,
                }
            })
            .collect();
        index.edge_ids = ids;
        index.sort_side_lines(reach);
        let (s, ids) = index.bucket(&corner_boxes, margin);
        index.corner_start = s;
        index.corner_points = ids
            .iter()
            .map(|&k| index.walls.corners[k as usize])
            .collect();
        let (s, ids) = index.bucket(&corner_boxes, margin + CORNER_REACH);
        index.near_corner_start = s;
        index.sort_near_corners(&ids);
        index
    }

    /// Fills the side lines of [`WallIndex::along_a_side`]. Its tolerance is the pre-tests'
    /// end-point tolerance (`ANGLE_TOLERANCE · reach`) plus as much again, the most a ray within
    /// `ANGLE_TOLERANCE` of an axis drifts over the lab: from farther off a side's line, both
    /// ends of the side are clearly off the ray's line. A ray more than `ANGLE_TOLERANCE` off
    /// the axis crosses an axis-parallel side at an angle whose intersection errs by ≲ 1e-5,
    /// far below `STOP_MARGIN`.
    fn sort_side_lines(&mut self, reach: f64) {
        let edges = &self.walls.edges;
        let sorted = |mut v: Vec<f64>| {
            v.sort_by(f64::total_cmp);
            v.dedup();
            v
        };
        let (point, horizontal, vertical) = (
            |e: &&Edge| e.a.x == e.b.x && e.a.y == e.b.y,
            |e: &&Edge| e.a.y == e.b.y,
            |e: &&Edge| e.a.x == e.b.x,
        );
        self.horizontal_ys = sorted(edges.iter().filter(horizontal).map(|e| e.a.y).collect());
        self.vertical_xs = sorted(edges.iter().filter(vertical).map(|e| e.a.x).collect());
        self.axis_line_tol = 2.0 * ANGLE_TOLERANCE * reach;
        // A zero-length side gives α == β for every origin: a plain distance, never NaN.
        self.slanted = edges
            .iter()
            .filter(|e| !(horizontal(e) || vertical(e) || point(e)))
            .map(|e| RaySide::new(e, reach))
            .collect();
    }

    /// The brute-force core the index answers for.
    pub(crate) fn walls(&self) -> &Walls {
        &self.walls
    }

    /// Fills `near_corner_points` / `near_corner_gap` from the CSR ids, each cell's corners
    /// sorted by their distance to the cell (a hair less, so it stays a lower bound).
    fn sort_near_corners(&mut self, ids: &[u32]) {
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
                let q = self.walls.corners[k as usize];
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

    /// An index that answers every query with the core (non-finite geometry).
    fn unusable(walls: Walls) -> WallIndex {
        WallIndex {
            walls,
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
            horizontal_ys: Vec::new(),
            vertical_xs: Vec::new(),
            axis_line_tol: 0.0,
            slanted: Vec::new(),
            usable: false,
            floor: None,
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

    /// Whether a ray from `p` along one of `units` may run (nearly) along the line of some side:
    /// the original then intersects that side wherever it lies, with a NaN or an
    /// ill-conditioned "hit" anywhere along the ray, and only the core can answer. For a
    /// horizontal (vertical) side that takes a ray within [`ANGLE_TOLERANCE`] of horizontal
    /// (vertical) from within `axis_line_tol` of the side's line; for a slanted side, `p`
    /// (nearly) on its line.
    #[inline]
    fn along_a_side(&self, p: Point, units: &[Point]) -> bool {
        // |component| ≤ ANGLE_TOLERANCE on the bits (NaN is not near an axis).
        let near_axis = |v: f64| v.to_bits() & !SIGN_BIT <= ANGLE_TOLERANCE.to_bits();
        let axis_parallel = units
            .iter()
            .any(|d| (near_axis(d.x) || near_axis(d.y)) && self.along_an_axis_side(p, *d));
        axis_parallel || (!self.slanted.is_empty() && self.near_slanted_line(p))
    }

    /// The axis-parallel half of [`WallIndex::along_a_side`], for a ray near an axis.
    #[cold]
    #[inline(never)]
    fn along_an_axis_side(&self, p: Point, d: Point) -> bool {
        let near = |lines: &[f64], v: f64| {
            let i = lines.partition_point(|&s| s < v - self.axis_line_tol);
            lines.get(i).is_some_and(|&s| s <= v + self.axis_line_tol)
        };
        (d.y.abs() <= ANGLE_TOLERANCE && near(&self.horizontal_ys, p.y))
            || (d.x.abs() <= ANGLE_TOLERANCE && near(&self.vertical_xs, p.x))
    }

    /// The slanted half of [`WallIndex::along_a_side`].
    #[cold]
    #[inline(never)]
    fn near_slanted_line(&self, p: Point) -> bool {
        self.slanted.iter().any(|side| side.near_line(p))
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
}

impl Sight for WallIndex {
    fn walls(&self) -> &Walls {
        &self.walls
    }

    fn wall_distance_below(&self, p: Point, limit: f64) -> bool {
        WallIndex::wall_distance_below(self, p, limit)
    }

    fn ray_blocked(&self, sight: &SightLine, min_height: Option<f64>) -> bool {
        WallIndex::ray_blocked(self, sight, min_height)
    }
}

#[cfg(test)]
mod tests;
