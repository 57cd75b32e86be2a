//! Step 3 of the paper (section IV C): collision-free joint-space paths with via points,
//! from a probabilistic roadmap (PRM) per robot, A* and random shortcutting.
//!
//! # Entry points
//!
//! - [`Roadmap::build`] / [`Roadmap::load_or_build`]: one robot's roadmap, built in
//!   parallel, or loaded from the disk cache ([`default_cache_dir`], [`roadmap_key`]).
//! - [`Roadmap::query`]: a path between two configurations; it keeps the roadmap, grows
//!   it when it has no path, and validates edges only when A* wants them. A
//!   [`Roadmap::query_fixed`] never grows and takes `&self`, so queries can run on many
//!   threads at once. The answer is a [`PlanResult`]: a [`PlanStatus`], the via points and
//!   the motion time.
//! - [`Roadmap::save`]: writes the roadmap, with every edge validated so far, to the cache.
//! - [`Planner`]: every robot's roadmap behind one `&self` [`Planner::plan`] for the
//!   pipeline's parallel edge planning (growth under a per-robot write lock).
//! - [`astar::AStar`]: the graph search on its own, over any [`astar::Graph`].
//! - [`simplify`]: the path simplifier, a separate pass over any path.
//! - [`bench_prm`]: `takt bench prm` (a roadmap with every edge validated, on one core).
//! - [`RoadmapProgress`]: what a roadmap reports while it grows, on a channel given to
//!   [`Roadmap::set_progress`], [`Roadmap::build_reporting`],
//!   [`Roadmap::load_or_build_reporting`] or [`Planner::new_reporting`]: sampling
//!   (nodes so far of those wanted), connected, loaded from the cache, and edges
//!   checked (valid or not) while queries or [`Roadmap::validate_all`] run.
//!
//! The roles follow OMPL: the joint space ([`JointSpace`]: bounds, the neighbour metric,
//! sampling; it knows nothing of collisions), the state validity checker and the motion
//! validator ([`World::config_valid`](crate::collide::World::config_valid),
//! [`World::segment_check`](crate::collide::World::segment_check)), the planner
//! ([`Roadmap`]; `query` keeps the roadmap, as OMPL's `clearQuery`), the termination
//! condition ([`Stop`](crate::solve::Stop)) and the simplifier.
//!
//! # Sampling
//!
//! Uniform samples within the joint limits, as the paper (J4 and J6 over their whole
//! ±360°: `q` and `q ± 2π` are different states of a joint-limited wrist), plus a share
//! ([`RoadmapParams::gaussian_share`]) of Gaussian samples for narrow passages: a uniform
//! `q₁` and a `q₂` drawn around it (standard deviation
//! [`RoadmapParams::gaussian_sigma`] seconds of motion per joint); the pair is kept when
//! exactly one of them is valid, which puts nodes next to obstacles. Only valid
//! configurations become nodes (checked with `config_valid` and no target's corridor).
//! Samples come in chunks, each with its own random stream derived from the seed, so a
//! roadmap does not depend on the number of threads. When a query finds no path the
//! roadmap grows: more uniform samples and samples around the query's start and goal.
//!
//! # Connection
//!
//! Each node is joined to its [`RoadmapParams::k`] nearest neighbours. The neighbour
//! metric is the Chebyshev distance in the coordinates `q_j / v_max,j`, which is the
//! paper's motion time (eq. 6) itself, and a close stand-in for the trapezoidal metric.
//! Edges are undirected, kept once, and cost [`MotionModel::time`](crate::motion::MotionModel::time).
//! Edges are *lazy*: their state (unknown, valid, invalid) is an atomic per edge, set
//! the first time a search wants the edge, and kept for later queries and in the cache.
//!
//! # Query
//!
//! The start and the goal are checked (joint limits, `config_valid` with their targets'
//! approach corridors); if the straight segment between them is valid that is the
//! answer. Otherwise, an end at a target gets a chain along its approach axis
//! ([`Roadmap::departure`]): the gun backed off along the axis in steps
//! ([`DEPART_DISTANCES`]), the departure from a start at a target and, read backwards,
//! the approach to a goal at a target; where the arm cannot back off along the axis
//! (a weld at the edge of its reach), along an axis tilted by a few degrees
//! ([`DEPART_TILTS`]). The tip may be inside the part only within the
//! corridor about the axis, so a weld is left and reached along it; a random node
//! seldom sees the weld, the chain's outer end usually does. Only the chain's link at
//! the weld has the target at an end, so only that one gets the corridor (exactly as
//! `takt check` sees the segments of the written path). Every end and chain
//! configuration is linked to its [`QueryLimits::connect_k`] nearest nodes (with the
//! target's corridor on the links from the start and into the goal themselves), and
//! every start-side configuration to every goal-side one (a retreat, a move across, an
//! advance: the usual hop between two welds); these query links are never stored in
//! the roadmap. A* runs on motion time with the admissible heuristic `time(q, goal)`.
//! A query link is checked when the search pops its far end through it (lazy weighted
//! A*): most of them fail near the part, and each failure found only after the search
//! would cost a whole new search (p4's aware search: 40 searches per query before, 1.1
//! after, for twice the link checks and a third of the time). The roadmap edges of the
//! path it returns are then checked, the ends first (they fail most); an invalid edge
//! is marked and A* runs again (classic lazy PRM). With no path left the roadmap
//! grows, half uniform and half around the query's configurations, up to
//! [`QueryLimits::max_nodes`].
//!
//! # Simplification
//!
//! The paper's step 3.2: random shortcutting (pick two configurations of the path; if
//! the straight segment between them is valid, drop the configurations between),
//! [`QueryLimits::shortcut_tries`] times, then vertex reduction (drop each intermediate
//! configuration whose neighbours see each other). The motion time never grows: the
//! metric satisfies the triangle inequality. A shortcut is the same straight-segment
//! check (a corridor only on a segment from the start or into the goal), so it can drop
//! an approach chain only for a segment that itself keeps the corridor rule.

pub mod astar;
mod bench;
mod cache;
mod depart;
mod edge;
mod error;
mod key;
mod params;
mod planner;
mod progress;
mod query;
mod query_graph;
mod result;
mod roadmap;
mod sample;
pub mod simplify;
mod space;

pub use crate::solve::stop::{RoadmapProgress, RoadmapStage};
pub use bench::{bench_prm, PrmBenchReport};
pub use cache::{default_cache_dir, CACHE_FORMAT_VERSION};
pub use depart::{DEPART_AZIMUTHS, DEPART_DISTANCES, DEPART_TILTS};
pub use edge::{Edge, EdgeState};
pub use error::PlanError;
pub use key::{roadmap_key, Fnv1a};
pub use params::{QueryLimits, RoadmapParams};
pub use planner::{Bounded, Planner};
pub use result::{PlanResult, PlanStats, PlanStatus};
pub use roadmap::Roadmap;
pub use space::JointSpace;
