//! `takt bench prm`: one robot's roadmap with every edge validated, on one core.

use super::{EdgeState, Roadmap, RoadmapParams};
use crate::cell::Cell;
use crate::collide::World;
use crate::geom::Joints;
use rand::{RngExt, SeedableRng};
use std::time::Instant;

/// Random configurations timed for [`PrmBenchReport::config_checks_per_second`].
const RATE_SAMPLES: usize = 100_000;

/// The outcome of [`bench_prm`]; serialises to the JSON of `takt bench prm`
/// `{"robot", "nodes", "edges", "valid_edges", "seconds", "build_seconds",
/// "validate_seconds", "collision_checks", "checks_per_second", "segment_checks",
/// "fixed_step_checks", "config_checks_per_second"}`.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct PrmBenchReport {
    /// The robot's name.
    pub robot: String,
    /// Roadmap nodes (valid configurations).
    pub nodes: usize,
    /// Roadmap edges, all validated.
    pub edges: usize,
    /// Edges found collision-free.
    pub valid_edges: usize,
    /// Wall time of sampling, connecting and validating every edge (seconds; building
    /// the collision world is not counted).
    pub seconds: f64,
    /// Of that, sampling and connecting.
    pub build_seconds: f64,
    /// Of that, validating the edges.
    pub validate_seconds: f64,
    /// Configurations checked: the samples' and the edges' (the world's counter; an
    /// edge counts the configurations its certification evaluated).
    pub collision_checks: u64,
    /// `collision_checks / seconds`.
    pub checks_per_second: f64,
    /// Of `collision_checks`, those of the edges.
    pub segment_checks: u64,
    /// The configurations the fixed-step rule would check on the valid edges (their
    /// steps): what certification saved.
    pub fixed_step_checks: u64,
    /// Configuration checks per second ([`World::config_valid`]) of the same robot in
    /// the same cell at random configurations within the joint limits, one core, timed
    /// separately (not in `seconds`).
    pub config_checks_per_second: f64,
}

/// Builds the roadmap of the robot named `robot` in `cell` with `nodes` valid nodes and
/// seed `seed` (the other parameters as [`RoadmapParams::default`]) and validates every
/// edge, all on one thread; no cache. Then times the configuration check on random
/// configurations. The error says what is wrong with the input.
pub fn bench_prm(cell: &Cell, robot: &str, nodes: usize, seed: u64) -> Result<PrmBenchReport, String> {
    let index = cell.robot_index(robot).ok_or_else(|| {
        let names: Vec<&str> = cell.robots.iter().map(|r| r.name.as_str()).collect();
        format!("the cell has no robot '{robot}' (robots: {})", if names.is_empty() { "none".to_string() } else { names.join(", ") })
    })?;
    let params = RoadmapParams::with_nodes(nodes, seed);
    params.check().map_err(|e| e.to_string())?;
    let world = World::new(cell).map_err(|e| e.to_string())?;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().map_err(|e| format!("cannot start a thread: {e}"))?;
    pool.install(|| {
        world.reset_checks();
        let t0 = Instant::now();
        let map = Roadmap::build(cell, &world, index, &params).map_err(|e| e.to_string())?;
        let built = t0.elapsed().as_secs_f64();
        let sample_checks = world.checks();
        map.validate_all(&world);
        let seconds = t0.elapsed().as_secs_f64();
        let checks = world.checks();
        let fixed_step_checks = map
            .edges()
            .iter()
            .enumerate()
            .filter(|(e, _)| map.edge_state(*e) == EdgeState::Valid)
            .map(|(_, e)| world.segment_steps(index, &map.nodes()[e.a as usize], &map.nodes()[e.b as usize]) as u64)
            .sum();
        Ok(PrmBenchReport {
            robot: robot.to_string(),
            nodes: map.node_count(),
            edges: map.edge_count(),
            valid_edges: map.edges_in_state(EdgeState::Valid),
            seconds,
            build_seconds: built,
            validate_seconds: seconds - built,
            collision_checks: checks,
            checks_per_second: if seconds > 0.0 { checks as f64 / seconds } else { 0.0 },
            segment_checks: checks - sample_checks,
            fixed_step_checks,
            config_checks_per_second: config_rate(&world, index, seed),
        })
    })
}

/// [`World::config_valid`] calls per second at [`RATE_SAMPLES`] random configurations
/// of robot `robot` within its joint limits.
fn config_rate(world: &World, robot: usize, seed: u64) -> f64 {
    let Some(model) = world.model(robot) else { return 0.0 };
    let (lo, hi) = (model.lower_limits(), model.upper_limits());
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let qs: Vec<Joints> = (0..RATE_SAMPLES).map(|_| std::array::from_fn(|j| if hi[j] > lo[j] { rng.random_range(lo[j]..hi[j]) } else { lo[j] })).collect();
    let t = Instant::now();
    let valid = qs.iter().filter(|q| world.config_valid(robot, q, None)).count();
    std::hint::black_box(valid);
    let s = t.elapsed().as_secs_f64();
    if s > 0.0 {
        qs.len() as f64 / s
    } else {
        0.0
    }
}
