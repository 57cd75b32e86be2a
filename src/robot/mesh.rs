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

/// How a mesh's triangles face, for drawing only their front sides.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Facing {
    /// A closed surface, every triangle counter-clockwise seen from outside: its back
    /// faces are never visible and need not be drawn.
    Outward,
    /// A closed surface wound the other way round (clockwise from outside).
    Inward,
    /// Open, or inconsistently wound: both sides must be drawn.
    TwoSided,
}

impl TriMesh {
    /// Whether the mesh is a closed, consistently wound surface, and which way round.
    /// Vertices at the same position count as one (files repeat them per triangle).
    /// Tolerant of what vertex clustering leaves: edges are judged by the positions
    /// they join, and up to [`FACING_SLACK`] of them may be open or wound against their
    /// neighbour (holes of that size show only as missing pixels at glancing angles).
    pub fn facing(&self) -> Facing {
        use std::collections::HashMap;
        let mut id: HashMap<[u32; 3], u32> = HashMap::with_capacity(self.vertices.len());
        let welded: Vec<u32> = self
            .vertices
            .iter()
            .map(|v| {
                let next = id.len() as u32;
                *id.entry(v.map(|x| (x + 0.0).to_bits())).or_insert(next)
            })
            .collect();
        // Undirected edge → (times traversed low → high, times high → low).
        let mut edges: HashMap<(u32, u32), (u32, u32)> = HashMap::with_capacity(self.triangles.len() * 2);
        let mut volume = 0.0f64;
        for t in &self.triangles {
            let w = t.map(|i| welded[i as usize]);
            if w[0] == w[1] || w[1] == w[2] || w[0] == w[2] {
                continue;
            }
            for k in 0..3 {
                let (a, b) = (w[k], w[(k + 1) % 3]);
                let e = edges.entry((a.min(b), a.max(b))).or_default();
                if a < b {
                    e.0 += 1;
                } else {
                    e.1 += 1;
                }
            }
            let [a, b, c] = t.map(|i| self.vertices[i as usize].map(f64::from));
            volume += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
        }
        if edges.is_empty() {
            return Facing::TwoSided;
        }
        let bad = edges.values().filter(|&&(f, b)| f != b).count();
        if bad as f64 > FACING_SLACK * edges.len() as f64 {
            Facing::TwoSided
        } else if volume > 0.0 {
            Facing::Outward
        } else {
            Facing::Inward
        }
    }
}

/// The share of a mesh's edges that may be open or inconsistently wound while
/// [`TriMesh::facing`] still calls it closed.
pub const FACING_SLACK: f64 = 0.02;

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

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit cube's corners and its twelve triangles, counter-clockwise from outside.
    fn cube() -> TriMesh {
        let vertices = (0..8).map(|i| [(i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32]).collect();
        let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
        let triangles = quads.iter().flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]).collect();
        TriMesh { vertices, triangles }
    }

    #[test]
    fn closed_meshes_are_told_from_open_and_inconsistent_ones() {
        assert_eq!(cube().facing(), Facing::Outward);
        let mut inward = cube();
        inward.triangles.iter_mut().for_each(|t| t.swap(1, 2));
        assert_eq!(inward.facing(), Facing::Inward);
        let mut open = cube();
        open.triangles.truncate(10);
        assert_eq!(open.facing(), Facing::TwoSided);
        let mut mixed = cube();
        mixed.triangles[3].swap(1, 2);
        assert_eq!(mixed.facing(), Facing::TwoSided);
        // Repeated vertices (one triple per triangle, as STL files have) are one.
        let c = cube();
        let soup = TriMesh { vertices: c.triangles.iter().flat_map(|t| t.map(|i| c.vertices[i as usize])).collect(), triangles: (0..12).map(|k| [3 * k, 3 * k + 1, 3 * k + 2]).collect() };
        assert_eq!(soup.facing(), Facing::Outward);
        assert_eq!(TriMesh::default().facing(), Facing::TwoSided);
    }

    #[test]
    fn the_built_in_arms_are_closed_also_when_lightened() {
        for name in ["fanuc-r2000ic-165f", "abb-irb2400-10"] {
            let model = crate::robot::catalog::builtin(name).expect("loads").expect("built in");
            for link in &model.links {
                for g in &link.visual {
                    if let crate::robot::Shape::Mesh(m) = &g.shape {
                        assert_eq!(m.facing(), Facing::Outward, "{name} {}", link.name);
                        for grid in [0.012, 0.027] {
                            assert_eq!(m.clustered(grid).facing(), Facing::Outward, "{name} {} at {grid} m", link.name);
                        }
                    }
                }
            }
        }
    }
}
