//! Shortest collision-free path lengths for the competitive return score (`physics.md` §13,
//! `protocol.md` §4.1; `cbgraph.cpp`, `cbsimulator.cpp` `buildGraph`/`UpdateScores`).
//!
//! The original scores the return with d/d₀, where d is the length of a shortest path of the
//! robot's disc (radius r = 0.5) from its grid start to a point. It builds a visibility graph on
//! circles of radius r around the **convex** wall corners (the border's corners, listed
//! clockwise, are never convex):
//!
//! * **corner graph** (`buildCornerGraph`): for every ordered pair of distinct convex corners
//!   (cᵢ, c_f), with u the unit vector from cᵢ to c_f, the two outer tangents
//!   (cᵢ + r·rot(±π/2)u → c_f + r·rot(±π/2)u) and, when |c_f − cᵢ|/2 > r, the two inner tangents
//!   with φ = acos(r / (|c_f − cᵢ|/2)) (cᵢ + r·rot(±φ)u → c_f − r·rot(±φ)u). A tangent becomes a
//!   one-way link of its Euclidean length when the body can travel it (`reachableRobot`: both
//!   ends ≥ 0.999·r from all walls, and the centre line and the two lines offset by 0.999·r are
//!   free). Then every two nodes on the same corner's circle are linked both ways by the arc
//!   between them that avoids the corner's wedge (`cornerPathDist`);
//! * **start** (`addInitPoint`): from the start p to the two tangent points
//!   c + r·rot(±acos(r/|p − c|))·(p − c)/|p − c| of every convex corner c, when reachable, each
//!   new tangent node joined to its corner's other nodes by arcs;
//! * **end point**, per query (`addFinalPoint`): the same tangent construction towards q, plus a
//!   direct link p → q when `reachableRobot(p, q)`.
//!
//! Nodes are identified by their exact position (`findNode`): a construction that lands exactly on
//! an existing node reuses it. d is the Dijkstra distance from p to q (the crate's one Dijkstra,
//! `dijkstra.rs`); it is 0 when q = p exactly and [`UNREACHABLE`] (glibc `MAXFLOAT`, the
//! original's initial label) when no path exists.
//!
//! **Simplifications, both without effect on d.** The original's graph also holds the start
//! points of the other grid positions and, within a step, the end points of other robots: they
//! only add nodes on corner circles (whose arcs are additive) and sinks, so this field models one
//! start. Each query runs Dijkstra incrementally from the start's precomputed labels instead of
//! from scratch; with non-negative lengths both reach the same labels, the minimum over paths of
//! the left-to-right floating-point sums. The original converts d to `float` before dividing
//! (`distFromInitScoreCompetitive`); that belongs to the caller.

mod visibility;

use ciberpath_proto::{Lab, Point};
use std::collections::BTreeMap;
use std::sync::{Arc, Mutex, OnceLock};

pub use crate::challenge_outputs::UNREACHABLE;
use crate::dijkstra::Frontier;
use crate::geometry::{distance, PointOps, Sight, WallIndex};
use visibility::{
    build_corner_graph, convex_corners, tangent_point, Graph, GraphBuild, Layered, Link, Node,
    OFF_CORNER,
};

/// Shortest collision-free path lengths from one start point (`physics.md` §13); see the module
/// documentation for the construction.
#[derive(Debug, Clone)]
pub struct DistanceField {
    /// The walls and their index, which answers every line of sight.
    index: WallIndex,
    /// Whether the lines of sight are asked of the brute-force core instead (only in the tests
    /// that compare both).
    brute_force: bool,
    convex: Vec<(usize, usize, Point)>,
    graph: Graph,
    start: Point,
    /// Dijkstra labels of the base graph from the start node.
    label: Vec<f64>,
}

impl DistanceField {
    /// The graph of `lab` with the start point `from` (the robot's grid position).
    ///
    /// Cost: about 4·k² body-line-of-sight tests for k convex corners (a few hundred for the
    /// 28 × 14 mazes); build it once per run.
    pub fn new(lab: &Lab, from: Point) -> Self {
        Self::build(lab, from, false)
    }

    /// [`DistanceField::new`], with the lines of sight of the index or of the core.
    fn build(lab: &Lab, from: Point, brute_force: bool) -> Self {
        let index = WallIndex::new(lab);
        let (convex, graph, label) = if brute_force {
            Self::base_graph(index.walls(), from)
        } else {
            Self::base_graph(&index, from)
        };
        DistanceField {
            index,
            brute_force,
            convex,
            graph,
            start: from,
            label,
        }
    }

    /// The convex corners, the base graph (corner graph and start) and its Dijkstra labels from
    /// the start.
    fn base_graph<S: Sight>(
        sight: &S,
        from: Point,
    ) -> (Vec<(usize, usize, Point)>, Graph, Vec<f64>) {
        let walls = sight.walls();
        let convex = convex_corners(walls);
        let mut graph = build_corner_graph(sight, &convex);
        let start_node = graph.find_or_add(from, OFF_CORNER);
        for &(w, c, corner) in &convex {
            for sign in [1.0, -1.0] {
                let posf = tangent_point(from, corner, sign);
                if sight.reachable_robot(from, posf) {
                    let tangent = Node {
                        pos: posf,
                        corner: (w, c),
                    };
                    graph.add_link(
                        Node {
                            pos: from,
                            corner: OFF_CORNER,
                        },
                        tangent,
                        distance(from, posf),
                    );
                    graph.link_to_corner_nodes(walls, tangent);
                }
            }
        }
        let mut label = vec![UNREACHABLE; graph.nodes.len()];
        let mut frontier = Frontier::new();
        frontier.lower(&mut label, start_node, 0.0);
        frontier.settle(&mut label, |i| graph.links[i].iter().map(Link::pair));
        (convex, graph, label)
    }

    /// The start point.
    pub fn start(&self) -> Point {
        self.start
    }

    /// Number of nodes of the base graph (corner circles and start), for diagnostics.
    pub fn node_count(&self) -> usize {
        self.graph.nodes.len()
    }

    /// Length of a shortest collision-free path of the robot's disc from the start to `to`
    /// (`cbGraph::addFinalPoint` + `dist`): 0 if `to` is the start exactly, [`UNREACHABLE`] if
    /// no path exists (e.g. `to` is within 0.4995 of a wall and sees no tangent point).
    pub fn distance(&self, to: Point) -> f64 {
        if self.brute_force {
            self.distance_with(self.index.walls(), to)
        } else {
            self.distance_with(&self.index, to)
        }
    }

    /// [`DistanceField::distance`] with the lines of sight of `sight`.
    fn distance_with<S: Sight>(&self, sight: &S, to: Point) -> f64 {
        let walls = sight.walls();
        let mut layered = Layered {
            base: &self.graph,
            top: Graph::default(),
            base_extra: BTreeMap::new(),
        };
        let target = layered.find_or_add(to, OFF_CORNER);
        let end = Node {
            pos: to,
            corner: OFF_CORNER,
        };
        for &(w, c, corner) in &self.convex {
            for sign in [1.0, -1.0] {
                let posi = tangent_point(to, corner, sign);
                if sight.reachable_robot(posi, to) {
                    let tangent = Node {
                        pos: posi,
                        corner: (w, c),
                    };
                    layered.add_link(tangent, end, distance(to, posi));
                    layered.link_to_corner_nodes(walls, tangent);
                }
            }
        }
        if sight.reachable_robot(self.start, to) {
            let start = Node {
                pos: self.start,
                corner: OFF_CORNER,
            };
            layered.add_link(start, end, distance(self.start, to));
        }
        if to.same_as(self.start) {
            return 0.0;
        }
        // Base labels are final for the base graph; only the query's links can lower them.
        let mut label = self.label.clone();
        label.resize(layered.len(), UNREACHABLE);
        let mut frontier = Frontier::new();
        for (&from, links) in &layered.base_extra {
            for &Link { to, length } in links {
                let via = label[from] + length;
                frontier.lower(&mut label, to, via);
            }
        }
        frontier.settle(&mut label, |i| layered.links_from(i).map(|l| l.pair()));
        label[target]
    }
}

/// One lab and start point of a [`DistanceFieldCache`], with its field once built.
#[derive(Debug)]
struct CacheEntry {
    lab: Lab,
    start: Point,
    field: Arc<OnceLock<Arc<DistanceField>>>,
}

/// Distance fields shared between simulators, e.g. the noise seeds of one maze in a batch run:
/// each (lab, start) pair is built once, by the first simulator that needs it, and then handed
/// to the others. A field depends only on the lab and the start, so sharing changes no score.
///
/// Clones share one store. Without a cache each simulator builds its own fields.
#[derive(Debug, Clone, Default)]
pub struct DistanceFieldCache {
    entries: Arc<Mutex<Vec<CacheEntry>>>,
}

impl DistanceFieldCache {
    /// An empty cache.
    pub fn new() -> Self {
        Self::default()
    }

    /// The field of `lab` from `from`, built now if no simulator sharing this cache has built it
    /// yet (a second caller asking meanwhile waits for that build rather than repeating it).
    pub fn get(&self, lab: &Lab, from: Point) -> Arc<DistanceField> {
        let slot = {
            // A panic while holding the lock leaves the list itself intact.
            let mut entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
            match entries
                .iter()
                .find(|e| e.start.same_as(from) && e.lab == *lab)
            {
                Some(e) => Arc::clone(&e.field),
                None => {
                    let field = Arc::new(OnceLock::new());
                    entries.push(CacheEntry {
                        lab: lab.clone(),
                        start: from,
                        field: Arc::clone(&field),
                    });
                    field
                }
            }
        };
        Arc::clone(slot.get_or_init(|| Arc::new(DistanceField::new(lab, from))))
    }

    /// Number of (lab, start) pairs asked for so far.
    pub fn len(&self) -> usize {
        self.entries.lock().unwrap_or_else(|e| e.into_inner()).len()
    }

    /// Whether nothing was asked for yet.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

#[cfg(test)]
mod tests;
