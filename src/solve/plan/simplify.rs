//! The path simplifier (paper step 3.2), a pass of its own over any path: random
//! shortcutting, then vertex reduction.
//!
//! A path is a list of configurations, start first and goal last, joined by straight
//! joint-space segments. Both passes ask `valid(a, b, from_start, to_goal)` whether the
//! straight segment `a → b` is clear; `from_start` / `to_goal` say whether `a` is the
//! path's start and `b` its goal, so the caller can apply the targets' approach corridors there.
//! Neither pass lengthens a path under a metric with the triangle inequality.

use crate::geom::Joints;
use crate::motion::MotionModel;
use rand::{Rng, RngExt};

/// Random shortcutting: `tries` times, pick two configurations `i < j − 1` of the path;
/// when the straight segment between them is valid, drop the configurations between.
/// Stops early when every pair of the current path has failed (or only the two ends
/// are left). Returns how many configurations were dropped.
pub fn shortcut<R: Rng + ?Sized, F: FnMut(&Joints, &Joints, bool, bool) -> bool>(path: &mut Vec<Joints>, tries: usize, rng: &mut R, mut valid: F) -> usize {
    let before = path.len();
    // Pairs of the current path known to fail; forgotten when the path changes.
    let mut failed: Vec<(usize, usize)> = Vec::new();
    for _ in 0..tries {
        let n = path.len();
        if n < 3 {
            break;
        }
        let pairs = (n - 1) * (n - 2) / 2; // pairs (i, j) with j ≥ i + 2
        if failed.len() >= pairs {
            break;
        }
        let (i, j) = loop {
            let i = rng.random_range(0..n - 2);
            let j = rng.random_range(i + 2..n);
            if !failed.contains(&(i, j)) {
                break (i, j);
            }
        };
        if valid(&path[i], &path[j], i == 0, j == n - 1) {
            path.drain(i + 1..j);
            failed.clear();
        } else {
            failed.push((i, j));
        }
    }
    before - path.len()
}

/// Vertex reduction: drop each intermediate configuration whose two neighbours see each
/// other, greedily from the start, until a pass drops none. Returns how many were
/// dropped.
pub fn reduce_vertices<F: FnMut(&Joints, &Joints, bool, bool) -> bool>(path: &mut Vec<Joints>, mut valid: F) -> usize {
    let before = path.len();
    loop {
        let mut dropped = false;
        let mut k = 1;
        while k + 1 < path.len() {
            if valid(&path[k - 1], &path[k + 1], k == 1, k + 2 == path.len()) {
                path.remove(k);
                dropped = true;
            } else {
                k += 1;
            }
        }
        if !dropped {
            break;
        }
    }
    before - path.len()
}

/// The motion time along `path` (seconds): the sum over its segments.
pub fn path_time(motion: &MotionModel, path: &[Joints]) -> f64 {
    path.windows(2).map(|w| motion.time(&w[0], &w[1])).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::Metric;
    use rand::SeedableRng;

    /// A wall at x ∈ [1, 2] for y < 5 in the plane of joints 1 and 2.
    fn clear(a: &Joints, b: &Joints) -> bool {
        (0..=100).all(|i| {
            let t = f64::from(i) / 100.0;
            let (x, y) = (a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t);
            !((1.0..=2.0).contains(&x) && y < 5.0)
        })
    }

    fn p(x: f64, y: f64) -> Joints {
        [x, y, 0.0, 0.0, 0.0, 0.0]
    }

    fn zigzag() -> Vec<Joints> {
        let mut path = vec![p(0.0, 0.0)];
        for k in 1..=10 {
            path.push(p(if k % 2 == 0 { 0.2 } else { -0.2 }, f64::from(k) * 0.6));
        }
        path.extend([p(1.5, 6.0), p(3.0, 6.0), p(3.2, 3.0), p(3.0, 0.0)]);
        path
    }

    #[test]
    fn shortcuts_keep_the_path_valid_and_not_longer() {
        let motion = MotionModel::from_limits(Metric::MaxJointTime, [1.0; 6], [2.0; 6], [20.0; 6]);
        let mut rng = rand::rngs::StdRng::seed_from_u64(5);
        let mut path = zigzag();
        let (start, goal, before) = (path[0], *path.last().unwrap(), path_time(&motion, &path));
        let dropped = shortcut(&mut path, 200, &mut rng, |a, b, _, _| clear(a, b));
        assert!(dropped > 0);
        assert_eq!((path[0], *path.last().unwrap()), (start, goal));
        assert!(path.windows(2).all(|w| clear(&w[0], &w[1])));
        assert!(path_time(&motion, &path) <= before + 1e-12);
        reduce_vertices(&mut path, |a, b, _, _| clear(a, b));
        assert!(path.windows(2).all(|w| clear(&w[0], &w[1])));
        // Around the wall takes at least one point over it; the zigzag is gone.
        assert!((3..=5).contains(&path.len()), "{path:?}");
    }

    #[test]
    fn vertex_reduction_tells_the_ends() {
        let mut path = vec![p(0.0, 0.0), p(0.5, 0.0), p(1.0, 0.0), p(1.5, 0.0)];
        let mut calls = Vec::new();
        reduce_vertices(&mut path, |_, _, s, g| {
            calls.push((s, g));
            true
        });
        assert_eq!(path.len(), 2);
        assert_eq!(calls, [(true, false), (true, true)]);
    }

    #[test]
    fn a_straight_path_is_left_alone() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(1);
        let mut path = vec![p(0.0, 0.0), p(1.0, 1.0)];
        assert_eq!(shortcut(&mut path, 10, &mut rng, |_, _, _, _| true), 0);
        assert_eq!(reduce_vertices(&mut path, |_, _, _, _| true), 0);
    }
}
