//! The ray walk of the index: `cbLab::wallDistance(p, dir)` and `wallDistanceAboveHeight`
//! (`physics.md` §5 "Ray-to-wall distance", §8 occlusion), the beacon occlusion test and the
//! lines of sight of §13.
//!
//! A ray walks the cells it crosses in order (Amanatides–Woo), offering every side of every
//! cell to a [`Scan`]: the pre-test ([`RaySide::test`](super::pretest::RaySide::test)) rejects
//! certain misses, a certain well-conditioned hit is kept with its cheap distance, everything
//! else gets the exact value at once. The walk stops once the best hit is nearer than the next
//! cell's entry by `STOP_MARGIN`, or as soon as the query's [`Bound`] allows.
use ciberpath_proto::Point;

use super::pretest::{RayTest, APPROX_ERROR};
use super::{CellEdge, Origin, WallIndex, STOP_MARGIN};
use crate::cmath::normalize_loops;
use crate::geometry::sight::SightLine;
use crate::geometry::walls::Walls;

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
pub(super) struct Scan {
    /// Smallest candidate value, +∞ when nothing was hit.
    pub(super) best: f64,
    near: [Candidate; MAX_NEAR],
    n: usize,
    /// Normalised direction and its tangent (computed on first need).
    theta: f64,
    tan_theta: Option<f64>,
    /// No hit needed an exact evaluation (every decision had a margin; see `WallEstimate`).
    pub(super) clean: bool,
}

impl Scan {
    pub(super) fn new(theta: f64) -> Scan {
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
    pub(super) fn reset(&mut self, theta: f64) {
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
    pub(super) fn hit(&self) -> bool {
        self.best < f64::INFINITY
    }

    /// The exact minimum (−1 when nothing was hit): the exact values of the near candidates.
    pub(super) fn resolve(&mut self, walls: &Walls, p: Point) -> f64 {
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
                walls.edges[c.id as usize].line_intersection_distance(p, self.theta, tan)
            };
            if v < min {
                min = v;
            }
        }
        min
    }
}

/// A ray direction: its unit vector and the reciprocals of its components (for the cell walk).
#[derive(Debug, Clone, Copy)]
pub(super) struct RayDir {
    d: Point,
    inv: Point,
}

impl RayDir {
    #[inline]
    pub(super) fn new(d: Point) -> RayDir {
        RayDir {
            d,
            inv: Point {
                x: 1.0 / d.x,
                y: 1.0 / d.y,
            },
        }
    }
}

/// How far a ray walk must go.
#[derive(Debug, Clone, Copy)]
pub(super) enum Bound {
    /// To the nearest hit.
    None,
    /// Hits beyond this distance do not matter.
    Upto(f64),
    /// Only `hit < limit` matters.
    Below(f64),
}

impl WallIndex {
    /// `cbLab::wallDistance(p, dir)` / `wallDistanceAboveHeight` (−1 = no hit), equal to
    /// [`Walls::ray_distance`]. `d` is the unit vector of `dir` (to rounding). (The simulator
    /// needs only [`Self::ray_blocked`] and the IR query; the tests check this one too.)
    #[cfg(test)]
    pub(crate) fn ray_distance(
        &self,
        p: Point,
        dir: f64,
        d: Point,
        min_height: Option<f64>,
    ) -> f64 {
        let mut scan = Scan::new(normalize_loops(dir));
        match self.origin(p) {
            Some(o)
                if !self.along_a_side(p, &[d])
                    && self.walk(
                        &o,
                        &RayDir::new(d),
                        min_height,
                        Bound::None,
                        &mut scan,
                        false,
                    ) =>
            {
                scan.resolve(&self.walls, p)
            }
            _ => self.walls.ray_distance(p, dir, min_height),
        }
    }

    /// Whether the ray of `sight`, on walls at least `min_height` high when given, hits a wall
    /// nearer than `sight.length`: the beacon occlusion test (`cbsensor.cpp:252-254`) and the
    /// line of sight of `cbLab::reachable`. Same answer as
    /// `h = Walls::ray_distance(..); h != −1 && h < length`.
    pub(crate) fn ray_blocked(&self, sight: &SightLine, min_height: Option<f64>) -> bool {
        if self.floor_hides(sight, min_height) {
            return true;
        }
        let (p, limit) = (sight.origin, sight.length);
        let mut scan = Scan::new(normalize_loops(sight.dir));
        let walked = self.origin(p).is_some_and(|o| {
            !self.along_a_side(p, &[sight.unit])
                && self.walk(
                    &o,
                    &RayDir::new(sight.unit),
                    min_height,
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
            scan.resolve(&self.walls, p)
        } else {
            self.exact_ray_distance(p, sight.dir, min_height)
        };
        hit != -1.0 && hit < limit
    }

    /// The core's ray distance, when the index cannot give it.
    #[cold]
    #[inline(never)]
    fn exact_ray_distance(&self, p: Point, dir: f64, min_height: Option<f64>) -> f64 {
        self.walls.ray_distance(p, dir, min_height)
    }

    /// Walks the cells crossed by the ray from `o.p` along `d` (the direction `scan.theta`),
    /// collecting its hits into `scan`. Stops once the best hit is nearer than the next cell's
    /// entry (minus [`STOP_MARGIN`]), or earlier as `bound` allows. Returns false when only the
    /// brute-force loop can answer (a NaN distance, too many near-equal hits, a non-finite
    /// direction).
    pub(super) fn walk(
        &self,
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
                if !self.offer_test(p, cell_edge, cell_edge.side.test(p, d), scan) {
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

    /// Offers one edge's ray test to a scan: a well-conditioned hit as its cheap value when the
    /// fast path is allowed, anything else through [`Self::offer_exact`]. `false` when the scan
    /// is decided and the walk can stop.
    pub(super) fn offer_test(
        &self,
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
            test => self.offer_exact(p, cell_edge, test, scan),
        }
    }

    /// The slow path of a ray test: the exact distance of a borderline or ill-conditioned side,
    /// offered to `scan`. False when it is NaN or the scan overflows (brute force needed).
    #[cold]
    #[inline(never)]
    fn offer_exact(&self, p: Point, cell_edge: &CellEdge, test: RayTest, scan: &mut Scan) -> bool {
        let edge = &self.walls.edges[cell_edge.id as usize];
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
}
