//! The roadmap disk cache: one file per roadmap key, holding the nodes and every edge
//! with its state, written atomically; a file that is missing, corrupt, truncated, of
//! another version or for another key is ignored and the roadmap rebuilt.
//!
//! # File format (`prm-<key as 16 hex digits>.bin`, little-endian)
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `TAKTPRM\0` |
//! | 4 | format version ([`CACHE_FORMAT_VERSION`]) |
//! | 8 | the roadmap key ([`roadmap_key`](super::roadmap_key)) |
//! | 8 | sampling rounds used (so that growth continues with fresh streams) |
//! | 4, 4 | node count `n`, edge count `m` |
//! | `48·n` | nodes: six `f64` joint values (radians) each |
//! | `9·m` | edges: node `a` (`u32`), node `b` (`u32`), state (`u8`: 0 unknown, 1 valid, 2 invalid) |
//! | 8 | FNV-1a of every byte before |
//!
//! Edge costs are not stored: they are recomputed from the nodes.

use super::key::Fnv1a;
use super::{EdgeState, PlanError, Roadmap, RoadmapParams};
use crate::cell::Cell;
use crate::collide::World;
use crate::geom::Joints;
use crate::solve::stop::{RoadmapProgress, RoadmapStage};
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::sync::mpsc::Sender;

/// Version of the cache file format.
pub const CACHE_FORMAT_VERSION: u32 = 1;

const MAGIC: &[u8; 8] = b"TAKTPRM\0";
const HEADER: usize = 8 + 4 + 8 + 8 + 4 + 4;
/// Files larger than this are not read (no real roadmap comes close).
const MAX_FILE: u64 = 1 << 31;

/// The default cache folder: `$XDG_CACHE_HOME/takt` when `XDG_CACHE_HOME` is set to an
/// absolute path, else `$HOME/.cache/takt`, else `takt-cache` in the system's temporary
/// folder. Callers pass the folder to [`Roadmap::load_or_build`] (a `--cache DIR`
/// option, a test's temporary folder), so this is only the fallback.
pub fn default_cache_dir() -> PathBuf {
    let absolute = |v: std::ffi::OsString| {
        let p = PathBuf::from(v);
        p.is_absolute().then_some(p)
    };
    if let Some(p) = std::env::var_os("XDG_CACHE_HOME").and_then(absolute) {
        return p.join("takt");
    }
    if let Some(p) = std::env::var_os("HOME").and_then(absolute) {
        return p.join(".cache").join("takt");
    }
    std::env::temp_dir().join("takt-cache")
}

/// The cache file name for a key.
fn file_name(key: u64) -> String {
    format!("prm-{key:016x}.bin")
}

impl Roadmap {
    /// The roadmap of robot `robot` from the cache folder `cache_dir` when it holds one
    /// for exactly this cell, robot, collision options and parameters (the
    /// [`roadmap_key`](super::roadmap_key)); otherwise [`Roadmap::build`] and write it
    /// there (a failed write only costs a rebuild next time). The flag is true when the
    /// roadmap came from the cache. `None` for `cache_dir` builds without the cache.
    ///
    /// A cached roadmap carries the edge states learnt before it was saved, and the
    /// nodes of its growth. The cache does not know takt's own code: after a change to
    /// the collision rules without a version bump, empty the folder.
    pub fn load_or_build(cell: &Cell, world: &World, robot: usize, params: &RoadmapParams, cache_dir: Option<&Path>) -> Result<(Roadmap, bool), PlanError> {
        Roadmap::load_or_build_reporting(cell, world, robot, params, cache_dir, None)
    }

    /// [`Roadmap::load_or_build`] reporting to `progress` (a [`RoadmapStage::Loaded`]
    /// report, or those of [`Roadmap::build_reporting`]); the roadmap keeps reporting
    /// there ([`Roadmap::set_progress`]).
    pub fn load_or_build_reporting(
        cell: &Cell,
        world: &World,
        robot: usize,
        params: &RoadmapParams,
        cache_dir: Option<&Path>,
        progress: Option<Sender<RoadmapProgress>>,
    ) -> Result<(Roadmap, bool), PlanError> {
        let Some(dir) = cache_dir else { return Ok((Roadmap::build_reporting(cell, world, robot, params, progress)?, false)) };
        let mut map = Roadmap::empty(cell, world, robot, params)?;
        let path = dir.join(file_name(map.key));
        if let Some(bytes) = read_small(&path) {
            if map.decode(&bytes).is_some() {
                map.set_progress(progress);
                map.report(RoadmapStage::Loaded);
                return Ok((map, true));
            }
        }
        let map = Roadmap::build_reporting(cell, world, robot, params, progress)?;
        let _ = map.save(dir);
        Ok((map, false))
    }

    /// The file of this roadmap in cache folder `dir`.
    pub fn cache_path(&self, dir: &Path) -> PathBuf {
        dir.join(file_name(self.key))
    }

    /// Writes the roadmap (nodes, edges and their states) to its file in cache folder
    /// `dir`, created if needed; atomically (a temporary file renamed into place), so a
    /// reader never sees half a file. Returns the file's path.
    pub fn save(&self, dir: &Path) -> Result<PathBuf, PlanError> {
        let path = self.cache_path(dir);
        let fail = |source| PlanError::CacheWrite { path: path.clone(), source };
        std::fs::create_dir_all(dir).map_err(fail)?;
        crate::atomic::write_replacing(&path, &self.encode(), false).map_err(fail)?;
        self.dirty.store(false, Ordering::Relaxed);
        Ok(path)
    }

    fn encode(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(HEADER + 48 * self.nodes.len() + 9 * self.edges.len() + 8);
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&CACHE_FORMAT_VERSION.to_le_bytes());
        out.extend_from_slice(&self.key.to_le_bytes());
        out.extend_from_slice(&self.rounds.to_le_bytes());
        out.extend_from_slice(&(self.nodes.len() as u32).to_le_bytes());
        out.extend_from_slice(&(self.edges.len() as u32).to_le_bytes());
        for q in &self.nodes {
            for v in q {
                out.extend_from_slice(&v.to_le_bytes());
            }
        }
        for (e, edge) in self.edges.iter().enumerate() {
            out.extend_from_slice(&edge.a.to_le_bytes());
            out.extend_from_slice(&edge.b.to_le_bytes());
            out.push(self.states.get(e).to_byte());
        }
        let mut h = Fnv1a::new();
        h.write(&out);
        out.extend_from_slice(&h.finish().to_le_bytes());
        out
    }

    /// Fills this empty roadmap from a cache file's bytes; `None` (and the roadmap left
    /// unusable) when anything does not check out.
    fn decode(&mut self, bytes: &[u8]) -> Option<()> {
        let body = bytes.len().checked_sub(8)?;
        let mut h = Fnv1a::new();
        h.write(&bytes[..body]);
        if h.finish() != u64::from_le_bytes(bytes[body..].try_into().ok()?) {
            return None;
        }
        let mut r = Reader { bytes: &bytes[..body], at: 0 };
        if r.take(8)? != MAGIC || r.u32()? != CACHE_FORMAT_VERSION || r.u64()? != self.key {
            return None;
        }
        let rounds = r.u64()?;
        let (n, m) = (r.u32()? as usize, r.u32()? as usize);
        if body != HEADER + 48 * n + 9 * m {
            return None;
        }
        let mut nodes: Vec<Joints> = Vec::with_capacity(n);
        for _ in 0..n {
            let mut q = [0.0; 6];
            for v in &mut q {
                *v = f64::from_le_bytes(r.take(8)?.try_into().ok()?);
            }
            if !(q.iter().all(|v| v.is_finite()) && self.space.contains(&q, 0.0)) {
                return None;
            }
            nodes.push(q);
        }
        for q in nodes {
            let x = self.space.coords(&q);
            if self.tree.size() > 0 && self.tree.nearest_one::<kiddo::Chebyshev>(&x).distance == 0.0 {
                return None; // a duplicate node: no build writes one
            }
            self.tree.add(&x, self.nodes.len() as u64);
            self.nodes.push(q);
            self.adjacency.push(Vec::new());
        }
        for _ in 0..m {
            let (a, b) = (r.u32()?, r.u32()?);
            let state = EdgeState::from_byte(r.take(1)?[0])?;
            if a >= b || b as usize >= n {
                return None;
            }
            let e = self.add_edge(a, b)?; // None: a duplicate edge
            self.states.set(e as usize, state);
        }
        self.rounds = rounds;
        self.dirty.store(false, Ordering::Relaxed);
        Some(())
    }
}

/// The file's bytes, unless it is missing, unreadable or implausibly large.
fn read_small(path: &Path) -> Option<Vec<u8>> {
    let meta = std::fs::metadata(path).ok()?;
    if !meta.is_file() || meta.len() > MAX_FILE {
        return None;
    }
    std::fs::read(path).ok()
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let s = self.bytes.get(self.at..self.at.checked_add(n)?)?;
        self.at += n;
        Some(s)
    }
    fn u32(&mut self) -> Option<u32> {
        Some(u32::from_le_bytes(self.take(4)?.try_into().ok()?))
    }
    fn u64(&mut self) -> Option<u64> {
        Some(u64::from_le_bytes(self.take(8)?.try_into().ok()?))
    }
}
