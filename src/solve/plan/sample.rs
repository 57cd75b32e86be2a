//! Valid roadmap samples, drawn in parallel and independent of the number of threads:
//! attempts come in fixed-size chunks, each with its own random stream (seed, stream,
//! chunk index), and the chunks' results are joined in chunk order.

use super::space::JointSpace;
use super::Fnv1a;
use crate::collide::World;
use crate::geom::Joints;
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;

/// Attempts per chunk.
const CHUNK: usize = 64;

/// Where samples are drawn.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SampleSpec<'a> {
    /// Share of the attempts that are Gaussian pairs.
    pub gaussian_share: f64,
    /// Their standard deviation (seconds of motion).
    pub gaussian_sigma: f64,
    /// Configurations to sample around (a query's start and goal), possibly none.
    pub centers: &'a [Joints],
    /// Share of the attempts drawn around `centers`.
    pub center_share: f64,
    /// The largest standard deviation of those (seconds of motion); each sample
    /// draws its own between an eighth of it and it.
    pub center_sigma: f64,
}

/// How many samples to draw, from which random streams.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Draw {
    /// Valid samples wanted.
    pub want: usize,
    /// The seed.
    pub seed: u64,
    /// The stream of the seed (one per sampling round).
    pub stream: u64,
    /// Give up after about this many attempts.
    pub max_tries: usize,
}

/// The outcome of [`valid_samples`].
pub(crate) struct Sampled {
    /// Valid configurations, at most the number asked for.
    pub nodes: Vec<Joints>,
    /// Attempts made.
    pub tried: usize,
    /// Configuration checks made (one or two per attempt).
    pub checks: u64,
}

/// Up to `draw.want` valid configurations of robot `robot` (no target's corridor),
/// drawn from random stream `draw.stream` of `draw.seed`; gives up after about
/// `draw.max_tries` attempts. `found(n)` hears after every batch how many it has.
pub(crate) fn valid_samples(world: &World, robot: usize, space: &JointSpace, spec: &SampleSpec<'_>, draw: Draw, found: &mut dyn FnMut(usize)) -> Sampled {
    let Draw { want, seed, stream, max_tries } = draw;
    let mut nodes = Vec::with_capacity(want);
    let mut next_chunk = 0u64;
    let mut tried = 0usize;
    let mut checks = 0u64;
    let threads = rayon::current_num_threads().max(1);
    while nodes.len() < want && tried < max_tries {
        // Enough chunks for what is missing at the rate seen so far, at least one per thread.
        let rate = if tried == 0 { 0.25 } else { (nodes.len() as f64 / tried as f64).max(0.01) };
        let missing = (want - nodes.len()) as f64 / rate / CHUNK as f64;
        let chunks = (missing.ceil() as usize).clamp(threads, 4096).min((max_tries - tried).div_ceil(CHUNK).max(1));
        let batch: Vec<(Vec<Joints>, u64)> = (next_chunk..next_chunk + chunks as u64).into_par_iter().map(|c| chunk(world, robot, space, spec, seed, stream, c)).collect();
        next_chunk += chunks as u64;
        tried += chunks * CHUNK;
        for (valid, n) in batch {
            checks += n;
            let room = want - nodes.len();
            nodes.extend(valid.into_iter().take(room));
        }
        found(nodes.len());
    }
    Sampled { nodes, tried, checks }
}

/// The valid configurations of one chunk of attempts, and the checks they took.
fn chunk(world: &World, robot: usize, space: &JointSpace, spec: &SampleSpec<'_>, seed: u64, stream: u64, index: u64) -> (Vec<Joints>, u64) {
    let mut h = Fnv1a::new();
    h.write_u64(seed);
    h.write_u64(stream);
    h.write_u64(index);
    let mut rng = rand::rngs::StdRng::seed_from_u64(h.finish());
    let checks = std::cell::Cell::new(0u64);
    let valid = |q: &Joints| {
        checks.set(checks.get() + 1);
        world.config_valid(robot, q, None)
    };
    let mut out = Vec::new();
    for _ in 0..CHUNK {
        let pick: f64 = rng.random();
        if !spec.centers.is_empty() && pick < spec.center_share {
            let c = &spec.centers[rng.random_range(0..spec.centers.len())];
            // Log-uniform scale in (σ/8, σ]: narrow passages of every width.
            let sigma = spec.center_sigma * (-3.0 * std::f64::consts::LN_2 * rng.random::<f64>()).exp();
            if let Some(q) = space.sample_near(&mut rng, c, sigma) {
                if valid(&q) {
                    out.push(q);
                }
            }
        } else if rng.random::<f64>() < spec.gaussian_share {
            let q1 = space.sample_uniform(&mut rng);
            let Some(q2) = space.sample_near(&mut rng, &q1, spec.gaussian_sigma) else { continue };
            let (v1, v2) = (valid(&q1), valid(&q2));
            match (v1, v2) {
                (true, false) => out.push(q1),
                (false, true) => out.push(q2),
                _ => {}
            }
        } else {
            let q = space.sample_uniform(&mut rng);
            if valid(&q) {
                out.push(q);
            }
        }
    }
    (out, checks.get())
}
