//! FANUC TP programs as ASCII (`.ls`), one per robot.
//!
//! ```text
//! /PROG  R1
//! /ATTR
//! ...
//! LINE_COUNT  = 8;
//! ...
//! /MN
//!    1:  UFRAME_NUM=0 ;
//!    2:  UTOOL_NUM=1 ;
//!    3:  ! home ;
//!    4:J P[1] 100% FINE    ;
//!    5:J P[2] 100% FINE    ;
//!    6:  ! W001 ;
//!    7:J P[3] 100% FINE    ;
//!    8:  CALL SPOT    ;
//! /POS
//! P[1]{
//!    GP1:
//!     UF : 0, UT : 1,
//!     J1=     0.000 deg,    J2=     0.000 deg,    J3=     0.000 deg,
//!     J4=     0.000 deg,    J5=   -90.000 deg,    J6=     0.000 deg
//! };
//! ...
//! /END
//! ```
//!
//! - Every path point is one joint move at 100 %: `FINE` at home and at targets (after
//!   a remark naming the target, and followed by the call hook when one is set),
//!   `FINE` at via points too (the motion model stops there); `CNT100` with
//!   [`ExportOptions::blend_vias`](super::ExportOptions::blend_vias).
//! - Positions are joint records in degrees with the J2/J3 interaction applied
//!   (controller J3 = URDF J3 − J2, see [`super::controller`]), or with
//!   [`LsPositions::Cartesian`] the TCP in the robot's world frame (user frame 0:
//!   origin on the J1 axis at the height of J2, the OPW `c1`, axes of the base) as
//!   X, Y, Z (mm), W, P, R (deg) with the [`FanucConfig`](super::fanuc_config) of the
//!   joint vector. The program's tool frame (`UTOOL_NUM`) must hold the cell's tool.
//! - `LINE_COUNT` is the number of `/MN` lines. A program needing more than
//!   [`MAX_LINES`] lines is split into parts `NAME_1`, `NAME_2`, … (each at most
//!   `MAX_LINES` lines, its own positions from `P[1]`), and `NAME` calls them in order.
//! - Interlocks ([`super::interlocks`]): after the move to a point, `DO[n]=OFF` for each
//!   zone released there, the call hook, then `DO[n]=ON` and `WAIT DI[n]=ON` for the zones
//!   acquired there, each group after a remark naming the zones; such a via point is
//!   `FINE`.
//! - Remarks keep 32 characters of printable ASCII (`;` and `"` become `_`).

use super::controller::Controller;
use super::fanuc_config::FanucConfig;
use super::{fixed, ExportOptions, ProgramFile, RobotJob};
use crate::solution::{PathPoint, PointKind};
use std::fmt::Write as _;

/// The most `/MN` lines one program may have.
pub const MAX_LINES: usize = 9999;
/// Remark characters kept.
const REMARK_LEN: usize = 32;
/// `/ATTR` comment characters kept.
const COMMENT_LEN: usize = 16;

/// How positions are written.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LsPositions {
    /// Joint records J1..J6 (deg), J2/J3 interaction applied.
    #[default]
    Joint,
    /// Cartesian records X, Y, Z, W, P, R with `CONFIG`.
    Cartesian,
}

impl LsPositions {
    /// Parses `joint` or `cartesian`.
    pub fn from_name(name: &str) -> Option<LsPositions> {
        match name {
            "joint" => Some(LsPositions::Joint),
            "cartesian" => Some(LsPositions::Cartesian),
            _ => None,
        }
    }
}

/// FANUC-specific settings.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LsOptions {
    /// Joint or Cartesian position records.
    pub positions: LsPositions,
    /// User frame number (`UFRAME_NUM`, `UF`); 0, the world frame, by default.
    pub uframe: u8,
    /// Tool frame number (`UTOOL_NUM`, `UT`); must hold the cell's tool.
    pub utool: u8,
    /// `CREATE` / `MODIFIED` date of the program, seconds since the Unix epoch (UTC).
    pub created_unix: u64,
}

impl Default for LsOptions {
    /// Joint records, user frame 0, tool frame 1, dated now ([`now_unix`]).
    fn default() -> Self {
        LsOptions { positions: LsPositions::Joint, uframe: 0, utool: 1, created_unix: now_unix() }
    }
}

/// The date programs get by default: `SOURCE_DATE_EPOCH` when set (reproducible
/// output), else the current time; seconds since the Unix epoch.
pub fn now_unix() -> u64 {
    if let Some(t) = std::env::var("SOURCE_DATE_EPOCH").ok().and_then(|v| v.trim().parse().ok()) {
        return t;
    }
    std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0)
}

/// One numbered `/MN` line.
#[derive(Clone)]
enum Line {
    /// `J P[n] 100% FINE` or `CNT100` to path point `point` (`n` counts within the part).
    Move { point: usize, fine: bool },
    /// `! text`.
    Remark(String),
    /// `CALL NAME`.
    Call(String),
    /// Any other instruction, as written.
    Instruction(String),
}

/// The program (or programs, when split) of one robot.
pub fn write(job: &RobotJob<'_>, controller: &Controller, opts: &ExportOptions) -> Vec<ProgramFile> {
    let points = &job.path.path;
    let blocks: Vec<Vec<Line>> = points.iter().enumerate().map(|(i, p)| point_lines(i, p, job, opts)).collect();
    let parts = split(&blocks, MAX_LINES - header_lines(&opts.fanuc).len());
    let file = |name: &str, text: String| ProgramFile { file_name: format!("{name}.ls"), robot: job.robot.name.clone(), text };
    let part = |name: &str, range: std::ops::Range<usize>| {
        let lines: Vec<Line> = header_lines(&opts.fanuc).into_iter().chain(blocks[range.clone()].iter().flatten().map(Line::clone)).collect();
        let pos: Vec<String> = points[range.clone()].iter().enumerate().map(|(k, p)| record(k + 1, p, job, controller, &opts.fanuc)).collect();
        program(name, job, &lines, range.start, &pos, &opts.fanuc)
    };
    if parts.len() == 1 {
        return vec![file(job.program, part(job.program, parts[0].clone()))];
    }
    let mut files = Vec::with_capacity(parts.len() + 1);
    let mut calls = Vec::with_capacity(parts.len());
    for (k, range) in parts.into_iter().enumerate() {
        let name = format!("{}_{}", job.program, k + 1);
        files.push(file(&name, part(&name, range)));
        calls.push(Line::Call(name));
    }
    files.insert(0, file(job.program, program(job.program, job, &calls, 0, &[], &opts.fanuc)));
    files
}

/// `UFRAME_NUM` and `UTOOL_NUM`, first in every motion program.
fn header_lines(opts: &LsOptions) -> Vec<Line> {
    vec![Line::Instruction(format!("UFRAME_NUM={}", opts.uframe)), Line::Instruction(format!("UTOOL_NUM={}", opts.utool))]
}

/// The `/MN` lines of path point `i`.
fn point_lines(i: usize, p: &PathPoint, job: &RobotJob<'_>, opts: &ExportOptions) -> Vec<Line> {
    let (release, acquire) = job.handshakes(i, opts);
    let stop = job.stops_at(i, opts);
    let mut v = match &p.kind {
        PointKind::Home => vec![Line::Remark("home".into()), Line::Move { point: i, fine: true }],
        PointKind::Via => vec![Line::Move { point: i, fine: stop }],
        PointKind::Target(id) => vec![Line::Remark(id.clone()), Line::Move { point: i, fine: true }],
    };
    for (zone, n) in &release {
        v.push(Line::Remark(format!("release zone {zone}")));
        v.push(Line::Instruction(format!("DO[{n}]=OFF")));
    }
    if let (PointKind::Target(_), Some(c)) = (&p.kind, opts.call.as_deref()) {
        v.push(Line::Call(c.to_ascii_uppercase()));
    }
    if !acquire.is_empty() {
        let names: Vec<&str> = acquire.iter().map(|(z, _)| z.as_str()).collect();
        v.push(Line::Remark(format!("acquire zone {}", names.join(" "))));
        v.extend(acquire.iter().map(|(_, n)| Line::Instruction(format!("DO[{n}]=ON"))));
        v.extend(acquire.iter().map(|(_, n)| Line::Instruction(format!("WAIT DI[{n}]=ON"))));
    }
    v
}

/// Consecutive ranges of points whose lines fit `room` lines each (a point's lines
/// never straddle two parts).
fn split(blocks: &[Vec<Line>], room: usize) -> Vec<std::ops::Range<usize>> {
    let mut parts = Vec::new();
    let (mut start, mut used) = (0, 0);
    for (i, b) in blocks.iter().enumerate() {
        if used + b.len() > room && i > start {
            parts.push(start..i);
            (start, used) = (i, 0);
        }
        used += b.len();
    }
    parts.push(start..blocks.len());
    parts
}

/// The text of one program: `/PROG`, `/ATTR`, `/MN`, `/POS`, `/END`. Moves to path
/// point `first` go to `P[1]`; a program without positions has no motion group.
fn program(name: &str, job: &RobotJob<'_>, lines: &[Line], first: usize, positions: &[String], opts: &LsOptions) -> String {
    let motion = !positions.is_empty();
    let mut s = String::new();
    let date = fanuc_date(opts.created_unix);
    let comment = sanitize(&format!("takt {}", job.robot.name), COMMENT_LEN);
    let _ = writeln!(s, "/PROG  {name}");
    s.push_str("/ATTR\n");
    let attrs = [
        ("OWNER", "MNEDITOR".to_string()),
        ("COMMENT", format!("\"{comment}\"")),
        ("PROG_SIZE", "0".into()),
        ("CREATE", date.clone()),
        ("MODIFIED", date),
        ("FILE_NAME", String::new()),
        ("VERSION", "0".into()),
        ("LINE_COUNT", lines.len().to_string()),
        ("MEMORY_SIZE", "0".into()),
        ("PROTECT", "READ_WRITE".into()),
    ];
    for (k, v) in attrs {
        let _ = writeln!(s, "{k:<12}= {v};");
    }
    s.push_str("TCD:  STACK_SIZE\t= 0,\n      TASK_PRIORITY\t= 50,\n      TIME_SLICE\t= 0,\n      BUSY_LAMP_OFF\t= 0,\n      ABORT_REQUEST\t= 0,\n      PAUSE_REQUEST\t= 0;\n");
    let _ = writeln!(s, "DEFAULT_GROUP\t= {};", if motion { "1,*,*,*,*" } else { "*,*,*,*,*" });
    s.push_str("CONTROL_CODE\t= 00000000 00000000;\n/MN\n");
    for (n, line) in lines.iter().enumerate() {
        let body = match line {
            Line::Move { point, fine } => format!("J P[{}] 100% {}    ;", point - first + 1, if *fine { "FINE" } else { "CNT100" }),
            Line::Remark(r) => format!("  ! {} ;", sanitize(r, REMARK_LEN)),
            Line::Call(c) => format!("  CALL {c}    ;"),
            Line::Instruction(i) => format!("  {i} ;"),
        };
        let _ = writeln!(s, "{:>4}:{body}", n + 1);
    }
    s.push_str("/POS\n");
    for p in positions {
        s.push_str(p);
    }
    s.push_str("/END\n");
    s
}

/// The `/POS` record `P[n]` of a path point.
fn record(n: usize, p: &PathPoint, job: &RobotJob<'_>, controller: &Controller, opts: &LsOptions) -> String {
    let frames = format!("\tUF : {}, UT : {},", opts.uframe, opts.utool);
    let body = match opts.positions {
        LsPositions::Joint => {
            let j = controller.joints_deg(&p.joints).map(|v| fixed(v, 3));
            format!("{frames}\t\n\tJ1= {:>10} deg,\tJ2= {:>10} deg,\tJ3= {:>10} deg,\n\tJ4= {:>10} deg,\tJ5= {:>10} deg,\tJ6= {:>10} deg\n", j[0], j[1], j[2], j[3], j[4], j[5])
        }
        LsPositions::Cartesian => {
            let model = &job.robot.model;
            let mut tcp = model.fk_tcp(&p.joints, &job.robot.tool);
            tcp.translation.z -= model.opw.params().c1;
            let (xyz, wpr) = tcp.to_xyz_wpr();
            let (x, w) = (xyz.map(|v| fixed(v, 3)), wpr.map(|v| fixed(v, 3)));
            let config = FanucConfig::of(model, &p.joints);
            format!("{frames}\t\tCONFIG : '{config}',\n\tX = {:>10}  mm,\tY = {:>10}  mm,\tZ = {:>10}  mm,\n\tW = {:>10} deg,\tP = {:>10} deg,\tR = {:>10} deg\n", x[0], x[1], x[2], w[0], w[1], w[2])
        }
    };
    format!("P[{n}]{{\n   GP1:\n{body}}};\n")
}

/// Printable ASCII without `;` and `"`, at most `max` characters.
fn sanitize(text: &str, max: usize) -> String {
    text.chars().map(|c| if (' '..='~').contains(&c) && c != ';' && c != '"' { c } else { '_' }).take(max).collect()
}

/// `DATE yy-mm-dd  TIME hh:mm:ss` (UTC) of a Unix time.
fn fanuc_date(unix: u64) -> String {
    let (days, secs) = ((unix / 86_400) as i64, unix % 86_400);
    let (y, m, d) = civil_from_days(days);
    format!("DATE {:02}-{m:02}-{d:02}  TIME {:02}:{:02}:{:02}", y.rem_euclid(100), secs / 3600, secs / 60 % 60, secs % 60)
}

/// The proleptic Gregorian (year, month, day) of a day count from 1970-01-01
/// (H. Hinnant's `civil_from_days`).
fn civil_from_days(z: i64) -> (i64, u32, u32) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    (yoe + era * 400 + i64::from(m <= 2), m, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates_are_fanuc_style() {
        assert_eq!(fanuc_date(0), "DATE 70-01-01  TIME 00:00:00");
        // 2024-02-29 13:45:07 UTC
        assert_eq!(fanuc_date(1_709_214_307), "DATE 24-02-29  TIME 13:45:07");
        assert_eq!(civil_from_days(-1), (1969, 12, 31));
    }

    #[test]
    fn remarks_are_cut_and_cleaned() {
        assert_eq!(sanitize("W;1\"é", 32), "W_1__");
        assert_eq!(sanitize(&"x".repeat(40), 32).len(), 32);
    }

    #[test]
    fn splitting_keeps_points_whole() {
        let blocks: Vec<Vec<Line>> = (0..10).map(|i| (0..3).map(|_| Line::Move { point: i, fine: true }).collect()).collect();
        assert_eq!(split(&blocks, 7), vec![0..2, 2..4, 4..6, 6..8, 8..10]);
        assert_eq!(split(&blocks, 30), vec![0..10]);
    }
}
