//! Triangle meshes of link geometry (STL, COLLADA, OBJ through mesh-loader).

use super::RobotError;
use std::path::Path;

/// An indexed triangle mesh in metres.
#[derive(Clone, Debug, Default)]
pub struct TriMesh {
    /// Vertex positions.
    pub vertices: Vec<[f32; 3]>,
    /// Triangles as vertex indices.
    pub triangles: Vec<[u32; 3]>,
}

impl TriMesh {
    /// Loads every mesh of a file, merged into one, scaled by `scale` per axis.
    /// The format follows the extension (`.stl`, `.dae`, `.obj`).
    pub fn load(path: &Path, scale: [f64; 3]) -> Result<TriMesh, RobotError> {
        check_extension(path)?;
        let bytes = std::fs::read(path).map_err(|source| RobotError::Io { path: path.to_path_buf(), source })?;
        TriMesh::from_bytes(&bytes, path, scale)
    }

    /// Reads a mesh file already in memory (built-in models); `path` gives the format by
    /// its extension and names the file in messages.
    pub fn from_bytes(bytes: &[u8], path: &Path, scale: [f64; 3]) -> Result<TriMesh, RobotError> {
        check_extension(path)?;
        let loader = mesh_loader::Loader::default();
        // mesh-loader can panic on some malformed inputs; a bad file must be an error.
        let scene = std::panic::catch_unwind(|| loader.load_from_slice(bytes, path))
            .map_err(|_| RobotError::Mesh { path: path.to_path_buf(), message: "malformed mesh file".into() })?
            .map_err(|e| RobotError::Mesh { path: path.to_path_buf(), message: e.to_string() })?;
        let mut mesh = TriMesh::default();
        for m in &scene.meshes {
            let base = mesh.vertices.len() as u32;
            mesh.vertices.extend(m.vertices.iter().map(|v| [v[0] * scale[0] as f32, v[1] * scale[1] as f32, v[2] * scale[2] as f32]));
            mesh.triangles.extend(m.faces.iter().map(|f| [f[0] + base, f[1] + base, f[2] + base]));
        }
        if mesh.triangles.is_empty() {
            return Err(RobotError::Mesh { path: path.to_path_buf(), message: "the file holds no triangles".into() });
        }
        if let Some(t) = mesh.triangles.iter().find(|t| t.iter().any(|&i| i as usize >= mesh.vertices.len())) {
            return Err(RobotError::Mesh { path: path.to_path_buf(), message: format!("triangle {t:?} refers to a vertex that does not exist") });
        }
        if mesh.vertices.iter().flatten().any(|x| !x.is_finite()) {
            return Err(RobotError::Mesh { path: path.to_path_buf(), message: "a vertex coordinate is not a finite number".into() });
        }
        Ok(mesh)
    }

    /// Axis-aligned bounds `(min, max)` of the vertices, in the mesh frame.
    pub fn bounds(&self) -> ([f32; 3], [f32; 3]) {
        let mut lo = [f32::INFINITY; 3];
        let mut hi = [f32::NEG_INFINITY; 3];
        for v in &self.vertices {
            for i in 0..3 {
                lo[i] = lo[i].min(v[i]);
                hi[i] = hi[i].max(v[i]);
            }
        }
        (lo, hi)
    }
}

/// Refuses formats mesh-loader does not read, by extension.
fn check_extension(path: &Path) -> Result<(), RobotError> {
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    if matches!(ext.as_str(), "stl" | "dae" | "obj") {
        Ok(())
    } else {
        Err(RobotError::Mesh { path: path.to_path_buf(), message: format!("unsupported mesh format '.{ext}' (STL, COLLADA .dae and OBJ are supported)") })
    }
}
