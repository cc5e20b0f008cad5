//! The far-wall skip of [`Walls`]' early-exit queries (an acceleration with the original's
//! answers; `physics.md` §13 uses these queries through the distance graph).
//!
//! The two early-exit queries leave out walls that cannot change their answer,
//! with the same result as visiting every wall:
//! * [`distance_below`](Walls::distance_below): a wall whose bounding box is at least
//!   `limit + 10⁻⁶` from the point has no edge closer than `limit` (the edge distances are
//!   computed to ~10⁻¹⁵); for limits up to the robot's diameter only the walls listed for the
//!   point's 1 × 1 square are looked at.
//! * [`ray_blocked_before`](Walls::ray_blocked_before): the answer is "the first edge (in wall
//!   order) that the ray's bearing meets does not give `NaN`, and some such edge is closer
//!   than `limit`". A wall with only axis-parallel edges, whose box is more than
//!   [`SKIP_MARGIN`] from the segment origin → origin + limit·direction (outside its bounding
//!   box grown by the margin, or clear of its line by the margin), and whose edge lines all pass
//!   at least [`OFF_LINE`] from the origin, can only report hits beyond `limit`: a hit is where
//!   the ray's line crosses the edge, which lies on the forward ray more than the margin from
//!   the segment, so beyond `limit`; the original's `tan` intersection and the bearings of the
//!   angular test are off by at most ~10⁻³ there (the origin is not nearly on the edge's line,
//!   coordinates below [`SKIP_EXTENT`]), and it is never `NaN` (that needs the origin exactly
//!   on an edge's line or a zero-length edge). So skipped walls never report `NaN` and never a
//!   hit before `limit`.
//! * When every wall is axis-parallel and the origin is off every corner's x and y by
//!   [`OFF_LINE`], no wall can give `NaN`, so any hit decides and the order is free: the walls
//!   near the segment's two ends come first, and a sure crossing
//!   ([`Ray::clearly_hits_before`]) is looked for before the original's arithmetic. Otherwise
//!   the remaining walls are walked in order, and on a `NaN` the query is redone over every wall.
//!
//! The tests `far_wall_skip_changes_no_answer` and the distance graph's
//! `far_wall_skip_changes_no_distance` compare both ways bit for bit.
use ciberpath_proto::{Lab, Point, Wall};

use super::{polygon_distance, polygon_ray_distance, Ray, Walls, ROBOT_RADIUS};

/// A ray origin must be this far before an edge crossing, and the crossing this far before the
/// query's limit, for [`Ray::clearly_hits_before`] to count it without the original's
/// arithmetic (whose error it has to exceed: at most ~10⁻³, see the module documentation).
const CROSS_MARGIN: f64 = 0.01;

impl Ray {
    /// A sure hit before `limit` on some edge of `corners`, decided without trigonometry: the
    /// edge's ends lie clearly on both sides of the ray's line (as [`Ray::side`] judges it) and
    /// the crossing is more than [`CROSS_MARGIN`] ahead of the origin and before `limit`. The
    /// bearings of the ends are then on both sides of the ray's by far more than their
    /// rounding, so the original's angular test takes the edge, and its intersection distance
    /// is within its error of the crossing's. Only for walls that cannot give `NaN` (see the
    /// module documentation).
    fn clearly_hits_before(&self, corners: &[Point], limit: f64) -> bool {
        let Some(&last) = corners.last() else {
            return false;
        };
        let mut a = last;
        let mut side_a = self.signed_offset(a);
        for &b in corners {
            let side_b = self.signed_offset(b);
            if (side_a.0 > side_a.1 && side_b.0 < -side_b.1)
                || (side_a.0 < -side_a.1 && side_b.0 > side_b.1)
            {
                let (ta, tb) = (self.along(a), self.along(b));
                let t = ta + (tb - ta) * side_a.0 / (side_a.0 - side_b.0);
                if t > CROSS_MARGIN && t < limit - CROSS_MARGIN {
                    return true;
                }
            }
            a = b;
            side_a = side_b;
        }
        false
    }

    /// How far `q` lies along the ray's direction from its origin.
    pub(super) fn along(&self, q: Point) -> f64 {
        self.ux * (q.x - self.p.x) + self.uy * (q.y - self.p.y)
    }

    /// The signed distance of `q` from the ray's line (left positive) and the margin within
    /// which [`Ray::side`] calls it "near": 10⁻⁹ relative to |q − p|.
    pub(super) fn signed_offset(&self, q: Point) -> (f64, f64) {
        let (dx, dy) = (q.x - self.p.x, q.y - self.p.y);
        (
            self.ux * dy - self.uy * dx,
            1e-9 * (1.0 + dx.abs() + dy.abs()),
        )
    }
}
/// The far-wall skip of [`Walls`] leaves out walls this much beyond a query's reach (50 times
/// the worst error of the original's intersection arithmetic it has to cover).
const SKIP_MARGIN: f64 = 0.05;
/// A ray origin closer than this to the line of one of a wall's edges keeps that wall in.
const OFF_LINE: f64 = 1e-6;
/// The far-wall skip is used only while every coordinate is below this in magnitude, the range
/// its error bound covers.
const SKIP_EXTENT: f64 = 1000.0;

/// Whether a coordinate or length is inside the range the skip's error bound covers.
fn within(v: f64) -> bool {
    v.abs() < SKIP_EXTENT
}

/// The bounding box of one inner wall, for the far-wall skip.
#[derive(Debug, Clone, Copy)]
struct WallBox {
    min: Point,
    max: Point,
    /// Every edge is horizontal or vertical, of non-zero length (Row-pattern walls are).
    axis_aligned: bool,
    /// Every corner's coordinates are the box's (a rectangle).
    rectangle: bool,
}

impl WallBox {
    fn of(corners: &[Point]) -> WallBox {
        let mut min = Point {
            x: f64::INFINITY,
            y: f64::INFINITY,
        };
        let mut max = Point {
            x: f64::NEG_INFINITY,
            y: f64::NEG_INFINITY,
        };
        for c in corners {
            min = Point {
                x: min.x.min(c.x),
                y: min.y.min(c.y),
            };
            max = Point {
                x: max.x.max(c.x),
                y: max.y.max(c.y),
            };
        }
        let edges = corners
            .iter()
            .zip(corners.iter().cycle().skip(1))
            .take(corners.len());
        let axis_aligned = edges.into_iter().all(|(a, b)| (a.x == b.x) != (a.y == b.y));
        let rectangle = corners
            .iter()
            .all(|c| (c.x == min.x || c.x == max.x) && (c.y == min.y || c.y == max.y));
        WallBox {
            min,
            max,
            axis_aligned,
            rectangle,
        }
    }

    /// Whether `p` is at least [`OFF_LINE`] from the line of every edge of the (axis-aligned)
    /// polygon `corners` of this box: both coordinates away from every corner's.
    fn off_lines(&self, p: Point, corners: &[Point]) -> bool {
        let off = |c: &Point| (p.x - c.x).abs() >= OFF_LINE && (p.y - c.y).abs() >= OFF_LINE;
        if self.rectangle {
            off(&self.min) && off(&self.max)
        } else {
            corners.iter().all(off)
        }
    }

    /// Euclidean distance from `p` to the box (0 inside); +∞ for a wall without corners.
    fn gap(&self, p: Point) -> f64 {
        let dx = (self.min.x - p.x).max(p.x - self.max.x).max(0.0);
        let dy = (self.min.y - p.y).max(p.y - self.max.y).max(0.0);
        (dx * dx + dy * dy).sqrt()
    }

    /// Whether the box lies outside the rectangle `lo`–`hi`.
    fn outside(&self, lo: Point, hi: Point) -> bool {
        self.max.x < lo.x || self.min.x > hi.x || self.max.y < lo.y || self.min.y > hi.y
    }

    /// Whether the whole box is more than `margin` away from the line through `p` with unit
    /// direction `(ux, uy)`.
    fn clear_of_line(&self, p: Point, ux: f64, uy: f64, margin: f64) -> bool {
        let (cx, cy) = (
            (self.min.x + self.max.x) / 2.0,
            (self.min.y + self.max.y) / 2.0,
        );
        let (hx, hy) = (
            (self.max.x - self.min.x) / 2.0,
            (self.max.y - self.min.y) / 2.0,
        );
        let offset = ux * (cy - p.y) - uy * (cx - p.x);
        offset.abs() - (uy.abs() * hx + ux.abs() * hy) > margin
    }
}

/// How far around a 1 × 1 bucket of [`WallBuckets`] its walls reach: the robot's diameter.
const BUCKET_REACH: f64 = 2.0 * ROBOT_RADIUS;

/// The inner walls near each 1 × 1 square of the lab (walls whose box comes within
/// [`BUCKET_REACH`] of it), in wall order; squares outside the lab's box have no list.
#[derive(Debug, Clone, Default)]
struct WallBuckets {
    cols: usize,
    rows: usize,
    /// `items[offsets[k]..offsets[k + 1]]` are the walls of bucket k (row-major).
    offsets: Vec<u32>,
    items: Vec<u32>,
}

impl WallBuckets {
    fn new(width: f64, height: f64, boxes: &[WallBox]) -> WallBuckets {
        let (cols, rows) = (
            width.ceil().max(1.0) as usize,
            height.ceil().max(1.0) as usize,
        );
        let span = |lo: f64, hi: f64, n: usize| {
            let first = ((lo - BUCKET_REACH).floor().max(0.0) as usize).min(n);
            let last = ((hi + BUCKET_REACH).floor().max(-1.0) + 1.0).min(n as f64) as usize;
            first..last.max(first)
        };
        let mut lists = vec![Vec::new(); cols * rows];
        for (i, b) in boxes.iter().enumerate() {
            if b.min.x > b.max.x {
                continue; // no corners
            }
            for r in span(b.min.y, b.max.y, rows) {
                for c in span(b.min.x, b.max.x, cols) {
                    lists[r * cols + c].push(i as u32);
                }
            }
        }
        let mut offsets = Vec::with_capacity(lists.len() + 1);
        let mut items = Vec::new();
        offsets.push(0);
        for list in lists {
            items.extend(list);
            offsets.push(items.len() as u32);
        }
        WallBuckets {
            cols,
            rows,
            offsets,
            items,
        }
    }

    /// The walls near the bucket of `p`: every wall whose box is within [`BUCKET_REACH`] of
    /// `p`; `None` outside the lab's buckets.
    fn near(&self, p: Point) -> Option<&[u32]> {
        if !(p.x >= 0.0 && p.y >= 0.0) {
            return None;
        }
        let (c, r) = (p.x.floor() as usize, p.y.floor() as usize);
        if c >= self.cols || r >= self.rows {
            return None;
        }
        let k = r * self.cols + c;
        Some(&self.items[self.offsets[k] as usize..self.offsets[k + 1] as usize])
    }
}

/// Whether `v` is at least [`OFF_LINE`] from every value of the sorted list `sorted`.
fn off_all(sorted: &[f64], v: f64) -> bool {
    let i = sorted.partition_point(|&s| s < v);
    let after = sorted.get(i).is_none_or(|&s| s - v >= OFF_LINE);
    let before = i == 0 || v - sorted[i - 1] >= OFF_LINE;
    after && before
}
/// What the far-wall skip knows of a lab's inner walls.
#[derive(Debug, Clone)]
pub(crate) struct FarWalls {
    /// One box per inner wall.
    boxes: Vec<WallBox>,
    /// Whether the skip may be used for this lab.
    pub(super) skip: bool,
    /// Whether every inner wall has only axis-parallel edges.
    axis_aligned: bool,
    /// The sorted x and y coordinates of every corner, border included.
    xs: Vec<f64>,
    ys: Vec<f64>,
    /// The walls near each square.
    buckets: WallBuckets,
}

/// Labs with more 1 × 1 squares than this get no buckets (queries then look at every box).
const MAX_BUCKETS: f64 = 65536.0;

impl FarWalls {
    /// The boxes, coordinates and buckets of `lab`'s walls.
    pub(crate) fn new(lab: &Lab) -> FarWalls {
        let (w, h) = (lab.width, lab.height);
        let boxes: Vec<WallBox> = lab.walls.iter().map(|w| WallBox::of(&w.corners)).collect();
        let skip = within(w)
            && within(h)
            && lab
                .walls
                .iter()
                .flat_map(|w| &w.corners)
                .all(|c| within(c.x) && within(c.y));
        let axis_aligned = boxes.iter().all(|b| b.axis_aligned);
        let sorted = |coordinate: fn(&Point) -> f64| {
            let mut v: Vec<f64> = lab
                .walls
                .iter()
                .flat_map(|w| &w.corners)
                .map(coordinate)
                .chain([0.0, coordinate(&Point { x: w, y: h })])
                .collect();
            v.sort_by(f64::total_cmp);
            v.dedup();
            v
        };
        let (xs, ys) = (sorted(|c| c.x), sorted(|c| c.y));
        let buckets = if skip && w.ceil() * h.ceil() <= MAX_BUCKETS {
            WallBuckets::new(w, h, &boxes)
        } else {
            WallBuckets::default()
        };
        FarWalls {
            boxes,
            skip,
            axis_aligned,
            xs,
            ys,
            buckets,
        }
    }
}

impl Walls<'_> {
    /// Whether some inner wall is closer than `limit` to `p`, skipping far walls.
    pub(super) fn inner_distance_below(&self, p: Point, limit: f64) -> bool {
        let far = &self.far;
        let skip = far.skip && limit.is_finite();
        let close = |i: usize| polygon_distance(&self.inner[i].corners, p) < limit;
        if skip && limit + OFF_LINE <= BUCKET_REACH {
            // Every wall within BUCKET_REACH of p is in p's bucket.
            if let Some(near) = far.buckets.near(p) {
                return near.iter().any(|&i| close(i as usize));
            }
        }
        (0..self.inner.len())
            .any(|i| !(skip && far.boxes[i].gap(p) >= limit + OFF_LINE) && close(i))
    }

    /// [`Walls::ray_blocked_before`] over the walls that can matter; `None` when the skip does
    /// not apply (skip off, non-finite or huge input) or one of them reports `NaN` (then only
    /// the full walk in order knows the answer).
    pub(super) fn ray_blocked_skipping(&self, ray: &Ray, limit: f64) -> Option<bool> {
        let (far, p) = (&self.far, ray.p);
        if !(far.skip && ray.prunable && within(p.x) && within(p.y) && within(limit)) {
            return None;
        }
        let q = Point {
            x: p.x + limit * ray.ux,
            y: p.y + limit * ray.uy,
        };
        let lo = Point {
            x: p.x.min(q.x) - SKIP_MARGIN,
            y: p.y.min(q.y) - SKIP_MARGIN,
        };
        let hi = Point {
            x: p.x.max(q.x) + SKIP_MARGIN,
            y: p.y.max(q.y) + SKIP_MARGIN,
        };
        let near =
            |b: &WallBox| !(b.outside(lo, hi) || b.clear_of_line(p, ray.ux, ray.uy, SKIP_MARGIN));
        // "Clean": never NaN for this origin (axis-parallel edges whose lines miss it).
        let clean = |wall: &Wall, b: &WallBox| b.axis_aligned && b.off_lines(p, &wall.corners);
        let walls = || self.inner.iter().zip(&far.boxes);
        let hit = |corners: &[Point]| {
            let dist = polygon_ray_distance(corners, ray);
            (dist != -1.0 && dist < limit, dist.is_nan())
        };
        if far.axis_aligned && off_all(&far.xs, p.x) && off_all(&far.ys, p.y) {
            // No wall can give NaN, so the first reporting edge is never NaN and any hit
            // decides, in any order: first the walls at either end of the segment (a tangent
            // leaving or reaching a corner often runs into that corner's own wall).
            let wall = |&i: &u32| (&self.inner[i as usize].corners[..], &far.boxes[i as usize]);
            let ends = [p, q]
                .into_iter()
                .flat_map(|e| far.buckets.near(e).unwrap_or(&[]))
                .map(wall);
            let rest = walls().map(|(w, b)| (&w.corners[..], b));
            let candidates = || {
                ends.clone()
                    .filter(|(_, b)| near(b))
                    .map(|(corners, _)| corners)
                    .chain(std::iter::once(&self.border[..]))
                    .chain(
                        rest.clone()
                            .filter(|(_, b)| near(b))
                            .map(|(corners, _)| corners),
                    )
            };
            // Sure crossings first (no trigonometry), then the original's test.
            let blocked = candidates().any(|corners| ray.clearly_hits_before(corners, limit))
                || candidates().any(|corners| hit(corners).0);
            return Some(blocked);
        }
        // Some wall may give NaN: walk in wall order, redoing everything on a NaN.
        let visited = std::iter::once(&self.border[..]).chain(
            walls()
                .filter(|(w, b)| near(b) || !clean(w, b))
                .map(|(w, _)| &w.corners[..]),
        );
        for corners in visited {
            match hit(corners) {
                (_, true) => return None,
                (true, _) => return Some(true),
                _ => {}
            }
        }
        Some(false)
    }
}

#[cfg(test)]
mod tests {
    use super::super::PointOps;
    use super::*;
    use crate::test_labs::{p, rect};
    use std::f64::consts::{FRAC_PI_2, PI};

    fn lab(walls: Vec<Wall>) -> Lab {
        crate::test_labs::lab(28.0, 14.0, walls)
    }

    /// A small deterministic generator for the far-wall skip tests (xorshift64*).
    struct Rng(u64);

    impl Rng {
        fn next(&mut self) -> u64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
        }
        /// Uniform in [lo, hi).
        fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * ((self.next() >> 11) as f64 / (1u64 << 53) as f64)
        }
        fn below(&mut self, n: usize) -> usize {
            (self.next() % n as u64) as usize
        }
    }

    /// A 14 × 7 maze of 0.2-thick wall pieces on the cell lines, as Row patterns give (runs that
    /// overlap at their ends, shared edge lines), plus `extra` walls.
    fn maze_lab(rng: &mut Rng, extra: Vec<Wall>) -> Lab {
        let mut walls = Vec::new();
        for row in 0..7 {
            for col in 0..14 {
                let (x, y) = (2.0 * f64::from(col), 2.0 * f64::from(row));
                if col > 0 && rng.below(4) == 0 {
                    walls.push(rect(x - 0.1, y - 0.1, x + 0.1, y + 2.1));
                }
                if row > 0 && rng.below(4) == 0 {
                    walls.push(rect(x - 0.1, y - 0.1, x + 2.1, y + 0.1));
                }
            }
        }
        walls.extend(extra);
        lab(walls)
    }

    /// Ray origins that stress the skip: random points, points exactly on and just beside wall
    /// lines and corners, and tangent points of the 0.5 circles round corners.
    fn origins(rng: &mut Rng, walls: &Walls<'_>, n: usize) -> Vec<Point> {
        let corners: Vec<Point> = walls.iter().flatten().copied().collect();
        (0..n)
            .map(|_| {
                let c = corners[rng.below(corners.len())];
                let angle = rng.uniform(-PI, PI);
                match rng.below(6) {
                    0 => p(rng.uniform(-0.5, 28.5), rng.uniform(-0.5, 14.5)),
                    1 => p(c.x, rng.uniform(0.0, 14.0)),
                    2 => p(
                        rng.uniform(0.0, 28.0),
                        c.y + [0.0, 1e-7, -1e-7, 2e-6][rng.below(4)],
                    ),
                    3 => c,
                    _ => p(c.x + 0.5 * angle.cos(), c.y + 0.5 * angle.sin()),
                }
            })
            .collect()
    }

    /// Every answer of `skipping` equals the one of the same walls visited one by one: lines of
    /// sight towards random points, corners (the bearing exactly through them) and along the
    /// axes, with random limits and limits exactly at corner distances; point distances.
    fn compare_skip(lab: &Lab, rng: &mut Rng, n_origins: usize) -> (usize, usize) {
        let skipping = Walls::new(lab);
        let plain = Walls::new(lab).without_skip();
        let corners: Vec<Point> = skipping.iter().flatten().copied().collect();
        let (mut compared, mut blocked) = (0, 0);
        for o in origins(rng, &skipping, n_origins) {
            for _ in 0..12 {
                let c = corners[rng.below(corners.len())];
                let (dir, limit) = match rng.below(5) {
                    0 => (o.bearing_to(c), o.distance_to(c)),
                    1 => (o.bearing_to(c), rng.uniform(0.0, 35.0)),
                    2 => (
                        [0.0, FRAC_PI_2, -FRAC_PI_2, PI, -PI][rng.below(5)],
                        rng.uniform(0.0, 35.0),
                    ),
                    _ => {
                        let f = p(rng.uniform(0.0, 28.0), rng.uniform(0.0, 14.0));
                        (o.bearing_to(f), o.distance_to(f))
                    }
                };
                let got = skipping.ray_blocked_before(o, dir, limit);
                assert_eq!(
                    got,
                    plain.ray_blocked_before(o, dir, limit),
                    "origin {o:?} bearing {dir} limit {limit}"
                );
                compared += 1;
                blocked += usize::from(got);
            }
            for limit in [0.4995, 0.5, 0.9, rng.uniform(0.0, 3.0)] {
                assert_eq!(
                    skipping.distance_below(o, limit),
                    plain.distance_below(o, limit),
                    "origin {o:?} limit {limit}"
                );
            }
        }
        (compared, blocked)
    }

    #[test]
    fn a_lab_too_large_for_buckets_gives_the_same_answers() {
        let mut rng = Rng(0x2545_F491_4F6C_DD1D);
        let mut l = maze_lab(&mut rng, vec![]);
        (l.width, l.height) = (300.0, 300.0);
        let far = FarWalls::new(&l);
        assert!(far.skip && far.buckets.cols == 0, "skip on, no buckets");
        let (compared, _) = compare_skip(&l, &mut rng, 300);
        assert_eq!(compared, 300 * 12);
    }

    #[test]
    fn far_wall_skip_changes_no_answer() {
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
        let mut total = 0;
        for k in 0..12 {
            // Some labs hold a triangle and a wall with a zero-length edge: walls that may give
            // NaN, where the skip must fall back to the ordered walk.
            let extra = if k % 3 == 2 {
                vec![
                    Wall {
                        height: 4.0,
                        corners: vec![p(8.3, 1.2), p(11.0, 2.5), p(9.0, 5.1)],
                    },
                    Wall {
                        height: 4.0,
                        corners: vec![p(20.1, 6.1), p(21.9, 6.1), p(21.9, 6.1), p(20.1, 7.9)],
                    },
                ]
            } else {
                vec![]
            };
            let l = maze_lab(&mut rng, extra);
            let (compared, blocked) = compare_skip(&l, &mut rng, 1500);
            assert!(
                blocked > compared / 20 && blocked < compared * 19 / 20,
                "both answers occur: {blocked} of {compared}"
            );
            total += compared;
        }
        assert_eq!(total, 12 * 1500 * 12);
    }
}
