//! When to stop (one composable value) and what a running solver reports.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// The longest time budget accepted anywhere (seconds: 30 days). Longer budgets are
/// refused where they are read, naming this limit.
pub const MAX_BUDGET_SECONDS: f64 = 30.0 * 86_400.0;

/// The most search threads accepted (`--threads`, `--jobs`).
pub const MAX_THREADS: usize = 256;

/// `Ok` when `seconds` is a budget the solvers accept: finite, ≥ 0 (> 0 when
/// `positive`), at most [`MAX_BUDGET_SECONDS`]; else what is wrong, for a message that
/// names the field.
pub fn check_budget(seconds: f64, positive: bool) -> Result<(), String> {
    if !seconds.is_finite() || seconds < 0.0 || (positive && seconds == 0.0) {
        let what = if positive { "a positive number of seconds" } else { "a non-negative number of seconds" };
        return Err(format!("{seconds} must be {what}"));
    }
    if seconds > MAX_BUDGET_SECONDS {
        return Err(format!("{seconds} s is more than the longest budget accepted, {MAX_BUDGET_SECONDS} s (30 days)"));
    }
    Ok(())
}

/// `Ok` when `n` threads (0 = all cores) can be started; else what is wrong.
pub fn check_threads(n: usize) -> Result<(), String> {
    if n > MAX_THREADS {
        return Err(format!("{n} is more than the most threads accepted, {MAX_THREADS}"));
    }
    Ok(())
}

/// Stop on a deadline, an iteration count or a cancel flag, whichever comes first.
#[derive(Clone, Debug, Default)]
pub struct Stop {
    /// Wall-clock deadline.
    pub deadline: Option<Instant>,
    /// Iteration limit (per search thread). Runs that stop on it are deterministic.
    pub max_iterations: Option<u64>,
    /// Set from another thread (the GUI's cancel button, Ctrl-C) to stop soon.
    pub cancel: Option<Arc<AtomicBool>>,
}

impl Stop {
    /// Stop after `seconds` of wall time from now.
    pub fn after(seconds: f64) -> Self {
        // Budgets are checked where they are read; clamp anyway so that no value panics.
        let budget = if seconds.is_nan() { 0.0 } else { seconds.clamp(0.0, MAX_BUDGET_SECONDS) };
        let now = Instant::now();
        Stop { deadline: Some(now.checked_add(Duration::from_secs_f64(budget)).unwrap_or(now)), ..Default::default() }
    }

    /// Stop after `n` iterations.
    pub fn iterations(n: u64) -> Self {
        Stop { max_iterations: Some(n), ..Default::default() }
    }

    /// Also stop after `n` iterations.
    pub fn with_iterations(mut self, n: Option<u64>) -> Self {
        self.max_iterations = n;
        self
    }

    /// Also stop when `flag` is set.
    pub fn with_cancel(mut self, flag: Arc<AtomicBool>) -> Self {
        self.cancel = Some(flag);
        self
    }

    /// True when the search should stop after `iteration` iterations.
    #[inline]
    pub fn reached(&self, iteration: u64) -> bool {
        if self.max_iterations.is_some_and(|m| iteration >= m) {
            return true;
        }
        if self.cancelled() {
            return true;
        }
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// True when the cancel flag is set.
    #[inline]
    pub fn cancelled(&self) -> bool {
        self.cancel.as_ref().is_some_and(|c| c.load(Ordering::Relaxed))
    }

    /// A stop for one part of this run: after `seconds` from now (`None`: no deadline),
    /// with this stop's iteration limit and cancel flag.
    pub fn part(&self, seconds: Option<f64>) -> Stop {
        let deadline = seconds.and_then(|s| Stop::after(s).deadline);
        Stop { deadline, max_iterations: self.max_iterations, cancel: self.cancel.clone() }
    }

    /// Fraction of the budget used, in [0, 1] (time or iterations, whichever is further).
    pub fn progress(&self, started: Instant, iteration: u64) -> f64 {
        let mut p: f64 = 0.0;
        if let Some(m) = self.max_iterations {
            p = p.max(iteration as f64 / m.max(1) as f64);
        }
        if let Some(d) = self.deadline {
            let total = d.saturating_duration_since(started).as_secs_f64();
            if total > 0.0 {
                p = p.max(started.elapsed().as_secs_f64() / total);
            } else {
                p = 1.0;
            }
        }
        p.clamp(0.0, 1.0)
    }
}

/// A progress report of a running solver (sent on a channel; the GUI, the CLI progress
/// bar and tests consume the same stream).
#[derive(Clone, Debug)]
pub struct Progress {
    /// Iterations so far (of the reporting search thread).
    pub iteration: u64,
    /// Seconds since the start.
    pub elapsed: f64,
    /// Best objective so far.
    pub objective: f64,
    /// Its cycle time (largest busy time).
    pub cycle_time: f64,
    /// Its total busy time.
    pub total: f64,
    /// Its routes (clusters per vehicle).
    pub routes: Vec<Vec<u32>>,
}

impl Progress {
    /// The report for `plan`, evaluated under `weights`, at `iteration` of a run that
    /// began at `started`.
    pub fn of_plan<C: super::instance::NodeCost>(inst: &super::instance::Instance<C>, plan: &super::instance::Plan, weights: super::eval::Weights, iteration: u64, started: Instant) -> Progress {
        let e = super::eval::evaluate(inst, plan, weights);
        Progress {
            iteration,
            elapsed: started.elapsed().as_secs_f64(),
            objective: e.objective,
            cycle_time: e.cycle_time,
            total: e.total_busy,
            routes: plan.routes.iter().map(|r| r.clusters.clone()).collect(),
        }
    }
}

/// What a roadmap of step 3 reports while it grows (sent on its own channel, as
/// [`Progress`] is for the solver: the GUI draws the roadmap growing, the CLI may print
/// it). See [`Roadmap::set_progress`](crate::solve::plan::Roadmap::set_progress) and
/// [`Planner::new_reporting`](crate::solve::plan::Planner::new_reporting).
#[derive(Clone, Debug, PartialEq)]
pub struct RoadmapProgress {
    /// The robot's index in the cell.
    pub robot: usize,
    /// What the roadmap is doing.
    pub stage: RoadmapStage,
    /// Its nodes now.
    pub nodes: usize,
    /// The nodes it will have when the current sampling is done (= `nodes` otherwise).
    pub nodes_wanted: usize,
    /// Its edges now, of every state.
    pub edges: usize,
    /// Edges whose segment has been checked (valid or not).
    pub edges_checked: usize,
    /// Of those, the collision-free ones.
    pub edges_valid: usize,
    /// Seconds since the roadmap's build or load began.
    pub elapsed: f64,
}

impl std::fmt::Display for RoadmapProgress {
    /// One line for a progress display: what the roadmap does and how far it is, e.g.
    /// "sampling 3200 of 7000 configurations (0.4 s)".
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.stage {
            RoadmapStage::Sampling => write!(f, "sampling {} of {} configurations", self.nodes, self.nodes_wanted)?,
            RoadmapStage::Connected => write!(f, "{} nodes, {} edges", self.nodes, self.edges)?,
            RoadmapStage::Loaded => write!(f, "loaded from the cache: {} nodes, {} edges", self.nodes, self.edges)?,
            RoadmapStage::Validating => write!(f, "checking edges: {} of {} checked, {} collision-free", self.edges_checked, self.edges, self.edges_valid)?,
        }
        write!(f, " ({:.1} s)", self.elapsed)
    }
}

/// The stages a [`RoadmapProgress`] reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RoadmapStage {
    /// Sampling valid configurations (`nodes` of `nodes_wanted` so far).
    Sampling,
    /// The nodes joined to their nearest neighbours: a built or grown roadmap.
    Connected,
    /// Loaded from the disk cache.
    Loaded,
    /// Edges being checked (by a query, or by validating them all).
    Validating,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roadmap_progress_reads_as_one_line_per_stage() {
        let p = RoadmapProgress { robot: 0, stage: RoadmapStage::Sampling, nodes: 3200, nodes_wanted: 7000, edges: 0, edges_checked: 0, edges_valid: 0, elapsed: 0.42 };
        assert_eq!(p.to_string(), "sampling 3200 of 7000 configurations (0.4 s)");
        let p = RoadmapProgress { stage: RoadmapStage::Validating, nodes: 7000, edges: 44315, edges_checked: 100, edges_valid: 97, ..p };
        assert_eq!(p.to_string(), "checking edges: 100 of 44315 checked, 97 collision-free (0.4 s)");
        let p = RoadmapProgress { stage: RoadmapStage::Loaded, ..p };
        assert_eq!(p.to_string(), "loaded from the cache: 7000 nodes, 44315 edges (0.4 s)");
        let p = RoadmapProgress { stage: RoadmapStage::Connected, ..p };
        assert_eq!(p.to_string(), "7000 nodes, 44315 edges (0.4 s)");
    }
}
