//! KUKA KRL programs: `NAME.src` (the motions) and `NAME.dat` (the points), one pair
//! per robot.
//!
//! ```text
//! DEF R1( )
//!   BAS(#INITMOV, 0)
//!   $APO.CPTP = 100
//!   PTP XP1 ; home
//!   PTP XP2 ; via
//!   PTP XP3 ; W001
//!   SPOT( )
//!   ...
//! END
//!
//! DEFDAT R1
//!   DECL E6AXIS XP1={A1 0.000,A2 -90.000,A3 90.000,A4 0.000,A5 0.000,A6 0.000,E1 0.0,...}
//!   ...
//! ENDDAT
//! ```
//!
//! - One axis-specific `PTP` per path point to an `E6AXIS` point (A1–A6 in degrees,
//!   the URDF joints unchanged, see [`super::controller`]; no external axes), approximated
//!   (`C_PTP`, `$APO.CPTP` = 100 %) at via points only with `blend_vias` (else exact,
//!   as the motion model stops there), exact at home and at targets, the
//!   call hook (`NAME( )`) after each target. `BAS(#INITMOV, 0)` sets the default speeds and
//!   accelerations (100 % axis speed) as KUKA's templates do.
//! - Points are `XP1`, `XP2`, … in path order.
//! - Interlocks ([`super::interlocks`]): after the `PTP` to a point, `$OUT[n]=FALSE` for
//!   each zone released there, the call hook, then `$OUT[n]=TRUE` and
//!   `WAIT FOR $IN[n]` for the zones acquired there (comments name the zones); such a via
//!   point is exact (no `C_PTP`).

use super::controller::Controller;
use super::{fixed, ExportOptions, ProgramFile, RobotJob};
use crate::solution::PointKind;
use std::fmt::Write as _;

/// The `.src` and `.dat` files of one robot.
pub fn write(job: &RobotJob<'_>, controller: &Controller, opts: &ExportOptions) -> Vec<ProgramFile> {
    let name = job.program;
    let mut src = String::from("&ACCESS RVP\n&REL 1\n");
    let mut dat = src.clone();
    let _ = writeln!(src, "DEF {name}( )");
    for line in job.header() {
        let _ = writeln!(src, "  ; {line}");
    }
    let _ = writeln!(src, "  ; {}", controller.convention());
    src.push_str("  BAS(#INITMOV, 0)\n  $APO.CPTP = 100\n");
    let _ = writeln!(dat, "DEFDAT {name}");
    for (i, p) in job.path.path.iter().enumerate() {
        let point = format!("XP{}", i + 1);
        let j = controller.joints_deg(&p.joints).map(|v| fixed(v, 3));
        let _ = writeln!(dat, "  DECL E6AXIS {point}={{A1 {},A2 {},A3 {},A4 {},A5 {},A6 {},E1 0.0,E2 0.0,E3 0.0,E4 0.0,E5 0.0,E6 0.0}}", j[0], j[1], j[2], j[3], j[4], j[5]);
        let _ = match &p.kind {
            PointKind::Home => writeln!(src, "  PTP {point} ; home"),
            PointKind::Via if job.has_handshake(i) => writeln!(src, "  PTP {point} ; via (interlock)"),
            PointKind::Via if job.stops_at(i, opts) => writeln!(src, "  PTP {point} ; via"),
            PointKind::Via => writeln!(src, "  PTP {point} C_PTP ; via"),
            PointKind::Target(id) => writeln!(src, "  PTP {point} ; {}", comment(id)),
        };
        let (release, acquire) = job.handshakes(i, opts);
        for (zone, n) in &release {
            let _ = writeln!(src, "  $OUT[{n}]=FALSE ; release zone {}", comment(zone));
        }
        if let (PointKind::Target(_), Some(call)) = (&p.kind, &opts.call) {
            let _ = writeln!(src, "  {call}( )");
        }
        for (zone, n) in &acquire {
            let _ = writeln!(src, "  $OUT[{n}]=TRUE ; acquire zone {}", comment(zone));
        }
        for (zone, n) in &acquire {
            let _ = writeln!(src, "  WAIT FOR $IN[{n}] ; grant of zone {}", comment(zone));
        }
    }
    src.push_str("END\n");
    dat.push_str("ENDDAT\n");
    let file = |ext: &str, text: String| ProgramFile { file_name: format!("{name}.{ext}"), robot: job.robot.name.clone(), text };
    vec![file("src", src), file("dat", dat)]
}

/// A target id as a KRL comment (one line, printable ASCII).
fn comment(id: &str) -> String {
    id.chars().map(|c| if (' '..='~').contains(&c) { c } else { '_' }).collect()
}
