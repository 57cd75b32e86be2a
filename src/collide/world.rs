//! The collision world of a cell: every robot's geometry, the obstacles placed in each
//! robot's base frame, the targets' approach axes (the corridors), the per-thread
//! scratch of the queries and the check counter.

use super::bounds::{Frame, Obb};
use super::certify::Constraints;
use super::corridor::{ApproachAxis, CorridorSize};
use super::obstacles::{ObstacleGeom, PlacedObstacles};
use super::robot_shapes::{RobotLabel, RobotShapes, ToolModel};
use super::{CollideError, CollideOptions};
use crate::cell::Cell;
use crate::geom::{Joints, Pose};
use crate::robot::RobotModel;
use glam::{DVec3, Vec3};
use std::cell::RefCell;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::Arc;

/// The collision world of a cell: build it once with [`World::new`], then query it from
/// any number of threads (`&self`, `Sync`). See the [module docs](super) for the rules.
pub struct World {
    pub(crate) robots: Vec<RobotEntry>,
    pub(crate) obstacles: Vec<ObstacleGeom>,
    /// Safety margin between the arm and obstacles, and between robots (metres).
    pub(crate) margin: f32,
    /// The approach corridor of every target (`settings.approach_radius`, `approach_depth`).
    pub(crate) corridor: CorridorSize,
    pub(crate) options: CollideOptions,
    counter: CheckCounter,
}

/// One robot of the world.
pub(crate) struct RobotEntry {
    pub name: String,
    pub model: Arc<RobotModel>,
    pub base: Pose,
    pub tool: Pose,
    pub home: Joints,
    pub shapes: RobotShapes,
    pub placed: PlacedObstacles,
    /// The approach axes of the cell's targets in this robot's base frame.
    pub targets: Vec<ApproachAxis>,
    /// The clearance constraints of segment certification (`None`: too many, the
    /// fixed-step check runs).
    pub cert: Option<Constraints>,
}

impl World {
    /// The collision world of `cell` with the default options (the documented constants).
    pub fn new(cell: &Cell) -> Result<World, CollideError> {
        World::with_options(cell, CollideOptions::default())
    }

    /// The collision world that planning uses: the default options, and every other
    /// robot at its home as an obstacle of each robot
    /// ([`CollideOptions::neighbour_homes`]).
    pub fn for_planning(cell: &Cell) -> Result<World, CollideError> {
        World::with_options(cell, CollideOptions { neighbour_homes: true, ..CollideOptions::planning() })
    }

    /// The world planning falls back to when the neighbours at home cannot be
    /// obstacles: the cell's obstacles only, with [`CollideOptions::continuous_margins`].
    pub fn for_planning_alone(cell: &Cell) -> Result<World, CollideError> {
        World::with_options(cell, CollideOptions::planning())
    }

    /// The collision world of `cell` with other tool dimensions or resolution. The
    /// safety margin and the approach corridor come from the cell's settings
    /// (`safety_margin`, `approach_radius`, `approach_depth`).
    pub fn with_options(cell: &Cell, options: CollideOptions) -> Result<World, CollideError> {
        options.check()?;
        let s = &cell.settings;
        for (what, v) in [("the safety margin", s.safety_margin), ("the approach radius", s.approach_radius), ("the approach depth", s.approach_depth)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(CollideError::BadOptions(format!("{what} must be a finite number ≥ 0 (found {v} m)")));
            }
        }
        let mut options = options;
        let grow = if options.continuous_margins { 0.5 * options.resolution } else { 0.0 };
        options.self_margin += grow;
        let (margin, corridor) = (s.safety_margin + grow, CorridorSize { radius: s.approach_radius, depth: s.approach_depth });
        let mut obstacles = cell.obstacles.iter().enumerate().map(|(k, o)| ObstacleGeom::new(k, o)).collect::<Result<Vec<_>, _>>()?;
        // Which robot an obstacle is (a neighbour at home), `None` for the cell's own.
        let mut owner: Vec<Option<usize>> = vec![None; obstacles.len()];
        if options.neighbour_homes && cell.robots.len() > 1 {
            for (ri, r) in cell.robots.iter().enumerate() {
                for o in super::neighbours::home_obstacles(r, &options) {
                    obstacles.push(ObstacleGeom::new(obstacles.len(), &o)?);
                    owner.push(Some(ri));
                }
            }
        }
        let mut robots = Vec::with_capacity(cell.robots.len());
        for (ri, r) in cell.robots.iter().enumerate() {
            for (what, pose) in [("base", &r.base), ("tool", &r.tool)] {
                if !pose.is_finite() {
                    return Err(CollideError::BadPose { robot: r.name.clone(), what });
                }
            }
            let label = RobotLabel { robot: &r.name, model: &r.model.name };
            let shapes = RobotShapes::new(&r.model, &r.tool, &options, &label)?;
            let to_base = r.base.inverse();
            robots.push(RobotEntry {
                name: r.name.clone(),
                model: r.model.clone(),
                base: r.base,
                tool: r.tool,
                home: r.home,
                shapes,
                placed: PlacedObstacles::new_skipping(&obstacles, &r.base, |k| owner[k] == Some(ri)),
                targets: cell.targets.iter().map(|t| ApproachAxis { point: to_base.transform_point(t.pose.translation), axis: (to_base.rotation * t.pose.z_axis()).normalize() }).collect(),
                cert: None,
            });
        }
        let mut world = World { robots, obstacles, margin: margin as f32, corridor, options, counter: CheckCounter::default() };
        for r in 0..world.robots.len() {
            world.order_self_pairs(r);
            let entry = &mut world.robots[r];
            entry.cert = Constraints::new(&entry.shapes, &entry.model, !world.obstacles.is_empty(), &world.options);
        }
        Ok(world)
    }

    /// Sorts robot `r`'s self-collision pairs so that those that collide most often
    /// in random configurations within the joint limits (a fixed-seed sample) come
    /// first: a colliding configuration is then rejected after fewer tests. The order
    /// changes no answer.
    fn order_self_pairs(&mut self, r: usize) {
        use rand::{RngExt, SeedableRng};
        const SAMPLES: usize = 1000;
        let entry = &self.robots[r];
        let (lo, hi) = (entry.model.lower_limits(), entry.model.upper_limits());
        if !lo.iter().chain(&hi).all(|v| v.is_finite()) || lo.iter().zip(&hi).any(|(l, h)| l > h) {
            return;
        }
        let mut rng = rand::rngs::StdRng::seed_from_u64(0x7a6b);
        let mut hits = vec![0u32; entry.shapes.self_pairs.len()];
        let mut place = Placement::default();
        for _ in 0..SAMPLES {
            let q: Joints = std::array::from_fn(|j| if hi[j] > lo[j] { rng.random_range(lo[j]..hi[j]) } else { lo[j] });
            place.place(entry, &q);
            for (k, &(a, b)) in entry.shapes.self_pairs.iter().enumerate() {
                hits[k] += self.self_pair_hits(entry, &place, a, b) as u32;
            }
        }
        let mut order: Vec<usize> = (0..hits.len()).collect();
        order.sort_by_key(|&k| std::cmp::Reverse(hits[k]));
        let pairs: Vec<(usize, usize)> = order.iter().map(|&k| self.robots[r].shapes.self_pairs[k]).collect();
        self.robots[r].shapes.self_pairs = pairs;
    }

    /// Number of robots (indices follow the cell's robots).
    pub fn robot_count(&self) -> usize {
        self.robots.len()
    }

    /// The safety margin in use (metres).
    pub fn safety_margin(&self) -> f64 {
        f64::from(self.margin)
    }

    /// The approach corridor in use: its radius and depth (metres).
    pub fn approach_corridor(&self) -> (f64, f64) {
        (self.corridor.radius, self.corridor.depth)
    }

    /// The options in use.
    pub fn options(&self) -> &CollideOptions {
        &self.options
    }

    /// The kinematic model of robot `robot`, `None` for an unknown index.
    pub fn model(&self, robot: usize) -> Option<&RobotModel> {
        self.robots.get(robot).map(|r| r.model.as_ref())
    }

    /// The gun model of robot `robot` (flange frame), `None` for an unknown index.
    pub fn tool_model(&self, robot: usize) -> Option<&ToolModel> {
        self.robots.get(robot).map(|r| &r.shapes.tool)
    }

    /// Names of the bodies of robot `robot`: its links with collision geometry, then
    /// `tool` and `tool tip` when it has a gun.
    pub fn body_names(&self, robot: usize) -> Vec<String> {
        self.robots.get(robot).map(|r| r.shapes.bodies.iter().map(|b| b.name.clone()).collect()).unwrap_or_default()
    }

    /// The body pairs of robot `robot` that are checked for self-collision.
    pub fn self_pairs(&self, robot: usize) -> Vec<(String, String)> {
        self.pair_names(robot, |s| &s.self_pairs)
    }

    /// The body pairs of robot `robot` with two or more moving joints between them that
    /// are *not* checked because they already overlap at the zero configuration.
    pub fn skipped_self_pairs(&self, robot: usize) -> Vec<(String, String)> {
        self.pair_names(robot, |s| &s.skipped_pairs)
    }

    fn pair_names(&self, robot: usize, which: impl Fn(&RobotShapes) -> &Vec<(usize, usize)>) -> Vec<(String, String)> {
        let Some(r) = self.robots.get(robot) else { return Vec::new() };
        which(&r.shapes).iter().map(|&(a, b)| (r.shapes.bodies[a].name.clone(), r.shapes.bodies[b].name.clone())).collect()
    }

    /// `r_j` of robot `robot`: for each joint, a bound (metres) on the distance from the
    /// joint's axis of any point of the robot distal to it, tool included, valid in every
    /// configuration. A joint-space step `Δq` moves no point further than `Σ r_j·|Δq_j|`.
    pub fn joint_reach(&self, robot: usize) -> Option<[f64; 6]> {
        self.robots.get(robot).map(|r| r.shapes.joint_reach)
    }

    /// Configuration checks done so far by all threads (each configuration a query or a
    /// segment tests counts one).
    pub fn checks(&self) -> u64 {
        self.counter.total()
    }

    /// Sets the check counter back to zero.
    pub fn reset_checks(&self) {
        self.counter.reset();
    }

    pub(crate) fn count(&self, n: u64) {
        self.counter.add(n);
    }
}

/// Where every link and piece of one robot is for one configuration (base frame).
#[derive(Default)]
pub(crate) struct Placement {
    pub poses: Vec<Pose>,
    pub frames: Vec<Frame>,
    /// Piece boxes in the base frame.
    pub obbs: Vec<Obb>,
    /// Half extents of the pieces' axis-aligned bounds.
    pub halves: Vec<Vec3>,
    /// Axis-aligned bounds of the bodies (centre, half extents).
    pub body_center: Vec<Vec3>,
    pub body_half: Vec<Vec3>,
    /// Axis-aligned bounds of all bodies that move (centre, half extents).
    pub arm_center: Vec3,
    pub arm_half: Vec3,
    /// The TCP in the base frame.
    pub tcp: DVec3,
}

impl Placement {
    /// Places robot `r` at joints `q` (finite).
    #[inline]
    pub fn place(&mut self, r: &RobotEntry, q: &Joints) {
        let n = r.model.links.len();
        self.poses.resize(n, Pose::IDENTITY);
        r.model.fk_links(q, &mut self.poses);
        self.frames.resize(n, Frame::IDENTITY);
        for (f, p) in self.frames.iter_mut().zip(&self.poses) {
            *f = Frame::from_pose(p);
        }
        self.tcp = self.poses[r.shapes.flange].transform_point(r.tool.translation);
        let np = r.shapes.pieces.len();
        let zero_obb = Obb { center: Vec3::ZERO, axes: glam::Mat3::IDENTITY, half: Vec3::ZERO };
        self.obbs.resize(np, zero_obb);
        self.halves.resize(np, Vec3::ZERO);
        for (k, piece) in r.shapes.pieces.iter().enumerate() {
            let link = r.shapes.bodies[piece.body].link;
            let f = &self.frames[link];
            let obb = if piece.aligned { Obb { center: f.point(piece.vol.obb.center), axes: f.rot, half: piece.vol.obb.half } } else { piece.vol.obb.transformed(f) };
            self.halves[k] = obb.aabb_half();
            self.obbs[k] = obb;
        }
        let nb = r.shapes.bodies.len();
        self.body_center.resize(nb, Vec3::ZERO);
        self.body_half.resize(nb, Vec3::ZERO);
        let (mut arm_lo, mut arm_hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        for (b, body) in r.shapes.bodies.iter().enumerate() {
            let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
            for k in body.pieces.clone() {
                lo = lo.min(self.obbs[k].center - self.halves[k]);
                hi = hi.max(self.obbs[k].center + self.halves[k]);
            }
            self.body_center[b] = (lo + hi) * 0.5;
            self.body_half[b] = (hi - lo) * 0.5;
            if !body.fixed {
                arm_lo = arm_lo.min(lo);
                arm_hi = arm_hi.max(hi);
            }
        }
        // A robot with nothing that moves: an empty box far from everything.
        if arm_lo.x > arm_hi.x {
            (arm_lo, arm_hi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MAX));
        }
        self.arm_center = (arm_lo + arm_hi) * 0.5;
        self.arm_half = (arm_hi - arm_lo) * 0.5;
    }

    /// The parry pose of piece `k` of robot `r` (base frame).
    #[inline]
    pub fn piece_pose(&self, r: &RobotEntry, k: usize) -> parry3d::math::Pose {
        let piece = &r.shapes.pieces[k];
        self.frames[r.shapes.bodies[piece.body].link].mul(&piece.local).to_parry()
    }
}

thread_local! {
    static SCRATCH: RefCell<[Placement; 2]> = RefCell::new(Default::default());
}

/// Runs `f` with this thread's two placements (allocated once per thread, reused).
#[inline]
pub(crate) fn with_scratch<R>(f: impl FnOnce(&mut [Placement; 2]) -> R) -> R {
    with_local(&SCRATCH, f)
}

/// Runs `f` with this thread's value of `key` (allocated once per thread, reused); a
/// fresh value when re-entered or while the thread shuts down.
#[inline]
pub(crate) fn with_local<T: Default + 'static, R>(key: &'static std::thread::LocalKey<RefCell<T>>, f: impl FnOnce(&mut T) -> R) -> R {
    let mut f = Some(f);
    let out = key.try_with(|s| match s.try_borrow_mut() {
        Ok(mut guard) => Some((f.take().expect("called once"))(&mut guard)),
        Err(_) => None,
    });
    match out {
        Ok(Some(r)) => r,
        _ => (f.take().expect("called once"))(&mut T::default()),
    }
}

/// A counter of configuration checks, sharded over cache lines so that threads
/// counting at once do not contend.
#[derive(Default)]
struct CheckCounter {
    shards: [Shard; SHARDS],
}

const SHARDS: usize = 16;

#[derive(Default)]
#[repr(align(64))]
struct Shard(AtomicU64);

static NEXT_SHARD: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    static MY_SHARD: usize = NEXT_SHARD.fetch_add(1, Ordering::Relaxed) % SHARDS;
}

impl CheckCounter {
    #[inline]
    fn add(&self, n: u64) {
        let k = MY_SHARD.try_with(|s| *s).unwrap_or(0);
        self.shards[k].0.fetch_add(n, Ordering::Relaxed);
    }

    fn total(&self) -> u64 {
        self.shards.iter().map(|s| s.0.load(Ordering::Relaxed)).sum()
    }

    fn reset(&self) {
        for s in &self.shards {
            s.0.store(0, Ordering::Relaxed);
        }
    }
}
