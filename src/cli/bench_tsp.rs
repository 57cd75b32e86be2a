//! `takt bench mtsp` and `takt bench gtsp`: the sequencing solver on public mTSP and
//! GTSP benchmark files, one JSON object on stdout (see CONTRACT.md, "JSON printed by
//! the bench commands").
//!
//! Objectives: `minsum` is α = 1, β = 0 (total length). `minmax` is β = 1 with
//! α = 1e-6: the longest tour, with the total length as a tie-breaker so that
//! salesmen whose tours do not set the maximum are not left needlessly long.

use super::{out, CliError};
use crate::bench::{self, instances};
use crate::solve::sequence::{solve, SolverKind, SolverOptions};
use crate::solve::{Stop, Weights};
use serde_json::json;
use std::path::Path;

/// Weight of the total length under `minmax` (a tie-breaker only).
pub const MINMAX_TIE_BREAK: f64 = 1e-6;

/// The weights for `--objective`.
fn weights(objective: &str) -> Result<Weights, CliError> {
    match objective {
        "minmax" => Ok(Weights { alpha: MINMAX_TIE_BREAK, beta: 1.0 }),
        "minsum" => Ok(Weights { alpha: 1.0, beta: 0.0 }),
        other => Err(CliError::bad_input(format!("--objective: expected minmax or minsum, got \"{other}\""))),
    }
}

fn check_seconds(seconds: f64, threads: usize) -> Result<(), CliError> {
    crate::solve::stop::check_budget(seconds, false).map_err(|e| CliError::bad_input(format!("--seconds: {e}")))?;
    crate::solve::stop::check_threads(threads).map_err(|e| CliError::bad_input(format!("--threads: {e}")))
}

fn options(seed: u64, threads: usize) -> SolverOptions {
    SolverOptions { seed, threads, ..Default::default() }
}

/// `takt bench mtsp FILE --salesmen M --objective minmax|minsum`: solves the mTSP of a
/// TSPLIB / mTSPLib / Set-I file (depot = city 1, real Euclidean distances) for
/// `seconds` (or `iterations` per thread, whichever comes first) and prints
/// `{"instance", "salesmen", "objective", "max", "sum", "tours", "seconds", "seed"}`.
/// `salesmen = 0` takes the number a Set-I file gives; another number than the file's
/// is refused. `seconds` in the output is the solver's wall time.
pub fn mtsp(file: &Path, salesmen: usize, objective: &str, seconds: f64, seed: u64, threads: usize, iterations: Option<u64>) -> Result<(), CliError> {
    let w = weights(objective)?;
    check_seconds(seconds, threads)?;
    let data = bench::read(file).map_err(|e| CliError::bad_input(e.to_string()))?;
    let inst = instances::mtsp(&data, (salesmen > 0).then_some(salesmen)).map_err(|e| CliError::bad_input(e.to_string()))?;
    let stop = Stop::after(seconds).with_iterations(iterations);
    let result = solve(SolverKind::Takt, &inst, w, &stop, &options(seed, threads)).map_err(|e| CliError::failed(format!("{}: {e}", file.display())))?;
    let o = instances::mtsp_outcome(&inst, &result.plan);
    out(&json!({
        "instance": inst.name,
        "salesmen": inst.vehicles.len(),
        "objective": objective,
        "max": o.max,
        "sum": o.sum,
        "tours": o.tours,
        "seconds": result.seconds,
        "seed": seed,
    })
    .to_string());
    Ok(())
}

/// `takt bench gtsp FILE`: solves the GTSP of a GTSPLIB `.gtsp` file (TSPLIB distance
/// rounding) for `seconds` (or `iterations` per thread) and prints
/// `{"instance", "cost", "tour", "seconds", "seed"}` (`cost` an integer, `tour` the
/// 1-based nodes, one per set, in visiting order).
pub fn gtsp(file: &Path, seconds: f64, seed: u64, threads: usize, iterations: Option<u64>) -> Result<(), CliError> {
    check_seconds(seconds, threads)?;
    let data = bench::read(file).map_err(|e| CliError::bad_input(e.to_string()))?;
    let inst = instances::gtsp(&data).map_err(|e| CliError::bad_input(e.to_string()))?;
    let stop = Stop::after(seconds).with_iterations(iterations);
    let result = solve(SolverKind::Takt, &inst, Weights { alpha: 1.0, beta: 0.0 }, &stop, &options(seed, threads)).map_err(|e| CliError::failed(format!("{}: {e}", file.display())))?;
    let o = instances::gtsp_outcome(&inst, &result.plan);
    out(&json!({
        "instance": inst.name,
        "cost": o.cost,
        "tour": o.tour,
        "seconds": result.seconds,
        "seed": seed,
    })
    .to_string());
    Ok(())
}
