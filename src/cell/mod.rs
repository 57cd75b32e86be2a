//! The robot cell: robots with their bases, homes and tools, the targets to visit,
//! the obstacles, and the solver settings — in memory in SI units (metres, radians,
//! seconds), in files in millimetres and degrees.
//!
//! Entry points: [`Cell::load`] / [`Cell::save`] for `*.cell.json` files (format
//! [`CELL_FORMAT`], see CONTRACT.md "Cell file"), [`Cell::validate`] for a cell built or
//! edited in memory, [`Cell::unreachable_targets`] for the inverse-kinematics check,
//! [`csv::import_targets`] for CSV target lists.
//!
//! # File format choices (beyond CONTRACT.md)
//!
//! - Unknown keys are errors naming the key, at every level. The one exception is an
//!   optional top-level `"meta"` object: free-form, never interpreted, kept and written
//!   back on save (its keys come back sorted).
//! - Defaults: `name` the file name without `.cell.json`; `robots`, `targets`,
//!   `obstacles` empty; `settings` and each of its keys as in [`Settings::default`];
//!   a robot's `base` the world origin, `home` all zeros, `tool` identity; in a pose
//!   object `xyz` and `wpr` zeros; a target's `process_time` 0; a box's or cylinder's
//!   `wpr` zeros; an obstacle's `name` empty. `format` is required and must be
//!   `takt-cell/1`. A byte-order mark before the JSON is ignored.
//! - A mesh obstacle's file is read relative to the cell file; its coordinates are
//!   millimetres unless `"scale"` says how many millimetres one mesh unit is (1000 for
//!   a mesh in metres). STL, COLLADA (`.dae`) and OBJ are read.
//! - JSON cannot hold NaN or infinities: a bare `NaN`, `Infinity`, `-Infinity`, `nan`
//!   or an overflowing `1e999` is reported as "not a finite number", every one of them
//!   with its field path and line, together with the other problems of the file.
//! - Saving writes the same format with a fixed key order, one line per small object
//!   (a target, a pose), numbers in mm and degrees as the shortest decimals that load
//!   back to the very same SI values, integers without a fraction. Rotations read from
//!   a file are written back with the W, P, R angles they were read with (as long as
//!   the rotation is unchanged), so `[180, 0, 0]` does not become `[-180, -0, 0]`.
//! - [`Cell::save`] refuses an invalid cell, writes a temporary file in the target's
//!   folder, syncs it, keeps the file it replaces as `<file>.bak` (one generation), and
//!   renames the new file into place: a reader sees the old file or the new, never a
//!   half-written one. Relative model and mesh paths are rewritten when saving into
//!   another folder, so they still name the same files.

pub mod csv;
pub mod demo;
pub mod error;
mod file;
mod json;
mod paths;
mod pretty;
pub mod reach;
mod units;
pub mod validate;

pub use error::{CellError, Problem};
pub use reach::{Reach, TcpPoses};

use crate::geom::{Joints, Pose};
use crate::robot::spec::RobotSpec;
use crate::robot::{RobotModel, TriMesh};
use glam::DVec3;
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The cell file's format tag.
pub const CELL_FORMAT: &str = "takt-cell/1";

/// How a robot's model is given in the cell file, kept as written so that a save
/// writes it back the same way.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelRef {
    /// A built-in model name (`fanuc-r2000ic-165f`) or a path to a robot file
    /// (`*.json`) or a URDF, relative to the cell file.
    Name(String),
    /// An inline robot description (`{ "urdf": ..., "opw": {...}, "accel": [...] }`),
    /// its paths relative to the cell file.
    Spec(Box<RobotSpec>),
}

impl fmt::Display for ModelRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelRef::Name(name) => f.write_str(name),
            ModelRef::Spec(spec) => write!(f, "inline model ({})", spec.urdf),
        }
    }
}

/// A robot placed in the cell.
#[derive(Clone)]
pub struct CellRobot {
    /// Name, unique in the cell (`R1`).
    pub name: String,
    /// The model as the file gives it.
    pub model_ref: ModelRef,
    /// The resolved model.
    pub model: Arc<RobotModel>,
    /// Robot base frame in the world.
    pub base: Pose,
    /// Home configuration, where every path starts and ends (radians).
    pub home: Joints,
    /// Tool: the TCP frame in the flange frame.
    pub tool: Pose,
}

impl CellRobot {
    /// A robot at the world origin with home all zeros and no tool.
    pub fn new(name: impl Into<String>, model_ref: ModelRef, model: Arc<RobotModel>) -> Self {
        Self { name: name.into(), model_ref, model, base: Pose::IDENTITY, home: [0.0; 6], tool: Pose::IDENTITY }
    }

    /// A robot of a built-in model (or a robot file / URDF path relative to `base_dir`),
    /// at the world origin.
    pub fn from_model_name(name: impl Into<String>, model: &str, base_dir: &Path) -> Result<Self, crate::robot::RobotError> {
        let resolved = crate::robot::load_model(model, base_dir)?;
        Ok(Self::new(name, ModelRef::Name(model.to_string()), resolved))
    }

    /// The world pose of the TCP at joint vector `q` (base · FK · tool).
    pub fn tcp_in_world(&self, q: &Joints) -> Pose {
        self.base.mul(&self.model.fk_tcp(q, &self.tool))
    }

    /// The candidate TCP poses of `target` in this robot's base frame: the target pose,
    /// turned about its approach (z) axis by each spin sample (see [`Target::spin_angles`]).
    pub fn target_poses(&self, target: &Target) -> TcpPoses {
        TcpPoses::new(self.base.inverse().mul(&target.pose), target.spin_step)
    }
}

impl PartialEq for CellRobot {
    /// Compares what the file says; the resolved models are not compared (the same
    /// reference resolves to the same model).
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name && self.model_ref == other.model_ref && self.base == other.base && self.home == other.home && self.tool == other.tool
    }
}

impl fmt::Debug for CellRobot {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("CellRobot")
            .field("name", &self.name)
            .field("model_ref", &self.model_ref)
            .field("model", &self.model.name)
            .field("base", &self.base)
            .field("home", &self.home)
            .field("tool", &self.tool)
            .finish()
    }
}

/// A point to visit (a weld spot, a drill hole): the TCP frame must coincide with the
/// target frame, whose z axis is the tool's approach direction.
#[derive(Clone, Debug, PartialEq)]
pub struct Target {
    /// Identifier, unique in the cell (`W001`).
    pub id: String,
    /// Target frame in the world.
    pub pose: Pose,
    /// Time spent at the target (seconds).
    pub process_time: f64,
    /// The robots allowed to do this target; `None`: every robot that reaches it.
    pub robots: Option<Vec<String>>,
    /// When set, the tool may turn freely about the approach axis, sampled in steps of
    /// this angle (radians, in `(0, 2π]`).
    pub spin_step: Option<f64>,
}

impl Target {
    /// A target with no process time, open to every robot, no spin.
    pub fn new(id: impl Into<String>, pose: Pose) -> Self {
        Self { id: id.into(), pose, process_time: 0.0, robots: None, spin_step: None }
    }

    /// True when the robot named `robot` may do this target.
    pub fn allows(&self, robot: &str) -> bool {
        self.robots.as_ref().is_none_or(|list| list.iter().any(|r| r == robot))
    }

    /// The spin angles sampled about the approach axis (radians): `k·spin_step` for
    /// `k` in `0..ceil(2π / spin_step)`; only 0 without a (valid) spin step.
    pub fn spin_angles(&self) -> reach::SpinAngles {
        reach::SpinAngles::new(self.spin_step)
    }

    /// The candidate TCP poses in the world: the target pose turned by each spin angle.
    pub fn candidate_poses(&self) -> TcpPoses {
        TcpPoses::new(self.pose, self.spin_step)
    }
}

/// A fixed obstacle of the cell.
#[derive(Clone, Debug, PartialEq)]
pub struct Obstacle {
    /// Name, for people and messages.
    pub name: String,
    /// Shape and placement.
    pub shape: ObstacleShape,
}

/// An obstacle's geometry and placement in the world.
#[derive(Clone)]
pub enum ObstacleShape {
    /// A box.
    Box {
        /// Centre and orientation of the box in the world.
        pose: Pose,
        /// Full edge lengths along the box's own x, y, z (metres).
        size: DVec3,
    },
    /// A cylinder along its own z axis.
    Cylinder {
        /// Centre and orientation in the world (the axis is the local z).
        pose: Pose,
        /// Radius (metres).
        radius: f64,
        /// Full length along the axis (metres).
        length: f64,
    },
    /// A triangle mesh from a file.
    Mesh {
        /// The file as written in the cell file, relative to the cell's folder.
        file: String,
        /// Placement of the mesh frame in the world.
        pose: Pose,
        /// Length of one mesh-file unit in metres (file key `scale`, millimetres per
        /// unit; 0.001, the default, for a mesh in millimetres).
        unit: f64,
        /// The loaded mesh, already scaled to metres, in the mesh frame.
        mesh: Arc<TriMesh>,
    },
}

impl ObstacleShape {
    /// The placement of the shape's frame in the world.
    pub fn pose(&self) -> &Pose {
        match self {
            ObstacleShape::Box { pose, .. } | ObstacleShape::Cylinder { pose, .. } | ObstacleShape::Mesh { pose, .. } => pose,
        }
    }

    /// The file key of the shape: `box`, `cylinder` or `mesh`.
    pub fn kind(&self) -> &'static str {
        match self {
            ObstacleShape::Box { .. } => "box",
            ObstacleShape::Cylinder { .. } => "cylinder",
            ObstacleShape::Mesh { .. } => "mesh",
        }
    }
}

impl PartialEq for ObstacleShape {
    /// Meshes compare by file, placement and unit, not by their triangles.
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (ObstacleShape::Box { pose: a, size: sa }, ObstacleShape::Box { pose: b, size: sb }) => a == b && sa == sb,
            (ObstacleShape::Cylinder { pose: a, radius: ra, length: la }, ObstacleShape::Cylinder { pose: b, radius: rb, length: lb }) => a == b && ra == rb && la == lb,
            (ObstacleShape::Mesh { file: fa, pose: a, unit: ua, .. }, ObstacleShape::Mesh { file: fb, pose: b, unit: ub, .. }) => fa == fb && a == b && ua == ub,
            _ => false,
        }
    }
}

impl fmt::Debug for ObstacleShape {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ObstacleShape::Box { pose, size } => f.debug_struct("Box").field("pose", pose).field("size", size).finish(),
            ObstacleShape::Cylinder { pose, radius, length } => f.debug_struct("Cylinder").field("pose", pose).field("radius", radius).field("length", length).finish(),
            ObstacleShape::Mesh { file, pose, unit, mesh } => f.debug_struct("Mesh").field("file", file).field("pose", pose).field("unit", unit).field("triangles", &mesh.triangles.len()).finish(),
        }
    }
}

pub use crate::motion::Metric;

/// Solver settings stored with the cell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Weight of the summed busy time (α, paper eq. (5)); ≥ 0.
    pub alpha: f64,
    /// Weight of the maximum busy time, the cycle time (β); ≥ 0, not both zero.
    pub beta: f64,
    /// Motion-time metric.
    pub metric: Metric,
    /// Clearance kept from obstacles and between robots (metres; file: mm).
    pub safety_margin: f64,
    /// Random seed.
    pub seed: u64,
    /// Time budget of a solve (seconds).
    pub seconds: f64,
    /// Radius of the weld approach corridor about a target's approach axis, inside which
    /// the gun tip may enter the part (metres; file: mm).
    pub approach_radius: f64,
    /// Length of the approach corridor, from the target back along its approach axis
    /// (metres; file: mm).
    pub approach_depth: f64,
}

/// Default [`Settings::approach_radius`]: 20 mm.
pub const DEFAULT_APPROACH_RADIUS: f64 = 0.020;
/// Default [`Settings::approach_depth`]: 150 mm.
pub const DEFAULT_APPROACH_DEPTH: f64 = 0.150;

impl Default for Settings {
    /// α = β = 1, `trapezoid` (acceleration-true), 50 mm margin, seed 1, 10 s, approach
    /// corridor 20 mm × 150 mm.
    fn default() -> Self {
        Self { alpha: 1.0, beta: 1.0, metric: Metric::Trapezoid, safety_margin: 0.050, seed: 1, seconds: 10.0, approach_radius: DEFAULT_APPROACH_RADIUS, approach_depth: DEFAULT_APPROACH_DEPTH }
    }
}

/// A robot cell in memory (SI units). Build one with [`Cell::new`] and push robots,
/// targets and obstacles, or load one with [`Cell::load`].
///
/// Equality compares the content (what a save would write); where the cell came from
/// ([`Cell::path`], [`Cell::base_dir`]) is not compared.
#[derive(Clone, Debug)]
pub struct Cell {
    /// Name for people.
    pub name: String,
    /// The robots, in file order.
    pub robots: Vec<CellRobot>,
    /// The targets, in file order.
    pub targets: Vec<Target>,
    /// The obstacles, in file order.
    pub obstacles: Vec<Obstacle>,
    /// Solver settings.
    pub settings: Settings,
    /// The free-form top-level `"meta"` object of the file, kept as is.
    pub meta: serde_json::Map<String, serde_json::Value>,
    /// The file the cell was loaded from, if any (names it in messages).
    pub path: Option<PathBuf>,
    /// The folder relative model, URDF and mesh paths are resolved against.
    pub base_dir: PathBuf,
    /// The W, P, R angles rotations were read with, for writing them back unchanged.
    written_wpr: units::WprMemo,
}

impl PartialEq for Cell {
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name && self.robots == other.robots && self.targets == other.targets && self.obstacles == other.obstacles && self.settings == other.settings && self.meta == other.meta
    }
}

impl Cell {
    /// An empty cell with default settings; relative paths resolve against the current
    /// folder.
    pub fn new(name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            robots: Vec::new(),
            targets: Vec::new(),
            obstacles: Vec::new(),
            settings: Settings::default(),
            meta: serde_json::Map::new(),
            path: None,
            base_dir: PathBuf::from("."),
            written_wpr: units::WprMemo::default(),
        }
    }

    /// Reads, parses and checks a cell file, resolving its robot models and loading its
    /// meshes. Every problem is reported at once. Targets are not checked for
    /// reachability (see [`Cell::unreachable_targets`]).
    pub fn load(path: impl AsRef<Path>) -> Result<Cell, CellError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| CellError::Read { path: path.to_path_buf(), source })?;
        let base_dir = match path.parent() {
            Some(dir) if !dir.as_os_str().is_empty() => dir.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let mut cell = Cell::from_json_str(&text, path, &base_dir)?;
        cell.path = Some(path.to_path_buf());
        Ok(cell)
    }

    /// Parses and checks cell-file text. `origin` names the text in messages (and gives
    /// the default name); relative paths resolve against `base_dir`.
    pub fn from_json_str(text: &str, origin: &Path, base_dir: &Path) -> Result<Cell, CellError> {
        file::cell_from_text(text, origin, base_dir)
    }

    /// The cell in the file format, pretty-printed (paths as they are, relative to
    /// [`Cell::base_dir`]). Non-finite numbers, which JSON cannot hold, come out as
    /// `null`: [`Cell::validate`] first (as [`Cell::save`] does).
    pub fn to_json_string(&self) -> String {
        file::cell_to_text(self, None)
    }

    /// Checks the cell and writes it to `path` atomically: a temporary file in the same
    /// folder, synced, then renamed over `path`; the file it replaces is kept as
    /// `<path>.bak`. Relative model and mesh paths are rewritten to stay valid from
    /// `path`'s folder. An invalid cell is not written ([`CellError::Invalid`]).
    pub fn save(&self, path: impl AsRef<Path>) -> Result<(), CellError> {
        let path = path.as_ref();
        let problems = self.validate();
        if !problems.is_empty() {
            return Err(CellError::Invalid { path: path.to_path_buf(), problems });
        }
        let dir = match path.parent() {
            Some(dir) if !dir.as_os_str().is_empty() => dir,
            _ => Path::new("."),
        };
        let text = file::cell_to_text(self, Some(dir));
        crate::atomic::write_replacing(path, text.as_bytes(), true).map_err(|source| CellError::Write { path: path.to_path_buf(), source })
    }

    /// Every structural problem of the cell (names, ids, numbers, ranges, joint limits
    /// of the homes), in file order; empty when the cell is valid. Reachability is
    /// checked separately by [`Cell::unreachable_targets`].
    pub fn validate(&self) -> Vec<Problem> {
        validate::validate_cell(self)
    }

    /// [`Cell::validate`] as a `Result`, naming the cell's file (or `<cell>`).
    pub fn check(&self) -> Result<(), CellError> {
        let problems = self.validate();
        if problems.is_empty() {
            Ok(())
        } else {
            Err(CellError::Invalid { path: self.origin(), problems })
        }
    }

    /// One problem for every target that no robot can do: not allowed, or no IK
    /// solution within the joint limits at any spin angle; each says why, robot by robot.
    pub fn unreachable_targets(&self) -> Vec<Problem> {
        reach::unreachable_targets(self)
    }

    /// Whether and how robot `robot` reaches target `target` (indices into
    /// [`Cell::robots`] and [`Cell::targets`]).
    ///
    /// # Panics
    /// If an index is out of range.
    pub fn reach(&self, robot: usize, target: usize) -> Reach {
        reach::reach(&self.robots[robot], &self.targets[target], &mut Vec::new())
    }

    /// The candidate TCP poses of target `target` in the base frame of robot `robot`:
    /// `base⁻¹ · target · Rz(k·spin_step)` for each spin sample. Feed them to
    /// [`RobotModel::ik_tcp`] with the robot's tool.
    ///
    /// # Panics
    /// If an index is out of range.
    pub fn target_poses_in_base(&self, robot: usize, target: usize) -> TcpPoses {
        self.robots[robot].target_poses(&self.targets[target])
    }

    /// The index of the robot named `name`.
    pub fn robot_index(&self, name: &str) -> Option<usize> {
        self.robots.iter().position(|r| r.name == name)
    }

    /// The index of the target with id `id`.
    pub fn target_index(&self, id: &str) -> Option<usize> {
        self.targets.iter().position(|t| t.id == id)
    }

    /// A path named by the cell file (a mesh, a robot file), resolved against
    /// [`Cell::base_dir`].
    pub fn resolve_path(&self, relative: &str) -> PathBuf {
        self.base_dir.join(relative)
    }

    /// The name of the cell in messages: its file, or `<cell>`.
    pub fn origin(&self) -> PathBuf {
        self.path.clone().unwrap_or_else(|| PathBuf::from("<cell>"))
    }

    /// Appends `targets` (e.g. from [`csv::import_targets`]) if none of them clashes:
    /// an id already in the cell, an id twice among them, or a target that is invalid
    /// on its own. Otherwise nothing is added and every problem is reported, naming
    /// `origin`.
    pub fn add_targets(&mut self, targets: Vec<Target>, origin: &Path) -> Result<(), CellError> {
        let problems = validate::check_new_targets(self, &targets);
        if !problems.is_empty() {
            return Err(CellError::Invalid { path: origin.to_path_buf(), problems });
        }
        self.targets.extend(targets);
        Ok(())
    }
}
