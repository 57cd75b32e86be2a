//! Step 3, collision-free paths: a query around a wall, the roadmap kept across
//! queries, the disk cache, invalid endpoints, A* against Dijkstra, the approach corridor
//! at targets, parallel queries, `bench prm`; an ignored release benchmark.

use glam::DVec3;
use std::path::{Path, PathBuf};
use takt::cell::{Cell, CellRobot, Obstacle, ObstacleShape};
use takt::collide::World;
use takt::geom::{joints_from_deg, Joints, Pose};
use takt::solve::plan::astar::{AStar, Graph};
use takt::solve::plan::{bench_prm, roadmap_key, EdgeState, PlanStatus, Planner, QueryLimits, Roadmap, RoadmapParams};
use takt::solve::Stop;

/// One FANUC at the origin with a 450 mm tool, and a wall in front of it: a slab at
/// x = 1.3 m, 1.6 m wide (y) and 3.6 m tall, which the arm hits when J1 sweeps from
/// −60° to +60° stretched out.
fn wall_cell() -> Cell {
    let mut cell = Cell::new("plan test");
    let mut r = CellRobot::from_model_name("R1", "fanuc-r2000ic-165f", Path::new(".")).unwrap();
    r.tool = Pose::from_xyz_wpr([0.0, 0.0, 450.0], [0.0; 3]);
    cell.robots.push(r);
    cell.obstacles.push(wall(1.3));
    cell
}

fn wall(x: f64) -> Obstacle {
    Obstacle { name: "wall".into(), shape: ObstacleShape::Box { pose: Pose::from_translation(DVec3::new(x, 0.0, 1.5)), size: DVec3::new(0.1, 1.6, 3.6) } }
}

fn start() -> Joints {
    joints_from_deg([-60.0, 10.0, 0.0, 0.0, -30.0, 0.0])
}

fn goal() -> Joints {
    joints_from_deg([60.0, 10.0, 0.0, 0.0, -30.0, 0.0])
}

fn small() -> RoadmapParams {
    RoadmapParams::with_nodes(1500, 7)
}

fn limits() -> QueryLimits {
    QueryLimits { max_nodes: 6000, grow_by: 1000, ..QueryLimits::default() }
}

#[test]
fn a_wall_between_two_configurations_is_avoided_with_via_points() {
    let cell = wall_cell();
    let world = World::new(&cell).unwrap();
    let (a, b) = (start(), goal());
    assert!(world.config_valid(0, &a, None) && world.config_valid(0, &b, None));
    assert!(!world.segment_valid(0, &a, &b, [None, None]), "the straight segment must hit the wall");

    let mut map = Roadmap::build(&cell, &world, 0, &small()).unwrap();
    assert_eq!(map.node_count(), 1500);
    let res = map.query(&world, &a, &b, [None, None], &limits());
    assert_eq!(res.status, PlanStatus::Exact, "{res:?}");
    assert!(!res.via.is_empty());
    let path = res.path(&a, &b);
    for w in path.windows(2) {
        assert!(world.segment_valid(0, &w[0], &w[1], [None, None]), "segment {:?} → {:?}", w[0], w[1]);
    }
    let straight = map.motion().time(&a, &b);
    let total: f64 = path.windows(2).map(|w| map.motion().time(&w[0], &w[1])).sum();
    assert!((res.time - total).abs() < 1e-9);
    assert!(res.time >= straight - 1e-12, "{} < {straight}", res.time);
    assert!(res.time <= res.stats.raw_time + 1e-12, "simplification made it longer");
    assert!(res.stats.raw_points >= path.len());
}

#[test]
fn the_roadmap_is_kept_across_queries() {
    let cell = wall_cell();
    let world = World::new(&cell).unwrap();
    let mut map = Roadmap::build(&cell, &world, 0, &small()).unwrap();
    let first = map.query(&world, &start(), &goal(), [None, None], &limits());
    assert!(first.status.is_exact());
    let (nodes, edges, known) = (map.node_count(), map.edge_count(), map.edge_count() - map.edges_in_state(EdgeState::Unknown));
    assert!(nodes >= 1500 && known > 0);
    // The same query again: the roadmap edges it learnt are not checked again.
    let repeat = map.query(&world, &start(), &goal(), [None, None], &limits());
    assert_eq!(repeat.via, first.via);
    assert!(repeat.stats.edges_checked < first.stats.edges_checked, "{:?} vs {:?}", repeat.stats, first.stats);
    // The way back and a third query: nothing is reset.
    let back = map.query(&world, &goal(), &start(), [None, None], &limits());
    assert!(back.status.is_exact());
    let other = map.query(&world, &start(), &joints_from_deg([45.0, 0.0, 20.0, 0.0, -20.0, 0.0]), [None, None], &limits());
    assert!(other.status.is_exact());
    assert!(map.node_count() >= nodes && map.edge_count() >= edges);
    assert!(map.edge_count() - map.edges_in_state(EdgeState::Unknown) >= known);
}

#[test]
fn the_cache_round_trips_and_a_changed_obstacle_changes_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let cell = wall_cell();
    let world = World::new(&cell).unwrap();
    let params = RoadmapParams::with_nodes(300, 3);
    let (mut built, cached) = Roadmap::load_or_build(&cell, &world, 0, &params, Some(dir.path())).unwrap();
    assert!(!cached);
    // Learn some edge states, then save them.
    built.query(&world, &start(), &goal(), [None, None], &limits());
    assert!(built.is_dirty());
    let file = built.save(dir.path()).unwrap();
    assert!(file.exists() && !built.is_dirty());

    let (loaded, cached) = Roadmap::load_or_build(&cell, &world, 0, &params, Some(dir.path())).unwrap();
    assert!(cached, "an unchanged cell must load from the cache");
    assert_eq!(loaded.key(), built.key());
    assert_eq!(loaded.nodes(), built.nodes());
    assert_eq!(loaded.edges(), built.edges());
    for e in 0..built.edge_count() {
        assert_eq!(loaded.edge_state(e), built.edge_state(e));
    }

    // Another obstacle pose, another margin, another seed: another key, a fresh build.
    let mut moved = wall_cell();
    moved.obstacles[0] = wall(1.4);
    let moved_world = World::new(&moved).unwrap();
    assert_ne!(roadmap_key(&moved, &moved_world, 0, &params).unwrap(), built.key());
    let (_, cached) = Roadmap::load_or_build(&moved, &moved_world, 0, &params, Some(dir.path())).unwrap();
    assert!(!cached);
    let mut wider = wall_cell();
    wider.settings.safety_margin = 0.06;
    assert_ne!(roadmap_key(&wider, &World::new(&wider).unwrap(), 0, &params).unwrap(), built.key());
    assert_ne!(roadmap_key(&cell, &world, 0, &RoadmapParams::with_nodes(300, 4)).unwrap(), built.key());
    // Targets are not part of a roadmap.
    let mut with_target = wall_cell();
    with_target.targets.push(takt::cell::Target::new("T1", Pose::from_xyz_wpr([1500.0, 0.0, 1000.0], [180.0, 0.0, 0.0])));
    assert_eq!(roadmap_key(&with_target, &World::new(&with_target).unwrap(), 0, &params).unwrap(), built.key());
}

#[test]
fn corrupt_cache_files_are_rebuilt_without_panic() {
    let dir = tempfile::tempdir().unwrap();
    let cell = wall_cell();
    let world = World::new(&cell).unwrap();
    let params = RoadmapParams::with_nodes(200, 5);
    let (map, _) = Roadmap::load_or_build(&cell, &world, 0, &params, Some(dir.path())).unwrap();
    let file = map.cache_path(dir.path());
    let good = std::fs::read(&file).unwrap();
    let mut flipped = good.clone();
    flipped[100] ^= 0x40;
    let truncated = good[..good.len() / 2].to_vec();
    for bad in [b"not a roadmap".to_vec(), Vec::new(), flipped, truncated] {
        std::fs::write(&file, &bad).unwrap();
        let (again, cached) = Roadmap::load_or_build(&cell, &world, 0, &params, Some(dir.path())).unwrap();
        assert!(!cached);
        assert_eq!(again.nodes(), map.nodes(), "the same seed builds the same roadmap");
        // The rebuild replaced the bad file.
        assert_eq!(std::fs::read(&file).unwrap(), good);
    }
    // No temporary files are left behind.
    let names: Vec<PathBuf> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().path()).collect();
    assert_eq!(names, [file]);
}

#[test]
fn invalid_endpoints_are_reported() {
    let cell = wall_cell();
    let world = World::new(&cell).unwrap();
    let mut map = Roadmap::build(&cell, &world, 0, &RoadmapParams::with_nodes(100, 1)).unwrap();
    // Straight ahead, the stretched arm goes through the wall.
    let in_wall = joints_from_deg([0.0, 10.0, 0.0, 0.0, -30.0, 0.0]);
    assert!(!world.config_valid(0, &in_wall, None));
    let l = limits();
    assert_eq!(map.query(&world, &in_wall, &goal(), [None, None], &l).status, PlanStatus::InvalidStart);
    assert_eq!(map.query(&world, &start(), &in_wall, [None, None], &l).status, PlanStatus::InvalidGoal);
    let beyond = joints_from_deg([190.0, 0.0, 0.0, 0.0, 0.0, 0.0]); // J1 limit ±185°
    assert_eq!(map.query(&world, &beyond, &goal(), [None, None], &l).status, PlanStatus::InvalidStart);
    let nan = [f64::NAN; 6];
    assert_eq!(map.query(&world, &start(), &nan, [None, None], &l).status, PlanStatus::InvalidGoal);
    let r = map.query(&world, &in_wall, &goal(), [None, None], &l);
    assert!(r.via.is_empty() && r.time.is_infinite());
    assert_eq!(map.node_count(), 100, "a failed query does not grow the roadmap");
    // A clear straight segment needs no roadmap at all.
    let near = joints_from_deg([-50.0, 10.0, 0.0, 0.0, -30.0, 0.0]);
    let direct = map.query(&world, &start(), &near, [None, None], &l);
    assert_eq!(direct.status, PlanStatus::Exact);
    assert!(direct.via.is_empty());
    assert!((direct.time - map.motion().time(&start(), &near)).abs() < 1e-12);
}

#[test]
fn a_stop_before_the_first_search_is_a_timeout() {
    let cell = wall_cell();
    let world = World::new(&cell).unwrap();
    let mut map = Roadmap::build(&cell, &world, 0, &RoadmapParams::with_nodes(100, 1)).unwrap();
    let l = QueryLimits { stop: Stop::iterations(0), ..limits() };
    assert_eq!(map.query(&world, &start(), &goal(), [None, None], &l).status, PlanStatus::Timeout);
}

#[test]
fn a_roadmap_too_small_grows_until_it_has_a_path() {
    let cell = wall_cell();
    let world = World::new(&cell).unwrap();
    let mut map = Roadmap::build(&cell, &world, 0, &RoadmapParams::with_nodes(3, 1)).unwrap();
    // No growth allowed: no path on three nodes.
    let fixed = QueryLimits { max_nodes: 3, ..limits() };
    let r = map.query(&world, &start(), &goal(), [None, None], &fixed);
    assert_eq!(r.status, PlanStatus::NoPath, "{r:?}");
    assert!(r.via.is_empty() && r.time.is_infinite());
    assert_eq!(map.node_count(), 3);
    // Growth allowed: samples are added (around the start and the goal too) until a
    // path appears.
    let growing = QueryLimits { max_nodes: 5000, grow_by: 200, ..limits() };
    let r = map.query(&world, &start(), &goal(), [None, None], &growing);
    assert_eq!(r.status, PlanStatus::Exact, "{r:?}");
    assert!(r.stats.nodes_added > 0 && map.node_count() == 3 + r.stats.nodes_added);
    for w in r.path(&start(), &goal()).windows(2) {
        assert!(world.segment_valid(0, &w[0], &w[1], [None, None]));
    }
}

/// A roadmap that has reached `max_nodes` (growing for other queries, in the cache)
/// still grows once per query with no path, around that query's ends only, and never
/// past the hard cap.
#[test]
fn a_roadmap_at_its_limit_grows_around_a_query_s_ends_up_to_the_hard_cap() {
    let cell = wall_cell();
    let world = World::new(&cell).unwrap();
    let at_limit = QueryLimits { max_nodes: 12, grow_by: 12, ..limits() };
    assert_eq!((at_limit.local_growth(), at_limit.hard_cap()), (3, 15));
    // A 12-node roadmap with no path between the ends (the first seed that gives one).
    let mut map = (1..200)
        .map(|seed| Roadmap::build(&cell, &world, 0, &RoadmapParams::with_nodes(12, seed)).unwrap())
        .find(|m| m.query_fixed(&world, &start(), &goal(), [None, None], &at_limit).status == PlanStatus::NoPath)
        .expect("some 12-node roadmap has no path");
    // Farthest joint of each node from the nearer end, on average.
    let spread = |map: &Roadmap, from: usize| -> f64 {
        let d: Vec<f64> = map.nodes()[from..].iter().map(|q| (0..6).map(|j| (q[j] - start()[j]).abs().min((q[j] - goal()[j]).abs())).fold(0.0, f64::max)).collect();
        d.iter().sum::<f64>() / d.len() as f64
    };
    let built = spread(&map, 0);
    let r = map.query(&world, &start(), &goal(), [None, None], &at_limit);
    assert_eq!(r.stats.nodes_added, 3, "once, by the local growth: {r:?}");
    assert_eq!(map.node_count(), 15);
    // The added nodes lie around the ends, far closer than the uniform samples.
    assert!(spread(&map, 12) < 0.5 * built, "{} vs {built}", spread(&map, 12));
    // At the hard cap nothing more is added.
    let r = map.query(&world, &start(), &goal(), [None, None], &at_limit);
    assert_eq!((r.stats.nodes_added, map.node_count()), (0, 15), "{r:?}");
    // Below the limit, growth is as before: by `grow_by`, until a path appears.
    let growing = QueryLimits { max_nodes: 5000, grow_by: 200, ..limits() };
    let r = map.query(&world, &start(), &goal(), [None, None], &growing);
    assert_eq!(r.status, PlanStatus::Exact, "{r:?}");
}

/// A tiny undirected graph as adjacency lists.
struct Lists(Vec<Vec<(u32, f64)>>);

impl Graph for Lists {
    fn node_count(&self) -> usize {
        self.0.len()
    }
    fn for_each_edge<F: FnMut(u32, f64, bool)>(&self, u: u32, mut visit: F) {
        for &(v, c) in &self.0[u as usize] {
            visit(v, c, false);
        }
    }
}

fn dijkstra(g: &Lists, s: usize) -> Vec<f64> {
    let n = g.0.len();
    let mut d = vec![f64::INFINITY; n];
    let mut done = vec![false; n];
    d[s] = 0.0;
    while let Some(u) = (0..n).filter(|&u| !done[u] && d[u].is_finite()).min_by(|&a, &b| d[a].total_cmp(&d[b])) {
        done[u] = true;
        for &(v, c) in &g.0[u] {
            d[v as usize] = d[v as usize].min(d[u] + c);
        }
    }
    d
}

#[test]
fn astar_finds_the_shortest_path_on_a_hand_made_graph() {
    //   0 —1— 1 —1— 2 —1— 5
    //   |             |
    //   4 ——— 3 —— 1 —+      (0–4: 1, 4–3: 1, 3–2: 1, 0–3: 5, 1–5: 4)
    let edges = [(0, 1, 1.0), (1, 2, 1.0), (2, 5, 1.0), (0, 4, 1.0), (4, 3, 1.0), (3, 2, 1.0), (0, 3, 5.0), (1, 5, 4.0)];
    let mut g = Lists(vec![Vec::new(); 7]); // node 6: unreachable
    for &(a, b, c) in &edges {
        g.0[a].push((b as u32, c));
        g.0[b].push((a as u32, c));
    }
    let mut astar = AStar::new();
    let mut path = Vec::new();
    let d = dijkstra(&g, 0);
    for goal in 0..6u32 {
        // Zero heuristic (Dijkstra) and an admissible one (half the true distance).
        for h in [0.0, 0.5] {
            let cost = astar.search(&g, 0, goal, |v| h * dijkstra(&g, v as usize)[goal as usize], &mut path).unwrap();
            assert!((cost - d[goal as usize]).abs() < 1e-12, "goal {goal}: {cost} vs {}", d[goal as usize]);
            assert_eq!(path[0], 0);
            assert_eq!(*path.last().unwrap(), goal);
        }
    }
    astar.search(&g, 0, 5, |_| 0.0, &mut path).unwrap();
    assert_eq!(path, [0, 1, 2, 5]);
    assert_eq!(astar.search(&g, 0, 6, |_| 0.0, &mut path), None);
    assert!(path.is_empty());
}

#[test]
fn a_path_from_home_to_a_weld_target_uses_the_corridor_only_there() {
    let cell = Cell::load(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/cells/p1.cell.json")).unwrap();
    let world = World::new(&cell).unwrap();
    let robot = 0;
    let model = cell.robots[robot].model.clone();
    // The first target robot 0 reaches with a configuration clear of the part.
    let mut sols = Vec::new();
    let (target, q) = (0..cell.targets.len())
        .find_map(|t| {
            cell.target_poses_in_base(robot, t).find_map(|pose| {
                model.ik_tcp(&pose, &cell.robots[robot].tool, &mut sols);
                sols.iter().copied().find(|q| world.target_clear(robot, q, t)).map(|q| (t, q))
            })
        })
        .expect("a reachable target");
    assert!(!world.config_valid(robot, &q, None), "at the weld the tip touches the part");
    let home = cell.robots[robot].home;
    let mut map = Roadmap::build(&cell, &world, robot, &RoadmapParams::with_nodes(1500, 2)).unwrap();
    let res = map.query(&world, &home, &q, [None, Some(target)], &limits());
    assert_eq!(res.status, PlanStatus::Exact, "{res:?}");
    let path = res.path(&home, &q);
    let last = path.len() - 2;
    for (i, w) in path.windows(2).enumerate() {
        let exempt = [None, if i == last { Some(target) } else { None }];
        assert!(world.segment_valid(robot, &w[0], &w[1], exempt), "segment {i}");
    }
    // The approach chain: the gun backed off along its axis, every step clear; only the
    // step that leaves the weld has the target's corridor.
    let chain = map.departure(&world, &q, target);
    assert!(!chain.is_empty());
    let mut prev = q;
    for (k, c) in chain.iter().enumerate() {
        assert!(world.config_valid(robot, c, None));
        assert!(world.segment_valid(robot, &prev, c, [(k == 0).then_some(target), None]), "step {k}");
        prev = *c;
    }
    // Without the corridor the goal is in collision.
    assert_eq!(map.query(&world, &home, &q, [None, None], &limits()).status, PlanStatus::InvalidGoal);
}

#[test]
fn queries_on_many_threads_share_the_roadmap() {
    use rayon::prelude::*;
    let cell = wall_cell();
    let world = World::new(&cell).unwrap();
    let map = Roadmap::build(&cell, &world, 0, &RoadmapParams::with_nodes(2500, 11)).unwrap();
    let ends: Vec<(Joints, Joints)> = (0..8)
        .map(|k| {
            let s = f64::from(k) * 3.0;
            (joints_from_deg([-60.0 - s, 10.0, 0.0, 0.0, -30.0, 0.0]), joints_from_deg([60.0 + s, 10.0, s, 0.0, -30.0, 0.0]))
        })
        .collect();
    let l = limits();
    let results: Vec<_> = ends.par_iter().map(|(a, b)| map.query_fixed(&world, a, b, [None, None], &l)).collect();
    for ((a, b), r) in ends.iter().zip(&results) {
        if r.status == PlanStatus::Exact {
            for w in r.path(a, b).windows(2) {
                assert!(world.segment_valid(0, &w[0], &w[1], [None, None]));
            }
        } else {
            assert_eq!(r.status, PlanStatus::NoPath);
        }
    }
    assert!(results.iter().filter(|r| r.status.is_exact()).count() >= 6);
    assert_eq!(map.node_count(), 2500);
}

#[test]
fn the_planner_plans_in_parallel_and_grows_a_small_roadmap() {
    use rayon::prelude::*;
    let dir = tempfile::tempdir().unwrap();
    let cell = wall_cell();
    let world = World::new(&cell).unwrap();
    let limits = QueryLimits { max_nodes: 4000, grow_by: 300, ..limits() };
    let (planner, cached) = Planner::new(&cell, &world, &RoadmapParams::with_nodes(3, 1), limits.clone(), Some(dir.path())).unwrap();
    assert_eq!(cached, [false]);
    let results: Vec<_> = (0..4)
        .into_par_iter()
        .map(|k| {
            let s = f64::from(k) * 5.0;
            let (a, b) = (joints_from_deg([-60.0 - s, 10.0, 0.0, 0.0, -30.0, 0.0]), goal());
            (a, b, planner.plan(0, &a, &b, [None, None]))
        })
        .collect();
    for (a, b, r) in &results {
        assert_eq!(r.status, PlanStatus::Exact, "{r:?}");
        for w in r.path(a, b).windows(2) {
            assert!(world.segment_valid(0, &w[0], &w[1], [None, None]));
        }
    }
    assert!(planner.roadmap(0).unwrap().node_count() > 3, "the 3-node roadmap had to grow");
    assert_eq!(planner.plan(3, &start(), &goal(), [None, None]).status, PlanStatus::BadQuery);
    assert_eq!(planner.save_changed(dir.path()).unwrap().len(), 1);
    assert!(planner.save_changed(dir.path()).unwrap().is_empty());
    let grown = planner.into_roadmaps().remove(0);
    // The grown roadmap is what the cache gives back now.
    let (again, cached) = Roadmap::load_or_build(&cell, &world, 0, &RoadmapParams::with_nodes(3, 1), Some(dir.path())).unwrap();
    assert!(cached);
    assert_eq!(again.nodes(), grown.nodes());
    let via = results[0].2.clone().found().unwrap();
    assert_eq!(via.0, results[0].2.via);
}

#[test]
fn bench_prm_validates_every_edge_and_speaks_the_contract() {
    let cell = wall_cell();
    let r = bench_prm(&cell, "R1", 40, 1).unwrap();
    assert_eq!((r.robot.as_str(), r.nodes), ("R1", 40));
    assert!(r.edges >= 40 && r.valid_edges <= r.edges);
    assert!(r.collision_checks > 40 && r.seconds > 0.0 && r.checks_per_second > 0.0);
    assert!(r.segment_checks > 0 && r.segment_checks < r.collision_checks && r.config_checks_per_second > 0.0);
    assert!((r.build_seconds + r.validate_seconds - r.seconds).abs() < 1e-9);
    let json = serde_json::to_value(&r).unwrap();
    let mut keys: Vec<&str> = json.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        [
            "build_seconds",
            "checks_per_second",
            "collision_checks",
            "config_checks_per_second",
            "edges",
            "fixed_step_checks",
            "nodes",
            "robot",
            "seconds",
            "segment_checks",
            "valid_edges",
            "validate_seconds"
        ]
    );
    assert!(bench_prm(&cell, "R9", 40, 1).unwrap_err().contains("R1"));
    assert!(bench_prm(&cell, "R1", 0, 1).unwrap_err().contains("nodes"));
}

/// `cargo test --release --test suite plan::certification -- --ignored`: every edge of the
/// 7,000-node roadmaps of R1 in p3 and p4 (about 44,000 edges each) certified and
/// checked with the fixed-step rule: the same answer for every edge (about a minute).
#[test]
#[ignore]
fn certification_agrees_with_the_fixed_step_check_on_whole_roadmaps() {
    use rayon::prelude::*;
    for name in ["p3", "p4"] {
        let cell = Cell::load(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("assets/cells/{name}.cell.json"))).unwrap();
        let world = World::new(&cell).unwrap();
        let map = Roadmap::build(&cell, &world, 0, &RoadmapParams::with_nodes(7000, 1)).unwrap();
        let outcomes: Vec<(bool, bool)> = (0..map.edge_count())
            .into_par_iter()
            .map(|e| {
                let edge = map.edges()[e];
                let (a, b) = (&map.nodes()[edge.a as usize], &map.nodes()[edge.b as usize]);
                (world.segment_check(0, a, b, [None, None]).valid, world.segment_check_dense(0, a, b, [None, None]).valid)
            })
            .collect();
        let disagree: Vec<usize> = (0..outcomes.len()).filter(|&e| outcomes[e].0 != outcomes[e].1).collect();
        let valid = outcomes.iter().filter(|o| o.1).count();
        println!("{name}: {} edges, {valid} valid under the fixed-step rule, {} disagree", outcomes.len(), disagree.len());
        assert!(disagree.is_empty(), "{name}: {} of {} edges disagree: {:?}", disagree.len(), outcomes.len(), &disagree[..disagree.len().min(10)]);
    }
}

/// A roadmap reports while it is built (sampling, then connected), while its edges are
/// validated, when it is loaded from the cache, and when a planner's query grows it.
#[test]
fn roadmaps_report_their_growth() {
    use std::sync::mpsc;
    use takt::solve::plan::{RoadmapProgress, RoadmapStage};
    let cell = wall_cell();
    let world = World::new(&cell).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let (tx, rx) = mpsc::channel::<RoadmapProgress>();
    let (map, cached) = Roadmap::load_or_build_reporting(&cell, &world, 0, &RoadmapParams::with_nodes(200, 2), Some(dir.path()), Some(tx.clone())).unwrap();
    assert!(!cached);
    let built: Vec<RoadmapProgress> = rx.try_iter().collect();
    assert!(built.len() >= 3, "{built:?}");
    assert_eq!(built[0].stage, RoadmapStage::Sampling);
    assert_eq!((built[0].nodes, built[0].nodes_wanted), (0, 200));
    let sampling: Vec<&RoadmapProgress> = built.iter().filter(|p| p.stage == RoadmapStage::Sampling).collect();
    assert!(sampling.windows(2).all(|w| w[0].nodes <= w[1].nodes && w[1].nodes <= 200));
    let last = built.last().unwrap();
    assert_eq!((last.stage, last.robot, last.nodes, last.edges, last.edges_checked), (RoadmapStage::Connected, 0, 200, map.edge_count(), 0));
    assert!(built.windows(2).all(|w| w[0].elapsed <= w[1].elapsed));

    map.validate_all(&world);
    let checked: Vec<RoadmapProgress> = rx.try_iter().collect();
    assert!(!checked.is_empty() && checked.iter().all(|p| p.stage == RoadmapStage::Validating));
    let done = checked.last().unwrap();
    assert_eq!((done.edges_checked, done.edges_valid), (map.edge_count(), map.edges_in_state(EdgeState::Valid)));
    map.save(dir.path()).unwrap();

    // From the cache: one report, with the states it learnt.
    let (again, cached) = Roadmap::load_or_build_reporting(&cell, &world, 0, &RoadmapParams::with_nodes(200, 2), Some(dir.path()), Some(tx.clone())).unwrap();
    assert!(cached);
    let loaded: Vec<RoadmapProgress> = rx.try_iter().collect();
    assert_eq!(loaded.len(), 1);
    assert_eq!((loaded[0].stage, loaded[0].nodes, loaded[0].edges_checked), (RoadmapStage::Loaded, 200, again.edge_count()));

    // A planner whose 3-node roadmap must grow reports the growth and the checks.
    let limits = QueryLimits { max_nodes: 4000, grow_by: 300, ..limits() };
    let (planner, _) = Planner::new_reporting(&cell, &world, &RoadmapParams::with_nodes(3, 1), limits, None, Some(tx)).unwrap();
    rx.try_iter().for_each(drop);
    assert!(planner.plan(0, &start(), &goal(), [None, None]).status.is_exact());
    // Reports during queries come at most every 100 ms; `report` sends the state now.
    planner.report();
    let grown: Vec<RoadmapProgress> = rx.try_iter().collect();
    assert!(grown.iter().any(|p| p.stage == RoadmapStage::Connected && p.nodes > 3), "{grown:?}");
    let now = grown.last().unwrap();
    let map = planner.roadmap(0).unwrap();
    assert_eq!((now.stage, now.nodes, now.edges_checked), (RoadmapStage::Validating, map.node_count(), map.edge_count() - map.edges_in_state(EdgeState::Unknown)));
    assert!(now.edges_checked > 0);
}

#[test]
fn a_bounded_planner_gives_up_a_query_past_its_per_query_limit() {
    let cell = wall_cell();
    let world = World::new(&cell).unwrap();
    let limits = QueryLimits { max_nodes: 4000, grow_by: 300, ..limits() };
    // Three nodes: the path needs the roadmap to grow, which takes far longer than a
    // microsecond.
    let planner = Planner::from_roadmaps(&world, vec![Roadmap::build(&cell, &world, 0, &RoadmapParams::with_nodes(3, 1)).unwrap()], limits);
    let hurried = planner.bounded(None).each_within(1e-6);
    assert_eq!(hurried.plan(0, &start(), &goal(), [None, None]).status, PlanStatus::Timeout);
    // No per-query limit (a limit that is no number is none): the same query grows the
    // roadmap and finds its path.
    let patient = planner.bounded(None).each_within(f64::NAN);
    assert_eq!(patient.plan(0, &start(), &goal(), [None, None]).status, PlanStatus::Exact);
}

/// p4's W034 lies 830 mm in front of R5's base: R5 reaches it only folded back, and
/// cannot back the gun off along the approach axis (no IK 50 mm back). The departure
/// then leaves along a slightly tilted axis, and the weld is plannable from home.
#[test]
fn a_weld_the_arm_cannot_back_off_along_its_axis_is_left_along_a_tilted_one() {
    let cell = Cell::load(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/cells/p4.cell.json")).unwrap();
    let world = World::for_planning(&cell).unwrap();
    let (robot, target) = (cell.robot_index("R5").unwrap(), cell.target_index("W034").unwrap());
    let (model, tool) = (cell.robots[robot].model.clone(), cell.robots[robot].tool);
    // R5's configuration at W034 in a `takt check`-valid p4 solution.
    let q = joints_from_deg([0.0, -56.240_532_557, -58.132_667_057, 0.0, 1.892_134_500, 225.0]);
    assert!(world.config_valid(robot, &q, Some(target)), "the weld itself is clear with its corridor");
    let tcp = model.fk_tcp(&q, &tool);
    let mut sols = Vec::new();
    model.ik_tcp(&tcp.backed_off(0.05), &tool, &mut sols);
    assert!(sols.is_empty(), "50 mm back along the axis is out of reach");

    let map = Roadmap::build(&cell, &world, robot, &RoadmapParams::with_nodes(300, 3)).unwrap();
    let chain = map.departure(&world, &q, target);
    assert!(!chain.is_empty(), "a tilted departure");
    let mut prev = q;
    for (k, c) in chain.iter().enumerate() {
        assert!(world.config_valid(robot, c, None), "step {k} clear without the corridor");
        assert!(world.segment_valid(robot, &prev, c, [(k == 0).then_some(target), None]), "step {k}");
        prev = *c;
    }
    // The first step backs off ≥ 60 mm at most 10° off the approach axis.
    let off = model.fk_tcp(&chain[0], &tool).translation - tcp.translation;
    let back = -off.dot(tcp.z_axis());
    assert!(back >= 0.059, "{back}");
    assert!(off.cross(tcp.z_axis()).length() <= back * 10f64.to_radians().sin() + 1e-6);
}
