//! Departure and approach configurations: the gun backed off a weld along its approach
//! axis. A configuration at a target touches the part (the approach corridor allows it
//! there, and only along the axis); a random roadmap node seldom sees it along a
//! straight joint-space segment, but the same arm a few centimetres back along the tool
//! axis usually does. The same chain read backwards is the approach of a goal at a
//! target ([`Roadmap::query`] builds both).

use super::Roadmap;
use crate::collide::World;
use crate::geom::Joints;

/// Distances (metres) the TCP is backed off along its z axis: the chain starts at the
/// first of them that works and goes on outwards while each next one works. The first,
/// 60 mm, is just beyond the default 50 mm margin the tip must keep from a sheet square
/// to the axis once it is off the weld, for welds at the edge of a robot's reach (p4's
/// W015 for R3 is not reachable 100 mm back).
pub const DEPART_DISTANCES: [f64; 7] = [0.06, 0.10, 0.15, 0.20, 0.30, 0.45, 0.60];

impl Roadmap {
    /// The departure from a weld at configuration `q` (target `target`), as a chain of
    /// configurations with the TCP backed off further and further along its own z axis
    /// (the approach axis), at the [`DEPART_DISTANCES`]; read backwards it is the
    /// approach. Each link of the chain is the IK solution nearest (in motion time) to
    /// the one before, collision-free without any corridor, and joined to it by a
    /// valid straight segment: the first one from `q` with `target`'s approach corridor
    /// (the segment has the target at one end), the others without (as `takt check`
    /// sees a segment between two via points). Empty when not even the first works.
    pub fn departure(&self, world: &World, q: &Joints, target: usize) -> Vec<Joints> {
        self.departure_counted(world, q, target).0
    }

    /// [`Roadmap::departure`] with the configuration checks it took.
    pub(crate) fn departure_counted(&self, world: &World, q: &Joints, target: usize) -> (Vec<Joints>, u64) {
        let mut checks = 0u64;
        let mut chain: Vec<Joints> = Vec::new();
        if !q.iter().all(|v| v.is_finite()) {
            return (chain, 0);
        }
        let tcp = self.model.fk_tcp(q, &self.tool);
        let mut sols = Vec::with_capacity(16);
        for d in DEPART_DISTANCES {
            let prev = *chain.last().unwrap_or(q);
            self.model.ik_tcp(&tcp.backed_off(d), &self.tool, &mut sols);
            let next = sols.iter().copied().min_by(|a, b| self.motion.time(a, &prev).total_cmp(&self.motion.time(b, &prev)));
            let ok = next.is_some_and(|r| {
                checks += 1;
                if !world.config_valid(self.robot, &r, None) {
                    return false;
                }
                // Only the segment that leaves the weld has the target at an end.
                let exempt = if chain.is_empty() { [Some(target), None] } else { [None, None] };
                let seg = world.segment_check(self.robot, &prev, &r, exempt);
                checks += seg.checks as u64;
                seg.valid
            });
            match (ok, next) {
                (true, Some(r)) => chain.push(r),
                _ if chain.is_empty() => continue,
                _ => break,
            }
        }
        (chain, checks)
    }
}
