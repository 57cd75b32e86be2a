//! Test support shared by the solver's unit tests.

use super::instance::{NodeCost, NodeId};

/// Points in the plane: node `i` is `self.0[i]`, costs are Euclidean and vehicle
/// independent.
pub(crate) struct Points(pub Vec<[f64; 2]>);

impl NodeCost for Points {
    fn cost(&self, _v: usize, a: NodeId, b: NodeId) -> f64 {
        let (p, q) = (self.0[a as usize], self.0[b as usize]);
        (p[0] - q[0]).hypot(p[1] - q[1])
    }
}

/// Two FANUC R-2000iC/165F with a 450 mm tool facing each other along x, bases
/// `distance_mm` apart (at 4500 mm their tools meet at the zero configuration), homes
/// with the tool pointing down, 50 mm margin, no obstacles, no targets.
pub(crate) fn facing_pair(distance_mm: f64) -> crate::cell::Cell {
    use crate::geom::{joints_from_deg, Pose};
    let mut cell = crate::cell::Cell::new("facing pair");
    let mut r = crate::cell::CellRobot::from_model_name("R1", "fanuc-r2000ic-165f", std::path::Path::new(".")).expect("a built-in model");
    r.tool = Pose::from_xyz_wpr([0.0, 0.0, 450.0], [0.0; 3]);
    r.home = joints_from_deg([0.0, 0.0, 0.0, 0.0, -90.0, 0.0]);
    let mut r2 = r.clone();
    r2.name = "R2".into();
    r2.base = Pose::from_xyz_wpr([distance_mm, 0.0, 0.0], [0.0, 0.0, 180.0]);
    cell.robots.push(r);
    cell.robots.push(r2);
    cell.settings.safety_margin = 0.05;
    cell
}
