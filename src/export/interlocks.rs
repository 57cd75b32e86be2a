//! Interlock handshakes in the programs and `interlocks.csv` for the cell controller
//! (CONTRACT.md "The shared timeline …").
//!
//! Zone `k` of the solution's `interlocks` (0-based, in file order) uses, on every robot
//! that shares it, request output and grant input number `io_base + k` (each robot's
//! controller has its own I/O; `--io-base`, default [`DEFAULT_IO_BASE`]). At a path
//! point the program, after the move to it: switches off the request outputs of the
//! zones released there (`DO[n]=OFF`), runs the call hook, then switches on the request
//! of every zone acquired there and waits for each grant (`DO[n]=ON`, `WAIT DI[n]=ON`),
//! with a remark naming the zone. The controller grants a robot all the zones it
//! requests at one point together, only when no other robot holds any of them. A point
//! with a handshake is an exact stop (`FINE`, exact `PTP`, `fine`).

use super::ProgramFile;
use crate::solution::{Interlock, PathPoint, Solution};
use std::fmt::Write as _;

/// The first I/O number by default.
pub const DEFAULT_IO_BASE: u32 = 1;

/// The I/O number of zone `zone`, if it is one of `zones`.
pub fn signal(zones: &[Interlock], zone: &str, io_base: u32) -> Option<u32> {
    zones.iter().position(|z| z.zone == zone).map(|k| io_base.saturating_add(k as u32))
}

/// Zones with their I/O numbers: `(zone, n)`.
pub type Signals = Vec<(String, u32)>;

/// The handshakes of one path point: `(zone, n)` released, then acquired.
pub fn handshakes(zones: &[Interlock], p: &PathPoint, io_base: u32) -> (Signals, Signals) {
    let pick = |list: &[String]| list.iter().filter_map(|z| signal(zones, z, io_base).map(|n| (z.clone(), n))).collect::<Vec<_>>();
    (pick(&p.release), pick(&p.acquire))
}

/// `interlocks.csv`: `zone,robot,request_output,grant_input,acquire_points,release_points`
/// (path point indices, 0-based, separated by `;`), one row per zone and robot; `None`
/// when the solution has no zones.
pub fn csv(sol: &Solution, io_base: u32) -> Option<ProgramFile> {
    if sol.interlocks.is_empty() {
        return None;
    }
    let mut s = String::from("zone,robot,request_output,grant_input,acquire_points,release_points\n");
    for (k, z) in sol.interlocks.iter().enumerate() {
        let n = io_base.saturating_add(k as u32);
        for robot in &z.robots {
            let Some(rp) = sol.robots.iter().find(|r| &r.name == robot) else { continue };
            let at = |f: fn(&PathPoint) -> &Vec<String>| rp.path.iter().enumerate().filter(|(_, p)| f(p).contains(&z.zone)).map(|(i, _)| i.to_string()).collect::<Vec<_>>().join(";");
            let _ = writeln!(s, "{},{},{n},{n},{},{}", z.zone, robot, at(|p| &p.acquire), at(|p| &p.release));
        }
    }
    Some(ProgramFile { file_name: "interlocks.csv".into(), robot: String::new(), text: s })
}
