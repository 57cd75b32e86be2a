//! Robots that touch at the playback time: per robot, the bodies closer than the
//! safety margin to another robot, for the 3D view (drawn in `palette::CONTACT`) and the
//! playback bar. A coordinated plan never shows any (its zones keep the robots apart);
//! an `off` plan shows where its robots would meet, run as planned.

use crate::cell::Cell;
use crate::collide::{Contacted, World};
use crate::geom::Joints;
use std::hash::{Hash, Hasher};

/// What touches at one instant.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Touching {
    /// Per robot of the cell, its bodies in contact (link names, `tool`, `tool tip`).
    pub bodies: Vec<Vec<String>>,
    /// One line per touching pair: `R2 link_3 ↔ R3 link_4`.
    pub pairs: Vec<String>,
}

/// The collision world of the cell shown and the last answer, each kept until what it
/// depends on changes.
#[derive(Default)]
pub struct Interference {
    /// The document state the world was built for, and the world (`None` when the cell
    /// has none: an invalid cell).
    world: Option<(u64, Option<World>)>,
    /// The key of the last poses asked about, and the answer.
    last: Option<(u64, Touching)>,
}

impl Interference {
    /// What touches with the robots of `cell` (document state `state`) at `poses`.
    pub fn at(&mut self, cell: &Cell, state: u64, poses: &[Joints]) -> &Touching {
        let key = {
            let mut h = std::collections::hash_map::DefaultHasher::new();
            state.hash(&mut h);
            poses.iter().flatten().for_each(|v| v.to_bits().hash(&mut h));
            h.finish()
        };
        if self.last.as_ref().is_none_or(|(k, _)| *k != key) {
            if self.world.as_ref().is_none_or(|(s, _)| *s != state) {
                self.world = Some((state, World::new(cell).ok()));
            }
            let touching = match self.world.as_ref().and_then(|(_, w)| w.as_ref()) {
                Some(world) => touching(cell, world, poses),
                None => Touching::default(),
            };
            self.last = Some((key, touching));
        }
        &self.last.as_ref().expect("just set").1
    }

    /// The last answer (the playback bar reads what the view computed).
    pub fn last(&self) -> Option<&Touching> {
        self.last.as_ref().map(|(_, t)| t)
    }
}

fn touching(cell: &Cell, world: &World, poses: &[Joints]) -> Touching {
    let mut out = Touching { bodies: vec![Vec::new(); cell.robots.len()], pairs: Vec::new() };
    for (a, b, contacts) in world.robot_pair_contacts(poses) {
        let mut names = Vec::new();
        for c in contacts {
            if let Contacted::Robot { link, .. } = &c.with {
                names.push(format!("{} {} ↔ {} {link}", cell.robots[a].name, c.link, cell.robots[b].name));
                push_new(&mut out.bodies[b], link);
            }
            push_new(&mut out.bodies[a], &c.link);
        }
        out.pairs.extend(names);
    }
    out
}

fn push_new(list: &mut Vec<String>, name: &str) {
    if !list.iter().any(|n| n == name) {
        list.push(name.to_string());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two FANUCs whose bases stand 1.2 m apart, both turned towards each other: their
    /// arms overlap; at home (turned away) nothing touches.
    #[test]
    fn touching_bodies_are_named_on_both_robots() {
        let mut cell = Cell::new("two");
        for (name, x) in [("A", 0.0), ("B", 1.2)] {
            let mut r = crate::cell::CellRobot::from_model_name(name, "fanuc-r2000ic-165f", std::path::Path::new(".")).unwrap();
            r.base = crate::geom::Pose::from_translation(glam::DVec3::new(x, 0.0, 0.0));
            r.home = [0.0; 6];
            cell.robots.push(r);
        }
        let mut i = Interference::default();
        let apart = [[std::f64::consts::PI * 0.9, 0.0, 0.0, 0.0, 0.0, 0.0], [0.0; 6]];
        assert_eq!(i.at(&cell, 1, &apart), &Touching { bodies: vec![vec![], vec![]], pairs: vec![] });
        let facing = [[0.0; 6], [std::f64::consts::PI, 0.0, 0.0, 0.0, 0.0, 0.0]];
        let t = i.at(&cell, 1, &facing).clone();
        assert!(!t.pairs.is_empty() && t.pairs[0].starts_with("A ") && t.pairs[0].contains("↔ B "), "{t:?}");
        assert!(!t.bodies[0].is_empty() && !t.bodies[1].is_empty());
        assert_eq!(i.last(), Some(&t));
    }
}
