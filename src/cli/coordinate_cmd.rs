//! `takt coordinate CELL SOL --out OUT [--mode post|off] [--thorough]`: the robot–robot coordination
//! stage alone, on a solution file whose paths stay as they are — for a solution from
//! elsewhere, or one whose paths were edited: its interlock zones, acquire/release lists
//! and planned waits are replaced by new ones (`post`; `off` removes them and only
//! reports the conflicts), busy times, cycle time and objective recomputed. `--thorough`
//! also searches the acquire points and grant priority as `aware` does for its final
//! plan ([`crate::solve::coord::choose`]).
//!
//! `collision_free` in the output is decided here, not copied: every segment is
//! certified against the obstacles ([`World::segment_valid`], the weld corridor at the
//! targets it joins) and, under `post`, no conflict may be left unresolved (a robot's
//! path through a neighbour standing at home).
//!
//! Exit codes: 0 written; 2 bad input (unreadable files, a solution not of this cell, an
//! unknown mode, `--out` naming an input).

use super::cell_cmd::cell_error;
use super::{out, CliError};
use crate::cell::Cell;
use crate::collide::World;
use crate::solution::{PointKind, Solution};
use crate::solve::coord::{coordinate_memo, Coordination, Effort};
use std::path::Path;

/// Runs `takt coordinate`.
pub fn run(cell_path: &Path, sol_path: &Path, out_path: &Path, mode: &str, thorough: bool) -> Result<(), CliError> {
    let mode = match Coordination::from_name(mode) {
        Some(m @ (Coordination::Post | Coordination::Off)) => m,
        _ => return Err(CliError::bad_input(format!("--mode: unknown mode '{mode}' (expected post or off; aware needs the search of `takt solve`)"))),
    };
    crate::atomic::check_output(out_path, &[cell_path, sol_path]).map_err(|e| CliError::bad_input(format!("--out: {e}")))?;
    let cell = Cell::load(cell_path).map_err(cell_error)?;
    let mut sol = Solution::load(sol_path).map_err(|e| CliError::bad_input(e.to_string()))?;
    crate::export::check::robots_of(&cell, &sol).map_err(|e| CliError::bad_input(format!("{}: the solution does not fit the cell {}: {e}", sol_path.display(), cell_path.display())))?;
    let world = World::new(&cell).map_err(|e| CliError::bad_input(format!("{}: {e}", cell_path.display())))?;
    let mut blocked = Vec::new();
    for rp in &sol.robots {
        let Some(r) = cell.robot_index(&rp.name) else { continue };
        let target = |k: usize| match &rp.path[k].kind {
            PointKind::Target(id) => cell.target_index(id),
            _ => None,
        };
        for k in 1..rp.path.len() {
            if !world.segment_valid(r, &rp.path[k - 1].joints, &rp.path[k].joints, [target(k - 1), target(k)]) {
                blocked.push(format!("{} path[{}] -> path[{k}]", rp.name, k - 1));
            }
        }
    }
    sol.collision_free = blocked.is_empty();
    // Busy time without the old waits: motion and process only.
    let cycle_alone = sol.robots.iter().map(|r| r.busy_time - r.path.iter().map(|p| p.wait).sum::<f64>()).fold(0.0, f64::max);
    // Thorough: the priorities and acquire points `aware` tries for the plan it keeps.
    let (stage, effort) = if thorough && mode == Coordination::Post { (Coordination::Aware, Effort::Thorough) } else { (mode, Effort::Quick) };
    let report = coordinate_memo(&cell, &world, &mut sol, stage, None, effort).map_err(|e| CliError::failed(format!("{}: {e}", sol_path.display())))?;
    sol.save(out_path).map_err(|e| CliError::failed(e.to_string()))?;
    out(&format!(
        "coordination {}: {} conflicting stretch pairs between {} robot pairs, {} zones, total wait {:.3} s, cycle {cycle_alone:.3} s alone → {:.3} s ({:.2} s)",
        mode.name(),
        report.conflicts,
        report.pairs_in_conflict,
        report.zones,
        report.total_wait,
        sol.cycle_time,
        report.seconds
    ));
    for line in report.unresolved.iter().take(10) {
        out(&format!("warning: unresolved: {line}"));
    }
    for line in blocked.iter().take(10) {
        out(&format!("warning: segment not clear of the obstacles: {line}"));
    }
    out(&format!("collision_free: {}; wrote {}", sol.collision_free, out_path.display()));
    Ok(())
}
