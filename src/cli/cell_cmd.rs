//! `takt validate`, `takt import`: cell file commands.

use super::{out, CliError};
use crate::cell::{csv, Cell, CellError};
use serde_json::json;
use std::path::Path;

/// A cell error as a CLI error: I/O problems are failed work (1) only when writing;
/// everything about the input is bad input (2).
pub(crate) fn cell_error(e: CellError) -> CliError {
    match e {
        CellError::Write { .. } => CliError::failed(e.to_string()),
        _ => CliError::bad_input(e.to_string()),
    }
}

/// What a loaded cell still lacks for solving: targets no allowed robot reaches, and
/// whatever the collision world refuses (a mesh obstacle with no triangle of non-zero
/// area, a robot at home in collision) — the same verdict `validate`, `solve`, `check`
/// and `render` give.
pub(crate) fn cell_problems(cell: &Cell) -> Vec<crate::cell::Problem> {
    let mut problems = cell.unreachable_targets();
    let world = crate::collide::World::new(cell).and_then(|w| w.check_homes());
    if let Err(e) = world {
        problems.push(crate::cell::Problem::new("", e.to_string()));
    }
    problems
}

/// Loads a cell and checks it ([`cell_problems`]).
pub(crate) fn load_checked(path: &Path) -> Result<Cell, CliError> {
    let cell = Cell::load(path).map_err(cell_error)?;
    let problems = cell_problems(&cell);
    if !problems.is_empty() {
        return Err(cell_error(CellError::Invalid { path: cell.origin(), problems }));
    }
    Ok(cell)
}

/// `takt validate CELL [--json]`.
pub fn validate(path: &Path, json: bool) -> Result<(), CliError> {
    let problems = match Cell::load(path) {
        Ok(cell) => {
            let problems = cell_problems(&cell);
            if problems.is_empty() {
                // Still solvable, but not robot–robot safe: said, not refused.
                let warnings: Vec<String> = crate::solve::home_blocks::home_conflicts(&cell).into_iter().collect();
                if json {
                    out(&json!({ "valid": true, "problems": [], "warnings": warnings }).to_string());
                } else {
                    print_summary(&cell);
                    for w in &warnings {
                        eprintln!("warning: {w}; a robot at home holds no zone, so no interlock can make such a weld safe: move the target or the neighbour's home");
                    }
                }
                return Ok(());
            }
            CellError::Invalid { path: cell.origin(), problems }
        }
        Err(e) => e,
    };
    if json {
        let list: Vec<_> = problems.problems().iter().map(|p| json!({ "location": p.location, "message": p.message })).collect();
        let list = if list.is_empty() { vec![json!({ "location": "", "message": problems.to_string() })] } else { list };
        out(&json!({ "valid": false, "problems": list }).to_string());
    }
    Err(cell_error(problems))
}

fn print_summary(cell: &Cell) {
    out(&format!("{}: valid — \"{}\"", cell.origin().display(), cell.name));
    out(&format!(
        "  {} robots, {} targets, {} obstacles; metric {}, alpha {}, beta {}",
        cell.robots.len(),
        cell.targets.len(),
        cell.obstacles.len(),
        cell.settings.metric,
        cell.settings.alpha,
        cell.settings.beta
    ));
    for (r, robot) in cell.robots.iter().enumerate() {
        let reachable = (0..cell.targets.len()).filter(|&t| cell.reach(r, t).is_reachable()).count();
        out(&format!("  {:<8} {:<22} reaches {reachable} of {} targets", robot.name, robot.model.name, cell.targets.len()));
    }
}

/// `takt import CELL CSV [--out CELL]`.
pub fn import(cell_path: &Path, csv_path: &Path, out_path: Option<&Path>) -> Result<(), CliError> {
    let mut cell = Cell::load(cell_path).map_err(cell_error)?;
    let targets = csv::read_targets(csv_path).map_err(cell_error)?;
    let n = targets.len();
    cell.add_targets(targets, csv_path).map_err(cell_error)?;
    let dest = out_path.unwrap_or(cell_path);
    cell.save(dest).map_err(cell_error)?;
    out(&format!("added {n} targets from {} to {} ({} targets now)", csv_path.display(), dest.display(), cell.targets.len()));
    let unreachable = cell.unreachable_targets();
    if !unreachable.is_empty() {
        eprintln!("warning: {} targets are not reachable yet:", unreachable.len());
        for p in unreachable {
            eprintln!("  {p}");
        }
    }
    Ok(())
}
