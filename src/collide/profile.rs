//! Ignored profiling tests of the hot path, kept here rather than in `benches/` because
//! they read crate-private call counters and shapes (`cargo test --release --lib
//! collide::profile -- --ignored --nocapture`; `callgrind_random` is meant for
//! `valgrind --tool=callgrind`, with `CG_N` configurations, `CG_NEAR` for
//! configurations near the body).

use crate::cell::Cell;
use crate::collide::config::{FirstHit, TipPlaced};
use crate::collide::world::Placement;
use crate::collide::World;
use crate::geom::Joints;
use rand::{RngExt, SeedableRng};
use std::time::Instant;

#[test]
#[ignore]
fn profile_phases() {
    let cell = Cell::load(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/cells/p4.cell.json")).unwrap();
    let world = World::new(&cell).unwrap();
    let r = &world.robots[0];
    let (lo, hi) = (r.model.lower_limits(), r.model.upper_limits());
    let mut rng = rand::rngs::StdRng::seed_from_u64(1);
    let qs: Vec<Joints> = (0..100_000).map(|_| std::array::from_fn(|j| rng.random_range(lo[j]..hi[j]))).collect();
    let mut p = Placement::default();
    let mut poses = vec![crate::geom::Pose::IDENTITY; r.model.links.len()];
    let calls = |c: &std::sync::atomic::AtomicU64, f: &mut dyn FnMut()| {
        let c0 = c.load(std::sync::atomic::Ordering::Relaxed);
        f();
        (c.load(std::sync::atomic::Ordering::Relaxed) - c0) as f64 / qs.len() as f64
    };
    let (ex, ph) = (&crate::collide::narrow::EXACT_CALLS, &crate::collide::narrow::PHASE_CALLS);
    let po = calls(ph, &mut || {
        for q in &qs {
            p.place(r, q);
            let mut s = FirstHit::default();
            world.check_obstacles(r, &p, &TipPlaced::WHOLE, &mut s);
        }
    });
    let ps = calls(ph, &mut || {
        for q in &qs {
            p.place(r, q);
            let mut s = FirstHit::default();
            world.check_self(r, &p, &mut s);
        }
    });
    let eo = calls(ex, &mut || {
        for q in &qs {
            p.place(r, q);
            let mut s = FirstHit::default();
            world.check_obstacles(r, &p, &TipPlaced::WHOLE, &mut s);
        }
    });
    let es = calls(ex, &mut || {
        for q in &qs {
            p.place(r, q);
            let mut s = FirstHit::default();
            world.check_self(r, &p, &mut s);
        }
    });
    println!("per check: pair phases obstacles {po:.2} self {ps:.2}; parry calls obstacles {eo:.3} self {es:.3}");
    let mut best = [f64::MAX; 5];
    for _ in 0..7 {
        let time = |f: &mut dyn FnMut()| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64() * 1e9 / qs.len() as f64
        };
        let v = [
            time(&mut || {
                for q in &qs {
                    r.model.fk_links(q, &mut poses);
                    std::hint::black_box(&poses);
                }
            }),
            time(&mut || {
                for q in &qs {
                    p.place(r, q);
                    std::hint::black_box(&p);
                }
            }),
            time(&mut || {
                for q in &qs {
                    p.place(r, q);
                    let mut s = FirstHit::default();
                    world.check_obstacles(r, &p, &TipPlaced::WHOLE, &mut s);
                    std::hint::black_box(s.found);
                }
            }),
            time(&mut || {
                for q in &qs {
                    p.place(r, q);
                    let mut s = FirstHit::default();
                    world.check_self(r, &p, &mut s);
                    std::hint::black_box(s.found);
                }
            }),
            time(&mut || {
                for q in &qs {
                    std::hint::black_box(world.config_valid(0, q, None));
                }
            }),
        ];
        for (b, x) in best.iter_mut().zip(v) {
            *b = b.min(x);
        }
    }
    println!("min ns: fk {:.0}, place {:.0}, place+obstacles {:.0}, place+self {:.0}, config_valid {:.0}", best[0], best[1], best[2], best[3], best[4]);
}

#[test]
#[ignore]
fn callgrind_random() {
    let cell = Cell::load(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/cells/p4.cell.json")).unwrap();
    let world = World::new(&cell).unwrap();
    let r = &world.robots[0];
    let (lo, hi) = (r.model.lower_limits(), r.model.upper_limits());
    let mut rng = rand::rngs::StdRng::seed_from_u64(1);
    let n: usize = std::env::var("CG_N").ok().and_then(|v| v.parse().ok()).unwrap_or(20_000);
    let mut qs: Vec<Joints> = (0..n).map(|_| std::array::from_fn(|j| rng.random_range(lo[j]..hi[j]))).collect();
    if std::env::var("CG_NEAR").is_ok() {
        let mut seeds = Vec::new();
        let mut sols = Vec::new();
        for t in 0..cell.targets.len() {
            for pose in cell.target_poses_in_base(0, t) {
                r.model.ik_tcp(&pose, &cell.robots[0].tool, &mut sols);
                seeds.extend(sols.iter().copied());
            }
        }
        qs = (0..n)
            .map(|k| {
                let q = seeds[k % seeds.len()];
                std::array::from_fn(|j| q[j] + rng.random_range(-0.05..0.05))
            })
            .collect();
    }
    let mut valid = 0;
    for q in &qs {
        valid += callgrind_check(&world, q) as usize;
    }
    println!("{valid} valid");
}

#[inline(never)]
fn callgrind_check(world: &World, q: &Joints) -> bool {
    world.config_valid(0, q, None)
}

/// parry's cost for a box–cylinder pair against the built-in GJK test.
#[test]
#[ignore]
fn pair_test_cost() {
    use crate::collide::bounds::Obb;
    use crate::collide::gjk::{self, Core, Prim};
    use crate::collide::narrow::within;
    use glam::{Mat3, Quat, Vec3};
    use parry3d::math::Pose as PPose;
    use parry3d::shape::{Cuboid, Cylinder};
    let (bh, (r, hl)) = (Vec3::new(0.155, 0.18, 0.6), (0.145f32, 0.55f32));
    let (b, c) = (Cuboid::new(bh), Cylinder::new(hl, r));
    let pb = PPose::from_translation(Vec3::ZERO);
    let ob = Obb { center: Vec3::ZERO, axes: Mat3::IDENTITY, half: bh };
    let (prim_b, prim_c) = (Prim { core: Core::Box, radius: 0.0 }, Prim { core: Core::Cylinder { axis: 1, radius: r, half_len: hl }, radius: 0.0 });
    let n = 200_000;
    for (name, z) in [("hit", 0.74), ("near", 0.76), ("far", 0.9)] {
        let q = Quat::from_rotation_z(1.5707964) * Quat::from_rotation_x(0.1);
        let pc = PPose::from_parts(Vec3::new(0.3, 0.0, z), q);
        let oc = Obb { center: pc.translation, axes: Mat3::from_quat(q), half: Vec3::new(r, hl, r) };
        let time = |f: &mut dyn FnMut(usize) -> bool| {
            let t = Instant::now();
            let k = (0..n).filter(|&i| f(i)).count();
            (t.elapsed().as_secs_f64() * 1e9 / n as f64, k)
        };
        let shift = |i: usize| Vec3::new((i % 7) as f32 * 1e-4, 0.0, 0.0);
        let parry0 = time(&mut |i| within(&pb, &b, &PPose::from_parts(pc.translation + shift(i), q), &c, 0.0));
        let parry5 = time(&mut |i| within(&pb, &b, &PPose::from_parts(pc.translation + shift(i), q), &c, 0.05));
        let it0 = gjk::ITERATIONS.load(std::sync::atomic::Ordering::Relaxed);
        let gjk0 = time(&mut |i| gjk::within(&prim_b, &ob, &prim_c, &Obb { center: oc.center + shift(i), ..oc }, 0.0) == gjk::Verdict::Hit);
        let it1 = gjk::ITERATIONS.load(std::sync::atomic::Ordering::Relaxed);
        println!("{name}: {:.1} GJK iterations per test without margin; verdict {:?}", (it1 - it0) as f64 / n as f64, gjk::within(&prim_b, &ob, &prim_c, &oc, 0.0));
        let gjk5 = time(&mut |i| gjk::within(&prim_b, &ob, &prim_c, &Obb { center: oc.center + shift(i), ..oc }, 0.05) == gjk::Verdict::Hit);
        println!("{name}: parry {:.0} ns / {:.0} ns with a 50 mm margin; built-in GJK {:.0} / {:.0} ns ({} {} {} {} hits)", parry0.0, parry5.0, gjk0.0, gjk5.0, parry0.1, parry5.1, gjk0.1, gjk5.1);
    }
}
