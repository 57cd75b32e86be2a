//! `takt ik`, `takt fk`, `takt robots`.

use super::{out, parse, CliError};
use crate::geom::{joints_from_deg, joints_to_deg, Pose};
use crate::robot::{catalog, load_model, RobotModel};
use serde_json::json;
use std::path::Path;
use std::sync::Arc;

fn model(name: &str) -> Result<Arc<RobotModel>, CliError> {
    Ok(load_model(name, Path::new("."))?)
}

/// Rounds for display and JSON: 1e-9 mm / deg is far below any meaning and hides
/// rounding noise such as -0.000000000001.
fn tidy(x: f64) -> f64 {
    let r = (x * 1e9).round() / 1e9;
    if r == 0.0 {
        0.0
    } else {
        r
    }
}

fn xyzwpr(p: &Pose) -> [f64; 6] {
    let (xyz, wpr) = p.to_xyz_wpr();
    [xyz[0], xyz[1], xyz[2], wpr[0], wpr[1], wpr[2]].map(tidy)
}

fn row(v: &[f64; 6], decimals: usize) -> String {
    v.iter().map(|x| format!("{:>10.*}", decimals, x)).collect::<Vec<_>>().join(" ")
}

/// `takt ik ROBOT --pose … [--tool …] [--json]`.
pub fn ik(robot: &str, pose: &str, tool: Option<&str>, json: bool) -> Result<(), CliError> {
    let model = model(robot)?;
    let target = parse::pose(pose, "--pose")?;
    let tool_pose = tool.map(|t| parse::pose(t, "--tool")).transpose()?.unwrap_or(Pose::IDENTITY);
    let mut sols = Vec::new();
    model.ik_tcp(&target, &tool_pose, &mut sols);
    let deg: Vec<[f64; 6]> = sols.iter().map(|s| joints_to_deg(s).map(tidy)).collect();
    if json {
        out(&json!({ "robot": model.name, "pose": xyzwpr(&target), "solutions": deg }).to_string());
        return Ok(());
    }
    let names: Vec<&str> = model.joints.iter().map(|j| j.name.as_str()).collect();
    out(&format!("{} ({}): {} solution{} within the joint limits", model.display_name, model.name, deg.len(), if deg.len() == 1 { "" } else { "s" }));
    if !deg.is_empty() {
        out(&names.iter().map(|n| format!("{n:>10}")).collect::<Vec<_>>().join(" "));
        for d in &deg {
            out(&row(d, 4));
        }
    }
    Ok(())
}

/// `takt fk ROBOT --joints … [--tool …] [--json]`.
pub fn fk(robot: &str, joints: &str, tool: Option<&str>, json: bool) -> Result<(), CliError> {
    let model = model(robot)?;
    let deg: [f64; 6] = parse::numbers(joints, "--joints", "J1,..,J6 (deg)")?;
    let q = joints_from_deg(deg);
    if let Some((i, v)) = model.limit_violation(&q) {
        let j = &model.joints[i];
        eprintln!("warning: {} = {:.3}° is outside its limits [{:.3}°, {:.3}°]", j.name, v.to_degrees(), j.lower.to_degrees(), j.upper.to_degrees());
    }
    let tool_pose = tool.map(|t| parse::pose(t, "--tool")).transpose()?.unwrap_or(Pose::IDENTITY);
    let pose = xyzwpr(&model.fk_tcp(&q, &tool_pose));
    if json {
        out(&json!({ "robot": model.name, "joints": deg, "pose": pose }).to_string());
    } else {
        out(&format!("{:>10} {:>10} {:>10} {:>10} {:>10} {:>10}", "X mm", "Y mm", "Z mm", "W deg", "P deg", "R deg"));
        out(&row(&pose, 3));
    }
    Ok(())
}

/// `takt robots [--json]`.
pub fn robots(json: bool) -> Result<(), CliError> {
    let models = catalog::all().map_err(|e| CliError::failed(format!("built-in robot description is broken: {e}")))?;
    if json {
        let list: Vec<_> = models
            .iter()
            .map(|m| {
                json!({
                    "name": m.name, "display_name": m.display_name, "vendor": m.vendor,
                    "payload_kg": m.payload_kg, "reach_mm": m.reach_mm,
                    "lower_deg": m.lower_limits().map(|x| tidy(x.to_degrees())),
                    "upper_deg": m.upper_limits().map(|x| tidy(x.to_degrees())),
                    "max_speed_deg_s": m.max_velocities().map(|x| tidy(x.to_degrees())),
                    "max_accel_deg_s2": m.max_accelerations().map(|x| tidy(x.to_degrees())),
                    "max_jerk_deg_s3": m.max_jerks().map(|x| tidy(x.to_degrees())),
                    "limits_source": m.limits_source,
                    "geometry_source": m.geometry_source,
                    "collision_pieces": m.links.iter().map(|l| l.collision.len()).sum::<usize>(),
                })
            })
            .collect();
        out(&serde_json::Value::Array(list).to_string());
        return Ok(());
    }
    out(&format!("{:<22} {:<24} {:>8} {:>9}  joint ranges (deg)", "name", "model", "payload", "reach"));
    for m in &models {
        let ranges: Vec<String> = m.joints.iter().map(|j| format!("{:.0}..{:.0}", j.lower.to_degrees(), j.upper.to_degrees())).collect();
        out(&format!("{:<22} {:<24} {:>6} kg {:>6} mm  {}", m.name, m.display_name, m.payload_kg, m.reach_mm, ranges.join(" ")));
    }
    out("");
    out("Link geometry (drawing and collision):");
    for m in &models {
        let pieces: usize = m.links.iter().map(|l| l.collision.len()).sum();
        out(&format!("  {:<22} {} ({pieces} collision pieces)", m.name, m.geometry_source));
    }
    out("");
    out("Acceleration and jerk limits (they set every cycle time):");
    for m in &models {
        let fmt = |v: [f64; 6]| v.map(|x| format!("{:.0}", x.to_degrees())).join(" ");
        out(&format!("  {:<22} speed {} deg/s; accel {} deg/s²; jerk {} deg/s³", m.name, fmt(m.max_velocities()), fmt(m.max_accelerations()), fmt(m.max_jerks())));
        out(&format!("  {:<22} {}", "", m.limits_source));
    }
    Ok(())
}
