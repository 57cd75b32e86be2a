//! `takt check`: verifies a solution against its cell, independently of the solver.
//!
//! Entry point: [`check`], which returns a [`CheckReport`]. Nothing of the solver
//! (`crate::solve`) is used; the checks rest on the cell, the robot models (forward
//! kinematics, joint limits), the motion-time metric ([`MotionModel`]) and the collision
//! primitives of [`crate::collide`] (configuration queries of the arm only: the segments
//! are sampled here, not by [`World::segment_valid`], and the gun's approach-corridor
//! rule is applied here with its own code, `gun.rs`).
//!
//! # What is checked (CONTRACT.md "`takt check`")
//!
//! 1. **The solution belongs to the cell** ([`CheckReport::input_errors`], exit 2 on
//!    the command line): every robot name and every target id (in a path and in a
//!    `targets` list) is one of the cell's, and the collision world of the cell can be
//!    built. Everything else is an [error](CheckReport::errors) of the solution (exit 1).
//! 2. **Robots**: every robot of the cell appears exactly once. Any order is accepted;
//!    an order other than the cell's is a warning.
//! 3. **Targets**: every target of the cell is visited exactly once over all paths
//!    (missing and repeated ones reported by id, with where they are visited), by a
//!    robot its `robots` list allows.
//! 4. **Paths**: each path starts and ends with a `home` point at the robot's home
//!    configuration (every joint within [`HOME_TOL`]); every `home` point anywhere in
//!    the path is at the home configuration; the `targets` list is the order of the
//!    path's target points. A path of the single home point is a robot that stays home.
//! 5. **Poses**: the TCP (forward kinematics of the robot model with the cell's base and
//!    tool) at each target point is within [`POSITION_TOL`] (1 mm) of the target's
//!    position, and its orientation within [`ANGLE_TOL`] (0.1°) of the target frame's.
//!    For a target with a `spin_step` the check is *strict*, like the sampling the
//!    contract describes: the z (approach) axes must agree within 0.1°, and the turn of
//!    the tool about that axis must be one of the sampled angles `k·spin_step`
//!    (`k = 0 … ceil(360°/spin_step) − 1`, taken modulo 360°) within 0.1°; a turn between
//!    samples is an error even though the weld would be the same.
//! 6. **Joint limits**: every joint of every point (home, target, via) within the model's
//!    limits (with the kinematics' rounding slack); each joint outside is reported with
//!    robot, point, joint name, value and limits in degrees.
//! 7. **Collisions against the cell's obstacles** (and self-collision, which the
//!    configuration query includes): every segment — the straight line in joint space
//!    between consecutive path points — is sampled so finely that no point of the robot
//!    (gun included) moves more than [`SAMPLE_STEP`] (5 mm, half the collision module's
//!    own resolution) between samples: `n = ceil(D / 5 mm)` steps, with `D` the
//!    world's [`displacement_bound`](World::displacement_bound). Every sample is
//!    checked, the endpoints included (each path point once; a target point as its own
//!    target's configuration, below). The arm against the obstacles (full safety
//!    margin) and self-collision come from [`World::config_valid`] of a world built
//!    without the gun's obstacle tests ([`CollideOptions::gun_obstacles`] off); the gun
//!    against the obstacles is checked here, with this module's own geometry (`gun.rs`),
//!    under the **approach-corridor rule**: the part of the tip inside the corridor of a
//!    target at one of the segment's ends (both ends count, the same at every sample)
//!    ignores obstacles, the rest of the tip keeps the full margin, the gun body the
//!    margin times the share of the tip outside the corridors. Each target
//!    configuration is checked with its own target's corridor. A segment needing more
//!    than [`MAX_SAMPLES_PER_SEGMENT`] samples is reported as an error (it cannot come
//!    from a real robot's joint ranges) instead of being checked for ever. Each
//!    colliding segment is reported once, at its first colliding sample from the start,
//!    with what collides.
//! 8. **Times**: each `time_from_prev` equals the cell metric's time for the segment
//!    within [`TIME_TOL`] (1 ms); each robot's `motion_time` equals the sum of the
//!    recomputed segment times and `busy_time` that plus the process times of its
//!    targets, within 1 ms; `cycle_time` = max busy within 1 ms; `total_motion` = Σ motion
//!    within 1 ms per robot; `objective` = alpha·Σ busy + beta·max busy (the file's
//!    alpha and beta, which must be ≥ 0) within 1 ms·max(1, alpha·robots + beta) — the
//!    tolerance each term allows, summed. The file's figures are compared with the ones
//!    recomputed from the cell, so an error in one segment time also shows in its
//!    robot's motion time.
//! 9. **`collision_free`**: `true` in a file whose segments collide is one more error;
//!    `false` with colliding segments adds the error "the solution was not
//!    collision-checked by its solver"; `false` with every segment clear is only a
//!    [warning](CheckReport::warnings): the solution is valid (a `--no-plan` solve that
//!    happens to be clear).
//! 10. **Robot pairs, zones and the nominal timeline** (`robots.rs`, its own
//!     dense sampling): stretches of two robots that hold no common zone never come
//!     closer than the margin, the zone order cannot deadlock, the planned waits follow
//!     the interlocks.
//!
//! The name of the cell in the solution differing from the cell's is a warning: the
//! robots and targets decide whether the solution fits the cell.

mod gun;
pub mod robots;

use crate::cell::reach::spin_count;
use crate::cell::{Cell, CellRobot, Target};
use crate::collide::{CollideOptions, ToolModel, World};
use crate::geom::{joints_to_deg, wrap_angle, Joints};
use crate::motion::MotionModel;
use crate::solution::{PathPoint, PointKind, Solution};
use gun::Obstacles;
use rayon::prelude::*;
use serde_json::json;

/// Largest distance of the TCP from a target's position (metres; 1 mm).
pub const POSITION_TOL: f64 = 1e-3;

/// Largest orientation error at a target: of the whole frame, or of the approach axis
/// and of the spin about it (radians; 0.1°).
pub const ANGLE_TOL: f64 = 0.1 * std::f64::consts::PI / 180.0;

/// Largest difference of a home point's joints from the robot's home (radians).
pub const HOME_TOL: f64 = 1e-6;

/// Largest difference between a time in the file and its recomputed value (seconds; 1 ms).
pub const TIME_TOL: f64 = 1e-3;

/// The most any point of a robot moves between two checked samples of a segment
/// (metres; 5 mm).
pub const SAMPLE_STEP: f64 = 0.005;

/// The most samples one segment may need; a longer one is reported, not checked.
pub const MAX_SAMPLES_PER_SEGMENT: usize = 2_000_000;

/// The figures of one robot of the solution, recomputed from the cell.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotFigures {
    /// The robot's name.
    pub name: String,
    /// Sum of the recomputed segment times (seconds).
    pub motion_time: f64,
    /// Motion time plus the process times of its targets (seconds).
    pub busy_time: f64,
    /// Number of target points in its path.
    pub targets: usize,
}

/// The outcome of [`check`]: what is wrong, and the figures recomputed from the cell.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CheckReport {
    /// Why the solution does not belong to the cell or cannot be checked against it:
    /// unknown robot names, unknown target ids, a cell whose collision world cannot be
    /// built. Bad input (exit 2 on the command line).
    pub input_errors: Vec<String>,
    /// What is wrong with the solution (exit 1), one line each, naming the robot,
    /// target, point or segment.
    pub errors: Vec<String>,
    /// Remarks that do not make the solution invalid.
    pub warnings: Vec<String>,
    /// Per robot entry of the solution whose name is known, in the solution's order.
    pub robots: Vec<RobotFigures>,
    /// Largest recomputed busy time (seconds).
    pub cycle_time: f64,
    /// Sum of the recomputed motion times (seconds).
    pub total_motion: f64,
    /// `alpha · Σ busy + beta · max busy` from the recomputed figures and the file's
    /// alpha and beta.
    pub objective: f64,
    /// Segments checked for collisions.
    pub segments: usize,
    /// Configurations checked for collisions (segment samples and target configurations).
    pub samples: usize,
}

impl CheckReport {
    /// True when nothing is wrong: no input error and no error (warnings allowed).
    pub fn is_valid(&self) -> bool {
        self.input_errors.is_empty() && self.errors.is_empty()
    }

    /// Every error, input errors first.
    pub fn all_errors(&self) -> impl Iterator<Item = &String> {
        self.input_errors.iter().chain(&self.errors)
    }

    /// The JSON of `takt check --json`:
    /// `{"valid": bool, "errors": [...], "cycle_time": f, "total_motion": f}` with the
    /// recomputed figures (warnings are not part of it).
    pub fn to_json(&self) -> serde_json::Value {
        json!({
            "valid": self.is_valid(),
            "errors": self.all_errors().collect::<Vec<_>>(),
            "cycle_time": finite_or_zero(self.cycle_time),
            "total_motion": finite_or_zero(self.total_motion),
        })
    }
}

fn finite_or_zero(x: f64) -> f64 {
    if x.is_finite() {
        x
    } else {
        0.0
    }
}

/// A solution robot entry with a known cell robot.
struct Entry<'a> {
    /// Index in the solution's robots.
    index: usize,
    /// Index in the cell's robots.
    robot: usize,
    cell_robot: &'a CellRobot,
    /// The path's target points as cell target indices (`None`: unknown id).
    point_targets: Vec<Option<usize>>,
}

/// One segment to sample.
struct SegmentJob {
    entry: usize,
    /// Index of the segment's end point (the start is `to - 1`).
    to: usize,
    /// Check the start configuration too (the first segment of a path that does not
    /// start at a target).
    with_start: bool,
    /// Check the end configuration (not a target point, which is checked on its own).
    with_end: bool,
}

/// Checks `sol` against `cell` (see the [module docs](self) for every rule).
/// Never panics on the content of either.
pub fn check(cell: &Cell, sol: &Solution) -> CheckReport {
    let mut rep = CheckReport::default();
    if sol.cell != cell.name {
        rep.warnings.push(format!("the solution is for a cell named \"{}\", this cell is named \"{}\"", sol.cell, cell.name));
    }
    let entries = map_robots(cell, sol, &mut rep);
    check_target_ids(cell, sol, &entries, &mut rep);
    check_visits(cell, sol, &entries, &mut rep);
    for e in &entries {
        check_path_shape(sol, e, &mut rep);
        check_points(cell, sol, e, &mut rep);
    }
    check_times(cell, sol, &entries, &mut rep);
    check_collisions(cell, sol, &entries, &mut rep);
    if rep.input_errors.is_empty() {
        if let Ok(world) = World::new(cell) {
            rep.errors.extend(robots::check_robot_pairs(cell, sol, &world));
        }
    }
    rep
}

/// `path[3] (target W002)`.
fn point_label(path: &[PathPoint], i: usize) -> String {
    match path.get(i).map(|p| &p.kind) {
        Some(PointKind::Home) => format!("path[{i}] (home)"),
        Some(PointKind::Via) => format!("path[{i}] (via)"),
        Some(PointKind::Target(id)) => format!("path[{i}] (target {id})"),
        None => format!("path[{i}]"),
    }
}

/// `x ≤ tol`, false for NaN (a NaN deviation is never within tolerance).
fn within(x: f64, tol: f64) -> bool {
    x <= tol
}

fn deg(x: f64) -> f64 {
    x.to_degrees()
}

fn fmt_joints_deg(q: &Joints) -> String {
    let d = joints_to_deg(q);
    let parts: Vec<String> = d.iter().map(|v| format!("{v:.3}")).collect();
    format!("[{}]", parts.join(", "))
}

fn names(list: impl IntoIterator<Item = impl AsRef<str>>) -> String {
    let v: Vec<String> = list.into_iter().map(|s| s.as_ref().to_string()).collect();
    if v.is_empty() {
        "none".to_string()
    } else {
        v.join(", ")
    }
}

/// Maps the solution's robots onto the cell's: unknown names are input errors, a robot
/// twice or missing an error, another order a warning.
fn map_robots<'a>(cell: &'a Cell, sol: &Solution, rep: &mut CheckReport) -> Vec<Entry<'a>> {
    let mut entries = Vec::new();
    let mut first_seen: Vec<Option<usize>> = vec![None; cell.robots.len()];
    for (i, rp) in sol.robots.iter().enumerate() {
        let Some(r) = cell.robot_index(&rp.name) else {
            rep.input_errors.push(format!("robots[{i}]: unknown robot \"{}\" (the cell's robots are {})", rp.name, names(cell.robots.iter().map(|r| &r.name))));
            continue;
        };
        match first_seen[r] {
            Some(first) => rep.errors.push(format!("robot {}: appears more than once in the solution (robots[{first}] and robots[{i}])", rp.name)),
            None => first_seen[r] = Some(i),
        }
        let point_targets = rp
            .path
            .iter()
            .filter_map(|p| match &p.kind {
                PointKind::Target(id) => Some(cell.target_index(id)),
                _ => None,
            })
            .collect();
        entries.push(Entry { index: i, robot: r, cell_robot: &cell.robots[r], point_targets });
    }
    for (r, seen) in first_seen.iter().enumerate() {
        if seen.is_none() {
            rep.errors.push(format!("robot {}: missing from the solution (every robot of the cell needs its path, at least its home point)", cell.robots[r].name));
        }
    }
    let order: Vec<usize> = entries.iter().map(|e| e.robot).collect();
    if rep.errors.is_empty() && order.len() == cell.robots.len() && order.windows(2).any(|w| w[0] > w[1]) {
        rep.warnings.push(format!("the robots are not in the cell's order ({} instead of {})", names(entries.iter().map(|e| &e.cell_robot.name)), names(cell.robots.iter().map(|r| &r.name))));
    }
    entries
}

/// Unknown target ids in paths and `targets` lists are input errors.
fn check_target_ids(cell: &Cell, sol: &Solution, entries: &[Entry<'_>], rep: &mut CheckReport) {
    let known = || {
        let ids: Vec<&str> = cell.targets.iter().map(|t| t.id.as_str()).take(20).collect();
        let more = if cell.targets.len() > 20 { format!(", … ({} in all)", cell.targets.len()) } else { String::new() };
        format!("{}{more}", names(ids))
    };
    for e in entries {
        let rp = &sol.robots[e.index];
        for (i, p) in rp.path.iter().enumerate() {
            if let PointKind::Target(id) = &p.kind {
                if cell.target_index(id).is_none() {
                    rep.input_errors.push(format!("robot {}: path[{i}]: unknown target \"{id}\" (the cell's targets are {})", rp.name, known()));
                }
            }
        }
        for (k, id) in rp.targets.iter().enumerate() {
            if cell.target_index(id).is_none() {
                rep.input_errors.push(format!("robot {}: targets[{k}]: unknown target \"{id}\" (the cell's targets are {})", rp.name, known()));
            }
        }
    }
}

/// Every target exactly once, by an allowed robot.
fn check_visits(cell: &Cell, sol: &Solution, entries: &[Entry<'_>], rep: &mut CheckReport) {
    // Per cell target: (robot name, point index) of each visit.
    let mut visits: Vec<Vec<(String, usize)>> = vec![Vec::new(); cell.targets.len()];
    for e in entries {
        let rp = &sol.robots[e.index];
        for (i, p) in rp.path.iter().enumerate() {
            let PointKind::Target(id) = &p.kind else { continue };
            let Some(t) = cell.target_index(id) else { continue };
            visits[t].push((rp.name.clone(), i));
            let target = &cell.targets[t];
            if !target.allows(&rp.name) {
                let allowed = target.robots.as_deref().map(|l| names(l.iter())).unwrap_or_default();
                rep.errors.push(format!("target {id}: done by robot {} at path[{i}], which the target's robots list does not allow (allowed: {allowed})", rp.name));
            }
        }
    }
    for (t, v) in visits.iter().enumerate() {
        let id = &cell.targets[t].id;
        match v.len() {
            0 => rep.errors.push(format!("target {id}: not visited by any robot")),
            1 => {}
            n => {
                let at: Vec<String> = v.iter().map(|(r, i)| format!("robot {r} path[{i}]")).collect();
                rep.errors.push(format!("target {id}: visited {n} times ({})", at.join(", ")));
            }
        }
    }
}

/// Home at both ends (and wherever a home point is), the `targets` list.
fn check_path_shape(sol: &Solution, e: &Entry<'_>, rep: &mut CheckReport) {
    let rp = &sol.robots[e.index];
    let robot = e.cell_robot;
    let path = &rp.path;
    if path.is_empty() {
        rep.errors.push(format!("robot {}: the path is empty (it must start and end at the robot's home)", rp.name));
    } else {
        for (i, what) in [(0, "start"), (path.len() - 1, "end")] {
            if path[i].kind != PointKind::Home {
                rep.errors.push(format!("robot {}: the path must {what} at home, but {} is not a home point", rp.name, point_label(path, i)));
            }
        }
        for (i, p) in path.iter().enumerate() {
            if p.kind != PointKind::Home {
                continue;
            }
            let off: Vec<String> =
                (0..6).filter(|&j| !within((p.joints[j] - robot.home[j]).abs(), HOME_TOL)).map(|j| format!("J{} is {:.4}° instead of {:.4}°", j + 1, deg(p.joints[j]), deg(robot.home[j]))).collect();
            if !off.is_empty() {
                rep.errors.push(format!("robot {}: {} is not the robot's home configuration: {}", rp.name, point_label(path, i), off.join(", ")));
            }
        }
    }
    let in_path: Vec<&str> = path
        .iter()
        .filter_map(|p| match &p.kind {
            PointKind::Target(id) => Some(id.as_str()),
            _ => None,
        })
        .collect();
    if in_path.len() != rp.targets.len() || in_path.iter().zip(&rp.targets).any(|(a, b)| *a != b) {
        rep.errors.push(format!("robot {}: the targets list [{}] is not the order of the path's target points [{}]", rp.name, rp.targets.join(", "), in_path.join(", ")));
    }
}

/// Joint limits of every point, the TCP pose of every target point.
fn check_points(cell: &Cell, sol: &Solution, e: &Entry<'_>, rep: &mut CheckReport) {
    let rp = &sol.robots[e.index];
    let robot = e.cell_robot;
    let model = &robot.model;
    for (i, p) in rp.path.iter().enumerate() {
        for (j, info) in model.joints.iter().enumerate() {
            let v = p.joints[j];
            let slack = crate::robot::ik::LIMIT_SLACK;
            if !(v >= info.lower - slack && v <= info.upper + slack) {
                rep.errors.push(format!(
                    "robot {}: {}: joint J{} ({}) = {:.3}° is outside its limits [{:.3}°, {:.3}°]",
                    rp.name,
                    point_label(&rp.path, i),
                    j + 1,
                    info.name,
                    deg(v),
                    deg(info.lower),
                    deg(info.upper)
                ));
            }
        }
        let PointKind::Target(id) = &p.kind else { continue };
        let Some(t) = cell.target_index(id) else { continue };
        if let Some(msg) = pose_error(robot, &cell.targets[t], &p.joints) {
            rep.errors.push(format!("robot {}: {}: {msg} (joints {})", rp.name, point_label(&rp.path, i), fmt_joints_deg(&p.joints)));
        }
    }
}

/// Why the TCP of `robot` at `q` is not on `target`, if it is not.
fn pose_error(robot: &CellRobot, target: &Target, q: &Joints) -> Option<String> {
    let tcp = robot.tcp_in_world(q);
    if !tcp.is_finite() {
        return Some("forward kinematics gives no finite pose".into());
    }
    let mut what = Vec::new();
    let d = tcp.translation_distance(&target.pose);
    if !within(d, POSITION_TOL) {
        let p = tcp.translation * 1000.0;
        what.push(format!("the TCP is {:.3} mm from the target (at [{:.1}, {:.1}, {:.1}] mm; tolerance {} mm)", d * 1000.0, p.x, p.y, p.z, POSITION_TOL * 1000.0));
    }
    let steps = spin_count(target.spin_step);
    if steps <= 1 {
        let a = tcp.rotation_distance(&target.pose);
        if !within(a, ANGLE_TOL) {
            what.push(format!("the tool orientation is {:.3}° off the target's (tolerance {}°)", deg(a), deg(ANGLE_TOL)));
        }
    } else {
        let z = tcp.z_axis().angle_between(target.pose.z_axis());
        if !within(z, ANGLE_TOL) {
            what.push(format!("the approach (z) axis is {:.3}° off the target's (tolerance {}°)", deg(z), deg(ANGLE_TOL)));
        } else {
            // The TCP's x axis in the target frame: the turn about the approach axis.
            let rel = target.pose.rotation.transpose() * tcp.rotation;
            let spin = rel.x_axis.y.atan2(rel.x_axis.x);
            let (best, off) = target.spin_angles().map(|a| (a, wrap_angle(spin - a).abs())).fold((0.0, f64::INFINITY), |acc, x| if x.1 < acc.1 { x } else { acc });
            if !within(off, ANGLE_TOL) {
                let step = target.spin_step.unwrap_or(0.0);
                what.push(format!(
                    "the tool is turned {:.3}° about the approach axis, not a multiple of the spin step {}° (nearest sample {:.3}°, {:.3}° off; tolerance {}°)",
                    deg(spin),
                    round6(deg(step)),
                    deg(best),
                    deg(off),
                    deg(ANGLE_TOL)
                ));
            }
        }
    }
    (!what.is_empty()).then(|| what.join("; "))
}

fn round6(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

/// Segment times, motion and busy times, cycle time, total motion, objective.
fn check_times(cell: &Cell, sol: &Solution, entries: &[Entry<'_>], rep: &mut CheckReport) {
    for (name, w) in [("alpha", sol.alpha), ("beta", sol.beta)] {
        if !(w.is_finite() && w >= 0.0) {
            rep.errors.push(format!("{name} = {w}: the weights must be numbers ≥ 0"));
        }
    }
    if let Some(m) = sol.metric.filter(|&m| m != cell.settings.metric) {
        rep.errors.push(format!("metric: the solution's times are under the {m} metric, but the cell's settings.metric is {} (solve again, or set the cell's metric to {m})", cell.settings.metric));
    }
    for e in entries {
        let rp = &sol.robots[e.index];
        let robot = e.cell_robot;
        let mm = MotionModel::new(cell.settings.metric, &robot.model);
        let mut motion = 0.0;
        for i in 1..rp.path.len() {
            let t = mm.time(&rp.path[i - 1].joints, &rp.path[i].joints);
            motion += t;
            let file = rp.path[i].time_from_prev;
            if !within((file - t).abs(), TIME_TOL) {
                rep.errors.push(format!(
                    "robot {}: {}: time_from_prev is {:.4} s, but the cell's {} metric gives {:.4} s for the segment from {}",
                    rp.name,
                    point_label(&rp.path, i),
                    file,
                    cell.settings.metric,
                    t,
                    point_label(&rp.path, i - 1)
                ));
            }
        }
        let process: f64 = e.point_targets.iter().flatten().map(|&t| cell.targets[t].process_time).sum();
        let waits: f64 = rp.path.iter().map(|p| p.wait).sum();
        let busy = motion + process + waits;
        if !within((rp.motion_time - motion).abs(), TIME_TOL) {
            rep.errors.push(format!("robot {}: motion_time is {:.4} s, but its segments take {:.4} s", rp.name, rp.motion_time, motion));
        }
        // With a target unknown to the cell (an input error) its process time is unknown.
        let known = e.point_targets.iter().all(Option::is_some);
        if known && !within((rp.busy_time - busy).abs(), TIME_TOL) {
            rep.errors.push(format!("robot {}: busy_time is {:.4} s, but motion {:.4} s + process {:.4} s + waits {:.4} s = {:.4} s", rp.name, rp.busy_time, motion, process, waits, busy));
        }
        rep.robots.push(RobotFigures { name: rp.name.clone(), motion_time: motion, busy_time: busy, targets: e.point_targets.len() });
    }
    let sum_busy: f64 = rep.robots.iter().map(|r| r.busy_time).sum();
    rep.cycle_time = rep.robots.iter().map(|r| r.busy_time).fold(0.0, f64::max);
    rep.total_motion = rep.robots.iter().map(|r| r.motion_time).sum();
    rep.objective = sol.alpha * sum_busy + sol.beta * rep.cycle_time;
    if !rep.input_errors.is_empty() {
        // Robots or targets unknown to the cell: the totals cannot be compared.
        return;
    }
    let n = rep.robots.len().max(1) as f64;
    let figures = [
        ("cycle_time", sol.cycle_time, rep.cycle_time, TIME_TOL, "the largest busy time"),
        ("total_motion", sol.total_motion, rep.total_motion, TIME_TOL * n, "the sum of the motion times"),
        ("objective", sol.objective, rep.objective, TIME_TOL * (sol.alpha.abs() * n + sol.beta.abs()).max(1.0), "alpha·Σ busy + beta·max busy"),
    ];
    for (name, file, ours, tol, what) in figures {
        if !within((file - ours).abs(), tol) {
            let extra = if name == "objective" { format!(" with alpha {} and beta {}", sol.alpha, sol.beta) } else { String::new() };
            rep.errors.push(format!("{name} is {file:.4}, but {what}{extra} is {ours:.4}"));
        }
    }
}

/// The collision world of the arm and self-collision, the gun's own obstacle geometry.
struct Checker<'a> {
    cell: &'a Cell,
    world: World,
    obstacles: Obstacles,
    /// Per cell robot: its gun (flange frame).
    guns: Vec<ToolModel>,
}

impl<'a> Checker<'a> {
    /// The checker of `cell`; `Err` says why it cannot be built (an input error).
    fn new(cell: &'a Cell) -> Result<Checker<'a>, String> {
        let world = World::with_options(cell, CollideOptions { gun_obstacles: false, ..CollideOptions::default() }).map_err(|e| e.to_string())?;
        let obstacles = Obstacles::new(cell)?;
        let guns = (0..cell.robots.len()).map(|r| world.tool_model(r).copied().unwrap_or(ToolModel { body: None, tip: None })).collect();
        Ok(Checker { cell, world, obstacles, guns })
    }

    /// Whether robot `robot` at `q` is clear with the corridors of the cell targets
    /// `targets`.
    fn clear(&self, robot: usize, q: &Joints, targets: &[usize]) -> bool {
        self.world.config_valid(robot, q, None) && self.gun_contact(robot, q, targets).is_none()
    }

    /// What the gun of robot `robot` at `q` hits under the corridor rule of `targets`.
    fn gun_contact(&self, robot: usize, q: &Joints, targets: &[usize]) -> Option<String> {
        let frames: Vec<&Target> = targets.iter().map(|&t| &self.cell.targets[t]).collect();
        self.obstacles.gun_contact(&self.cell.robots[robot], &self.guns[robot], q, &frames)
    }

    /// What robot `robot` at `q` collides with, for a message.
    fn contacts_text(&self, robot: usize, q: &Joints, targets: &[usize]) -> String {
        let mut c: Vec<String> = self.world.config_contacts(robot, q, None).iter().map(|c| c.to_string()).collect();
        c.extend(self.gun_contact(robot, q, targets));
        if c.is_empty() {
            "it collides".to_string()
        } else {
            c.join(", ")
        }
    }
}

/// Target configurations and densely sampled segments against the obstacles.
fn check_collisions(cell: &Cell, sol: &Solution, entries: &[Entry<'_>], rep: &mut CheckReport) {
    let checker = match Checker::new(cell) {
        Ok(c) => c,
        Err(e) => {
            rep.input_errors.push(format!("the cell's collision world cannot be built: {e}"));
            return;
        }
    };
    let mut collisions = 0usize;
    // Target configurations, each at its own target.
    for e in entries {
        let rp = &sol.robots[e.index];
        for (i, p) in rp.path.iter().enumerate() {
            let PointKind::Target(id) = &p.kind else { continue };
            let Some(t) = cell.target_index(id) else { continue };
            rep.samples += 1;
            if !checker.clear(e.robot, &p.joints, &[t]) {
                collisions += 1;
                rep.errors.push(format!("robot {}: {}: the target configuration collides: {}", rp.name, point_label(&rp.path, i), checker.contacts_text(e.robot, &p.joints, &[t])));
            }
        }
    }
    // Segments (and a lone home point).
    let mut jobs = Vec::new();
    for (k, e) in entries.iter().enumerate() {
        let path = &sol.robots[e.index].path;
        if let [p] = path.as_slice() {
            rep.samples += 1;
            if !matches!(p.kind, PointKind::Target(_)) && !checker.clear(e.robot, &p.joints, &[]) {
                collisions += 1;
                rep.errors.push(format!("robot {}: {}: the configuration collides: {}", sol.robots[e.index].name, point_label(path, 0), checker.contacts_text(e.robot, &p.joints, &[])));
            }
        }
        for to in 1..path.len() {
            jobs.push(SegmentJob { entry: k, to, with_start: to == 1 && !matches!(path[0].kind, PointKind::Target(_)), with_end: !matches!(path[to].kind, PointKind::Target(_)) });
        }
    }
    rep.segments = jobs.len();
    let results: Vec<(usize, Option<String>)> = jobs.par_iter().map(|job| check_segment(&checker, sol, &entries[job.entry], job)).collect();
    for (samples, err) in results {
        rep.samples += samples;
        if let Some(msg) = err {
            collisions += 1;
            rep.errors.push(msg);
        }
    }
    if collisions > 0 {
        if sol.collision_free {
            rep.errors.push(format!("the file says collision_free: true, but {collisions} configurations or segments collide"));
        } else {
            rep.errors.push(format!("collision_free is false: the solution was not collision-checked by its solver, and {collisions} configurations or segments collide"));
        }
    } else if !sol.collision_free && rep.segments > 0 {
        rep.warnings.push("the file says collision_free: false (not collision-checked by its solver), but every segment checked clear".to_string());
    }
}

/// Samples one segment; returns the samples checked and the error of its first
/// colliding sample.
fn check_segment(checker: &Checker<'_>, sol: &Solution, e: &Entry<'_>, job: &SegmentJob) -> (usize, Option<String>) {
    let rp = &sol.robots[e.index];
    let path = &rp.path;
    let (a, b) = (&path[job.to - 1].joints, &path[job.to].joints);
    let label = || format!("robot {}: segment {} → {}", rp.name, point_label(path, job.to - 1), point_label(path, job.to));
    let d = checker.world.displacement_bound(e.robot, a, b);
    let n_f = (d / SAMPLE_STEP).ceil().max(1.0);
    if !(n_f.is_finite() && n_f <= MAX_SAMPLES_PER_SEGMENT as f64) {
        return (0, Some(format!("{}: too long to check: its robot points move up to {:.1} m, more than {MAX_SAMPLES_PER_SEGMENT} samples of {} mm", label(), d, SAMPLE_STEP * 1000.0)));
    }
    let n = n_f as usize;
    // The targets at the segment's ends: their corridors hold at every sample.
    let end_target = |i: usize| match &path[i].kind {
        PointKind::Target(id) => checker.cell.target_index(id),
        _ => None,
    };
    let ends: Vec<usize> = [end_target(job.to - 1), end_target(job.to)].into_iter().flatten().collect();
    let first = if job.with_start { 0 } else { 1 };
    let last = if job.with_end { n } else { n - 1 };
    let mut samples = 0;
    for i in first..=last {
        let q: Joints = if i == n {
            *b
        } else if i == 0 {
            *a
        } else {
            let s = i as f64 / n as f64;
            std::array::from_fn(|j| a[j] + (b[j] - a[j]) * s)
        };
        samples += 1;
        if !checker.clear(e.robot, &q, &ends) {
            let place = if i == 0 {
                format!("at its start {}", point_label(path, job.to - 1))
            } else if i == n {
                format!("at its end {}", point_label(path, job.to))
            } else {
                format!("{:.1}% of the way (sample {i} of {n})", 100.0 * i as f64 / n as f64)
            };
            return (samples, Some(format!("{} collides {place}: {} (joints {})", label(), checker.contacts_text(e.robot, &q, &ends), fmt_joints_deg(&q))));
        }
    }
    (samples, None)
}
