//! The gun against the cell's obstacles under the approach-corridor rule, with this
//! module's own geometry: parry3d shapes built here from the cell (world frame), the
//! corridor clipped here in each target's own frame. The collision module's corridor
//! code is not used; from `crate::collide` come only the gun's dimensions
//! ([`World::tool_model`](crate::collide::World::tool_model)) and the point-in-mesh
//! parity test of closed mesh obstacles.
//!
//! The rule (the same as the solver's, see the `collide` module docs):
//!
//! - The **corridor** of a target: the solid cylinder about its approach axis (the
//!   target frame's z axis) of radius `R` = `settings.approach_radius`, from `R` past
//!   the target (local `z = R`) back to `D` = `settings.approach_depth` (local `z = −D`).
//! - The **tip** (radius `r`, about the segment from the TCP to its back end): the part
//!   of its axis whose points lie at least `r` inside a corridor of a target at one of
//!   the segment's ends (radius `R − r`, local `z ∈ [−D + r, R − r]`) ignores obstacles;
//!   the rest of the tip keeps the safety margin.
//! - The **gun body** keeps the safety margin times the share of the tip's length
//!   outside the corridors (no margin, but no intersection, with the whole tip inside).

use crate::cell::{Cell, CellRobot, ObstacleShape, Target};
use crate::collide::{mesh_contains, mesh_is_closed, ToolCylinder, ToolModel};
use crate::geom::{Joints, Pose};
use glam::{DVec3, Quat, Vec3};
use parry3d::bounding_volume::{Aabb, BoundingVolume};
use parry3d::math::Pose as PPose;
use parry3d::query::{self, ClosestPoints};
use parry3d::shape::{Cuboid, Cylinder, Shape, SharedShape, TriMesh, TriMeshFlags};

/// The shrunk corridor's radius is widened by this (metres; 1 µm) so that a tip on the
/// axis within rounding is on it when the corridor is as thin as the tip.
const AXIS_TOL: f64 = 1e-6;

/// One obstacle in the world frame.
struct Solid {
    label: String,
    shape: SharedShape,
    pose: PPose,
    aabb: Aabb,
    /// A closed triangle mesh: a piece inside it collides.
    closed: bool,
}

/// The cell's obstacles, its safety margin and its corridor size.
pub(super) struct Obstacles {
    solids: Vec<Solid>,
    margin: f64,
    radius: f64,
    depth: f64,
}

/// A cylinder between two world points.
#[derive(Clone, Copy, Debug)]
struct Rod {
    from: DVec3,
    to: DVec3,
    radius: f64,
}

impl Obstacles {
    /// The obstacles of `cell` as parry shapes; an error names an obstacle parry cannot
    /// build.
    pub(super) fn new(cell: &Cell) -> Result<Obstacles, String> {
        let solids = cell.obstacles.iter().enumerate().map(|(k, o)| solid(k, &o.name, &o.shape)).collect::<Result<_, _>>()?;
        let s = &cell.settings;
        Ok(Obstacles { solids, margin: s.safety_margin, radius: s.approach_radius, depth: s.approach_depth })
    }

    /// What the gun `gun` (flange frame) of `robot` at `q` hits, with the corridors of
    /// `targets` (those at the segment's ends): `"tool hits obstacle 'x'"` or `"tool
    /// tip hits obstacle 'x'"`, the first found; `None` when clear.
    pub(super) fn gun_contact(&self, robot: &CellRobot, gun: &ToolModel, q: &Joints, targets: &[&Target]) -> Option<String> {
        let flange = robot.base.mul(&robot.model.fk(q));
        let place = |c: &ToolCylinder| Rod { from: flange.transform_point(c.from), to: flange.transform_point(c.to), radius: c.radius };
        // The tip runs from the TCP (`to`) back (`from`); μ = 0 at the TCP.
        let (tip, outside) = match gun.tip.as_ref().map(place) {
            Some(t) => (Some(t), self.tip_outside(&t, targets)),
            None => (None, Vec::new()),
        };
        let share: f64 = if tip.is_some() { outside.iter().map(|(a, b)| b - a).sum() } else { 1.0 };
        if let Some(o) = gun.body.as_ref().map(place).and_then(|b| self.first_hit(&b, self.margin * share)) {
            return Some(format!("tool hits obstacle {o}"));
        }
        let tip = tip?;
        outside.iter().find_map(|&(a, b)| {
            let part = Rod { from: tip.to.lerp(tip.from, b), to: tip.to.lerp(tip.from, a), radius: tip.radius };
            self.first_hit(&part, self.margin).map(|o| format!("tool tip hits obstacle {o}"))
        })
    }

    /// The μ spans of the tip (0 at the TCP, 1 at its back end) outside every corridor
    /// of `targets`, in order.
    fn tip_outside(&self, tip: &Rod, targets: &[&Target]) -> Vec<(f64, f64)> {
        let mut inside: Vec<(f64, f64)> = targets.iter().filter_map(|t| self.in_corridor(tip, &t.pose)).collect();
        inside.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut out = Vec::with_capacity(3);
        let mut at = 0.0f64;
        for (a, b) in inside {
            if a > at {
                out.push((at, a));
            }
            at = at.max(b);
        }
        if at < 1.0 {
            out.push((at, 1.0));
        }
        out
    }

    /// The μ span of the tip whose axis lies in the corridor of the target at `frame`
    /// shrunk by the tip's radius, worked out in the target frame.
    fn in_corridor(&self, tip: &Rod, frame: &Pose) -> Option<(f64, f64)> {
        let to_target = frame.inverse();
        let (a, b) = (to_target.transform_point(tip.to), to_target.transform_point(tip.from));
        let (reach, r) = (self.radius - tip.radius + AXIS_TOL, tip.radius);
        if reach <= 0.0 {
            return None;
        }
        let d = b - a;
        let along = slab(a.z, d.z, -self.depth + r, self.radius - r)?;
        let across = disc(a.truncate(), d.truncate(), reach, d.length_squared())?;
        let (lo, hi) = (along.0.max(across.0).max(0.0), along.1.min(across.1).min(1.0));
        (lo <= hi).then_some((lo, hi))
    }

    /// The label of the first obstacle the rod comes within `m` of.
    fn first_hit(&self, rod: &Rod, m: f64) -> Option<&str> {
        let (pose, shape) = rod_shape(rod);
        let reach = shape.compute_aabb(&pose).loosened(m as f32);
        self.solids.iter().find(|s| reach.intersects(&s.aabb) && near(&pose, &shape, s, m as f32)).map(|s| s.label.as_str())
    }
}

/// The μ with `lo ≤ z0 + μ·dz ≤ hi`.
fn slab(z0: f64, dz: f64, lo: f64, hi: f64) -> Option<(f64, f64)> {
    if dz == 0.0 {
        return (lo <= z0 && z0 <= hi).then_some((f64::NEG_INFINITY, f64::INFINITY));
    }
    let (t0, t1) = ((lo - z0) / dz, (hi - z0) / dz);
    Some((t0.min(t1), t0.max(t1)))
}

/// The μ with `|p0 + μ·dp| ≤ reach` (points of the plane); `scale` is the squared
/// length of the whole segment (a `dp` below 1e-12 of it: the tip along the axis).
fn disc(p0: glam::DVec2, dp: glam::DVec2, reach: f64, scale: f64) -> Option<(f64, f64)> {
    let a = dp.length_squared();
    if a <= 1e-24 * scale {
        return (p0.length() <= reach).then_some((f64::NEG_INFINITY, f64::INFINITY));
    }
    // Closest approach at μ* = −p0·dp / a; inside over μ* ± √((reach² − dist²) / a).
    let mid = -p0.dot(dp) / a;
    let closest2 = (p0 + dp * mid).length_squared();
    let half2 = (reach * reach - closest2) / a;
    (half2 >= 0.0).then(|| (mid - half2.sqrt(), mid + half2.sqrt()))
}

/// The rod as a parry cylinder (along its local y axis) and its pose.
fn rod_shape(rod: &Rod) -> (PPose, Cylinder) {
    let d = rod.to - rod.from;
    let len = d.length();
    let dir = if len > 0.0 { (d / len).as_vec3() } else { Vec3::Y };
    let pose = PPose::from_parts(((rod.from + rod.to) * 0.5).as_vec3(), Quat::from_rotation_arc(Vec3::Y, dir));
    (pose, Cylinder::new((0.5 * len) as f32, rod.radius as f32))
}

/// True when the cylinder at `pose` comes within `m` of the obstacle (intersects it when
/// `m = 0`), or lies inside a closed mesh. A pair parry does not support counts as a hit.
fn near(pose: &PPose, shape: &Cylinder, s: &Solid, m: f32) -> bool {
    let close = if m <= 0.0 {
        query::intersection_test(pose, shape, &s.pose, s.shape.as_ref()).map(|r| r.intersecting).unwrap_or(true)
    } else {
        query::closest_points(pose, shape, &s.pose, s.shape.as_ref(), m).map(|c| !matches!(c, ClosestPoints::Disjoint)).unwrap_or(true)
    };
    close || (s.closed && s.shape.as_trimesh().is_some_and(|mesh| mesh_contains(mesh, s.pose.inverse_transform_point(pose.translation))))
}

/// The obstacle `index` (named `name`) as a parry shape in the world frame.
fn solid(index: usize, name: &str, shape: &ObstacleShape) -> Result<Solid, String> {
    let label = if name.is_empty() { format!("#{} ({})", index + 1, shape.kind()) } else { format!("'{name}'") };
    let frame = shape.pose();
    let rotation = Quat::from_mat3(&frame.rotation.as_mat3()).normalize();
    let mut pose = PPose::from_parts(frame.translation.as_vec3(), rotation);
    let (parry, closed): (SharedShape, bool) = match shape {
        ObstacleShape::Box { size, .. } => (SharedShape::new(Cuboid::new((*size * 0.5).as_vec3())), false),
        ObstacleShape::Cylinder { radius, length, .. } => {
            // The cell's cylinders run along their z axis, parry's along y.
            pose *= PPose::from_parts(Vec3::ZERO, Quat::from_rotation_x(std::f32::consts::FRAC_PI_2));
            (SharedShape::new(Cylinder::new((*length * 0.5) as f32, *radius as f32)), false)
        }
        ObstacleShape::Mesh { mesh, .. } => {
            let vertices: Vec<Vec3> = mesh.vertices.iter().map(|v| Vec3::from(*v)).collect();
            let flags = TriMeshFlags::MERGE_DUPLICATE_VERTICES | TriMeshFlags::DELETE_DEGENERATE_TRIANGLES;
            let built = std::panic::catch_unwind(|| TriMesh::with_flags(vertices, mesh.triangles.clone(), flags)).ok().and_then(Result::ok);
            let tri = built.ok_or_else(|| format!("obstacle {label}: parry cannot build its mesh"))?;
            let closed = mesh_is_closed(tri.indices());
            (SharedShape::new(tri), closed)
        }
    };
    let aabb = parry.compute_aabb(&pose);
    Ok(Solid { label, shape: parry, pose, aabb, closed })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collide::{CollideOptions, World};
    use rand::{RngExt, SeedableRng};

    fn corridor() -> Obstacles {
        Obstacles { solids: Vec::new(), margin: 0.05, radius: 0.020, depth: 0.150 }
    }

    /// The tip from `tcp` back along −z (the approach axis of the identity frame is +z).
    fn tip_at(tcp: DVec3) -> Rod {
        Rod { to: tcp, from: tcp - DVec3::Z * 0.1, radius: 0.010 }
    }

    #[test]
    fn a_tip_on_the_axis_is_inside_up_to_the_shrunk_depth() {
        let c = corridor();
        let span = c.in_corridor(&tip_at(DVec3::ZERO), &Pose::IDENTITY).unwrap();
        assert!(span.0.abs() < 1e-12 && (span.1 - 1.0).abs() < 1e-12, "{span:?}");
        let span = c.in_corridor(&tip_at(DVec3::new(0.0, 0.0, -0.06)), &Pose::IDENTITY).unwrap();
        assert!((span.1 - 0.8).abs() < 1e-9, "{span:?}");
        assert!(c.in_corridor(&tip_at(DVec3::new(0.0101, 0.0, 0.0)), &Pose::IDENTITY).is_none());
        assert!(c.in_corridor(&tip_at(DVec3::new(0.0099, 0.0, 0.0)), &Pose::IDENTITY).is_some());
    }

    #[test]
    fn the_outside_of_two_corridors() {
        let c = corridor();
        // A tip across the axis 50 mm back: inside over its middle fifth.
        let across = Rod { to: DVec3::new(-0.05, 0.0, -0.05), from: DVec3::new(0.05, 0.0, -0.05), radius: 0.010 };
        let t = Target::new("T", Pose::IDENTITY);
        let out = c.tip_outside(&across, &[&t, &t]);
        assert_eq!(out.len(), 2);
        assert!((out[0].1 - 0.4).abs() < 1e-4 && (out[1].0 - 0.6).abs() < 1e-4, "{out:?}");
        assert_eq!(c.tip_outside(&across, &[]), vec![(0.0, 1.0)]);
    }

    /// This module's rule and the collision module's agree configuration by configuration
    /// near the welds of p3 (the arm from a world without the gun's obstacle tests, the
    /// gun here; against `World::config_valid` with the target's corridor): TCPs from
    /// 30 mm past each weld to 300 mm back, up to 30 mm off the axis, turned up to 9°.
    #[test]
    fn the_rule_agrees_with_the_collision_modules() {
        let cell = Cell::load(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/cells/p3.cell.json")).unwrap();
        let world = World::new(&cell).unwrap();
        let arm = World::with_options(&cell, CollideOptions { gun_obstacles: false, ..CollideOptions::default() }).unwrap();
        let obstacles = Obstacles::new(&cell).unwrap();
        let mut rng = rand::rngs::StdRng::seed_from_u64(12);
        let (mut valid, mut invalid) = (0, 0);
        let mut sols = Vec::new();
        for (t, target) in cell.targets.iter().enumerate() {
            let Some(r) = cell.robots.iter().position(|r| target.allows(&r.name)) else { continue };
            let robot = &cell.robots[r];
            let gun = *world.tool_model(r).unwrap();
            for _ in 0..40 {
                let along = rng.random_range(-0.03..0.3);
                let across = DVec3::new(rng.random_range(-0.03..0.03), rng.random_range(-0.03..0.03), -along);
                let turn = glam::DMat3::from_rotation_x(rng.random_range(-0.15..0.15)) * glam::DMat3::from_rotation_y(rng.random_range(-0.15..0.15));
                let pose = Pose::new(target.pose.rotation * turn, target.pose.transform_point(across));
                robot.model.ik_tcp(&robot.base.inverse().mul(&pose), &robot.tool, &mut sols);
                for q in &sols {
                    let ours = arm.config_valid(r, q, None) && obstacles.gun_contact(robot, &gun, q, &[target]).is_none();
                    assert_eq!(ours, world.config_valid(r, q, Some(t)), "target {} at {q:?}", target.id);
                    if ours {
                        valid += 1
                    } else {
                        invalid += 1
                    }
                }
            }
        }
        assert!(valid > 200 && invalid > 200, "{valid} valid, {invalid} invalid");
    }
}
