//! Dijkstra's shortest paths, written once for the two graphs of `sim`: the distance graph of the
//! return score ([`crate::graph`], `physics.md` §13; `cbgraph.cpp` `dist`) and the side graph of
//! the cycles lower bound ([`crate::bound`], `physics.md` §3, §4).
//!
//! # Order
//!
//! The queue is totally ordered: the least cost first ([`f64::total_cmp`]), and among equal costs
//! the least node index. So the order nodes are settled in, and every label, depends on nothing
//! but the graph and the seeds: not on the heap's layout, not on the order links were added in.
//!
//! # Relaxation
//!
//! Labels are the caller's: one `f64` per node, the "unreached" value of its choice (the
//! original's `MAXFLOAT` for the distance graph, `+∞` for the bound). A queued entry whose cost
//! is above its node's label is stale and skipped; a link `u → v` of length `w` lowers `v`'s
//! label only when `label[u] + w < label[v]`, with C semantics: a `NaN` length never relaxes.
//! With non-negative lengths each label ends as the least left-to-right floating-point sum of
//! lengths over the paths from a seed.
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// A queued node with its tentative cost, ordered so that [`BinaryHeap`] (a max-heap) pops the
/// least cost first, then the least node index (module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Queued {
    cost: f64,
    node: usize,
}

impl Eq for Queued {}

impl Ord for Queued {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .cost
            .total_cmp(&self.cost)
            .then(other.node.cmp(&self.node))
    }
}

impl PartialOrd for Queued {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The nodes waiting to be settled, least cost first, then least node index.
#[derive(Debug, Clone, Default)]
pub(crate) struct Frontier {
    heap: BinaryHeap<Queued>,
}

impl Frontier {
    /// An empty frontier.
    pub(crate) fn new() -> Self {
        Self::default()
    }

    /// Queues `node` at `cost`.
    pub(crate) fn push(&mut self, cost: f64, node: usize) {
        self.heap.push(Queued { cost, node });
    }

    /// Queues `node` at `cost` and lowers its label when `cost < label[node]` (the relaxation
    /// rule of the module documentation); returns whether it did.
    pub(crate) fn lower(&mut self, label: &mut [f64], node: usize, cost: f64) -> bool {
        let lowered = cost < label[node];
        if lowered {
            label[node] = cost;
            self.push(cost, node);
        }
        lowered
    }

    /// Settles the queued nodes until nothing improves: pops the least entry, skips it when
    /// stale, and relaxes every link `(to, length)` that `links(node)` lists.
    pub(crate) fn settle<I>(mut self, label: &mut [f64], links: impl Fn(usize) -> I)
    where
        I: IntoIterator<Item = (usize, f64)>,
    {
        while let Some(Queued { cost, node }) = self.heap.pop() {
            if cost > label[node] {
                continue;
            }
            for (to, length) in links(node) {
                self.lower(label, to, cost + length);
            }
        }
    }
}

/// Shortest costs from `source` over the `n` nodes whose links `links(node)` lists: `+∞` where
/// no path reaches.
pub(crate) fn shortest_from<I>(n: usize, source: usize, links: impl Fn(usize) -> I) -> Vec<f64>
where
    I: IntoIterator<Item = (usize, f64)>,
{
    let mut label = vec![f64::INFINITY; n];
    let mut frontier = Frontier::new();
    frontier.lower(&mut label, source, 0.0);
    frontier.settle(&mut label, links);
    label
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Links of an undirected graph given as `(a, b, length)` triples.
    fn adjacency(n: usize, edges: &[(usize, usize, f64)]) -> Vec<Vec<(usize, f64)>> {
        let mut out = vec![Vec::new(); n];
        for &(a, b, w) in edges {
            out[a].push((b, w));
            out[b].push((a, w));
        }
        out
    }

    #[test]
    fn takes_the_cheaper_of_two_ways_and_leaves_the_unreached_infinite() {
        // 0 -1- 1 -1- 2, and 0 -3- 2 directly; 3 is isolated.
        let g = adjacency(4, &[(0, 1, 1.0), (1, 2, 1.0), (0, 2, 3.0)]);
        let d = shortest_from(4, 0, |v| g[v].iter().copied());
        assert_eq!(d, vec![0.0, 1.0, 2.0, f64::INFINITY]);
    }

    #[test]
    fn a_nan_length_never_relaxes() {
        let g = adjacency(3, &[(0, 1, f64::NAN), (0, 2, 0.5)]);
        let d = shortest_from(3, 0, |v| g[v].iter().copied());
        assert_eq!(d[1], f64::INFINITY);
        assert_eq!(d[2], 0.5);
    }

    #[test]
    fn the_queue_pops_least_cost_then_least_node() {
        let mut f = Frontier::new();
        for (cost, node) in [(2.0, 0), (1.0, 5), (1.0, 3), (-0.0, 9), (0.0, 1)] {
            f.push(cost, node);
        }
        let order: Vec<(f64, usize)> = std::iter::from_fn(|| f.heap.pop())
            .map(|q| (q.cost, q.node))
            .collect();
        // total_cmp puts −0.0 before 0.0.
        assert_eq!(
            order,
            vec![(-0.0, 9), (0.0, 1), (1.0, 3), (1.0, 5), (2.0, 0)]
        );
    }

    #[test]
    fn seeds_with_their_own_labels_continue_an_earlier_search() {
        // A path 0 - 1 - 2 settled from 0, then a new link 2 → 3 seeded from 2's final label.
        let g = adjacency(4, &[(0, 1, 0.25), (1, 2, 0.5)]);
        let mut label = shortest_from(4, 0, |v| g[v].iter().copied());
        let mut f = Frontier::new();
        let via = label[2] + 2.0;
        assert!(f.lower(&mut label, 3, via));
        f.settle(&mut label, |v| g[v].iter().copied());
        assert_eq!(label, vec![0.0, 0.25, 0.75, 2.75]);
    }
}
