//! The roadmap itself: nodes, the k-nearest-neighbour edges with their lazy states, the
//! k-d tree of the nodes; building and growing it.

use super::edge::EdgeStates;
use super::progress::Reporter;
use super::sample::{valid_samples, Draw, SampleSpec};
use super::space::JointSpace;
use super::{roadmap_key, Edge, EdgeState, PlanError, RoadmapParams};
use crate::cell::Cell;
use crate::collide::World;
use crate::geom::{Joints, Pose};
use crate::motion::MotionModel;
use crate::robot::RobotModel;
use crate::solve::stop::{RoadmapProgress, RoadmapStage};
use kiddo::{Chebyshev, KdTree};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::Sender;
use std::sync::Arc;

/// Standard deviation (seconds of motion) of the growth samples drawn around a query's
/// start and goal.
const CENTER_SIGMA: f64 = 0.25;

/// Share of the growth samples drawn around a query's start and goal.
const CENTER_SHARE: f64 = 0.5;

/// [`Roadmap::validate_all`] reports after every this many edges.
pub(crate) const VALIDATE_BATCH: usize = 4096;

/// A probabilistic roadmap of one robot in joint space (see the [module docs](super)).
///
/// Build one with [`Roadmap::build`] or [`Roadmap::load_or_build`], then ask it for paths
/// with [`Roadmap::query`]; it keeps its nodes and everything it learnt about its edges
/// from one query to the next. All the collision questions go to the [`World`] built
/// from the same cell.
pub struct Roadmap {
    pub(crate) robot: usize,
    pub(crate) robot_name: String,
    /// The robot's model and tool, for the departure and approach configurations.
    pub(crate) model: Arc<RobotModel>,
    pub(crate) tool: Pose,
    pub(crate) space: JointSpace,
    pub(crate) motion: MotionModel,
    pub(crate) params: RoadmapParams,
    pub(crate) key: u64,
    pub(crate) nodes: Vec<Joints>,
    /// Per node: (neighbour, edge index).
    pub(crate) adjacency: Vec<Vec<(u32, u32)>>,
    pub(crate) edges: Vec<Edge>,
    pub(crate) states: EdgeStates,
    pub(crate) tree: KdTree<f64, 6>,
    /// Sampling streams used so far (stream 0 builds, the next ones grow).
    pub(crate) rounds: u64,
    /// Changed since it was built, loaded or saved.
    pub(crate) dirty: AtomicBool,
    /// Where it reports its growth ([`Roadmap::set_progress`]).
    pub(crate) progress: Option<Reporter>,
}

impl std::fmt::Debug for Roadmap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Roadmap").field("robot", &self.robot_name).field("key", &format_args!("{:016x}", self.key)).field("nodes", &self.nodes.len()).field("edges", &self.edges.len()).finish()
    }
}

/// The most attempts spent on finding `want` valid samples.
pub(crate) fn max_tries(want: usize) -> usize {
    want.saturating_mul(200).saturating_add(10_000)
}

impl Roadmap {
    /// Builds the roadmap of robot `robot` (an index into `cell.robots`): samples
    /// `params.nodes` valid configurations (in parallel) and joins each to its `k`
    /// nearest neighbours; no edge is checked yet. `world` must be the collision world
    /// of `cell`.
    pub fn build(cell: &Cell, world: &World, robot: usize, params: &RoadmapParams) -> Result<Roadmap, PlanError> {
        Roadmap::build_reporting(cell, world, robot, params, None)
    }

    /// [`Roadmap::build`] reporting to `progress` while it samples and when its nodes are
    /// connected; the roadmap keeps reporting there ([`Roadmap::set_progress`]).
    pub fn build_reporting(cell: &Cell, world: &World, robot: usize, params: &RoadmapParams, progress: Option<Sender<RoadmapProgress>>) -> Result<Roadmap, PlanError> {
        let mut map = Roadmap::empty(cell, world, robot, params)?;
        map.set_progress(progress);
        let spec = SampleSpec { gaussian_share: params.gaussian_share, gaussian_sigma: params.gaussian_sigma, centers: &[], center_share: 0.0, center_sigma: CENTER_SIGMA };
        let draw = Draw { want: params.nodes, seed: params.seed, stream: 0, max_tries: max_tries(params.nodes) };
        map.report_nodes(RoadmapStage::Sampling, 0, params.nodes);
        let sampled = valid_samples(world, robot, &map.space, &spec, draw, &mut |n| map.report_nodes(RoadmapStage::Sampling, n, params.nodes));
        if sampled.nodes.len() < params.nodes {
            return Err(PlanError::TooFewValid { robot: map.robot_name, found: sampled.nodes.len(), wanted: params.nodes, tried: sampled.tried });
        }
        map.rounds = 1;
        map.insert(sampled.nodes);
        map.dirty.store(true, Ordering::Relaxed);
        map.report(RoadmapStage::Connected);
        Ok(map)
    }

    /// A roadmap with no nodes, its key and joint space set.
    pub(crate) fn empty(cell: &Cell, world: &World, robot: usize, params: &RoadmapParams) -> Result<Roadmap, PlanError> {
        params.check()?;
        if world.robot_count() != cell.robots.len() {
            return Err(PlanError::WorldMismatch { world: world.robot_count(), cell: cell.robots.len() });
        }
        let r = cell.robots.get(robot).ok_or(PlanError::UnknownRobot { index: robot, count: cell.robots.len() })?;
        let space = JointSpace::new(&r.model)?;
        let a = r.model.max_accelerations();
        if let Some(j) = (0..6).find(|&j| !(a[j].is_finite() && a[j] > 0.0)) {
            return Err(PlanError::BadJointSpace { robot: r.name.clone(), message: format!("joint {}: the maximum acceleration {} is not a finite number > 0", j + 1, a[j]) });
        }
        Ok(Roadmap {
            robot,
            robot_name: r.name.clone(),
            model: r.model.clone(),
            tool: r.tool,
            space,
            motion: MotionModel::new(cell.settings.metric, &r.model),
            params: *params,
            key: roadmap_key(cell, world, robot, params)?,
            nodes: Vec::new(),
            adjacency: Vec::new(),
            edges: Vec::new(),
            states: EdgeStates::default(),
            tree: KdTree::new(),
            rounds: 0,
            dirty: AtomicBool::new(false),
            progress: None,
        })
    }

    /// Adds `samples` as nodes (an exact duplicate of a node is dropped) and joins each
    /// new node to its `k` nearest nodes. Returns how many nodes were added.
    pub(crate) fn insert(&mut self, samples: Vec<Joints>) -> usize {
        let first = self.nodes.len();
        for q in samples {
            let x = self.space.coords(&q);
            if self.tree.size() > 0 && self.tree.nearest_one::<Chebyshev>(&x).distance == 0.0 {
                continue;
            }
            self.tree.add(&x, self.nodes.len() as u64);
            self.nodes.push(q);
            self.adjacency.push(Vec::new());
        }
        let k = self.params.k;
        let max = self.params.max_edge_time;
        let (space, tree, nodes) = (&self.space, &self.tree, &self.nodes);
        let near: Vec<Vec<u32>> = (first..nodes.len())
            .into_par_iter()
            .map(|i| tree.nearest_n::<Chebyshev>(&space.coords(&nodes[i]), k + 1).into_iter().filter(|n| n.item as usize != i && n.distance <= max).take(k).map(|n| n.item as u32).collect())
            .collect();
        for (i, list) in (first..).zip(near) {
            for j in list {
                self.add_edge(i as u32, j);
            }
        }
        self.nodes.len() - first
    }

    /// Adds the edge `i`–`j` unless it exists.
    pub(crate) fn add_edge(&mut self, i: u32, j: u32) -> Option<u32> {
        let (a, b) = (i.min(j), i.max(j));
        if a == b || self.adjacency[a as usize].iter().any(|&(n, _)| n == b) {
            return None;
        }
        let e = self.edges.len() as u32;
        let cost = self.motion.time(&self.nodes[a as usize], &self.nodes[b as usize]);
        self.edges.push(Edge { a, b, cost });
        self.states.push(EdgeState::Unknown);
        self.adjacency[a as usize].push((b, e));
        self.adjacency[b as usize].push((a, e));
        Some(e)
    }

    /// Grows the roadmap by up to `count` valid nodes: uniform and Gaussian samples as
    /// when it was built, and half of them around `centers` (a query's start and goal)
    /// when there are any. Returns how many nodes were added.
    pub fn grow(&mut self, world: &World, count: usize, centers: &[Joints], seed: u64) -> usize {
        self.grow_counted(world, count, centers, seed).0
    }

    /// [`Roadmap::grow`] with the configuration checks it took.
    pub(crate) fn grow_counted(&mut self, world: &World, count: usize, centers: &[Joints], seed: u64) -> (usize, u64) {
        let spec = SampleSpec {
            gaussian_share: self.params.gaussian_share,
            gaussian_sigma: self.params.gaussian_sigma,
            centers,
            center_share: if centers.is_empty() { 0.0 } else { CENTER_SHARE },
            center_sigma: CENTER_SIGMA,
        };
        self.grow_with(world, count, &spec, seed)
    }

    /// Grows the roadmap by up to `count` valid nodes, every one drawn around `centers`
    /// (none without centers); with the configuration checks it took.
    pub(crate) fn grow_around(&mut self, world: &World, count: usize, centers: &[Joints], seed: u64) -> (usize, u64) {
        if centers.is_empty() {
            return (0, 0);
        }
        let spec = SampleSpec { gaussian_share: 0.0, gaussian_sigma: self.params.gaussian_sigma, centers, center_share: 1.0, center_sigma: CENTER_SIGMA };
        self.grow_with(world, count, &spec, seed)
    }

    fn grow_with(&mut self, world: &World, count: usize, spec: &SampleSpec<'_>, seed: u64) -> (usize, u64) {
        if count == 0 || self.robot >= world.robot_count() {
            return (0, 0);
        }
        let draw = Draw { want: count, seed: self.params.seed ^ seed.rotate_left(32), stream: self.rounds, max_tries: max_tries(count) };
        let base = self.nodes.len();
        self.report_nodes(RoadmapStage::Sampling, base, base + count);
        let sampled = valid_samples(world, self.robot, &self.space, spec, draw, &mut |n| self.report_nodes(RoadmapStage::Sampling, base + n, base + count));
        self.rounds += 1;
        let added = self.insert(sampled.nodes);
        self.dirty.store(true, Ordering::Relaxed);
        self.report(RoadmapStage::Connected);
        (added, sampled.checks)
    }

    /// Checks edge `e` unless its state is known, remembers the answer and returns it
    /// with the configuration checks it took (0 when it was known).
    pub(crate) fn check_edge(&self, world: &World, e: usize) -> (bool, usize) {
        match self.states.get(e) {
            EdgeState::Valid => (true, 0),
            EdgeState::Invalid => (false, 0),
            EdgeState::Unknown => {
                let Edge { a, b, .. } = self.edges[e];
                let report = world.segment_check(self.robot, &self.nodes[a as usize], &self.nodes[b as usize], [None, None]);
                self.states.set(e, if report.valid { EdgeState::Valid } else { EdgeState::Invalid });
                self.dirty.store(true, Ordering::Relaxed);
                (report.valid, report.checks)
            }
        }
    }

    /// Checks every edge whose state is unknown (in parallel on the current rayon pool)
    /// and returns the number of configuration checks it took; reports its progress
    /// every 4,096 edges.
    pub fn validate_all(&self, world: &World) -> u64 {
        let mut checks = 0;
        for start in (0..self.edges.len()).step_by(VALIDATE_BATCH) {
            let end = (start + VALIDATE_BATCH).min(self.edges.len());
            checks += (start..end).into_par_iter().map(|e| self.check_edge(world, e).1 as u64).sum::<u64>();
            self.report(RoadmapStage::Validating);
        }
        checks
    }

    /// The robot's index in the cell.
    pub fn robot(&self) -> usize {
        self.robot
    }

    /// The robot's name in the cell.
    pub fn robot_name(&self) -> &str {
        &self.robot_name
    }

    /// The cache key ([`roadmap_key`]).
    pub fn key(&self) -> u64 {
        self.key
    }

    /// The parameters it was built with.
    pub fn params(&self) -> &RoadmapParams {
        &self.params
    }

    /// Its joint space.
    pub fn space(&self) -> &JointSpace {
        &self.space
    }

    /// The motion-time model of the edge costs.
    pub fn motion(&self) -> &MotionModel {
        &self.motion
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Number of edges (of every state).
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// The nodes (valid configurations).
    pub fn nodes(&self) -> &[Joints] {
        &self.nodes
    }

    /// The edges; [`Roadmap::edge_state`] says what is known of each.
    pub fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// The state of edge `e` (`Unknown` for an index out of range).
    pub fn edge_state(&self, e: usize) -> EdgeState {
        if e < self.states.len() {
            self.states.get(e)
        } else {
            EdgeState::Unknown
        }
    }

    /// How many edges are in state `state`.
    pub fn edges_in_state(&self, state: EdgeState) -> usize {
        self.states.count(state)
    }

    /// The neighbours of node `node` with the edge to each: `(neighbour, edge)`; empty
    /// for an index out of range.
    pub fn neighbours(&self, node: usize) -> &[(u32, u32)] {
        self.adjacency.get(node).map_or(&[], |v| v.as_slice())
    }

    /// True when it changed (grew, or learnt an edge's state) since it was built, loaded
    /// or last saved: worth a [`Roadmap::save`].
    pub fn is_dirty(&self) -> bool {
        self.dirty.load(Ordering::Relaxed)
    }

    /// The `n` nodes nearest to `q` under the neighbour metric, nearest first, with
    /// their distance (seconds).
    pub fn nearest(&self, q: &Joints, n: usize) -> Vec<(u32, f64)> {
        if n == 0 || self.nodes.is_empty() || !q.iter().all(|v| v.is_finite()) {
            return Vec::new();
        }
        self.tree.nearest_n::<Chebyshev>(&self.space.coords(q), n).into_iter().map(|m| (m.item as u32, m.distance)).collect()
    }
}
