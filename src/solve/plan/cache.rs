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

/// How much the cache folder's roadmap files may take together, bytes: after a save the
/// least recently used files beyond it are deleted. A roadmap grown to its 30,000-node
/// limit takes about 4 MB, so this keeps some 120 of them — every robot of dozens of
/// cells — where each edit of a base or an obstacle would otherwise leave a new file
/// per robot for ever.
pub const CACHE_BUDGET_BYTES: u64 = 512 << 20;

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

/// Marks a cache file as just used (its modification time is the use order [`prune`]
/// goes by). Best effort: a read-only cache still serves.
fn touch(path: &Path) {
    if let Ok(f) = std::fs::File::options().append(true).open(path) {
        let _ = f.set_modified(std::time::SystemTime::now());
    }
}

/// Deletes the least recently used roadmap files (`prm-*.bin`) of cache folder `dir`
/// until they take at most `budget` bytes together, never `keep` (the file just
/// written) and nothing else in the folder. Best effort: a file that cannot be read or
/// removed is passed over (another process may be using the folder too).
pub fn prune(dir: &Path, keep: &Path, budget: u64) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    let mut files: Vec<(std::time::SystemTime, u64, PathBuf)> = entries
        .filter_map(|e| {
            let e = e.ok()?;
            let name = e.file_name();
            let name = name.to_str()?;
            if !(name.starts_with("prm-") && name.ends_with(".bin")) {
                return None;
            }
            let meta = e.metadata().ok()?;
            meta.is_file().then(|| (meta.modified().unwrap_or(std::time::UNIX_EPOCH), meta.len(), e.path()))
        })
        .collect();
    let mut total: u64 = files.iter().map(|f| f.1).sum();
    if total <= budget {
        return;
    }
    files.sort();
    for (_, len, path) in files {
        if total <= budget {
            break;
        }
        if path != keep && std::fs::remove_file(&path).is_ok() {
            total -= len;
        }
    }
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
                touch(&path);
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
        prune(dir, &path, CACHE_BUDGET_BYTES);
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::{Duration, SystemTime};

    /// A file of `len` bytes in `dir`, last used `age_s` seconds ago.
    fn file(dir: &Path, name: &str, len: usize, age_s: u64) -> PathBuf {
        let path = dir.join(name);
        std::fs::write(&path, vec![0u8; len]).unwrap();
        let f = std::fs::File::options().append(true).open(&path).unwrap();
        f.set_modified(SystemTime::now() - Duration::from_secs(age_s)).unwrap();
        path
    }

    #[test]
    fn pruning_deletes_the_least_recently_used_roadmaps_beyond_the_budget_and_nothing_else() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        let oldest = file(d, "prm-0000000000000001.bin", 400, 400);
        let old = file(d, "prm-0000000000000002.bin", 400, 300);
        let recent = file(d, "prm-0000000000000003.bin", 400, 200);
        let kept = file(d, "prm-0000000000000004.bin", 400, 1000);
        let other = file(d, "notes.txt", 5000, 5000);
        // Within the budget: nothing goes.
        prune(d, &kept, 1600);
        assert!([&oldest, &old, &recent, &kept, &other].iter().all(|p| p.exists()));
        // 1,600 bytes of roadmaps against a budget of 900: the two least recently used
        // go, except the file just written, however old it looks.
        prune(d, &kept, 900);
        assert!(!oldest.exists() && !old.exists());
        assert!(recent.exists() && kept.exists() && other.exists());
        // A cache hit counts as a use.
        let again = file(d, "prm-0000000000000005.bin", 400, 500);
        touch(&again);
        prune(d, &kept, 800);
        assert!(!recent.exists(), "now the least recently used");
        assert!(again.exists() && kept.exists());
    }
}
