//! Every robot's roadmap behind one thread-safe planner: queries of different edges run
//! in parallel on a shared roadmap, and a roadmap grows (under its write lock) only when
//! a query finds no path on it as it is.

use super::{PlanError, PlanResult, PlanStatus, QueryLimits, Roadmap, RoadmapParams};
use crate::cell::Cell;
use crate::collide::World;
use crate::geom::Joints;
use crate::solve::stop::RoadmapProgress;
use std::path::{Path, PathBuf};
use std::sync::mpsc::Sender;
use std::sync::{RwLock, RwLockReadGuard};

/// The roadmaps of every robot of a cell and the collision world they were built for.
/// [`Planner::plan`] takes `&self` and may be called from many threads at once.
pub struct Planner<'w> {
    world: &'w World,
    maps: Vec<RwLock<Roadmap>>,
    limits: QueryLimits,
}

impl<'w> Planner<'w> {
    /// Loads or builds ([`Roadmap::load_or_build`]) the roadmap of every robot of `cell`
    /// with `params`, `world` being the cell's collision world. Also returns, per robot,
    /// whether its roadmap came from the cache.
    pub fn new(cell: &Cell, world: &'w World, params: &RoadmapParams, limits: QueryLimits, cache_dir: Option<&Path>) -> Result<(Planner<'w>, Vec<bool>), PlanError> {
        Planner::new_reporting(cell, world, params, limits, cache_dir, None)
    }

    /// [`Planner::new`] with every roadmap reporting to `progress` while it is built or
    /// loaded, and later while queries check its edges or grow it
    /// ([`Roadmap::set_progress`]); the reports name the robot.
    pub fn new_reporting(
        cell: &Cell,
        world: &'w World,
        params: &RoadmapParams,
        limits: QueryLimits,
        cache_dir: Option<&Path>,
        progress: Option<Sender<RoadmapProgress>>,
    ) -> Result<(Planner<'w>, Vec<bool>), PlanError> {
        limits.check()?;
        let mut maps = Vec::with_capacity(cell.robots.len());
        let mut cached = Vec::with_capacity(cell.robots.len());
        for robot in 0..cell.robots.len() {
            let (map, hit) = Roadmap::load_or_build_reporting(cell, world, robot, params, cache_dir, progress.clone())?;
            maps.push(RwLock::new(map));
            cached.push(hit);
        }
        Ok((Planner { world, maps, limits }, cached))
    }

    /// The planner over roadmaps built elsewhere (`maps[i]` must be robot `i`'s).
    pub fn from_roadmaps(world: &'w World, maps: Vec<Roadmap>, limits: QueryLimits) -> Planner<'w> {
        Planner { world, maps: maps.into_iter().map(RwLock::new).collect(), limits }
    }

    /// The limits every query runs with.
    pub fn limits(&self) -> &QueryLimits {
        &self.limits
    }

    /// Sends every roadmap's reports to `progress` from now on (`None`: none).
    pub fn set_progress(&mut self, progress: Option<Sender<RoadmapProgress>>) {
        for lock in &mut self.maps {
            lock.get_mut().unwrap_or_else(|e| e.into_inner()).set_progress(progress.clone());
        }
    }

    /// This planner with its queries giving up at `deadline` (the interference-aware
    /// search plans the new edges of many candidate plans and must end with its
    /// budget). A roadmap still grows where it has no path, as in the pipeline: the
    /// search's moves put targets on robots and configurations whose neighbourhood the
    /// roadmap may not cover yet.
    pub fn bounded(&self, deadline: Option<std::time::Instant>) -> Bounded<'_, 'w> {
        let mut limits = self.limits.clone();
        limits.stop.deadline = match (limits.stop.deadline, deadline) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
        // The aware search asks thousands of queries, many of which fail for good (a
        // configuration its neighbours block); growing past the limit at each would fill
        // the headroom and slow every later query, and a failed edge there only rejects
        // a candidate.
        limits.grow_past_limit = false;
        Bounded { planner: self, limits, per_query: None }
    }

    /// Replaces the limits (a new deadline for the next round, say).
    pub fn set_limits(&mut self, limits: QueryLimits) {
        self.limits = limits;
    }

    /// A path of robot `robot` from `a` to `b` (see [`Roadmap::query`]); `exempt` names
    /// the targets at the two ends. Runs on the roadmap as it is (shared with other
    /// threads); grows it only when that gives [`PlanStatus::NoPath`]. An unknown robot
    /// gives [`PlanStatus::BadQuery`].
    pub fn plan(&self, robot: usize, a: &Joints, b: &Joints, exempt: [Option<usize>; 2]) -> PlanResult {
        self.plan_with(robot, a, b, exempt, &self.limits)
    }

    /// [`Planner::plan`] under other limits than the planner's own.
    pub fn plan_with(&self, robot: usize, a: &Joints, b: &Joints, exempt: [Option<usize>; 2], limits: &QueryLimits) -> PlanResult {
        let Some(lock) = self.maps.get(robot) else {
            return PlanResult::failed(PlanStatus::BadQuery, Default::default());
        };
        let first = {
            let map = lock.read().unwrap_or_else(|e| e.into_inner());
            let r = map.query_fixed(self.world, a, b, exempt, limits);
            map.report_validating();
            if r.status != PlanStatus::NoPath || map.node_count() >= limits.hard_cap() {
                return r;
            }
            r
        };
        let mut map = lock.write().unwrap_or_else(|e| e.into_inner());
        let mut r = map.query(self.world, a, b, exempt, limits);
        map.report_validating();
        r.stats.checks += first.stats.checks;
        r.stats.seconds += first.stats.seconds;
        r
    }

    /// Sends every roadmap's state as a [`RoadmapStage::Validating`](crate::solve::plan::RoadmapStage)
    /// report now (when it reports anywhere): the pipeline does after each round.
    pub fn report(&self) {
        for lock in &self.maps {
            lock.read().unwrap_or_else(|e| e.into_inner()).report(crate::solve::stop::RoadmapStage::Validating);
        }
    }

    /// Robot `robot`'s roadmap (read access; blocks growth while held).
    pub fn roadmap(&self, robot: usize) -> Option<RwLockReadGuard<'_, Roadmap>> {
        self.maps.get(robot).map(|l| l.read().unwrap_or_else(|e| e.into_inner()))
    }

    /// Saves every roadmap that changed since it was built, loaded or saved to cache
    /// folder `dir`; returns the files written.
    pub fn save_changed(&self, dir: &Path) -> Result<Vec<PathBuf>, PlanError> {
        let mut written = Vec::new();
        for lock in &self.maps {
            let map = lock.read().unwrap_or_else(|e| e.into_inner());
            if map.is_dirty() {
                written.push(map.save(dir)?);
            }
        }
        Ok(written)
    }

    /// The roadmaps, robot by robot.
    pub fn into_roadmaps(self) -> Vec<Roadmap> {
        self.maps.into_iter().map(|l| l.into_inner().unwrap_or_else(|e| e.into_inner())).collect()
    }
}

impl PlanResult {
    /// The via points and the motion time of an [`Exact`](PlanStatus::Exact) result;
    /// `None` otherwise.
    pub fn found(self) -> Option<(Vec<Joints>, f64)> {
        self.status.is_exact().then_some((self.via, self.time))
    }
}

/// A [`Planner`] whose queries give up at a deadline ([`Planner::bounded`]).
pub struct Bounded<'p, 'w> {
    planner: &'p Planner<'w>,
    limits: QueryLimits,
    per_query: Option<std::time::Duration>,
}

impl Bounded<'_, '_> {
    /// A path as [`Planner::plan`], under the deadline (and the per-query limit, when
    /// set: the query gives up with [`PlanStatus::Timeout`] that long after it began).
    pub fn plan(&self, robot: usize, a: &Joints, b: &Joints, exempt: [Option<usize>; 2]) -> PlanResult {
        let Some(cap) = self.per_query else { return self.planner.plan_with(robot, a, b, exempt, &self.limits) };
        let mut limits = self.limits.clone();
        let end = std::time::Instant::now() + cap;
        limits.stop.deadline = Some(limits.stop.deadline.map_or(end, |d| d.min(end)));
        self.planner.plan_with(robot, a, b, exempt, &limits)
    }

    /// The same planner with every query also giving up `seconds` after it began (a
    /// search that tries many candidate plans must not spend its budget on one hard
    /// edge; finite seconds > 0, else no such limit).
    pub fn each_within(mut self, seconds: f64) -> Self {
        self.per_query = (seconds.is_finite() && seconds > 0.0).then(|| std::time::Duration::from_secs_f64(seconds.min(1.0e6)));
        self
    }
}
