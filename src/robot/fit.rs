//! OPW parameters from a URDF chain, and the check that given parameters match it.
//!
//! Extraction reads the joint axes at the zero configuration, checks the OPW form
//! joint by joint (J1 vertical through the base origin, J2 horizontal, J3 parallel to
//! J2, J4 ⊥ J3, J4/J5/J6 meeting in one wrist centre, the flange on the J6 axis with
//! its z along it), measures the seven lengths, and then finds the offsets and signs
//! by solving OPW IK for the zero pose and probing each joint. The result is accepted
//! only if OPW FK equals the chain's FK on a set of random configurations.

use super::urdf::UrdfChain;
use super::{chain_fk, ChainStep, OpwParameters, OpwSolver, RobotError, RobotModel};
use crate::geom::{wrap_angle, Joints, Pose};
use glam::DVec3;
use std::f64::consts::PI;
use std::path::Path;

/// Geometric tolerance of the form checks (metres, and sines of angles).
const FORM_TOL: f64 = 1e-6;
/// FK agreement required between the OPW model and the chain (metres / radians).
const MATCH_TOL: f64 = 1e-7;

/// Deterministic configurations spread over the joint ranges, for agreement checks.
fn probe_configurations(lower: &Joints, upper: &Joints) -> Vec<Joints> {
    // A fixed low-discrepancy sequence, so results do not depend on a random seed.
    let mut out = Vec::with_capacity(48);
    for k in 1..=48u32 {
        out.push(std::array::from_fn(|i| {
            let phi = [0.618_033_988_7, 0.754_877_666_2, 0.569_840_290_9, 0.453_397_651_5, 0.380_277_569_1, 0.328_106_154_3][i];
            let f = (f64::from(k) * phi).fract();
            let (lo, hi) = (lower[i].max(-2.0 * PI), upper[i].min(2.0 * PI));
            lo + f * (hi - lo)
        }));
    }
    out
}

fn max_fk_difference(steps: &[ChainStep], opw: &OpwSolver, qs: &[Joints]) -> (f64, Joints) {
    let mut worst = (0.0, [0.0; 6]);
    for q in qs {
        let a = chain_fk(steps, q);
        let b = opw.forward(q);
        let d = a.translation_distance(&b).max(a.rotation_distance(&b));
        // A NaN difference counts as the worst.
        if d.is_nan() || d > worst.0 {
            worst = (d, *q);
        }
    }
    worst
}

/// Checks that a model's OPW parameters reproduce its chain's FK.
pub fn check_opw_matches_chain(model: &RobotModel, path: &Path) -> Result<(), RobotError> {
    let qs = probe_configurations(&model.lower_limits(), &model.upper_limits());
    let (d, q) = max_fk_difference(&model.steps, &model.opw, &qs);
    if d.is_nan() || d > MATCH_TOL {
        return Err(RobotError::RobotFile {
            path: path.to_path_buf(),
            message: format!(
                "the \"opw\" parameters do not match the URDF chain: at joints {:?} deg the flange poses differ by {:.3} mm / {:.4} deg",
                q.map(|x| (x.to_degrees() * 1e3).round() / 1e3),
                d * 1e3,
                d.to_degrees()
            ),
        });
    }
    Ok(())
}

struct Line {
    point: DVec3,
    dir: DVec3,
}

/// Closest points of two lines; `None` when parallel.
fn closest_points(a: &Line, b: &Line) -> Option<(DVec3, DVec3)> {
    let w = a.point - b.point;
    let (aa, bb, ab) = (a.dir.dot(a.dir), b.dir.dot(b.dir), a.dir.dot(b.dir));
    let den = aa * bb - ab * ab;
    if den.abs() < 1e-12 {
        return None;
    }
    let (d, e) = (a.dir.dot(w), b.dir.dot(w));
    let s = (ab * e - bb * d) / den;
    let t = (aa * e - ab * d) / den;
    Some((a.point + s * a.dir, b.point + t * b.dir))
}

fn line_distance(l: &Line, p: DVec3) -> f64 {
    (p - l.point).cross(l.dir).length()
}

/// Extracts OPW parameters from a six-revolute chain, or says which joint breaks the form.
pub fn fit_opw(chain: &UrdfChain, path: &Path) -> Result<OpwParameters, RobotError> {
    let joint_names: Vec<&str> = chain.joints.iter().map(|j| j.0.as_str()).collect();
    let not_opw = |j: usize, message: &str| RobotError::NotOpw { path: path.to_path_buf(), joint: joint_names[j].to_string(), message: message.to_string() };

    // Axis lines at q = 0.
    let mut frame = Pose::IDENTITY;
    let mut lines: Vec<Line> = Vec::new();
    for step in &chain.steps {
        frame = frame.mul(&step.origin);
        if let Some((_, axis)) = step.joint {
            lines.push(Line { point: frame.translation, dir: frame.rotation * axis });
        }
    }
    let tip = frame;
    let z = DVec3::Z;
    let [l1, l2, l3, l4, l5, l6] = &lines[..] else { unreachable!("six joints checked by the URDF reader") };
    if l1.dir.cross(z).length() > FORM_TOL {
        return Err(not_opw(0, "its axis is not the base z axis"));
    }
    if line_distance(l1, DVec3::ZERO) > FORM_TOL {
        return Err(not_opw(0, "its axis does not pass through the base origin"));
    }
    if l2.dir.dot(z).abs() > FORM_TOL {
        return Err(not_opw(1, "its axis is not horizontal at the zero configuration"));
    }
    if l3.dir.cross(l2.dir).length() > FORM_TOL {
        return Err(not_opw(2, "its axis is not parallel to joint 2's"));
    }
    if l4.dir.dot(l3.dir).abs() > FORM_TOL {
        return Err(not_opw(3, "its axis is not perpendicular to joint 3's"));
    }
    if l5.dir.dot(l4.dir).abs() > FORM_TOL {
        return Err(not_opw(4, "its axis is not perpendicular to joint 4's"));
    }
    let Some((c45, c54)) = closest_points(l4, l5) else { return Err(not_opw(4, "its axis is parallel to joint 4's")) };
    if (c45 - c54).length() > FORM_TOL {
        return Err(not_opw(4, "its axis does not meet joint 4's (no spherical wrist)"));
    }
    let centre = c45;
    if l6.dir.dot(l5.dir).abs() > FORM_TOL {
        return Err(not_opw(5, "its axis is not perpendicular to joint 5's"));
    }
    if line_distance(l6, centre) > FORM_TOL {
        return Err(not_opw(5, "its axis does not pass through the wrist centre of joints 4 and 5"));
    }
    if line_distance(l6, tip.translation) > FORM_TOL || tip.z_axis().cross(l6.dir).length() > FORM_TOL {
        return Err(not_opw(5, "the flange (tip link) is not on its axis with z along it"));
    }

    // Lengths in the arm plane: u horizontal ⊥ J2, lateral along J2, z up.
    let lat = l2.dir.normalize();
    let u = lat.cross(z).normalize();
    let (h2, v2) = (l2.point.dot(u), l2.point.z);
    let (h3, v3) = (l3.point.dot(u), l3.point.z);
    let c2 = (h3 - h2).hypot(v3 - v2);
    let d4 = DVec3::new(l4.dir.dot(u), 0.0, l4.dir.z).normalize();
    let (hc, vc) = (centre.dot(u), centre.z);
    let rel = DVec3::new(hc - h3, 0.0, vc - v3);
    let c3 = rel.dot(d4).abs();
    let a2 = (rel - rel.dot(d4) * d4).length();
    let b = centre.dot(lat);
    let c4 = (tip.translation - centre).length();
    let (a1, c1) = (h2, v2);
    if c2 < FORM_TOL {
        return Err(not_opw(2, "its axis coincides with joint 2's (no upper arm)"));
    }

    let chain_lower: Joints = std::array::from_fn(|i| chain.joints[i].1);
    let chain_upper: Joints = std::array::from_fn(|i| chain.joints[i].2);
    let probes = probe_configurations(&chain_lower, &chain_upper);
    let t0 = chain_fk(&chain.steps, &[0.0; 6]);
    let delta = 0.3;
    for sa1 in [1.0, -1.0] {
        for sa2 in [1.0, -1.0] {
            for sb in [1.0, -1.0] {
                let mut p = OpwParameters { a1: sa1 * a1.abs(), a2: sa2 * a2, b: sb * b, c1, c2, c3, c4, offsets: [0.0; 6], signs: [1.0; 6] };
                let raw = OpwSolver::new(p, [-PI; 6], [PI; 6]);
                let mut cands = [[0.0; 6]; 8];
                let n = raw.inverse_branches(&t0, &mut cands);
                'cand: for theta0 in &cands[..n] {
                    let mut signs = [1.0; 6];
                    for i in 0..6 {
                        let mut q = [0.0; 6];
                        q[i] = delta;
                        let want = chain_fk(&chain.steps, &q);
                        let ok = |s: f64| {
                            let mut th = *theta0;
                            th[i] += s * delta;
                            let got = raw.forward(&th);
                            got.translation_distance(&want) < MATCH_TOL && got.rotation_distance(&want) < MATCH_TOL
                        };
                        signs[i] = if ok(1.0) {
                            1.0
                        } else if ok(-1.0) {
                            -1.0
                        } else {
                            continue 'cand;
                        };
                    }
                    p.offsets = std::array::from_fn(|i| clean_angle(-theta0[i]));
                    p.signs = signs;
                    let solver = OpwSolver::new(p, chain_lower, chain_upper);
                    if max_fk_difference(&chain.steps, &solver, &probes).0 <= MATCH_TOL {
                        return Ok(p);
                    }
                }
            }
        }
    }
    Err(not_opw(5, "no OPW offsets and signs reproduce the chain's forward kinematics"))
}

/// Wraps to (−π, π] and snaps values within 1e-12 rad of a whole degree to it, so that
/// offsets such as −90° come out exact.
fn clean_angle(a: f64) -> f64 {
    let w = wrap_angle(a);
    let deg = w.to_degrees();
    if (deg - deg.round()).abs() < 1e-10 {
        deg.round().to_radians()
    } else {
        w
    }
}
