//! The cells of a lab, their sides and the usable pieces of each side: the geometry of the
//! cycles lower bound's distance (`physics.md` §1.5, §1.6, §4; [`super`] explains the
//! construction).
//!
//! Distances here use `hypot`: the bound is a lower bound, not a replay of the original's
//! arithmetic, so it does not share the simulator's C-exact `distance`.
use ciberpath_proto::{Lab, Point, Wall};

use super::{CELL, EPS, PIECE};
use crate::geometry::ROBOT_RADIUS;

/// A cell side: whether it can be crossed, and its usable part cut into pieces of at most
/// [`PIECE`] (a single point when nothing but its middle is usable).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Side {
    pub(super) open: bool,
    pub(super) pieces: Vec<(Point, Point)>,
}

/// The cells of a lab and their sides (module documentation).
pub(super) struct SideGraph {
    cols: usize,
    rows: usize,
    /// Vertical sides first (`rows × (cols − 1)`, between (r, c) and (r, c + 1)), then
    /// horizontal ones (`(rows − 1) × cols`, between (r, c) and (r + 1, c)).
    pub(super) sides: Vec<Side>,
    /// Every wall is a Row-pattern wall: a rectangle at most 0.2 thick, centred on a cell line,
    /// from one cell corner to another. Then the free part of every side is one interval.
    pub(super) thin_walls_only: bool,
}

impl SideGraph {
    pub(super) fn new(lab: &Lab) -> SideGraph {
        let cols = ((lab.width / CELL - EPS).ceil().max(1.0)) as usize;
        let rows = ((lab.height / CELL - EPS).ceil().max(1.0)) as usize;
        let rects: Vec<Rect> = lab.walls.iter().filter_map(Rect::of_wall).collect();
        let thin_walls_only =
            rects.len() == lab.walls.len() && rects.iter().all(Rect::is_on_cell_lines);
        let in_wall = |p: Point| {
            p.x.abs() < EPS
                || p.y.abs() < EPS
                || (p.x - lab.width).abs() < EPS
                || (p.y - lab.height).abs() < EPS
                || rects.iter().any(|r| r.contains(p))
        };
        let side = |a: Point, b: Point| {
            let closed = rects.iter().any(|r| r.contains(a) && r.contains(b));
            let length = distance(a, b);
            let (ux, uy) = ((b.x - a.x) / length, (b.y - a.y) / length);
            let cut_a = if in_wall(a) { ROBOT_RADIUS } else { 0.0 };
            let cut_b = if in_wall(b) { ROBOT_RADIUS } else { 0.0 };
            let usable = length - cut_a - cut_b;
            let at = |t: f64| Point {
                x: a.x + ux * t,
                y: a.y + uy * t,
            };
            let open = !closed && usable >= -EPS;
            let count = if open {
                ((usable.max(0.0) / PIECE).ceil() as usize).max(1)
            } else {
                0
            };
            let step = usable.max(0.0) / count.max(1) as f64;
            let pieces = (0..count)
                .map(|i| {
                    let t = cut_a + step * i as f64;
                    (at(t), at(t + step))
                })
                .collect();
            Side { open, pieces }
        };
        let mut sides = Vec::new();
        for r in 0..rows {
            for c in 0..cols.saturating_sub(1) {
                let x = CELL * (c + 1) as f64;
                let (y0, y1) = (CELL * r as f64, (CELL * (r + 1) as f64).min(lab.height));
                sides.push(side(Point { x, y: y0 }, Point { x, y: y1 }));
            }
        }
        for r in 0..rows.saturating_sub(1) {
            for c in 0..cols {
                let y = CELL * (r + 1) as f64;
                let (x0, x1) = (CELL * c as f64, (CELL * (c + 1) as f64).min(lab.width));
                sides.push(side(Point { x: x0, y }, Point { x: x1, y }));
            }
        }
        SideGraph {
            cols,
            rows,
            sides,
            thin_walls_only,
        }
    }

    /// Every cell `(row, col)`, row by row from the bottom.
    pub(super) fn cells(&self) -> impl Iterator<Item = (usize, usize)> {
        let cols = self.cols;
        (0..self.rows).flat_map(move |r| (0..cols).map(move |c| (r, c)))
    }

    /// The cell holding `p` (clamped into the lab).
    pub(super) fn cell_of(&self, p: Point) -> (usize, usize) {
        let clamp = |v: f64, n: usize| ((v / CELL).floor().max(0.0) as usize).min(n - 1);
        (clamp(p.y, self.rows), clamp(p.x, self.cols))
    }

    /// Distance from `p` to the square of `cell` (0 inside).
    pub(super) fn cell_distance(&self, (r, c): (usize, usize), p: Point) -> f64 {
        let (x0, y0) = (CELL * c as f64, CELL * r as f64);
        let dx = (x0 - p.x).max(p.x - (x0 + CELL)).max(0.0);
        let dy = (y0 - p.y).max(p.y - (y0 + CELL)).max(0.0);
        dx.hypot(dy)
    }

    /// The open sides of a cell, as indices into `sides`.
    pub(super) fn open_sides(&self, (r, c): (usize, usize)) -> Vec<usize> {
        let vertical = |r: usize, c: usize| r * (self.cols - 1) + c;
        let horizontal = |r: usize, c: usize| self.rows * (self.cols - 1) + r * self.cols + c;
        let mut out = Vec::with_capacity(4);
        if c > 0 {
            out.push(vertical(r, c - 1));
        }
        if c + 1 < self.cols {
            out.push(vertical(r, c));
        }
        if r > 0 {
            out.push(horizontal(r - 1, c));
        }
        if r + 1 < self.rows {
            out.push(horizontal(r, c));
        }
        out.retain(|&s| self.sides[s].open);
        out
    }
}

/// An axis-aligned wall rectangle (what Row patterns make, `physics.md` §1.5).
struct Rect {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
}

impl Rect {
    /// The wall's rectangle, if it is one (4 corners, axis-aligned edges).
    fn of_wall(wall: &Wall) -> Option<Rect> {
        let c = &wall.corners;
        if c.len() != 4 {
            return None;
        }
        let axis_aligned = (0..4).all(|i| {
            let (p, q) = (c[i], c[(i + 1) % 4]);
            p.x == q.x || p.y == q.y
        });
        let fold = |f: fn(&Point) -> f64, pick: fn(f64, f64) -> f64, init: f64| {
            c.iter().map(f).fold(init, pick)
        };
        axis_aligned.then(|| Rect {
            x0: fold(|p| p.x, f64::min, f64::INFINITY),
            x1: fold(|p| p.x, f64::max, f64::NEG_INFINITY),
            y0: fold(|p| p.y, f64::min, f64::INFINITY),
            y1: fold(|p| p.y, f64::max, f64::NEG_INFINITY),
        })
    }

    /// A Row-pattern wall (`physics.md` §1.5): at most 0.2 thick, centred on a cell line, its
    /// length from one cell corner to another.
    fn is_on_cell_lines(&self) -> bool {
        let on_line = |v: f64| ((v / CELL).round() * CELL - v).abs() < 1e-6;
        let thin = |a: f64, b: f64| b - a <= 0.2 + 1e-6 && on_line((a + b) / 2.0);
        (thin(self.x0, self.x1) && on_line(self.y0) && on_line(self.y1))
            || (thin(self.y0, self.y1) && on_line(self.x0) && on_line(self.x1))
    }

    fn contains(&self, p: Point) -> bool {
        p.x >= self.x0 - EPS && p.x <= self.x1 + EPS && p.y >= self.y0 - EPS && p.y <= self.y1 + EPS
    }
}

/// Euclidean distance (`hypot`).
pub(super) fn distance(a: Point, b: Point) -> f64 {
    (a.x - b.x).hypot(a.y - b.y)
}

/// Distance from `p` to the segment `ab` (a point when `a == b`).
pub(super) fn point_segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let len_sq = dx * dx + dy * dy;
    let t = if len_sq > 0.0 {
        (((p.x - a.x) * dx + (p.y - a.y) * dy) / len_sq).clamp(0.0, 1.0)
    } else {
        0.0
    };
    distance(
        p,
        Point {
            x: a.x + t * dx,
            y: a.y + t * dy,
        },
    )
}

/// Distance between segments `ab` and `cd`: 0 if they intersect, else the least of the four
/// end-point-to-segment distances.
pub(super) fn segment_distance(a: Point, b: Point, c: Point, d: Point) -> f64 {
    let cross =
        |o: Point, p: Point, q: Point| (p.x - o.x) * (q.y - o.y) - (p.y - o.y) * (q.x - o.x);
    let (d1, d2) = (cross(c, d, a), cross(c, d, b));
    let (d3, d4) = (cross(a, b, c), cross(a, b, d));
    if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
        return 0.0;
    }
    point_segment_distance(a, c, d)
        .min(point_segment_distance(b, c, d))
        .min(point_segment_distance(c, a, b))
        .min(point_segment_distance(d, a, b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_distances() {
        let p = |x, y| Point { x, y };
        assert_eq!(
            segment_distance(p(0.0, 0.0), p(2.0, 0.0), p(1.0, -1.0), p(1.0, 1.0)),
            0.0
        );
        assert_eq!(
            segment_distance(p(0.0, 0.0), p(0.0, 2.0), p(2.0, 0.5), p(2.0, 1.5)),
            2.0
        );
        assert!(
            (segment_distance(p(0.0, 0.5), p(0.0, 1.5), p(0.5, 2.0), p(1.5, 2.0))
                - 0.5f64.hypot(0.5))
            .abs()
                < 1e-12
        );
        assert_eq!(
            point_segment_distance(p(3.0, 4.0), p(0.0, 0.0), p(0.0, 0.0)),
            5.0
        );
    }
}
