//! The 4-connected cell graph of the planning challenge and its best closed tour
//! (`protocol.md` §4.4; `cbrobot.cpp:1151-1245`).
//!
//! **Graph.** Nodes are cell centres (2c+1, 2r+1). The original enumerates them with `float`
//! loops: a horizontal link joins (x, y)–(x+2, y) for x = 1, 3, … while x < W − 2 and y = 1, 3, …
//! while y < H; a vertical link joins (x, y)–(x, y+2) for x < W and y < H − 2. A link exists when
//! the two centres are [`reachable`](super::reachable); it costs 2 in both directions. A centre is
//! a node only if at least one link touches it. With every cost equal to 2, the original's
//! Dijkstra (`cbGraph::dist`) equals 2 × the breadth-first step count, exactly.
//!
//! **Tour.** Beacon 0 at both ends, beacons 1..n−1 in every order of `std::next_permutation`
//! starting from the sorted order; the first strictly shorter tour wins, starting from a bound of
//! `MAXINT` = 2147483647.

use crate::geometry::{Sight, WallIndex};
use ciberpath_proto::{Lab, LabCell, Point};
use std::collections::VecDeque;

/// `MAXINT` of the original (`0x7fffffff`): the initial best tour length.
pub(crate) const MAXINT: f64 = 2_147_483_647.0;

/// `MAXFLOAT` of glibc's `<values.h>` (`FLT_MAX`): the original's distance between two nodes
/// that are not connected.
pub const UNREACHABLE: f64 = f32::MAX as f64;

/// The open passages between neighbouring cell centres of a lab, as the planning reference
/// builds them.
#[derive(Debug, Clone)]
pub struct CellGraph {
    /// Cells per row of the node range (centres with x < W).
    cols: usize,
    /// Cells per column of the node range (centres with y < H).
    rows: usize,
    /// `east[r * cols + c]`: cell (c, r) and (c+1, r) are linked.
    east: Vec<bool>,
    /// `north[r * cols + c]`: cell (c, r) and (c, r+1) are linked.
    north: Vec<bool>,
}

/// Odd centres 1, 3, 5, … below `limit`, stepping a C `float` as the original loops do.
fn centres_below(limit: f64) -> usize {
    let mut count = 0;
    let mut x: f32 = 1.0;
    while f64::from(x) < limit {
        count += 1;
        x += 2.0;
    }
    count
}

fn centre(col: usize, row: usize) -> Point {
    // Exact for any lab the f32 loops can enumerate.
    Point {
        x: (2 * col + 1) as f64,
        y: (2 * row + 1) as f64,
    }
}

impl CellGraph {
    /// Builds the links of `lab` (`cbrobot.cpp:1165-1193`).
    pub fn new(lab: &Lab) -> Self {
        let walls = WallIndex::new(lab);
        let cols = centres_below(lab.width);
        let rows = centres_below(lab.height);
        let east_cols = centres_below(lab.width - 2.0).min(cols.saturating_sub(1));
        let north_rows = centres_below(lab.height - 2.0).min(rows.saturating_sub(1));
        let mut east = vec![false; cols * rows];
        let mut north = vec![false; cols * rows];
        for c in 0..east_cols {
            for r in 0..rows {
                east[r * cols + c] = walls.reachable(centre(c, r), centre(c + 1, r));
            }
        }
        for c in 0..cols {
            for r in 0..north_rows {
                north[r * cols + c] = walls.reachable(centre(c, r), centre(c, r + 1));
            }
        }
        CellGraph {
            cols,
            rows,
            east,
            north,
        }
    }

    fn index(&self, cell: LabCell) -> Option<usize> {
        let c = usize::try_from(cell.col()).ok()?;
        let r = usize::try_from(cell.row()).ok()?;
        (c < self.cols && r < self.rows).then(|| r * self.cols + c)
    }

    /// The linked neighbours of node `i`.
    fn neighbours(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        let (c, r) = (i % self.cols, i / self.cols);
        let east = self.east[i].then_some(i + 1);
        let west = (c > 0 && self.east[i - 1]).then(|| i - 1);
        let north = self.north[i].then_some(i + self.cols);
        let south = (r > 0 && self.north[i - self.cols]).then(|| i - self.cols);
        [east, west, north, south].into_iter().flatten()
    }

    /// Whether some link touches `cell`, i.e. the original's graph has that node.
    pub fn is_node(&self, cell: LabCell) -> bool {
        self.index(cell)
            .is_some_and(|i| self.neighbours(i).next().is_some())
    }

    /// The node at exactly position `p`, if `p` is a linked cell centre.
    pub fn node_at(&self, p: Point) -> Option<LabCell> {
        let col = ((p.x - 1.0) / 2.0).round();
        let row = ((p.y - 1.0) / 2.0).round();
        if !(col >= 0.0 && row >= 0.0 && col < self.cols as f64 && row < self.rows as f64) {
            return None;
        }
        let cell = LabCell::new(row as i32, col as i32);
        let exact = centre(col as usize, row as usize);
        (exact.x == p.x && exact.y == p.y && self.is_node(cell)).then_some(cell)
    }

    /// Number of moves of a shortest 4-connected path from `from` to `to`; `Some(0)` when they
    /// are the same cell of the range, `None` if either lies outside the range or no path exists.
    pub fn steps(&self, from: LabCell, to: LabCell) -> Option<usize> {
        let (start, goal) = (self.index(from)?, self.index(to)?);
        let mut steps = vec![usize::MAX; self.cols * self.rows];
        steps[start] = 0;
        let mut queue = VecDeque::from([start]);
        while let Some(i) = queue.pop_front() {
            if i == goal {
                return Some(steps[i]);
            }
            for j in self.neighbours(i) {
                if steps[j] == usize::MAX {
                    steps[j] = steps[i] + 1;
                    queue.push_back(j);
                }
            }
        }
        None
    }

    /// The original's `cbGraph::dist` between two nodes: 2 per step, [`UNREACHABLE`] when not
    /// connected.
    pub(crate) fn dist(&self, from: LabCell, to: LabCell) -> f64 {
        self.steps(from, to).map_or(UNREACHABLE, |s| 2.0 * s as f64)
    }
}

/// Number of moves of a shortest path between two cells of the planning graph
/// (4-connected, links between [`reachable`](super::reachable) centres); `None` if unreachable or
/// outside the lab. Builds a [`CellGraph`] on every call; keep one for repeated queries.
pub fn shortest_cell_path(lab: &Lab, from_cell: LabCell, to_cell: LabCell) -> Option<usize> {
    CellGraph::new(lab).steps(from_cell, to_cell)
}

/// `std::next_permutation`: rearranges `a` into the next lexicographic order; false (and sorted)
/// after the last one.
pub(crate) fn next_permutation(a: &mut [usize]) -> bool {
    let Some(i) = (1..a.len()).rev().find(|&i| a[i - 1] < a[i]).map(|i| i - 1) else {
        a.reverse();
        return false;
    };
    let Some(j) = (i + 1..a.len()).rev().find(|&j| a[j] > a[i]) else {
        return false;
    };
    a.swap(i, j);
    a[i + 1..].reverse();
    true
}

/// The best closed tour over `n = dist.len()` beacons (`cbrobot.cpp:1211-1245`): the visiting
/// order (0 first and last) and its length. The order is empty, and the length [`MAXINT`], when
/// no tour is shorter than `MAXINT`.
pub(crate) fn best_tour(dist: &[Vec<f64>]) -> (Vec<usize>, f64) {
    let n = dist.len();
    let mut path: Vec<usize> = (0..n).chain([0]).collect();
    let mut best_path = Vec::new();
    let mut best_dist = MAXINT;
    loop {
        let mut length = 0.0;
        for leg in path.windows(2) {
            length += dist[leg[0]][leg[1]];
        }
        if length < best_dist {
            best_dist = length;
            best_path.clone_from(&path);
        }
        if n < 2 || !next_permutation(&mut path[1..n]) {
            break;
        }
    }
    (best_path, best_dist)
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::test_labs::{lab, p, rect};

    /// The cell in column `col`, row `row`, in the `(x, y)` order the comments use.
    fn c(col: i32, row: i32) -> LabCell {
        LabCell::new(row, col)
    }

    #[test]
    fn next_permutation_enumerates_lexicographically() {
        let mut a = [1, 2, 3];
        let mut seen = vec![a.to_vec()];
        while next_permutation(&mut a) {
            seen.push(a.to_vec());
        }
        assert_eq!(
            seen,
            vec![
                vec![1, 2, 3],
                vec![1, 3, 2],
                vec![2, 1, 3],
                vec![2, 3, 1],
                vec![3, 1, 2],
                vec![3, 2, 1]
            ]
        );
        assert_eq!(a, [1, 2, 3]);
        assert!(!next_permutation(&mut []));
    }

    #[test]
    fn wall_forces_a_detour() {
        // 3 × 2 cells; a wall between (0,0) and (1,0): (0,0) → (1,0) goes up, across and down.
        let l = lab(6.0, 4.0, vec![rect(1.9, 0.0, 2.1, 2.0)]);
        let g = CellGraph::new(&l);
        assert_eq!(g.steps(c(0, 0), c(1, 0)), Some(3));
        assert_eq!(g.steps(c(0, 0), c(0, 0)), Some(0));
        assert_eq!(g.steps(c(0, 0), c(2, 1)), Some(3));
        assert_eq!(g.steps(c(0, 0), c(3, 0)), None);
        assert_eq!(shortest_cell_path(&l, c(2, 0), c(0, 0)), Some(4));
    }

    #[test]
    fn walled_in_cell_is_not_a_node() {
        let l = lab(6.0, 2.0, vec![rect(1.9, 0.0, 2.1, 2.0)]);
        let g = CellGraph::new(&l);
        assert!(!g.is_node(c(0, 0)));
        assert!(g.is_node(c(1, 0)));
        assert_eq!(g.dist(c(0, 0), c(2, 0)), UNREACHABLE);
        assert_eq!(g.dist(c(1, 0), c(2, 0)), 2.0);
        assert_eq!(g.node_at(p(3.0, 1.0)), Some(c(1, 0)));
        assert_eq!(g.node_at(p(3.5, 1.0)), None);
        assert_eq!(g.node_at(p(1.0, 1.0)), None);
    }

    #[test]
    fn tour_keeps_the_first_minimum() {
        // Symmetric: 0-1-2-0 and 0-2-1-0 have the same length; the first (sorted) one wins.
        let d = vec![
            vec![0.0, 2.0, 4.0],
            vec![2.0, 0.0, 2.0],
            vec![4.0, 2.0, 0.0],
        ];
        assert_eq!(best_tour(&d), (vec![0, 1, 2, 0], 8.0));
        // Four beacons where visiting 3 before 2 is shorter.
        let d = vec![
            vec![0.0, 2.0, 4.0, 10.0],
            vec![2.0, 0.0, 10.0, 2.0],
            vec![4.0, 10.0, 0.0, 2.0],
            vec![10.0, 2.0, 2.0, 0.0],
        ];
        assert_eq!(best_tour(&d), (vec![0, 1, 3, 2, 0], 10.0));
    }

    #[test]
    fn tour_through_an_unreachable_beacon_is_empty() {
        let d = vec![vec![0.0, UNREACHABLE], vec![UNREACHABLE, 0.0]];
        assert_eq!(best_tour(&d), (vec![], MAXINT));
    }
}
