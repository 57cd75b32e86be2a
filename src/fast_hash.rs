//! A fast hasher for the solver's internal maps whose keys are small integers or the
//! bit patterns of joint vectors (edge overrides, remembered swept queries): one
//! multiply and rotate per word. Not resistant to chosen keys — these maps never hold
//! anything an outsider picks; std's SipHash costs several times more per lookup, and
//! the edge-cost lookup is in the routing solver's innermost loop.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// The multiplier (2⁶⁴ / φ, odd): spreads consecutive integers over the high bits.
const K: u64 = 0x9e37_79b9_7f4a_7c15;

/// Word-at-a-time multiplicative hasher (see the module docs).
#[derive(Clone, Copy, Default)]
pub struct FastHasher {
    hash: u64,
}

impl FastHasher {
    #[inline]
    fn add(&mut self, word: u64) {
        self.hash = (self.hash.rotate_left(5) ^ word).wrapping_mul(K);
    }
}

impl Hasher for FastHasher {
    #[inline]
    fn write(&mut self, bytes: &[u8]) {
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            self.add(u64::from_le_bytes(c.try_into().unwrap_or([0; 8])));
        }
        let rest = chunks.remainder();
        if !rest.is_empty() {
            let mut last = [0u8; 8];
            last[..rest.len()].copy_from_slice(rest);
            self.add(u64::from_le_bytes(last));
        }
    }

    #[inline]
    fn write_u8(&mut self, v: u8) {
        self.add(u64::from(v));
    }

    #[inline]
    fn write_u32(&mut self, v: u32) {
        self.add(u64::from(v));
    }

    #[inline]
    fn write_u64(&mut self, v: u64) {
        self.add(v);
    }

    #[inline]
    fn write_usize(&mut self, v: usize) {
        self.add(v as u64);
    }

    #[inline]
    fn finish(&self) -> u64 {
        // The low bits select the bucket: fold the well-mixed high half onto them.
        self.hash ^ (self.hash >> 32)
    }
}

/// A `HashMap` with [`FastHasher`].
pub type FastMap<K, V> = HashMap<K, V, BuildHasherDefault<FastHasher>>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edge_keys_spread_over_the_buckets_and_maps_behave() {
        // Node pairs of one robot (the edge-override keys): the low 8 bits of their
        // hashes, which pick the bucket in a map of 256, must not pile up.
        let mut buckets = [0usize; 256];
        for a in 0..64u32 {
            for b in a..a + 64 {
                let mut h = FastHasher::default();
                std::hash::Hash::hash(&(a, b), &mut h);
                buckets[(h.finish() & 255) as usize] += 1;
            }
        }
        let (lo, hi) = (buckets.iter().min().copied().unwrap_or(0), buckets.iter().max().copied().unwrap_or(0));
        assert!(lo >= 4 && hi <= 32, "4096 keys over 256 buckets: {lo}..{hi} per bucket");
        let mut m: FastMap<(u32, u32), f64> = FastMap::default();
        for k in 0..1000u32 {
            m.insert((k, k + 1), f64::from(k));
        }
        assert_eq!(m.len(), 1000);
        assert_eq!(m.get(&(500, 501)), Some(&500.0));
        assert_eq!(m.get(&(501, 500)), None);
    }
}
