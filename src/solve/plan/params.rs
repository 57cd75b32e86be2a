//! The parameters of a roadmap and the limits of one query.

use super::PlanError;
use crate::solve::Stop;

/// How a roadmap is sampled and connected. Every field is part of the cache key.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoadmapParams {
    /// Valid nodes to sample when the roadmap is built (≥ 1).
    pub nodes: usize,
    /// Each node is joined to this many nearest neighbours (1..=64).
    pub k: usize,
    /// Share of the samples drawn as Gaussian pairs for narrow passages, in `[0, 1]`.
    pub gaussian_share: f64,
    /// Standard deviation of the second sample of a Gaussian pair, in seconds of
    /// motion (joint `j` moves `σ·v_max,j`); > 0.
    pub gaussian_sigma: f64,
    /// Neighbours further than this motion time (seconds) are not joined; infinite
    /// (the default) keeps all `k`. > 0.
    pub max_edge_time: f64,
    /// Seed of the sampling.
    pub seed: u64,
}

impl Default for RoadmapParams {
    /// 5,000 nodes, k = 10, 20 % Gaussian samples with σ = 0.1 s, no edge length limit,
    /// seed 1.
    fn default() -> Self {
        RoadmapParams { nodes: 5000, k: 10, gaussian_share: 0.2, gaussian_sigma: 0.1, max_edge_time: f64::INFINITY, seed: 1 }
    }
}

impl RoadmapParams {
    /// The default parameters with `nodes` nodes and seed `seed`.
    pub fn with_nodes(nodes: usize, seed: u64) -> Self {
        RoadmapParams { nodes, seed, ..Default::default() }
    }

    /// Checks the ranges documented on each field.
    pub fn check(&self) -> Result<(), PlanError> {
        let bad = |m: String| Err(PlanError::BadParams(m));
        if self.nodes == 0 || self.nodes > u32::MAX as usize / 4 {
            return bad(format!("nodes must be between 1 and {} (found {})", u32::MAX / 4, self.nodes));
        }
        if !(1..=64).contains(&self.k) {
            return bad(format!("k must be between 1 and 64 (found {})", self.k));
        }
        if !(0.0..=1.0).contains(&self.gaussian_share) {
            return bad(format!("gaussian_share must be in [0, 1] (found {})", self.gaussian_share));
        }
        if !(self.gaussian_sigma.is_finite() && self.gaussian_sigma > 0.0) {
            return bad(format!("gaussian_sigma must be a finite number > 0 (found {})", self.gaussian_sigma));
        }
        if self.max_edge_time.is_nan() || self.max_edge_time <= 0.0 {
            return bad(format!("max_edge_time must be > 0 (found {})", self.max_edge_time));
        }
        Ok(())
    }
}

/// The limits of one query.
#[derive(Clone, Debug)]
pub struct QueryLimits {
    /// When to give up ([`PlanStatus::Timeout`](super::PlanStatus::Timeout)): a deadline,
    /// a cancel flag, or a number of A* runs (`max_iterations`).
    pub stop: Stop,
    /// The roadmap may grow to this many nodes when it has no path. Past it, a query
    /// with no path still adds [`QueryLimits::local_growth`] nodes around its own ends,
    /// once, up to [`QueryLimits::hard_cap`]: a roadmap that reached the limit growing
    /// for other queries must still be able to reach a new end in a narrow opening.
    pub max_nodes: usize,
    /// Nodes added per growth round (≥ 1).
    pub grow_by: usize,
    /// The start and the goal are linked to this many nearest nodes (1..=256).
    pub connect_k: usize,
    /// Random shortcut tries of the simplification (0: none).
    pub shortcut_tries: usize,
    /// Drop each intermediate configuration whose neighbours see each other, after the
    /// shortcuts.
    pub vertex_reduction: bool,
    /// Seed of the shortcutting and of the growth samples.
    pub seed: u64,
    /// Whether a query may grow the roadmap past `max_nodes` around its ends (see
    /// there); the aware search's bounded queries may not.
    pub grow_past_limit: bool,
}

impl Default for QueryLimits {
    /// No deadline, growth to 30,000 nodes by 1,000 (past it around the ends), 20 links per end, 64 shortcut
    /// tries, vertex reduction, seed 1.
    fn default() -> Self {
        QueryLimits { stop: Stop::default(), max_nodes: 30_000, grow_by: 1000, connect_k: 20, shortcut_tries: 64, vertex_reduction: true, seed: 1, grow_past_limit: true }
    }
}

impl QueryLimits {
    /// The most nodes a roadmap takes, growth around the ends past
    /// [`QueryLimits::max_nodes`] included: a quarter more (none more without
    /// [`QueryLimits::grow_past_limit`]).
    pub fn hard_cap(&self) -> usize {
        if self.grow_past_limit {
            self.max_nodes.saturating_add(self.max_nodes / 4)
        } else {
            self.max_nodes
        }
    }

    /// Nodes one query with no path adds around its ends when the roadmap has
    /// [`QueryLimits::max_nodes`] already: a quarter of [`QueryLimits::grow_by`] (at
    /// least one).
    pub fn local_growth(&self) -> usize {
        (self.grow_by / 4).max(1)
    }

    /// Checks the ranges documented on each field.
    pub fn check(&self) -> Result<(), PlanError> {
        if self.grow_by == 0 {
            return Err(PlanError::BadParams("grow_by must be ≥ 1".into()));
        }
        if !(1..=256).contains(&self.connect_k) {
            return Err(PlanError::BadParams(format!("connect_k must be between 1 and 256 (found {})", self.connect_k)));
        }
        if self.max_nodes > u32::MAX as usize / 4 {
            return Err(PlanError::BadParams(format!("max_nodes must be at most {} (found {})", u32::MAX / 4, self.max_nodes)));
        }
        Ok(())
    }
}
