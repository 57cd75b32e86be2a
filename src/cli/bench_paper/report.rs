//! The Markdown report of `takt bench paper`: every run's figures, then the cycle-time
//! change of the sum-max formulation over the single-criterion ones per cell and solver.

use super::{Figures, Formulation, Run, Settings, FORMULATIONS, PAPER_IMPROVEMENT};
use crate::solve::coord::Coordination;
use crate::solve::sequence::SolverKind;
use std::fmt::Write as _;
use std::path::Path;

/// The best (smallest) cycle time among some formulations of one cell and solver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Best {
    /// The cycle time, s.
    pub cycle_time: f64,
    /// The formulation that gave it.
    pub formulation: &'static str,
}

/// The cycle-time change of the sum-max formulation for one cell and solver.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Change {
    /// Demo cell.
    pub cell: String,
    /// Solver.
    pub solver: SolverKind,
    /// Best of EQ, MM, MS.
    pub sum_max: Best,
    /// Best of min-sum, min-max.
    pub single: Best,
    /// Percent change against min-sum, min-max, and the better of the two.
    pub vs_min_sum: f64,
    /// Percent change against min-max.
    pub vs_min_max: f64,
    /// Percent change against the better single-criterion run.
    pub vs_single: f64,
}

fn figures<'a>(runs: &'a [Run], cell: &str, solver: SolverKind, name: &str) -> Option<&'a Figures> {
    runs.iter().find(|r| r.cell == cell && r.solver == solver && r.formulation.name == name).and_then(|r| r.outcome.as_ref().ok())
}

fn best(runs: &[Run], cell: &str, solver: SolverKind, pick: impl Fn(&Formulation) -> bool) -> Option<Best> {
    FORMULATIONS
        .iter()
        .filter(|f| pick(f))
        .filter_map(|f| figures(runs, cell, solver, f.name).map(|x| Best { cycle_time: x.cycle_time, formulation: f.name }))
        .min_by(|a, b| a.cycle_time.total_cmp(&b.cycle_time))
}

fn percent(new: f64, old: f64) -> f64 {
    100.0 * (new - old) / old
}

/// A percentage with its sign and one decimal; `0.0 %` when it rounds to zero.
fn signed(p: f64) -> String {
    let s = format!("{p:+.1} %");
    if s == "-0.0 %" || s == "+0.0 %" {
        "0.0 %".into()
    } else {
        s
    }
}

/// The changes of every cell and solver whose runs all finished, in run order.
pub(crate) fn changes(runs: &[Run]) -> Vec<Change> {
    let mut keys: Vec<(String, SolverKind)> = Vec::new();
    for r in runs {
        if !keys.iter().any(|(c, s)| *c == r.cell && *s == r.solver) {
            keys.push((r.cell.clone(), r.solver));
        }
    }
    keys.into_iter()
        .filter_map(|(cell, solver)| {
            let sum_max = best(runs, &cell, solver, |f| f.sum_max)?;
            let single = best(runs, &cell, solver, |f| !f.sum_max)?;
            let ct = |name| figures(runs, &cell, solver, name).map(|f| f.cycle_time);
            let (min_sum, min_max) = (ct("min-sum")?, ct("min-max")?);
            Some(Change {
                vs_min_sum: percent(sum_max.cycle_time, min_sum),
                vs_min_max: percent(sum_max.cycle_time, min_max),
                vs_single: percent(sum_max.cycle_time, single.cycle_time),
                cell,
                solver,
                sum_max,
                single,
            })
        })
        .collect()
}

/// The whole report: what was run, every run, the changes, the chart.
pub(crate) fn markdown(runs: &[Run], s: &Settings, command: &str, chart: &Path, table: &Path) -> String {
    let mut m = String::new();
    let steps = match (s.plan, s.coordination) {
        (false, _) => "steps 1–2 (--no-plan: segments not collision-checked)".to_string(),
        (true, Coordination::Off) => "steps 1–3 (paths clear of the obstacles, with via points; robots not coordinated, the paper's setting)".to_string(),
        (true, mode) => format!("steps 1–3 (paths clear of the obstacles, with via points), robots coordinated `{}` (interlock waits count in the busy times)", mode.name()),
    };
    let _ = writeln!(m, "# The paper's comparison: min-sum, min-max and sum-max weightings (`takt bench paper`)\n");
    let _ = writeln!(
        m,
        "`{command}` — {} runs of {} s each, {steps}, motion model `{}` ({}), {} search thread(s) per run, {} run(s) at a time on {} core(s), seed {}.\n",
        runs.len(),
        s.seconds,
        s.metric,
        s.metric.describe(),
        s.threads,
        s.jobs,
        std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1),
        s.seed
    );
    m.push_str("Weightings of `α·Σ busy + β·max busy` (paper eq. (5)): min-sum α = 1, β = 0; min-max α = 0, β = 1; EQ α = β = 1; MM α = 1, β = 10; MS α = 10, β = 1.\n");
    m.push_str("Cycle time = the largest busy time of a robot; total motion = the sum of all motion times (seconds). ");
    m.push_str("Robots apart = no two robots can come closer than the margin at any timing (`off`), or every such conflict lies in an interlock zone (`post`, `aware`).\n\n");
    m.push_str(
        "## Every run\n\n| cell | solver | weighting | α | β | cycle time | total motion | objective | via points | robots apart | run time |\n|---|---|---|---:|---:|---:|---:|---:|---:|---|---:|\n",
    );
    for r in runs {
        let (f, name) = (r.formulation, r.solver.name());
        match &r.outcome {
            Ok(x) => {
                let apart = match x.robots_apart {
                    Some(true) => "yes",
                    Some(false) => "no",
                    None => "not checked",
                };
                let _ = writeln!(
                    m,
                    "| {} | {name} | {} | {} | {} | {:.3} | {:.3} | {:.3} | {} | {apart} | {:.1} |",
                    r.cell, f.name, f.alpha, f.beta, x.cycle_time, x.total_motion, x.objective, x.vias, x.seconds
                );
            }
            Err(e) => {
                let _ = writeln!(m, "| {} | {name} | {} | {} | {} | failed: {} | | | | | |", r.cell, f.name, f.alpha, f.beta, e.replace('|', "/"));
            }
        }
    }
    m.push_str("\n## Cycle-time change of the sum-max formulation\n\n");
    m.push_str("Δ = (best cycle time of EQ, MM, MS − cycle time of the other formulation) / that cycle time; negative is shorter. ");
    m.push_str("\"best single\" is the better of min-sum and min-max. The paper reports −11.9 / −35.9 / −71.2 / −70.98 % for problems 1–4 \"compared to the results of the other formulations\".\n\n");
    m.push_str("| cell | solver | min-sum | min-max | best sum-max | Δ vs min-sum | Δ vs min-max | Δ vs best single | paper |\n|---|---|---:|---:|---:|---:|---:|---:|---:|\n");
    for c in changes(runs) {
        let ct = |name| figures(runs, &c.cell, c.solver, name).map(|f| format!("{:.3}", f.cycle_time)).unwrap_or_default();
        let paper = PAPER_IMPROVEMENT.iter().find(|(n, _)| *n == c.cell).map(|(_, p)| signed(*p)).unwrap_or_default();
        let _ = writeln!(
            m,
            "| {} | {} | {} | {} | {:.3} ({}) | {} | {} | {} | {paper} |",
            c.cell,
            c.solver.name(),
            ct("min-sum"),
            ct("min-max"),
            c.sum_max.cycle_time,
            c.sum_max.formulation,
            signed(c.vs_min_sum),
            signed(c.vs_min_max),
            signed(c.vs_single)
        );
    }
    let shown = match (chart.parent(), table.parent()) {
        (Some(a), Some(b)) if a == b => chart.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default(),
        _ => chart.display().to_string(),
    };
    let _ = writeln!(m, "\n![Cycle time and total motion per weighting, cell and solver]({shown})");
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(cell: &str, f: usize, cycle_time: f64) -> Run {
        let figures = Figures { cycle_time, total_motion: 2.0 * cycle_time, objective: 1.0, vias: 0, seconds: 0.1, robots_apart: None };
        Run { cell: cell.into(), solver: SolverKind::Takt, formulation: FORMULATIONS[f], outcome: Ok(figures) }
    }

    #[test]
    fn changes_compare_the_best_sum_max_with_the_single_criteria() {
        // min-sum 10, min-max 5, EQ 4.5, MM 4, MS 6.
        let runs: Vec<Run> = [10.0, 5.0, 4.5, 4.0, 6.0].iter().enumerate().map(|(i, &ct)| run("p1", i, ct)).collect();
        let c = &changes(&runs)[0];
        assert_eq!(c.sum_max, Best { cycle_time: 4.0, formulation: "MM" });
        assert_eq!(c.single, Best { cycle_time: 5.0, formulation: "min-max" });
        assert!((c.vs_min_sum + 60.0).abs() < 1e-9);
        assert!((c.vs_min_max + 20.0).abs() < 1e-9);
        assert!((c.vs_single + 20.0).abs() < 1e-9);
    }

    #[test]
    fn a_failed_run_leaves_its_cell_out_of_the_changes() {
        let mut runs: Vec<Run> = (0..5).map(|i| run("p2", i, 3.0)).collect();
        runs[1].outcome = Err("no path".into());
        assert!(changes(&runs).is_empty());
    }
}
