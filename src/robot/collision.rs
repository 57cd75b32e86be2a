//! A model's collision geometry from its description: mesh collision geometry is
//! replaced by a conservative convex fit ([`super::convex_fit`]) unless the description
//! says its meshes already are convex pieces; primitives stay as they are.

use super::convex_fit::{fit_link, ConvexPiece, FitOptions, LinkFit};
use super::{Link, LinkGeometry, Shape, TriMesh};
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
    /// Each link's meshes together get a conservative convex fit (default: real CAD
    /// meshes, e.g. a ROS-Industrial support package).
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
    /// Convex pieces of the model.
    pub pieces: usize,
    /// Hull vertices of all pieces.
    pub vertices: usize,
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

/// Replaces the mesh collision geometry of every link by its convex fit and reports
/// each fitted link. Fits are remembered per process (the same meshes and options give
/// the same pieces), so loading a model twice fits it once.
pub fn fit_links(links: &mut [Link], options: &FitOptions) -> Result<Vec<LinkCollisionReport>, String> {
    let mut reports = Vec::new();
    for link in links.iter_mut() {
        let (meshes, kept): (Vec<LinkGeometry>, Vec<LinkGeometry>) = std::mem::take(&mut link.collision).into_iter().partition(|g| matches!(g.shape, Shape::Mesh(_)));
        link.collision = kept;
        if meshes.is_empty() {
            continue;
        }
        let (vertices, triangles) = merged_in_link_frame(&meshes);
        let fit = remembered_fit(&vertices, &triangles, options).map_err(|e| format!("link '{}': {e}", link.name))?;
        for piece in &fit.pieces {
            link.collision.push(LinkGeometry { origin: Pose::IDENTITY, shape: Shape::Mesh(Arc::new(piece_mesh(piece))), color: None });
        }
        reports.push(report(&link.name, &fit));
    }
    Ok(reports)
}

/// The report of a fit.
pub fn report(link: &str, fit: &LinkFit) -> LinkCollisionReport {
    LinkCollisionReport {
        link: link.to_string(),
        pieces: fit.pieces.len(),
        vertices: fit.pieces.iter().map(|p| p.vertices.len()).sum(),
        mesh_volume: fit.mesh_volume,
        hull_volume: fit.hull_volume,
        model_volume: fit.model_volume,
        worst_outside: fit.worst_outside,
    }
}

/// A convex piece as a triangle mesh.
pub fn piece_mesh(piece: &ConvexPiece) -> TriMesh {
    TriMesh { vertices: piece.vertices.iter().map(|v| v.to_array()).collect(), triangles: piece.triangles.clone() }
}

/// All mesh entries of a link in one vertex/triangle list, in the link frame.
pub fn merged_in_link_frame(meshes: &[LinkGeometry]) -> (Vec<Vec3>, Vec<[u32; 3]>) {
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

fn remembered_fit(vertices: &[Vec3], triangles: &[[u32; 3]], options: &FitOptions) -> Result<Arc<LinkFit>, String> {
    static FITS: OnceLock<Mutex<HashMap<u64, Arc<LinkFit>>>> = OnceLock::new();
    let mut h = std::collections::hash_map::DefaultHasher::new();
    for v in vertices {
        v.to_array().map(f32::to_bits).hash(&mut h);
    }
    triangles.hash(&mut h);
    (options.max_pieces, options.min_gain.to_bits(), options.offsets).hash(&mut h);
    let key = h.finish();
    let fits = FITS.get_or_init(Default::default);
    if let Some(f) = fits.lock().unwrap_or_else(|e| e.into_inner()).get(&key) {
        return Ok(f.clone());
    }
    let fit = Arc::new(fit_link(vertices, triangles, options)?);
    fits.lock().unwrap_or_else(|e| e.into_inner()).insert(key, fit.clone());
    Ok(fit)
}
