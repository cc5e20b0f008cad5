//! A lower bound on the cycles of any Pathfinder run: start → token → start in a known maze at
//! top speed, from the physics alone (`physics.md` §1, §3, §4, §7). `ciberpath bench` reports it
//! as `bound_cycles` and the measured `cycles / bound_cycles` as `ratio`.
//!
//! This file holds the time (the motor model) and the search; `sides` holds the distance's
//! geometry (the cells, their sides and the pieces a side is cut into); the shortest walk is
//! the crate's one Dijkstra (`dijkstra.rs`).
//!
//! # Time from distance: the motor model (`physics.md` §3)
//!
//! Each wheel's output follows `out_k = 0.5·in_k + 0.5·out_{k−1}` with `|in_k| ≤ 0.15` (§3.1,
//! §3.2, noise-free) and `out_0 = 0` (the filter starts at rest and only runs in RUNNING
//! cycles), so by induction `|out_k| ≤ 0.15·(1 − 0.5^k)`. The kinematics (§3.3) move the centre
//! by `|lin_k| = |outR + outL| / 2` in cycle `k` and turn it by `rot_k = outR − outL`, and
//! `|lin_k| + |rot_k| / 2 = max(|outR|, |outL|) ≤ 0.15·(1 − 0.5^k)`. A colliding move is cancelled
//! (§4), which only slows a robot down. After `n` cycles the centre has therefore travelled at
//! most
//!
//! ```text
//! L(n) = Σ_{k=1..n} 0.15·(1 − 0.5^k) − R/2 = 0.15·(n − 1 + 0.5^n) − R/2
//! ```
//!
//! where `R = Σ |rot_k|` is the total rotation. A run whose centre must travel `D` needs at least
//! the least `n` with `0.15·(n − 1 + 0.5^n) ≥ D + R/2` cycles ([`cycles_to_cover`]): top speed
//! 0.15 from the first cycle would give `D/0.15`; the acceleration from rest costs one more cycle.
//!
//! **Turning is counted as `R = 0`.** Every radian turned costs 1/0.3 = 3.3 cycles of straight
//! travel, but a fixed cost per corner would not be a lower bound: where corners follow each
//! other (a staircase E, N, E, N …) a straight diagonal line crosses the corner cells with 0.64
//! clearance from the wall ends (more than the robot's 0.5), so a robot can pass them without
//! turning at all, and only a global analysis of the route could say how much turning a run
//! needs. Likewise the U-turn at the token can be driven in reverse, without turning (the
//! reversal's lost cycle is not counted either). So the time a corner costs here is only the
//! length it forces, below.
//!
//! # Distance: crossings of cell sides (`physics.md` §1.5, §1.6, §1.7, §4, §7)
//!
//! The centre of the robot must stay 0.5 from every wall (§4). Cut the run's path at the points
//! where it crosses a side between two cells: each stretch lies in one (convex) cell, from a
//! point of one of its sides to a point of another, so it is at least as long as the distance
//! between those points. Only the part of a side that the centre can occupy counts: a side
//! inside a wall rectangle (a closed side) cannot be crossed, and no point within 0.5 of a cell
//! corner that lies in a wall (or on the border) can be occupied. The usable part of each side
//! is cut into pieces of at most [`PIECE`] = 0.1. The graph's nodes are the pieces (and the start,
//! and the token); inside each cell every piece of one open side is linked to every piece of
//! another by the distance between the two pieces, which is at most the distance between any
//! two crossing points in them. So every path of the robot maps to a walk in the graph that is
//! no longer, and the graph's shortest walk is a lower bound on every path: 2 across a walled
//! cell, 0.71 around a corner whose corner point is in a wall (two pieces 0.5 from it), 0 around
//! a corner of an open 2 × 2 block (crossing at the corner point). Since a walk may take two
//! different points of one piece on its way in and out, it can undercut the robot by up to a
//! piece's length per side crossed (about 5 % in an open field, where the straight line crosses
//! a side every 2 units).
//!
//! A path that leaves a cell by the side it came in through needs a link between two pieces of
//! the same side. A shortest path never does that when every wall is a Row-pattern wall (thin,
//! on the cell lines): the free part of a side is then one interval, and the straight line along
//! it is shorter. Those links are left out then, so that a walk cannot slide along a side for
//! free, and kept for labs with other walls.
//!
//! The run starts at the grid position `S`, must bring its centre within `radius − 0.5` of the
//! token's centre `T` (the ground sensor's margin, §7, which the agent needs to see the token and
//! the simulator to accept ReturningLed), and must end in the start cell (EndLed there). The
//! touching point is reached from a piece of a side of the cell that holds it (or straight from
//! `S`), at least `|piece − T| − ρ` away (`ρ = radius − 0.5`); the way back ends when the path
//! enters the start cell. The bound is the sum of the two shortest walks (out: `S` → disc; back:
//! disc → start cell), which can only be shorter than one path through a common touching point.
//!
//! On straight runs the bound is exact (2 per cell); around corners it is optimistic (0.71
//! through a corner cell where a robot needs about 1.2). Sides are found from axis-aligned wall
//! rectangles, which is what Row patterns make (§1.5); other polygons (`<Wall>` elements, §1.4)
//! close no side and block no corner, which keeps the bound a lower bound there too, only a
//! looser one.
//!
//! The bound assumes the noise-free motor model: with MotorsNoise the gains `g_k ~ N(1, σ)` could
//! in principle carry a lucky robot a fraction of a percent further than `L(n)`.
mod sides;

use ciberpath_proto::{Lab, Point, Target};

use crate::dijkstra::shortest_from;
use sides::{distance, point_segment_distance, segment_distance, SideGraph};

/// Largest wheel output, units per cycle: the motor's input clamp (`physics.md` §3.1).
pub const MAX_WHEEL_SPEED: f64 = crate::motor::MAX_POWER;
/// The ground sensor's margin: the centre must be this far inside a target (`physics.md` §7).
pub const TARGET_MARGIN: f64 = 0.5;
/// Cell size, units (`physics.md` §1.6).
const CELL: f64 = 2.0;
/// Tolerance for "lies on" tests of lab coordinates.
const EPS: f64 = 1e-9;
/// Longest piece a side's usable part is cut into: a path's crossing point is only known to lie
/// in a piece, and a piece costs at most its length in bound.
pub const PIECE: f64 = 0.1;

/// The bound of one case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LowerBound {
    /// Least distance the centre must travel: start → token disc (`out`) + disc → start cell.
    pub distance: f64,
    /// Least cycles to travel `distance` from rest ([`cycles_to_cover`]).
    pub cycles: u32,
}

/// The least `n` with `0.15·(n − 1 + 0.5^n) ≥ distance`: the cycles a robot starting at rest
/// needs to travel `distance` (module documentation). 0 for a distance ≤ 0.
pub fn cycles_to_cover(distance: f64) -> u32 {
    if distance.is_nan() || distance <= 0.0 {
        return 0;
    }
    let reach = |n: u32| MAX_WHEEL_SPEED * (f64::from(n) - 1.0 + 0.5f64.powi(n as i32));
    // reach(n) < 0.15·n, so n > distance / 0.15; the loop runs at most twice. The tolerance
    // rounds the comparison in favour of the robot, as a lower bound must.
    let mut n = ((distance / MAX_WHEEL_SPEED).floor() as u32).max(1);
    while reach(n) < distance * (1.0 - 1e-12) {
        n += 1;
    }
    n
}

/// The lower bound for a run from `start` to `token` and back (module documentation); `None`
/// when the side graph does not connect them (the token is walled off).
pub fn lower_bound(lab: &Lab, start: Point, token: &Target) -> Option<LowerBound> {
    let graph = SideGraph::new(lab);
    let rho = (token.radius - TARGET_MARGIN).max(0.0);
    let touch_cells: Vec<(usize, usize)> = graph
        .cells()
        .filter(|&cell| graph.cell_distance(cell, token.position) <= rho + EPS)
        .collect();
    let start_cell = graph.cell_of(start);
    // Nodes: the pieces of every side (side `s` owns `first[s]..first[s + 1]`), then the start,
    // then the touching of the token's disc.
    let mut first = Vec::with_capacity(graph.sides.len() + 1);
    let mut piece: Vec<(Point, Point)> = Vec::new();
    for side in &graph.sides {
        first.push(piece.len());
        piece.extend(side.pieces.iter().copied());
    }
    first.push(piece.len());
    let ids = |s: usize| first[s]..first[s + 1];
    let n = piece.len();
    let (start_node, touch_node) = (n, n + 1);
    let mut edges: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n + 2];
    let mut link = |a: usize, b: usize, w: f64| {
        edges[a].push((b, w));
        edges[b].push((a, w));
    };
    let gap = |a: usize, b: usize| segment_distance(piece[a].0, piece[a].1, piece[b].0, piece[b].1);
    // Two pieces of the same side, for a path that leaves a cell by the side it came in by: a
    // shortest path never does where the free part of every side is one interval (thin walls on
    // the cell lines, as Row patterns make), since the straight line along the side is shorter.
    // Elsewhere these edges keep the bound a lower bound.
    if !graph.thin_walls_only {
        for s in 0..graph.sides.len() {
            for a in ids(s) {
                for b in a + 1..first[s + 1] {
                    link(a, b, gap(a, b));
                }
            }
        }
    }
    // Two sides of one cell.
    for cell in graph.cells() {
        let open = graph.open_sides(cell);
        for (i, &sa) in open.iter().enumerate() {
            for &sb in &open[i + 1..] {
                for a in ids(sa) {
                    for b in ids(sb) {
                        link(a, b, gap(a, b));
                    }
                }
            }
        }
    }
    let start_pieces: Vec<usize> = graph
        .open_sides(start_cell)
        .into_iter()
        .flat_map(ids)
        .collect();
    for &id in &start_pieces {
        link(
            start_node,
            id,
            point_segment_distance(start, piece[id].0, piece[id].1),
        );
    }
    for &cell in &touch_cells {
        for id in graph.open_sides(cell).into_iter().flat_map(ids) {
            let d = point_segment_distance(token.position, piece[id].0, piece[id].1);
            link(touch_node, id, (d - rho).max(0.0));
        }
    }
    let start_touches = touch_cells.contains(&start_cell);
    if start_touches {
        link(
            start_node,
            touch_node,
            (distance(start, token.position) - rho).max(0.0),
        );
    }
    let from_touch = shortest_from(edges.len(), touch_node, |v| edges[v].iter().copied());
    let reached = |v: usize| Some(from_touch[v]).filter(|d| d.is_finite());
    let out = reached(start_node)?;
    let back = if start_touches {
        0.0
    } else {
        start_pieces
            .iter()
            .filter_map(|&id| reached(id))
            .min_by(f64::total_cmp)?
    };
    let distance = out + back;
    Some(LowerBound {
        distance,
        cycles: cycles_to_cover(distance),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lab(rows: &[(i32, &str)]) -> Lab {
        let mut xml = String::from("<Lab Name=\"t\" Height=\"14\" Width=\"28\">\n");
        for (pos, pattern) in rows {
            xml.push_str(&format!("<Row Pos=\"{pos}\" Pattern=\"{pattern}\"/>\n"));
        }
        xml.push_str("</Lab>\n");
        Lab::parse(&xml, "test").expect("test lab")
    }

    fn centre(row: i32, col: i32) -> Point {
        Point {
            x: f64::from(2 * col + 1),
            y: f64::from(2 * row + 1),
        }
    }

    fn token(row: i32, col: i32) -> Target {
        Target {
            position: centre(row, col),
            radius: 1.0,
        }
    }

    const ALL_DASHES: &str = "--+--+--+--+--+--+--+--+--+--+--+--+--+--";

    #[test]
    fn cycles_to_cover_counts_the_acceleration_from_rest() {
        assert_eq!(cycles_to_cover(0.0), 0);
        // 0.075 after one cycle, 0.075 + 0.1125 after two.
        assert_eq!(cycles_to_cover(0.075), 1);
        assert_eq!(cycles_to_cover(0.0751), 2);
        assert_eq!(cycles_to_cover(0.1875), 2);
        // 0.15·(147 − 1 + 2^−147) < 22 ≤ 0.15·(148 − 1 + 2^−148).
        assert_eq!(cycles_to_cover(22.0), 148);
        // Against the motor filter itself, stepped cycle by cycle at full input.
        for d in [0.3, 1.0, 7.77, 40.0] {
            let (mut out, mut travelled, mut n) = (0.0, 0.0, 0);
            while travelled < d {
                out = 0.5 * MAX_WHEEL_SPEED + 0.5 * out;
                travelled += out;
                n += 1;
            }
            assert_eq!(cycles_to_cover(d), n, "distance {d}");
        }
    }

    #[test]
    fn a_straight_corridor_costs_two_per_cell_less_the_ends() {
        // Row 0 is a corridor closed on top: start in (0, 0), token in (0, 6), 6 cells apart.
        let lab = lab(&[(1, ALL_DASHES)]);
        let b = lower_bound(&lab, centre(0, 0), &token(0, 6)).expect("connected");
        // Out: 1 to the first side, 2 per cell in between, 0.5 from the last side to the disc;
        // back: 0.5 + 2·5, ending on entering the start cell.
        let expected = (1.0 + 2.0 * 5.0 + 0.5) + (0.5 + 2.0 * 5.0);
        assert!((b.distance - expected).abs() < 1e-9, "{b:?}");
        assert_eq!(b.cycles, cycles_to_cover(expected));
    }

    #[test]
    fn a_walled_corner_is_cheaper_than_its_centre_line_but_not_free() {
        // Row 0 closed on top except above cell 3, row 1 closed on top: start (0, 0), token
        // (1, 3) via the corner cell (0, 3), whose inner corner points lie in walls.
        let lab = lab(&[
            (1, "--+--+--+  +--+--+--+--+--+--+--+--+--+--"),
            (2, "        |                                "),
            (3, ALL_DASHES),
        ]);
        let b = lower_bound(&lab, centre(0, 0), &token(1, 3)).expect("connected");
        // Floor: the distances between whole usable sides (the pieces can only be further
        // apart): out 1 + 2 + 2 (cells 1, 2), (0.5² + 0.5²)^½ around the corner cell, 0.5 to
        // the disc; back the same less the start's 1.
        let corner = 0.5f64.hypot(0.5);
        let floor = (1.0 + 4.0 + corner + 0.5) + (0.5 + corner + 4.0);
        // Ceiling: the centre line, out (1, 1) → (7, 1) → (7, 2.5), back to the side x = 2.
        let centre_line = (6.0 + 1.5) + (1.5 + 5.0);
        assert!(b.distance >= floor - 1e-9, "{b:?} vs {floor}");
        assert!(b.distance < centre_line - 1.0, "{b:?} vs {centre_line}");
    }

    #[test]
    fn an_open_lab_allows_the_straight_line() {
        let lab = lab(&[]);
        let (s, t) = (centre(0, 0), token(3, 4));
        let b = lower_bound(&lab, s, &t).expect("connected");
        // Out: the straight line to the disc; back: the straight line from the disc to the
        // start cell's corner (2, 2).
        let out = distance(s, t.position) - 0.5;
        let back = distance(Point { x: 2.0, y: 2.0 }, t.position) - 0.5;
        // Never longer than a real path, and the pieces lose little of the straight line
        // (at most a piece's length per side crossed).
        assert!(b.distance <= out + back + 1e-9, "{b:?} vs {out} + {back}");
        assert!(b.distance >= 0.9 * (out + back), "{b:?} vs {out} + {back}");
    }

    #[test]
    fn a_walled_off_token_has_no_bound() {
        // A full vertical wall between columns 6 and 7: `|` at 3·6 + 2 on every even row.
        let pattern = format!("{}|{}", " ".repeat(20), " ".repeat(20));
        let rows: Vec<(i32, &str)> = (0..7).map(|r| (2 * r, pattern.as_str())).collect();
        let lab = lab(&rows);
        assert_eq!(lower_bound(&lab, centre(3, 0), &token(3, 10)), None);
        assert!(lower_bound(&lab, centre(3, 0), &token(3, 5)).is_some());
    }
}
