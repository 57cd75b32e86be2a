//! Loading URDFs with meshes, OPW extraction, and the errors for bad descriptions.

use crate::common;

use takt::robot::spec::RobotSpec;
use takt::robot::urdf::{load_urdf, UrdfOptions};
use takt::robot::{fit, load_model, RobotError, Shape};

const SHARED_URDFS: [(&str, &str); 3] =
    [("robots/fanuc_r2000ic_165f/r2000ic165f.urdf", "tool0"), ("robots/fanuc_r2000ic_165f/fanuc_official/r2000ic_165f.urdf", "fanuc_flange"), ("robots/abb_irb2400/irb2400.urdf", "tool0")];

#[test]
fn shared_urdfs_load_with_their_meshes() {
    let Some(shared) = common::shared() else { return };
    for (urdf, tip) in SHARED_URDFS {
        let chain = load_urdf(&shared.join(urdf), &UrdfOptions { tip: Some(tip.into()), load_meshes: true }).unwrap();
        assert_eq!(chain.links.last().unwrap().name, tip);
        let meshes: Vec<_> = chain.links.iter().flat_map(|l| l.visual.iter().chain(&l.collision)).collect();
        assert!(meshes.len() >= 14, "{urdf}: {} geometries", meshes.len());
        for g in meshes {
            let Shape::Mesh(m) = &g.shape else { panic!("{urdf}: expected meshes") };
            assert!(m.triangles.len() > 10);
            // Real arm links are between a few centimetres and a couple of metres.
            let (lo, hi) = m.bounds();
            let size = (0..3).map(|i| hi[i] - lo[i]).fold(0.0f32, f32::max);
            assert!(size > 0.01 && size < 3.0, "{urdf}: mesh of size {size} m");
        }
    }
}

#[test]
fn opw_parameters_are_extracted_from_shared_urdfs() {
    let Some(shared) = common::shared() else { return };
    // (file, tip, a1, a2, c1, c2, c3, c4) in metres.
    let expect = [
        (SHARED_URDFS[0], [0.312, -0.225, 0.670, 1.075, 1.280, 0.215]),
        (SHARED_URDFS[1], [0.312, -0.225, 0.670, 1.075, 1.280, 0.215]),
        (SHARED_URDFS[2], [0.100, -0.135, 0.615, 0.705, 0.755, 0.085]),
    ];
    for ((urdf, tip), [a1, a2, c1, c2, c3, c4]) in expect {
        let path = shared.join(urdf);
        let chain = load_urdf(&path, &UrdfOptions { tip: Some(tip.into()), load_meshes: false }).unwrap();
        let p = fit::fit_opw(&chain, &path).unwrap();
        for (got, want, name) in [(p.a1, a1, "a1"), (p.a2.abs(), -a2, "|a2|"), (p.c1, c1, "c1"), (p.c2, c2, "c2"), (p.c3, c3, "c3"), (p.c4, c4, "c4"), (p.b, 0.0, "b")] {
            assert!((got - want).abs() < 1e-9, "{urdf}: {name} = {got}, expected {want}");
        }
    }
}

#[test]
fn a_urdf_alone_is_a_usable_model() {
    let Some(shared) = common::shared() else { return };
    let dir = shared.join("robots/abb_irb2400");
    let model = load_model("irb2400.urdf", &dir).unwrap();
    let q = [0.3, 0.2, -0.1, 0.4, 0.5, 0.6];
    let mut sols = Vec::new();
    model.ik(&model.fk(&q), &mut sols);
    assert!(sols.iter().any(|s| s.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-9)));
    // Accelerations default to twice the speed per second.
    assert!((model.joints[0].max_acceleration - 2.0 * model.joints[0].max_velocity).abs() < 1e-12);
}

#[test]
fn robot_file_with_wrong_opw_is_rejected() {
    let Some(shared) = common::shared() else { return };
    let dir = tempfile::tempdir().unwrap();
    let urdf = shared.join("robots/abb_irb2400/irb2400.urdf");
    let json = format!(r#"{{ "format": "takt-robot/1", "urdf": "{}", "opw": {{ "a1": 100, "a2": -135, "c1": 615, "c2": 705, "c3": 755, "c4": 95 }} }}"#, urdf.display());
    std::fs::write(dir.path().join("arm.json"), json).unwrap();
    let err = load_model("arm.json", dir.path()).unwrap_err().to_string();
    assert!(err.contains("do not match the URDF chain"), "{err}");
}

#[test]
fn official_fanuc_urdf_needs_a_tip_and_says_so() {
    let Some(shared) = common::shared() else { return };
    let path = shared.join("robots/fanuc_r2000ic_165f/fanuc_official/r2000ic_165f.urdf");
    let err = load_urdf(&path, &UrdfOptions::default()).unwrap_err().to_string();
    assert!(err.contains("fanuc_flange") && err.contains("ee_link") && err.contains("tip"), "{err}");
}

fn write(dir: &std::path::Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn malformed_urdf_is_an_error_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "bad.urdf", "<robot name=\"x\"><link name=\"a\"></robot");
    let err = load_urdf(&p, &UrdfOptions::default()).unwrap_err();
    assert!(matches!(err, RobotError::Urdf { .. }), "{err}");
    assert!(err.to_string().contains("bad.urdf"), "{err}");
}

const TWO_LINK: &str = r#"<robot name="tiny">
  <link name="base_link"/>
  <link name="link_1"/>
  <joint name="joint_1" type="revolute"><parent link="base_link"/><child link="link_1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="0" velocity="1"/></joint>
</robot>"#;

#[test]
fn missing_mesh_is_an_error_naming_link_and_file() {
    // The real IRB 2400 URDF copied away from its meshes.
    let Some(shared) = common::shared() else { return };
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(shared.join("robots/abb_irb2400/irb2400.urdf")).unwrap();
    let p = write(dir.path(), "irb2400.urdf", &text);
    let err = load_urdf(&p, &UrdfOptions::default()).unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, RobotError::MissingMesh { .. }), "{msg}");
    assert!(msg.contains("link 'base_link'") && msg.contains("meshes/irb2400/visual/base_link.dae"), "{msg}");
    // Through the model loader (what `takt ik ROBOT` and cells use) it is the same error.
    let msg = load_model("irb2400.urdf", dir.path()).unwrap_err().to_string();
    assert!(msg.contains("not found"), "{msg}");
}

#[test]
fn a_chain_without_six_joints_is_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "tiny.urdf", TWO_LINK);
    let err = load_urdf(&p, &UrdfOptions { tip: Some("link_1".into()), load_meshes: true }).unwrap_err().to_string();
    assert!(err.contains("1 revolute joints") && err.contains("six"), "{err}");
}

#[test]
fn a_non_opw_chain_names_the_joint() {
    // The IRB 2400 with joint 3's axis tilted: no longer parallel to joint 2.
    let Some(shared) = common::shared() else { return };
    let text = std::fs::read_to_string(shared.join("robots/abb_irb2400/irb2400.urdf")).unwrap();
    let needle = "<origin rpy=\"0 0 0\" xyz=\"0 0 0.705\"/>";
    assert!(text.contains(needle));
    let tilted = text.replace(needle, "<origin rpy=\"0.2 0 0\" xyz=\"0 0 0.705\"/>");
    let dir = shared.join("robots/abb_irb2400");
    let spec = RobotSpec::for_urdf("irb2400.urdf");
    let err = spec.build_from_urdf_text(&tilted, &dir.join("tilted.urdf"), takt::robot::urdf::MeshFiles::Dir(&dir)).unwrap_err().to_string();
    assert!(err.contains("joint_3") && err.contains("OPW"), "{err}");
}

#[test]
fn unknown_model_lists_the_built_ins() {
    let err = load_model("fanuc-m20", std::path::Path::new(".")).unwrap_err().to_string();
    assert!(err.contains("fanuc-m20") && err.contains("fanuc-r2000ic-165f") && err.contains("kuka-kr6-r700-sixx"), "{err}");
}
