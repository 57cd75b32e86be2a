//! The roadmap cache key: a stable 64-bit FNV-1a hash of everything a roadmap depends
//! on. `std`'s `DefaultHasher` is not used: its output may change between Rust versions.

use super::{PlanError, RoadmapParams};
use crate::cell::{Cell, ObstacleShape};
use crate::collide::World;
use crate::geom::Pose;
use crate::robot::{RobotModel, Shape, TriMesh};

/// 64-bit FNV-1a over bytes; numbers are fed as little-endian bytes, floats as their
/// IEEE bits (with −0 read as +0), so the hash is the same on every platform and build.
#[derive(Clone, Copy, Debug)]
pub struct Fnv1a(u64);

impl Default for Fnv1a {
    fn default() -> Self {
        Fnv1a::new()
    }
}

impl Fnv1a {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;

    /// A hasher in its initial state.
    pub fn new() -> Self {
        Fnv1a(Self::OFFSET)
    }

    /// Feeds bytes.
    #[inline]
    pub fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(Self::PRIME);
        }
    }

    /// Feeds a `u64` (8 bytes, little-endian).
    #[inline]
    pub fn write_u64(&mut self, v: u64) {
        self.write(&v.to_le_bytes());
    }

    /// Feeds a `usize` as a `u64`.
    #[inline]
    pub fn write_usize(&mut self, v: usize) {
        self.write_u64(v as u64);
    }

    /// Feeds an `f64` as its bits (−0 as +0).
    #[inline]
    pub fn write_f64(&mut self, v: f64) {
        self.write_u64(if v == 0.0 { 0 } else { v.to_bits() });
    }

    /// Feeds an `f32` as its bits (−0 as +0).
    #[inline]
    pub fn write_f32(&mut self, v: f32) {
        self.write(&(if v == 0.0 { 0u32 } else { v.to_bits() }).to_le_bytes());
    }

    /// Feeds a string: its length, then its UTF-8 bytes.
    pub fn write_str(&mut self, s: &str) {
        self.write_usize(s.len());
        self.write(s.as_bytes());
    }

    /// Feeds a pose: the rotation column by column, then the translation.
    pub fn write_pose(&mut self, p: &Pose) {
        for v in p.rotation.to_cols_array() {
            self.write_f64(v);
        }
        for v in p.translation.to_array() {
            self.write_f64(v);
        }
    }

    /// The hash.
    pub fn finish(&self) -> u64 {
        self.0
    }
}

/// Version of what the key covers; bumped when the roadmap's construction changes.
const KEY_VERSION: u64 = 2;

/// The cache key of robot `robot`'s roadmap in `cell` with `params`: a hash of takt's
/// version, the robot model (name, joint limits, speeds and accelerations, kinematic chain and
/// collision geometry), its base and tool poses, the motion-time metric, every
/// obstacle's shape and pose (mesh triangles included), the safety margin, the approach
/// corridor, the collision options in use by `world` (with `neighbour_homes`, every other
/// robot's model, base, tool and home), and every sampling parameter with
/// the seed. Targets and the robot's own home are not part of it: a roadmap does not
/// depend on them (nor on the other robots without `neighbour_homes`).
pub fn roadmap_key(cell: &Cell, world: &World, robot: usize, params: &RoadmapParams) -> Result<u64, PlanError> {
    let r = cell.robots.get(robot).ok_or(PlanError::UnknownRobot { index: robot, count: cell.robots.len() })?;
    let mut h = Fnv1a::new();
    h.write(b"takt-prm-key");
    h.write_u64(KEY_VERSION);
    h.write_str(env!("CARGO_PKG_VERSION"));
    hash_model(&mut h, &r.model);
    h.write_pose(&r.base);
    h.write_pose(&r.tool);
    h.write_str(cell.settings.metric.as_str());
    h.write_usize(cell.obstacles.len());
    for o in &cell.obstacles {
        hash_obstacle(&mut h, &o.shape);
    }
    h.write_f64(world.safety_margin());
    let (radius, depth) = world.approach_corridor();
    h.write_f64(radius);
    h.write_f64(depth);
    let o = world.options();
    for v in [o.tool_radius, o.tool_standoff, o.tip_radius, o.resolution, o.self_margin] {
        h.write_f64(v);
    }
    h.write(&[u8::from(o.tool), u8::from(o.gun_obstacles), u8::from(o.neighbour_homes)]);
    if o.neighbour_homes {
        // The other robots at home are obstacles of this one.
        for (k, other) in cell.robots.iter().enumerate().filter(|(k, _)| *k != robot) {
            h.write_usize(k);
            hash_model(&mut h, &other.model);
            h.write_pose(&other.base);
            h.write_pose(&other.tool);
            for v in other.home {
                h.write_f64(v);
            }
        }
    }
    h.write_usize(params.nodes);
    h.write_usize(params.k);
    h.write_f64(params.gaussian_share);
    h.write_f64(params.gaussian_sigma);
    h.write_f64(params.max_edge_time);
    h.write_u64(params.seed);
    Ok(h.finish())
}

fn hash_model(h: &mut Fnv1a, m: &RobotModel) {
    h.write_str(&m.name);
    for j in &m.joints {
        for v in [j.lower, j.upper, j.max_velocity, j.max_acceleration] {
            h.write_f64(v);
        }
    }
    h.write_usize(m.steps.len());
    for s in &m.steps {
        h.write_pose(&s.origin);
        match s.joint {
            None => h.write_u64(u64::MAX),
            Some((i, axis)) => {
                h.write_usize(i);
                for v in axis.to_array() {
                    h.write_f64(v);
                }
            }
        }
    }
    h.write_usize(m.links.len());
    for link in &m.links {
        h.write_usize(link.collision.len());
        for g in &link.collision {
            h.write_pose(&g.origin);
            hash_shape(h, &g.shape);
        }
    }
}

fn hash_shape(h: &mut Fnv1a, s: &Shape) {
    match s {
        Shape::Box { half_extents } => {
            h.write(b"box");
            for v in half_extents.to_array() {
                h.write_f64(v);
            }
        }
        Shape::Cylinder { radius, length } => {
            h.write(b"cylinder");
            h.write_f64(*radius);
            h.write_f64(*length);
        }
        Shape::Capsule { radius, length } => {
            h.write(b"capsule");
            h.write_f64(*radius);
            h.write_f64(*length);
        }
        Shape::Sphere { radius } => {
            h.write(b"sphere");
            h.write_f64(*radius);
        }
        Shape::Mesh(mesh) => {
            h.write(b"mesh");
            hash_mesh(h, mesh);
        }
    }
}

fn hash_obstacle(h: &mut Fnv1a, s: &ObstacleShape) {
    h.write_str(s.kind());
    h.write_pose(s.pose());
    match s {
        ObstacleShape::Box { size, .. } => {
            for v in size.to_array() {
                h.write_f64(v);
            }
        }
        ObstacleShape::Cylinder { radius, length, .. } => {
            h.write_f64(*radius);
            h.write_f64(*length);
        }
        ObstacleShape::Mesh { unit, mesh, .. } => {
            h.write_f64(*unit);
            hash_mesh(h, mesh);
        }
    }
}

fn hash_mesh(h: &mut Fnv1a, m: &TriMesh) {
    h.write_usize(m.vertices.len());
    for v in &m.vertices {
        for &c in v {
            h.write_f32(c);
        }
    }
    h.write_usize(m.triangles.len());
    for t in &m.triangles {
        for &i in t {
            h.write(&i.to_le_bytes());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_the_reference_values() {
        // From the FNV reference test suite.
        let hash = |s: &[u8]| {
            let mut h = Fnv1a::new();
            h.write(s);
            h.finish()
        };
        assert_eq!(hash(b""), 0xcbf29ce484222325);
        assert_eq!(hash(b"a"), 0xaf63dc4c8601ec8c);
        assert_eq!(hash(b"foobar"), 0x85944171f73967e8);
    }

    #[test]
    fn negative_zero_hashes_as_zero() {
        let (mut a, mut b) = (Fnv1a::new(), Fnv1a::new());
        a.write_f64(0.0);
        b.write_f64(-0.0);
        assert_eq!(a.finish(), b.finish());
    }
}
