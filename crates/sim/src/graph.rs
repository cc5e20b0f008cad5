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
//! an existing node reuses it. d is the Dijkstra distance from p to q; it is 0 when q = p exactly
//! and [`UNREACHABLE`] (glibc `MAXFLOAT`, the original's initial label) when no path exists.
//!
//! **Simplifications, both without effect on d.** The original's graph also holds the start
//! points of the other grid positions and, within a step, the end points of other robots: they
//! only add nodes on corner circles (whose arcs are additive) and sinks, so this field models one
//! start. Each query runs Dijkstra incrementally from the start's precomputed labels instead of
//! from scratch; with non-negative lengths both reach the same labels, the minimum over paths of
//! the left-to-right floating-point sums. The original converts d to `float` before dividing
//! (`distFromInitScoreCompetitive`); that belongs to the caller.

pub use crate::challenge_outputs::UNREACHABLE;
use crate::geometry::edge::is_convex_corner;
use crate::geometry::{angle, distance, PointOps, Sight, WallIndex, Walls, ROBOT_RADIUS};
use ciberpath_proto::{Lab, Point};
use std::cmp::{Ordering, Reverse};
use std::collections::{BTreeMap, BinaryHeap};
use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::{Arc, Mutex, OnceLock};

/// Wall and corner index of a node that is not on a corner circle (start or end point).
const OFF_CORNER: (usize, usize) = (usize::MAX, usize::MAX);

/// A graph node: its position and the corner circle it was created on.
#[derive(Debug, Clone, Copy)]
struct Node {
    pos: Point,
    corner: (usize, usize),
}

/// A one-way link to node `to`.
#[derive(Debug, Clone, Copy)]
struct Link {
    to: usize,
    length: f64,
}

/// Exact-position key: C `==` on both coordinates, so −0.0 and 0.0 coincide; `None` for `NaN`,
/// which never equals anything.
fn position_key(p: Point) -> Option<(u64, u64)> {
    if p.x.is_nan() || p.y.is_nan() {
        return None;
    }
    Some(((p.x + 0.0).to_bits(), (p.y + 0.0).to_bits()))
}

/// Nodes and links, growable; used for the base graph and, layered, for a query's additions.
#[derive(Debug, Clone, Default)]
struct Graph {
    nodes: Vec<Node>,
    links: Vec<Vec<Link>>,
    by_position: BTreeMap<(u64, u64), usize>,
    by_corner: BTreeMap<(usize, usize), Vec<usize>>,
}

/// A base graph plus the nodes and links one query adds, without copying the base.
struct Layered<'g> {
    base: &'g Graph,
    top: Graph,
    /// Links added from base nodes, by base index.
    base_extra: BTreeMap<usize, Vec<Link>>,
}

/// The graph operations the construction needs (`cbGraph::addLink`, `findNode`,
/// `linkToCornerNodes`).
trait GraphBuild {
    fn find(&self, p: Point) -> Option<usize>;
    fn push_node(&mut self, node: Node) -> usize;
    fn push_link(&mut self, from: usize, link: Link);
    fn node(&self, i: usize) -> Node;
    fn corner_nodes(&self, corner: (usize, usize)) -> Vec<usize>;

    /// The node at exactly `p`, created on `corner` if there is none.
    fn find_or_add(&mut self, p: Point, corner: (usize, usize)) -> usize {
        self.find(p)
            .unwrap_or_else(|| self.push_node(Node { pos: p, corner }))
    }

    /// `cbGraph::addLink`: a one-way link between the nodes at the two positions.
    fn add_link(&mut self, from: Node, to: Node, length: f64) {
        let f = self.find_or_add(from.pos, from.corner);
        let t = self.find_or_add(to.pos, to.corner);
        self.push_link(f, Link { to: t, length });
    }

    /// `cbGraph::linkToCornerNodes`: arcs both ways between `node` and every other node created
    /// on the same corner circle.
    fn link_to_corner_nodes(&mut self, walls: &Walls, node: Node) {
        for n in self.corner_nodes(node.corner) {
            let other = self.node(n);
            if other.pos.same_as(node.pos) {
                continue;
            }
            let arc = corner_path_dist(walls, other, node);
            self.add_link(other, node, arc);
            self.add_link(node, other, arc);
        }
    }
}

impl GraphBuild for Graph {
    fn find(&self, p: Point) -> Option<usize> {
        position_key(p).and_then(|k| self.by_position.get(&k).copied())
    }
    fn push_node(&mut self, node: Node) -> usize {
        let i = self.nodes.len();
        if let Some(k) = position_key(node.pos) {
            self.by_position.entry(k).or_insert(i);
        }
        if node.corner != OFF_CORNER {
            self.by_corner.entry(node.corner).or_default().push(i);
        }
        self.nodes.push(node);
        self.links.push(Vec::new());
        i
    }
    fn push_link(&mut self, from: usize, link: Link) {
        self.links[from].push(link);
    }
    fn node(&self, i: usize) -> Node {
        self.nodes[i]
    }
    fn corner_nodes(&self, corner: (usize, usize)) -> Vec<usize> {
        self.by_corner.get(&corner).cloned().unwrap_or_default()
    }
}

impl Layered<'_> {
    fn len(&self) -> usize {
        self.base.nodes.len() + self.top.nodes.len()
    }

    /// Every link leaving node `i`.
    fn links_from(&self, i: usize) -> impl Iterator<Item = Link> + '_ {
        let n = self.base.nodes.len();
        let (base, extra): (&[Link], &[Link]) = if i < n {
            (
                &self.base.links[i],
                self.base_extra.get(&i).map_or(&[], |v| &v[..]),
            )
        } else {
            (&[], &self.top.links[i - n])
        };
        base.iter().chain(extra).copied()
    }
}

impl GraphBuild for Layered<'_> {
    fn find(&self, p: Point) -> Option<usize> {
        self.base
            .find(p)
            .or_else(|| self.top.find(p).map(|i| i + self.base.nodes.len()))
    }
    fn push_node(&mut self, node: Node) -> usize {
        self.top.push_node(node) + self.base.nodes.len()
    }
    fn push_link(&mut self, from: usize, link: Link) {
        let n = self.base.nodes.len();
        if from < n {
            self.base_extra.entry(from).or_default().push(link);
        } else {
            self.top.push_link(from - n, link);
        }
    }
    fn node(&self, i: usize) -> Node {
        let n = self.base.nodes.len();
        if i < n {
            self.base.nodes[i]
        } else {
            self.top.nodes[i - n]
        }
    }
    fn corner_nodes(&self, corner: (usize, usize)) -> Vec<usize> {
        let n = self.base.nodes.len();
        let mut all = self.base.corner_nodes(corner);
        all.extend(self.top.corner_nodes(corner).into_iter().map(|i| i + n));
        all
    }
}

/// `cbGraph::cornerPathDist`: length of the arc of radius r between two nodes of one corner
/// circle, going round the outside: the way that does not cross the direction of the corner's
/// previous neighbour.
fn corner_path_dist(walls: &Walls, node1: Node, node2: Node) -> f64 {
    let (w, c) = node1.corner;
    let corners = walls.corners_of(w);
    let (Some(&corner), Some(&prev)) = (
        corners.get(c),
        corners.get(if c == 0 {
            corners.len().wrapping_sub(1)
        } else {
            c - 1
        }),
    ) else {
        return f64::NAN;
    };
    let alpha = angle(node1.pos.minus(corner));
    let beta = angle(node2.pos.minus(corner));
    let gamma = angle(prev.minus(corner));
    let dist = if alpha > beta {
        if gamma < alpha && gamma > beta {
            (2.0 * PI - alpha + beta) * ROBOT_RADIUS
        } else {
            (alpha - beta) * ROBOT_RADIUS
        }
    } else if gamma < beta && gamma > alpha {
        (2.0 * PI - beta + alpha) * ROBOT_RADIUS
    } else {
        (beta - alpha) * ROBOT_RADIUS
    };
    if dist < 0.0 {
        0.0
    } else {
        dist
    }
}

/// The convex corners of all walls, as (wall index, corner index, position), in wall order.
fn convex_corners(walls: &Walls) -> Vec<(usize, usize, Point)> {
    (0..walls.walls.len())
        .flat_map(|w| {
            let corners = walls.corners_of(w);
            (0..corners.len())
                .filter(move |&c| is_convex_corner(corners, c))
                .map(move |c| (w, c, corners[c]))
        })
        .collect()
}

/// `cbGraph::buildCornerGraph`: tangent links between corner circles, then arcs on each circle.
fn build_corner_graph<S: Sight>(sight: &S, convex: &[(usize, usize, Point)]) -> Graph {
    let mut g = Graph::default();
    let r = ROBOT_RADIUS;
    for &(wi, ci, pi) in convex {
        for &(wf, cf, pf) in convex {
            if wi == wf && ci == cf {
                continue;
            }
            let u = pf.minus(pi).normalized();
            let mut try_link = |a: Point, b: Point| {
                if sight.reachable_robot(a, b) {
                    let length = distance(a, b);
                    g.add_link(
                        Node {
                            pos: a,
                            corner: (wi, ci),
                        },
                        Node {
                            pos: b,
                            corner: (wf, cf),
                        },
                        length,
                    );
                }
            };
            // Outer tangents.
            for side in [FRAC_PI_2, -FRAC_PI_2] {
                let offset = u.rotated(side).scaled(r);
                try_link(pi.plus(offset), pf.plus(offset));
            }
            // Inner (crossing) tangents.
            if r < distance(pi, pf) / 2.0 {
                let phi = (r / (distance(pi, pf) / 2.0)).acos();
                for side in [phi, -phi] {
                    let offset = u.rotated(side).scaled(r);
                    try_link(pi.plus(offset), pf.minus(offset));
                }
            }
        }
    }
    for n1 in 0..g.nodes.len() {
        for n2 in n1 + 1..g.nodes.len() {
            let (a, b) = (g.nodes[n1], g.nodes[n2]);
            if a.corner == b.corner {
                let arc = corner_path_dist(sight.walls(), a, b);
                g.add_link(a, b, arc);
                g.add_link(b, a, arc);
            }
        }
    }
    g
}

/// The tangent point on corner c's circle seen from p, on side `sign` (`addInitPoint`,
/// `addFinalPoint`).
fn tangent_point(p: Point, corner: Point, sign: f64) -> Point {
    let angle = (ROBOT_RADIUS / distance(p, corner)).acos();
    corner.plus(
        p.minus(corner)
            .normalized()
            .rotated(sign * angle)
            .scaled(ROBOT_RADIUS),
    )
}

/// A heap entry ordered by label, then node index.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Label(f64, usize);

impl Eq for Label {}
impl Ord for Label {
    fn cmp(&self, other: &Self) -> Ordering {
        self.0.total_cmp(&other.0).then(self.1.cmp(&other.1))
    }
}
impl PartialOrd for Label {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Dijkstra relaxation from the nodes in `heap` until nothing improves. `links(i)` lists the
/// links leaving i; a label only changes when `label[u] + length < label[v]` (C semantics: `NaN`
/// lengths never relax).
fn relax_all<I: Iterator<Item = Link>>(
    label: &mut [f64],
    mut heap: BinaryHeap<Reverse<Label>>,
    links: impl Fn(usize) -> I,
) {
    while let Some(Reverse(Label(d, u))) = heap.pop() {
        if d > label[u] {
            continue;
        }
        for Link { to, length } in links(u) {
            let via = d + length;
            if via < label[to] {
                label[to] = via;
                heap.push(Reverse(Label(via, to)));
            }
        }
    }
}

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
        label[start_node] = 0.0;
        let heap = BinaryHeap::from([Reverse(Label(0.0, start_node))]);
        relax_all(&mut label, heap, |i| graph.links[i].iter().copied());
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
        let mut heap = BinaryHeap::new();
        for (&from, links) in &layered.base_extra {
            for &Link { to, length } in links {
                let via = label[from] + length;
                if via < label[to] {
                    label[to] = via;
                    heap.push(Reverse(Label(via, to)));
                }
            }
        }
        relax_all(&mut label, heap, |i| layered.links_from(i));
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
mod tests {
    use super::*;

    use crate::test_labs::{lab, p, rect};

    #[test]
    fn open_corridor_is_euclidean() {
        let l = lab(28.0, 2.0, vec![]);
        let field = DistanceField::new(&l, p(1.0, 1.0));
        assert_eq!(field.node_count(), 1, "the border has no convex corner");
        assert_eq!(field.distance(p(25.0, 1.0)), 24.0);
        assert_eq!(field.distance(p(1.0, 1.0)), 0.0);
        let d = field.distance(p(7.0, 1.3));
        assert!((d - (36.0f64 + 0.09).sqrt()).abs() < 1e-12, "{d}");
    }

    #[test]
    fn path_around_a_wall_follows_tangents_and_arcs() {
        // A thin wall x ∈ [4.9, 5.1], y ∈ [0, 6] in a 10 × 10 room: from (3,1) to (7,1) the body
        // must go over the wall's top, keeping r = 0.5 from the corners (4.9,6) and (5.1,6).
        let l = lab(10.0, 10.0, vec![rect(4.9, 0.0, 5.1, 6.0)]);
        let field = DistanceField::new(&l, p(3.0, 1.0));
        let d = field.distance(p(7.0, 1.0));
        // Exact length, by symmetry twice the left side plus the 0.2 top: the tangent from
        // (3,1) to the circle of A = (4.9, 6), √(s² − r²), then the arc on A's circle from the
        // tangent point to straight up. The tangent point's direction from A is the direction
        // A→P turned clockwise by acos(r/s) (the far side from the wall).
        let r = 0.5;
        let (dx, dy) = (3.0 - 4.9, 1.0 - 6.0);
        let s = f64::hypot(dx, dy);
        let tangent = (s * s - r * r).sqrt();
        let tangent_dir = dy.atan2(dx) - (r / s).acos() + 2.0 * PI;
        let arc = (tangent_dir - FRAC_PI_2) * r;
        let expected = 2.0 * (tangent + arc) + 0.2;
        assert!((d - expected).abs() < 1e-9, "d = {d}, expected {expected}");
        assert!(d > 12.0 && d < 12.5, "{d}");
    }

    #[test]
    fn enclosed_point_is_unreachable() {
        // A closed box of four walls; the inside cannot be reached from outside.
        let walls = vec![
            rect(4.0, 4.0, 8.0, 4.2),
            rect(4.0, 7.8, 8.0, 8.0),
            rect(4.0, 4.0, 4.2, 8.0),
            rect(7.8, 4.0, 8.0, 8.0),
        ];
        let l = lab(12.0, 12.0, walls);
        let field = DistanceField::new(&l, p(1.0, 1.0));
        assert_eq!(field.distance(p(6.0, 6.0)), UNREACHABLE);
        assert_eq!(UNREACHABLE, 3.4028234663852886e38);
        // In the open, the direct start → end link: the Euclidean distance.
        assert_eq!(field.distance(p(11.0, 1.0)), 10.0);
        // Around the box: longer than the straight line (through the box), shorter than the
        // detour along the two sides.
        let d = field.distance(p(11.0, 11.0));
        assert!(d > 200f64.sqrt() && d < 20.0, "{d}");
    }

    #[test]
    fn cache_builds_each_lab_and_start_once() {
        let l = lab(10.0, 10.0, vec![rect(4.9, 0.0, 5.1, 6.0)]);
        let cache = DistanceFieldCache::new();
        let a = cache.get(&l, p(3.0, 1.0));
        let b = cache.clone().get(&l, p(3.0, 1.0));
        assert!(
            Arc::ptr_eq(&a, &b),
            "the second simulator gets the first one's field"
        );
        let other_start = cache.get(&l, p(7.0, 1.0));
        assert!(!Arc::ptr_eq(&a, &other_start));
        let other_lab = lab(10.0, 10.0, vec![rect(4.9, 4.0, 5.1, 10.0)]);
        let c = cache.get(&other_lab, p(3.0, 1.0));
        assert!(!Arc::ptr_eq(&a, &c));
        assert_eq!(cache.len(), 3);
        let fresh = DistanceField::new(&l, p(3.0, 1.0));
        assert_eq!(
            a.distance(p(7.0, 1.0)).to_bits(),
            fresh.distance(p(7.0, 1.0)).to_bits()
        );
        assert_ne!(
            a.distance(p(7.0, 1.0)).to_bits(),
            c.distance(p(7.0, 1.0)).to_bits(),
            "a different lab gives a different field"
        );
    }

    /// Both fields, one with the index's lines of sight and one with the core's, hold the same
    /// graph and labels and give the same distances, bit for bit, at every cell centre and, with
    /// `off_centre`, at points just off the cell lines.
    fn assert_same_field(l: &Lab, from: Point, name: &str, off_centre: bool) {
        let fast = DistanceField::build(l, from, false);
        let plain = DistanceField::build(l, from, true);
        assert_eq!(fast.node_count(), plain.node_count(), "{name}");
        let bits = |f: &DistanceField| f.label.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&fast), bits(&plain), "{name}: labels");
        let mut reachable = 0;
        for i in 0..(l.width / 2.0).ceil() as i32 {
            for j in 0..(l.height / 2.0).ceil() as i32 {
                let (x, y) = (f64::from(2 * i + 1), f64::from(2 * j + 1));
                let points = [p(x, y), p(x + 0.37, y - 0.21), p(x - 0.5, y + 0.5)];
                for q in &points[..if off_centre { 3 } else { 1 }] {
                    let d = fast.distance(*q);
                    assert_eq!(d.to_bits(), plain.distance(*q).to_bits(), "{name}: {q:?}");
                    reachable += usize::from(d < UNREACHABLE);
                }
            }
        }
        assert!(reachable > 0, "{name}: some point is reachable");
    }

    /// Official labs with a start each (the brute-force field takes seconds per lab).
    const OFFICIAL_STARTS: [(&str, Point); 7] = [
        (
            "pathfinder/pathFinderDefault_lab.xml",
            Point { x: 5.0, y: 7.0 },
        ),
        ("pathfinder/pathFinderEval1.xml", Point { x: 3.0, y: 7.0 }),
        ("pathfinder/pathFinderEval3.xml", Point { x: 25.0, y: 9.0 }),
        (
            "pathfinder/pathFinder_PC_Scenario1_lab.xml",
            Point { x: 1.0, y: 1.0 },
        ),
        ("rmi-2122/C2-lab.xml", Point { x: 5.0, y: 7.0 }),
        ("rmi-2122/C3-lab.xml", Point { x: 1.0, y: 1.0 }),
        ("rmi-2122/C4-lab.xml", Point { x: 1.0, y: 3.0 }),
    ];

    fn official(name: &str) -> Lab {
        let text = ciberpath_testdata::text(&format!("labs/{name}"));
        Lab::parse(&text, name).unwrap_or_else(|e| panic!("{name}: {e}"))
    }

    #[test]
    fn the_index_changes_no_distance() {
        // The PathFinder default lab (cell centres) and the small PC scenario (all points); every
        // official lab with `--ignored`. The lines of sight themselves are compared on all
        // official labs by `crate::tests::geometry_index`.
        let (name, from) = OFFICIAL_STARTS[0];
        assert_same_field(&official(name), from, name, false);
        let (name, from) = OFFICIAL_STARTS[3];
        assert_same_field(&official(name), from, name, true);
        // Hand-made: walls touching, overlapping and sharing lines, a start on a wall's line.
        let l = lab(
            28.0,
            14.0,
            vec![
                rect(3.9, 0.0, 4.1, 6.1),
                rect(3.9, 5.9, 12.1, 6.1),
                rect(11.9, 2.0, 12.1, 10.0),
                rect(16.0, 7.9, 24.0, 8.1),
                rect(20.0, 4.0, 22.0, 6.0),
            ],
        );
        assert_same_field(&l, p(1.0, 1.0), "hand-made", true);
        assert_same_field(&l, p(2.0, 6.1), "hand-made, start on a wall line", true);
    }

    #[test]
    #[ignore = "about a minute: the brute-force field of every official lab"]
    fn the_index_changes_no_distance_in_any_official_lab() {
        for (name, from) in OFFICIAL_STARTS {
            assert_same_field(&official(name), from, name, true);
        }
    }

    #[test]
    fn queries_do_not_change_the_field() {
        let l = lab(10.0, 10.0, vec![rect(4.9, 0.0, 5.1, 6.0)]);
        let field = DistanceField::new(&l, p(3.0, 1.0));
        let first = field.distance(p(7.0, 1.0));
        let _ = field.distance(p(8.0, 2.0));
        assert_eq!(field.distance(p(7.0, 1.0)).to_bits(), first.to_bits());
    }
}
