//! `takt export CELL SOL --format fanuc-ls|kuka-krl|abb-rapid|csv --out DIR`: one
//! program per robot of the solution.

use super::cell_cmd::cell_error;
use super::{out, CliError};
use crate::cell::Cell;
use crate::export::fanuc_ls::{LsOptions, LsPositions};
use crate::export::{export, write_files, ExportError, ExportOptions, Format};
use crate::solution::{Solution, SolutionError};
use std::path::PathBuf;

/// The arguments of `takt export`.
#[derive(Debug, Clone, clap::Args)]
pub struct ExportArgs {
    /// The cell file (*.cell.json).
    pub cell: PathBuf,
    /// The solution file (*.solution.json) of that cell.
    pub solution: PathBuf,
    /// fanuc-ls, kuka-krl, abb-rapid or csv.
    #[arg(long)]
    pub format: String,
    /// The folder to write the programs into (created when missing).
    #[arg(long)]
    pub out: PathBuf,
    /// A subprogram to call after arriving at each target (e.g. SPOT).
    #[arg(long, value_name = "NAME")]
    pub call: Option<String>,
    /// FANUC position records: joint (J2/J3 interaction applied) or cartesian (with CONFIG).
    #[arg(long, default_value = "joint")]
    pub positions: String,
    /// FANUC user frame number (UFRAME_NUM).
    #[arg(long, default_value_t = 0)]
    pub uframe: u8,
    /// FANUC tool frame number (UTOOL_NUM); it must hold the cell's tool.
    #[arg(long, default_value_t = 1)]
    pub utool: u8,
    /// I/O number of the first interlock zone (request output and grant input); zone k
    /// of the solution uses io-base + k − 1.
    #[arg(long, default_value_t = 1)]
    pub io_base: u32,
    /// Let the controller blend past via points (CNT100 / C_PTP / z50) instead of
    /// stopping at them; the path then cuts inside the checked one and the cycle is not
    /// the predicted one.
    #[arg(long)]
    pub blend_vias: bool,
}

/// Runs `takt export`.
pub fn run(a: &ExportArgs) -> Result<(), CliError> {
    let names: Vec<&str> = Format::ALL.iter().map(|f| f.name()).collect();
    let format = Format::from_name(&a.format).ok_or_else(|| CliError::bad_input(format!("--format: unknown format '{}' (expected {})", a.format, names.join(", "))))?;
    let positions = LsPositions::from_name(&a.positions).ok_or_else(|| CliError::bad_input(format!("--positions: '{}' (expected joint or cartesian)", a.positions)))?;
    let cell = Cell::load(&a.cell).map_err(cell_error)?;
    let sol = Solution::load(&a.solution).map_err(|e| match e {
        SolutionError::Write { .. } => CliError::failed(e.to_string()),
        _ => CliError::bad_input(e.to_string()),
    })?;
    let opts = ExportOptions { call: a.call.clone(), fanuc: LsOptions { positions, uframe: a.uframe, utool: a.utool, ..LsOptions::default() }, io_base: a.io_base, blend_vias: a.blend_vias };
    let where_ = format!("{} with {}", a.solution.display(), a.cell.display());
    let files = export(&cell, &sol, format, &opts).map_err(|e| export_error(&where_, e))?;
    let written = write_files(&a.out, &files).map_err(|e| export_error(&where_, e))?;
    for (f, path) in files.iter().zip(&written) {
        out(&format!("{}: {}", f.robot, path.display()));
    }
    out(&format!("wrote {} {format} file(s) for {} robot(s) to {}", written.len(), sol.robots.len(), a.out.display()));
    Ok(())
}

fn export_error(context: &str, e: ExportError) -> CliError {
    let bad = e.is_bad_input();
    let message = match e {
        ExportError::NotInCell(_) => format!("{context}: {e}"),
        _ => e.to_string(),
    };
    if bad {
        CliError::bad_input(message)
    } else {
        CliError::failed(message)
    }
}
