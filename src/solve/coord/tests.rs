use super::timeline::{simulate, Track};
use super::zones::{AcquireRule, Holds, Interval, Zone};
use super::*;
use crate::geom::{joints_from_deg, Joints};
use crate::motion::MotionModel;
use crate::solution::{RobotPath, SolverInfo};
use crate::solve::testing::facing_pair;
use rand::{RngExt, SeedableRng};

/// A solution of `cell` with the given joint paths (home to home), times from the
/// cell's metric, no zones.
pub(crate) fn solution_of(cell: &Cell, paths: &[Vec<Joints>]) -> Solution {
    let robots = paths
        .iter()
        .zip(&cell.robots)
        .map(|(qs, r)| {
            let mm = MotionModel::new(cell.settings.metric, &r.model);
            let last = qs.len().saturating_sub(1);
            let path: Vec<PathPoint> = qs
                .iter()
                .enumerate()
                .map(|(i, q)| {
                    let kind = if i == 0 || i == last { PointKind::Home } else { PointKind::Via };
                    PathPoint::new(kind, *q, if i == 0 { 0.0 } else { mm.time(&qs[i - 1], q) })
                })
                .collect();
            let motion = path.iter().map(|p| p.time_from_prev).sum();
            RobotPath { name: r.name.clone(), motion_time: motion, busy_time: motion, targets: Vec::new(), path }
        })
        .collect();
    let mut s = Solution {
        cell: cell.name.clone(),
        alpha: 1.0,
        beta: 1.0,
        objective: 0.0,
        cycle_time: 0.0,
        total_motion: 0.0,
        collision_free: true,
        metric: Some(cell.settings.metric),
        robots,
        interlocks: Vec::new(),
        solver: SolverInfo { name: "test".into(), seed: 0, seconds: 0.0, iterations: 0, roadmaps_from_cache: None, planned_segments: None },
    };
    refresh_figures(cell, &mut s);
    s
}

/// Walks each robot's acquire/release lists: `Err` on a release of a zone not held, a
/// zone acquired twice, a zone held at the end, or a cycle of hold → request edges (a
/// zone held while another is requested), found by peeling zones with no incoming
/// edge (Kahn), independent of `zones::find_cycle`.
pub(crate) fn deadlock_free(plan: &[Vec<(Vec<usize>, Vec<usize>)>], zones: usize) -> Result<(), String> {
    let mut edges: Vec<(usize, usize)> = Vec::new();
    for (r, points) in plan.iter().enumerate() {
        let mut held: Vec<usize> = Vec::new();
        for (p, (acq, rel)) in points.iter().enumerate() {
            for z in rel {
                let Some(k) = held.iter().position(|h| h == z) else { return Err(format!("robot {r} releases {z} at {p} without holding it")) };
                held.swap_remove(k);
            }
            for &q in acq {
                if held.contains(&q) {
                    return Err(format!("robot {r} acquires {q} at {p} a second time"));
                }
                edges.extend(held.iter().map(|&h| (h, q)));
            }
            held.extend(acq);
        }
        if !held.is_empty() {
            return Err(format!("robot {r} ends holding {held:?}"));
        }
    }
    let mut indegree = vec![0usize; zones];
    for &(_, q) in &edges {
        indegree[q] += 1;
    }
    let mut free: Vec<usize> = (0..zones).filter(|&z| indegree[z] == 0).collect();
    let mut peeled = 0;
    while let Some(z) = free.pop() {
        peeled += 1;
        for &(h, q) in &edges {
            if h == z {
                indegree[q] -= 1;
                if indegree[q] == 0 {
                    free.push(q);
                }
            }
        }
    }
    if peeled < zones {
        return Err(format!("the hold → request edges {edges:?} have a cycle"));
    }
    Ok(())
}

fn random_interval(rng: &mut rand::rngs::StdRng, n: usize) -> Interval {
    let s = rng.random_range(0..n - 1);
    (s, rng.random_range(s + 1..n))
}

#[test]
fn random_zone_layouts_never_deadlock_at_any_timing() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(5);
    for round in 0..300 {
        let robots = rng.random_range(2..5);
        let points: Vec<usize> = (0..robots).map(|_| rng.random_range(3..12)).collect();
        let zones: Vec<Zone> = (0..rng.random_range(1..8))
            .map(|_| {
                let a = rng.random_range(0..robots);
                let b = (a + rng.random_range(1..robots)) % robots;
                Zone { robots: [a, b], stretch: [random_interval(&mut rng, points[a]), random_interval(&mut rng, points[b])] }
            })
            .collect();
        let rule = if round % 2 == 0 { AcquireRule::Ordered } else { AcquireRule::Grouped };
        let mut holds = Holds::new(&zones, &points, rule);
        if round % 3 == 0 {
            // Acquisitions moved earlier at random (as the thorough choice does), kept
            // where the graph stays acyclic.
            for r in 0..holds.robots.len() {
                for i in 0..holds.robots[r].len() {
                    let mut cand = holds.clone();
                    cand.robots[r][i].acquire = rng.random_range(0..=cand.robots[r][i].start);
                    if cand.is_acyclic() {
                        holds = cand;
                    }
                }
            }
        }
        let plan = holds.schedule(&points);
        deadlock_free(&plan, zones.len()).unwrap_or_else(|e| panic!("round {round}: {e}"));
        // Every zone stretch is covered by what its robots hold.
        for (z, zone) in zones.iter().enumerate() {
            for k in 0..2 {
                let (s, e) = zone.stretch[k];
                let r = zone.robots[k];
                let acquired_at = (0..=s).rev().find(|&p| plan[r][p].0.contains(&z));
                assert!(acquired_at.is_some() && plan[r][e].1.contains(&z), "round {round}: zone {z} on robot {r} not held over {s}..{e}");
            }
        }
        // Random durations (any timing): the timeline never gets stuck and no zone is
        // held by two robots at once.
        for _ in 0..20 {
            let tracks: Vec<Track> = (0..robots)
                .map(|r| Track {
                    time_from_prev: (0..points[r]).map(|_| rng.random_range(0.0..1.0)).collect(),
                    process: (0..points[r]).map(|_| if rng.random_range(0..3) == 0 { rng.random_range(0.0..0.5) } else { 0.0 }).collect(),
                    acquire: plan[r].iter().map(|x| x.0.clone()).collect(),
                    release: plan[r].iter().map(|x| x.1.clone()).collect(),
                })
                .collect();
            let tl = simulate(&tracks, zones.len(), &[]).unwrap_or_else(|d| panic!("round {round}: deadlock {d:?}"));
            for (z, zone) in zones.iter().enumerate() {
                let held = |r: usize| {
                    let from = (0..points[r]).find(|&p| plan[r][p].0.contains(&z)).expect("acquired");
                    let to = (0..points[r]).find(|&p| plan[r][p].1.contains(&z)).expect("released");
                    let leave = tl.arrive[r][from] + tracks[r].process[from] + tl.waits[r][from];
                    (leave, tl.arrive[r][to])
                };
                let (a, b) = (held(zone.robots[0]), held(zone.robots[1]));
                assert!(a.1 <= b.0 + 1e-9 || b.1 <= a.0 + 1e-9, "round {round}: zone {z} held by both: {a:?} {b:?}");
            }
        }
    }
}

#[test]
fn a_cycle_of_hold_and_wait_is_rejected_and_deadlocks() {
    // Robot 0 holds zone 0 and then asks for zone 1; robot 1 the other way round.
    let plan = vec![vec![(vec![0], vec![]), (vec![1], vec![]), (vec![], vec![0, 1])], vec![(vec![1], vec![]), (vec![0], vec![]), (vec![], vec![0, 1])]];
    assert!(deadlock_free(&plan, 2).unwrap_err().contains("cycle"));
    // Both in the same order: holding while waiting, but no cycle.
    let ordered = vec![plan[0].clone(), plan[0].clone()];
    assert_eq!(deadlock_free(&ordered, 2), Ok(()));
    let tracks: Vec<Track> = plan
        .iter()
        .map(|p| Track { time_from_prev: vec![0.0, 1.0, 1.0], process: vec![0.0; 3], acquire: p.iter().map(|x| x.0.clone()).collect(), release: p.iter().map(|x| x.1.clone()).collect() })
        .collect();
    assert_eq!(simulate(&tracks, 2, &[]).unwrap_err().waiting, vec![(0, 1), (1, 1)]);
}

#[test]
fn the_later_request_waits_for_the_release() {
    let track = |t: f64| Track { time_from_prev: vec![0.0, t, 1.0, 1.0], process: vec![0.0; 4], acquire: vec![vec![], vec![0], vec![], vec![]], release: vec![vec![], vec![], vec![], vec![0]] };
    let tl = simulate(&[track(1.0), track(1.5)], 1, &[]).unwrap();
    // Robot 0 requests at 1.0, holds until 3.0; robot 1 requests at 1.5, waits 1.5 s.
    assert_eq!(tl.waits[0], vec![0.0; 4]);
    assert!((tl.waits[1][1] - 1.5).abs() < 1e-12, "{:?}", tl.waits);
    assert!((tl.finish[1] - 5.0).abs() < 1e-12);
}

fn meet() -> Joints {
    [0.0; 6]
}

#[test]
fn two_robots_reaching_into_one_spot_get_a_zone_and_a_wait() {
    let cell = facing_pair(4500.0);
    let world = World::new(&cell).unwrap();
    let home = cell.robots[0].home;
    assert!(world.robot_robot_valid(0, &home, 1, &home));
    let paths = vec![vec![home, meet(), home], vec![home, meet(), home]];
    let mut off = solution_of(&cell, &paths);
    let rep = coordinate(&cell, &world, &mut off, Coordination::Off).unwrap();
    assert!(rep.conflicts > 0 && !off.collision_free && off.interlocks.is_empty());

    let mut sol = solution_of(&cell, &paths);
    let before = sol.cycle_time;
    let rep = coordinate(&cell, &world, &mut sol, Coordination::Post).unwrap();
    assert!(rep.unresolved.is_empty(), "{:?}", rep.unresolved);
    assert_eq!(rep.zones, 1);
    assert!(sol.collision_free);
    assert_eq!(sol.interlocks, vec![Interlock { zone: "Z1".into(), robots: vec!["R1".into(), "R2".into()] }]);
    assert_eq!(sol.robots[0].path[0].acquire, vec!["Z1".to_string()]);
    assert_eq!(sol.robots[0].path[2].release, vec!["Z1".to_string()]);
    // R1 goes first (ties by robot index); R2 waits its whole round trip at home.
    assert_eq!(sol.robots[0].path[0].wait, 0.0);
    assert!((sol.robots[1].path[0].wait - sol.robots[0].motion_time).abs() < 1e-9);
    assert!((sol.cycle_time - 2.0 * before).abs() < 1e-9 && (rep.total_wait - before).abs() < 1e-9);
    // The independent check agrees.
    let report = crate::check::check(&cell, &sol);
    assert!(report.is_valid(), "{:?}", report.errors);
    let report = crate::check::check(&cell, &off);
    assert!(report.errors.iter().any(|e| e.contains("R1") && e.contains("R2") && e.contains("interfere")), "{:?}", report.errors);
}

#[test]
fn a_neighbour_at_home_in_the_way_is_unresolved() {
    let cell = facing_pair(4500.0);
    let world = World::new(&cell).unwrap();
    let home = cell.robots[1].home;
    // A configuration of R1 that hits R2 standing at home (fixed-seed search).
    let mut rng = rand::rngs::StdRng::seed_from_u64(3);
    let hit = (0..20000)
        .map(|_| joints_from_deg(std::array::from_fn(|j| if j < 3 { rng.random_range(-60.0..60.0) } else { rng.random_range(-120.0..120.0) })))
        .find(|q| !world.robot_robot_valid(0, q, 1, &home) && world.config_valid(0, q, None))
        .expect("R1 reaches R2's home");
    let mut sol = solution_of(&cell, &[vec![cell.robots[0].home, hit, cell.robots[0].home], vec![home]]);
    let rep = coordinate(&cell, &world, &mut sol, Coordination::Post).unwrap();
    assert!(!rep.unresolved.is_empty() && !sol.collision_free);
    assert!(rep.unresolved.iter().any(|l| l.contains("robot R1 at path[1]") && l.contains("robot R2 at path[0] (home)")), "{:?}", rep.unresolved);
}

#[test]
fn ties_follow_the_rank() {
    let track = || Track { time_from_prev: vec![0.0, 1.0, 1.0], process: vec![0.0; 3], acquire: vec![vec![0], vec![], vec![]], release: vec![vec![], vec![], vec![0]] };
    let tl = simulate(&[track(), track()], 1, &[1, 0]).unwrap();
    assert_eq!(tl.waits[0][0], 2.0, "robot 1 ranks first");
    assert_eq!(tl.waits[1][0], 0.0);
}

#[test]
fn aware_gives_the_longer_robot_the_tie() {
    let cell = facing_pair(4500.0);
    let world = World::new(&cell).unwrap();
    let home = cell.robots[0].home;
    let far = joints_from_deg([0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let aside = joints_from_deg([80.0, 0.0, 0.0, 0.0, -90.0, 0.0]);
    // R2 has more to do after the shared spot: it should go first.
    let paths = vec![vec![home, far, home], vec![home, far, home, aside, home]];
    let mut post = solution_of(&cell, &paths);
    coordinate(&cell, &world, &mut post, Coordination::Post).unwrap();
    let mut aware = solution_of(&cell, &paths);
    coordinate(&cell, &world, &mut aware, Coordination::Aware).unwrap();
    assert!(aware.cycle_time < post.cycle_time - 1e-6, "aware {} post {}", aware.cycle_time, post.cycle_time);
    assert!(crate::check::check(&cell, &aware).is_valid());
}

#[test]
fn the_memo_answers_as_the_queries_do_in_either_direction() {
    let cell = facing_pair(4200.0);
    let world = World::new(&cell).unwrap();
    let m = world.safety_margin();
    let mut rng = rand::rngs::StdRng::seed_from_u64(21);
    let mut rand_path =
        |n: usize| -> Vec<Joints> { (0..n).map(|_| joints_from_deg(std::array::from_fn(|j| if j < 3 { rng.random_range(-50.0..50.0) } else { rng.random_range(-90.0..90.0) }))).collect() };
    let (pa, pb) = (rand_path(6), rand_path(5));
    let va = conflicts::PathView { robot: 0, points: &pa };
    let vb = conflicts::PathView { robot: 1, points: &pb };
    let plain = conflicts::conflicts(&world, va, vb, m);
    assert!(!plain.is_empty(), "the sample should conflict somewhere");
    let memo = ConflictMemo::new();
    assert_eq!(conflicts::conflicts_memo(&world, va, vb, m, Some(&memo)), plain);
    let filled = memo.len();
    assert!(filled > 0);
    assert_eq!(conflicts::conflicts_memo(&world, va, vb, m, Some(&memo)), plain, "answered from the memo");
    assert_eq!(memo.len(), filled, "nothing new to ask");
    // The same path backwards: the same queries (segments are keyed without direction),
    // the conflicts mirrored.
    let back: Vec<Joints> = pa.iter().rev().copied().collect();
    let vr = conflicts::PathView { robot: 0, points: &back };
    let n = va.elements() - 1;
    let mut mirrored: Vec<(usize, usize)> = plain.iter().map(|&(x, y)| (n - x, y)).collect();
    mirrored.sort_unstable();
    assert_eq!(conflicts::conflicts_memo(&world, vr, vb, m, Some(&memo)), mirrored);
    assert_eq!(memo.len(), filled);
}
