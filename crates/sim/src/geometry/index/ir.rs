//! The IR query of the index: the wall part of one IR sensor (`physics.md` §5,
//! `cbsensor.cpp:332-346`) — the minimum of the rays at ψ, ψ+π/6 and ψ−π/6 and of the corners
//! within ±π/6, combined with the original's `−1`/`<` logic.
//!
//! Only the minimum matters, so each ray is walked only as far as the nearest hit found so far
//! (the side rays, usually the nearer, go first), corners are searched only within that
//! distance, and only the rays whose cheap distance may be the minimum get exact values (about
//! one tan per sensor).
use ciberpath_proto::Point;

use super::pretest::{classify_corner, Class, APPROX_ERROR};
use super::ray::{Bound, RayDir, Scan};
use super::{Origin, WallIndex, CORNER_REACH, REGISTRATION_MARGIN, STOP_MARGIN};
use crate::cmath::{normalize_loops, PI, PI_6};
use crate::geometry::edge::corner_in_cone;
use crate::geometry::plane::distance;
use crate::geometry::walls::Walls;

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
    walls: &Walls,
    p: Point,
    scans: &mut [Scan; 3],
    approx_min: f64,
    corner: Option<f64>,
) -> f64 {
    let cutoff = corner.map_or(approx_min, |c| c.min(approx_min)) + 2.0 * APPROX_ERROR;
    let mut min = corner.unwrap_or(f64::INFINITY);
    for scan in scans.iter_mut() {
        if scan.hit() && scan.best <= cutoff {
            let v = scan.resolve(walls, p);
            if v < min {
                min = v;
            }
        }
    }
    min
}

/// The IR wall query before its final exact evaluation.
enum IrScan {
    /// Answered exactly (by the core).
    Exact(f64),
    /// The three ray scans are in the caller's array; their cheap minimum, the nearest corner
    /// below it, and whether every decision had its margin (no exact test was needed).
    Scanned {
        approx_min: f64,
        corner: Option<f64>,
        clean: bool,
    },
}

/// Working memory of [`WallIndex::ir_walls_estimate`], kept by the caller so a query does not
/// re-initialise it.
#[derive(Debug, Clone)]
pub(crate) struct IrScratch {
    scans: [Scan; 3],
}

impl Default for IrScratch {
    fn default() -> IrScratch {
        IrScratch {
            scans: [Scan::new(0.0); 3],
        }
    }
}

/// The result of [`WallIndex::ir_walls_estimate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct WallEstimate {
    /// The distance (−1 = nothing, only when exact).
    pub(crate) value: f64,
    /// False when `value` may differ from the exact result by up to [`APPROX_ERROR`].
    pub(crate) exact: bool,
    /// Every decision was taken with its full margin, without an exact angular test or exact
    /// distance: then an origin moved by less than 1e-14 gives an estimate within another 1e-10
    /// of this one (the decisions are the same, distances move by at most 100× the offset).
    pub(crate) clean: bool,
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

impl WallIndex {
    /// The wall part of one IR sensor at `p` with axis `psi` (unit vector `d`), equal to
    /// [`Walls::ir_walls`].
    pub(crate) fn ir_walls(&self, p: Point, psi: f64, d: Point) -> f64 {
        let mut scans = [Scan::new(0.0); 3];
        match self.ir_scan(p, psi, d, &mut scans) {
            IrScan::Exact(v) => v,
            IrScan::Scanned {
                approx_min, corner, ..
            } => finish_ir(&self.walls, p, &mut scans, approx_min, corner),
        }
    }

    /// [`WallIndex::ir_walls`] without the final exact evaluation: the result is either exact,
    /// or a non-negative value within [`APPROX_ERROR`] of the exact one (the minimum of the cheap
    /// crossing distances and the exact corner distances).
    pub(crate) fn ir_walls_estimate(
        &self,
        p: Point,
        psi: f64,
        d: Point,
        scratch: &mut IrScratch,
    ) -> WallEstimate {
        match self.ir_scan(p, psi, d, &mut scratch.scans) {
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

    /// The core's answer, when the index cannot give it.
    #[cold]
    #[inline(never)]
    fn exact(&self, p: Point, psi: f64) -> IrScan {
        IrScan::Exact(self.walls.ir_walls(p, psi))
    }

    /// The walks and the corner search of [`WallIndex::ir_walls`].
    fn ir_scan(&self, p: Point, psi: f64, d: Point, scans: &mut [Scan; 3]) -> IrScan {
        let Some(o) = self.origin(p) else {
            return self.exact(p, psi);
        };
        if !(-PI..=PI).contains(&psi) || !d.x.is_finite() || !d.y.is_finite() {
            return self.exact(p, psi);
        }
        let cone = Cone::new(psi, d);
        if self.along_a_side(p, &cone.units) {
            return self.exact(p, psi);
        }
        for (scan, &theta) in scans.iter_mut().zip(&cone.thetas) {
            scan.reset(theta);
        }
        // The three rays start in the same cell: its sides are tested once for all of them.
        if !self.first_cell(&o, &cone, scans) {
            return self.exact(p, psi);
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
            if !self.walk(&o, ray, None, bound, scan, true) {
                return self.exact(p, psi);
            }
            if scan.best < approx_min {
                approx_min = scan.best;
            }
        }
        if approx_min == f64::INFINITY {
            // No ray hit anything (outside the lab): let the core decide.
            return self.exact(p, psi);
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

    /// Tests the sides of the origin's cell against the three rays of `cone`, sharing the
    /// origin-dependent arithmetic. False when only the core can answer.
    fn first_cell(&self, o: &Origin, cone: &Cone, scans: &mut [Scan; 3]) -> bool {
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
                if !self.offer_test(o.p, cell_edge, test, scan) {
                    return false;
                }
            }
        }
        true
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
}
