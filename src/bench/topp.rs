//! An independent time-optimal parameterisation of a joint-space path: numerical
//! integration of the phase-plane limits on a fine grid (the classic forward/backward
//! sweep of Bobrow, Dubowsky and Gibson), written without the motion model's closed
//! forms, so `takt bench motion` and the tests can hold [`crate::motion::MotionModel`]
//! against it.
//!
//! The path is a polyline in joint space traversed from rest to rest. Along a piece,
//! `q(s) = q_i + s·(q_{i+1} − q_i)` with `s` in `[0, 1]`; with `x = ṡ²`, the joint limits
//! read `x ≤ min_j (v_j/|Δq_j|)²` and `|dx/ds| = 2|s̈| ≤ 2·min_j a_j/|Δq_j|`. At a corner
//! the direction of motion jumps, which bounded accelerations allow only at rest, so
//! `x = 0` there (and at both ends). The forward sweep raises `x` as fast as the
//! acceleration allows, the backward sweep lowers it so that braking is possible, and
//! the time is `∫ ds/√x`, exact for `x` linear between grid points.

use crate::geom::Joints;

/// Grid points per piece of the polyline used by [`path_time`]'s callers by default.
pub const DEFAULT_GRID: usize = 4000;

/// The minimum time (seconds) to traverse the polyline `points` from rest to rest under
/// per-joint speed limits `v` and acceleration limits `a`, stopping at every corner,
/// on a grid of `grid` steps per piece. Pieces of zero length take no time.
pub fn path_time(points: &[Joints], v: &Joints, a: &Joints, grid: usize) -> f64 {
    points.windows(2).map(|w| piece_time(&w[0], &w[1], v, a, grid)).sum()
}

/// One piece from rest to rest (the phase-plane sweep on its own grid).
pub fn piece_time(p: &Joints, q: &Joints, v: &Joints, a: &Joints, grid: usize) -> f64 {
    let grid = grid.max(2);
    // Bounds on the path parameter: speed² and acceleration (constant along a piece).
    let mut x_cap = f64::INFINITY;
    let mut u_cap = f64::INFINITY;
    let mut moves = false;
    for j in 0..6 {
        let d = (q[j] - p[j]).abs();
        if d > 0.0 {
            moves = true;
            x_cap = x_cap.min((v[j] / d).powi(2));
            u_cap = u_cap.min(a[j] / d);
        }
    }
    if !moves {
        return 0.0;
    }
    let h = 1.0 / grid as f64;
    let mut x = vec![0.0f64; grid + 1];
    // Forward: accelerate at the limit until the speed cap.
    for i in 0..grid {
        x[i + 1] = (x[i] + 2.0 * u_cap * h).min(x_cap);
    }
    x[grid] = 0.0;
    // Backward: brake at the limit into the end at rest.
    for i in (0..grid).rev() {
        x[i] = x[i].min(x[i + 1] + 2.0 * u_cap * h);
    }
    x[0] = 0.0;
    (0..grid)
        .map(|i| {
            let s = x[i].sqrt() + x[i + 1].sqrt();
            if s > 0.0 {
                2.0 * h / s
            } else {
                f64::INFINITY
            }
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_single_joint_long_move_is_the_textbook_trapezoid() {
        // 3 rad at 2 rad/s, 4 rad/s²: 3/2 + 2/4 = 2.0 s.
        let t = piece_time(&[0.0; 6], &[3.0, 0.0, 0.0, 0.0, 0.0, 0.0], &[2.0; 6], &[4.0; 6], 4000);
        assert!((t - 2.0).abs() < 1e-3, "{t}");
    }

    #[test]
    fn corners_stop_the_robot() {
        let path = [[0.0; 6], [1.0, 0.0, 0.0, 0.0, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0, 0.0, 0.0]];
        let whole = path_time(&path, &[10.0; 6], &[1.0; 6], 4000);
        // Two 1 rad moves, each 2·√(1/1) = 2 s (speed never reached).
        assert!((whole - 4.0).abs() < 1e-3, "{whole}");
    }
}
