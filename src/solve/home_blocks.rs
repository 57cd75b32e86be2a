//! Welds that no robot can reach without entering a neighbour's home volume.
//!
//! A robot stands at home at the start and the end of every cycle, holding no zone
//! (CONTRACT.md), and may stay there as long as it likes. A weld that a robot can only
//! reach with some part of itself within the margin of a neighbour standing at home can
//! therefore never be made safe by an interlock: the cell itself has to change (the
//! weld, or the neighbour's home). These are the targets for which that holds for every
//! robot that reaches them — found once, before solving, so that `takt validate` and
//! `takt solve` can name them and what touches what.

use super::problem::Problem;
use crate::cell::Cell;
use crate::collide::World;
use std::fmt;

/// A target that each robot reaching it reaches only inside a neighbour's home volume.
#[derive(Clone, Debug, PartialEq)]
pub struct BlockedTarget {
    /// Index into the cell's targets.
    pub target: usize,
    /// The target's id.
    pub id: String,
    /// Each robot that reaches the target clear of the cell's obstacles, with what its
    /// least-touching configuration there comes within the margin of (`link_3 hits
    /// obstacle 'R1 at home: link_1'`).
    pub robots: Vec<(String, Vec<String>)>,
}

impl fmt::Display for BlockedTarget {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: ", self.id)?;
        for (k, (robot, contacts)) in self.robots.iter().enumerate() {
            if k > 0 {
                f.write_str("; ")?;
            }
            write!(f, "{robot} reaches it only inside a neighbour's home volume ({})", contacts.join(", "))?;
        }
        Ok(())
    }
}

/// The targets of `cell` whose every clear configuration, for every robot, collides
/// with a neighbour at home. `alone` is the problem built against the cell's obstacles
/// only ([`Problem::build_checked`] with [`World::for_planning_alone`]), `planning` the
/// world with the neighbours at home as obstacles ([`World::for_planning`]). Targets no
/// robot reaches even alone are not listed (they are unreachable, not blocked).
pub fn blocked_targets(cell: &Cell, alone: &Problem, planning: &World) -> Vec<BlockedTarget> {
    let mut out = Vec::new();
    for (t, target) in cell.targets.iter().enumerate() {
        let mut robots = Vec::new();
        let mut reached = false;
        for (r, robot) in cell.robots.iter().enumerate() {
            let options = &alone.instance.vehicles[r].options[t];
            if options.is_empty() {
                continue;
            }
            reached = true;
            let configs = options.iter().map(|&n| alone.instance.cost.joints(r, n));
            let mut least: Option<Vec<String>> = None;
            for q in configs {
                let contacts = planning.config_contacts(r, q, Some(t));
                if contacts.is_empty() {
                    least = None;
                    break;
                }
                if least.as_ref().is_none_or(|l| contacts.len() < l.len()) {
                    least = Some(contacts.iter().map(ToString::to_string).collect());
                }
            }
            match least {
                Some(contacts) => robots.push((robot.name.clone(), contacts)),
                // One clear configuration: this robot can do the weld.
                None => {
                    robots.clear();
                    break;
                }
            }
        }
        if reached && !robots.is_empty() {
            out.push(BlockedTarget { target: t, id: target.id.clone(), robots });
        }
    }
    out
}

/// What stops `cell`'s robots from being planned around each other standing at home,
/// for people, or `None` when nothing does (or the cell has one robot): a home within a
/// neighbour's margin, or the [`blocked_targets`]. Errors building the worlds or the
/// problem are reported as such (they are bad input, found again by the solve).
pub fn home_conflicts(cell: &Cell) -> Option<String> {
    if cell.robots.len() < 2 {
        return None;
    }
    let alone = World::for_planning_alone(cell).ok()?;
    let problem = Problem::build_checked(cell, Some(&alone)).ok()?;
    home_conflicts_of(cell, &problem)
}

/// [`home_conflicts`] for a cell whose problem against its obstacles only (`alone`, as
/// for [`blocked_targets`]) is built already.
pub fn home_conflicts_of(cell: &Cell, alone: &Problem) -> Option<String> {
    if cell.robots.len() < 2 {
        return None;
    }
    let planning = match World::for_planning(cell) {
        Ok(w) => w,
        Err(e) => return Some(e.to_string()),
    };
    if let Err(e) = planning.check_homes() {
        return Some(e.to_string());
    }
    let blocked = blocked_targets(cell, alone, &planning);
    (!blocked.is_empty()).then(|| {
        let n = blocked.len();
        let list: Vec<String> = blocked.iter().map(ToString::to_string).collect();
        format!("{n} target{} only reachable inside a neighbour's home volume: {}", if n == 1 { "" } else { "s" }, list.join("; "))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p4() -> Cell {
        crate::cell::demo::load("p4").expect("the demo loads")
    }

    #[test]
    fn the_demo_cells_have_no_weld_inside_a_neighbours_home() {
        for name in ["p1", "p2", "p3", "p4", "shared2"] {
            let cell = crate::cell::demo::load(name).expect("the demo loads");
            assert_eq!(home_conflicts(&cell), None, "{name}");
        }
    }

    #[test]
    fn a_weld_moved_into_a_neighbours_home_volume_is_named_with_what_it_touches() {
        let mut cell = p4();
        // R2 at home, its gun tip: a target there for R1, approached like R2's own
        // home pose, which only R1 (and R3) may reach from the side.
        let r2 = cell.robots.iter().position(|r| r.name == "R2").unwrap();
        let robot = &cell.robots[r2];
        let tcp = robot.base.mul(&robot.model.fk_tcp(&robot.home, &robot.tool));
        let t = 0;
        cell.targets[t].pose = tcp;
        cell.targets[t].robots = Some(vec!["R1".into()]);
        let alone = World::for_planning_alone(&cell).unwrap();
        let problem = match Problem::build_checked(&cell, Some(&alone)) {
            Ok(p) => p,
            // Out of R1's reach: then nothing is blocked, it is unreachable.
            Err(e) => panic!("the moved target should stay reachable for R1: {e}"),
        };
        let blocked = blocked_targets(&cell, &problem, &World::for_planning(&cell).unwrap());
        assert_eq!(blocked.len(), 1, "{blocked:?}");
        assert_eq!(blocked[0].target, t);
        assert_eq!(blocked[0].robots.len(), 1);
        assert_eq!(blocked[0].robots[0].0, "R1");
        assert!(blocked[0].robots[0].1.iter().all(|c| c.contains("'R2 at home: ")), "{blocked:?}");
        let message = home_conflicts(&cell).expect("named");
        assert!(message.starts_with("1 target only reachable inside a neighbour's home volume: "), "{message}");
        assert!(message.contains(&cell.targets[t].id), "{message}");
    }
}
