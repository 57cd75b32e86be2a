//! Forward kinematics of the built-in models against the shared anchors and URDFs.

use crate::common;

use glam::DVec3;
use takt::geom::{joints_from_deg, Joints, Pose};
use takt::robot::urdf::{load_urdf, UrdfOptions};
use takt::robot::{catalog, chain_fk};

fn assert_pose_close(a: &Pose, b: &Pose, tol: f64, what: &str) {
    let dt = a.translation_distance(b);
    let dr = a.rotation_distance(b);
    assert!(dt <= tol && dr <= tol, "{what}: translation differs by {dt:e} m, rotation by {dr:e} rad");
}

/// Deterministic joint vectors within the limits of a model.
fn sample_joints(lower: &Joints, upper: &Joints, n: usize) -> Vec<Joints> {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand::rngs::StdRng::seed_from_u64(11);
    (0..n).map(|_| std::array::from_fn(|i| rng.random_range(lower[i]..upper[i]))).collect()
}

#[test]
fn fanuc_matches_fk_anchors() {
    let Some(shared) = common::shared() else { return };
    let doc = common::yaml(&shared.join("robots/fanuc_r2000ic_165f/fk_anchors_r2000ic165f.yaml"));
    let model = catalog::builtin("fanuc-r2000ic-165f").unwrap().unwrap();
    let cases = doc["cases"].as_sequence().unwrap();
    assert!(cases.len() >= 16);
    for case in cases {
        let q: [f64; 6] = common::floats(&case["joints_deg"]).try_into().unwrap();
        let t: [f64; 3] = common::floats(&case["translation"]).try_into().unwrap();
        let r: [f64; 4] = common::floats(&case["quaternion_xyzw"]).try_into().unwrap();
        let want = Pose::from_translation_quaternion(t, r);
        let q = joints_from_deg(q);
        assert_pose_close(&model.fk(&q), &want, 1e-9, &format!("chain FK, case {:?}", case["id"]));
        assert_pose_close(&model.opw.forward(&q), &want, 1e-9, &format!("OPW FK, case {:?}", case["id"]));
    }
}

fn compare_with_shared_urdf(builtin: &str, urdf: &str, tip: &str) {
    let Some(shared) = common::shared() else { return };
    let model = catalog::builtin(builtin).unwrap().unwrap();
    let chain = load_urdf(&shared.join(urdf), &UrdfOptions { tip: Some(tip.into()), load_meshes: false }).unwrap();
    // Sample within the union of both descriptions' limits (the shared URDFs differ a little).
    for q in sample_joints(&model.lower_limits(), &model.upper_limits(), 500) {
        let want = chain_fk(&chain.steps, &q);
        assert_pose_close(&model.fk(&q), &want, 1e-9, &format!("{builtin} chain vs {urdf} at {q:?}"));
        assert_pose_close(&model.opw.forward(&q), &want, 1e-9, &format!("{builtin} OPW vs {urdf} at {q:?}"));
    }
}

#[test]
fn fanuc_matches_ros_industrial_urdf() {
    compare_with_shared_urdf("fanuc-r2000ic-165f", "robots/fanuc_r2000ic_165f/r2000ic165f.urdf", "tool0");
}

#[test]
fn fanuc_matches_fanuc_official_urdf() {
    compare_with_shared_urdf("fanuc-r2000ic-165f", "robots/fanuc_r2000ic_165f/fanuc_official/r2000ic_165f.urdf", "fanuc_flange");
}

#[test]
fn irb2400_matches_ros_industrial_urdf() {
    compare_with_shared_urdf("abb-irb2400-10", "robots/abb_irb2400/irb2400.urdf", "tool0");
}

#[test]
fn kr6_matches_ik_anchor_poses() {
    let Some(shared) = common::shared() else { return };
    let doc = common::yaml(&shared.join("robots/ik_anchors/opw_cases_irb2400_kr6r700sixx.yaml"));
    let model = catalog::builtin("kuka-kr6-r700-sixx").unwrap().unwrap();
    let mut n = 0;
    for case in doc["cases"].as_sequence().unwrap() {
        if case["parameters"].as_str() != Some("KukaKR6_R700_sixx") {
            continue;
        }
        let q = joints_from_deg(common::floats(&case["joints"]).try_into().unwrap());
        let want = Pose::from_translation_quaternion(common::floats(&case["pose"]["translation"]).try_into().unwrap(), common::floats(&case["pose"]["quaternion"]).try_into().unwrap());
        // The anchors are printed to ~1e-16 relative; 1e-9 holds comfortably.
        assert_pose_close(&model.fk(&q), &want, 1e-9, &format!("KR6 chain FK, case {:?}", case["id"]));
        n += 1;
    }
    assert_eq!(n, 1024);
}

#[test]
fn link_frames_end_at_the_flange() {
    for model in catalog::all().unwrap() {
        let q = [0.1, -0.2, 0.3, -0.4, 0.5, -0.6];
        let frames = model.link_frames(&q);
        assert_eq!(frames.len(), model.links.len());
        assert_pose_close(frames.last().unwrap(), &model.fk(&q), 1e-12, &model.name);
        // The base link sits at the origin; the turret is on the J1 axis.
        assert_eq!(frames[0], Pose::IDENTITY);
        let turret = frames[1].translation;
        assert!(DVec3::new(turret.x, turret.y, 0.0).length() < 1e-12, "{}", model.name);
    }
}

#[test]
fn tcp_is_flange_times_tool() {
    let model = catalog::builtin("fanuc-r2000ic-165f").unwrap().unwrap();
    let tool = Pose::from_xyz_wpr([0.0, 0.0, 350.0], [0.0, 0.0, 0.0]);
    let q = [0.0; 6];
    let tcp = model.fk_tcp(&q, &tool);
    // At zero the flange z axis points along +x: the TCP is 350 mm further out.
    assert!((tcp.translation - DVec3::new(1.807 + 0.350, 0.0, 1.970)).length() < 1e-12);
}
