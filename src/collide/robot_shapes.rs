//! A robot's collision geometry: its links' primitives and mesh hulls, the spot-weld
//! gun on the flange, the self-collision pairs and the per-joint reach bounds of the
//! segment resolution rule.
//!
//! The geometry is grouped in *bodies*: one per link with collision geometry, plus the
//! gun body and the gun tip, both rigid with the flange link. A body is made of
//! *pieces* (one convex parry shape each) with a bounding box in the link frame.

use super::bounds::{Frame, Volumes};
use super::narrow::within;
use super::{CollideError, CollideOptions, MAX_LINKS, MAX_PIECES};
use crate::geom::Pose;
use crate::robot::{RobotModel, Shape as LinkShape};
use glam::{DVec3, Mat3, Quat, Vec3};
use parry3d::shape::{Ball, Capsule, ConvexPolyhedron, Cuboid, Cylinder, SharedShape};
use std::ops::Range;

/// What part of the robot a body is; the approach corridor treats the tip differently.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BodyKind {
    /// A link of the arm: always keeps the full safety margin.
    Arm,
    /// The gun body (flange to stand-off): always keeps the full safety margin.
    Tool,
    /// The gun tip (the last stand-off before the TCP): its part inside the approach
    /// corridor of a target the query names ignores obstacles; the rest keeps the margin.
    Tip,
}

/// One convex piece of a body.
#[derive(Clone)]
pub(crate) struct Piece {
    /// Index of its body.
    pub body: usize,
    /// The parry shape's frame in the link frame.
    pub local: Frame,
    /// Bounding and inscribed boxes in the link frame.
    pub vol: Volumes,
    /// A point of the piece (link frame), for the containment test in closed meshes.
    pub inner: Vec3,
    /// The shape.
    pub shape: SharedShape,
    /// `vol`'s axes are the link frame's: placed without a matrix product.
    pub aligned: bool,
}

/// A rigid group of pieces.
#[derive(Clone, Debug)]
pub(crate) struct Body {
    /// The link's name, or `tool` / `tool tip`.
    pub name: String,
    /// The link whose frame carries it.
    pub link: usize,
    /// Arm, tool or tip.
    pub kind: BodyKind,
    /// Its pieces (indices into [`RobotShapes::pieces`]).
    pub pieces: Range<usize>,
    /// Rigid with the robot base (before the first moving joint): never tested against
    /// obstacles, since it cannot move.
    pub fixed: bool,
}

/// The gun model of one robot, in the flange frame (metres).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToolModel {
    /// The gun body: a cylinder from the flange origin to the stand-off point, if the
    /// TCP is further from the flange than the stand-off.
    pub body: Option<ToolCylinder>,
    /// The tip: a thin cylinder from the stand-off point (or the flange) to the TCP.
    pub tip: Option<ToolCylinder>,
}

/// A cylinder between two points, flange frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToolCylinder {
    /// Centre of one end face.
    pub from: DVec3,
    /// Centre of the other end face.
    pub to: DVec3,
    /// Radius.
    pub radius: f64,
}

/// Everything collision checking needs to know about one robot, in its link frames.
#[derive(Clone)]
pub(crate) struct RobotShapes {
    pub bodies: Vec<Body>,
    pub pieces: Vec<Piece>,
    /// Body pairs checked for self-collision.
    pub self_pairs: Vec<(usize, usize)>,
    /// Body pairs with at least two moving joints between them that already overlap at
    /// the zero configuration, and are therefore never checked.
    pub skipped_pairs: Vec<(usize, usize)>,
    /// `r_j`: bound on the distance of any robot point distal to joint `j` from the
    /// joint's axis (metres).
    pub joint_reach: [f64; 6],
    /// The same bound per body and per piece (0 for the joints it does not move with):
    /// a body or piece moves at most `Σ_j r_j·|Δq_j|` with its own `r_j`, which is what
    /// the swept robot–robot query inflates each pair's margin by.
    pub body_reach: Vec<[f64; 6]>,
    pub piece_reach: Vec<[f64; 6]>,
    pub tool: ToolModel,
    /// Index of the flange (tip) link.
    pub flange: usize,
}

/// Names a robot in construction errors.
pub(crate) struct RobotLabel<'a> {
    pub robot: &'a str,
    pub model: &'a str,
}

impl RobotShapes {
    /// Builds the geometry of `model` with the tool `tool` (flange → TCP).
    pub fn new(model: &RobotModel, tool: &Pose, options: &CollideOptions, label: &RobotLabel<'_>) -> Result<RobotShapes, CollideError> {
        let n_links = model.links.len();
        if n_links > MAX_LINKS || n_links == 0 {
            return Err(CollideError::TooLarge { robot: label.robot.into(), model: label.model.into(), what: "the number of links", count: n_links, limit: MAX_LINKS });
        }
        let flange = n_links - 1;
        // Links rigid with the base: those before the first moving step.
        let first_moving = model.steps.iter().position(|s| s.joint.is_some()).unwrap_or(model.steps.len());
        let mut bodies = Vec::new();
        let mut pieces = Vec::new();
        for (k, link) in model.links.iter().enumerate() {
            if link.collision.is_empty() {
                continue;
            }
            let body = bodies.len();
            let start = pieces.len();
            for g in &link.collision {
                pieces.push(link_piece(body, &g.origin, &g.shape).map_err(|message| match &g.shape {
                    LinkShape::Mesh(_) => CollideError::LinkHull { robot: label.robot.into(), model: label.model.into(), link: link.name.clone(), message },
                    _ => CollideError::BadLinkShape { robot: label.robot.into(), model: label.model.into(), link: link.name.clone(), message },
                })?);
            }
            bodies.push(Body { name: link.name.clone(), link: k, kind: BodyKind::Arm, pieces: start..pieces.len(), fixed: k <= first_moving });
        }
        let tool_model = if options.tool { tool_model(tool, options) } else { ToolModel { body: None, tip: None } };
        for (cyl, kind, name) in [(tool_model.body, BodyKind::Tool, super::TOOL_BODY), (tool_model.tip, BodyKind::Tip, super::TIP_BODY)] {
            if let Some(c) = cyl {
                let body = bodies.len();
                pieces.push(cylinder_piece(body, c));
                bodies.push(Body { name: name.into(), link: flange, kind, pieces: pieces.len() - 1..pieces.len(), fixed: false });
            }
        }
        if pieces.len() > MAX_PIECES {
            return Err(CollideError::TooLarge { robot: label.robot.into(), model: label.model.into(), what: "the number of collision pieces", count: pieces.len(), limit: MAX_PIECES });
        }
        let piece_reach = piece_reach(model, &bodies, &pieces);
        let body_reach = body_reach(&pieces, &bodies, &piece_reach);
        let joint_reach = joint_reach(&body_reach);
        let mut shapes = RobotShapes { bodies, pieces, self_pairs: Vec::new(), skipped_pairs: Vec::new(), joint_reach, body_reach, piece_reach, tool: tool_model, flange };
        shapes.choose_self_pairs(model, options.self_margin as f32);
        Ok(shapes)
    }

    /// Self-collision pairs: bodies with at least two moving joints between their links
    /// (so not rigidly attached and not adjacent), unless they overlap at the zero
    /// configuration.
    fn choose_self_pairs(&mut self, model: &RobotModel, margin: f32) {
        let moving: Vec<bool> = model.steps.iter().map(|s| s.joint.is_some()).collect();
        let joints_between = |a: usize, b: usize| -> usize {
            let (lo, hi) = (a.min(b), a.max(b));
            moving[lo..hi].iter().filter(|&&m| m).count()
        };
        let poses = model.link_frames(&[0.0; 6]);
        let frames: Vec<Frame> = poses.iter().map(Frame::from_pose).collect();
        for a in 0..self.bodies.len() {
            for b in a + 1..self.bodies.len() {
                if joints_between(self.bodies[a].link, self.bodies[b].link) < 2 {
                    continue;
                }
                if self.bodies_touch(a, &frames, b, &frames, margin) {
                    self.skipped_pairs.push((a, b));
                } else {
                    self.self_pairs.push((a, b));
                }
            }
        }
    }

    /// Exact test of two bodies at the given link frames (slow path, for setup).
    fn bodies_touch(&self, a: usize, fa: &[Frame], b: usize, fb: &[Frame], margin: f32) -> bool {
        let (ba, bb) = (&self.bodies[a], &self.bodies[b]);
        self.pieces[ba.pieces.clone()].iter().any(|pa| {
            let wa = fa[ba.link].mul(&pa.local).to_parry();
            self.pieces[bb.pieces.clone()].iter().any(|pb| {
                let wb = fb[bb.link].mul(&pb.local).to_parry();
                within(&wa, pa.shape.as_ref(), &wb, pb.shape.as_ref(), margin)
            })
        })
    }
}

/// The gun: body cylinder from the flange origin to `TCP − standoff·z_TCP`, tip cylinder
/// from there to the TCP. A TCP no further from the flange than the stand-off gives a
/// tip from the flange origin to the TCP and no body; an identity tool gives neither.
pub(crate) fn tool_model(tool: &Pose, options: &CollideOptions) -> ToolModel {
    let tcp = tool.translation;
    if tcp.length() < 1e-6 {
        return ToolModel { body: None, tip: None };
    }
    let (body, tip_from) = if tcp.length() > options.tool_standoff {
        let end = tcp - options.tool_standoff * tool.z_axis();
        if end.length() > 1e-4 && options.tool_radius > 0.0 {
            (Some(ToolCylinder { from: DVec3::ZERO, to: end, radius: options.tool_radius }), end)
        } else {
            (None, end)
        }
    } else {
        (None, DVec3::ZERO)
    };
    let tip = ((tcp - tip_from).length() > 1e-6 && options.tip_radius > 0.0).then_some(ToolCylinder { from: tip_from, to: tcp, radius: options.tip_radius });
    ToolModel { body, tip }
}

fn cylinder_piece(body: usize, c: ToolCylinder) -> Piece {
    let from = c.from.as_vec3();
    let to = c.to.as_vec3();
    let len = (to - from).length();
    let u = (to - from) / len;
    // parry's cylinder runs along its local y axis.
    let rot = Mat3::from_quat(Quat::from_rotation_arc(Vec3::Y, u));
    let center = (from + to) * 0.5;
    let r = c.radius as f32;
    let (axes, _, axis) = snap(rot, Vec3::new(r, len * 0.5, r), 1);
    let vol = Volumes::round(center, axes, axis, r, len * 0.5, 0.0);
    Piece { body, local: Frame { rot, pos: center }, vol, inner: center, shape: SharedShape::new(Cylinder::new(len * 0.5, r)), aligned: vol.obb.axes == Mat3::IDENTITY }
}

/// When `rot` only permutes (and flips) the axes, the same box in link-frame axes:
/// identity axes, the half extents permuted and the index of the shape's own axis
/// `axis` among them; otherwise `rot` as it is. Pieces with identity axes are placed
/// without a matrix product.
fn snap(rot: Mat3, half: Vec3, axis: usize) -> (Mat3, Vec3, usize) {
    let cols = [rot.x_axis, rot.y_axis, rot.z_axis];
    let mut perm = [0usize; 3];
    for (i, c) in cols.iter().enumerate() {
        let a = c.abs();
        let k = if a.x >= a.y && a.x >= a.z {
            0
        } else if a.y >= a.z {
            1
        } else {
            2
        };
        if (a[k] - 1.0).abs() > 1e-6 {
            return (rot, half, axis);
        }
        perm[i] = k;
    }
    if perm[0] == perm[1] || perm[1] == perm[2] || perm[0] == perm[2] {
        return (rot, half, axis);
    }
    let mut h = Vec3::ZERO;
    for i in 0..3 {
        h[perm[i]] = half[i];
    }
    (Mat3::IDENTITY, h, perm[axis])
}

fn positive(v: f64, what: &str) -> Result<f32, String> {
    if v.is_finite() && v > 0.0 {
        Ok(v as f32)
    } else {
        Err(format!("{what} must be a positive finite number (found {v})"))
    }
}

/// One collision piece from a link's geometry entry.
fn link_piece(body: usize, origin: &Pose, shape: &LinkShape) -> Result<Piece, String> {
    if !origin.is_finite() {
        return Err("the geometry's origin is not a finite pose".into());
    }
    let o = Frame::from_pose(origin);
    let c = o.pos;
    let piece = |local: Frame, vol: Volumes, shape: SharedShape| Piece { body, local, vol, inner: vol.obb.center, shape, aligned: vol.obb.axes == Mat3::IDENTITY };
    Ok(match shape {
        LinkShape::Box { half_extents } => {
            let h = Vec3::new(positive(half_extents.x, "a box size")?, positive(half_extents.y, "a box size")?, positive(half_extents.z, "a box size")?);
            let (axes, hl, _) = snap(o.rot, h, 2);
            piece(o, Volumes::cuboid(c, axes, hl), SharedShape::new(Cuboid::new(h)))
        }
        LinkShape::Cylinder { radius, length } => {
            let (r, l) = (positive(*radius, "a cylinder radius")?, positive(*length, "a cylinder length")?);
            // URDF cylinders run along z, parry's along y: Rx(90°) takes y to z.
            let local = o.mul(&Frame { rot: Mat3::from_rotation_x(std::f32::consts::FRAC_PI_2), pos: Vec3::ZERO });
            let (axes, _, axis) = snap(o.rot, Vec3::new(r, r, l * 0.5), 2);
            piece(local, Volumes::round(c, axes, axis, r, l * 0.5, 0.0), SharedShape::new(Cylinder::new(l * 0.5, r)))
        }
        LinkShape::Capsule { radius, length } => {
            let r = positive(*radius, "a capsule radius")?;
            let l = if length.is_finite() && *length >= 0.0 { *length as f32 } else { return Err(format!("a capsule length must be a finite number ≥ 0 (found {length})")) };
            let (axes, _, axis) = snap(o.rot, Vec3::new(r, r, l * 0.5 + r), 2);
            piece(o, Volumes::round(c, axes, axis, r, l * 0.5, r), SharedShape::new(Capsule::new_z(l * 0.5, r)))
        }
        LinkShape::Sphere { radius } => {
            let r = positive(*radius, "a sphere radius")?;
            piece(o, Volumes::ball(c, r), SharedShape::new(Ball::new(r)))
        }
        LinkShape::Mesh(mesh) => {
            let points: Vec<Vec3> = mesh.vertices.iter().map(|v| Vec3::from(*v)).collect();
            if points.len() < 4 {
                return Err(format!("{} vertices, a hull needs at least 4 not in one plane", points.len()));
            }
            if points.iter().any(|p| !p.is_finite()) {
                return Err("a vertex coordinate is not finite".into());
            }
            // parry's hull code may panic on degenerate input; that must be an error.
            let hull = std::panic::catch_unwind(|| ConvexPolyhedron::from_convex_hull(&points)).ok().flatten().ok_or_else(|| "the vertices are degenerate (all in one plane or line)".to_string())?;
            let (lo, hi) = hull.points().iter().fold((Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
            let centroid = hull.points().iter().copied().sum::<Vec3>() / hull.points().len() as f32;
            let (axes, h, _) = snap(o.rot, (hi - lo) * 0.5, 2);
            let mut p = piece(o, Volumes::bounded(o.point((lo + hi) * 0.5), axes, h), SharedShape::new(hull));
            p.inner = o.point(centroid);
            p
        }
    })
}

/// `r_j` for each joint: the largest distance from joint `j`'s axis of any point of the
/// robot distal to it, the largest of the bodies' [`body_reach`].
fn joint_reach(bodies: &[[f64; 6]]) -> [f64; 6] {
    let mut reach = [0.0f64; 6];
    for b in bodies {
        for j in 0..6 {
            reach[j] = reach[j].max(b[j]);
        }
    }
    reach
}

/// For each body and joint `j` proximal to it: a bound on the distance of any point of
/// the body from the joint's axis, valid in every configuration (0 for the joints the
/// body does not move with): the largest of its pieces' [`piece_reach`].
fn body_reach(pieces: &[Piece], bodies: &[Body], piece_reach: &[[f64; 6]]) -> Vec<[f64; 6]> {
    let mut reach = vec![[0.0f64; 6]; bodies.len()];
    for (p, r) in pieces.iter().zip(piece_reach) {
        for j in 0..6 {
            reach[p.body][j] = reach[p.body][j].max(r[j]);
        }
    }
    reach
}

/// For each piece and joint `j` proximal to it: [`sphere_reach`] of the piece's
/// bounding sphere.
fn piece_reach(model: &RobotModel, bodies: &[Body], pieces: &[Piece]) -> Vec<[f64; 6]> {
    pieces
        .iter()
        .map(|p| {
            let sphere = p.shape.compute_local_bounding_sphere();
            sphere_reach(model, bodies[p.body].link, p.local.point(sphere.center).as_dvec3(), sphere.radius as f64)
        })
        .collect()
}

/// For a ball (`center`, `radius`; link `link`'s frame) rigid with link `link` and each
/// joint `j` proximal to it: a bound on the distance of any point of the ball from the
/// joint's axis, valid in every configuration (0 for the joints it does not move with):
/// the chain lengths from the joint's child link origin (on the axis) to the link origin
/// (triangle inequality), plus the ball's reach about the link origin. The distance of a
/// point to the axis is at most its distance to that point on the axis.
pub(crate) fn sphere_reach(model: &RobotModel, link: usize, center: DVec3, radius: f64) -> [f64; 6] {
    let mut out = [0.0f64; 6];
    let own = (center.length() + radius) * (1.0 + 1e-5) + 1e-6;
    for (s, step) in model.steps.iter().enumerate().take(link) {
        // Link s + 1 is the child of step s; its origin is on the joint's axis.
        let Some((j, _)) = step.joint else { continue };
        if j < 6 {
            let chain: f64 = (s + 2..=link).map(|k| model.steps[k - 1].origin.translation.length()).sum();
            out[j] = out[j].max(chain + own);
        }
    }
    out
}
