//! Robot models: the serial chain base → flange from a URDF, joint limits, speeds and
//! accelerations, link geometry for drawing and collision, forward kinematics of every
//! link and of the tool centre point, and analytic inverse kinematics (OPW).
//!
//! Entry points: [`RobotModel`] (FK, IK), [`catalog`] (built-in models), [`load_model`]
//! (a built-in name, a robot file or a URDF), [`spec::RobotSpec`] (the robot file).

pub mod catalog;
pub mod collision;
pub mod convex_fit;
pub mod error;
pub mod fit;
pub mod ik;
pub mod mesh;
pub mod spec;
pub mod urdf;

pub use collision::CollisionMeshes;
pub use error::RobotError;
pub use ik::{OpwParameters, OpwSolver};
pub use mesh::{Facing, TriMesh};

use crate::geom::{Joints, Pose};
use glam::{DMat3, DVec3};
use std::path::Path;
use std::sync::Arc;

/// Default acceleration when a robot file gives none: this many times the joint's
/// maximum speed, per second (vendors do not publish accelerations).
pub const DEFAULT_ACCEL_FACTOR: f64 = 2.0;

/// Default jerk when a robot file gives none: this many times the joint's maximum
/// acceleration, per second (an assumption: vendors publish no jerk limits either).
pub const DEFAULT_JERK_FACTOR: f64 = 10.0;

/// A geometric primitive or mesh, in its own frame (URDF conventions: boxes and
/// cylinders centred on the origin, cylinders and capsules along z).
#[derive(Clone, Debug)]
pub enum Shape {
    /// Box, centred.
    Box {
        /// Half extents along x, y, z (metres).
        half_extents: DVec3,
    },
    /// Cylinder along z, centred.
    Cylinder {
        /// Radius (metres).
        radius: f64,
        /// Full length along z (metres).
        length: f64,
    },
    /// Capsule along z, centred.
    Capsule {
        /// Radius (metres).
        radius: f64,
        /// Length of the cylindrical part (metres).
        length: f64,
    },
    /// Sphere.
    Sphere {
        /// Radius (metres).
        radius: f64,
    },
    /// Triangle mesh (already scaled to metres).
    Mesh(Arc<TriMesh>),
}

/// One piece of a link's geometry.
#[derive(Clone, Debug)]
pub struct LinkGeometry {
    /// Placement of the shape in the link frame.
    pub origin: Pose,
    /// The shape.
    pub shape: Shape,
    /// Display colour (linear RGBA) when the description gives one.
    pub color: Option<[f32; 4]>,
}

/// A rigid body of the chain with its drawing and collision geometry.
#[derive(Clone, Debug, Default)]
pub struct Link {
    /// Link name from the description.
    pub name: String,
    /// Geometry for drawing.
    pub visual: Vec<LinkGeometry>,
    /// Geometry for collision checking.
    pub collision: Vec<LinkGeometry>,
}

/// One step of the chain: a fixed transform to the joint, then (for a moving joint) a
/// rotation about the joint axis.
#[derive(Clone, Debug)]
pub struct ChainStep {
    /// Joint frame in the parent link frame.
    pub origin: Pose,
    /// For a revolute joint: which of the six joints and its unit axis (joint frame).
    pub joint: Option<(usize, DVec3)>,
}

/// Limits and dynamics of one joint.
#[derive(Clone, Debug)]
pub struct JointInfo {
    /// Joint name in the description.
    pub name: String,
    /// Lower limit, radians.
    pub lower: f64,
    /// Upper limit, radians.
    pub upper: f64,
    /// Maximum speed, rad/s.
    pub max_velocity: f64,
    /// Maximum acceleration, rad/s².
    pub max_acceleration: f64,
    /// Maximum jerk, rad/s³.
    pub max_jerk: f64,
}

/// A six-axis serial arm.
#[derive(Clone, Debug)]
pub struct RobotModel {
    /// Model name (a catalog key such as `fanuc-r2000ic-165f`, or the file's name).
    pub name: String,
    /// Name for people, e.g. "FANUC R-2000iC/165F".
    pub display_name: String,
    /// Vendor key for exports (`fanuc`, `abb`, `kuka`) when known.
    pub vendor: Option<String>,
    /// Links along the chain: `links[0]` is the base, `links[i]` the child of `steps[i-1]`,
    /// the last one the flange (tip) link.
    pub links: Vec<Link>,
    /// The chain from the base link to the tip link.
    pub steps: Vec<ChainStep>,
    /// The six moving joints in chain order.
    pub joints: [JointInfo; 6],
    /// Analytic IK (and fast flange FK).
    pub opw: OpwSolver,
    /// Where the acceleration and jerk limits come from, for people (the robot file's
    /// `limits_source`, or a statement that they are assumed).
    pub limits_source: String,
    /// Display colour of the robot (linear RGB).
    pub color: [f32; 3],
    /// Rated payload (kg) and reach (mm), for listings; 0 when unknown.
    pub payload_kg: f64,
    /// Rated reach in millimetres; 0 when unknown.
    pub reach_mm: f64,
    /// The links whose collision meshes were fitted on load, with what the fit costs.
    pub collision_fit: Vec<collision::LinkCollisionReport>,
    /// Where the link geometry comes from and how exact it is, for people.
    pub geometry_source: String,
}

impl RobotModel {
    /// Lower joint limits, radians.
    pub fn lower_limits(&self) -> Joints {
        std::array::from_fn(|i| self.joints[i].lower)
    }

    /// Upper joint limits, radians.
    pub fn upper_limits(&self) -> Joints {
        std::array::from_fn(|i| self.joints[i].upper)
    }

    /// Maximum joint speeds, rad/s.
    pub fn max_velocities(&self) -> Joints {
        std::array::from_fn(|i| self.joints[i].max_velocity)
    }

    /// Maximum joint accelerations, rad/s².
    pub fn max_accelerations(&self) -> Joints {
        std::array::from_fn(|i| self.joints[i].max_acceleration)
    }

    /// Maximum joint jerks, rad/s³.
    pub fn max_jerks(&self) -> Joints {
        std::array::from_fn(|i| self.joints[i].max_jerk)
    }

    /// True when every joint is within its limits (with [`ik::LIMIT_SLACK`]).
    pub fn within_limits(&self, q: &Joints) -> bool {
        self.joints.iter().zip(q).all(|(j, v)| *v >= j.lower - ik::LIMIT_SLACK && *v <= j.upper + ik::LIMIT_SLACK)
    }

    /// The first joint outside its limits, if any: `(index, value)`.
    pub fn limit_violation(&self, q: &Joints) -> Option<(usize, f64)> {
        (0..6).find(|&i| !(q[i] >= self.joints[i].lower - ik::LIMIT_SLACK && q[i] <= self.joints[i].upper + ik::LIMIT_SLACK)).map(|i| (i, q[i]))
    }

    /// Flange pose in the robot base frame, through the kinematic chain.
    pub fn fk(&self, q: &Joints) -> Pose {
        chain_fk(&self.steps, q)
    }

    /// Frames of every link in the robot base frame, written to `out` (length
    /// `links.len()`; `out[0]` is the base link).
    pub fn fk_links(&self, q: &Joints, out: &mut [Pose]) {
        assert_eq!(out.len(), self.links.len(), "fk_links needs one pose per link");
        out[0] = Pose::IDENTITY;
        for (i, step) in self.steps.iter().enumerate() {
            out[i + 1] = out[i].mul(&step_transform(step, q));
        }
    }

    /// Frames of every link (allocating convenience form of [`RobotModel::fk_links`]).
    pub fn link_frames(&self, q: &Joints) -> Vec<Pose> {
        let mut out = vec![Pose::IDENTITY; self.links.len()];
        self.fk_links(q, &mut out);
        out
    }

    /// Tool centre point in the base frame for the tool `tool` (flange → TCP).
    pub fn fk_tcp(&self, q: &Joints, tool: &Pose) -> Pose {
        self.opw.forward(q).mul(tool)
    }

    /// All IK solutions within limits for a flange pose in the base frame.
    pub fn ik(&self, flange: &Pose, out: &mut Vec<Joints>) {
        self.opw.inverse(flange, out);
    }

    /// All IK solutions within limits that put the TCP of `tool` at `tcp` (base frame).
    pub fn ik_tcp(&self, tcp: &Pose, tool: &Pose, out: &mut Vec<Joints>) {
        self.opw.inverse(&tcp.mul(&tool.inverse()), out);
    }
}

/// The tip pose of a chain at joints `q`.
pub fn chain_fk(steps: &[ChainStep], q: &Joints) -> Pose {
    let mut t = Pose::IDENTITY;
    for step in steps {
        t = t.mul(&step_transform(step, q));
    }
    t
}

/// The transform of one chain step at joints `q`.
#[inline]
fn step_transform(step: &ChainStep, q: &Joints) -> Pose {
    match step.joint {
        None => step.origin,
        Some((i, axis)) => Pose { rotation: step.origin.rotation * DMat3::from_axis_angle(axis, q[i]), translation: step.origin.translation },
    }
}

/// Loads a robot model from a built-in name, a robot file (`*.json`) or a URDF
/// (`*.urdf`, OPW parameters extracted from the chain). Relative paths are resolved
/// against `base_dir`.
pub fn load_model(name_or_path: &str, base_dir: &Path) -> Result<Arc<RobotModel>, RobotError> {
    if let Some(model) = catalog::builtin(name_or_path)? {
        return Ok(model);
    }
    let looks_like_path = name_or_path.ends_with(".json") || name_or_path.ends_with(".urdf") || name_or_path.contains('/');
    if !looks_like_path {
        return Err(RobotError::UnknownModel { name: name_or_path.to_string(), known: catalog::names() });
    }
    let path = base_dir.join(name_or_path);
    if name_or_path.ends_with(".urdf") {
        let spec = spec::RobotSpec::for_urdf(name_or_path);
        return spec.build(base_dir).map(Arc::new);
    }
    spec::RobotSpec::load(&path)?.build(path.parent().unwrap_or(Path::new("."))).map(Arc::new)
}
