//! A model's collision geometry from its description: mesh collision geometry is
//! replaced by a conservative fit of oriented boxes ([`super::convex_fit`]) unless the
//! description says its meshes already are convex pieces; primitives stay as they are.

use super::convex_fit::{fit_link_stages, FitBox, FitOptions, LinkFit};
use super::{ChainStep, Link, LinkGeometry, Shape};
use crate::geom::Pose;
use glam::Vec3;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::hash::{Hash, Hasher};
use std::sync::{Arc, Mutex, OnceLock};

/// How a description's collision meshes become the collision model.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CollisionMeshes {
    /// Each link's meshes together get a conservative fit of oriented boxes (default:
    /// real CAD meshes, e.g. a ROS-Industrial support package).
    #[default]
    Fit,
    /// Each mesh is one convex piece (already fitted, e.g. by `takt fit-collision`):
    /// its convex hull is used as it is.
    Convex,
}

/// What the collision model of one link is, against the mesh it was made from.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LinkCollisionReport {
    /// Link name.
    pub link: String,
    /// Boxes of the model.
    pub pieces: usize,
    /// The mesh's own volume (m³) when it is closed.
    pub mesh_volume: Option<f64>,
    /// The volume of one convex hull of the whole mesh (m³).
    pub hull_volume: f64,
    /// The model's volume (m³).
    pub model_volume: f64,
    /// The largest distance of a mesh vertex outside the model (m).
    pub worst_outside: f64,
}

impl LinkCollisionReport {
    /// The model's volume beyond the mesh, as a share of the mesh (closed meshes).
    pub fn over_coverage(&self) -> Option<f64> {
        self.mesh_volume.filter(|v| *v > 0.0).map(|v| self.model_volume / v - 1.0)
    }
}

/// Replaces the mesh collision geometry of every link by its box fit and reports each
/// fitted link. The robot's `budget` of boxes goes where it removes the most empty
/// space: every link starts with one box, and one more goes, again and again, to the
/// link whose fit with one more box sheds the deepest layer (volume removed over the
/// link's hull volume^⅔; up to `options.max_pieces` per link).
/// Fits are remembered per process (the same meshes and options give the same boxes),
/// so loading a model twice fits it once.
pub fn fit_links(links: &mut [Link], steps: &[ChainStep], options: &FitOptions, budget: usize) -> Result<Vec<LinkCollisionReport>, String> {
    let mut jobs = Vec::new();
    for (k, link) in links.iter_mut().enumerate() {
        // Link k is the child of step k − 1; a revolute step's axis passes through the
        // child's origin.
        let axis = k.checked_sub(1).and_then(|s| steps.get(s)).and_then(|s| s.joint).map(|(_, a)| a);
        let options = &FitOptions { axis, ..*options };
        let (meshes, kept): (Vec<LinkGeometry>, Vec<LinkGeometry>) = std::mem::take(&mut link.collision).into_iter().partition(|g| matches!(g.shape, Shape::Mesh(_)));
        link.collision = kept;
        if meshes.is_empty() {
            continue;
        }
        let (vertices, triangles) = merged_in_link_frame(&meshes);
        let fits = remembered_fit(&vertices, &triangles, options).map_err(|e| format!("link '{}': {e}", link.name))?;
        jobs.push((k, fits));
    }
    let mut count = vec![1usize; jobs.len()];
    let mut used = jobs.len();
    while used < budget {
        let gain = |(j, fits): (usize, &Arc<Vec<LinkFit>>)| -> Option<(usize, f64)> {
            let c = count[j];
            // The volume removed over the link's area scale: the mean depth of empty
            // space one more box takes off, so a wrist counts as much as an upper arm.
            let area = fits[0].hull_volume.powf(2.0 / 3.0).max(1e-9);
            (c < fits.len()).then(|| (j, (fits[c - 1].model_volume - fits[c].model_volume) / area))
        };
        let Some((j, g)) = jobs.iter().enumerate().filter_map(|(j, (_, f))| gain((j, f))).max_by(|a, b| a.1.total_cmp(&b.1)) else { break };
        if g <= 0.0 {
            break;
        }
        count[j] += 1;
        used += 1;
    }
    let mut reports = Vec::new();
    for ((k, fits), c) in jobs.iter().zip(count) {
        let fit = &fits[c - 1];
        links[*k].collision.extend(fit.pieces.iter().map(piece_geometry));
        reports.push(report(&links[*k].name, fit));
    }
    Ok(reports)
}

/// Boxes a robot's collision model gets by default: enough for the real arms to be
/// tighter than their single hulls, few enough that checks stay fast.
pub const DEFAULT_BOX_BUDGET: usize = 28;

/// The report of a fit.
fn report(link: &str, fit: &LinkFit) -> LinkCollisionReport {
    LinkCollisionReport {
        link: link.to_string(),
        pieces: fit.pieces.len(),
        mesh_volume: fit.mesh_volume,
        hull_volume: fit.hull_volume,
        model_volume: fit.model_volume,
        worst_outside: fit.worst_outside,
    }
}

/// A fitted piece as link geometry (URDF cylinders run along their z axis, as the
/// piece's).
fn piece_geometry(b: &FitBox) -> LinkGeometry {
    let shape = if b.round { Shape::Cylinder { radius: b.half.x, length: 2.0 * b.half.z } } else { Shape::Box { half_extents: b.half } };
    LinkGeometry { origin: Pose::new(b.axes, b.center), shape, color: None }
}

/// All mesh entries of a link in one vertex/triangle list, in the link frame.
fn merged_in_link_frame(meshes: &[LinkGeometry]) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for g in meshes {
        let Shape::Mesh(m) = &g.shape else { continue };
        let base = vertices.len() as u32;
        vertices.extend(m.vertices.iter().map(|v| g.origin.transform_point(Vec3::from(*v).as_dvec3()).as_vec3()));
        triangles.extend(m.triangles.iter().map(|t| t.map(|i| i + base)));
    }
    (vertices, triangles)
}

/// The fit of every piece count ([`fit_link_stages`]), remembered.
fn remembered_fit(vertices: &[Vec3], triangles: &[[u32; 3]], options: &FitOptions) -> Result<Arc<Vec<LinkFit>>, String> {
    static FITS: OnceLock<Mutex<HashMap<u64, Arc<Vec<LinkFit>>>>> = OnceLock::new();
    let mut h = std::collections::hash_map::DefaultHasher::new();
    for v in vertices {
        v.to_array().map(f32::to_bits).hash(&mut h);
    }
    triangles.hash(&mut h);
    (options.max_pieces, options.min_gain.to_bits(), options.offsets, options.axis.map(|a| a.to_array().map(f64::to_bits))).hash(&mut h);
    let key = h.finish();
    let fits = FITS.get_or_init(Default::default);
    if let Some(f) = fits.lock().unwrap_or_else(|e| e.into_inner()).get(&key) {
        return Ok(f.clone());
    }
    let fit = Arc::new(fit_link_stages(vertices, triangles, options)?);
    fits.lock().unwrap_or_else(|e| e.into_inner()).insert(key, fit.clone());
    Ok(fit)
}
