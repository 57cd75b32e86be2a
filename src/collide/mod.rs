//! Collision checking on parry3d: robot links, the spot-weld gun, the cell's
//! obstacles, the safety margin, self-collision, joint-space segments and robot pairs.
//!
//! # Entry points
//!
//! - [`World::new`] / [`World::with_options`]: the collision world of a [`Cell`](crate::cell::Cell).
//! - [`World::config_valid`], [`World::target_clear`], [`World::config_contacts`]: one
//!   configuration of one robot (the state validity checker).
//! - [`World::segment_valid`], [`World::segment_check`]: a straight joint-space segment
//!   (the motion validator), certified in stretches; [`World::segment_check_dense`], the
//!   same answer from every configuration of the resolution rule
//!   ([`World::segment_steps`], [`World::joint_reach`], [`World::displacement_bound`],
//!   [`SegmentOrder`]).
//! - [`World::robot_robot_valid`], [`World::robot_robot_clear`] (another margin),
//!   [`World::robot_robot_contacts`]: two robots; [`World::segments_conflict`]: two robots
//!   on joint segments at any relative timing, sound by subdivision (`swept.rs`);
//!   [`World::robot_bounds`].
//! - [`World::home_problems`], [`World::check_homes`], [`home_problems`]: the cell's homes.
//! - [`World::checks`]: configuration checks counted over all threads (benchmarks).
//!
//! Every query takes `&self`, is safe to call from many threads at once, and does not
//! allocate in its hot path (a per-thread scratch is reused).
//!
//! # The rules
//!
//! **Geometry.** Each link's collision geometry from the robot model, as parry shapes:
//! boxes, cylinders, capsules and spheres as they are, a mesh as its convex hull. The
//! gun is part of the robot, rigid with the flange: a cylinder of radius
//! [`TOOL_RADIUS`] (60 mm) from the flange origin to the point [`TOOL_STANDOFF`]
//! (100 mm) short of the TCP along the TCP z axis, and a tip, a cylinder of radius
//! [`TIP_RADIUS`] (10 mm) from there to the TCP ([`World::tool_model`]). A robot with an
//! identity tool has no gun. Obstacles: boxes and cylinders as parry primitives, meshes
//! as triangle meshes; a *closed* mesh (every edge shared by an even number of
//! triangles) is a solid: a robot piece clear of its surface whose inner point lies
//! inside it (ray-parity test) collides, so a link wholly inside a closed mesh is
//! caught; an open mesh is a surface only.
//!
//! **Safety margin** (`cell.settings.safety_margin`, default 50 mm). A body collides
//! with an obstacle when their distance is *less than the margin* (obstacles are not
//! inflated; at exactly the margin the answer may go either way within f32 rounding).
//! The links of the arm always keep the full margin. The same margin applies between two
//! robots. The base (every link before the first moving joint) is never tested against
//! obstacles: it cannot move, and robots commonly stand on or against fixtures; it is
//! tested against other robots and against the robot's own distal links.
//!
//! **Approach corridor.** The gun tip must touch the part at the robot's own target,
//! and reach it along the target's approach axis. A query may name targets
//! (`at_target`, a segment's two `exempt` ends: the targets at the segment's ends, and
//! only those); each has a *corridor*: the solid cylinder about its approach axis (the
//! target frame's z axis) of radius `settings.approach_radius` `R` (default 20 mm),
//! from `R` past the target to `settings.approach_depth` `D` (default 150 mm) back
//! along the axis. The tip's axis (TCP to its back end) is clipped against each named
//! corridor shrunk by the tip radius (radius `R − r`, from `R − r` past the target to
//! `D − r` back; `corridor.rs`, closed form): the tip over the clipped part lies inside
//! the corridor and ignores obstacles; the rest of the tip, up to three shorter
//! cylinders, is checked with the full margin. The gun body keeps the margin times the
//! share of the tip's length outside the corridors: the full margin wherever the tip is
//! not on an approach, none (but no intersection) with the whole tip in a corridor, as
//! at the weld. That relaxation is needed (at the corner welds of p3 and p4, approached
//! at 45° into the fillet of floor pan and sill, the body stands 30–40 mm from both
//! sheets at the weld) and follows the tip: a body near the part is only allowed while
//! the tip is on the approach. What is checked moves continuously with the
//! configuration, so there is no switch a sampling step can jump over; the arm keeps
//! the full margin always. With no target named, every body keeps the full margin.
//!
//! **Self-collision.** Between bodies (links, gun, tip) of one robot with at least two
//! moving joints between them; adjacent links (one joint) and bodies rigid with each
//! other are never tested. Pairs that already overlap at the zero configuration are
//! skipped too ([`World::skipped_self_pairs`]; for the built-ins only the ABB IRB 2400's link_4/link_6, its flange inside its wrist fork's boxes). Margin
//! [`SELF_MARGIN`] (0: the model's collision geometry carries its own padding).
//!
//! **Segment resolution.** For joint `j`, `r_j` bounds the distance of every robot point
//! distal to `j` (gun included) from `j`'s axis, in every configuration: chain lengths
//! from the joint to each distal link plus the link's bounding radius. Along `a → b` no
//! point moves more than `D = Σ r_j·|b_j − a_j|`; the segment is cut into
//! `n = ceil(D / RESOLUTION)` steps ([`RESOLUTION`] = 10 mm), so consecutive checked
//! configurations are at most 10 mm apart for every point of the robot. The end is
//! checked first, then the interior by bisection; the start is assumed valid (OMPL's
//! discrete motion validator). [`World::segment_check`] gives exactly that answer
//! without testing every step: conservative advancement (`certify.rs`) bounds each
//! part of the robot's clearance from below at a few grid configurations and how fast
//! it can shrink along the segment (per-joint reach, per piece and slice), proves whole
//! stretches clear with [`CERT_SLACK`] (0.2 mm) to spare, and leaves the configuration
//! check to decide wherever a clearance bound is below the margin (so near a named
//! target, where the tip is in the part, grid point by grid point); an exhaustive test
//! holds it equal to [`World::segment_check_dense`] on whole roadmaps.
//!
//! # Phases of a check
//!
//! 1. FK of all links (f64, [`RobotModel::fk_links`](crate::robot::RobotModel::fk_links)),
//!    then every piece's oriented box in the robot's base frame (f32; a piece whose box is
//!    axis-aligned in its link frame takes the link's rotation as it is).
//! 2. Broad phase: the bounds of everything that moves against the obstacles' bounds,
//!    precomputed in each robot's base frame (one vectorised sweep over all obstacles);
//!    then each body's and each piece's bounds against the obstacles that are left. For
//!    self-collision, the body pairs, sorted at construction so the pairs that collide
//!    most often in a fixed-seed sample of random configurations come first.
//! 3. Middle phase: the separating-axis test of the two oriented boxes, as a *lower bound*
//!    on their distance (clear when above the margin); two boxes it cannot separate
//!    intersect. Boxes inscribed in both shapes ("cores") that meet prove a hit.
//! 4. Exact phase: for two primitives (box, cylinder, capsule, sphere) a GJK proximity test
//!    of our own (f32, stops as soon as a separating plane or a point of the Minkowski
//!    difference decides "closer than the margin?"; checked against an exact oracle in
//!    its tests); parry (`closest_points` with the margin, `intersection_test` without)
//!    for hulls and meshes, for what GJK leaves undecided, and for everything with
//!    [`CollideOptions::parry_narrow_phase`]. A pair parry does not support counts as a
//!    collision. Closed mesh obstacles add the ray-parity containment test.
//!
//! Measured in release on the p4 cell (6 FANUC R-2000iC/165F, a body-in-white of 28
//! boxes), one core: about 1.0 M checks/s for random configurations and 1.3 M/s near the
//! body (`cargo bench --bench planning -- config_checks`).
//!
mod bounds;
mod certify;
mod config;
mod contact;
mod corridor;
mod error;
mod gjk;
mod home;
mod narrow;
mod neighbours;
mod obstacles;
mod options;
#[cfg(test)]
mod profile;
mod robot_robot;
mod robot_shapes;
mod segment;
mod swept;
mod world;

pub use certify::{CERT_SLACK, MAX_CONSTRAINTS};
pub use contact::{Contact, Contacted, HomeProblem};
pub use error::CollideError;
pub use home::home_problems;
pub(crate) use narrow::{mesh_contains, mesh_is_closed};
pub use options::{CollideOptions, MAX_LINKS, MAX_PIECES, PLANNING_RESOLUTION, RESOLUTION, SELF_MARGIN, TIP_BODY, TIP_RADIUS, TOOL_BODY, TOOL_RADIUS, TOOL_STANDOFF};
pub use robot_shapes::{BodyKind, ToolCylinder, ToolModel};
pub use segment::{SegmentOrder, SegmentReport, MAX_SEGMENT_STEPS};
pub use swept::{SweptConflict, SWEPT_MAX_TESTS, SWEPT_RESOLUTION};
pub use world::World;
