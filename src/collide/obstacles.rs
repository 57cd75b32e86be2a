//! The cell's obstacles as parry shapes, and their placement in each robot's base
//! frame with the bounding boxes of the broad and middle phases.
//!
//! Boxes and cylinders become parry primitives. A mesh obstacle stays a triangle mesh
//! (concave shapes keep their shape); when it is closed (every edge shared by an even
//! number of triangles) it bounds a solid, and a piece of a robot whose surface is
//! clear of the mesh but whose inner point lies inside the mesh collides (a convex
//! piece that does not touch the surface is wholly inside or wholly outside). An open
//! mesh is a surface only: it collides with what comes within the margin of its
//! triangles.

use super::bounds::{AabbSoa, Frame, Volumes};
use super::narrow::mesh_is_closed;
use super::CollideError;
use crate::cell::{Obstacle, ObstacleShape};
use crate::geom::Pose;
use glam::{Mat3, Vec3};
use parry3d::shape::{Cuboid, Cylinder, SharedShape, TriMesh, TriMeshBuilderError, TriMeshFlags};

/// One obstacle, in its own frame.
#[derive(Clone)]
pub(crate) struct ObstacleGeom {
    /// Name for messages: the cell's name, or `#index (kind)` when it has none.
    pub label: String,
    /// The shape.
    pub shape: SharedShape,
    /// The parry shape's frame in the obstacle frame.
    pub local: Frame,
    /// Bounding and inscribed boxes in the obstacle frame.
    pub vol: Volumes,
    /// A closed mesh: the containment test applies.
    pub solid: bool,
    /// Obstacle frame in the world.
    pub pose: Pose,
}

/// One obstacle placed in a robot's base frame.
#[derive(Clone)]
pub(crate) struct PlacedObstacle {
    /// The parry shape's frame in the base frame, as a parry pose.
    pub parry: parry3d::math::Pose,
    /// Base frame → parry shape frame (for the containment test).
    pub to_local: Frame,
    /// Bounding and inscribed boxes in the base frame.
    pub vol: Volumes,
    /// Axis-aligned bounds in the base frame (centre, half extents).
    pub aabb_center: Vec3,
    pub aabb_half: Vec3,
}

/// All obstacles in one robot's base frame; index `k` is the cell's obstacle `k`.
#[derive(Clone, Default)]
pub(crate) struct PlacedObstacles {
    pub placed: Vec<PlacedObstacle>,
    /// Axis-aligned bounds of [`PlacedObstacle::obb`], not inflated.
    pub aabbs: AabbSoa,
}

/// How an obstacle is named in messages.
pub(crate) fn obstacle_label(index: usize, o: &Obstacle) -> String {
    if o.name.is_empty() {
        format!("#{} ({})", index + 1, o.shape.kind())
    } else {
        format!("'{}'", o.name)
    }
}

impl ObstacleGeom {
    /// The parry geometry of the cell's obstacle `index`.
    pub fn new(index: usize, o: &Obstacle) -> Result<ObstacleGeom, CollideError> {
        let label = obstacle_label(index, o);
        let bad = |message: String| CollideError::BadObstacle { obstacle: label.clone(), message };
        let pose = *o.shape.pose();
        if !pose.is_finite() {
            return Err(bad("its pose is not finite".into()));
        }
        let positive = |v: f64, what: &str| -> Result<f32, CollideError> {
            if v.is_finite() && v > 0.0 {
                Ok(v as f32)
            } else {
                Err(bad(format!("{what} must be a positive finite number (found {v})")))
            }
        };
        match &o.shape {
            ObstacleShape::Box { size, .. } => {
                let h = Vec3::new(positive(size.x, "the box size")?, positive(size.y, "the box size")?, positive(size.z, "the box size")?) * 0.5;
                Ok(ObstacleGeom { label: label.clone(), shape: SharedShape::new(Cuboid::new(h)), local: Frame::IDENTITY, vol: Volumes::cuboid(Vec3::ZERO, Mat3::IDENTITY, h), solid: false, pose })
            }
            ObstacleShape::Cylinder { radius, length, .. } => {
                let (r, l) = (positive(*radius, "the radius")?, positive(*length, "the length")?);
                Ok(ObstacleGeom {
                    label: label.clone(),
                    shape: SharedShape::new(Cylinder::new(l * 0.5, r)),
                    // parry's cylinder runs along y, the cell's along z.
                    local: Frame { rot: Mat3::from_rotation_x(std::f32::consts::FRAC_PI_2), pos: Vec3::ZERO },
                    vol: Volumes::round(Vec3::ZERO, Mat3::IDENTITY, 2, r, l * 0.5, 0.0),
                    solid: false,
                    pose,
                })
            }
            ObstacleShape::Mesh { file, mesh, .. } => {
                let empty = || CollideError::EmptyMesh { obstacle: label.clone(), file: file.clone() };
                let bad_mesh = |message: String| CollideError::BadMesh { obstacle: label.clone(), file: file.clone(), message };
                if mesh.triangles.is_empty() || mesh.vertices.is_empty() {
                    return Err(empty());
                }
                if mesh.vertices.iter().flatten().any(|x| !x.is_finite()) {
                    return Err(bad_mesh("a vertex coordinate is not finite".into()));
                }
                if let Some(t) = mesh.triangles.iter().find(|t| t.iter().any(|&i| i as usize >= mesh.vertices.len())) {
                    return Err(bad_mesh(format!("triangle {t:?} refers to a vertex that does not exist")));
                }
                let vertices: Vec<Vec3> = mesh.vertices.iter().map(|v| Vec3::from(*v)).collect();
                let flags = TriMeshFlags::MERGE_DUPLICATE_VERTICES | TriMeshFlags::DELETE_DEGENERATE_TRIANGLES;
                let tri = std::panic::catch_unwind(|| TriMesh::with_flags(vertices, mesh.triangles.clone(), flags)).map_err(|_| bad_mesh("parry failed on this mesh".into()))?;
                let tri = match tri {
                    Ok(t) => t,
                    Err(TriMeshBuilderError::EmptyIndices) => return Err(empty()),
                    Err(e) => return Err(bad_mesh(e.to_string())),
                };
                // Drop zero-area triangles that survive the index-based cleaning.
                let live: Vec<[u32; 3]> = tri
                    .indices()
                    .iter()
                    .copied()
                    .filter(|t| {
                        let v = tri.vertices();
                        (v[t[1] as usize] - v[t[0] as usize]).cross(v[t[2] as usize] - v[t[0] as usize]).length_squared() > 0.0
                    })
                    .collect();
                if live.is_empty() {
                    return Err(empty());
                }
                let tri = if live.len() == tri.indices().len() { tri } else { TriMesh::new(tri.vertices().to_vec(), live).map_err(|e| bad_mesh(e.to_string()))? };
                let solid = mesh_is_closed(tri.indices());
                let aabb = tri.local_aabb();
                let half = ((aabb.maxs - aabb.mins) * 0.5).max(Vec3::splat(1e-6));
                Ok(ObstacleGeom { label: label.clone(), shape: SharedShape::new(tri), local: Frame::IDENTITY, vol: Volumes::bounded((aabb.mins + aabb.maxs) * 0.5, Mat3::IDENTITY, half), solid, pose })
            }
        }
    }

    /// This obstacle in the frame `base` (world → base is `base⁻¹`).
    pub fn placed_in(&self, base: &Pose) -> PlacedObstacle {
        let frame = Frame::from_pose(&base.inverse().mul(&self.pose));
        let shape_frame = frame.mul(&self.local);
        let vol = self.vol.transformed(&frame);
        PlacedObstacle { parry: shape_frame.to_parry(), to_local: shape_frame.inverse(), aabb_center: vol.obb.center, aabb_half: vol.obb.aabb_half(), vol }
    }
}

impl PlacedObstacles {
    /// Every obstacle of `geoms` in the frame `base`, those `skip` names placed a
    /// thousand kilometres away, where no bound ever lets a test reach them (a robot's
    /// own pieces among the neighbours-at-home obstacles; indices stay those of `geoms`).
    pub fn new_skipping(geoms: &[ObstacleGeom], base: &Pose, skip: impl Fn(usize) -> bool) -> PlacedObstacles {
        let away = base.mul(&Pose::from_translation(glam::DVec3::new(1e6, 1e6, 1e6)));
        let placed: Vec<PlacedObstacle> = geoms.iter().enumerate().map(|(k, g)| g.placed_in(if skip(k) { &away } else { base })).collect();
        let boxes: Vec<(Vec3, Vec3)> = placed.iter().map(|p| (p.aabb_center, p.aabb_half)).collect();
        PlacedObstacles { aabbs: AabbSoa::new(&boxes), placed }
    }
}
