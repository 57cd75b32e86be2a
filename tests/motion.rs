//! The motion model against an independent computation, and the commands that show it:
//! `takt bench motion`, the robot file's jerk limits, `takt check`'s metric rule.

use std::path::Path;
use std::process::{Command, Output};
use takt::bench::topp;
use takt::cell::Cell;
use takt::geom::Joints;
use takt::motion::{Metric, MotionModel};
use takt::solution::Solution;

const CELL: &str = "tests/fixtures/cells/two_robots.cell.json";

fn takt(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_takt")).args(args).output().expect("run takt")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// For random segments and limits (the wrist quicker or slower to accelerate than the
/// arm, so different joints bind speed and acceleration), the default metric's time is
/// the optimum found by phase-plane integration, which shares no code with it.
#[test]
fn the_default_metric_is_the_time_optimal_straight_line_motion() {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand::rngs::StdRng::seed_from_u64(5);
    let mut worst = 0.0f64;
    for case in 0..300 {
        let v: Joints = std::array::from_fn(|_| rng.random_range(0.5..6.0));
        let a: Joints = std::array::from_fn(|j| v[j] * rng.random_range(0.3..10.0));
        let m = MotionModel::from_limits(Metric::default(), v, a, a.map(|x| 10.0 * x));
        let scale = [0.02, 0.5, 4.0][case % 3];
        let p: Joints = std::array::from_fn(|_| rng.random_range(-scale..scale));
        let q: Joints = std::array::from_fn(|_| rng.random_range(-scale..scale));
        let ours = m.time(&p, &q);
        let reference = topp::piece_time(&p, &q, &v, &a, 20_000);
        let rel = (ours - reference).abs() / reference;
        worst = worst.max(rel);
        assert!(rel < 1e-3, "case {case}: takt {ours} s, phase-plane {reference} s");
    }
    eprintln!("worst relative difference {worst:.2e}");
}

/// The paper's eq. (6) is a lower bound that ignores acceleration: on the built-in robot
/// the acceleration-true time of a typical weld-to-weld move is far longer.
#[test]
fn eq_6_underestimates_what_the_robot_needs() {
    let model = takt::robot::load_model("fanuc-r2000ic-165f", Path::new(".")).unwrap();
    let eq6 = MotionModel::new(Metric::MaxJointTime, &model);
    let real = MotionModel::new(Metric::Trapezoid, &model);
    let a = [0.0; 6];
    let b = [0.1, 0.05, -0.05, 0.2, 0.1, 0.3]; // a few degrees per joint
    let (t6, tr) = (eq6.time(&a, &b), real.time(&a, &b));
    assert!(tr > 2.0 * t6, "eq. (6) {t6} s vs acceleration-true {tr} s");
    assert!((tr - topp::piece_time(&a, &b, &model.max_velocities(), &model.max_accelerations(), 20_000)).abs() < 1e-3 * tr);
}

#[test]
fn built_in_robots_state_where_their_limits_come_from() {
    let o = takt(&["robots", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let list: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for m in list.as_array().unwrap() {
        let source = m["limits_source"].as_str().unwrap();
        assert!(source.contains("assumed"), "{}: {source}", m["name"]);
        let (acc, jerk) = (m["max_accel_deg_s2"].as_array().unwrap(), m["max_jerk_deg_s3"].as_array().unwrap());
        for (a, j) in acc.iter().zip(jerk) {
            assert!((j.as_f64().unwrap() - 10.0 * a.as_f64().unwrap()).abs() < 1e-6);
        }
    }
    let text = String::from_utf8_lossy(&takt(&["robots"]).stdout).into_owned();
    assert!(text.contains("jerk") && text.contains("assumed"), "{text}");
}

#[test]
fn a_robot_file_sets_jerk_limits_and_bad_ones_are_named() {
    let dir = tempfile::tempdir().unwrap();
    // The KUKA: primitives only, so the URDF stands alone in the temporary folder.
    let urdf = std::fs::read_to_string("assets/robots/kuka-kr6-r700-sixx.urdf").unwrap();
    std::fs::write(dir.path().join("arm.urdf"), urdf).unwrap();
    let write = |jerk: &str| {
        let p = dir.path().join("arm.robot.json");
        std::fs::write(&p, format!(r#"{{"format": "takt-robot/1", "urdf": "arm.urdf", "accel": [100, 100, 100, 100, 100, 100], "jerk": {jerk}}}"#)).unwrap();
        p
    };
    let p = write("[500, 500, 500, 500, 500, 500]");
    let model = takt::robot::load_model(p.to_str().unwrap(), Path::new(".")).unwrap();
    assert!((model.max_jerks()[0] - 500f64.to_radians()).abs() < 1e-12);
    assert!(model.limits_source.contains("not stated"), "{}", model.limits_source);
    let p = write("[500, 500, -1, 500, 500, 500]");
    let err = takt::robot::load_model(p.to_str().unwrap(), Path::new(".")).unwrap_err().to_string();
    assert!(err.contains("jerk[2]") && err.contains("deg/s³"), "{err}");
}

/// `takt bench motion` on a solution that `takt solve` wrote: takt's times are the
/// file's, and they agree with the independent reference.
#[test]
fn bench_motion_agrees_with_the_phase_plane_reference() {
    let dir = tempfile::tempdir().unwrap();
    let sol = dir.path().join("s.json");
    let o = takt(&["solve", CELL, "--no-plan", "--iterations", "300", "--threads", "1", "--out", sol.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let loaded = Solution::load(&sol).unwrap();
    assert_eq!(loaded.metric, Some(Metric::Trapezoid));
    for metric in [None, Some("s-curve"), Some("max-joint-time")] {
        let mut args = vec!["bench", "motion", CELL, sol.to_str().unwrap()];
        if let Some(m) = metric {
            args.extend(["--metric", m]);
        }
        let o = takt(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let (cycle, reference, file) = (j["cycle_time"].as_f64().unwrap(), j["reference_cycle_time"].as_f64().unwrap(), j["file_cycle_time"].as_f64().unwrap());
        match metric {
            None => {
                assert!((cycle - file).abs() < 1e-9, "the file's times are the model's");
                assert!((cycle / reference - 1.0).abs() < 1e-3, "{cycle} vs {reference}");
                let segs = j["robots"][0]["segments"].as_array().unwrap();
                assert!(!segs.is_empty() && segs[0]["joints_from"].as_array().unwrap().len() == 6);
            }
            Some("s-curve") => {
                assert!(cycle > reference, "jerk limits only add time");
                assert_eq!(j["reference_is_lower_bound"], true);
            }
            _ => assert!(cycle < reference, "eq. (6) is below the acceleration-true optimum"),
        }
    }
    let o = takt(&["bench", "motion", CELL, sol.to_str().unwrap(), "--metric", "warp"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--metric") && stderr(&o).contains("s-curve"), "{}", stderr(&o));
}

/// A solution whose times were computed under another metric than the cell's is
/// rejected by `takt check`, naming both.
#[test]
fn check_rejects_times_under_another_metric() {
    let dir = tempfile::tempdir().unwrap();
    let sol = dir.path().join("s.json");
    let o = takt(&["solve", CELL, "--no-plan", "--iterations", "200", "--threads", "1", "--out", sol.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut cell = Cell::load(CELL).unwrap();
    let s = Solution::load(&sol).unwrap();
    assert!(takt::check::check(&cell, &s).is_valid());
    cell.settings.metric = Metric::SCurve;
    let report = takt::check::check(&cell, &s);
    let errors: Vec<_> = report.all_errors().cloned().collect();
    assert!(errors.iter().any(|e| e.starts_with("metric:") && e.contains("trapezoid") && e.contains("s-curve")), "{errors:#?}");
}
