//! The graph A* searches in a query: the roadmap plus the query's own configurations
//! (start, goal, departure and approach chains) and the links that join them, which are
//! never stored in the roadmap.

use super::astar::Graph;
use super::{EdgeState, Roadmap};

/// A reference to a node of the query graph: a roadmap node, or (with [`END`] set) one
/// of the query's own configurations (the query's `ends`).
pub(super) type Ref = u32;

/// The flag of a [`Ref`] to a query configuration.
pub(super) const END: Ref = 1 << 31;

/// A query-only edge: from a start-side configuration (to a roadmap node or a goal-side
/// configuration), or from a roadmap node into a goal-side configuration. Never stored
/// in the roadmap: the targets' corridors make it belong to this query.
#[derive(Clone, Copy, Debug)]
pub(super) struct Link {
    pub from: Ref,
    pub to: Ref,
    /// Motion time (seconds).
    pub cost: f64,
    pub state: EdgeState,
    /// The targets whose corridors apply along the segment.
    pub exempt: [Option<usize>; 2],
}

/// Which end a query configuration belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Side {
    Start,
    Goal,
}

/// The roadmap seen by A*: its nodes `0..n`, then the query's configurations `n + i`.
pub(super) struct QueryGraph<'a> {
    pub map: &'a Roadmap,
    /// Number of query configurations.
    pub ends: usize,
    /// Links leaving a query configuration.
    pub out_links: &'a [Link],
    /// Links from a roadmap node into a goal-side configuration, sorted by node.
    pub in_links: &'a [Link],
}

impl QueryGraph<'_> {
    /// The graph id of a reference.
    #[inline]
    pub fn id(&self, r: Ref) -> u32 {
        if r & END != 0 {
            self.map.nodes.len() as u32 + (r & !END)
        } else {
            r
        }
    }
}

impl Graph for QueryGraph<'_> {
    fn node_count(&self) -> usize {
        self.map.nodes.len() + self.ends
    }

    /// A link not checked yet is lazy (the search checks it when it reaches its far
    /// end through it); a roadmap edge never is: the query checks those on the path
    /// it found (most are known once a roadmap has served a few queries, and checking
    /// every edge the search reaches would check far more of a new roadmap's).
    fn for_each_edge<F: FnMut(u32, f64, bool)>(&self, u: u32, mut visit: F) {
        let from = graph_ref(self.map, u);
        if from & END != 0 {
            for l in self.out_links.iter().filter(|l| l.from == from && l.state != EdgeState::Invalid) {
                visit(self.id(l.to), l.cost, l.state == EdgeState::Unknown);
            }
            return;
        }
        let Some(adj) = self.map.adjacency.get(u as usize) else { return };
        for &(v, e) in adj {
            if self.map.states.get(e as usize) != EdgeState::Invalid {
                visit(v, self.map.edges[e as usize].cost, false);
            }
        }
        let first = self.in_links.partition_point(|l| l.from < from);
        for l in self.in_links[first..].iter().take_while(|l| l.from == from).filter(|l| l.state != EdgeState::Invalid) {
            visit(self.id(l.to), l.cost, l.state == EdgeState::Unknown);
        }
    }
}

/// The reference of graph id `v` on `map`.
#[inline]
pub(super) fn graph_ref(map: &Roadmap, v: u32) -> Ref {
    let n = map.nodes.len() as u32;
    if v >= n {
        END | (v - n)
    } else {
        v
    }
}
