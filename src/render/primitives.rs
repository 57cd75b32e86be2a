//! Triangle meshes for the GPU: unit primitives (box, cylinder, sphere, cone) that
//! instances scale into place, and conversion of loaded link/obstacle meshes.

use crate::robot::{Facing, TriMesh};
use bytemuck::{Pod, Zeroable};
use glam::Vec3;
use std::f32::consts::TAU;

/// One mesh vertex: position and unit normal in the mesh frame.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct Vertex {
    /// Position.
    pub pos: [f32; 3],
    /// Unit normal.
    pub normal: [f32; 3],
}

/// An indexed triangle mesh ready for upload.
#[derive(Clone, Debug)]
pub struct MeshData {
    /// Vertices.
    pub vertices: Vec<Vertex>,
    /// Triangle list indices (counter-clockwise seen from outside).
    pub indices: Vec<u32>,
    /// Whether the triangles form a closed surface wound counter-clockwise from outside
    /// ([`Facing::Outward`]: drawn with back faces culled) or must be drawn two-sided.
    pub facing: Facing,
}

impl Default for MeshData {
    fn default() -> Self {
        MeshData { vertices: Vec::new(), indices: Vec::new(), facing: Facing::TwoSided }
    }
}

impl MeshData {
    /// A closed primitive built so far, declared outward (checked by the tests).
    fn closed(mut self) -> MeshData {
        self.facing = Facing::Outward;
        self
    }

    fn push(&mut self, pos: Vec3, normal: Vec3) -> u32 {
        self.vertices.push(Vertex { pos: pos.to_array(), normal: normal.to_array() });
        (self.vertices.len() - 1) as u32
    }

    /// The unit cube [-½, ½]³ with flat faces.
    pub fn unit_box() -> MeshData {
        let mut m = MeshData::default();
        for axis in 0..3 {
            for sign in [-1.0f32, 1.0] {
                let n = Vec3::from_array(std::array::from_fn(|i| if i == axis { sign } else { 0.0 }));
                let u = Vec3::from_array(std::array::from_fn(|i| if i == (axis + 1) % 3 { 1.0 } else { 0.0 }));
                let v = n.cross(u);
                let base = m.vertices.len() as u32;
                for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                    m.push((n + u * a + v * b) * 0.5, n);
                }
                m.indices.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
            }
        }
        m.closed()
    }

    /// The cylinder of radius 1 along z from −½ to ½, smooth sides, flat caps.
    pub fn unit_cylinder(segments: u32) -> MeshData {
        let mut m = MeshData::default();
        // The last segment ends exactly where the first starts (a closed seam).
        let ring = |k: u32| {
            let (s, c) = (TAU * (k % segments) as f32 / segments as f32).sin_cos();
            Vec3::new(c, s, 0.0)
        };
        for k in 0..segments {
            let (r0, r1) = (ring(k), ring(k + 1));
            let a = m.push(r0 - Vec3::Z * 0.5, r0);
            let b = m.push(r1 - Vec3::Z * 0.5, r1);
            let c = m.push(r1 + Vec3::Z * 0.5, r1);
            let d = m.push(r0 + Vec3::Z * 0.5, r0);
            m.indices.extend_from_slice(&[a, b, c, a, c, d]);
        }
        for (z, n) in [(0.5f32, Vec3::Z), (-0.5, -Vec3::Z)] {
            let centre = m.push(Vec3::Z * z, n);
            for k in 0..segments {
                let a = m.push(ring(k) + Vec3::Z * z, n);
                let b = m.push(ring(k + 1) + Vec3::Z * z, n);
                if z > 0.0 {
                    m.indices.extend_from_slice(&[centre, a, b]);
                } else {
                    m.indices.extend_from_slice(&[centre, b, a]);
                }
            }
        }
        m.closed()
    }

    /// The unit sphere, `rings` × `segments` quads.
    pub fn unit_sphere(rings: u32, segments: u32) -> MeshData {
        let mut m = MeshData::default();
        for i in 0..=rings {
            let (st, ct) = (std::f32::consts::PI * i as f32 / rings as f32).sin_cos();
            // The poles are points (sin π is not quite 0 in floating point).
            let (st, ct) = if i == 0 || i == rings { (0.0, ct.signum()) } else { (st, ct) };
            for k in 0..=segments {
                let (sp, cp) = (TAU * (k % segments) as f32 / segments as f32).sin_cos();
                let p = Vec3::new(st * cp, st * sp, ct);
                m.push(p, p);
            }
        }
        let row = segments + 1;
        for i in 0..rings {
            for k in 0..segments {
                let a = i * row + k;
                let (b, c, d) = (a + row, a + row + 1, a + 1);
                m.indices.extend_from_slice(&[a, b, c, a, c, d]);
            }
        }
        m.closed()
    }

    /// The cone with a base of radius 1 at z = 0 and its apex at z = 1.
    pub fn unit_cone(segments: u32) -> MeshData {
        let mut m = MeshData::default();
        for k in 0..segments {
            let ang = |k: f32| TAU * (k % segments as f32) / segments as f32;
            let dir = |a: f32| Vec3::new(a.cos(), a.sin(), 0.0);
            let (a0, a1, am) = (ang(k as f32), ang(k as f32 + 1.0), ang(k as f32 + 0.5));
            let n = |a: f32| (dir(a) + Vec3::Z).normalize();
            let p0 = m.push(dir(a0), n(a0));
            let p1 = m.push(dir(a1), n(a1));
            let apex = m.push(Vec3::Z, n(am));
            m.indices.extend_from_slice(&[p0, p1, apex]);
            let c = m.push(Vec3::ZERO, -Vec3::Z);
            let q0 = m.push(dir(a0), -Vec3::Z);
            let q1 = m.push(dir(a1), -Vec3::Z);
            m.indices.extend_from_slice(&[c, q1, q0]);
        }
        m.closed()
    }

    /// A loaded mesh with area-weighted vertex normals; a closed mesh wound inside out
    /// is turned outward (so it can be drawn with back faces culled).
    pub fn from_trimesh(mesh: &TriMesh) -> MeshData {
        let facing = mesh.facing();
        let triangles: Vec<[u32; 3]> = match facing {
            Facing::Inward => mesh.triangles.iter().map(|&[a, b, c]| [a, c, b]).collect(),
            _ => mesh.triangles.clone(),
        };
        let mut normals = vec![Vec3::ZERO; mesh.vertices.len()];
        for t in &triangles {
            let [a, b, c] = t.map(|i| Vec3::from_array(mesh.vertices[i as usize]));
            let n = (b - a).cross(c - a);
            for &i in t {
                normals[i as usize] += n;
            }
        }
        MeshData {
            vertices: mesh.vertices.iter().zip(&normals).map(|(p, n)| Vertex { pos: *p, normal: n.normalize_or(Vec3::Z).to_array() }).collect(),
            indices: triangles.iter().flatten().copied().collect(),
            facing: if facing == Facing::TwoSided { Facing::TwoSided } else { Facing::Outward },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(m: &MeshData) {
        assert_eq!(m.indices.len() % 3, 0);
        assert!(m.indices.iter().all(|&i| (i as usize) < m.vertices.len()));
        for v in &m.vertices {
            let n = Vec3::from_array(v.normal);
            assert!((n.length() - 1.0).abs() < 1e-4, "normal {n}");
        }
        // Counter-clockwise from outside: each face normal points away from the centre.
        for t in m.indices.chunks(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| Vec3::from_array(m.vertices[i as usize].pos));
            let n = (b - a).cross(c - a);
            let centre = (a + b + c) / 3.0;
            if n.length() > 1e-9 {
                assert!(n.dot(centre - mesh_centre(m)) > -1e-6, "inward face");
            }
        }
    }

    fn mesh_centre(m: &MeshData) -> Vec3 {
        let (lo, hi) = m.vertices.iter().fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), v| {
            let p = Vec3::from_array(v.pos);
            (lo.min(p), hi.max(p))
        });
        (lo + hi) * 0.5
    }

    /// The mesh as a [`TriMesh`] (positions and triangles only).
    fn as_trimesh(m: &MeshData) -> TriMesh {
        TriMesh { vertices: m.vertices.iter().map(|v| v.pos).collect(), triangles: m.indices.chunks(3).map(|t| [t[0], t[1], t[2]]).collect() }
    }

    #[test]
    fn primitives_are_closed_and_outward() {
        for m in [MeshData::unit_box(), MeshData::unit_cylinder(24), MeshData::unit_sphere(12, 24), MeshData::unit_cone(24)] {
            check(&m);
            // What they declare is what the triangles say.
            assert_eq!(m.facing, Facing::Outward);
            assert_eq!(as_trimesh(&m).facing(), Facing::Outward);
        }
    }

    #[test]
    fn an_inside_out_mesh_is_turned_outward_and_an_open_one_stays_two_sided() {
        let outward = as_trimesh(&MeshData::unit_box());
        let mut inside_out = outward.clone();
        inside_out.triangles.iter_mut().for_each(|t| t.swap(1, 2));
        let fixed = MeshData::from_trimesh(&inside_out);
        assert_eq!(fixed.facing, Facing::Outward);
        assert_eq!(as_trimesh(&fixed).facing(), Facing::Outward);
        check(&fixed);
        let mut open = outward;
        open.triangles.truncate(10);
        assert_eq!(MeshData::from_trimesh(&open).facing, Facing::TwoSided);
    }
}
