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

impl TriMesh {
    /// A lighter copy for drawing: vertices snapped to a grid of `cell` metres (each
    /// occupied grid cell becomes one position, the mean of its vertices), triangles that
    /// collapse dropped, duplicates removed. Corners are kept apart by the direction of
    /// the faces around them (six axis buckets), so creases stay sharp when the renderer
    /// averages normals over shared vertices; positions depend on the grid cell only, so
    /// no cracks open between buckets. The error is at most one cell diagonal; what is
    /// smaller than a cell (bolt heads, fillets) goes. A `cell` that is not a positive
    /// finite number returns the mesh unchanged.
    pub fn clustered(&self, cell: f32) -> TriMesh {
        if !(cell.is_finite() && cell > 0.0) || self.triangles.is_empty() {
            return self.clone();
        }
        use std::collections::HashMap;
        let key = |v: &[f32; 3]| v.map(|x| (x / cell).floor() as i64);
        // Face direction per vertex: the sum of its triangles' (area-weighted) normals.
        let mut normals = vec![[0.0f32; 3]; self.vertices.len()];
        for t in &self.triangles {
            let [a, b, c] = t.map(|i| self.vertices[i as usize]);
            let (u, w) = ([b[0] - a[0], b[1] - a[1], b[2] - a[2]], [c[0] - a[0], c[1] - a[1], c[2] - a[2]]);
            let n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
            for &i in t {
                let m = &mut normals[i as usize];
                (0..3).for_each(|k| m[k] += n[k]);
            }
        }
        let bucket = |n: &[f32; 3]| {
            let k = (0..3).max_by(|&a, &b| n[a].abs().total_cmp(&n[b].abs())).unwrap_or(2);
            (k * 2 + usize::from(n[k] < 0.0)) as u8
        };
        // Grid cell → (position sum, count, index of its position); (cell, bucket) → vertex.
        let mut cells: HashMap<[i64; 3], ([f64; 3], u32, usize)> = HashMap::new();
        let mut positions: Vec<[f64; 3]> = Vec::new();
        for v in &self.vertices {
            let next = positions.len();
            let e = cells.entry(key(v)).or_insert(([0.0; 3], 0, next));
            if e.2 == next {
                positions.push([0.0; 3]);
            }
            (0..3).for_each(|k| e.0[k] += v[k] as f64);
            e.1 += 1;
        }
        for (sum, n, at) in cells.values() {
            positions[*at] = sum.map(|x| x / *n as f64);
        }
        let mut out = TriMesh::default();
        let mut vertex_of: HashMap<(usize, u8), u32> = HashMap::new();
        let mut remap = |i: u32, out: &mut TriMesh| -> (usize, u32) {
            let v = &self.vertices[i as usize];
            let at = cells[&key(v)].2;
            let id = *vertex_of.entry((at, bucket(&normals[i as usize]))).or_insert_with(|| {
                out.vertices.push(positions[at].map(|x| x as f32));
                (out.vertices.len() - 1) as u32
            });
            (at, id)
        };
        let mut seen = std::collections::HashSet::new();
        for t in &self.triangles {
            let [(a, ia), (b, ib), (c, ic)] = t.map(|i| remap(i, &mut out));
            if a == b || b == c || a == c {
                continue;
            }
            // The same three grid cells once (in either winding order's rotation).
            let mut cells3 = [a, b, c];
            let first = (0..3).min_by_key(|&k| cells3[k]).unwrap_or(0);
            cells3.rotate_left(first);
            if seen.insert(cells3) {
                out.triangles.push([ia, ib, ic]);
            }
        }
        if out.triangles.is_empty() {
            return self.clone();
        }
        out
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
