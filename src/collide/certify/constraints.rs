//! A robot's clearance constraints and their rate weights (see the parent module's
//! docs): which bodies are checked against what, the slices of their pieces, and per
//! slice the bound `ρ_j` of how fast joint `j` can move it towards the other side.

use super::super::gjk::Core;
use super::super::robot_shapes::{sphere_reach, BodyKind, Piece, RobotShapes};
use super::super::CollideOptions;
use super::MAX_CONSTRAINTS;
use crate::robot::RobotModel;
use glam::{DVec3, Vec3};
use std::ops::Range;

/// Geometric tolerance of the symmetry tests (metres, and sines of angles).
const SYMMETRY_TOL: f64 = 1e-5;

/// One clearance constraint of a robot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Constraint {
    /// A moving body against every obstacle.
    Obstacles { body: usize },
    /// A self-collision pair of bodies: `distal` further down the chain.
    SelfPair { proximal: usize, distal: usize },
}

/// A constraint with what its rates need.
#[derive(Clone, Debug)]
pub(crate) struct ConstraintDef {
    pub kind: Constraint,
    /// Its terms: the slices of the distal body's pieces.
    pub terms: Range<usize>,
    /// The joint whose axis is fixed in the proximal frame, if any: the link whose frame
    /// carries that axis and the axis in it.
    pub axis: Option<(usize, Vec3)>,
    /// Per piece of the proximal body (self pairs): round about that axis.
    pub proximal_round: Vec<bool>,
}

/// One slice of a distal piece in one constraint, with its rate weights: `ρ_j` per
/// joint (0 for the joints that do not move it relative to the proximal side), and the
/// joint whose weight is scaled by `|n × ω|`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Term {
    pub piece: usize,
    pub slice: Option<Slice>,
    pub weights: [f64; 6],
    pub fixed: Option<usize>,
}

/// A slice of a primitive piece across the axis `axis` of its box: the part whose
/// core lies within `offset ± core_half` along that axis (for a box the box itself, for
/// a cylinder its axis, for a capsule its segment). The slices of a piece are exactly
/// the piece; each has its own, smaller, reach.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Slice {
    pub axis: usize,
    pub offset: f32,
    pub core_half: f32,
}

/// The most slices a piece is cut into.
const MAX_SLICES: usize = 4;

/// A piece is cut into slices about this long or as long as it is wide, whichever is
/// more (metres).
const SLICE_LENGTH: f32 = 0.25;

/// The piece as one slice (`None`), with its bounding ball in the link frame.
fn slices_of_one(piece: &Piece) -> Vec<(Option<Slice>, DVec3, f64)> {
    let sphere = piece.shape.compute_local_bounding_sphere();
    vec![(None, piece.local.point(sphere.center).as_dvec3(), sphere.radius as f64)]
}

/// The slices of a piece (one, `None`, for a short one or one without a primitive), each
/// with its bounding ball in the link frame.
fn slices(piece: &Piece) -> Vec<(Option<Slice>, DVec3, f64)> {
    let whole = slices_of_one(piece);
    let Some(prim) = piece.vol.prim else { return whole };
    let obb = &piece.vol.obb;
    let (axis, core_half) = match prim.core {
        Core::Box => {
            let h = obb.half;
            let axis = if h.x >= h.y && h.x >= h.z {
                0
            } else if h.y >= h.z {
                1
            } else {
                2
            };
            (axis, h[axis])
        }
        Core::Cylinder { axis, half_len, .. } | Core::Segment { axis, half_len } => (axis, half_len),
        Core::Point => return whole,
    };
    let width = (0..3).filter(|&i| i != axis).map(|i| 2.0 * obb.half[i]).fold(0.0f32, f32::max);
    let m = ((2.0 * core_half / width.max(SLICE_LENGTH)).ceil() as usize).clamp(1, MAX_SLICES);
    if m == 1 {
        return whole;
    }
    let dir = obb.axes.col(axis);
    (0..m)
        .map(|i| {
            let sub = core_half / m as f32;
            let offset = -core_half + sub * (2 * i + 1) as f32;
            let mut half = obb.half;
            half[axis] = sub + prim.radius;
            let radius = match prim.core {
                Core::Box => half.length(),
                Core::Cylinder { radius, .. } => (radius * radius + sub * sub).sqrt(),
                _ => sub + prim.radius,
            };
            (Some(Slice { axis, offset, core_half: sub }), (obb.center + dir * offset).as_dvec3(), radius as f64 * (1.0 + 1e-5))
        })
        .collect()
}

/// A robot's constraints and their rate weights (see the module docs).
#[derive(Clone, Debug)]
pub(crate) struct Constraints {
    pub list: Vec<ConstraintDef>,
    pub terms: Vec<Term>,
}

/// The step of the last moving joint before link `link` with only fixed steps after it.
fn last_joint(model: &RobotModel, link: usize) -> Option<usize> {
    (0..link).rev().find(|&s| model.steps[s].joint.is_some())
}

/// The step of the first moving joint after link `link` with only fixed steps before it.
fn first_joint(model: &RobotModel, link: usize) -> Option<usize> {
    (link..model.steps.len()).find(|&s| model.steps[s].joint.is_some())
}

/// The axis of step `step`'s joint in the frame of link `link` (rigid with it): a point
/// on it and its unit direction.
fn axis_in(model: &RobotModel, zero: &[crate::geom::Pose], step: usize, link: usize) -> (DVec3, DVec3) {
    let axis = model.steps[step].joint.map_or(DVec3::Z, |(_, a)| a);
    let child = &zero[step + 1];
    let to_link = zero[link].inverse();
    (to_link.transform_point(child.translation), (to_link.rotation * (child.rotation * axis)).normalize())
}

/// True when the piece is a ball centred on the line `(o, u)` (its link frame), or a
/// cylinder or capsule along it: turning it about the line leaves its volume unchanged.
fn round_about(piece: &Piece, o: DVec3, u: DVec3) -> bool {
    let on_line = |c: DVec3| (c - o).cross(u).length() <= SYMMETRY_TOL;
    let shape = &piece.shape;
    let (center, own) = if shape.as_ball().is_some() {
        return on_line(piece.local.pos.as_dvec3());
    } else if shape.as_cylinder().is_some() {
        (piece.local.pos, piece.local.rot * Vec3::Y)
    } else if let Some(c) = shape.as_capsule() {
        (piece.local.point((c.segment.a + c.segment.b) * 0.5), piece.local.rot * (c.segment.b - c.segment.a).normalize_or_zero())
    } else {
        return false;
    };
    on_line(center.as_dvec3()) && own.as_dvec3().cross(u).length() <= SYMMETRY_TOL
}

impl Constraints {
    /// The constraints of a robot with these shapes (self pairs in their checking
    /// order); `obstacles`: the cell has obstacles. `None` with more than
    /// [`MAX_CONSTRAINTS`].
    pub fn new(shapes: &RobotShapes, model: &RobotModel, obstacles: bool, options: &CollideOptions) -> Option<Constraints> {
        let slice = !options.parry_narrow_phase;
        let zero = model.link_frames(&[0.0; 6]);
        // Each piece's slices with their weights over all joints proximal to them, the
        // last one refined.
        let sliced: Vec<Vec<(Option<Slice>, [f64; 6])>> = shapes
            .pieces
            .iter()
            .map(|p| {
                let link = shapes.bodies[p.body].link;
                let last = last_joint(model, link).and_then(|s| model.steps[s].joint.filter(|&(j, _)| j < 6).map(|(j, _)| (s, j)));
                let cut = if slice { slices(p) } else { slices_of_one(p) };
                cut.into_iter()
                    .map(|(slice, c, radius)| {
                        let mut w = sphere_reach(model, link, c, radius);
                        if let Some((s, j)) = last {
                            let (o, u) = axis_in(model, &zero, s, link);
                            let off_axis = (c - o).cross(u).length() + radius;
                            w[j] = if round_about(p, o, u) { 0.0 } else { w[j].min(off_axis * (1.0 + 1e-5) + 1e-6) };
                        }
                        (slice, w)
                    })
                    .collect()
            })
            .collect();
        let mut list = Vec::new();
        let mut terms = Vec::new();
        let mut add = |kind: Constraint, proximal_link: usize, distal: usize, proximal: Option<usize>, between: std::ops::Range<usize>| {
            let s0 = first_joint(model, proximal_link).filter(|s| between.contains(s));
            let fixed = s0.and_then(|s| model.steps[s].joint).map(|(j, _)| j).filter(|&j| j < 6);
            let axis = s0.zip(fixed).map(|(s, _)| (s + 1, model.steps[s].joint.map_or(DVec3::Z, |(_, a)| a).as_vec3()));
            let proximal_round = match (proximal, s0) {
                (Some(pb), Some(s)) => {
                    let (o, u) = axis_in(model, &zero, s, proximal_link);
                    shapes.pieces[shapes.bodies[pb].pieces.clone()].iter().map(|p| round_about(p, o, u)).collect()
                }
                (Some(pb), None) => vec![false; shapes.bodies[pb].pieces.len()],
                (None, _) => Vec::new(),
            };
            let first = terms.len();
            for piece in shapes.bodies[distal].pieces.clone() {
                for &(slice, reach) in &sliced[piece] {
                    let mut weights = [0.0f64; 6];
                    for step in &model.steps[between.clone()] {
                        if let Some((j, _)) = step.joint.filter(|&(j, _)| j < 6) {
                            weights[j] = reach[j];
                        }
                    }
                    terms.push(Term { piece, slice, weights, fixed });
                }
            }
            list.push(ConstraintDef { kind, terms: first..terms.len(), axis, proximal_round });
        };
        if obstacles {
            for (b, body) in shapes.bodies.iter().enumerate() {
                if !body.fixed && (body.kind == BodyKind::Arm || options.gun_obstacles) {
                    add(Constraint::Obstacles { body: b }, 0, b, None, 0..body.link);
                }
            }
        }
        for &(a, b) in &shapes.self_pairs {
            let (la, lb) = (shapes.bodies[a].link, shapes.bodies[b].link);
            let (proximal, distal) = if la <= lb { (a, b) } else { (b, a) };
            let (lo, hi) = (la.min(lb), la.max(lb));
            // Steps lo..hi lie between the two links (step s joins link s to link s + 1).
            add(Constraint::SelfPair { proximal, distal }, lo, distal, Some(proximal), lo..hi);
        }
        (list.len() <= MAX_CONSTRAINTS).then_some(Constraints { list, terms })
    }
}
