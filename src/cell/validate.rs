//! Structural checks of a cell, in memory or fresh from a file: names and ids,
//! numbers, ranges, joint limits of the homes. Every problem is collected, each
//! located by a field path in the file's terms and explained in the file's units
//! (mm, degrees), e.g. `targets[2] (id "W003").xyz[1]: not a finite number (NaN)`.
//!
//! Location strings: `format`, `name`, `robots[i] (name "R1").field`,
//! `targets[i] (id "W001").field`, `obstacles[i] (name "body").box.size[2]`,
//! `settings.field`; array elements as `field[k]`. Reachability is not checked here
//! (see [`super::reach`]).

use super::error::{Problem, Report};
use super::{Cell, Obstacle, ObstacleShape, Settings, Target};
use crate::geom::{Joints, Pose, MM_PER_M};
use crate::robot::ik::LIMIT_SLACK;
use crate::robot::RobotModel;
use std::collections::HashMap;
use std::f64::consts::TAU;

/// The longest solve budget a cell may ask for (30 days; the solver's own limit,
/// `solve::stop::MAX_BUDGET_SECONDS`, which the cell layer cannot import).
const MAX_SETTINGS_SECONDS: f64 = 30.0 * 86_400.0;

/// The finest spin step accepted (0.1°, so at most 3,600 samples about an axis).
const MIN_SPIN_STEP: f64 = 0.1 * std::f64::consts::PI / 180.0;

/// Largest spin step (radians): one full turn, with rounding slack.
const MAX_SPIN_STEP: f64 = TAU * (1.0 + 1e-12);

/// `robots[i] (name "R1")`, or `robots[i]` for an empty name.
pub fn robot_location(index: usize, name: &str) -> String {
    labelled("robots", index, "name", name)
}

/// `targets[i] (id "W001")`, or `targets[i]` for an empty id.
pub fn target_location(index: usize, id: &str) -> String {
    labelled("targets", index, "id", id)
}

/// `obstacles[i] (name "body")`, or `obstacles[i]` for an empty name.
pub fn obstacle_location(index: usize, name: &str) -> String {
    labelled("obstacles", index, "name", name)
}

fn labelled(section: &str, index: usize, key: &str, label: &str) -> String {
    if label.is_empty() {
        format!("{section}[{index}]")
    } else {
        format!("{section}[{index}] ({key} {label:?})")
    }
}

/// What the checks need to know of a robot (its model may have failed to load).
pub(crate) struct RobotFacts<'a> {
    pub(crate) name: &'a str,
    pub(crate) model: Option<&'a RobotModel>,
    pub(crate) base: &'a Pose,
    pub(crate) home: &'a Joints,
    pub(crate) tool: &'a Pose,
}

/// Every structural problem of `cell`, in file order.
pub(crate) fn validate_cell(cell: &Cell) -> Vec<Problem> {
    let robots: Vec<RobotFacts> = cell.robots.iter().map(|r| RobotFacts { name: &r.name, model: Some(&r.model), base: &r.base, home: &r.home, tool: &r.tool }).collect();
    let mut report = Report::default();
    check_all(&robots, &cell.targets, &cell.obstacles, &cell.settings, &mut report);
    report.into_sorted()
}

/// The problems `new` targets would bring into `cell`: each target's own problems and
/// ids clashing with the cell's or with each other. Located as the targets would be
/// once appended (`targets[len + k]`).
pub(crate) fn check_new_targets(cell: &Cell, new: &[Target]) -> Vec<Problem> {
    let all: Vec<&Target> = cell.targets.iter().chain(new).collect();
    let names: Vec<&str> = cell.robots.iter().map(|r| r.name.as_str()).collect();
    let mut report = Report::default();
    check_targets(&all, &names, cell.targets.len(), &mut report);
    report.into_sorted()
}

/// Runs every check on the parts of a cell.
pub(crate) fn check_all(robots: &[RobotFacts], targets: &[Target], obstacles: &[Obstacle], settings: &Settings, report: &mut Report) {
    check_robots(robots, report);
    let names: Vec<&str> = robots.iter().map(|r| r.name).collect();
    let targets: Vec<&Target> = targets.iter().collect();
    check_targets(&targets, &names, 0, report);
    check_obstacles(obstacles, report);
    check_settings(settings, report);
}

fn check_robots(robots: &[RobotFacts], report: &mut Report) {
    let mut first: HashMap<&str, usize> = HashMap::new();
    for (i, r) in robots.iter().enumerate() {
        let loc = robot_location(i, r.name);
        if r.name.trim().is_empty() {
            report.push(format!("{loc}.name"), "empty name");
        } else if let Some(&j) = first.get(r.name) {
            report.push(format!("{loc}.name"), format!("duplicate robot name {:?}, also {}", r.name, robot_location(j, r.name)));
        } else {
            first.insert(r.name, i);
        }
        check_pose(report, &format!("{loc}.base.xyz"), &format!("{loc}.base.wpr"), r.base);
        check_pose(report, &format!("{loc}.tool.xyz"), &format!("{loc}.tool.wpr"), r.tool);
        for (j, &q) in r.home.iter().enumerate() {
            let at = format!("{loc}.home[{j}]");
            if !q.is_finite() {
                report.push(at, not_finite(q));
            } else if let Some(model) = r.model {
                let info = &model.joints[j];
                if q < info.lower - LIMIT_SLACK || q > info.upper + LIMIT_SLACK {
                    report.push(
                        at,
                        format!(
                            "J{} ({}) = {}° is outside its limits {}° to {}° (model {})",
                            j + 1,
                            info.name,
                            num(q.to_degrees()),
                            num(info.lower.to_degrees()),
                            num(info.upper.to_degrees()),
                            model.name
                        ),
                    );
                }
            }
        }
    }
}

/// Checks `targets[from..]` (duplicates are looked for against all of them).
fn check_targets(targets: &[&Target], robot_names: &[&str], from: usize, report: &mut Report) {
    let mut first: HashMap<&str, usize> = HashMap::new();
    for (i, t) in targets.iter().enumerate() {
        let loc = target_location(i, &t.id);
        let duplicate_of = if t.id.trim().is_empty() {
            None
        } else if let Some(&j) = first.get(t.id.as_str()) {
            Some(j)
        } else {
            first.insert(&t.id, i);
            None
        };
        if i < from {
            continue;
        }
        if t.id.trim().is_empty() {
            report.push(format!("{loc}.id"), "empty id");
        }
        if let Some(j) = duplicate_of {
            report.push(format!("{loc}.id"), format!("duplicate id {:?}, also {}", t.id, target_location(j, &t.id)));
        }
        check_pose(report, &format!("{loc}.xyz"), &format!("{loc}.wpr"), &t.pose);
        if !t.process_time.is_finite() {
            report.push(format!("{loc}.process_time"), not_finite(t.process_time));
        } else if t.process_time < 0.0 {
            report.push(format!("{loc}.process_time"), format!("must not be negative (found {} s)", num(t.process_time)));
        }
        if let Some(list) = &t.robots {
            check_robot_list(report, &loc, list, robot_names);
        }
        if let Some(step) = t.spin_step {
            if !step.is_finite() {
                report.push(format!("{loc}.spin_step"), not_finite(step));
            } else if !(MIN_SPIN_STEP..=MAX_SPIN_STEP).contains(&step) {
                // Every step is an IK candidate: below 0.1° a target would have thousands.
                report.push(format!("{loc}.spin_step"), format!("must be from 0.1° to 360° (found {}°)", num(step.to_degrees())));
            }
        }
    }
}

fn check_robot_list(report: &mut Report, loc: &str, list: &[String], robot_names: &[&str]) {
    if list.is_empty() {
        report.push(format!("{loc}.robots"), "the list is empty, so no robot may do this target (leave \"robots\" out to allow every robot)");
    }
    for (k, name) in list.iter().enumerate() {
        let at = format!("{loc}.robots[{k}]");
        if !robot_names.contains(&name.as_str()) {
            let mut known: Vec<&str> = Vec::new();
            for n in robot_names {
                if !known.contains(n) {
                    known.push(n);
                }
            }
            let known = if known.is_empty() { "the cell has no robots".to_string() } else { format!("robots in the cell: {}", known.join(", ")) };
            report.push(at, format!("unknown robot {name:?} ({known})"));
        } else if list[..k].contains(name) {
            report.push(at, format!("robot {name:?} is listed twice"));
        }
    }
}

fn check_obstacles(obstacles: &[Obstacle], report: &mut Report) {
    for (i, o) in obstacles.iter().enumerate() {
        let loc = obstacle_location(i, &o.name);
        match &o.shape {
            ObstacleShape::Box { pose, size } => {
                check_pose(report, &format!("{loc}.box.center"), &format!("{loc}.box.wpr"), pose);
                for (k, s) in size.to_array().into_iter().enumerate() {
                    check_length(report, &format!("{loc}.box.size[{k}]"), s);
                }
            }
            ObstacleShape::Cylinder { pose, radius, length } => {
                check_pose(report, &format!("{loc}.cylinder.center"), &format!("{loc}.cylinder.wpr"), pose);
                check_length(report, &format!("{loc}.cylinder.radius"), *radius);
                check_length(report, &format!("{loc}.cylinder.length"), *length);
            }
            ObstacleShape::Mesh { file, pose, unit, .. } => {
                if file.trim().is_empty() {
                    report.push(format!("{loc}.mesh"), "empty file name");
                }
                check_pose(report, &format!("{loc}.pose.xyz"), &format!("{loc}.pose.wpr"), pose);
                if !unit.is_finite() {
                    report.push(format!("{loc}.scale"), not_finite(*unit * MM_PER_M));
                } else if *unit <= 0.0 {
                    report.push(format!("{loc}.scale"), format!("must be positive (found {})", num(*unit * MM_PER_M)));
                }
            }
        }
    }
}

fn check_settings(s: &Settings, report: &mut Report) {
    let mut weights_ok = true;
    for (key, v) in [("alpha", s.alpha), ("beta", s.beta)] {
        if !v.is_finite() {
            report.push(format!("settings.{key}"), not_finite(v));
            weights_ok = false;
        } else if v < 0.0 {
            report.push(format!("settings.{key}"), format!("must not be negative (found {})", num(v)));
            weights_ok = false;
        }
    }
    if weights_ok && s.alpha == 0.0 && s.beta == 0.0 {
        report.push("settings", "alpha and beta are both 0; at least one weight must be positive");
    }
    if !s.safety_margin.is_finite() {
        report.push("settings.safety_margin", not_finite(s.safety_margin));
    } else if s.safety_margin < 0.0 {
        report.push("settings.safety_margin", format!("must not be negative (found {} mm)", num(s.safety_margin * MM_PER_M)));
    }
    if !s.seconds.is_finite() {
        report.push("settings.seconds", not_finite(s.seconds));
    } else if s.seconds <= 0.0 {
        report.push("settings.seconds", format!("must be more than 0 (found {} s)", num(s.seconds)));
    } else if s.seconds > MAX_SETTINGS_SECONDS {
        report.push("settings.seconds", format!("must be at most {} s, 30 days (found {} s)", num(MAX_SETTINGS_SECONDS), num(s.seconds)));
    }
    // The corridor must hold the gun tip (10 mm radius, 100 mm long: the collision
    // module's TIP_RADIUS and TOOL_STANDOFF) and stay a local rule (≤ 1 m).
    for (key, v, lo) in [("approach_radius", s.approach_radius, 0.010), ("approach_depth", s.approach_depth, 0.100)] {
        if !v.is_finite() {
            report.push(format!("settings.{key}"), not_finite(v));
        } else if !(lo..=1.0).contains(&v) {
            report.push(format!("settings.{key}"), format!("must be from {} mm to 1000 mm (found {} mm)", num(lo * MM_PER_M), num(v * MM_PER_M)));
        }
    }
}

/// A length that must be positive (metres; reported in mm).
fn check_length(report: &mut Report, at: &str, v: f64) {
    if !v.is_finite() {
        report.push(at, not_finite(v));
    } else if v <= 0.0 {
        report.push(at, format!("must be positive (found {} mm)", num(v * MM_PER_M)));
    }
}

/// Checks a pose's numbers: translation components at `xyz_loc[k]`, the rotation at
/// `wpr_loc` (finite, orthonormal, determinant +1).
fn check_pose(report: &mut Report, xyz_loc: &str, wpr_loc: &str, pose: &Pose) {
    for (k, v) in pose.translation.to_array().into_iter().enumerate() {
        if !v.is_finite() {
            report.push(format!("{xyz_loc}[{k}]"), not_finite(v));
        }
    }
    let r = pose.rotation;
    if !r.is_finite() {
        report.push(wpr_loc, "not a finite rotation (a number in it is not finite)");
    } else {
        let off = (r.transpose() * r - glam::DMat3::IDENTITY).to_cols_array().iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if off > 1e-6 || r.determinant() < 0.0 {
            report.push(wpr_loc, "not a rotation (the matrix is not orthonormal with determinant +1)");
        }
    }
}

fn not_finite(v: f64) -> String {
    format!("not a finite number ({v})")
}

/// A number for messages: at most 3 decimals, no trailing zeros.
pub(crate) fn num(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.') } else { &s };
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cell::{CellRobot, Metric};
    use glam::DVec3;

    fn robot(name: &str) -> CellRobot {
        CellRobot::from_model_name(name, "kuka-kr6-r700-sixx", std::path::Path::new(".")).unwrap()
    }

    fn locations(problems: &[Problem]) -> Vec<&str> {
        problems.iter().map(|p| p.location.as_str()).collect()
    }

    #[test]
    fn a_fine_cell_has_no_problems() {
        let mut cell = Cell::new("ok");
        cell.robots.push(robot("R1"));
        cell.targets.push(Target::new("A", Pose::from_xyz_wpr([400.0, 0.0, 300.0], [180.0, 0.0, 0.0])));
        assert_eq!(cell.validate(), []);
    }

    #[test]
    fn in_memory_nonsense_is_all_reported() {
        let mut cell = Cell::new("bad");
        let mut r = robot("R1");
        r.home[2] = 4.0; // beyond J3's limits
        r.base.translation.y = f64::NAN;
        cell.robots.push(r);
        cell.robots.push(robot("R1"));
        let mut t = Target::new("", Pose::IDENTITY);
        t.process_time = -1.0;
        t.spin_step = Some(0.0);
        t.robots = Some(vec!["R1".into(), "R9".into(), "R1".into()]);
        cell.targets.push(t);
        let mut t = Target::new("B", Pose::IDENTITY);
        t.pose.rotation.x_axis.x = 2.0;
        cell.targets.push(t.clone());
        cell.targets.push(t);
        cell.obstacles.push(Obstacle { name: "b".into(), shape: ObstacleShape::Box { pose: Pose::IDENTITY, size: DVec3::new(1.0, 0.0, -1.0) } });
        cell.obstacles.push(Obstacle { name: String::new(), shape: ObstacleShape::Cylinder { pose: Pose::IDENTITY, radius: f64::INFINITY, length: 1.0 } });
        cell.settings = Settings { alpha: 0.0, beta: 0.0, metric: Metric::Trapezoid, safety_margin: -0.01, seed: 3, seconds: 0.0, ..Settings::default() };
        let problems = cell.validate();
        assert_eq!(
            locations(&problems),
            [
                "robots[0] (name \"R1\").base.xyz[1]",
                "robots[0] (name \"R1\").home[2]",
                "robots[1] (name \"R1\").name",
                "targets[0].id",
                "targets[0].process_time",
                "targets[0].robots[1]",
                "targets[0].robots[2]",
                "targets[0].spin_step",
                "targets[1] (id \"B\").wpr",
                "targets[2] (id \"B\").id",
                "targets[2] (id \"B\").wpr",
                "obstacles[0] (name \"b\").box.size[1]",
                "obstacles[0] (name \"b\").box.size[2]",
                "obstacles[1].cylinder.radius",
                "settings",
                "settings.safety_margin",
                "settings.seconds",
            ],
            "{problems:#?}"
        );
        let home = &problems[1].message;
        assert!(home.contains("J3") && home.contains("outside its limits") && home.contains('°'), "{home}");
        assert!(problems[2].message.contains("also robots[0]"));
        assert!(problems[9].message.contains("also targets[1]"));
        assert!(problems[5].message.contains("unknown robot \"R9\"") && problems[5].message.contains("R1"));
        assert!(problems[15].message.contains("-10 mm"));
    }

    #[test]
    fn a_cell_can_go_to_a_worker_thread() {
        fn send_sync<T: Send + Sync>() {}
        send_sync::<Cell>();
    }

    #[test]
    fn numbers_for_messages() {
        assert_eq!(num(180.0), "180");
        assert_eq!(num(-79.00000001), "-79");
        assert_eq!(num(12.3456), "12.346");
        assert_eq!(num(-0.0001), "0");
    }
}
