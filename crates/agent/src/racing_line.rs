//! The racing line of the control challenge (rmi-2122 C1, `protocol.md` §4.2): a closed smooth
//! path through the loop's cells, in order, that keeps the robot's centre at least a clearance
//! from every wall, and is as short as that allows.
//!
//! **The walls.** Only the loop is known to be free: every side of a loop cell that does not lead
//! to the cell before or after it in the loop is taken as a wall, whatever the map says (an open
//! side to a branch, or to a loop cell further on, must not be cut through: the centre has to
//! enter every cell in order to score it). Each wall is the segment on the cell boundary; the
//! real walls are 0.2-thick rectangles centred on those segments (`physics.md` §1.5) and the
//! border has no thickness, so a centre at distance d from every segment is at least d − 0.1 from
//! every wall: a clearance of 0.6 is contact for a robot of radius 0.5 (§4).
//!
//! **The line.** A lap driven at the wheel limit 0.15 with wheel base 1 (`physics.md` §3.3) goes
//! at v = 0.15 / (1 + |κ|/2) on curvature κ, so it takes (L + Θ/2) / 0.15 cycles for length L
//! and total turning Θ = ∫|κ| ds. Θ/2 does not depend on how tight the turns are, so the fastest
//! line is close to the shortest: the taut string through the loop's cells, wrapped around the
//! wall ends at the clearance. It is found by relaxation, coarse to fine ([`SCHEDULE`]): the
//! cells' centre line, sampled evenly, each point moved half-way towards the midpoint of its
//! neighbours (which shortens and smooths the chain), then pushed out of every wall nearer than
//! the clearance, the chain resampled evenly now and then.
//!
//! **Checked** ([`RacingLine::through`]): every point keeps the clearance, and the cells the
//! line passes through are the loop's, in order, each at least once.
//!
//! **Open lines** ([`RacingLine::open_through`]): the same through a path of cells driven once
//! (a known way home, a transit with nothing to read), from the first cell's centre to the
//! last's, both ends fixed; the first and last cells' other sides are walls too.
//!
//! Frame: the agent's (lab units, origin at the start cell's centre, X east, Y north).
use crate::estimate::wrap;
use crate::map::{Cell, Dir};

/// The relaxation's coarse-to-fine schedule: (spacing of the points in lab units, iterations).
pub const SCHEDULE: [(f64, usize); 3] = [(0.5, 300), (0.25, 150), (0.1, 100)];

/// Iterations between two even resamplings of the chain.
const RESAMPLE_EVERY: usize = 20;

/// Route cells either side of a point's cell whose walls it is kept clear of: with a clearance
/// below 1 (half a cell), a point is that near only to its cell's sides and to the walls that
/// end on its corners, which the sides of the cells before and after it cover.
const NEAR_CELLS: usize = 1;

/// A wall segment on a cell boundary, from `a` to `b`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Segment {
    a: [f64; 2],
    b: [f64; 2],
}

impl Segment {
    /// The point of the segment nearest `p`.
    fn nearest(&self, p: [f64; 2]) -> [f64; 2] {
        let d = [self.b[0] - self.a[0], self.b[1] - self.a[1]];
        let len2 = d[0] * d[0] + d[1] * d[1];
        let t = (((p[0] - self.a[0]) * d[0] + (p[1] - self.a[1]) * d[1]) / len2).clamp(0.0, 1.0);
        [self.a[0] + t * d[0], self.a[1] + t * d[1]]
    }
}

/// The side `dir` of `cell` as a segment.
fn side(cell: Cell, dir: Dir) -> Segment {
    let (cx, cy) = cell.centre();
    let (x0, x1, y0, y1) = (cx - 1.0, cx + 1.0, cy - 1.0, cy + 1.0);
    let (a, b) = match dir {
        Dir::North => ([x0, y1], [x1, y1]),
        Dir::South => ([x0, y0], [x1, y0]),
        Dir::East => ([x1, y0], [x1, y1]),
        Dir::West => ([x0, y0], [x0, y1]),
    };
    Segment { a, b }
}

/// Why no racing line was made.
#[derive(Debug, Clone, PartialEq)]
pub enum LineError {
    /// The route is not a closed loop of 4-neighbour cells without repeats (at least 4 cells),
    /// or for an open line not a path of such cells (at least 2).
    NotALoop,
    /// The relaxed line comes nearer a wall than the clearance (at that point).
    TooNear {
        /// The point, agent frame.
        point: [f64; 2],
        /// Its distance to the nearest wall segment.
        distance: f64,
    },
    /// The line does not pass through the loop's cells in order (the first route index where
    /// it goes astray).
    SkipsCell {
        /// Route index of the cell the line should have entered next.
        expected: usize,
    },
}

impl std::fmt::Display for LineError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LineError::NotALoop => write!(f, "the route is not a closed loop of cells"),
            LineError::TooNear { point, distance } => write!(
                f,
                "the racing line comes {distance:.3} from a wall at ({:.2}, {:.2})",
                point[0], point[1]
            ),
            LineError::SkipsCell { expected } => {
                write!(f, "the racing line skips route cell {expected}")
            }
        }
    }
}

impl std::error::Error for LineError {}

/// A closed (or open) path of evenly spaced points: see the module documentation.
#[derive(Debug, Clone, PartialEq)]
pub struct RacingLine {
    /// The points, evenly spaced, the last joined to the first when closed.
    points: Vec<[f64; 2]>,
    /// The tangent heading at each point (radians, wrapped).
    headings: Vec<f64>,
    /// The distance between consecutive points.
    spacing: f64,
    /// The clearance it keeps.
    clearance: f64,
    /// The loop's walls.
    walls: Walls,
}

/// The loop's walls: for each route cell, the segments of the cells within [`NEAR_CELLS`] of it
/// along the route.
#[derive(Debug, Clone, PartialEq)]
struct Walls {
    route: Vec<Cell>,
    near: Vec<Vec<Segment>>,
    /// A loop (the last cell joined to the first) or an open path.
    closed: bool,
}

impl Walls {
    fn of(route: &[Cell], closed: bool) -> Walls {
        let n = route.len();
        let at = |k: usize, delta: isize| -> Option<usize> {
            let j = k as isize + delta;
            match closed {
                true => Some(j.rem_euclid(n as isize) as usize),
                false => usize::try_from(j).ok().filter(|&j| j < n),
            }
        };
        let own: Vec<Vec<Segment>> = (0..n)
            .map(|k| {
                let (before, after) = (at(k, -1).map(|j| route[j]), at(k, 1).map(|j| route[j]));
                Dir::ALL
                    .into_iter()
                    .filter(|&dir| {
                        let beyond = Some(route[k].step(dir));
                        beyond != before && beyond != after
                    })
                    .map(|dir| side(route[k], dir))
                    .collect()
            })
            .collect();
        let reach = NEAR_CELLS as isize;
        let near = (0..n)
            .map(|k| {
                (-reach..=reach)
                    .filter_map(|delta| at(k, delta))
                    .flat_map(|j| own[j].iter().copied())
                    .collect()
            })
            .collect();
        Walls {
            route: route.to_vec(),
            near,
            closed,
        }
    }

    /// The route index of the cell containing `p`, if a loop cell.
    fn owner(&self, p: [f64; 2]) -> Option<usize> {
        let cell = Cell::containing(p[0], p[1])?;
        self.route.iter().position(|&c| c == cell)
    }

    /// [`Walls::owner`], looked for first among the route cells next to `k` (points move little
    /// in one relaxation step).
    fn owner_near(&self, k: usize, p: [f64; 2]) -> Option<usize> {
        let n = self.route.len();
        let cell = Cell::containing(p[0], p[1])?;
        [k, (k + 1) % n, (k + n - 1) % n]
            .into_iter()
            .find(|&j| self.route[j] == cell && (self.closed || j.abs_diff(k) <= 1))
            .or_else(|| self.owner(p))
    }

    /// Distance from `p` to the nearest wall near route cell `k`.
    fn distance(&self, k: usize, p: [f64; 2]) -> f64 {
        self.near[k]
            .iter()
            .map(|s| {
                let q = s.nearest(p);
                (p[0] - q[0]).hypot(p[1] - q[1])
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// `p` pushed out of every wall near route cell `k` nearer than `clearance`.
    fn push_out(&self, k: usize, mut p: [f64; 2], clearance: f64) -> [f64; 2] {
        for s in &self.near[k] {
            let q = s.nearest(p);
            let (dx, dy) = (p[0] - q[0], p[1] - q[1]);
            let d2 = dx * dx + dy * dy;
            if d2 < clearance * clearance && d2 > 1e-18 {
                let d = d2.sqrt();
                p = [q[0] + dx / d * clearance, q[1] + dy / d * clearance];
            }
        }
        p
    }
}

/// The polyline `points` (closed: the last joined to the first) resampled to evenly spaced
/// points about `spacing` apart; an open one keeps both its ends.
fn resample(points: &[[f64; 2]], spacing: f64, closed: bool) -> Vec<[f64; 2]> {
    let n = points.len();
    let segments = if closed { n } else { n - 1 };
    let mut cumulative = Vec::with_capacity(n + 1);
    let mut total = 0.0;
    cumulative.push(0.0);
    for i in 0..segments {
        let (p, q) = (points[i], points[(i + 1) % n]);
        total += (q[0] - p[0]).hypot(q[1] - p[1]);
        cumulative.push(total);
    }
    let count = ((total / spacing).round() as usize).max(3);
    let step = total / count as f64;
    let mut out = Vec::with_capacity(count + 1);
    let mut i = 0;
    for k in 0..count {
        let s = k as f64 * step;
        while i + 1 < segments && cumulative[i + 1] < s {
            i += 1;
        }
        let (p, q) = (points[i], points[(i + 1) % n]);
        let len = cumulative[i + 1] - cumulative[i];
        let t = if len > 0.0 {
            (s - cumulative[i]) / len
        } else {
            0.0
        };
        out.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
    }
    if !closed {
        out.push(points[n - 1]);
    }
    out
}

/// A racing line being relaxed a few steps at a time ([`LineBuilder::advance`]), so that no
/// agent cycle pays for the whole computation.
#[derive(Debug, Clone, PartialEq)]
pub struct LineBuilder {
    walls: Walls,
    clearance: f64,
    /// The chain (the loop's cell centres at first).
    points: Vec<[f64; 2]>,
    /// The route index of the cell containing each point.
    owners: Vec<usize>,
    /// Relaxation steps done, counted over the whole [`SCHEDULE`].
    done: usize,
}

impl LineBuilder {
    /// The relaxation of the line through the closed `route` (start first, not repeated) at
    /// `clearance`, not started.
    pub fn new(route: &[Cell], clearance: f64) -> Result<LineBuilder, LineError> {
        LineBuilder::of(route, clearance, true)
    }

    /// The relaxation of the open line along `route` (at least 2 cells, from the first cell's
    /// centre to the last's) at `clearance`, not started.
    pub fn new_open(route: &[Cell], clearance: f64) -> Result<LineBuilder, LineError> {
        LineBuilder::of(route, clearance, false)
    }

    /// A loop (`closed`: at least 4 cells, the last beside the first) or an open path (at least
    /// 2), 4-neighbour cells without repeats.
    fn of(route: &[Cell], clearance: f64, closed: bool) -> Result<LineBuilder, LineError> {
        let n = route.len();
        let long_enough = match closed {
            true => n >= 4 && route[0].manhattan(route[n - 1]) == 1,
            false => n >= 2,
        };
        let is_path = long_enough
            && route.windows(2).all(|w| w[0].manhattan(w[1]) == 1)
            && (0..n).all(|k| !route[..k].contains(&route[k]));
        if !is_path {
            return Err(LineError::NotALoop);
        }
        let points = route
            .iter()
            .map(|c| {
                let (x, y) = c.centre();
                [x, y]
            })
            .collect();
        Ok(LineBuilder {
            walls: Walls::of(route, closed),
            clearance,
            points,
            owners: (0..n).collect(),
            done: 0,
        })
    }

    /// Relaxation steps until about `budget` point moves are spent (at least one step): the
    /// line, checked, once the schedule is through; `None` before.
    pub fn advance(&mut self, budget: usize) -> Option<Result<RacingLine, LineError>> {
        let total: usize = SCHEDULE.iter().map(|&(_, iterations)| iterations).sum();
        let mut spent = 0;
        while self.done < total {
            if spent >= budget.max(1) {
                return None;
            }
            if let Err(error) = self.step() {
                return Some(Err(error));
            }
            spent += self.points.len();
        }
        let line = RacingLine::from_points(self.points.clone(), self.clearance, self.walls.clone());
        Some(line.check().map(|()| line))
    }

    /// The whole relaxation at once.
    fn finish(mut self) -> Result<RacingLine, LineError> {
        loop {
            if let Some(line) = self.advance(usize::MAX) {
                return line;
            }
        }
    }

    /// One relaxation step (module documentation), the chain resampled evenly at the step's
    /// spacing every [`RESAMPLE_EVERY`] steps of a stage.
    fn step(&mut self) -> Result<(), LineError> {
        let mut it = self.done;
        let mut spacing = SCHEDULE[0].0;
        for &(stage_spacing, iterations) in &SCHEDULE {
            spacing = stage_spacing;
            if it < iterations {
                break;
            }
            it -= iterations;
        }
        self.done += 1;
        let walls = &self.walls;
        let closed = walls.closed;
        if it % RESAMPLE_EVERY == 0 {
            self.points = resample(&self.points, spacing, closed);
            self.owners = self
                .points
                .iter()
                .map(|&p| walls.owner(p).ok_or(LineError::NotALoop))
                .collect::<Result<_, _>>()?;
        }
        let points = &self.points;
        let m = points.len();
        let relaxed: Vec<[f64; 2]> = (0..m)
            .map(|i| {
                if !closed && (i == 0 || i == m - 1) {
                    return points[i];
                }
                let (a, p, b) = (points[(i + m - 1) % m], points[i], points[(i + 1) % m]);
                let mid = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
                let moved = [(p[0] + mid[0]) / 2.0, (p[1] + mid[1]) / 2.0];
                walls.push_out(self.owners[i], moved, self.clearance)
            })
            .collect();
        for (i, p) in relaxed.into_iter().enumerate() {
            if let Some(k) = walls.owner_near(self.owners[i], p) {
                self.owners[i] = k;
            }
            self.points[i] = p;
        }
        Ok(())
    }
}

impl RacingLine {
    /// The racing line through the closed `route` (start first, not repeated) keeping
    /// `clearance` from the walls (module documentation), checked: [`LineBuilder`] all at once.
    pub fn through(route: &[Cell], clearance: f64) -> Result<RacingLine, LineError> {
        LineBuilder::new(route, clearance)?.finish()
    }

    /// The open racing line along the path `route` (at least 2 cells, without repeats) from the
    /// first cell's centre to the last's, keeping `clearance` from the walls (module
    /// documentation), checked: [`LineBuilder::new_open`] all at once.
    pub fn open_through(route: &[Cell], clearance: f64) -> Result<RacingLine, LineError> {
        LineBuilder::new_open(route, clearance)?.finish()
    }

    /// Whether the line is a loop (else it runs from its first point to its last).
    pub fn is_closed(&self) -> bool {
        self.walls.closed
    }

    /// A line from evenly spaced `points`, its headings from the central differences (one-sided
    /// at the ends of an open line).
    fn from_points(points: Vec<[f64; 2]>, clearance: f64, walls: Walls) -> RacingLine {
        let m = points.len();
        let closed = walls.closed;
        let headings = (0..m)
            .map(|i| {
                let (a, b) = match closed {
                    true => (points[(i + m - 1) % m], points[(i + 1) % m]),
                    false => (points[i.saturating_sub(1)], points[(i + 1).min(m - 1)]),
                };
                (b[1] - a[1]).atan2(b[0] - a[0])
            })
            .collect();
        let segments = if closed { m } else { m - 1 };
        let spacing = (0..segments)
            .map(|i| {
                let (p, q) = (points[i], points[(i + 1) % m]);
                (q[0] - p[0]).hypot(q[1] - p[1])
            })
            .sum::<f64>()
            / segments as f64;
        RacingLine {
            points,
            headings,
            spacing,
            clearance,
            walls,
        }
    }

    /// The checks of the module documentation: the clearance (within the relaxation's last
    /// push, 1 % of it), and one lap of cells, each the next of the route (an open line: from
    /// the first cell to the last, each the next).
    fn check(&self) -> Result<(), LineError> {
        let walls = &self.walls;
        let n = walls.route.len();
        let first = walls
            .owner(self.points[0])
            .ok_or(LineError::SkipsCell { expected: 0 })?;
        if !walls.closed && first != 0 {
            return Err(LineError::SkipsCell { expected: 0 });
        }
        let (mut at, mut entered) = (first, usize::from(!walls.closed));
        let wrap_around = walls.closed.then_some(&self.points[0]);
        for &p in self.points.iter().chain(wrap_around) {
            let expected = (at + 1) % n;
            let k = walls.owner(p).ok_or(LineError::SkipsCell { expected })?;
            let distance = walls.distance(k, p);
            if distance < self.clearance * 0.99 {
                return Err(LineError::TooNear { point: p, distance });
            }
            if k == expected {
                (at, entered) = (k, entered + 1);
            } else if k != at {
                return Err(LineError::SkipsCell { expected });
            }
        }
        if entered != n {
            return Err(LineError::SkipsCell { expected: at });
        }
        Ok(())
    }

    /// Distance from `p` to the nearest wall segment of the loop near the cell containing it
    /// (module documentation); 0 outside the loop's cells.
    pub fn wall_distance(&self, p: [f64; 2]) -> f64 {
        self.walls
            .owner(p)
            .map_or(0.0, |k| self.walls.distance(k, p))
    }

    /// The points.
    pub fn points(&self) -> &[[f64; 2]] {
        &self.points
    }

    /// The distance between consecutive points.
    pub fn spacing(&self) -> f64 {
        self.spacing
    }

    /// The clearance the line keeps from every wall segment.
    pub fn clearance(&self) -> f64 {
        self.clearance
    }

    /// The length of one lap (of an open line: from its first point to its last).
    pub fn length(&self) -> f64 {
        let segments = self.points.len() - usize::from(!self.walls.closed);
        self.spacing * segments as f64
    }

    /// The total absolute turning of one lap (of an open line: along it), Θ = ∫|κ| ds
    /// (radians).
    pub fn turning(&self) -> f64 {
        let m = self.headings.len();
        let segments = m - usize::from(!self.walls.closed);
        (0..segments)
            .map(|i| wrap(self.headings[(i + 1) % m] - self.headings[i]).abs())
            .sum()
    }

    /// The index of point `i`: taken modulo the lap, or for an open line the last point
    /// beyond it.
    fn index(&self, i: usize) -> usize {
        let m = self.points.len();
        match self.walls.closed {
            true => i % m,
            false => i.min(m - 1),
        }
    }

    /// Point `i` (any index: taken modulo the lap; an open line's last point beyond its end).
    pub fn point(&self, i: usize) -> [f64; 2] {
        self.points[self.index(i)]
    }

    /// The tangent heading at arc length `s` from point 0 (any `s`: taken modulo the lap; on
    /// an open line, its end headings beyond its ends), interpolated between the points.
    pub fn heading_at(&self, s: f64) -> f64 {
        let m = self.points.len();
        let u = match self.walls.closed {
            true => (s / self.spacing).rem_euclid(m as f64),
            false => (s / self.spacing).clamp(0.0, (m - 1) as f64),
        };
        let i = self.index(u.floor() as usize);
        let t = u - u.floor();
        let (a, b) = (self.headings[i], self.headings[self.index(i + 1)]);
        wrap(a + t * wrap(b - a))
    }

    /// The nearest point of the line to `p` among points `from ..= from + count` (indices
    /// modulo the lap; on an open line, those within it): its index, the arc length of the foot
    /// of `p` on the segments either side, and the signed lateral offset of `p` (positive left
    /// of the line).
    pub fn project(&self, p: [f64; 2], from: usize, count: usize) -> (usize, f64, f64) {
        let m = self.points.len();
        let d2 = |q: [f64; 2]| (q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2);
        let (from, count) = match self.walls.closed {
            true => (from, count),
            false => {
                let from = from.min(m - 1);
                (from, count.min(m - 1 - from))
            }
        };
        let mut best = from % m;
        for k in from..=from + count {
            if d2(self.points[k % m]) < d2(self.points[best]) {
                best = k % m;
            }
        }
        // The foot on the segment after `best`, or before it when `p` lies behind.
        let q = self.points[best];
        let h = self.headings[best];
        let (s_h, c_h) = h.sin_cos();
        let along = (p[0] - q[0]) * c_h + (p[1] - q[1]) * s_h;
        let lateral = -(p[0] - q[0]) * s_h + (p[1] - q[1]) * c_h;
        let s = best as f64 * self.spacing + along;
        (best, s, lateral)
    }

    /// Point index nearest `p` among all the points inside `cell` (`None` when the line does
    /// not pass through it).
    pub fn nearest_in(&self, cell: Cell, p: [f64; 2]) -> Option<usize> {
        let d2 = |q: [f64; 2]| (q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2);
        (0..self.points.len())
            .filter(|&i| Cell::containing(self.points[i][0], self.points[i][1]) == Some(cell))
            .min_by(|&i, &j| d2(self.points[i]).total_cmp(&d2(self.points[j])))
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// The official C1 loop from its start, one letter per step (`N` is row + 1).
    pub(crate) const OFFICIAL_C1: &str = "EEENEEEESSESESWWSWNNNWSWSWWWSSWWNNENNWNE";

    /// The route of a loop given as steps from the start.
    pub(crate) fn route_of(steps: &str) -> Vec<Cell> {
        let mut route = path_of(steps);
        assert_eq!(route.pop(), Some(Cell::START), "{steps} is closed");
        route
    }

    #[test]
    fn the_official_loop_has_a_line_far_shorter_than_its_centre_line_and_keeps_clear() {
        let route = route_of(OFFICIAL_C1);
        assert_eq!(route.len(), 40);
        for (clearance, longest) in [(0.7, 64.0), (0.8, 66.5)] {
            let line = RacingLine::through(&route, clearance).expect("a line");
            // The taut string's length (an independent grid search gave 62.8 at 0.7 and 65.1
            // at 0.8), against 80 for the centre line; its turning far below the centre line's
            // 24 quarter turns and the loop's 2π.
            let (length, turning) = (line.length(), line.turning());
            assert!(length < longest && length > longest - 4.0, "{length}");
            assert!(
                turning < 24.0 * std::f64::consts::FRAC_PI_2 * 0.75,
                "{turning}"
            );
            // Every point keeps the clearance from every wall segment of the loop.
            let walls = Walls::of(&route, true);
            for &p in line.points() {
                let d = (0..route.len())
                    .map(|k| walls.distance(k, p))
                    .fold(f64::INFINITY, f64::min);
                assert!(d >= clearance * 0.99, "{p:?} at {d}");
            }
        }
    }

    #[test]
    fn a_clearance_the_loop_cannot_keep_is_refused_and_so_is_a_broken_route() {
        let route = route_of(OFFICIAL_C1);
        // A corridor is 2 wide between wall centre lines: 1.0 either side of the middle.
        assert!(matches!(
            RacingLine::through(&route, 1.05),
            Err(LineError::TooNear { .. } | LineError::SkipsCell { .. })
        ));
        assert_eq!(
            RacingLine::through(&route[..39], 0.7),
            Err(LineError::NotALoop)
        );
    }

    #[test]
    fn a_straight_stretch_is_followed_on_its_heading_and_projection_gives_the_offset() {
        // A 2 × 3 ring: its line keeps the clearance and turns once round (2π) in all.
        let route = route_of("EENWWS");
        let line = RacingLine::through(&route, 0.7).expect("a line");
        assert!((line.turning() - std::f64::consts::TAU).abs() < 0.05);
        let i = line
            .nearest_in(Cell::new(0, 1), [2.0, 0.0])
            .expect("in (0, 1)");
        let q = line.point(i);
        let h = line.heading_at(i as f64 * line.spacing());
        assert!(h.abs() < 0.1, "heading East in the bottom run: {h}");
        let (j, _, lateral) = line.project([q[0], q[1] + 0.2], i.saturating_sub(5), 10);
        assert_eq!(j, i);
        assert!((lateral - 0.2).abs() < 0.02, "{lateral}");
    }

    /// The path of cells given as steps from the start (`N` is row + 1), the start first.
    pub(crate) fn path_of(steps: &str) -> Vec<Cell> {
        let mut route = vec![Cell::START];
        for step in steps.chars() {
            let dir = match step {
                'N' => Dir::North,
                'E' => Dir::East,
                'S' => Dir::South,
                _ => Dir::West,
            };
            let next = route[route.len() - 1].step(dir);
            route.push(next);
        }
        route
    }

    #[test]
    fn an_open_line_runs_from_the_first_centre_to_the_last_cutting_the_corners_clear_of_the_walls()
    {
        // An L of 3 steps East and 3 North: the centre line is 12 long with one quarter turn.
        // The taut string keeps 0.75 below the row's north sides (y ≤ 0.25 up to x = 5), so it
        // runs straight from (0, 0) to about (5, 0.25), round the inner corner (5, 1) at 0.75
        // (an arc of about 1.1), and straight on to (6, 6): about 11.1 long, turning a quarter
        // less the two slopes of 0.05.
        let route = path_of("EEENNN");
        let line = RacingLine::open_through(&route, 0.75).expect("a line");
        assert!(!line.is_closed());
        let points = line.points();
        assert_eq!(points[0], [0.0, 0.0]);
        assert_eq!(points[points.len() - 1], [6.0, 6.0]);
        let (length, turning) = (line.length(), line.turning());
        assert!(length > 10.9 && length < 11.3, "{length}");
        assert!(
            (turning - (std::f64::consts::FRAC_PI_2 - 0.1)).abs() < 0.03,
            "{turning}"
        );
        // Every point keeps the clearance from every wall segment of the path, the first and
        // last cells' other sides included.
        let walls = Walls::of(&route, false);
        assert_eq!(
            walls.near[0].len(),
            3 + 2,
            "the first cell's 3 sides, the next's 2"
        );
        for &p in points {
            let d = (0..route.len())
                .map(|k| walls.distance(k, p))
                .fold(f64::INFINITY, f64::min);
            assert!(d >= 0.75 * 0.99, "{p:?} at {d}");
        }
        // Headings at the ends, and beyond them: the end ones.
        assert!(line.heading_at(-1.0) < 0.8 && line.heading_at(-1.0) > 0.0);
        let end = line.heading_at(line.length() + 5.0);
        assert!(
            end > 0.8 && end < std::f64::consts::FRAC_PI_2 + 0.01,
            "{end}"
        );
        // A projection near the end stays within the line.
        let (i, s, _) = line.project([6.0, 6.5], points.len() - 5, 25);
        assert_eq!(i, points.len() - 1);
        assert!(s > line.length(), "{s}");
    }

    #[test]
    fn an_open_staircase_is_cut_diagonally_and_broken_paths_are_refused() {
        // East, North by turns: 8 quarter turns on the centre line (12.6 rad), 18 long; the
        // string runs along the diagonal (from (0, 0) to (10, 8): 12.8), weaving a little
        // round the inner corners.
        let route = path_of("ENENENENE");
        let line = RacingLine::open_through(&route, 0.75).expect("a line");
        assert!(line.length() < 14.0, "{}", line.length());
        assert!(line.turning() < 2.5, "{}", line.turning());
        assert_eq!(
            RacingLine::open_through(&route[..1], 0.75),
            Err(LineError::NotALoop)
        );
        let mut gap = route.clone();
        gap.remove(3);
        assert_eq!(
            RacingLine::open_through(&gap, 0.75),
            Err(LineError::NotALoop)
        );
        let mut twice = route.clone();
        twice.push(route[route.len() - 2]);
        assert_eq!(
            RacingLine::open_through(&twice, 0.75),
            Err(LineError::NotALoop)
        );
    }

    #[test]
    fn built_a_few_steps_at_a_time_the_line_is_the_same_as_at_once() {
        let route = route_of(OFFICIAL_C1);
        let whole = RacingLine::through(&route, 0.75).expect("a line");
        let mut builder = LineBuilder::new(&route, 0.75).expect("a loop");
        let mut calls = 1;
        let line = loop {
            if let Some(line) = builder.advance(10_000) {
                break line.expect("a line");
            }
            calls += 1;
        };
        assert_eq!(line, whole);
        // About 140 000 point moves in all: spread over more than 10 calls.
        assert!(calls > 10 && calls < 20, "{calls} calls");
    }
}
