//! ABB RAPID modules (`NAME.mod`), one per robot.
//!
//! ```text
//! MODULE R2
//!   CONST jointtarget jt1 := [[0.000,0.000,0.000,0.000,30.000,0.000],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
//!   ...
//!   PROC main()
//!     MoveAbsJ jt1\NoEOffs, vmax, fine, tool0; ! home
//!     MoveAbsJ jt2\NoEOffs, vmax, fine, tool0; ! via
//!     MoveAbsJ jt3\NoEOffs, vmax, fine, tool0; ! W001
//!     SPOT;
//!     ...
//!   ENDPROC
//! ENDMODULE
//! ```
//!
//! - One `MoveAbsJ` per path point to a `jointtarget` (robot axes in degrees, the
//!   controller's convention from [`super::controller`]: for the IRB 2400's parallel
//!   linkage J3 = URDF J3 + J2; external axes unused, `9E+09`), at `vmax`, zone `fine` at
//!   every point (`z50` at via points with `blend_vias`), with `tool0` (the joint move does not
//!   depend on the tool). The call hook (`NAME;`) follows each target.
//! - Targets are `jt1`, `jt2`, … in path order.
//! - Interlocks ([`super::interlocks`]): after the move to a point, `SetDO doZoneN, 0`
//!   for each zone released there, the call hook, then `SetDO doZoneN, 1` and
//!   `WaitDI diZoneN, 1` for the zones acquired there (remarks name the zones; the
//!   signals `doZoneN` / `diZoneN` are mapped in the I/O configuration); such a via
//!   point is `fine`.

use super::controller::Controller;
use super::{fixed, ExportOptions, ProgramFile, RobotJob};
use crate::solution::PointKind;
use std::fmt::Write as _;

/// The module of one robot.
pub fn write(job: &RobotJob<'_>, controller: &Controller, opts: &ExportOptions) -> ProgramFile {
    let mut s = String::new();
    let _ = writeln!(s, "MODULE {}", job.program);
    for line in job.header() {
        let _ = writeln!(s, "  ! {line}");
    }
    let _ = writeln!(s, "  ! {}", controller.convention());
    let mut moves = String::new();
    for (i, p) in job.path.path.iter().enumerate() {
        let j = controller.joints_deg(&p.joints).map(|v| fixed(v, 3));
        let _ = writeln!(s, "  CONST jointtarget jt{} := [[{}],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];", i + 1, j.join(","));
        let (zone, what) = match &p.kind {
            PointKind::Home => ("fine", "home".to_string()),
            PointKind::Via if job.has_handshake(i) => ("fine", "via (interlock)".to_string()),
            PointKind::Via if job.stops_at(i, opts) => ("fine", "via".to_string()),
            PointKind::Via => ("z50", "via".to_string()),
            PointKind::Target(id) => ("fine", ascii(id)),
        };
        let _ = writeln!(moves, "    MoveAbsJ jt{}\\NoEOffs, vmax, {zone}, tool0; ! {what}", i + 1);
        let (release, acquire) = job.handshakes(i, opts);
        for (z, n) in &release {
            let _ = writeln!(moves, "    SetDO {}, 0; ! release zone {}", signal_name("doZone", *n), ascii(z));
        }
        if let (PointKind::Target(_), Some(call)) = (&p.kind, &opts.call) {
            let _ = writeln!(moves, "    {call};");
        }
        for (z, n) in &acquire {
            let _ = writeln!(moves, "    SetDO {}, 1; ! acquire zone {}", signal_name("doZone", *n), ascii(z));
        }
        for (z, n) in &acquire {
            let _ = writeln!(moves, "    WaitDI {}, 1; ! grant of zone {}", signal_name("diZone", *n), ascii(z));
        }
    }
    let _ = write!(s, "  PROC main()\n{moves}  ENDPROC\nENDMODULE\n");
    ProgramFile { file_name: format!("{}.mod", job.program), robot: job.robot.name.clone(), text: s }
}

/// Printable ASCII for a comment.
fn ascii(s: &str) -> String {
    s.chars().map(|c| if (' '..='~').contains(&c) { c } else { '_' }).collect()
}

/// The RAPID signal of zone I/O number `n`: `doZone1`, `diZone1`, … (to be mapped to
/// the cell controller's signals in the robot's I/O configuration).
fn signal_name(prefix: &str, n: u32) -> String {
    format!("{prefix}{n}")
}
