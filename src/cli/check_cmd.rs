//! `takt check CELL SOL [--json]`: validates a solution against its cell independently
//! of the solver ([`crate::check`] has the rules).
//!
//! Output: as text, one line per error (`error: …`) and per warning (`warning: …`),
//! then a summary line with the recomputed cycle time and total motion and `valid` or
//! `N errors`; with `--json` exactly
//! `{"valid": bool, "errors": [...], "cycle_time": f, "total_motion": f}` (the figures
//! as recomputed from the cell; warnings are left out).
//!
//! Exit codes: 0 the solution is valid (warnings allowed); 1 the check ran and found
//! errors; 2 bad input: a file that cannot be read or parsed (a message on stderr, no
//! report), or a solution that does not belong to the cell — a robot or target the cell
//! does not have, or a cell whose collision world cannot be built (the report is printed,
//! then the exit is 2).

use super::cell_cmd::cell_error;
use super::{out, CliError};
use crate::cell::Cell;
use crate::solution::Solution;
use std::path::Path;

/// Runs `takt check`.
pub fn check(cell_path: &Path, sol_path: &Path, json: bool) -> Result<(), CliError> {
    let cell = Cell::load(cell_path).map_err(cell_error)?;
    let sol = Solution::load(sol_path).map_err(|e| CliError::bad_input(e.to_string()))?;
    let report = crate::check::check(&cell, &sol);
    let errors = report.input_errors.len() + report.errors.len();
    if json {
        out(&report.to_json().to_string());
    } else {
        for e in report.all_errors() {
            out(&format!("error: {e}"));
        }
        for w in &report.warnings {
            out(&format!("warning: {w}"));
        }
        let verdict = match errors {
            0 => "valid".to_string(),
            1 => "1 error".to_string(),
            n => format!("{n} errors"),
        };
        out(&format!(
            "{}: {verdict} — cycle time {:.3} s, total motion {:.3} s, objective {:.4} ({} robots, {} targets; {} segments, {} configurations checked for collisions)",
            sol_path.display(),
            report.cycle_time,
            report.total_motion,
            report.objective,
            sol.robots.len(),
            cell.targets.len(),
            report.segments,
            report.samples
        ));
    }
    if !report.input_errors.is_empty() {
        let first = &report.input_errors[0];
        let more = match report.input_errors.len() {
            1 => String::new(),
            n => format!(" (and {} more)", n - 1),
        };
        return Err(CliError::bad_input(format!("{}: the solution does not fit the cell {}: {first}{more}", sol_path.display(), cell_path.display())));
    }
    if errors > 0 {
        let noun = if errors == 1 { "error" } else { "errors" };
        return Err(CliError::failed(format!("{}: the solution is not valid for {} ({errors} {noun})", sol_path.display(), cell_path.display())));
    }
    Ok(())
}
