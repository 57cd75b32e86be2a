//! The other robots standing at home, as obstacles of each robot
//! ([`CollideOptions::neighbour_homes`](super::CollideOptions::neighbour_homes)).
//!
//! A robot is at home at the start and the end of every cycle, and a path that passes
//! through a neighbour's home volume can meet it there whatever the interlocks do. So
//! when planning, each robot treats every other robot's collision pieces (links and gun)
//! at its home configuration as fixed obstacles: its straight segments and roadmap
//! edges then avoid them, and the coordination is left with conflicts that zones can
//! resolve. Boxes and cylinders carry over grown by [`PAD`]; other pieces (spheres,
//! capsules, meshes) as boxes around them (bigger, never smaller).

use super::robot_shapes::{tool_model, ToolCylinder};
use super::CollideOptions;
use crate::cell::{CellRobot, Obstacle, ObstacleShape};
use crate::geom::Pose;
use crate::robot::Shape;
use glam::{DMat3, DVec3};

/// How much the neighbours' pieces grow, metres: the swept robot–robot check of the
/// coordination is sound but may see a conflict up to 5 mm early, so a path planned
/// just at the margin of a neighbour's home would still count as a conflict there.
pub(crate) const PAD: f64 = 0.010;

/// Every collision piece of `robot` at its home configuration, grown by [`PAD`], as
/// obstacles named
/// `<robot> at home: <link>`.
pub(crate) fn home_obstacles(robot: &CellRobot, options: &CollideOptions) -> Vec<Obstacle> {
    let model = &robot.model;
    let frames = model.link_frames(&robot.home);
    let mut out = Vec::new();
    for (link, frame) in model.links.iter().zip(&frames) {
        for g in &link.collision {
            let pose = robot.base.mul(frame).mul(&g.origin);
            let grow = DVec3::splat(2.0 * PAD);
            let shape = match &g.shape {
                Shape::Box { half_extents } => ObstacleShape::Box { pose, size: *half_extents * 2.0 + grow },
                Shape::Cylinder { radius, length } => ObstacleShape::Cylinder { pose, radius: radius + PAD, length: length + 2.0 * PAD },
                Shape::Sphere { radius } => ObstacleShape::Box { pose, size: DVec3::splat(2.0 * radius) + grow },
                Shape::Capsule { radius, length } => ObstacleShape::Box { pose, size: DVec3::new(2.0 * radius, 2.0 * radius, length + 2.0 * radius) + grow },
                Shape::Mesh(m) => {
                    let (lo, hi) = m.bounds();
                    let (lo, hi) = (DVec3::from(lo.map(f64::from)), DVec3::from(hi.map(f64::from)));
                    let center = pose.mul(&Pose::from_translation((lo + hi) * 0.5));
                    ObstacleShape::Box { pose: center, size: (hi - lo).max(DVec3::splat(1e-3)) + grow }
                }
            };
            out.push(Obstacle { name: format!("{} at home: {}", robot.name, link.name), shape });
        }
    }
    if options.tool {
        let flange = robot.base.mul(frames.last().expect("a chain has links"));
        let gun = tool_model(&robot.tool, options);
        for (cyl, what) in [(gun.body, "gun"), (gun.tip, "gun tip")] {
            if let Some(c) = cyl {
                out.push(Obstacle { name: format!("{} at home: {what}", robot.name), shape: cylinder(&flange, &c) });
            }
        }
    }
    out
}

/// A gun cylinder (flange frame) as a cell cylinder (along its pose's z axis).
fn cylinder(flange: &Pose, c: &ToolCylinder) -> ObstacleShape {
    let d = c.to - c.from;
    let z = d.normalize();
    let x = z.any_orthonormal_vector();
    let local = Pose::new(DMat3::from_cols(x, z.cross(x), z), (c.from + c.to) * 0.5);
    ObstacleShape::Cylinder { pose: flange.mul(&local), radius: c.radius + PAD, length: d.length() + 2.0 * PAD }
}
