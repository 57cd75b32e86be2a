//! Does the solution belong to the cell? Before anything is exported: every robot of
//! the solution is a robot of the cell (once), every path runs from the robot's home
//! back to it, every target point names a target of the cell that the robot may do,
//! and the robot's tool centre point is at that target (1 mm). These are what an
//! export needs to be right; `takt check` verifies a solution fully.

use super::ExportError;
use crate::cell::{Cell, CellRobot};
use crate::geom::Joints;
use crate::solution::{PointKind, RobotPath, Solution};

/// How far (metres) the TCP at a target point may be from the target.
const TARGET_TOL: f64 = 1e-3;
/// How far (radians, per joint) a home point may be from the cell's home.
const HOME_TOL: f64 = 1e-6;

/// The cell robot of every robot of the solution, in the solution's order, or every
/// reason why the solution does not belong to the cell.
pub(crate) fn robots_of<'a>(cell: &'a Cell, sol: &'a Solution) -> Result<Vec<(&'a CellRobot, &'a RobotPath)>, ExportError> {
    let mut problems = Vec::new();
    let mut out = Vec::with_capacity(sol.robots.len());
    let mut seen = vec![false; cell.robots.len()];
    for (i, rp) in sol.robots.iter().enumerate() {
        let at = format!("robots[{i}] ({})", rp.name);
        let Some(r) = cell.robot_index(&rp.name) else {
            let names: Vec<&str> = cell.robots.iter().map(|r| r.name.as_str()).collect();
            problems.push(format!("{at}: the cell has no robot {} (its robots: {})", rp.name, names.join(", ")));
            continue;
        };
        if std::mem::replace(&mut seen[r], true) {
            problems.push(format!("{at}: robot {} appears twice", rp.name));
            continue;
        }
        let before = problems.len();
        check_path(cell, &cell.robots[r], rp, &at, &mut problems);
        if problems.len() == before {
            out.push((&cell.robots[r], rp));
        }
    }
    if sol.robots.is_empty() {
        problems.push("the solution has no robots".into());
    }
    if problems.is_empty() {
        Ok(out)
    } else {
        Err(ExportError::NotInCell(problems))
    }
}

fn check_path(cell: &Cell, robot: &CellRobot, rp: &RobotPath, at: &str, problems: &mut Vec<String>) {
    let path = &rp.path;
    match (path.first(), path.last()) {
        (Some(first), Some(last)) => {
            for (i, p) in [(0, first), (path.len() - 1, last)] {
                if p.kind != PointKind::Home {
                    problems.push(format!("{at}.path[{i}]: a path starts and ends at home, found a {} point", kind_name(&p.kind)));
                }
            }
        }
        _ => problems.push(format!("{at}.path: empty (a robot that stays home has its home point)")),
    }
    for (i, p) in path.iter().enumerate() {
        // A controller would refuse (or, worse, try) a joint beyond its limits: the same
        // rule as `takt check`, so the two never disagree on a solution.
        if let Some((j, v)) = robot.model.limit_violation(&p.joints) {
            let info = &robot.model.joints[j];
            problems.push(format!(
                "{at}.path[{i}]: J{} = {}° is outside its limits {}°..{}°",
                j + 1,
                super::fixed(v.to_degrees(), 3),
                super::fixed(info.lower.to_degrees(), 1),
                super::fixed(info.upper.to_degrees(), 1)
            ));
            continue;
        }
        match &p.kind {
            PointKind::Home if !near(&p.joints, &robot.home) => {
                problems.push(format!("{at}.path[{i}]: home {} differs from the cell's home {} of {}", deg(&p.joints), deg(&robot.home), robot.name));
            }
            PointKind::Target(id) => check_target(cell, robot, id, &p.joints, &format!("{at}.path[{i}]"), problems),
            _ => {}
        }
    }
    for id in &rp.targets {
        if cell.target_index(id).is_none() {
            problems.push(format!("{at}.targets: the cell has no target {id}"));
        }
    }
}

fn check_target(cell: &Cell, robot: &CellRobot, id: &str, q: &Joints, at: &str, problems: &mut Vec<String>) {
    let Some(t) = cell.target_index(id) else {
        problems.push(format!("{at}: the cell has no target {id}"));
        return;
    };
    let target = &cell.targets[t];
    if !target.allows(&robot.name) {
        problems.push(format!("{at}: target {id} is not allowed for robot {}", robot.name));
    }
    let tcp = robot.tcp_in_world(q);
    let off = tcp.translation_distance(&target.pose);
    if off.is_nan() || off > TARGET_TOL {
        problems.push(format!("{at}: the tool centre point is {:.1} mm from target {id} (more than 1 mm)", off * 1000.0));
    }
}

fn near(a: &Joints, b: &Joints) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() <= HOME_TOL)
}

fn deg(q: &Joints) -> String {
    let v: Vec<String> = q.iter().map(|x| super::fixed(x.to_degrees(), 3)).collect();
    format!("[{}]", v.join(", "))
}

fn kind_name(k: &PointKind) -> &'static str {
    match k {
        PointKind::Home => "home",
        PointKind::Target(_) => "target",
        PointKind::Via => "via",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cell::{CellRobot, Target};
    use crate::solution::{PathPoint, SolverInfo};
    use std::path::Path;

    fn cell() -> (Cell, Joints) {
        let mut cell = Cell::new("c");
        let robot = CellRobot::from_model_name("R1", "fanuc-r2000ic-165f", Path::new(".")).unwrap();
        let q = [0.1, 0.2, -0.1, 0.3, -1.0, 0.5];
        let tcp = robot.model.fk_tcp(&q, &robot.tool);
        cell.robots.push(robot);
        cell.targets.push(Target::new("W1", tcp));
        (cell, q)
    }

    fn solution(points: Vec<PathPoint>, name: &str) -> Solution {
        Solution {
            cell: "c".into(),
            alpha: 1.0,
            beta: 1.0,
            objective: 0.0,
            cycle_time: 0.0,
            total_motion: 0.0,
            collision_free: false,
            metric: None,
            robots: vec![RobotPath { name: name.into(), motion_time: 0.0, busy_time: 0.0, targets: vec!["W1".into()], path: points }],
            interlocks: Vec::new(),
            solver: SolverInfo { name: "takt".into(), seed: 1, seconds: 0.0, iterations: 0, roadmaps_from_cache: None, planned_segments: None },
        }
    }

    fn point(kind: PointKind, joints: Joints) -> PathPoint {
        PathPoint::new(kind, joints, 0.1)
    }

    #[test]
    fn a_fitting_solution_passes() {
        let (cell, q) = cell();
        let sol = solution(vec![point(PointKind::Home, [0.0; 6]), point(PointKind::Target("W1".into()), q), point(PointKind::Home, [0.0; 6])], "R1");
        assert_eq!(robots_of(&cell, &sol).unwrap().len(), 1);
    }

    #[test]
    fn every_mismatch_is_named() {
        let (cell, q) = cell();
        let off = [q[0] + 0.1, q[1], q[2], q[3], q[4], q[5]];
        let sol = solution(vec![point(PointKind::Via, [0.0; 6]), point(PointKind::Target("W1".into()), off), point(PointKind::Target("W9".into()), q), point(PointKind::Home, [0.2; 6])], "R1");
        let ExportError::NotInCell(p) = robots_of(&cell, &sol).unwrap_err() else { panic!("not NotInCell") };
        let all = p.join("\n");
        assert!(all.contains("path[0]: a path starts and ends at home, found a via point"), "{all}");
        assert!(all.contains("path[1]: the tool centre point is") && all.contains("from target W1"), "{all}");
        assert!(all.contains("path[2]: the cell has no target W9"), "{all}");
        assert!(all.contains("path[3]: home") && all.contains("differs from the cell's home"), "{all}");
        let sol = solution(vec![point(PointKind::Home, [0.0; 6])], "R7");
        let e = robots_of(&cell, &sol).unwrap_err().to_string();
        assert!(e.contains("the cell has no robot R7 (its robots: R1)"), "{e}");
    }
}
