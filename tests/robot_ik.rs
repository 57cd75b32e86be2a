//! Inverse kinematics: completeness on random configurations and the shared OPW cases.

use crate::common;

use takt::geom::{joints_from_deg, Joints, Pose};
use takt::robot::catalog;

fn sample_joints(lower: &Joints, upper: &Joints, n: usize, seed: u64) -> Vec<Joints> {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    (0..n).map(|_| std::array::from_fn(|i| rng.random_range(lower[i]..upper[i]))).collect()
}

fn close(a: &Joints, b: &Joints, tol: f64) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
}

/// IK(FK(q)) contains q, and every solution reproduces the pose.
fn completeness(model_name: &str, n: usize) {
    let model = catalog::builtin(model_name).unwrap().unwrap();
    let mut sols = Vec::new();
    let mut singular = 0;
    for (k, q) in sample_joints(&model.lower_limits(), &model.upper_limits(), n, 7).iter().enumerate() {
        let pose = model.fk(q);
        model.ik(&pose, &mut sols);
        let near_singular = q[4].abs() <= 0.01;
        let tol = if near_singular { 1e-6 } else { 1e-9 };
        if near_singular {
            singular += 1;
        } else {
            assert!(sols.iter().any(|s| close(s, q, 1e-6)), "{model_name} case {k}: {q:?} not among {} solutions {sols:?}", sols.len());
        }
        for s in &sols {
            assert!(model.within_limits(s), "{model_name} case {k}: solution {s:?} outside limits");
            let got = model.fk(s);
            let (dt, dr) = (got.translation_distance(&pose), got.rotation_distance(&pose));
            assert!(dt <= tol && dr <= tol, "{model_name} case {k}: solution {s:?} misses the pose by {dt:e} m / {dr:e} rad");
        }
        // No duplicates.
        for (i, a) in sols.iter().enumerate() {
            for b in &sols[..i] {
                assert!(!close(a, b, 1e-9), "{model_name} case {k}: duplicate solution {a:?}");
            }
        }
    }
    eprintln!("{model_name}: {n} poses, {singular} within 0.01 rad of the wrist singularity");
}

#[test]
fn fanuc_ik_is_complete_on_10000_random_configurations() {
    completeness("fanuc-r2000ic-165f", 10_000);
}

#[test]
fn irb2400_ik_is_complete() {
    completeness("abb-irb2400-10", 3_000);
}

#[test]
fn kr6_ik_is_complete() {
    completeness("kuka-kr6-r700-sixx", 3_000);
}

#[test]
fn extra_turns_of_j4_and_j6_are_listed() {
    let model = catalog::builtin("fanuc-r2000ic-165f").unwrap().unwrap();
    let q = joints_from_deg([10.0, 10.0, 10.0, 100.0, 30.0, -100.0]);
    let mut sols = Vec::new();
    model.ik(&model.fk(&q), &mut sols);
    let d = |x: f64| x.to_radians();
    for (j4, j6) in [(100.0, -100.0), (100.0 - 360.0, -100.0), (100.0, 260.0), (-260.0, 260.0)] {
        let want = [q[0], q[1], q[2], d(j4), q[4], d(j6)];
        assert!(sols.iter().any(|s| close(s, &want, 1e-9)), "missing turn variant J4={j4} J6={j6}");
    }
}

#[test]
fn wrist_singular_poses_are_solved_without_nan() {
    let model = catalog::builtin("fanuc-r2000ic-165f").unwrap().unwrap();
    let mut sols = Vec::new();
    for q5 in [0.0, 1e-12, 1e-8, -1e-6, 0.005] {
        let q = [0.2, 0.1, 0.4, 0.3, q5, -0.5];
        let pose = model.fk(&q);
        model.ik(&pose, &mut sols);
        assert!(!sols.is_empty());
        for s in &sols {
            assert!(s.iter().all(|x| x.is_finite()));
            let got = model.fk(s);
            assert!(got.translation_distance(&pose) < 1e-6 && got.rotation_distance(&pose) < 1e-6);
        }
    }
}

#[test]
fn out_of_reach_gives_no_solution() {
    let mut sols = vec![[0.0; 6]];
    for model in catalog::all().unwrap() {
        let far = Pose::from_xyz_wpr([5000.0, 0.0, 1000.0], [180.0, 0.0, 0.0]);
        model.ik(&far, &mut sols);
        assert!(sols.is_empty(), "{}", model.name);
    }
}

/// Every listed solution of the shared cases that lies within our model's limits is found.
fn shared_cases(parameters: &str, model_name: &str) {
    let Some(shared) = common::shared() else { return };
    let doc = common::yaml(&shared.join("robots/ik_anchors/opw_cases_irb2400_kr6r700sixx.yaml"));
    let model = catalog::builtin(model_name).unwrap().unwrap();
    let (mut cases, mut checked) = (0, 0);
    let mut sols = Vec::new();
    for case in doc["cases"].as_sequence().unwrap() {
        if case["parameters"].as_str() != Some(parameters) {
            continue;
        }
        cases += 1;
        let pose = Pose::from_translation_quaternion(common::floats(&case["pose"]["translation"]).try_into().unwrap(), common::floats(&case["pose"]["quaternion"]).try_into().unwrap());
        model.ik(&pose, &mut sols);
        for listed in case["solutions"].as_sequence().unwrap() {
            let want = joints_from_deg(common::floats(listed).try_into().unwrap());
            if !model.within_limits(&want) {
                continue;
            }
            checked += 1;
            // The file prints degrees with six decimals.
            assert!(sols.iter().any(|s| close(s, &want, 1e-6)), "{parameters} case {:?}: listed solution {want:?} not found among {sols:?}", case["id"]);
        }
    }
    assert_eq!(cases, 1024);
    eprintln!("{parameters}: {checked} listed solutions within limits, all found");
    assert!(checked > 500);
}

#[test]
fn irb2400_shared_cases() {
    shared_cases("Irb2400_10", "abb-irb2400-10");
}

#[test]
fn kr6_shared_cases() {
    shared_cases("KukaKR6_R700_sixx", "kuka-kr6-r700-sixx");
}
