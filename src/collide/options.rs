//! The documented constants of the collision rules and the options that carry them.

use super::CollideError;

/// Radius of the spot-weld gun's body: a cylinder from the flange to
/// [`TOOL_STANDOFF`] short of the TCP (metres; 60 mm).
pub const TOOL_RADIUS: f64 = 0.060;

/// Length of the gun's tip (electrode arm and cap), the part of the tool that may touch
/// the part, inside the approach corridor of the robot's own target: the body stops this
/// far short of the TCP along the TCP z axis (metres; 100 mm, so at a weld a gun tilted
/// up to 45° off the sheet normal clears the sheet with its body).
pub const TOOL_STANDOFF: f64 = 0.100;

/// Radius of the tip: a thin cylinder along the TCP z axis over the last
/// [`TOOL_STANDOFF`] before the TCP (metres; 10 mm).
pub const TIP_RADIUS: f64 = 0.010;
/// The gun's body name in contacts ([`crate::collide::Contact::link`]).
pub const TOOL_BODY: &str = "tool";
/// The gun tip's body name in contacts.
pub const TIP_BODY: &str = "tool tip";

/// Segment resolution: between two consecutive checked configurations of a joint-space
/// segment no point of the robot, tool included, moves more than this (metres; 10 mm,
/// below the default 50 mm safety margin).
pub const RESOLUTION: f64 = 0.010;

/// Clearance between two links of the same robot: 0, the links' collision geometry
/// carries its own padding (the built-in models are 5 mm larger than drawn).
pub const SELF_MARGIN: f64 = 0.0;

/// The most links a robot model may have (the queries' scratch is fixed-size).
pub const MAX_LINKS: usize = 32;

/// The most collision pieces (primitives and hulls, tool included) a robot may have.
pub const MAX_PIECES: usize = 64;

/// Tunable parts of the collision rules; [`Default`] gives the documented constants.
/// The safety margin itself comes from the cell's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollideOptions {
    /// Gun body radius ([`TOOL_RADIUS`]).
    pub tool_radius: f64,
    /// Tip length ([`TOOL_STANDOFF`]).
    pub tool_standoff: f64,
    /// Tip radius ([`TIP_RADIUS`]).
    pub tip_radius: f64,
    /// Segment resolution ([`RESOLUTION`]).
    pub resolution: f64,
    /// Clearance between links of one robot ([`SELF_MARGIN`]).
    pub self_margin: f64,
    /// Model the tool at all (a robot with an identity tool has none either way).
    pub tool: bool,
    /// Test the gun (body and tip) against the obstacles; it is part of self-collision
    /// either way. `takt check` turns this off and applies the approach-corridor rule to
    /// the gun with its own geometry.
    pub gun_obstacles: bool,
    /// Run every exact test through parry, not the built-in GJK proximity test of
    /// primitive pairs (slower; same answers up to rounding at the margin; for
    /// cross-checks).
    pub parry_narrow_phase: bool,
    /// Every other robot at its home configuration is an obstacle of each robot
    /// (planning: `takt solve`, the app; see `neighbours.rs`). Off by default, so
    /// `takt check` and the plain queries see the cell's obstacles only.
    pub neighbour_homes: bool,
    /// Grow the safety margin and the self-collision margin by half the resolution,
    /// so that a segment whose grid configurations keep the grown margins keeps the
    /// cell's margins at *every* configuration (between two grid points no point of the
    /// robot is farther than half a step from one of them). Planning uses it, so that a
    /// path the solver calls clear is clear for any finer check (`takt check` samples
    /// every 5 mm with the plain margins); the plain queries and `takt check` do not.
    pub continuous_margins: bool,
}

/// The segment resolution of planning (metres): with continuous margins the margins
/// grow by half of it.
pub const PLANNING_RESOLUTION: f64 = 0.002;

impl Default for CollideOptions {
    fn default() -> Self {
        Self {
            tool_radius: TOOL_RADIUS,
            tool_standoff: TOOL_STANDOFF,
            tip_radius: TIP_RADIUS,
            resolution: RESOLUTION,
            self_margin: SELF_MARGIN,
            tool: true,
            gun_obstacles: true,
            parry_narrow_phase: false,
            neighbour_homes: false,
            continuous_margins: false,
        }
    }
}

impl CollideOptions {
    /// The options planning uses: [`PLANNING_RESOLUTION`] and
    /// [`CollideOptions::continuous_margins`], so a path planned clear keeps the cell's
    /// margins at every configuration, at the cost of a margin grown by only 1 mm.
    pub fn planning() -> CollideOptions {
        CollideOptions { resolution: PLANNING_RESOLUTION, continuous_margins: true, ..CollideOptions::default() }
    }

    /// Checks the ranges: radii, stand-off and margins finite and ≥ 0, the resolution
    /// finite and > 0.
    pub fn check(&self) -> Result<(), CollideError> {
        let non_negative = [("tool_radius", self.tool_radius), ("tool_standoff", self.tool_standoff), ("tip_radius", self.tip_radius), ("self_margin", self.self_margin)];
        for (name, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(CollideError::BadOptions(format!("{name} must be a finite number ≥ 0 (found {v})")));
            }
        }
        if !(self.resolution.is_finite() && self.resolution > 0.0) {
            return Err(CollideError::BadOptions(format!("resolution must be a finite number > 0 (found {})", self.resolution)));
        }
        Ok(())
    }
}
