//! The robot file (`takt-robot/1`, JSON): a URDF plus what a URDF does not say —
//! OPW parameters, accelerations, display facts. Lengths mm, angles degrees.
//!
//! ```json
//! { "format": "takt-robot/1", "name": "my-arm", "urdf": "my_arm.urdf", "tip": "tool0",
//!   "opw": { "a1": 312, "a2": -225, "b": 0, "c1": 670, "c2": 1075, "c3": 1280, "c4": 215,
//!            "offsets": [0, 0, -90, 0, 0, 180], "signs": [1, 1, -1, -1, -1, -1] },
//!   "accel": [260, 230, 250, 360, 360, 520], "jerk": [2600, 2300, 2500, 3600, 3600, 5200],
//!   "limits_source": "assumed: 2 × speed per second, jerk 10 × acceleration per second" }
//! ```
//! Without `opw`, the parameters are extracted from the URDF (see [`super::fit`]).
//! Without `accel`, each joint gets [`super::DEFAULT_ACCEL_FACTOR`] × its speed per second;
//! without `jerk`, [`super::DEFAULT_JERK_FACTOR`] × its acceleration per second. Either
//! default is an assumption and [`RobotModel::limits_source`] says so.

use super::collision::{fit_links, CollisionMeshes};
use super::convex_fit::FitOptions;
use super::urdf::{parse_urdf, MeshFiles, UrdfOptions};
use super::{fit, JointInfo, OpwParameters, OpwSolver, RobotError, RobotModel};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The robot file's format tag.
pub const ROBOT_FORMAT: &str = "takt-robot/1";

/// OPW parameters as written in files: millimetres and degrees.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OpwSpec {
    /// See [`OpwParameters::a1`]; mm.
    pub a1: f64,
    /// See [`OpwParameters::a2`]; mm.
    pub a2: f64,
    /// See [`OpwParameters::b`]; mm.
    #[serde(default)]
    pub b: f64,
    /// See [`OpwParameters::c1`]; mm.
    pub c1: f64,
    /// See [`OpwParameters::c2`]; mm.
    pub c2: f64,
    /// See [`OpwParameters::c3`]; mm.
    pub c3: f64,
    /// See [`OpwParameters::c4`]; mm.
    pub c4: f64,
    /// Joint offsets, degrees (`θ = q·sign − offset`).
    #[serde(default, deserialize_with = "crate::fixed_array::exact")]
    pub offsets: [f64; 6],
    /// Joint sign corrections (±1).
    #[serde(default = "ones", deserialize_with = "crate::fixed_array::exact")]
    pub signs: [f64; 6],
}

fn ones() -> [f64; 6] {
    [1.0; 6]
}

impl OpwSpec {
    /// To SI parameters.
    pub fn to_params(&self) -> OpwParameters {
        let m = |v: f64| v / crate::geom::MM_PER_M;
        OpwParameters { a1: m(self.a1), a2: m(self.a2), b: m(self.b), c1: m(self.c1), c2: m(self.c2), c3: m(self.c3), c4: m(self.c4), offsets: self.offsets.map(f64::to_radians), signs: self.signs }
    }

    /// From SI parameters.
    pub fn from_params(p: &OpwParameters) -> Self {
        let mm = |v: f64| v * crate::geom::MM_PER_M;
        OpwSpec { a1: mm(p.a1), a2: mm(p.a2), b: mm(p.b), c1: mm(p.c1), c2: mm(p.c2), c3: mm(p.c3), c4: mm(p.c4), offsets: p.offsets.map(f64::to_degrees), signs: p.signs }
    }
}

/// A robot description: the URDF and the facts it lacks.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// Must be `takt-robot/1` when present (in a robot file).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub format: Option<String>,
    /// Model name; defaults to the URDF's robot name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Name for people.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub display_name: Option<String>,
    /// Vendor key (`fanuc`, `abb`, `kuka`) for program export.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vendor: Option<String>,
    /// URDF path, relative to this file.
    pub urdf: String,
    /// Tip (flange) link; default `tool0`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tip: Option<String>,
    /// OPW parameters; extracted from the URDF when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub opw: Option<OpwSpec>,
    /// Joint accelerations, deg/s².
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "crate::fixed_array::exact_opt")]
    pub accel: Option<[f64; 6]>,
    /// Joint jerks, deg/s³ (the `s-curve` metric).
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "crate::fixed_array::exact_opt")]
    pub jerk: Option<[f64; 6]>,
    /// Where `accel` and `jerk` come from (a data sheet, a measurement, or the
    /// assumption made), shown by `takt robots`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limits_source: Option<String>,
    /// Rated payload, kg.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub payload_kg: Option<f64>,
    /// Rated reach, mm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reach_mm: Option<f64>,
    /// Display colour, linear RGB in 0..1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub color: Option<[f32; 3]>,
    /// How the URDF's collision meshes become the collision model: `fit` (default, a
    /// conservative fit of oriented boxes around each link's meshes) or `convex` (each mesh already is
    /// one convex piece).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub collision_meshes: Option<CollisionMeshes>,
    /// Where the link geometry comes from and how exact it is, for people (shown by
    /// `takt robots`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub geometry_source: Option<String>,
}

impl RobotSpec {
    /// A spec that is just a URDF (everything else defaulted or extracted).
    pub fn for_urdf(urdf: &str) -> Self {
        RobotSpec {
            format: None,
            name: None,
            display_name: None,
            vendor: None,
            urdf: urdf.into(),
            tip: None,
            opw: None,
            accel: None,
            jerk: None,
            limits_source: None,
            payload_kg: None,
            reach_mm: None,
            color: None,
            collision_meshes: None,
            geometry_source: None,
        }
    }

    /// Reads a robot file.
    pub fn load(path: &Path) -> Result<Self, RobotError> {
        let text = std::fs::read_to_string(path).map_err(|source| RobotError::Io { path: path.to_path_buf(), source })?;
        Self::parse(&text, path)
    }

    /// Parses robot-file text; `path` names it in messages.
    pub fn parse(text: &str, path: &Path) -> Result<Self, RobotError> {
        let de = &mut serde_json::Deserializer::from_str(text);
        let spec: RobotSpec = serde_path_to_error::deserialize(de).map_err(|e| RobotError::RobotFile { path: path.to_path_buf(), message: format!("{}: {}", e.path(), e.inner()) })?;
        if let Some(f) = &spec.format {
            if f != ROBOT_FORMAT {
                return Err(RobotError::RobotFile { path: path.to_path_buf(), message: format!("format: expected \"{ROBOT_FORMAT}\", found \"{f}\"") });
            }
        }
        Ok(spec)
    }

    /// Builds the model; the URDF and its meshes are read relative to `base_dir`.
    pub fn build(&self, base_dir: &Path) -> Result<RobotModel, RobotError> {
        let urdf_path = base_dir.join(&self.urdf);
        let text = std::fs::read_to_string(&urdf_path).map_err(|source| RobotError::Io { path: urdf_path.clone(), source })?;
        let mesh_dir = urdf_path.parent().map(Path::to_path_buf).unwrap_or_else(|| PathBuf::from("."));
        self.build_from_urdf_text(&text, &urdf_path, MeshFiles::Dir(&mesh_dir))
    }

    /// Builds the model from URDF text already in memory (built-in models), its meshes
    /// read from `meshes`.
    pub fn build_from_urdf_text(&self, text: &str, urdf_path: &Path, meshes: MeshFiles<'_>) -> Result<RobotModel, RobotError> {
        let file_err = |message: String| RobotError::RobotFile { path: urdf_path.to_path_buf(), message };
        let mut chain = parse_urdf(text, urdf_path, meshes, &UrdfOptions { tip: self.tip.clone(), load_meshes: true })?;
        let collision_fit = match self.collision_meshes.unwrap_or_default() {
            CollisionMeshes::Fit => fit_links(&mut chain.links, &chain.steps, &FitOptions::default(), super::collision::DEFAULT_BOX_BUDGET)
                .map_err(|message| RobotError::Chain { path: urdf_path.to_path_buf(), message: format!("collision fit: {message}") })?,
            CollisionMeshes::Convex => Vec::new(),
        };
        let geometry_source = self.geometry_source.clone().unwrap_or_else(|| {
            if collision_fit.is_empty() {
                "as the URDF gives it".into()
            } else {
                "collision: boxes fitted around the URDF's collision meshes (every vertex inside)".into()
            }
        });
        let positive = |name: &str, v: Option<[f64; 6]>, unit: &str| -> Result<Option<[f64; 6]>, RobotError> {
            match v {
                Some(a) => match (0..6).find(|&i| !(a[i].is_finite() && a[i] > 0.0 && a[i] < 1e9)) {
                    Some(i) => Err(file_err(format!("{name}[{i}] = {} must be a positive number below 1e9 ({unit})", a[i]))),
                    None => Ok(Some(a)),
                },
                None => Ok(None),
            }
        };
        let accel_deg = positive("accel", self.accel, "deg/s²")?;
        let jerk_deg = positive("jerk", self.jerk, "deg/s³")?;
        let joints: [JointInfo; 6] = std::array::from_fn(|i| {
            let (name, lower, upper, vel) = chain.joints[i].clone();
            let max_acceleration = accel_deg.map(|a| a[i].to_radians()).unwrap_or(super::DEFAULT_ACCEL_FACTOR * vel);
            let max_jerk = jerk_deg.map(|j| j[i].to_radians()).unwrap_or(super::DEFAULT_JERK_FACTOR * max_acceleration);
            JointInfo { name, lower, upper, max_velocity: vel, max_acceleration, max_jerk }
        });
        let limits_source = match (&self.limits_source, accel_deg, jerk_deg) {
            (Some(s), _, _) => s.clone(),
            (None, Some(_), Some(_)) => "accelerations and jerks from the robot file (source not stated)".into(),
            (None, Some(_), None) => format!("accelerations from the robot file (source not stated); jerks assumed: {} × acceleration per second", super::DEFAULT_JERK_FACTOR),
            (None, None, _) => format!("assumed: acceleration {} × speed per second, jerk {} × acceleration per second (no published values)", super::DEFAULT_ACCEL_FACTOR, super::DEFAULT_JERK_FACTOR),
        };
        let lower = std::array::from_fn(|i| joints[i].lower);
        let upper = std::array::from_fn(|i| joints[i].upper);
        let params = match &self.opw {
            Some(o) => {
                let p = o.to_params();
                p.validate().map_err(file_err)?;
                p
            }
            None => fit::fit_opw(&chain, urdf_path)?,
        };
        let model = RobotModel {
            name: self.name.clone().unwrap_or_else(|| chain.name.clone()),
            display_name: self.display_name.clone().or_else(|| self.name.clone()).unwrap_or_else(|| chain.name.clone()),
            vendor: self.vendor.clone(),
            links: chain.links,
            steps: chain.steps,
            joints,
            opw: OpwSolver::new(params, lower, upper),
            limits_source,
            color: self.color.unwrap_or([0.8, 0.8, 0.8]),
            payload_kg: self.payload_kg.unwrap_or(0.0),
            reach_mm: self.reach_mm.unwrap_or(0.0),
            collision_fit,
            geometry_source,
        };
        if self.opw.is_some() {
            fit::check_opw_matches_chain(&model, urdf_path)?;
        }
        Ok(model)
    }
}
