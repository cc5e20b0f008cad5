//! The reference files of the line challenges: `mapping.out` of scoring 5 (LineMapping) and
//! `planning.out` of scoring 6 (LinePlanning), byte for byte (`upstream-2026.md` §8.6, §8.7;
//! `cbrobot.cpp:1397-1714`).
//!
//! **Map.** With W = int(Width)/2 and H = int(Height)/2 cells, the map has mw = (W−2)·4+1
//! columns and mh = (H−2)·4+1 lines (49 × 21 for 28 × 14), all spaces at first, line 0 at the
//! bottom (written last). The floor lines join the nodes (2cx, 2cy); node (2cx, 2cy) sits at
//! L[(cy−iy)·2 + mh/2][(cx−ix)·2 + mw/2], (ix, iy) being the start's cell
//! ((int)(X₀/2), (int)(Y₀/2)). A mark is drawn where its probe point is
//! inside a wall (`Lab::is_inside`):
//!
//! | mark | cy | cx | probe | at (line, column) |
//! |---|---|---|---|---|
//! | `\|` | 1..H−2 | 1..W−1 | (2cx, 2cy+0.5) | node + (1, 0) |
//! | `-` | 1..H−1 | 1..mw−2 | (2cx+0.5, 2cy) | node + (0, 1) |
//! | `/` | 1..H−2 | 1..mw−2 | (2cx+0.5, 2cy+0.5) | node + (1, 1) |
//! | `\` | 2..H−1 | 1..mw−2 | (2cx+0.5, 2cy−0.5) | node + (−1, 1) |
//!
//! then `I` at the centre. (The cx ranges of the last three use the map width mw, as the
//! original does; their probes right of the lab never hit a wall.) `planning.out` writes digit
//! `'0'+b` at the node of target b for each beacon b, the map, and — with at least 2 beacons —
//! the best closed tour over the line graph ([`LineGraph`]) as mode 3 does.
//!
//! **Deliberate difference.** A mark that falls outside its line of the map (a start within a
//! cell or two of the lab's edge, or a target far from it) is written outside the original's
//! array: undefined behaviour there, [`LineMapError::OutsideMap`] here.

use super::cells::{beacon_nodes, tour_text, UNREACHABLE};
use super::MAX_TOUR_BEACONS;
use ciberpath_proto::{Lab, Point};
use std::f64::consts::SQRT_2;

/// Why a line map or plan cannot be produced.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LineMapError {
    /// The lab has fewer than 2 cells across or up: the map would have no columns or lines.
    #[error("the lab ({width} × {height}) is too small for a line map (at least 4 × 4)")]
    LabTooSmall {
        /// Lab width.
        width: f64,
        /// Lab height.
        height: f64,
    },
    /// A mark falls outside its line of the map (undefined in the original).
    #[error(
        "the line map centred on the start cell ({start_col}, {start_row}) has no room for \
         the `{mark}` at ({x}, {y}): the start is too near the lab's edge"
    )]
    OutsideMap {
        /// The mark.
        mark: char,
        /// x of the node or probe point.
        x: f64,
        /// y of the node or probe point.
        y: f64,
        /// Column of the start cell.
        start_col: i32,
        /// Row of the start cell.
        start_row: i32,
    },
    /// With ≥ 2 beacons, beacon `beacon` is not at a node of the line graph (the original
    /// asserts "could not find node" with the assert compiled out: undefined behaviour).
    #[error("beacon {beacon} at ({x}, {y}) is not at a node of the line graph")]
    BeaconOffNodes {
        /// Index of the beacon.
        beacon: usize,
        /// Its x coordinate.
        x: f64,
        /// Its y coordinate.
        y: f64,
    },
    /// More than [`MAX_TOUR_BEACONS`] beacons.
    #[error("{count} beacons: the exhaustive tour search is limited to {MAX_TOUR_BEACONS}")]
    TooManyBeacons {
        /// Number of beacons in the lab.
        count: usize,
    },
}

/// The map being drawn: `rows[ly]`, ly = 0 the bottom line.
struct LineMap {
    width: i64,
    rows: Vec<Vec<u8>>,
    /// The start cell (ix, iy).
    start: (i64, i64),
}

impl LineMap {
    fn new(lab: &Lab, start: Point) -> Result<LineMap, LineMapError> {
        let cells_w = i64::from(lab.width as i32) / 2;
        let cells_h = i64::from(lab.height as i32) / 2;
        let (width, height) = ((cells_w - 2) * 4 + 1, (cells_h - 2) * 4 + 1);
        if width < 1 || height < 1 {
            return Err(LineMapError::LabTooSmall {
                width: lab.width,
                height: lab.height,
            });
        }
        let start_cell = Lab::cell_of_truncating(start);
        let (ix, iy) = (start_cell.col(), start_cell.row());
        Ok(LineMap {
            width,
            rows: vec![vec![b' '; width as usize]; height as usize],
            start: (i64::from(ix), i64::from(iy)),
        })
    }

    fn height(&self) -> i64 {
        self.rows.len() as i64
    }

    /// The (line, column) of node (2cx, 2cy).
    fn node(&self, cx: i64, cy: i64) -> (i64, i64) {
        (
            (cy - self.start.1) * 2 + self.height() / 2,
            (cx - self.start.0) * 2 + self.width / 2,
        )
    }

    /// Writes `mark` at (line, column); `at` names the point for the error.
    fn set(&mut self, (ly, lx): (i64, i64), mark: u8, at: Point) -> Result<(), LineMapError> {
        let cell = usize::try_from(ly)
            .ok()
            .and_then(|ly| self.rows.get_mut(ly))
            .zip(usize::try_from(lx).ok())
            .and_then(|(row, lx)| row.get_mut(lx));
        match cell {
            Some(c) => {
                *c = mark;
                Ok(())
            }
            None => Err(LineMapError::OutsideMap {
                mark: char::from(mark),
                x: at.x,
                y: at.y,
                start_col: self.start.0 as i32,
                start_row: self.start.1 as i32,
            }),
        }
    }

    /// Lines from the top to the bottom, each ended by `\n`.
    fn render(&self) -> String {
        let mut out = String::with_capacity(self.rows.len() * (self.width as usize + 1));
        for row in self.rows.iter().rev() {
            out.extend(row.iter().map(|&b| char::from(b)));
            out.push('\n');
        }
        out
    }
}

/// One row of the module doc's table of marks.
struct MarkKind {
    mark: u8,
    /// The node rows cy.
    cy: std::ops::Range<i64>,
    /// The node columns are 1..cx_end.
    cx_end: i64,
    /// The probe point's offset from the node (2cx, 2cy), in lab units.
    probe: (f64, f64),
    /// The mark's (line, column) offset from the node's.
    at: (i64, i64),
}

/// Steps of the map (module doc): the four kinds of marks, then `I`.
fn line_map(lab: &Lab, start: Point) -> Result<LineMap, LineMapError> {
    let mut map = LineMap::new(lab, start)?;
    let cells_w = i64::from(lab.width as i32) / 2;
    let cells_h = i64::from(lab.height as i32) / 2;
    let map_w = map.width;
    let kinds = [
        MarkKind {
            mark: b'|',
            cy: 1..cells_h - 1,
            cx_end: cells_w,
            probe: (0.0, 0.5),
            at: (1, 0),
        },
        MarkKind {
            mark: b'-',
            cy: 1..cells_h,
            cx_end: map_w - 1,
            probe: (0.5, 0.0),
            at: (0, 1),
        },
        MarkKind {
            mark: b'/',
            cy: 1..cells_h - 1,
            cx_end: map_w - 1,
            probe: (0.5, 0.5),
            at: (1, 1),
        },
        MarkKind {
            mark: b'\\',
            cy: 2..cells_h,
            cx_end: map_w - 1,
            probe: (0.5, -0.5),
            at: (-1, 1),
        },
    ];
    for kind in kinds {
        for cy in kind.cy {
            for cx in 1..kind.cx_end {
                let probe = Point {
                    x: cx as f64 * 2.0 + kind.probe.0,
                    y: cy as f64 * 2.0 + kind.probe.1,
                };
                if lab.is_inside(probe) {
                    let (ly, lx) = map.node(cx, cy);
                    map.set((ly + kind.at.0, lx + kind.at.1), kind.mark, probe)?;
                }
            }
        }
    }
    let centre = (map.height() / 2, map.width / 2);
    map.set(centre, b'I', start)?;
    Ok(map)
}

/// The contents of `mapping.out` in scoring 5 for a robot starting at `start`
/// (`upstream-2026.md` §8.6): 21 lines of 49 characters for a 28 × 14 lab.
///
/// # Errors
/// [`LineMapError::LabTooSmall`], [`LineMapError::OutsideMap`].
pub fn line_mapping_out(lab: &Lab, start: Point) -> Result<String, LineMapError> {
    Ok(line_map(lab, start)?.render())
}

/// The contents of `planning.out` in scoring 6 for a robot starting at `start`
/// (`upstream-2026.md` §8.7): the line map with target digits, then — only with at least 2
/// beacons — the best closed tour (` 0 i j … 0`) and its length (`%f`).
///
/// # Errors
/// As [`line_mapping_out`], plus [`LineMapError::BeaconOffNodes`] and
/// [`LineMapError::TooManyBeacons`].
pub fn line_planning_out(lab: &Lab, start: Point) -> Result<String, LineMapError> {
    let n = lab.beacons.len();
    if n > MAX_TOUR_BEACONS {
        return Err(LineMapError::TooManyBeacons { count: n });
    }
    let mut map = line_map(lab, start)?;
    // The original reads Target(b) for every beacon b; a beacon without a target is skipped.
    for (b, target) in lab.targets.iter().enumerate().take(n) {
        let target_cell = Lab::cell_of_truncating(target.position);
        let (tx, ty) = (target_cell.col(), target_cell.row());
        let at = map.node(i64::from(tx), i64::from(ty));
        map.set(at, b'0'.wrapping_add(b as u8), target.position)?;
    }
    let mut out = map.render();
    if n >= 2 {
        let graph = LineGraph::new(lab);
        let nodes = beacon_nodes(lab, |p| graph.find(p)).map_err(|(beacon, p)| {
            LineMapError::BeaconOffNodes {
                beacon,
                x: p.x,
                y: p.y,
            }
        })?;
        out.push_str(&tour_text(&nodes, |&a, &b| graph.dist(a, b)));
    }
    Ok(out)
}

/// The graph of the line nodes (`cbrobot.cpp:1597-1655`, `cbGraph`): nodes in the order the
/// links first name them, each node's links in the order they were added, so that the shortest
/// path sums its costs in the original's order.
#[derive(Debug, Clone, Default)]
pub struct LineGraph {
    nodes: Vec<Point>,
    links: Vec<Vec<(usize, f64)>>,
}

/// `for (float v = first; v < end; v += 2)`, as f64 values.
fn float_steps(first: f32, end: f64) -> impl Iterator<Item = f64> {
    std::iter::successors(Some(first), |v| Some(v + 2.0))
        .map(f64::from)
        .take_while(move |&v| v < end)
}

impl LineGraph {
    /// The links of `lab`: horizontal and vertical of cost 2, `/` and `\` diagonals of cost
    /// 2√2, each in both directions where its probe point is inside a wall (`Lab::is_inside`).
    pub fn new(lab: &Lab) -> LineGraph {
        let (w, h) = (lab.width, lab.height);
        let diagonal = 2.0 * SQRT_2;
        // (x range end, first y, y range end, step to the other node, probe offset, cost).
        let kinds = [
            (w - 2.0, 2.0f32, h, (2.0, 0.0), (0.5, 0.0), 2.0),
            (w, 2.0, h - 2.0, (0.0, 2.0), (0.0, 0.5), 2.0),
            (w - 2.0, 2.0, h - 2.0, (2.0, 2.0), (0.5, 0.5), diagonal),
            (w - 2.0, 4.0, h, (2.0, -2.0), (0.5, -0.5), diagonal),
        ];
        let mut graph = LineGraph::default();
        for (x_end, y_first, y_end, (dx, dy), (px, py), cost) in kinds {
            for x in float_steps(2.0, x_end) {
                for y in float_steps(y_first, y_end) {
                    let probe = Point {
                        x: x + px,
                        y: y + py,
                    };
                    if lab.is_inside(probe) {
                        let from = Point { x, y };
                        let to = Point {
                            x: x + dx,
                            y: y + dy,
                        };
                        graph.add_link(from, to, cost);
                        graph.add_link(to, from, cost);
                    }
                }
            }
        }
        graph
    }

    /// `cbGraph::findNode`: the index of the node exactly at `p`.
    pub fn find(&self, p: Point) -> Option<usize> {
        self.nodes.iter().position(|n| n.x == p.x && n.y == p.y)
    }

    fn node_or_add(&mut self, p: Point) -> usize {
        self.find(p).unwrap_or_else(|| {
            self.nodes.push(p);
            self.links.push(Vec::new());
            self.nodes.len() - 1
        })
    }

    fn add_link(&mut self, from: Point, to: Point, cost: f64) {
        let f = self.node_or_add(from);
        let t = self.node_or_add(to);
        self.links[f].push((t, cost));
    }

    /// `cbGraph::dist` (`cbgraph.cpp`) between nodes `from` and `to`: its Dijkstra over a
    /// follow list (the first node of least distance is expanded next, links in order, a
    /// distance replaced only when strictly shorter), stopping once the target is reached and
    /// no node left to follow is nearer. [`UNREACHABLE`] when not connected.
    pub fn dist(&self, from: usize, to: usize) -> f64 {
        let same = |a: usize, b: usize| {
            let (p, q) = (self.nodes[a], self.nodes[b]);
            p.x == q.x && p.y == q.y
        };
        if same(to, from) {
            return 0.0;
        }
        let mut dist = vec![UNREACHABLE; self.nodes.len()];
        dist[from] = 0.0;
        let mut follow = vec![from];
        let (mut best, mut nearest_followed, mut there) = (UNREACHABLE, UNREACHABLE, false);
        while !follow.is_empty() && (!there || nearest_followed < best) {
            let mut index = 0;
            for i in 1..follow.len() {
                if dist[follow[i]] < dist[follow[index]] {
                    index = i;
                }
            }
            let node = follow[index];
            nearest_followed = dist[node];
            for &(dest, cost) in &self.links[node] {
                let d = nearest_followed + cost;
                if d < dist[dest] {
                    dist[dest] = d;
                    if !follow.contains(&dest) {
                        follow.push(dest);
                    }
                    if dest == to {
                        there = true;
                        best = d;
                    }
                }
            }
            follow.remove(index);
        }
        best
    }
}
