//! The optimisation problem of a robot cell: per robot, the targets it may do (allowed
//! and reachable), every candidate configuration of each (all IK branches and turns of
//! every `spin_step` sample), the home configuration as depot, and the motion-time
//! metric as the edge cost.
//!
//! Node ids are per robot: node 0 is home, nodes 1.. are target configurations. Edge
//! costs are computed on the fly from the joint vectors (a handful of flops), so no
//! `n²·m²` table is ever allocated; step 3 replaces individual edges by planned path
//! times through [`RobotCosts::set_override`].

use super::instance::{Instance, NodeCost, NodeId, Vehicle};
use crate::cell::Cell;
use crate::fast_hash::FastMap;
use crate::geom::Joints;
use crate::motion::MotionModel;
use rayon::prelude::*;

/// Neighbour-list length of the local search.
const NEIGHBOURS: usize = 30;

/// Edge costs of a cell: motion time between configurations, per robot, with optional
/// overrides (planned collision-free path times) for individual edges.
#[derive(Clone)]
pub struct RobotCosts {
    models: Vec<MotionModel>,
    /// `configs[r][node]`: the joint vector of each node of robot `r` (node 0 = home).
    configs: Vec<Vec<Joints>>,
    overrides: Vec<FastMap<(NodeId, NodeId), f64>>,
    /// `touched[r][node]`: the node is an end of some overridden edge (empty: none), so
    /// the solver's cost lookups skip the map for every edge that cannot be in it.
    touched: Vec<Vec<bool>>,
    /// `penalties[r]`: extra cost of every edge into or out of a node (empty: none; see
    /// [`RobotCosts::penalise`]).
    penalties: Vec<Vec<f64>>,
    /// `offsets[r]`: added to every edge of robot `r` not yet overridden (see
    /// [`RobotCosts::set_unplanned_offset`]).
    offsets: Vec<f64>,
}

impl RobotCosts {
    /// Joint vector of node `n` of robot `r`.
    pub fn joints(&self, r: usize, n: NodeId) -> &Joints {
        &self.configs[r][n as usize]
    }

    /// The motion model of robot `r`.
    pub fn model(&self, r: usize) -> &MotionModel {
        &self.models[r]
    }

    /// Replaces the cost of the edge `a ↔ b` of robot `r` (both directions).
    pub fn set_override(&mut self, r: usize, a: NodeId, b: NodeId, cost: f64) {
        self.overrides[r].insert((a.min(b), a.max(b)), cost);
        let t = &mut self.touched[r];
        if t.is_empty() {
            t.resize(self.configs[r].len(), false);
        }
        t[a as usize] = true;
        t[b as usize] = true;
    }

    /// Adds `cost` to every edge of robot `r` that starts or ends at node `n` (on top of
    /// what was added before): a node every planned edge of which failed is avoided by
    /// the solver whenever the target has another configuration or robot, without
    /// deciding which of its edges are bad.
    pub fn penalise(&mut self, r: usize, n: NodeId, cost: f64) {
        let p = &mut self.penalties[r];
        if p.is_empty() {
            p.resize(self.configs[r].len(), 0.0);
        }
        p[n as usize] += cost;
    }

    /// The penalty of node `n` of robot `r` (0 unless [`RobotCosts::penalise`]d).
    pub fn penalty(&self, r: usize, n: NodeId) -> f64 {
        self.penalties[r].get(n as usize).copied().unwrap_or(0.0)
    }

    /// Adds `offset` seconds to every edge of robot `r` that is not overridden: the
    /// expected extra time of a planned path over the straight segment (departure and
    /// approach along the tool axis at welds, detours). Without it straight times are
    /// optimistic and every re-solve prefers untried edges over planned ones.
    pub fn set_unplanned_offset(&mut self, r: usize, offset: f64) {
        self.offsets[r] = if offset.is_finite() { offset.max(0.0) } else { 0.0 };
    }

    /// The motion time of the straight segment between nodes `a` and `b` of robot `r`
    /// (no override, penalty or offset).
    pub fn straight(&self, r: usize, a: NodeId, b: NodeId) -> f64 {
        self.models[r].time(&self.configs[r][a as usize], &self.configs[r][b as usize])
    }

    /// Number of overridden edges of robot `r`.
    pub fn override_count(&self, r: usize) -> usize {
        self.overrides[r].len()
    }
}

impl NodeCost for RobotCosts {
    #[inline]
    fn cost(&self, v: usize, a: NodeId, b: NodeId) -> f64 {
        let p = &self.penalties[v];
        let extra = if p.is_empty() { 0.0 } else { p[a as usize] + p[b as usize] };
        let touched = &self.touched[v];
        if !touched.is_empty() && touched[a as usize] && touched[b as usize] {
            if let Some(&t) = self.overrides[v].get(&(a.min(b), a.max(b))) {
                return t + extra;
            }
        }
        self.models[v].time(&self.configs[v][a as usize], &self.configs[v][b as usize]) + extra + self.offsets[v]
    }
}

/// What a node of a robot is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NodeKind {
    /// The robot's home configuration.
    Home,
    /// A configuration of target `target` at spin sample `spin`.
    Target {
        /// Target index in the cell.
        target: usize,
        /// Spin sample index (0 when the target has no `spin_step`).
        spin: usize,
    },
}

/// A cell turned into a solver instance.
#[derive(Clone)]
pub struct Problem {
    /// The instance: clusters = the cell's targets (same indices), vehicles = its robots.
    pub instance: Instance<RobotCosts>,
    /// `nodes[r][n]`: what node `n` of robot `r` is.
    pub nodes: Vec<Vec<NodeKind>>,
}

/// Why a cell cannot be turned into a problem.
#[derive(Debug, thiserror::Error)]
pub enum ProblemError {
    /// Targets no robot may do (not allowed, or out of reach for all allowed robots).
    #[error("{} target{} no robot can reach: {}", .0.len(), if .0.len() == 1 { "" } else { "s" }, .0.join("; "))]
    Unreachable(Vec<String>),
    /// A cell with no robots.
    #[error("the cell has no robots")]
    NoRobots,
}

impl Problem {
    /// The target node `n` of robot `r` stands at (`None` for home).
    pub fn target_of(&self, r: usize, n: NodeId) -> Option<usize> {
        match self.nodes[r][n as usize] {
            NodeKind::Home => None,
            NodeKind::Target { target, .. } => Some(target),
        }
    }

    /// Builds the problem of `cell` (IK of every target for every allowed robot, in
    /// parallel), without collision checking.
    pub fn build(cell: &Cell) -> Result<Problem, ProblemError> {
        Self::build_checked(cell, None)
    }

    /// Builds the problem of `cell`; with a collision world, configurations that collide
    /// at their own target (with that target's approach corridor) are left out, and a target whose
    /// configurations all collide is unreachable for that robot.
    pub fn build_checked(cell: &Cell, world: Option<&crate::collide::World>) -> Result<Problem, ProblemError> {
        if cell.robots.is_empty() {
            return Err(ProblemError::NoRobots);
        }
        let kind = cell.settings.metric;
        let nt = cell.targets.len();
        // IK per (robot, target) pair, in parallel.
        let per_pair: Vec<Vec<(usize, Joints)>> = (0..cell.robots.len() * nt)
            .into_par_iter()
            .map(|k| {
                let (r, t) = (k / nt, k % nt);
                let robot = &cell.robots[r];
                let target = &cell.targets[t];
                if !target.allows(&robot.name) {
                    return Vec::new();
                }
                let mut out = Vec::new();
                let mut buf = Vec::new();
                for (spin, pose) in robot.target_poses(target).enumerate() {
                    robot.model.ik_tcp(&pose, &robot.tool, &mut buf);
                    let clear = |q: &Joints| world.is_none_or(|w| w.target_clear(r, q, t));
                    out.extend(buf.iter().filter(|q| clear(q)).map(|q| (spin, *q)));
                }
                out
            })
            .collect();
        let mut vehicles = Vec::with_capacity(cell.robots.len());
        let mut configs = Vec::with_capacity(cell.robots.len());
        let mut nodes = Vec::with_capacity(cell.robots.len());
        for (r, robot) in cell.robots.iter().enumerate() {
            let mut q = vec![robot.home];
            let mut kinds = vec![NodeKind::Home];
            let mut options = vec![Vec::new(); nt];
            for (t, opt) in options.iter_mut().enumerate() {
                for &(spin, joints) in &per_pair[r * nt + t] {
                    opt.push(q.len() as NodeId);
                    q.push(joints);
                    kinds.push(NodeKind::Target { target: t, spin });
                }
            }
            vehicles.push(Vehicle { name: robot.name.clone(), depot: Some(0), options });
            configs.push(q);
            nodes.push(kinds);
        }
        let unreachable: Vec<String> = (0..nt)
            .filter(|&t| vehicles.iter().all(|v| v.options[t].is_empty()))
            .map(|t| {
                let allowed: Vec<&str> = cell.robots.iter().filter(|r| cell.targets[t].allows(&r.name)).map(|r| r.name.as_str()).collect();
                if allowed.is_empty() {
                    format!("{} (no robot is allowed)", cell.targets[t].id)
                } else if world.is_some() {
                    format!("{} (out of reach of {}, or every configuration collides)", cell.targets[t].id, allowed.join(", "))
                } else {
                    format!("{} (out of reach of {})", cell.targets[t].id, allowed.join(", "))
                }
            })
            .collect();
        if !unreachable.is_empty() {
            return Err(ProblemError::Unreachable(unreachable));
        }
        let models = cell.robots.iter().map(|r| MotionModel::new(kind, &r.model)).collect();
        let costs = RobotCosts {
            models,
            configs,
            overrides: vec![FastMap::default(); cell.robots.len()],
            touched: vec![Vec::new(); cell.robots.len()],
            penalties: vec![Vec::new(); cell.robots.len()],
            offsets: vec![0.0; cell.robots.len()],
        };
        let names = cell.targets.iter().map(|t| t.id.clone()).collect();
        let service = cell.targets.iter().map(|t| t.process_time).collect();
        let positions: Vec<glam::DVec3> = cell.targets.iter().map(|t| t.pose.translation).collect();
        let instance = if positions.len() > ALL_PAIRS_NEIGHBOURS {
            Instance::with_neighbours(cell.name.clone(), names, service, vehicles, costs, nearest_targets(&positions, NEIGHBOURS))
        } else {
            Instance::new(cell.name.clone(), names, service, vehicles, costs, NEIGHBOURS, |a, b| positions[a].distance(positions[b]))
        };
        Ok(Problem { instance, nodes })
    }

    /// Number of candidate configurations of target `t` for robot `r`.
    pub fn config_count(&self, r: usize, t: usize) -> usize {
        self.instance.vehicles[r].options[t].len()
    }
}

/// Above this many targets the neighbour lists come from a k-d tree instead of ranking
/// all pairs (20,000 targets: 400 M distances, seconds of a 2 s budget).
const ALL_PAIRS_NEIGHBOURS: usize = 2000;

/// The `k` nearest other targets of each target by distance (a k-d tree; ties in
/// the tree's order; a target at the same place as more than `k` others may miss some
/// of them, which only narrows the search's neighbourhoods).
fn nearest_targets(positions: &[glam::DVec3], k: usize) -> Vec<Vec<u32>> {
    use rayon::prelude::*;
    // The immutable tree takes any number of targets at one coordinate (the mutable one
    // cannot split a bucket of equal values).
    let points: Vec<[f64; 3]> = positions.iter().map(|p| p.to_array()).collect();
    let tree: kiddo::ImmutableKdTree<f64, 3> = kiddo::ImmutableKdTree::new_from_slice(&points);
    let want = std::num::NonZeroUsize::new(k + 1).unwrap_or(std::num::NonZeroUsize::MIN);
    (0..points.len())
        .into_par_iter()
        .map(|a| tree.nearest_n::<kiddo::SquaredEuclidean>(&points[a], want).into_iter().filter(|n| n.item as usize != a).take(k).map(|n| n.item as u32).collect())
        .collect()
}
