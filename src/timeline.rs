//! A solution's cycle on the shared clock: every robot moving along its joint path (via
//! points included) with the cell's motion model, dwelling at each target for its
//! process time, waiting where the plan says, and idle at home once its work is done.
//! The app's playback, its Gantt chart and `takt record` all read this one timeline.

use crate::cell::Cell;
use crate::geom::Joints;
use crate::motion::MotionModel;
use crate::solution::{PointKind, Solution};

/// What a robot does during a stretch of the cycle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Activity {
    /// Moving between two path points.
    Motion,
    /// At a target, for its process time.
    Process,
    /// Standing at a path point for a planned interlock wait.
    Wait,
    /// Done, waiting at home for the cycle to end.
    Idle,
}

/// One stretch of a robot's cycle.
#[derive(Clone, Debug, PartialEq)]
pub struct Span {
    /// Start, seconds from the cycle start.
    pub start: f64,
    /// End, seconds.
    pub end: f64,
    /// What happens.
    pub activity: Activity,
    /// Joints at the start and at the end.
    pub from: Joints,
    /// Joints at the end.
    pub to: Joints,
    /// The target id, for a process span and a motion that ends at a target.
    pub target: Option<String>,
}

/// What one robot does at an instant.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum RobotState<'a> {
    /// Moving along its path.
    Moving,
    /// At a target for its process time (the target id).
    Welding(&'a str),
    /// Standing for interlock zones (their names; empty for a plain planned wait).
    Waiting(Vec<&'a str>),
    /// Done (or not started), at home.
    Idle,
}

impl std::fmt::Display for RobotState<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RobotState::Moving => f.write_str("moving"),
            RobotState::Welding(id) => write!(f, "welding {id}"),
            RobotState::Waiting(z) if z.is_empty() => f.write_str("waiting"),
            RobotState::Waiting(z) => write!(f, "waiting for {}", z.join(", ")),
            RobotState::Idle => f.write_str("at home"),
        }
    }
}

/// One robot's timeline.
#[derive(Clone, Debug)]
pub struct RobotTimeline {
    /// Robot index in the cell.
    pub robot: usize,
    /// Motion model (the cell's metric and this robot's limits).
    pub model: MotionModel,
    /// Its spans in time order, covering `[0, cycle]`.
    pub spans: Vec<Span>,
    /// Its home configuration.
    pub home: Joints,
    /// The stretches it holds interlock zones, in time order (from the departure at
    /// the point that acquires a zone to the arrival at the point that releases it).
    pub holds: Vec<Hold>,
}

/// A stretch of the cycle in which a robot holds one interlock zone.
#[derive(Clone, Debug, PartialEq)]
pub struct Hold {
    /// The zone's name.
    pub zone: String,
    /// Acquired (the robot leaves the acquiring point), seconds.
    pub start: f64,
    /// Released (the robot arrives at the releasing point), seconds.
    pub end: f64,
}

/// The cycle of a solution, ready to be played.
#[derive(Clone, Debug)]
pub struct Timeline {
    /// Per robot of the cell, in cell order.
    pub robots: Vec<RobotTimeline>,
    /// Cycle time: when the slowest robot is back home.
    pub cycle: f64,
}

impl Timeline {
    /// The timeline of `solution` in `cell`, or `None` when the solution does not fit
    /// the cell (another robot list, unknown target ids).
    pub fn new(cell: &Cell, solution: &Solution) -> Option<Timeline> {
        if solution.robots.len() != cell.robots.len() {
            return None;
        }
        let mut robots = Vec::with_capacity(cell.robots.len());
        let mut cycle: f64 = 0.0;
        for (r, (robot, path)) in cell.robots.iter().zip(&solution.robots).enumerate() {
            if robot.name != path.name {
                return None;
            }
            let model = MotionModel::new(cell.settings.metric, &robot.model);
            let mut spans = Vec::new();
            let mut t = 0.0;
            let mut prev = path.path.first().map(|p| p.joints).unwrap_or(robot.home);
            let (mut holds, mut open): (Vec<Hold>, Vec<(String, f64)>) = (Vec::new(), Vec::new());
            // A wait at the first point (home) comes before the first motion: the robot
            // holds at home until its zones are granted.
            if let Some(first) = path.path.first().filter(|p| p.wait > 0.0) {
                spans.push(Span { start: 0.0, end: first.wait, activity: Activity::Wait, from: prev, to: prev, target: None });
                t = first.wait;
            }
            if let Some(first) = path.path.first() {
                open.extend(first.acquire.iter().map(|z| (z.clone(), t)));
            }
            for p in path.path.iter().skip(1) {
                let target = match &p.kind {
                    PointKind::Target(id) => Some(id.clone()),
                    _ => None,
                };
                let dt = p.time_from_prev.max(0.0);
                spans.push(Span { start: t, end: t + dt, activity: Activity::Motion, from: prev, to: p.joints, target: target.clone() });
                t += dt;
                for z in &p.release {
                    if let Some(k) = open.iter().position(|(o, _)| o == z) {
                        let (zone, start) = open.swap_remove(k);
                        holds.push(Hold { zone, start, end: t });
                    }
                }
                if let Some(id) = target {
                    let process = cell.target_index(&id).map(|i| cell.targets[i].process_time)?;
                    if process > 0.0 {
                        spans.push(Span { start: t, end: t + process, activity: Activity::Process, from: p.joints, to: p.joints, target: Some(id) });
                        t += process;
                    }
                }
                if p.wait > 0.0 {
                    spans.push(Span { start: t, end: t + p.wait, activity: Activity::Wait, from: p.joints, to: p.joints, target: None });
                    t += p.wait;
                }
                open.extend(p.acquire.iter().map(|z| (z.clone(), t)));
                prev = p.joints;
            }
            // A zone never released (not a valid solution) is held to the end.
            holds.extend(open.into_iter().map(|(zone, start)| Hold { zone, start, end: t }));
            holds.sort_by(|a, b| a.start.total_cmp(&b.start).then(a.zone.cmp(&b.zone)));
            cycle = cycle.max(t);
            robots.push(RobotTimeline { robot: r, model, spans, home: prev, holds });
        }
        for rt in &mut robots {
            let end = rt.spans.last().map_or(0.0, |s| s.end);
            if end < cycle {
                let home = rt.home;
                rt.spans.push(Span { start: end, end: cycle, activity: Activity::Idle, from: home, to: home, target: None });
            }
        }
        Some(Timeline { robots, cycle })
    }

    /// The zones each robot holds at time `t`: `(robot index, zone names)` for the
    /// robots that hold any.
    pub fn holding(&self, t: f64) -> Vec<(usize, Vec<&str>)> {
        self.robots
            .iter()
            .filter_map(|r| {
                let z: Vec<&str> = r.holds.iter().filter(|h| h.start <= t && t < h.end).map(|h| h.zone.as_str()).collect();
                (!z.is_empty()).then_some((r.robot, z))
            })
            .collect()
    }

    /// The first time (sampled every `step` seconds from 0 to the cycle's end) at which
    /// each pair of robots comes closer than the world's safety margin on this
    /// timeline: `(robot a, robot b, t)`, a < b, by time. For a plan whose robots
    /// ignore each other (`--coordination off`) this says where they would meet if run
    /// as planned; it samples, so it may miss a brush shorter than a step.
    pub fn first_contacts(&self, world: &crate::collide::World, step: f64) -> Vec<(usize, usize, f64)> {
        let n = self.robots.len();
        let mut found: Vec<Option<f64>> = vec![None; n * n];
        let steps = if step > 0.0 && step.is_finite() { (self.cycle / step).ceil().min(1e6) as usize } else { 0 };
        for k in 0..=steps {
            let t = (k as f64 * step).min(self.cycle);
            let poses = self.poses(t);
            for a in 0..n {
                for b in a + 1..n {
                    if found[a * n + b].is_none() && !world.robot_robot_valid(self.robots[a].robot, &poses[a], self.robots[b].robot, &poses[b]) {
                        found[a * n + b] = Some(t);
                    }
                }
            }
        }
        let mut out: Vec<(usize, usize, f64)> = (0..n * n).filter_map(|k| found[k].map(|t| (self.robots[k / n].robot, self.robots[k % n].robot, t))).collect();
        out.sort_by(|x, y| x.2.total_cmp(&y.2));
        out
    }

    /// Which of `cell`'s targets are finished at time `t`, in cell order.
    pub fn welded(&self, cell: &Cell, t: f64) -> Vec<bool> {
        let mut done = vec![false; cell.targets.len()];
        for id in self.robots.iter().flat_map(|r| r.welded(t)) {
            if let Some(i) = cell.target_index(id) {
                done[i] = true;
            }
        }
        done
    }

    /// Every robot's joints at time `t` (clamped to the cycle).
    pub fn poses(&self, t: f64) -> Vec<Joints> {
        self.robots.iter().map(|r| r.pose(t)).collect()
    }
}

impl RobotTimeline {
    /// The joints at time `t`.
    pub fn pose(&self, t: f64) -> Joints {
        let Some(first) = self.spans.first() else { return self.home };
        if t <= first.start {
            return first.from;
        }
        // Spans are sorted: binary search the one holding t.
        let i = self.spans.partition_point(|s| s.end < t).min(self.spans.len() - 1);
        let s = &self.spans[i];
        match s.activity {
            Activity::Motion => self.model.interpolate(&s.from, &s.to, t - s.start),
            Activity::Process | Activity::Wait | Activity::Idle => s.to,
        }
    }

    /// What the robot does at time `t`, for captions and the app's status line.
    pub fn state(&self, t: f64) -> RobotState<'_> {
        let Some(s) = self.span_at(t) else { return RobotState::Idle };
        match s.activity {
            Activity::Motion => RobotState::Moving,
            Activity::Process => RobotState::Welding(s.target.as_deref().unwrap_or("")),
            // The zones granted when the wait ends are the ones it waits for.
            Activity::Wait => RobotState::Waiting(self.holds.iter().filter(|h| h.start == s.end).map(|h| h.zone.as_str()).collect()),
            Activity::Idle => RobotState::Idle,
        }
    }

    /// The joint path travelled by time `t`: the path points passed, then the pose at
    /// `t` (drawn as the tool path so far).
    pub fn travelled(&self, t: f64) -> Vec<Joints> {
        let mut out = Vec::new();
        for s in &self.spans {
            if out.is_empty() {
                out.push(s.from);
            }
            if s.start >= t {
                break;
            }
            if s.activity == Activity::Motion {
                out.push(if s.end <= t { s.to } else { self.model.interpolate(&s.from, &s.to, t - s.start) });
            }
        }
        out
    }

    /// The targets this robot has finished by time `t` (arrived and, where the target
    /// has a process time, done with it), by id.
    pub fn welded(&self, t: f64) -> impl Iterator<Item = &str> {
        self.spans.iter().enumerate().filter_map(move |(i, s)| {
            let id = s.target.as_deref()?;
            let finished = match s.activity {
                Activity::Process => s.end <= t,
                // An arrival with no process span after it is the weld itself.
                Activity::Motion => s.end <= t && self.spans.get(i + 1).is_none_or(|n| n.activity != Activity::Process),
                _ => false,
            };
            finished.then_some(id)
        })
    }

    /// The span at time `t`.
    pub fn span_at(&self, t: f64) -> Option<&Span> {
        let i = self.spans.partition_point(|s| s.end < t);
        self.spans.get(i)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solution::{PathPoint, RobotPath, SolverInfo};

    fn one_robot_solution(cell: &Cell) -> Solution {
        let home = cell.robots[0].home;
        let mut q = home;
        q[0] += 0.5;
        let id = cell.targets[0].id.clone();
        let path = vec![PathPoint::new(PointKind::Home, home, 0.0), PathPoint::new(PointKind::Target(id.clone()), q, 1.0), PathPoint::new(PointKind::Home, home, 1.0)];
        let mut robots = vec![RobotPath { name: cell.robots[0].name.clone(), motion_time: 2.0, busy_time: 2.0, targets: vec![id], path }];
        for r in &cell.robots[1..] {
            robots.push(RobotPath { name: r.name.clone(), motion_time: 0.0, busy_time: 0.0, targets: vec![], path: vec![PathPoint::new(PointKind::Home, r.home, 0.0)] });
        }
        Solution {
            cell: cell.name.clone(),
            alpha: 1.0,
            beta: 1.0,
            objective: 0.0,
            cycle_time: 2.0,
            total_motion: 2.0,
            collision_free: false,
            metric: None,
            robots,
            interlocks: Vec::new(),
            solver: SolverInfo { name: "test".into(), seed: 1, seconds: 0.0, iterations: 0, roadmaps_from_cache: None, planned_segments: None },
        }
    }

    #[test]
    fn robots_share_one_clock_and_idle_at_home() {
        let mut cell = crate::cell::demo::load("p1").unwrap();
        cell.targets[0].process_time = 0.5;
        let sol = one_robot_solution(&cell);
        let tl = Timeline::new(&cell, &sol).unwrap();
        assert!((tl.cycle - 2.5).abs() < 1e-12);
        let r0 = &tl.robots[0];
        // At the target during the process time.
        let at = r0.pose(1.25);
        assert!((at[0] - (cell.robots[0].home[0] + 0.5)).abs() < 1e-9);
        assert_eq!(r0.span_at(1.25).unwrap().activity, Activity::Process);
        // The others idle for the whole cycle.
        assert_eq!(tl.robots[1].span_at(1.0).unwrap().activity, Activity::Idle);
        assert_eq!(tl.robots[1].pose(1.0), cell.robots[1].home);
        // Home again at the end.
        assert_eq!(r0.pose(10.0), cell.robots[0].home);
    }

    /// A robot that waits at home for its zones starts moving only after the wait, and
    /// the cycle includes it (the solution's busy time does).
    #[test]
    fn a_wait_at_home_comes_before_the_first_motion() {
        let cell = crate::cell::demo::load("p1").unwrap();
        let mut sol = one_robot_solution(&cell);
        sol.robots[0].path[0].wait = 3.0;
        let tl = Timeline::new(&cell, &sol).unwrap();
        assert!((tl.cycle - 5.0).abs() < 1e-12, "{}", tl.cycle);
        let r0 = &tl.robots[0];
        assert_eq!(r0.span_at(1.0).unwrap().activity, Activity::Wait);
        assert_eq!(r0.pose(2.9), cell.robots[0].home);
        assert_eq!(r0.span_at(3.5).unwrap().activity, Activity::Motion);
    }

    #[test]
    fn a_zone_is_held_from_the_departure_after_the_wait_to_the_arrival_at_its_release() {
        let cell = crate::cell::demo::load("p1").unwrap();
        let mut sol = one_robot_solution(&cell);
        sol.robots[0].path[0].wait = 3.0;
        sol.robots[0].path[0].acquire = vec!["Z1".into()];
        sol.robots[0].path[1].release = vec!["Z1".into()];
        let tl = Timeline::new(&cell, &sol).unwrap();
        let process = cell.targets[0].process_time;
        assert_eq!(tl.robots[0].holds, vec![Hold { zone: "Z1".into(), start: 3.0, end: 4.0 }]);
        assert!(tl.holding(2.9).is_empty(), "waiting holds nothing");
        assert_eq!(tl.holding(3.5), vec![(0, vec!["Z1"])]);
        assert!(tl.holding(4.0 + process + 0.01).is_empty(), "released on arrival");
    }

    #[test]
    fn states_travelled_path_and_welded_targets_follow_the_clock() {
        let mut cell = crate::cell::demo::load("p1").unwrap();
        cell.targets[0].process_time = 0.5;
        let mut sol = one_robot_solution(&cell);
        sol.robots[0].path[0].wait = 1.0;
        sol.robots[0].path[0].acquire = vec!["Z1".into()];
        sol.robots[0].path[1].release = vec!["Z1".into()];
        let tl = Timeline::new(&cell, &sol).unwrap();
        let r0 = &tl.robots[0];
        // Wait 0–1 s (for Z1), move 1–2 s, weld 2–2.5 s, move home 2.5–3.5 s.
        assert_eq!(r0.state(0.5), RobotState::Waiting(vec!["Z1"]));
        assert_eq!(r0.state(1.5), RobotState::Moving);
        assert_eq!(r0.state(2.2), RobotState::Welding(&cell.targets[0].id));
        assert_eq!(r0.state(2.2).to_string(), format!("welding {}", cell.targets[0].id));
        assert_eq!(tl.robots[1].state(1.0), RobotState::Idle);
        assert_eq!(r0.travelled(0.5).len(), 1, "nothing travelled while waiting");
        let half = r0.travelled(1.5);
        assert_eq!(half.len(), 2);
        assert_eq!(half[1], r0.pose(1.5));
        assert_eq!(r0.travelled(10.0).len(), 3);
        let target = cell.target_index(&cell.targets[0].id).unwrap();
        assert!(!tl.welded(&cell, 2.2)[target], "not finished while welding");
        assert!(tl.welded(&cell, 2.6)[target]);
        assert_eq!(tl.welded(&cell, 2.6).iter().filter(|&&w| w).count(), 1);
    }

    #[test]
    fn two_robots_meeting_on_the_clock_are_found_at_the_first_contact() {
        let cell = crate::solve::testing::facing_pair(4500.0);
        // Both swing from home to the meeting pose (tools touch at the zero
        // configuration) in 1 s and back; R2 starts 0.5 s late.
        let home = cell.robots[0].home;
        let path = |delay: f64| {
            let mut p = vec![PathPoint::new(PointKind::Home, home, 0.0)];
            if delay > 0.0 {
                p[0].wait = delay;
            }
            p.push(PathPoint::new(PointKind::Via, [0.0; 6], 1.0));
            p.push(PathPoint::new(PointKind::Home, home, 1.0));
            p
        };
        let mut sol = one_robot_solution(&crate::cell::demo::load("p1").unwrap());
        sol.robots = ["R1", "R2"].iter().zip([0.0, 0.5]).map(|(n, d)| RobotPath { name: n.to_string(), motion_time: 2.0, busy_time: 2.0 + d, targets: vec![], path: path(d) }).collect();
        let tl = Timeline::new(&cell, &sol).unwrap();
        let world = crate::collide::World::new(&cell).unwrap();
        let meets = tl.first_contacts(&world, 0.01);
        assert_eq!(meets.len(), 1, "{meets:?}");
        let (a, b, t) = meets[0];
        assert_eq!((a, b), (0, 1));
        // The poses at t collide, 10 ms earlier they do not.
        let (p, q) = (tl.poses(t), tl.poses(t - 0.01));
        assert!(!world.robot_robot_valid(0, &p[0], 1, &p[1]) && world.robot_robot_valid(0, &q[0], 1, &q[1]), "t = {t}");
        assert!(t > 0.5 && t < 2.5, "{t}");
    }

    #[test]
    fn a_solution_of_another_cell_has_no_timeline() {
        let cell = crate::cell::demo::load("p1").unwrap();
        let mut sol = one_robot_solution(&cell);
        sol.robots[0].path[1].kind = PointKind::Target("nope".into());
        assert!(Timeline::new(&cell, &sol).is_none());
    }
}
