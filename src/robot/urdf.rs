//! URDF → kinematic chain, joint limits and link geometry.
//!
//! The chain runs from the URDF's root link to the tip link (`tool0` unless told
//! otherwise) and must hold exactly six revolute joints; fixed joints along it are kept
//! as fixed steps. Geometry of links hanging off the chain through fixed joints is
//! merged into the chain link they hang from. Mesh paths are relative to the URDF;
//! a `package://NAME/` prefix is stripped (with a note on stderr) since takt has no
//! ROS package path.

use super::{ChainStep, Link, LinkGeometry, RobotError, Shape, TriMesh};
use crate::geom::Pose;
use glam::DVec3;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The parts of a robot model a URDF provides.
#[derive(Clone, Debug)]
pub struct UrdfChain {
    /// The robot's name attribute.
    pub name: String,
    /// Links along the chain, base first, tip last.
    pub links: Vec<Link>,
    /// Chain steps (one per joint between consecutive links).
    pub steps: Vec<ChainStep>,
    /// Names, lower and upper limits (rad) and speeds (rad/s) of the six joints.
    pub joints: [(String, f64, f64, f64); 6],
    /// Name of the joint of each chain step (for messages).
    pub step_names: Vec<String>,
}

/// Options for reading a URDF.
#[derive(Clone, Debug, Default)]
pub struct UrdfOptions {
    /// Tip link; default `tool0`, else the single leaf after the last revolute joint.
    pub tip: Option<String>,
    /// Load mesh geometry (true) or keep only primitives (false: meshes are skipped).
    pub load_meshes: bool,
}

/// Reads a URDF file.
pub fn load_urdf(path: &Path, options: &UrdfOptions) -> Result<UrdfChain, RobotError> {
    let text = std::fs::read_to_string(path).map_err(|source| RobotError::Io { path: path.to_path_buf(), source })?;
    parse_urdf(&text, path, MeshFiles::Dir(path.parent().unwrap_or(Path::new("."))), options)
}

/// Where a URDF's mesh files are read from.
#[derive(Clone, Copy, Debug)]
pub enum MeshFiles<'a> {
    /// Paths relative to this folder (a URDF on disk).
    Dir(&'a Path),
    /// Files embedded in the binary, by their path relative to the URDF with `/`
    /// separators (the built-in models).
    Embedded(&'a [(&'a str, &'a [u8])]),
}

impl MeshFiles<'_> {
    /// The path a mesh reference names, for messages and the cache.
    fn path(&self, rel: &str) -> PathBuf {
        match self {
            MeshFiles::Dir(dir) => dir.join(rel),
            MeshFiles::Embedded(_) => Path::new("<built-in>").join(rel),
        }
    }

    /// Whether the file exists.
    fn exists(&self, rel: &str) -> bool {
        match self {
            MeshFiles::Dir(dir) => dir.join(rel).is_file(),
            MeshFiles::Embedded(files) => files.iter().any(|(name, _)| *name == rel),
        }
    }

    /// Reads and parses the mesh.
    fn load(&self, rel: &str, scale: [f64; 3]) -> Result<TriMesh, RobotError> {
        match self {
            MeshFiles::Dir(dir) => TriMesh::load(&dir.join(rel), scale),
            MeshFiles::Embedded(files) => {
                let bytes = files.iter().find(|(name, _)| *name == rel).map(|(_, b)| *b).unwrap_or_default();
                TriMesh::from_bytes(bytes, &self.path(rel), scale)
            }
        }
    }
}

/// Parses URDF text; `origin` names it in messages and `meshes` resolves mesh paths.
pub fn parse_urdf(text: &str, origin: &Path, meshes: MeshFiles<'_>, options: &UrdfOptions) -> Result<UrdfChain, RobotError> {
    let chain_err = |message: String| RobotError::Chain { path: origin.to_path_buf(), message };
    // The XML parser recurses per nesting level: a deep file would overflow the stack,
    // which no catch_unwind survives, so depth is bounded before parsing.
    check_nesting(text).map_err(|message| RobotError::Urdf { path: origin.to_path_buf(), message })?;
    // urdf-rs (through its XML parser) may panic on some malformed inputs.
    let robot = std::panic::catch_unwind(|| urdf_rs::read_from_string(text))
        .map_err(|_| RobotError::Urdf { path: origin.to_path_buf(), message: "the XML parser failed on this file".into() })?
        .map_err(|e| RobotError::Urdf { path: origin.to_path_buf(), message: e.to_string() })?;

    let link_index: HashMap<&str, usize> = robot.links.iter().enumerate().map(|(i, l)| (l.name.as_str(), i)).collect();
    let mut parent_joint: HashMap<&str, usize> = HashMap::new();
    for (ji, j) in robot.joints.iter().enumerate() {
        for end in [&j.parent.link, &j.child.link] {
            if !link_index.contains_key(end.as_str()) {
                return Err(chain_err(format!("joint '{}' refers to link '{}', which is not defined", j.name, end)));
            }
        }
        if parent_joint.insert(j.child.link.as_str(), ji).is_some() {
            return Err(chain_err(format!("link '{}' has two parent joints", j.child.link)));
        }
    }
    // Every walk towards the root must end: a cycle of joints (a part of the tree
    // detached from the root and closed on itself) would make it loop forever.
    for l in &robot.links {
        let mut cur = l.name.as_str();
        let mut steps = 0;
        while let Some(&ji) = parent_joint.get(cur) {
            cur = robot.joints[ji].parent.link.as_str();
            steps += 1;
            if steps > robot.joints.len() {
                return Err(chain_err(format!("the joints form a cycle through link '{}' (a URDF is a tree)", l.name)));
            }
        }
    }
    let roots: Vec<&str> = robot.links.iter().map(|l| l.name.as_str()).filter(|n| !parent_joint.contains_key(n)).collect();
    if roots.len() != 1 {
        return Err(chain_err(format!("the URDF must have exactly one root link, found {} ({})", roots.len(), roots.join(", "))));
    }

    let tip = match &options.tip {
        Some(t) => {
            if !link_index.contains_key(t.as_str()) {
                return Err(chain_err(format!("tip link '{t}' is not defined in the URDF")));
            }
            t.clone()
        }
        None => default_tip(&robot, &parent_joint).map_err(chain_err)?,
    };

    // Walk from the tip up to the root.
    let mut chain_joints = Vec::new();
    let mut chain_links = vec![tip.as_str()];
    let mut cur = tip.as_str();
    while let Some(&ji) = parent_joint.get(cur) {
        chain_joints.push(ji);
        cur = robot.joints[ji].parent.link.as_str();
        chain_links.push(cur);
        if chain_joints.len() > robot.joints.len() {
            return Err(chain_err("the joint tree has a cycle".into()));
        }
    }
    chain_joints.reverse();
    chain_links.reverse();

    let mut steps = Vec::new();
    let mut step_names = Vec::new();
    let mut joints: Vec<(String, f64, f64, f64)> = Vec::new();
    for &ji in &chain_joints {
        let j = &robot.joints[ji];
        if !(j.origin.xyz.0.iter().chain(&j.origin.rpy.0).all(|v| v.is_finite() && v.abs() < 1e6)) {
            return Err(chain_err(format!("joint '{}': origin xyz {:?} rpy {:?} must be finite numbers below 1e6 in magnitude", j.name, j.origin.xyz.0, j.origin.rpy.0)));
        }
        let origin = Pose::from_urdf(j.origin.xyz.0, j.origin.rpy.0);
        let joint = match j.joint_type {
            urdf_rs::JointType::Fixed => None,
            urdf_rs::JointType::Revolute => {
                let axis = DVec3::from(j.axis.xyz.0);
                if !axis.is_finite() || axis.length() <= 1e-9 {
                    return Err(chain_err(format!("joint '{}' has a zero or invalid axis", j.name)));
                }
                let l = &j.limit;
                if !(l.lower.is_finite() && l.upper.is_finite() && l.lower < l.upper) {
                    return Err(chain_err(format!("joint '{}': limits lower={} upper={} are not a valid range", j.name, l.lower, l.upper)));
                }
                if l.lower.abs().max(l.upper.abs()) > MAX_JOINT_LIMIT {
                    return Err(chain_err(format!("joint '{}': limits lower={} upper={} rad reach beyond ±{MAX_JOINT_LIMIT:.1} rad (±10 turns), more than any arm's joint", j.name, l.lower, l.upper)));
                }
                if !(l.velocity.is_finite() && (MIN_JOINT_SPEED..=MAX_JOINT_SPEED).contains(&l.velocity)) {
                    return Err(chain_err(format!("joint '{}': velocity limit {} rad/s must be a number from {MIN_JOINT_SPEED} to {MAX_JOINT_SPEED} rad/s", j.name, l.velocity)));
                }
                joints.push((j.name.clone(), l.lower, l.upper, l.velocity));
                Some((joints.len() - 1, axis.normalize()))
            }
            ref other => {
                return Err(chain_err(format!("joint '{}' is {:?}; takt's arms need revolute (and fixed) joints only", j.name, other)));
            }
        };
        if joints.len() > 6 {
            return Err(chain_err(format!("the chain to '{tip}' has more than six revolute joints (the seventh is '{}')", j.name)));
        }
        steps.push(ChainStep { origin, joint });
        step_names.push(j.name.clone());
    }
    if joints.len() != 6 {
        return Err(chain_err(format!("the chain from '{}' to '{tip}' has {} revolute joints; takt needs six", chain_links[0], joints.len())));
    }

    // Geometry: each chain link plus the fixed-joint subtrees hanging off it.
    let on_chain: HashMap<&str, usize> = chain_links.iter().enumerate().map(|(i, n)| (*n, i)).collect();
    let mut links: Vec<Link> = chain_links.iter().map(|n| Link { name: n.to_string(), ..Default::default() }).collect();
    let mut mesh_cache: HashMap<PathBuf, Arc<TriMesh>> = HashMap::new();
    for (li, l) in robot.links.iter().enumerate() {
        // Find the chain link this one is rigidly attached to, and the offset.
        let mut offset = Pose::IDENTITY;
        let mut cur = l.name.as_str();
        let owner = loop {
            if let Some(&ci) = on_chain.get(cur) {
                break Some(ci);
            }
            match parent_joint.get(cur) {
                Some(&ji) if robot.joints[ji].joint_type == urdf_rs::JointType::Fixed => {
                    let j = &robot.joints[ji];
                    offset = Pose::from_urdf(j.origin.xyz.0, j.origin.rpy.0).mul(&offset);
                    cur = j.parent.link.as_str();
                }
                _ => break None,
            }
        };
        let Some(owner) = owner else { continue };
        let _ = li;
        for v in &l.visual {
            let color = v.material.as_ref().and_then(|m| m.color.as_ref()).map(|c| c.rgba.0.map(|x| x as f32));
            let color = color.or_else(|| {
                let name = v.material.as_ref()?.name.as_str();
                robot.materials.iter().find(|m| m.name == name)?.color.as_ref().map(|c| c.rgba.0.map(|x| x as f32))
            });
            if let Some(shape) = shape_of(&v.geometry, &l.name, origin, meshes, options, &mut mesh_cache)? {
                links[owner].visual.push(LinkGeometry { origin: offset.mul(&Pose::from_urdf(v.origin.xyz.0, v.origin.rpy.0)), shape, color });
            }
        }
        for c in &l.collision {
            if let Some(shape) = shape_of(&c.geometry, &l.name, origin, meshes, options, &mut mesh_cache)? {
                links[owner].collision.push(LinkGeometry { origin: offset.mul(&Pose::from_urdf(c.origin.xyz.0, c.origin.rpy.0)), shape, color: None });
            }
        }
    }

    let joints: [(String, f64, f64, f64); 6] = joints.try_into().expect("six joints checked above");
    Ok(UrdfChain { name: robot.name.clone(), links, steps, joints, step_names })
}

/// Joint limits beyond ±10 turns are refused (no arm has them; the IK enumerates turns).
const MAX_JOINT_LIMIT: f64 = 20.0 * std::f64::consts::PI;
/// Joint speeds accepted, rad/s (0.06°/s to 57,000°/s): outside, times lose meaning.
const MIN_JOINT_SPEED: f64 = 1e-3;
/// See [`MIN_JOINT_SPEED`].
const MAX_JOINT_SPEED: f64 = 1e3;
/// The deepest element nesting accepted in a URDF (real ones nest about 5 deep).
pub const MAX_XML_DEPTH: usize = 64;

/// `Err` when the XML's elements nest deeper than [`MAX_XML_DEPTH`]: a cheap scan of
/// tags (comments, declarations and quoted attribute values skipped) that runs before
/// the recursive parser.
fn check_nesting(text: &str) -> Result<(), String> {
    let b = text.as_bytes();
    let (mut i, mut depth, mut line) = (0usize, 0usize, 1usize);
    while i < b.len() {
        match b[i] {
            b'\n' => line += 1,
            b'<' if b[i..].starts_with(b"<!--") => {
                let end = text[i..].find("-->").map_or(b.len(), |k| i + k + 3);
                line += text[i..end].matches('\n').count();
                i = end;
                continue;
            }
            b'<' if matches!(b.get(i + 1), Some(b'?' | b'!')) => {}
            b'<' if b.get(i + 1) == Some(&b'/') => depth = depth.saturating_sub(1),
            b'<' => {
                // An opening tag: find its end outside quotes; `/>` closes it at once.
                let mut j = i + 1;
                let mut quote = None;
                while j < b.len() {
                    match (quote, b[j]) {
                        (None, q @ (b'"' | b'\'')) => quote = Some(q),
                        (Some(q), c) if c == q => quote = None,
                        (None, b'>') => break,
                        (_, b'\n') => line += 1,
                        _ => {}
                    }
                    j += 1;
                }
                if b.get(j.wrapping_sub(1)) != Some(&b'/') {
                    depth += 1;
                    if depth > MAX_XML_DEPTH {
                        return Err(format!("line {line}: elements nest more than {MAX_XML_DEPTH} deep"));
                    }
                }
                i = j;
            }
            _ => {}
        }
        i += 1;
    }
    Ok(())
}

/// `tool0` if present; otherwise the single leaf below the last revolute joint.
fn default_tip<'a>(robot: &'a urdf_rs::Robot, parent_joint: &HashMap<&'a str, usize>) -> Result<String, String> {
    if robot.links.iter().any(|l| l.name == "tool0") {
        return Ok("tool0".into());
    }
    let has_child: std::collections::HashSet<&str> = robot.joints.iter().map(|j| j.parent.link.as_str()).collect();
    let leaves: Vec<&str> = robot.links.iter().map(|l| l.name.as_str()).filter(|n| !has_child.contains(n)).collect();
    // Leaves with six revolute joints above them.
    let revolute_above = |mut n: &'a str| {
        let mut k = 0;
        while let Some(&ji) = parent_joint.get(n) {
            if robot.joints[ji].joint_type == urdf_rs::JointType::Revolute {
                k += 1;
            }
            n = robot.joints[ji].parent.link.as_str();
        }
        k
    };
    let candidates: Vec<&str> = leaves.into_iter().filter(|l| revolute_above(l) == 6).collect();
    match candidates.as_slice() {
        [one] => Ok(one.to_string()),
        [] => Err("no link has six revolute joints above it, so there is no arm chain".into()),
        many => Err(format!("several end links could be the flange ({}); name one with \"tip\" in the robot file", many.join(", "))),
    }
}

fn shape_of(g: &urdf_rs::Geometry, link: &str, urdf: &Path, meshes: MeshFiles<'_>, options: &UrdfOptions, cache: &mut HashMap<PathBuf, Arc<TriMesh>>) -> Result<Option<Shape>, RobotError> {
    let bad = |what: String| RobotError::Chain { path: urdf.to_path_buf(), message: format!("link '{link}': {what}") };
    let positive = |name: &str, v: f64| if v.is_finite() && v > 0.0 { Ok(v) } else { Err(bad(format!("{name} {v} must be a positive number"))) };
    Ok(Some(match g {
        urdf_rs::Geometry::Box { size } => {
            let s = size.0;
            for v in s {
                positive("box size", v)?;
            }
            Shape::Box { half_extents: DVec3::from(s) * 0.5 }
        }
        urdf_rs::Geometry::Cylinder { radius, length } => Shape::Cylinder { radius: positive("cylinder radius", *radius)?, length: positive("cylinder length", *length)? },
        urdf_rs::Geometry::Capsule { radius, length } => Shape::Capsule { radius: positive("capsule radius", *radius)?, length: positive("capsule length", *length)? },
        urdf_rs::Geometry::Sphere { radius } => Shape::Sphere { radius: positive("sphere radius", *radius)? },
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let rel = strip_package(filename);
            let path = meshes.path(rel);
            if !meshes.exists(rel) {
                return Err(RobotError::MissingMesh { urdf: urdf.to_path_buf(), link: link.to_string(), mesh: path });
            }
            if !options.load_meshes {
                return Ok(None);
            }
            let scale = scale.as_ref().map(|s| s.0).unwrap_or([1.0; 3]);
            if let Some(m) = cache.get(&path) {
                if scale == [1.0; 3] {
                    return Ok(Some(Shape::Mesh(m.clone())));
                }
            }
            let mesh = Arc::new(meshes.load(rel, scale)?);
            if scale == [1.0; 3] {
                cache.insert(path, mesh.clone());
            }
            Shape::Mesh(mesh)
        }
    }))
}

/// `package://pkg/rest` → `rest` (with a note), `file://` stripped, others unchanged.
fn strip_package(filename: &str) -> &str {
    if let Some(rest) = filename.strip_prefix("package://") {
        let rel = rest.split_once('/').map(|(_, r)| r).unwrap_or(rest);
        eprintln!("note: mesh '{filename}': 'package://' is not resolved; reading '{rel}' relative to the URDF");
        rel
    } else if let Some(rest) = filename.strip_prefix("file://") {
        rest
    } else {
        filename
    }
}
