//! Choosing where each robot acquires its zones and the grant priority at equal
//! request times, by the nominal timeline. Every choice here is safe (a zone is never
//! acquired after its stretch starts, and the hold → request graph stays acyclic); the
//! choice only decides the planned waits, i.e. who tends to go first:
//!
//! - the two rules of [`AcquireRule`] (each zone at its stretch, or overlapping ones
//!   together), each under every candidate priority;
//! - `Thorough` (the solution `aware` returns): then a local search moves single
//!   acquisitions earlier (to the point where another zone of the robot is acquired, or
//!   the path's first point) or back to their stretch, kept when the objective of the
//!   nominal timeline drops — acquiring early reserves a zone, which is how a robot on
//!   the critical path is made to go first under first-come grants.

use super::timeline::{simulate, Deadlock, Timeline, Track};
use super::zones::{AcquireRule, Holds, Zone};
use crate::solve::Weights;

/// How much work the choice gets.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Effort {
    /// Both rules under the candidate priorities.
    Quick,
    /// Also the local search over acquire points.
    Thorough,
}

/// Most nominal timelines the local search simulates.
pub const MAX_POLISH_SIMULATIONS: usize = 4000;

/// The timing of every robot's path: motion time from the previous point, process time
/// per point.
pub struct Timing {
    /// Per robot, per point.
    pub time_from_prev: Vec<Vec<f64>>,
    /// Per robot, per point.
    pub process: Vec<Vec<f64>>,
}

/// What was chosen.
pub struct Choice {
    /// Where the zones are acquired.
    pub holds: Holds,
    /// The grant priority (rank per robot, lower first at equal request times).
    pub rank: Vec<usize>,
    /// Its nominal timeline.
    pub timeline: Timeline,
    /// Its objective.
    pub objective: f64,
}

struct Judge<'a> {
    timing: &'a Timing,
    zones: usize,
    weights: Weights,
    points: Vec<usize>,
}

impl Judge<'_> {
    fn run(&self, holds: &Holds, rank: &[usize]) -> Result<(f64, Timeline), Deadlock> {
        let plan = holds.schedule(&self.points);
        let tracks: Vec<Track> = plan
            .into_iter()
            .enumerate()
            .map(|(r, p)| {
                let (acquire, release) = p.into_iter().unzip();
                Track { time_from_prev: self.timing.time_from_prev[r].clone(), process: self.timing.process[r].clone(), acquire, release }
            })
            .collect();
        let tl = simulate(&tracks, self.zones, rank)?;
        let f = self.weights.objective(tl.finish.iter().sum(), tl.finish.iter().copied().fold(0.0, f64::max));
        Ok((f, tl))
    }
}

/// The best acquire points and priority for `zones` on paths timed by `timing`, among
/// the priorities `ranks` (at least one).
pub fn choose(zones: &[Zone], timing: &Timing, weights: Weights, ranks: &[Vec<usize>], effort: Effort) -> Result<Choice, Deadlock> {
    let points: Vec<usize> = timing.process.iter().map(Vec::len).collect();
    let judge = Judge { timing, zones: zones.len(), weights, points };
    let mut best: Option<Choice> = None;
    let consider = |holds: &Holds, rank: &Vec<usize>, best: &mut Option<Choice>| -> Result<(), Deadlock> {
        let (f, tl) = judge.run(holds, rank)?;
        if best.as_ref().is_none_or(|b| f < b.objective - 1e-12) {
            *best = Some(Choice { holds: holds.clone(), rank: rank.clone(), timeline: tl, objective: f });
        }
        Ok(())
    };
    for rule in [AcquireRule::Ordered, AcquireRule::Grouped] {
        let holds = Holds::new(zones, &judge.points, rule);
        for rank in ranks {
            consider(&holds, rank, &mut best)?;
        }
    }
    let Some(mut best) = best else { return Err(Deadlock { waiting: Vec::new() }) };
    if effort == Effort::Quick {
        return Ok(best);
    }
    // Local search over single acquire points under the best priority, first
    // improvement, until none or the simulation budget is spent.
    let mut simulations = 0;
    'search: loop {
        let mut improved = false;
        for r in 0..best.holds.robots.len() {
            for i in 0..best.holds.robots[r].len() {
                let h = best.holds.robots[r][i];
                let mut to: Vec<usize> = best.holds.robots[r].iter().map(|o| o.acquire).filter(|&a| a < h.acquire).collect();
                to.push(0);
                to.push(h.start);
                to.sort_unstable();
                to.dedup();
                for a in to.into_iter().filter(|&a| a != h.acquire) {
                    if simulations >= MAX_POLISH_SIMULATIONS {
                        break 'search;
                    }
                    let mut cand = best.holds.clone();
                    cand.robots[r][i].acquire = a;
                    if !cand.is_acyclic() {
                        continue;
                    }
                    simulations += 1;
                    let (f, tl) = judge.run(&cand, &best.rank)?;
                    if f < best.objective - 1e-9 {
                        best = Choice { holds: cand, rank: best.rank.clone(), timeline: tl, objective: f };
                        improved = true;
                        break;
                    }
                }
            }
        }
        if !improved {
            break;
        }
    }
    // The priority again for the holds found.
    let holds = best.holds.clone();
    let mut best = Some(best);
    for rank in ranks {
        consider(&holds, rank, &mut best)?;
    }
    best.ok_or(Deadlock { waiting: Vec::new() })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    #[test]
    fn the_choice_is_never_worse_than_either_rule_and_thorough_never_worse_than_quick() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(3);
        let weights = Weights { alpha: 1.0, beta: 1.0 };
        let mut strictly_better = 0;
        for round in 0..60 {
            let robots = rng.random_range(2..5);
            let points: Vec<usize> = (0..robots).map(|_| rng.random_range(4..14)).collect();
            let interval = |rng: &mut rand::rngs::StdRng, n: usize| {
                let s = rng.random_range(0..n - 1);
                (s, rng.random_range(s + 1..n))
            };
            let zones: Vec<Zone> = (0..rng.random_range(1..9))
                .map(|_| {
                    let a = rng.random_range(0..robots);
                    let b = (a + rng.random_range(1..robots)) % robots;
                    Zone {
                        robots: [a.min(b), a.max(b)],
                        stretch: if a < b { [interval(&mut rng, points[a]), interval(&mut rng, points[b])] } else { [interval(&mut rng, points[b]), interval(&mut rng, points[a])] },
                    }
                })
                .collect();
            let timing = Timing {
                time_from_prev: points.iter().map(|&n| (0..n).map(|_| rng.random_range(0.1..1.0)).collect()).collect(),
                process: points.iter().map(|&n| (0..n).map(|_| if rng.random_range(0..3) == 0 { 0.5 } else { 0.0 }).collect()).collect(),
            };
            let ranks = vec![(0..robots).collect::<Vec<usize>>(), (0..robots).rev().collect()];
            let judge = Judge { timing: &timing, zones: zones.len(), weights, points: points.clone() };
            let quick = choose(&zones, &timing, weights, &ranks, Effort::Quick).unwrap();
            for rule in [AcquireRule::Ordered, AcquireRule::Grouped] {
                for rank in &ranks {
                    let (f, _) = judge.run(&Holds::new(&zones, &points, rule), rank).unwrap();
                    assert!(quick.objective <= f + 1e-9, "round {round}: quick {} vs {rule:?} {f}", quick.objective);
                }
            }
            let thorough = choose(&zones, &timing, weights, &ranks, Effort::Thorough).unwrap();
            assert!(thorough.objective <= quick.objective + 1e-9, "round {round}");
            assert!(thorough.holds.is_acyclic());
            // Safe: no zone acquired after its stretch starts, released where it ends.
            for (r, mine) in thorough.holds.robots.iter().enumerate() {
                for h in mine {
                    let z = &zones[h.zone];
                    let k = if z.robots[0] == r { 0 } else { 1 };
                    assert!(h.acquire <= z.stretch[k].0 && h.release == z.stretch[k].1, "round {round}: {h:?}");
                }
            }
            // The figures are those of the timeline written.
            let (f, _) = judge.run(&thorough.holds, &thorough.rank).unwrap();
            assert!((f - thorough.objective).abs() < 1e-9);
            strictly_better += usize::from(thorough.objective < quick.objective - 1e-9);
        }
        assert!(strictly_better > 0, "moving acquisitions earlier never helped in 60 layouts");
    }
}
