//! FANUC's configuration of a Cartesian position, `CONFIG : 'F|N U|D T|B, t1, t4, t6'`:
//! which of the arm's inverse-kinematics solutions the controller is to take.
//!
//! Computed from the joint vector with the model's OPW geometry (joint angles
//! `θ = q·sign − offset`, arm plane turned by `θ1`; `ψ3 = atan2(a2, c3)`):
//!
//! - **T / B** (front / back): the wrist centre's coordinate along the arm direction,
//!   `x' = a1 + c2·sin θ2 + √(a2² + c3²)·sin(θ2 + θ3 + ψ3)`, measured from the J1 axis in
//!   the plane J1 has turned to: `T` when `x' ≥ 0` (the wrist centre in front of the J1
//!   axis), `B` behind it.
//! - **U / D** (elbow up / down): the elbow bends one way or the other,
//!   `sign(sin(θ3 + ψ3))` (the turn from the upper arm to the elbow–wrist-centre line).
//!   In front, a positive bend puts the elbow above the shoulder–wrist line: `U`. Behind,
//!   the arm reaches over backwards and the same bend puts it below, so `U` is a
//!   negative bend there.
//! - **N / F** (wrist no-flip / flip): `F` when J5 > 0, `N` when J5 ≤ 0 (the FANUC
//!   controller and the URDF count J5 alike; `N` is the wrist of the usual tool-down
//!   pose J4 = 0, J5 = −90°).
//! - **turn numbers** of J1, J4 and J6: the whole turns `k` that bring the controller's
//!   angle into (−180°, 180°]: `θ − k·360° ∈ (−180°, 180°]`.
//!
//! Front/back, elbow and wrist tell the eight OPW branches apart, and the turn numbers
//! the extra turns of J1, J4 and J6: away from singularities a configuration names one
//! joint vector.

use crate::geom::Joints;
use crate::robot::RobotModel;
use std::fmt;

/// A FANUC configuration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FanucConfig {
    /// Wrist flipped (J5 > 0).
    pub flip: bool,
    /// Elbow up.
    pub up: bool,
    /// Wrist centre in front of the J1 axis.
    pub front: bool,
    /// Turn numbers of J1, J4, J6.
    pub turns: [i32; 3],
}

impl FanucConfig {
    /// The configuration of URDF joints `q` of `model`.
    pub fn of(model: &RobotModel, q: &Joints) -> FanucConfig {
        let p = model.opw.params();
        let t: [f64; 6] = std::array::from_fn(|i| q[i] * p.signs[i] - p.offsets[i]);
        let psi3 = p.a2.atan2(p.c3);
        let k = p.a2.hypot(p.c3);
        let reach = p.a1 + p.c2 * t[1].sin() + k * (t[1] + t[2] + psi3).sin();
        let front = reach >= 0.0;
        let bend = (t[2] + psi3).sin();
        let up = (bend > 0.0) == front;
        let turns = [q[0], q[3], q[5]].map(|a| turn_number(a.to_degrees()));
        FanucConfig { flip: q[4] > 0.0, up, front, turns }
    }
}

/// The whole turns `k` with `deg − 360·k` in (−180, 180].
pub fn turn_number(deg: f64) -> i32 {
    ((deg - 180.0) / 360.0).ceil() as i32
}

impl fmt::Display for FanucConfig {
    /// As the LS file writes it: `N U T, 0, 0, 0`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let [t1, t4, t6] = self.turns;
        write!(f, "{} {} {}, {t1}, {t4}, {t6}", if self.flip { 'F' } else { 'N' }, if self.up { 'U' } else { 'D' }, if self.front { 'T' } else { 'B' })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::catalog;

    fn fanuc() -> std::sync::Arc<RobotModel> {
        catalog::builtin("fanuc-r2000ic-165f").unwrap().unwrap()
    }

    fn config(q_deg: [f64; 6]) -> String {
        FanucConfig::of(&fanuc(), &q_deg.map(f64::to_radians)).to_string()
    }

    #[test]
    fn the_usual_pose_is_nut() {
        // Upper arm vertical, forearm horizontal, tool down: no flip, elbow up, front.
        assert_eq!(config([0.0, 0.0, 0.0, 0.0, -90.0, 0.0]), "N U T, 0, 0, 0");
        // The same tool pose with the wrist flipped over.
        assert_eq!(config([0.0, 0.0, 0.0, 180.0, 90.0, 180.0]), "F U T, 0, 0, 0");
    }

    #[test]
    fn elbow_and_back_follow_the_arm() {
        // Upper arm tilted forward, forearm raised steeply: the elbow is below the line
        // from the shoulder to the wrist centre.
        assert_eq!(config([0.0, 70.0, 150.0, 0.0, -45.0, 0.0]), "N D T, 0, 0, 0");
        // Forearm swung down and back past the vertical upper arm: the wrist centre is
        // behind the J1 axis, the elbow above the shoulder-wrist line.
        assert_eq!(config([0.0, 0.0, -170.0, 0.0, -45.0, 0.0]), "N U B, 0, 0, 0");
        // Leaning back over the base puts the wrist centre behind the J1 axis.
        assert!(config([0.0, -60.0, 170.0, 0.0, -45.0, 0.0]).contains(" B,"));
    }

    #[test]
    fn turn_numbers() {
        assert_eq!(turn_number(0.0), 0);
        assert_eq!(turn_number(180.0), 0);
        assert_eq!(turn_number(-179.9), 0);
        assert_eq!(turn_number(-180.0), -1);
        assert_eq!(turn_number(180.1), 1);
        assert_eq!(turn_number(359.0), 1);
        assert_eq!(turn_number(-350.0), -1);
        assert_eq!(config([0.0, 0.0, 0.0, 270.0, -90.0, -300.0]), "N U T, 0, 1, -1");
    }
}
