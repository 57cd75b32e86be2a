//! `takt bench motion CELL SOL [--metric M] [--grid N]`: the solution's segment and
//! cycle times under takt's motion model against an independent time-optimal
//! parameterisation of the same executed path ([`crate::bench::topp`], phase-plane
//! integration on a fine grid); JSON on stdout.
//!
//! Per robot and segment: the time in the file, takt's time under the metric, the
//! reference time and both end points (degrees), so that external tools (TOP-RA,
//! Ruckig: `benches/motion_reference.py`) can parameterise the same path. The reference
//! is acceleration-limited; for `s-curve` it is a lower bound, and the joint jerk limits
//! are printed for the external jerk-limited comparison.

use super::cell_cmd::cell_error;
use super::{out, CliError};
use crate::bench::topp;
use crate::cell::Cell;
use crate::geom::joints_to_deg;
use crate::motion::{Metric, MotionModel};
use crate::solution::{PointKind, Solution};
use serde_json::json;
use std::path::Path;

/// Runs `takt bench motion`.
pub fn run(cell_path: &Path, sol_path: &Path, metric: Option<&str>, grid: usize) -> Result<(), CliError> {
    if !(10..=1_000_000).contains(&grid) {
        return Err(CliError::bad_input(format!("--grid: must be from 10 to 1000000 grid points per segment (found {grid})")));
    }
    let cell = Cell::load(cell_path).map_err(cell_error)?;
    let sol = Solution::load(sol_path).map_err(|e| CliError::bad_input(e.to_string()))?;
    if let Some(m) = sol.mismatch(&cell) {
        return Err(CliError::bad_input(format!("{}: {m}", sol_path.display())));
    }
    let metric: Metric = match metric {
        Some(name) => name.parse().map_err(|e: String| CliError::bad_input(format!("--metric: {e}")))?,
        None => cell.settings.metric,
    };
    let mut robots = Vec::new();
    let (mut cycle, mut ref_cycle, mut file_cycle) = (0.0f64, 0.0f64, 0.0f64);
    for rp in &sol.robots {
        let robot = cell.robots.iter().find(|r| r.name == rp.name).ok_or_else(|| CliError::bad_input(format!("{}: robot '{}' is not in the cell", sol_path.display(), rp.name)))?;
        let model = MotionModel::new(metric, &robot.model);
        let (v, a, jk) = (robot.model.max_velocities(), robot.model.max_accelerations(), robot.model.max_jerks());
        let mut segments = Vec::new();
        let (mut motion, mut ref_motion, mut process) = (0.0, 0.0, 0.0);
        for (i, w) in rp.path.windows(2).enumerate() {
            let t = model.time(&w[0].joints, &w[1].joints);
            let r = topp::piece_time(&w[0].joints, &w[1].joints, &v, &a, grid);
            motion += t;
            ref_motion += r;
            segments.push(json!({
                "from": i,
                "to": i + 1,
                "file": w[1].time_from_prev,
                "takt": t,
                "reference": r,
                "joints_from": joints_to_deg(&w[0].joints),
                "joints_to": joints_to_deg(&w[1].joints),
            }));
            if let PointKind::Target(id) = &w[1].kind {
                process += cell.target_index(id).map_or(0.0, |k| cell.targets[k].process_time);
            }
        }
        // Planned interlock waits are part of the busy time under either model.
        let waits: f64 = rp.path.iter().map(|p| p.wait).sum();
        let busy = motion + process + waits;
        let ref_busy = ref_motion + process + waits;
        cycle = cycle.max(busy);
        ref_cycle = ref_cycle.max(ref_busy);
        file_cycle = file_cycle.max(rp.busy_time);
        robots.push(json!({
            "name": rp.name,
            "limits": {
                "velocity_deg_s": joints_to_deg(&v),
                "acceleration_deg_s2": joints_to_deg(&a),
                "jerk_deg_s3": joints_to_deg(&jk),
                "source": robot.model.limits_source,
            },
            "segments": segments,
            "process_time": process,
            "wait_time": waits,
            "motion_time": motion,
            "reference_motion_time": ref_motion,
            "busy_time": busy,
            "reference_busy_time": ref_busy,
            "file_busy_time": rp.busy_time,
        }));
    }
    out(&json!({
        "cell": cell.name,
        "metric": metric.as_str(),
        "reference": format!("phase-plane integration, velocity and acceleration limits, {grid} grid points per segment, rest at every path point"),
        "reference_is_lower_bound": metric == Metric::SCurve,
        "file_cycle_time": file_cycle,
        "cycle_time": cycle,
        "reference_cycle_time": ref_cycle,
        "ratio": if ref_cycle > 0.0 { cycle / ref_cycle } else { 1.0 },
        "robots": robots,
    })
    .to_string());
    Ok(())
}
