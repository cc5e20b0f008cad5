//! The visibility graph of the distance field (`physics.md` §13; `cbgraph.cpp`): nodes on the
//! circles of radius r round the convex corners, tangent links between them, arcs round each
//! circle. See [`super`] for the construction; [`crate::dijkstra`] walks it.
use ciberpath_proto::Point;
use std::collections::BTreeMap;
use std::f64::consts::{FRAC_PI_2, PI};

use crate::geometry::edge::is_convex_corner;
use crate::geometry::{angle, distance, PointOps, Sight, Walls, ROBOT_RADIUS};

/// Wall and corner index of a node that is not on a corner circle (start or end point).
pub(super) const OFF_CORNER: (usize, usize) = (usize::MAX, usize::MAX);

/// A graph node: its position and the corner circle it was created on.
#[derive(Debug, Clone, Copy)]
pub(super) struct Node {
    pub(super) pos: Point,
    pub(super) corner: (usize, usize),
}

/// A one-way link to node `to`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Link {
    pub(super) to: usize,
    pub(super) length: f64,
}

impl Link {
    /// `(to, length)`, as [`crate::dijkstra`] takes a link.
    pub(super) fn pair(&self) -> (usize, f64) {
        (self.to, self.length)
    }
}

/// Exact-position key: C `==` on both coordinates, so −0.0 and 0.0 coincide; `None` for `NaN`,
/// which never equals anything.
pub(super) fn position_key(p: Point) -> Option<(u64, u64)> {
    if p.x.is_nan() || p.y.is_nan() {
        return None;
    }
    Some(((p.x + 0.0).to_bits(), (p.y + 0.0).to_bits()))
}

/// Nodes and links, growable; used for the base graph and, layered, for a query's additions.
#[derive(Debug, Clone, Default)]
pub(super) struct Graph {
    pub(super) nodes: Vec<Node>,
    pub(super) links: Vec<Vec<Link>>,
    by_position: BTreeMap<(u64, u64), usize>,
    by_corner: BTreeMap<(usize, usize), Vec<usize>>,
}

/// A base graph plus the nodes and links one query adds, without copying the base.
pub(super) struct Layered<'g> {
    pub(super) base: &'g Graph,
    pub(super) top: Graph,
    /// Links added from base nodes, by base index.
    pub(super) base_extra: BTreeMap<usize, Vec<Link>>,
}

/// The graph operations the construction needs (`cbGraph::addLink`, `findNode`,
/// `linkToCornerNodes`).
pub(super) trait GraphBuild {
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
    pub(super) fn len(&self) -> usize {
        self.base.nodes.len() + self.top.nodes.len()
    }

    /// Every link leaving node `i`.
    pub(super) fn links_from(&self, i: usize) -> impl Iterator<Item = Link> + '_ {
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
pub(super) fn corner_path_dist(walls: &Walls, node1: Node, node2: Node) -> f64 {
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
pub(super) fn convex_corners(walls: &Walls) -> Vec<(usize, usize, Point)> {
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
pub(super) fn build_corner_graph<S: Sight>(sight: &S, convex: &[(usize, usize, Point)]) -> Graph {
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
pub(super) fn tangent_point(p: Point, corner: Point, sign: f64) -> Point {
    let angle = (ROBOT_RADIUS / distance(p, corner)).acos();
    corner.plus(
        p.minus(corner)
            .normalized()
            .rotated(sign * angle)
            .scaled(ROBOT_RADIUS),
    )
}
