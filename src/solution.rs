//! The solution: per robot the targets in order and the joint-space path through them
//! (home → targets and via points → home), with times and the objective figures, on one
//! shared clock: planned waits at path points and the interlock zones robots acquire and
//! release. The file is `takt-solution/2` (CONTRACT.md "Solution file" and "The shared
//! timeline …"): joints in degrees (URDF convention), times in seconds; `takt-solution/1`
//! files read as solutions with no waits and no zones. Inside, joints are radians.

use crate::geom::{joints_from_deg, joints_to_deg, Joints};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The solution file's format tag.
pub const SOLUTION_FORMAT: &str = "takt-solution/2";

/// The earlier format tag, still read (no waits, no interlocks).
pub const SOLUTION_FORMAT_V1: &str = "takt-solution/1";

/// What a path point is.
#[derive(Clone, Debug, PartialEq)]
pub enum PointKind {
    /// The robot's home configuration (first and last point).
    Home,
    /// A target, by id.
    Target(String),
    /// A via point inserted by the path planner.
    Via,
}

impl PointKind {
    /// The file's name of the kind.
    pub fn name(&self) -> &'static str {
        match self {
            PointKind::Home => "home",
            PointKind::Target(_) => "target",
            PointKind::Via => "via",
        }
    }
}

/// One point of a robot's joint-space path.
#[derive(Clone, Debug, PartialEq)]
pub struct PathPoint {
    /// What the point is.
    pub kind: PointKind,
    /// Joint vector, radians.
    pub joints: Joints,
    /// Motion time from the previous point, seconds (0 for the first).
    pub time_from_prev: f64,
    /// Planned wait at this point after its process time (an interlock), seconds.
    pub wait: f64,
    /// Zones acquired before leaving this point (all at once).
    pub acquire: Vec<String>,
    /// Zones released on arrival at this point.
    pub release: Vec<String>,
}

impl PathPoint {
    /// A point reached after `time_from_prev` seconds, with no wait and no zones.
    pub fn new(kind: PointKind, joints: Joints, time_from_prev: f64) -> PathPoint {
        PathPoint { kind, joints, time_from_prev, wait: 0.0, acquire: Vec::new(), release: Vec::new() }
    }
}

/// An interlock zone: mutual exclusion between the robots named.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Interlock {
    /// Zone name, e.g. `Z1`.
    pub zone: String,
    /// The robots that share it.
    pub robots: Vec<String>,
}

/// One robot's part of the solution.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotPath {
    /// Robot name in the cell.
    pub name: String,
    /// Sum of the motion times of its path.
    pub motion_time: f64,
    /// Motion time plus the process times of its targets plus its planned waits.
    pub busy_time: f64,
    /// Its targets in visiting order.
    pub targets: Vec<String>,
    /// The path, home to home.
    pub path: Vec<PathPoint>,
}

/// Which solver made the solution, and how long it ran.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SolverInfo {
    /// `takt` or `paper-ga`.
    pub name: String,
    /// Seed.
    pub seed: u64,
    /// Wall time, seconds.
    pub seconds: f64,
    /// Iterations (summed over search threads).
    pub iterations: u64,
    /// Robots whose roadmap was loaded from the disk cache instead of built (full
    /// pipeline only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roadmaps_from_cache: Option<usize>,
    /// Segments planned around obstacles (full pipeline only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planned_segments: Option<usize>,
}

/// A complete solution of a cell.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    /// Name of the cell it solves.
    pub cell: String,
    /// Weight of the total busy time.
    pub alpha: f64,
    /// Weight of the cycle time.
    pub beta: f64,
    /// `alpha · Σ busy + beta · max busy`.
    pub objective: f64,
    /// Largest busy time.
    pub cycle_time: f64,
    /// Sum of motion times.
    pub total_motion: f64,
    /// True only when every segment was checked collision-free.
    pub collision_free: bool,
    /// The motion model the times were computed with (`None` in files written before it
    /// was recorded).
    pub metric: Option<crate::motion::Metric>,
    /// Per robot, in the cell's robot order.
    pub robots: Vec<RobotPath>,
    /// The interlock zones (empty when none).
    pub interlocks: Vec<Interlock>,
    /// The solver run.
    pub solver: SolverInfo,
}

/// Errors reading or writing a solution file.
#[derive(Debug, thiserror::Error)]
pub enum SolutionError {
    /// The file could not be read.
    #[error("{}: cannot read: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The file could not be written (the previous file, if any, is untouched).
    #[error("{}: cannot write: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The content is not a valid solution file.
    #[error("{}: {message}", path.display())]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong, naming the field.
        message: String,
    },
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FilePoint {
    kind: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    target: Option<String>,
    #[serde(deserialize_with = "crate::fixed_array::exact")]
    joints: [f64; 6],
    #[serde(default, skip_serializing_if = "Option::is_none")]
    time_from_prev: Option<f64>,
    #[serde(default, skip_serializing_if = "is_zero")]
    wait: f64,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    acquire: Vec<String>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    release: Vec<String>,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileRobot {
    name: String,
    motion_time: f64,
    busy_time: f64,
    targets: Vec<String>,
    path: Vec<FilePoint>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileSolution {
    format: String,
    cell: String,
    alpha: f64,
    beta: f64,
    objective: f64,
    cycle_time: f64,
    total_motion: f64,
    collision_free: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    metric: Option<crate::motion::Metric>,
    #[serde(default)]
    interlocks: Vec<Interlock>,
    robots: Vec<FileRobot>,
    solver: SolverInfo,
}

impl Solution {
    /// Why the solution cannot belong to `cell`: the first robot name or target id of
    /// the solution that the cell does not have (`None` when all are known).
    pub fn mismatch(&self, cell: &crate::cell::Cell) -> Option<String> {
        for (i, rp) in self.robots.iter().enumerate() {
            if cell.robot_index(&rp.name).is_none() {
                let known: Vec<&str> = cell.robots.iter().map(|r| r.name.as_str()).collect();
                return Some(format!("robots[{i}]: unknown robot \"{}\" (the cell's robots are {})", rp.name, known.join(", ")));
            }
            let ids = rp.targets.iter().chain(rp.path.iter().filter_map(|p| match &p.kind {
                PointKind::Target(id) => Some(id),
                _ => None,
            }));
            for id in ids {
                if cell.target_index(id).is_none() {
                    return Some(format!("robot {}: unknown target \"{id}\" (not in cell {})", rp.name, cell.name));
                }
            }
        }
        None
    }

    fn to_file(&self) -> FileSolution {
        FileSolution {
            format: SOLUTION_FORMAT.into(),
            cell: self.cell.clone(),
            alpha: self.alpha,
            beta: self.beta,
            objective: self.objective,
            cycle_time: self.cycle_time,
            total_motion: self.total_motion,
            collision_free: self.collision_free,
            metric: self.metric,
            interlocks: self.interlocks.clone(),
            robots: self
                .robots
                .iter()
                .map(|r| FileRobot {
                    name: r.name.clone(),
                    motion_time: r.motion_time,
                    busy_time: r.busy_time,
                    targets: r.targets.clone(),
                    path: r
                        .path
                        .iter()
                        .enumerate()
                        .map(|(i, p)| FilePoint {
                            kind: p.kind.name().into(),
                            target: match &p.kind {
                                PointKind::Target(id) => Some(id.clone()),
                                _ => None,
                            },
                            joints: joints_to_deg(&p.joints),
                            time_from_prev: (i > 0).then_some(p.time_from_prev),
                            wait: p.wait,
                            acquire: p.acquire.clone(),
                            release: p.release.clone(),
                        })
                        .collect(),
                })
                .collect(),
            solver: self.solver.clone(),
        }
    }

    /// The JSON text of the file (pretty-printed).
    pub fn to_json_string(&self) -> String {
        let mut s = serde_json::to_string_pretty(&self.to_file()).expect("a solution always serialises");
        s.push('\n');
        s
    }

    /// Parses solution JSON; `origin` names the file in messages.
    pub fn from_json_str(text: &str, origin: &Path) -> Result<Solution, SolutionError> {
        let err = |message: String| SolutionError::Format { path: origin.to_path_buf(), message };
        let de = &mut serde_json::Deserializer::from_str(text);
        let f: FileSolution = serde_path_to_error::deserialize(de).map_err(|e| err(format!("{}: {}", e.path(), e.inner())))?;
        if f.format != SOLUTION_FORMAT && f.format != SOLUTION_FORMAT_V1 {
            return Err(err(format!("format: expected \"{SOLUTION_FORMAT}\" (or \"{SOLUTION_FORMAT_V1}\"), found \"{}\"", f.format)));
        }
        let zones: Vec<&str> = f.interlocks.iter().map(|z| z.zone.as_str()).collect();
        for (i, z) in f.interlocks.iter().enumerate() {
            if zones[..i].contains(&z.zone.as_str()) {
                return Err(err(format!("interlocks[{i}].zone: \"{}\" is listed twice", z.zone)));
            }
            if z.robots.len() < 2 {
                return Err(err(format!("interlocks[{i}] ({}): a zone needs at least two robots", z.zone)));
            }
        }
        let mut robots = Vec::with_capacity(f.robots.len());
        for (ri, r) in f.robots.into_iter().enumerate() {
            let mut path = Vec::with_capacity(r.path.len());
            for (pi, p) in r.path.into_iter().enumerate() {
                let at = format!("robots[{ri}] ({}).path[{pi}]", r.name);
                let kind = match (p.kind.as_str(), p.target) {
                    ("home", None) => PointKind::Home,
                    ("via", None) => PointKind::Via,
                    ("blend", _) => return Err(err(format!("{at}.kind: blend points (passed without stopping) are not supported: takt's motion model stops at every path point"))),
                    ("target", Some(id)) => PointKind::Target(id),
                    ("target", None) => return Err(err(format!("{at}: a target point needs \"target\""))),
                    ("home" | "via", Some(_)) => return Err(err(format!("{at}: only target points have \"target\""))),
                    (k, _) => return Err(err(format!("{at}.kind: unknown kind \"{k}\" (expected home, target, via or blend)"))),
                };
                if !(p.wait.is_finite() && p.wait >= 0.0) {
                    return Err(err(format!("{at}.wait: {} must be a non-negative number of seconds", p.wait)));
                }
                for (field, list) in [("acquire", &p.acquire), ("release", &p.release)] {
                    if let Some((k, z)) = list.iter().enumerate().find(|(_, z)| !zones.contains(&z.as_str())) {
                        return Err(err(format!("{at}.{field}[{k}]: unknown zone \"{z}\" (not in interlocks)")));
                    }
                }
                if let Some(j) = p.joints.iter().position(|v| !v.is_finite()) {
                    return Err(err(format!("{at}.joints[{j}]: not a finite number")));
                }
                let time_from_prev = match (pi, p.time_from_prev) {
                    (0, _) => 0.0,
                    (_, Some(t)) if t.is_finite() && t >= 0.0 => t,
                    (_, Some(t)) => return Err(err(format!("{at}.time_from_prev: {t} must be a non-negative number"))),
                    (_, None) => return Err(err(format!("{at}: time_from_prev is missing"))),
                };
                path.push(PathPoint { kind, joints: joints_from_deg(p.joints), time_from_prev, wait: p.wait, acquire: p.acquire, release: p.release });
            }
            robots.push(RobotPath { name: r.name, motion_time: r.motion_time, busy_time: r.busy_time, targets: r.targets, path });
        }
        Ok(Solution {
            cell: f.cell,
            alpha: f.alpha,
            beta: f.beta,
            objective: f.objective,
            cycle_time: f.cycle_time,
            total_motion: f.total_motion,
            collision_free: f.collision_free,
            metric: f.metric,
            robots,
            interlocks: f.interlocks,
            solver: f.solver,
        })
    }

    /// Reads a solution file.
    pub fn load(path: &Path) -> Result<Solution, SolutionError> {
        let text = std::fs::read_to_string(path).map_err(|source| SolutionError::Read { path: path.to_path_buf(), source })?;
        Self::from_json_str(&text, path)
    }

    /// Writes the file atomically (temporary file + rename; never a half-written file).
    pub fn save(&self, path: &Path) -> Result<(), SolutionError> {
        crate::atomic::write_replacing(path, self.to_json_string().as_bytes(), false).map_err(|source| SolutionError::Write { path: path.to_path_buf(), source })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Solution {
        Solution {
            cell: "c".into(),
            alpha: 1.0,
            beta: 1.0,
            objective: 3.0,
            cycle_time: 1.0,
            total_motion: 2.0,
            metric: None,
            collision_free: false,
            interlocks: Vec::new(),
            robots: vec![RobotPath {
                name: "R1".into(),
                motion_time: 1.0,
                busy_time: 1.0,
                targets: vec!["W1".into()],
                path: vec![
                    PathPoint::new(PointKind::Home, [0.0, 0.0, 0.0, 0.0, -1.0, 0.0], 0.0),
                    PathPoint::new(PointKind::Target("W1".into()), [0.1; 6], 0.5),
                    PathPoint::new(PointKind::Via, [0.2; 6], 0.25),
                    PathPoint::new(PointKind::Home, [0.0, 0.0, 0.0, 0.0, -1.0, 0.0], 0.25),
                ],
            }],
            solver: SolverInfo { name: "takt".into(), seed: 1, seconds: 0.1, iterations: 10, roadmaps_from_cache: None, planned_segments: None },
        }
    }

    #[test]
    fn round_trips_through_json() {
        let s = sample();
        let back = Solution::from_json_str(&s.to_json_string(), Path::new("x")).unwrap();
        assert_eq!(back.robots[0].path.len(), 4);
        for (a, b) in s.robots[0].path.iter().zip(&back.robots[0].path) {
            assert_eq!(a.kind, b.kind);
            assert!(a.joints.iter().zip(&b.joints).all(|(x, y)| (x - y).abs() < 1e-12));
        }
        assert!(!s.to_json_string().contains("\"time_from_prev\": 0.0"), "the first point has no time");
    }

    #[test]
    fn bad_files_name_the_field() {
        let text = sample().to_json_string().replace("\"via\"", "\"jump\"");
        let e = Solution::from_json_str(&text, Path::new("s.json")).unwrap_err().to_string();
        assert!(e.contains("robots[0] (R1).path[2].kind") && e.contains("jump"), "{e}");
        let e = Solution::from_json_str("{}", Path::new("s.json")).unwrap_err().to_string();
        assert!(e.contains("s.json") && e.contains("missing field"), "{e}");
    }
}
