//! The configuration query: is robot `r` at joints `q` clear of the obstacles and of
//! itself? ([`World::config_valid`], [`World::config_contacts`], [`World::target_clear`]).
//!
//! Phases, cheapest first: FK of every link (f64) → per-piece oriented boxes and their
//! axis-aligned bounds (f32) → piece bounds against the obstacles' bounds in the
//! robot's base frame (a vectorised sweep over all obstacles, bounds inflated by the
//! margin) → separating-axis lower bound of the piece box against the obstacle box →
//! the exact parry test, only for pairs that come that far (and, for closed mesh
//! obstacles, the containment test). Self-collision: body bounds, piece bounds, SAT,
//! then parry, over the precomputed body pairs.

use super::bounds::{aabb_overlap, obb_separated, Frame, Obb, Volumes};
use super::contact::{Contact, Contacted};
use super::corridor::{clip, Span, TipRest};
use super::gjk::{self, Core, Prim};
use super::narrow::{mesh_contains, within};
use super::obstacles::{ObstacleGeom, PlacedObstacle};
use super::robot_shapes::BodyKind;
use super::world::{with_scratch, Placement, RobotEntry};
use super::World;
use crate::geom::Joints;
use glam::{DVec3, Vec3};
use parry3d::shape::{Cylinder, Shape};

/// The gun tip of a placed robot (base frame) and the parts of it the obstacles are
/// checked against.
#[derive(Clone, Copy, Debug)]
pub(crate) struct TipPlaced {
    pub rest: TipRest,
    /// The tip axis from the TCP (μ = 0) …
    pub front: DVec3,
    /// … to its back end (μ = 1).
    pub back: DVec3,
}

/// One part of the tip as a cylinder along the tip's axis: its centre (base frame)
/// and half length.
#[derive(Clone, Copy, Debug)]
pub(crate) struct TipCut {
    pub center: Vec3,
    pub half_len: f32,
}

impl TipPlaced {
    /// The whole tip is checked.
    pub const WHOLE: TipPlaced = TipPlaced { rest: TipRest::WHOLE, front: DVec3::ZERO, back: DVec3::ZERO };

    /// The gun body's margin when the arm's is `full`: `full` times the share of the tip
    /// (by length) outside the corridors, so 0 (no intersection allowed) with the whole
    /// tip in a corridor, and the full margin with none of it.
    #[inline]
    pub fn body_margin(&self, full: f32) -> f32 {
        full * self.rest.outside_share() as f32
    }

    /// The cylinder of the axis span `part`.
    #[inline]
    pub fn cut(&self, part: Span) -> TipCut {
        let d = self.back - self.front;
        TipCut { center: (self.front + d * (0.5 * (part.0 + part.1))).as_vec3(), half_len: (0.5 * (part.1 - part.0) * d.length()) as f32 }
    }
}

/// One side of a pair in the middle phase.
pub(crate) struct Side<'a> {
    /// The bounding box in the common frame.
    pub obb: &'a Obb,
    /// The volumes, in the frame `frame` takes to the common frame (`None`: already
    /// in the common frame).
    pub vol: &'a Volumes,
    pub frame: Option<&'a Frame>,
    pub shape: &'a dyn Shape,
}

impl Side<'_> {
    #[inline]
    fn place(&self, o: &Obb) -> Obb {
        match self.frame {
            Some(f) => o.transformed(f),
            None => *o,
        }
    }
}

/// The verdict of the middle phase.
pub(crate) enum Phase {
    /// Proven more than the margin apart.
    Clear,
    /// Proven to intersect.
    Hit,
    /// Needs the exact test.
    Exact,
}

/// Middle phase of a pair whose bounds overlap: the separating-axis lower bound on the
/// distance of their boxes, the turned boxes of round shapes included (clear when one
/// is above the margin); then, for two boxes and no margin, the SAT itself is exact;
/// then the intersection of their cores (a hit).
#[inline]
pub(crate) fn pair_phase(a: &Side<'_>, b: &Side<'_>, m: f32, gjk: bool) -> Phase {
    #[cfg(test)]
    crate::collide::narrow::PHASE_CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    if obb_separated(a.obb, b.obb, m) {
        return Phase::Clear;
    }
    if a.vol.exact_box && b.vol.exact_box && m <= 0.0 {
        return Phase::Hit;
    }
    if gjk && a.vol.prim.is_some() && b.vol.prim.is_some() {
        // One pair of cores, then the GJK test, which decides most pairs in a few
        // iterations (measured: cheaper than more boxes in front of it).
        if let (Some(ca), Some(cb)) = (&a.vol.cores[0], &b.vol.cores[0]) {
            if !obb_separated(&a.place(ca), &b.place(cb), 0.0) {
                return Phase::Hit;
            }
        }
        return Phase::Exact;
    }
    // In front of parry: the turned boxes of round shapes (an octagonal prism around a
    // cylinder), then every pair of cores.
    let a45 = a.vol.obb45.map(|o| a.place(&o));
    if a45.as_ref().is_some_and(|x| obb_separated(x, b.obb, m)) {
        return Phase::Clear;
    }
    if let Some(y) = b.vol.obb45.map(|o| b.place(&o)) {
        if obb_separated(a.obb, &y, m) || a45.as_ref().is_some_and(|x| obb_separated(x, &y, m)) {
            return Phase::Clear;
        }
    }
    for ca in a.vol.cores.iter().flatten() {
        let ca = a.place(ca);
        for cb in b.vol.cores.iter().flatten() {
            if !obb_separated(&ca, &b.place(cb), 0.0) {
                return Phase::Hit;
            }
        }
    }
    Phase::Exact
}

/// What the core check found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Hit {
    Obstacle(usize),
    SelfBody(usize),
}

/// Receives the collisions of a check; returns `true` to stop the check.
pub(crate) trait Sink {
    fn hit(&mut self, body: usize, with: Hit) -> bool;
}

/// Stops at the first collision.
#[derive(Default)]
pub(crate) struct FirstHit {
    pub found: bool,
}

impl Sink for FirstHit {
    #[inline]
    fn hit(&mut self, _body: usize, _with: Hit) -> bool {
        self.found = true;
        true
    }
}

/// Collects every distinct (body, other) collision.
#[derive(Default)]
pub(crate) struct Collect {
    pub hits: Vec<(usize, Hit)>,
}

impl Sink for Collect {
    fn hit(&mut self, body: usize, with: Hit) -> bool {
        if !self.hits.contains(&(body, with)) {
            self.hits.push((body, with));
        }
        false
    }
}

impl World {
    /// The exact test of a pair the middle phase left open: the built-in GJK for two
    /// primitives, parry for the rest and for what GJK leaves undecided.
    #[inline]
    pub(crate) fn exact(&self, a: &Side<'_>, b: &Side<'_>, m: f32, poses: impl FnOnce() -> (parry3d::math::Pose, parry3d::math::Pose)) -> bool {
        if let (Some(pa), Some(pb), false) = (&a.vol.prim, &b.vol.prim, self.options.parry_narrow_phase) {
            match gjk::within(pa, a.obb, pb, b.obb, m) {
                gjk::Verdict::Clear => return false,
                gjk::Verdict::Hit => return true,
                gjk::Verdict::Unknown => {}
            }
        }
        let (pose_a, pose_b) = poses();
        within(&pose_a, a.shape, &pose_b, b.shape, m)
    }

    /// True when robot `robot` at joints `q` keeps the safety margin from every
    /// obstacle and does not collide with itself.
    ///
    /// `at_target`: the configuration is at (or arriving at / leaving) target
    /// `at_target` (index into the cell's targets): the part of the gun tip inside that
    /// target's approach corridor ignores obstacles (module docs, "Approach corridor");
    /// everything else keeps the margin. Joint limits are not checked here. Joint values
    /// that are not finite, an unknown robot index: `false`. An unknown target index
    /// gives no exemption.
    pub fn config_valid(&self, robot: usize, q: &Joints, at_target: Option<usize>) -> bool {
        self.check(robot, q, [at_target, None])
    }

    /// [`World::config_valid`] for a configuration at target `target`: the check a
    /// candidate IK solution of that target must pass.
    pub fn target_clear(&self, robot: usize, q: &Joints, target: usize) -> bool {
        self.check(robot, q, [Some(target), None])
    }

    /// Everything robot `robot` at `q` collides with (empty when
    /// [`World::config_valid`] is true), each (body, other) pair once: for messages.
    pub fn config_contacts(&self, robot: usize, q: &Joints, at_target: Option<usize>) -> Vec<Contact> {
        let Some(r) = self.robots.get(robot) else { return Vec::new() };
        if !q.iter().all(|v| v.is_finite()) {
            return vec![Contact { link: r.name.clone(), with: Contacted::NonFiniteJoints }];
        }
        self.count(1);
        let mut sink = Collect::default();
        with_scratch(|s| {
            s[0].place(r, q);
            self.check_placed(r, &s[0], [at_target, None], &mut sink);
        });
        sink.hits.sort_by_key(|&(body, with)| {
            (
                body,
                match with {
                    Hit::Obstacle(k) => (0, k),
                    Hit::SelfBody(b) => (1, b),
                },
            )
        });
        sink.hits
            .iter()
            .map(|&(body, with)| Contact {
                link: r.shapes.bodies[body].name.clone(),
                with: match with {
                    Hit::Obstacle(k) => Contacted::Obstacle { index: k, name: self.obstacles[k].label.clone() },
                    Hit::SelfBody(b) => Contacted::SelfBody { link: r.shapes.bodies[b].name.clone() },
                },
            })
            .collect()
    }

    /// The validity check with up to two exempting targets (a segment's two ends).
    #[inline]
    pub(crate) fn check(&self, robot: usize, q: &Joints, exempt: [Option<usize>; 2]) -> bool {
        let Some(r) = self.robots.get(robot) else { return false };
        if !q.iter().all(|v| v.is_finite()) {
            return false;
        }
        self.count(1);
        with_scratch(|s| {
            s[0].place(r, q);
            let mut sink = FirstHit::default();
            self.check_placed(r, &s[0], exempt, &mut sink);
            !sink.found
        })
    }

    /// The tip at this placement with what of it the obstacles are checked against:
    /// the parts outside the approach corridors of the targets `exempt` (unknown
    /// indices exempt nothing; see `corridor.rs`).
    #[inline]
    pub(crate) fn tip_placed(&self, r: &RobotEntry, p: &Placement, exempt: [Option<usize>; 2]) -> TipPlaced {
        let Some(tip) = r.shapes.tool.tip.filter(|_| exempt != [None, None]) else { return TipPlaced::WHOLE };
        let flange = &p.poses[r.shapes.flange];
        let (front, back) = (flange.transform_point(tip.to), flange.transform_point(tip.from));
        let span = |t: Option<usize>| t.and_then(|t| r.targets.get(t)).and_then(|a| clip(front, back, tip.radius, a, &self.corridor));
        TipPlaced { rest: TipRest::outside([span(exempt[0]), span(exempt[1])]), front, back }
    }

    /// The core check of a placed robot.
    pub(crate) fn check_placed(&self, r: &RobotEntry, p: &Placement, exempt: [Option<usize>; 2], sink: &mut impl Sink) {
        let tip = self.tip_placed(r, p, exempt);
        if self.check_obstacles(r, p, &tip, sink) {
            return;
        }
        self.check_self(r, p, sink);
    }

    /// Every moving body against the obstacles: the arm and the tip's parts `tip` names
    /// with the full margin, the gun body with the margin scaled by the share of the tip
    /// outside the corridors ([`TipPlaced::body_margin`]). Returns `true` when the sink
    /// asked to stop.
    pub(crate) fn check_obstacles(&self, r: &RobotEntry, p: &Placement, tip: &TipPlaced, sink: &mut impl Sink) -> bool {
        if r.placed.aabbs.len() == 0 {
            return false;
        }
        let full = self.margin;
        let body_margin = tip.body_margin(full);
        // The moving part's bounds against every obstacle's (one vectorised sweep), then
        // each body near an obstacle, distal first (near a part the gun and the wrist
        // are what hits), then its pieces.
        r.placed.aabbs.overlapping(p.arm_center, p.arm_half + Vec3::splat(full), |o| {
            let placed = &r.placed.placed[o];
            let geom = &self.obstacles[o];
            for (b, body) in r.shapes.bodies.iter().enumerate().rev() {
                let gun = body.kind != BodyKind::Arm;
                if body.fixed || (gun && !self.options.gun_obstacles) {
                    continue;
                }
                let m = if body.kind == BodyKind::Tool { body_margin } else { full };
                if !aabb_overlap(p.body_center[b], p.body_half[b] + Vec3::splat(m), placed.aabb_center, placed.aabb_half) {
                    continue;
                }
                let hit = if body.kind == BodyKind::Tip && !tip.rest.is_whole() {
                    let k = body.pieces.start;
                    tip.rest.parts().iter().any(|&part| self.tip_part_hits(r, p, k, tip.cut(part), placed, geom))
                } else {
                    body.pieces.clone().any(|k| self.piece_hits(r, p, k, placed, geom, m))
                };
                if hit && sink.hit(b, Hit::Obstacle(o)) {
                    return true;
                }
            }
            false
        })
    }

    /// Whether piece `k` of the placed robot comes within `m` of an obstacle.
    #[inline]
    fn piece_hits(&self, r: &RobotEntry, p: &Placement, k: usize, placed: &PlacedObstacle, geom: &ObstacleGeom, m: f32) -> bool {
        let obb = &p.obbs[k];
        if !aabb_overlap(obb.center, p.halves[k] + Vec3::splat(m), placed.aabb_center, placed.aabb_half) {
            return false;
        }
        let piece = &r.shapes.pieces[k];
        let frame = &p.frames[r.shapes.bodies[piece.body].link];
        let a = Side { obb, vol: &piece.vol, frame: Some(frame), shape: piece.shape.as_ref() };
        self.obstacle_hits(&a, || p.piece_pose(r, k), || frame.point(piece.inner), placed, geom, m)
    }

    /// Whether the part `cut` of the tip (piece `k`, a cylinder) comes within the margin
    /// of an obstacle: the same tests on the shorter cylinder (a part too short for f32
    /// has no volume and hits nothing).
    fn tip_part_hits(&self, r: &RobotEntry, p: &Placement, k: usize, cut: TipCut, placed: &PlacedObstacle, geom: &ObstacleGeom) -> bool {
        let Some(Prim { core: Core::Cylinder { axis, radius, .. }, .. }) = r.shapes.pieces[k].vol.prim else { return true };
        if cut.half_len <= 0.0 {
            return false;
        }
        let axes = p.obbs[k].axes;
        let vol = Volumes::round(cut.center, axes, axis, radius, cut.half_len, 0.0);
        if !aabb_overlap(cut.center, vol.obb.aabb_half() + Vec3::splat(self.margin), placed.aabb_center, placed.aabb_half) {
            return false;
        }
        let shape = Cylinder::new(cut.half_len, radius);
        let a = Side { obb: &vol.obb, vol: &vol, frame: None, shape: &shape };
        let pose = || parry3d::math::Pose::from_parts(cut.center, p.piece_pose(r, k).rotation);
        self.obstacle_hits(&a, pose, || cut.center, placed, geom, self.margin)
    }

    /// The middle and exact phases of a robot piece `a` (its parry pose from `pose`, a
    /// point inside it from `inner`, both in the base frame) against an obstacle, with
    /// the margin `m`.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn obstacle_hits(&self, a: &Side<'_>, pose: impl FnOnce() -> parry3d::math::Pose, inner: impl FnOnce() -> Vec3, placed: &PlacedObstacle, geom: &ObstacleGeom, m: f32) -> bool {
        let ob = Side { obb: &placed.vol.obb, vol: &placed.vol, frame: None, shape: geom.shape.as_ref() };
        match pair_phase(a, &ob, m, !self.options.parry_narrow_phase) {
            Phase::Clear => false,
            Phase::Hit => true,
            Phase::Exact => self.exact(a, &ob, m, || (pose(), placed.parry)) || (geom.solid && geom.shape.as_trimesh().is_some_and(|mesh| mesh_contains(mesh, placed.to_local.point(inner())))),
        }
    }

    /// Returns `true` when the sink asked to stop.
    pub(crate) fn check_self(&self, r: &RobotEntry, p: &Placement, sink: &mut impl Sink) -> bool {
        for &(a, b) in &r.shapes.self_pairs {
            if self.self_pair_hits(r, p, a, b) && sink.hit(a, Hit::SelfBody(b)) {
                return true;
            }
        }
        false
    }

    /// Whether bodies `a` and `b` of a placed robot collide.
    #[inline]
    pub(crate) fn self_pair_hits(&self, r: &RobotEntry, p: &Placement, a: usize, b: usize) -> bool {
        let m = self.options.self_margin as f32;
        let mv = Vec3::splat(m);
        if !aabb_overlap(p.body_center[a], p.body_half[a] + mv, p.body_center[b], p.body_half[b]) {
            return false;
        }
        let (ba, bb) = (&r.shapes.bodies[a], &r.shapes.bodies[b]);
        for ka in ba.pieces.clone() {
            for kb in bb.pieces.clone() {
                if !aabb_overlap(p.obbs[ka].center, p.halves[ka] + mv, p.obbs[kb].center, p.halves[kb]) {
                    continue;
                }
                let (pa, pb) = (&r.shapes.pieces[ka], &r.shapes.pieces[kb]);
                let sa = Side { obb: &p.obbs[ka], vol: &pa.vol, frame: Some(&p.frames[ba.link]), shape: pa.shape.as_ref() };
                let sb = Side { obb: &p.obbs[kb], vol: &pb.vol, frame: Some(&p.frames[bb.link]), shape: pb.shape.as_ref() };
                let hit = match pair_phase(&sa, &sb, m, !self.options.parry_narrow_phase) {
                    Phase::Clear => false,
                    Phase::Hit => true,
                    Phase::Exact => self.exact(&sa, &sb, m, || (p.piece_pose(r, ka), p.piece_pose(r, kb))),
                };
                if hit {
                    return true;
                }
            }
        }
        false
    }
}
