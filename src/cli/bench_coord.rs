//! `takt bench coordination`: per cell, one plan of every robot alone (steps 1–3)
//! coordinated `off` and `post`, and one `aware` run (plan, then the interference-aware
//! search) with the same budget: cycle time alone and coordinated, total planned wait, zones, unresolved conflicts,
//! `collision_free`, and the verdict of `takt check` (its own code) on each. A Markdown
//! table on stdout and in `benches/results/coordination.md` (or `--out`).

use super::solve_cmd::{planned, SolveArgs};
use super::{out, CliError};
use crate::solve::coord::{coordinate, Coordination};
use crate::solve::sequence::SolverKind;
use crate::solve::Weights;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// The arguments of `takt bench coordination`.
#[derive(Debug, Clone, clap::Args)]
pub struct CoordArgs {
    /// Time limit of each cell's solve, seconds.
    #[arg(long, default_value_t = 10.0)]
    pub seconds: f64,
    /// Demo cells (names of `takt demo --list`) or cell files, comma-separated.
    #[arg(long, default_value = "p3,p4")]
    pub cells: String,
    /// Random seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Search threads (0 = all cores).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Where to write the Markdown table.
    #[arg(long, default_value = "benches/results/coordination.md")]
    pub out: PathBuf,
}

/// Runs `takt bench coordination`.
pub fn run(a: &CoordArgs) -> Result<(), CliError> {
    if !(a.seconds.is_finite() && a.seconds > 0.0) {
        return Err(CliError::bad_input(format!("--seconds: {} must be a positive number", a.seconds)));
    }
    let mut md = String::new();
    let mut searches: Vec<String> = Vec::new();
    let _ = writeln!(md, "# Robot–robot coordination: off / post / aware at equal budget\n");
    let _ = writeln!(md, "`takt bench coordination --seconds {} --cells {} --seed {}` (per cell: one run planned robot by robot with the whole budget, coordinated `off` and `post`; one `aware` run with the same budget, 40 % of it planning robot by robot in two routing runs of 20 % each (the search starts from the one whose coordinated objective is lower) and the rest the interference-aware search; each robot planned around the neighbours at home where the cell allows it; `check` is `takt check`'s verdict).\n", a.seconds, a.cells, a.seed);
    let _ = writeln!(md, "| cell | mode | cycle alone s | cycle s | total wait s | zones | conflict pairs | unresolved | collision_free | check | robot–robot errors | coord s | check s |");
    let _ = writeln!(md, "|---|---|---:|---:|---:|---:|---:|---:|---|---|---:|---:|---:|");
    for name in a.cells.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let (cell, path) = match crate::cell::demo::load(name) {
            Ok(c) => (c, crate::cell::demo::origin(name)),
            Err(_) => {
                let p = PathBuf::from(name);
                (crate::cell::Cell::load(&p).map_err(|e| CliError::bad_input(format!("--cells: {name}: {e}")))?, p)
            }
        };
        let args = SolveArgs {
            cell: path,
            out: None,
            alpha: None,
            beta: None,
            seconds: Some(a.seconds),
            seed: Some(a.seed),
            iterations: None,
            solver: "takt".into(),
            no_plan: false,
            json: true,
            threads: a.threads,
            coordination: "post".into(),
        };
        let weights = Weights { alpha: cell.settings.alpha, beta: cell.settings.beta };
        // off and post: one plan robot by robot with the whole budget, coordinated both
        // ways; aware: its own run (half the budget planning, half searching).
        let post = planned(&args, &cell, SolverKind::Takt, weights, a.seconds, a.seed, Coordination::Post)?;
        let mut off = post.solution.clone();
        let off_rep = coordinate(&cell, &post.world, &mut off, Coordination::Off).map_err(|e| CliError::failed(format!("{name}: {e}")))?;
        let aware = planned(&args, &cell, SolverKind::Takt, weights, a.seconds, a.seed, Coordination::Aware)?;
        let rows = [
            (Coordination::Off, post.cycle_alone, off, off_rep),
            (Coordination::Post, post.cycle_alone, post.solution.clone(), post.coord.clone()),
            (Coordination::Aware, aware.cycle_alone, aware.solution.clone(), aware.coord.clone()),
        ];
        for (mode, alone, sol, rep) in rows {
            let t = Instant::now();
            let check = crate::check::check(&cell, &sol);
            let check_s = t.elapsed().as_secs_f64();
            let rr = check.errors.iter().filter(|e| e.starts_with("robots ")).count();
            let verdict = if check.is_valid() { "valid".to_string() } else { format!("invalid ({} errors)", check.errors.len() + check.input_errors.len()) };
            let _ = writeln!(
                md,
                "| {name} | {} | {:.3} | {:.3} | {:.3} | {} | {} | {} | {} | {verdict} | {rr} | {:.2} | {:.2} |",
                mode.name(),
                alone,
                sol.cycle_time,
                rep.total_wait,
                rep.zones,
                rep.conflicts,
                rep.unresolved.len(),
                sol.collision_free,
                rep.seconds,
                check_s
            );
        }
        for line in aware.header.iter().filter(|l| l.starts_with("aware search")) {
            searches.push(format!("- {name}: {line}"));
        }
    }
    let _ = writeln!(
        md,
        "\n`robot–robot errors` counts check's lines starting with \"robots\" (at most {} per interfering robot pair, plus one line with the count of the rest).",
        crate::check::robots::REPORTED_PER_PAIR
    );
    if !searches.is_empty() {
        let _ = writeln!(md, "\n{}", searches.join("\n"));
    }
    out(md.trim_end());
    if let Some(dir) = a.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| CliError::failed(format!("{}: {e}", dir.display())))?;
    }
    crate::atomic::write_replacing(&a.out, md.as_bytes(), false).map_err(|e| CliError::failed(format!("{}: cannot write: {e}", a.out.display())))?;
    out(&format!("wrote {}", a.out.display()));
    Ok(())
}
