//! Profiling runs of the planner's hot paths, printed as tables (they were ignored
//! tests): `cargo bench --bench planning [-- NAME]`, NAME one of `config_checks`,
//! `prm_7000`, `queries`, `swept` (all when left out). Release profile; one core unless said.
//! Figures from them are in README.md ("Collision checking") and
//! `benches/results/prm_7000.md`.

use rand::{RngExt, SeedableRng};
use std::path::PathBuf;
use std::time::Instant;
use takt::cell::{Cell, CellRobot};
use takt::collide::World;
use takt::geom::{Joints, Pose};
use takt::solve::coord::conflicts::PathView;
use takt::solve::plan::{bench_prm, EdgeState, QueryLimits, Roadmap, RoadmapParams};

fn main() {
    let runs: [(&str, fn()); 4] = [("config_checks", config_checks), ("prm_7000", prm_7000), ("queries", queries), ("swept", swept)];
    // cargo passes `--bench`; any other argument picks runs by name.
    let wanted: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with("--")).collect();
    for (name, run) in runs {
        if wanted.is_empty() || wanted.iter().any(|w| name.contains(w.as_str())) {
            println!("## {name}");
            run();
        }
    }
}

/// `../shared` beside the repository, where the reference robot data lives.
fn shared() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared");
    dir.join("robots").is_dir().then_some(dir)
}

/// Rates of configuration checks of R1 in the p4 cell (6 FANUC R-2000iC/165F, a
/// body-in-white of 28 boxes), random and near the body, and of segments between
/// random valid configurations; then the same with the ROS-Industrial mesh model.
fn config_checks() {
    let cell = Cell::load(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/cells/p4.cell.json")).unwrap();
    let world = World::new(&cell).unwrap();
    let model = cell.robots[0].model.clone();
    let (lo, hi) = (model.lower_limits(), model.upper_limits());
    let mut rng = rand::rngs::StdRng::seed_from_u64(1);
    let random: Vec<Joints> = (0..200_000).map(|_| std::array::from_fn(|j| rng.random_range(lo[j]..hi[j]))).collect();
    // Near the body: the IK solutions of R1's targets, jittered by up to ±3°.
    let mut near_seed = Vec::new();
    let mut sols = Vec::new();
    for t in 0..cell.targets.len() {
        for pose in cell.target_poses_in_base(0, t) {
            model.ik_tcp(&pose, &cell.robots[0].tool, &mut sols);
            near_seed.extend(sols.iter().copied());
        }
    }
    assert!(!near_seed.is_empty());
    let near: Vec<Joints> = (0..200_000)
        .map(|k| {
            let q = near_seed[k % near_seed.len()];
            std::array::from_fn(|j| q[j] + rng.random_range(-0.05..0.05))
        })
        .collect();
    // Best of five runs each: the machine may be shared.
    let best = |f: &mut dyn FnMut() -> usize| -> (f64, usize) {
        let mut out = (f64::MAX, 0);
        for _ in 0..5 {
            let t = Instant::now();
            let k = f();
            out = (out.0.min(t.elapsed().as_secs_f64()), k);
        }
        out
    };
    let mut frames = vec![Pose::IDENTITY; model.links.len()];
    let (s, _) = best(&mut || {
        for q in &random {
            model.fk_links(q, &mut frames);
            std::hint::black_box(&frames);
        }
        0
    });
    println!("FK of all links: {:.0} ns (the robot module's, included below)", s * 1e9 / random.len() as f64);
    for (name, qs) in [("random", &random), ("near the body", &near)] {
        let (s, valid) = best(&mut || qs.iter().filter(|q| world.config_valid(0, q, None)).count());
        println!("{name:>14}: {:>9.0} checks/s ({:.0} ns each), {:.1} % valid", qs.len() as f64 / s, s * 1e9 / qs.len() as f64, 100.0 * valid as f64 / qs.len() as f64);
        let (s, valid) = best(&mut || qs.iter().enumerate().filter(|(k, q)| world.config_valid(0, q, Some(k % cell.targets.len()))).count());
        println!("{name:>14}: {:>9.0} checks/s with a target named, {:.1} % valid", qs.len() as f64 / s, 100.0 * valid as f64 / qs.len() as f64);
    }
    // Segments between random valid configurations.
    let valid: Vec<Joints> = random.iter().filter(|q| world.config_valid(0, q, None)).take(2001).copied().collect();
    world.reset_checks();
    let t = Instant::now();
    let ok = valid.windows(2).filter(|w| world.segment_valid(0, &w[0], &w[1], [None, None])).count();
    let s = t.elapsed().as_secs_f64();
    println!("segments: {} of {} valid, {:.0} checks/s inside segments, {:.1} checks per segment", ok, valid.len() - 1, world.checks() as f64 / s, world.checks() as f64 / (valid.len() - 1) as f64);

    // The same cell with the ROS-Industrial mesh model (convex hulls, parry's exact tests).
    let Some(shared) = shared() else {
        println!("mesh model: skipped (../shared is not beside the repository)");
        return;
    };
    let mut cell = cell.clone();
    let mesh = CellRobot::from_model_name("M", "r2000ic165f.urdf", &shared.join("robots/fanuc_r2000ic_165f")).unwrap().model;
    cell.robots[0].model = mesh;
    let world = World::new(&cell).unwrap();
    for (name, qs) in [("random", &random[..50_000]), ("near the body", &near[..50_000])] {
        let (s, valid) = best(&mut || qs.iter().filter(|q| world.config_valid(0, q, None)).count());
        println!("mesh model, {name:>14}: {:>9.0} checks/s, {:.1} % valid", qs.len() as f64 / s, 100.0 * valid as f64 / qs.len() as f64);
    }
}

/// `bench prm` for the R-2000iC/165F in the demo cells p3 and p4: 7,000 nodes, every
/// edge validated, one core, and the fixed-step check of the same edges for comparison
/// (their verdicts must agree).
fn prm_7000() {
    for name in ["p3", "p4"] {
        let cell = Cell::load(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("assets/cells/{name}.cell.json"))).unwrap();
        let r = bench_prm(&cell, "R1", 7000, 1).unwrap();
        // The same roadmap's edges with the fixed-step check, one core, for comparison.
        let world = World::new(&cell).unwrap();
        let map = Roadmap::build(&cell, &world, 0, &RoadmapParams::with_nodes(7000, 1)).unwrap();
        let t = std::time::Instant::now();
        let dense_valid = map.edges().iter().filter(|e| world.segment_check_dense(0, &map.nodes()[e.a as usize], &map.nodes()[e.b as usize], [None, None]).valid).count();
        println!("{name}: the fixed-step check of the same {} edges takes {:.1} s ({dense_valid} valid)", map.edge_count(), t.elapsed().as_secs_f64());
        assert_eq!(dense_valid, r.valid_edges);
        println!(
            "{name} {}: {} nodes, {} edges ({} valid), {:.2} s ({:.2} s building, {:.2} s validating), {} checks ({:.1} per edge, the fixed-step rule would need {} for the valid ones), {:.0} checks/s; configuration checks alone {:.0}/s",
            r.robot,
            r.nodes,
            r.edges,
            r.valid_edges,
            r.seconds,
            r.build_seconds,
            r.validate_seconds,
            r.collision_checks,
            r.segment_checks as f64 / r.edges as f64,
            r.fixed_step_checks,
            r.checks_per_second,
            r.config_checks_per_second
        );
    }
}

/// Queries between the weld configurations of R1 in the demo cell p4 (the approach
/// corridors at both ends) on a lazily validated 5,000-node roadmap: success, via
/// points, time and work per query.
fn queries() {
    let cell = Cell::load(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/cells/p4.cell.json")).unwrap();
    let world = World::new(&cell).unwrap();
    let robot = 0;
    let model = cell.robots[robot].model.clone();
    let mut ends: Vec<(usize, Joints)> = Vec::new();
    let mut sols = Vec::new();
    for t in 0..cell.targets.len() {
        if let Some(q) = cell.target_poses_in_base(robot, t).find_map(|pose| {
            model.ik_tcp(&pose, &cell.robots[robot].tool, &mut sols);
            sols.iter().copied().find(|q| world.target_clear(robot, q, t))
        }) {
            ends.push((t, q));
        }
    }
    let t0 = Instant::now();
    let mut map = Roadmap::build(&cell, &world, robot, &RoadmapParams::default()).unwrap();
    println!("{} weld configurations; roadmap {} nodes, {} edges built in {:.3} s", ends.len(), map.node_count(), map.edge_count(), t0.elapsed().as_secs_f64());
    let l = QueryLimits::default();
    let (mut n, mut exact, mut direct, mut via, mut checks, mut secs, mut gain) = (0, 0, 0, 0, 0u64, 0.0, 0.0);
    let mut statuses = std::collections::BTreeMap::new();
    let t1 = Instant::now();
    for (i, &(ta, qa)) in ends.iter().enumerate() {
        for &(tb, qb) in &ends[i + 1..] {
            let r = map.query(&world, &qa, &qb, [Some(ta), Some(tb)], &l);
            n += 1;
            *statuses.entry(r.status.as_str()).or_insert(0) += 1;
            checks += r.stats.checks;
            secs += r.stats.seconds;
            if r.status.is_exact() {
                exact += 1;
                if r.via.is_empty() {
                    direct += 1;
                } else {
                    via += r.via.len();
                    gain += r.stats.raw_time - r.time;
                }
            }
        }
    }
    let planned = (exact - direct).max(1);
    println!(
        "{n} queries in {:.2} s: {statuses:?}; {direct} straight; planned ones: {:.2} via points, {:.3} s shorter than the raw A* path on average; {:.0} checks and {:.2} ms per query; roadmap now {} nodes, {} edges checked",
        t1.elapsed().as_secs_f64(),
        via as f64 / planned as f64,
        gain / planned as f64,
        checks as f64 / n as f64,
        secs * 1e3 / n as f64,
        map.node_count(),
        map.edge_count() - map.edges_in_state(EdgeState::Unknown)
    );
}

/// Robot–robot swept queries ([`World::segments_conflict`]) between the paths of the
/// README's p4 solution: every pair of path elements (segments and standing points) of
/// the neighbour pairs R1–R2, R2–R3, R4–R5 and R5–R6 at the cell's safety margin, one
/// core; pairs per second, split by verdict.
fn swept() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let cell = Cell::load(root.join("assets/cells/p4.cell.json")).unwrap();
    let sol = takt::solution::Solution::load(&root.join("assets/readme/p4.solution.json")).unwrap();
    let world = World::for_planning_alone(&cell).unwrap();
    let margin = world.safety_margin();
    let points: Vec<Vec<Joints>> = sol.robots.iter().map(|r| r.path.iter().map(|x| x.joints).collect()).collect();
    let (mut pairs, mut hits, mut secs_clear, mut secs_hit, mut n_clear) = (0usize, 0usize, 0.0f64, 0.0f64, 0usize);
    for (a, b) in [(0, 1), (1, 2), (3, 4), (4, 5)] {
        let (va, vb) = (PathView { robot: a, points: &points[a] }, PathView { robot: b, points: &points[b] });
        for x in 0..va.elements() {
            for y in 0..vb.elements() {
                let ((a0, a1), (b0, b1)) = (va.span(x), vb.span(y));
                let t = Instant::now();
                let hit = world.segments_conflict(a, a0, a1, b, b0, b1, margin).is_some();
                let dt = t.elapsed().as_secs_f64();
                pairs += 1;
                if hit {
                    hits += 1;
                    secs_hit += dt;
                } else {
                    n_clear += 1;
                    secs_clear += dt;
                }
            }
        }
    }
    let all = secs_clear + secs_hit;
    println!(
        "{pairs} element pairs of 4 neighbour pairs in {all:.2} s: {:.0} pairs/s; {n_clear} proven clear ({:.0}/s, {:.1} µs each), {hits} in conflict ({:.0}/s, {:.1} µs each)",
        pairs as f64 / all,
        n_clear as f64 / secs_clear,
        secs_clear * 1e6 / n_clear.max(1) as f64,
        hits as f64 / secs_hit,
        secs_hit * 1e6 / hits.max(1) as f64
    );
}
