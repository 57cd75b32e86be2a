//! Departure and approach configurations: the gun backed off a weld along its approach
//! axis. A configuration at a target touches the part (the approach corridor allows it
//! there, and only along the axis); a random roadmap node seldom sees it along a
//! straight joint-space segment, but the same arm a few centimetres back along the tool
//! axis usually does. The same chain read backwards is the approach of a goal at a
//! target ([`Roadmap::query`] builds both).
//!
//! At the edge of a robot's reach the arm may not back off along the axis at all (p4's
//! W034 for R5, folded back in front of its own base: no IK 50 mm back). The chain is
//! then tried along axes tilted a little about the weld ([`DEPART_TILTS`]): the tip
//! leaves the weld at a slant but inside the corridor, which the segment check decides.

use super::Roadmap;
use crate::collide::World;
use crate::geom::{Joints, Pose};
use glam::{DMat3, DVec3};

/// Distances (metres) the TCP is backed off along its z axis: the chain starts at the
/// first of them that works and goes on outwards while each next one works. The first,
/// 60 mm, is just beyond the default 50 mm margin the tip must keep from a sheet square
/// to the axis once it is off the weld, for welds at the edge of a robot's reach (p4's
/// W015 for R3 is not reachable 100 mm back).
pub const DEPART_DISTANCES: [f64; 7] = [0.06, 0.10, 0.15, 0.20, 0.30, 0.45, 0.60];

/// Tilts (degrees) of the back-off axis from the approach axis, tried in this order
/// when the chain along the axis itself is empty, each towards [`DEPART_AZIMUTHS`]
/// directions about it. The tilted axis runs through the weld, and the gun turns with
/// it: the tip stays on the axis it leaves along. At 10° the TCP 60 mm back is 10 mm
/// off the approach axis; the segment check with the target's corridor decides whether
/// the tip keeps clear of the part outside the corridor on the way.
pub const DEPART_TILTS: [f64; 2] = [5.0, 10.0];

/// Directions about the approach axis each tilt is tried towards, evenly spaced.
pub const DEPART_AZIMUTHS: usize = 8;

impl Roadmap {
    /// The departure from a weld at configuration `q` (target `target`), as a chain of
    /// configurations with the TCP backed off further and further along its own z axis
    /// (the approach axis), at the [`DEPART_DISTANCES`]; read backwards it is the
    /// approach. Each link of the chain is the IK solution nearest (in motion time) to
    /// the one before, collision-free without any corridor, and joined to it by a
    /// valid straight segment: the first one from `q` with `target`'s approach corridor
    /// (the segment has the target at one end), the others without (as `takt check`
    /// sees a segment between two via points). When not even the first works along the
    /// axis, the longest chain along an axis tilted by the first of [`DEPART_TILTS`]
    /// that gives one (towards [`DEPART_AZIMUTHS`] directions); empty when none does.
    pub fn departure(&self, world: &World, q: &Joints, target: usize) -> Vec<Joints> {
        self.departure_counted(world, q, target).0
    }

    /// [`Roadmap::departure`] with the configuration checks it took.
    pub(crate) fn departure_counted(&self, world: &World, q: &Joints, target: usize) -> (Vec<Joints>, u64) {
        let mut checks = 0u64;
        if !q.iter().all(|v| v.is_finite()) {
            return (Vec::new(), 0);
        }
        let tcp = self.model.fk_tcp(q, &self.tool);
        let mut sols = Vec::with_capacity(16);
        let chain = self.chain_along(world, q, target, &tcp, &mut sols, &mut checks);
        if !chain.is_empty() {
            return (chain, checks);
        }
        for tilt in DEPART_TILTS {
            let mut best: Vec<Joints> = Vec::new();
            for k in 0..DEPART_AZIMUTHS {
                let azimuth = std::f64::consts::TAU * k as f64 / DEPART_AZIMUTHS as f64;
                let about = DVec3::new(azimuth.cos(), azimuth.sin(), 0.0);
                let tilted = Pose { rotation: tcp.rotation * DMat3::from_axis_angle(about, tilt.to_radians()), translation: tcp.translation };
                let chain = self.chain_along(world, q, target, &tilted, &mut sols, &mut checks);
                if chain.len() > best.len() {
                    best = chain;
                }
            }
            if !best.is_empty() {
                return (best, checks);
            }
        }
        (Vec::new(), checks)
    }

    /// The chain from `q` backing off along the z axis of `frame` (a TCP frame at the
    /// weld) at the [`DEPART_DISTANCES`] (see [`Roadmap::departure`]).
    fn chain_along(&self, world: &World, q: &Joints, target: usize, frame: &Pose, sols: &mut Vec<Joints>, checks: &mut u64) -> Vec<Joints> {
        let mut chain: Vec<Joints> = Vec::new();
        for d in DEPART_DISTANCES {
            let prev = *chain.last().unwrap_or(q);
            self.model.ik_tcp(&frame.backed_off(d), &self.tool, sols);
            let next = sols.iter().copied().min_by(|a, b| self.motion.time(a, &prev).total_cmp(&self.motion.time(b, &prev)));
            let ok = next.is_some_and(|r| {
                *checks += 1;
                if !world.config_valid(self.robot, &r, None) {
                    return false;
                }
                // Only the segment that leaves the weld has the target at an end.
                let exempt = if chain.is_empty() { [Some(target), None] } else { [None, None] };
                let seg = world.segment_check(self.robot, &prev, &r, exempt);
                *checks += seg.checks as u64;
                seg.valid
            });
            match (ok, next) {
                (true, Some(r)) => chain.push(r),
                _ if chain.is_empty() => continue,
                _ => break,
            }
        }
        chain
    }
}
