//! Robot programs from a solution: one program per robot, the tour in order with its via
//! points, from home back to home (`takt export`).
//!
//! Formats ([`Format`]):
//! - [`fanuc_ls`]: FANUC TP ASCII (`.ls`), joint or Cartesian position records, split
//!   into called parts above [`fanuc_ls::MAX_LINES`] lines;
//! - [`kuka_krl`]: KUKA KRL (`.src` + `.dat`), axis-specific `PTP` to `E6AXIS` points,
//!   exact at every point (`C_PTP` at via points with `blend_vias`);
//! - [`abb_rapid`]: ABB RAPID (`.mod`), `MoveAbsJ` to `jointtarget`s, `fine` at every
//!   point (`z50` at via points with `blend_vias`);
//! - [`csv`]: one row per path point, for every robot model.
//!
//! A solution with interlock zones adds the I/O handshakes to every program and the
//! file `interlocks.csv` for the cell controller ([`interlocks`]).
//!
//! Entry points: [`export`] builds every file in memory (nothing is written when the
//! solution does not fit the cell or a robot has no mapping for the format);
//! [`write_files`] puts them into a folder all at once (temporary files renamed into
//! place, so a failed export leaves no partial files).
//!
//! # Joint conventions
//!
//! Solutions carry joints in the URDF convention. The controllers count some joints
//! differently; [`controller`] holds the mapping from a robot model to its controller
//! and the conversion, documented there: FANUC's J2/J3 interaction (controller
//! J3 = URDF J3 − J2), the ABB IRB 2400's parallel linkage (controller J3 = URDF J3 + J2),
//! KUKA's axes as they are.

pub mod abb_rapid;
pub(crate) mod check;
pub mod controller;
pub mod csv;
pub mod fanuc_config;
pub mod fanuc_ls;
pub mod files;
pub mod interlocks;
pub mod kuka_krl;
mod names;

pub use controller::{Controller, Vendor, J23};
pub use files::write_files;

use crate::cell::{Cell, CellRobot};
use crate::solution::{PointKind, RobotPath, Solution};
use std::fmt;
use std::path::PathBuf;

/// An export format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// FANUC TP ASCII program (`.ls`).
    FanucLs,
    /// KUKA KRL program (`.src` + `.dat`).
    KukaKrl,
    /// ABB RAPID module (`.mod`).
    AbbRapid,
    /// Comma-separated path points (`.csv`), any robot.
    Csv,
}

impl Format {
    /// Every format, in listing order.
    pub const ALL: [Format; 4] = [Format::FanucLs, Format::KukaKrl, Format::AbbRapid, Format::Csv];

    /// The command-line name (`fanuc-ls`, `kuka-krl`, `abb-rapid`, `csv`).
    pub fn name(self) -> &'static str {
        match self {
            Format::FanucLs => "fanuc-ls",
            Format::KukaKrl => "kuka-krl",
            Format::AbbRapid => "abb-rapid",
            Format::Csv => "csv",
        }
    }

    /// Parses a command-line name.
    pub fn from_name(name: &str) -> Option<Format> {
        Format::ALL.into_iter().find(|f| f.name() == name)
    }

    /// The controller vendor a format is for; `None` for CSV, which suits every robot.
    pub fn vendor(self) -> Option<Vendor> {
        match self {
            Format::FanucLs => Some(Vendor::Fanuc),
            Format::KukaKrl => Some(Vendor::Kuka),
            Format::AbbRapid => Some(Vendor::Abb),
            Format::Csv => None,
        }
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Settings of an export; [`ExportOptions::default`] gives the documented defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct ExportOptions {
    /// A subprogram to call after the arrival at each target (FANUC `CALL NAME`, KRL
    /// `NAME()`, RAPID `NAME;`), e.g. a spot-weld routine; `None` (the default) calls
    /// nothing. Must be a plain identifier the format accepts.
    pub call: Option<String>,
    /// FANUC settings.
    pub fanuc: fanuc_ls::LsOptions,
    /// The I/O number of the first interlock zone ([`interlocks`]).
    pub io_base: u32,
    /// Let the controller blend past via points (FANUC `CNT100`, KUKA `C_PTP`, ABB
    /// `z50`) instead of stopping at them. Off by default: takt's motion model, its
    /// times and its collision checks are for the straight segments with a stop at every
    /// point; a blended corner cuts inside them by an amount the controller decides.
    pub blend_vias: bool,
}

impl Default for ExportOptions {
    /// No call hook; FANUC joint records, user frame 0, tool frame 1, dated now; zone
    /// I/O from 1.
    fn default() -> Self {
        Self { call: None, fanuc: fanuc_ls::LsOptions::default(), io_base: interlocks::DEFAULT_IO_BASE, blend_vias: false }
    }
}

/// One file of an export, in memory.
#[derive(Clone, Debug, PartialEq)]
pub struct ProgramFile {
    /// The file name (no folder), e.g. `R1.ls`.
    pub file_name: String,
    /// The robot it is for.
    pub robot: String,
    /// The file's content.
    pub text: String,
}

/// Why an export failed.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// The solution does not belong to the cell: every reason, one per line.
    #[error("the solution does not belong to the cell:\n  {}", .0.join("\n  "))]
    NotInCell(Vec<String>),
    /// A robot whose model has no mapping to the format's controller.
    #[error("robot {robot}: model {model} has no {format} mapping ({reason}); csv works for every robot")]
    NoMapping {
        /// The robot's name.
        robot: String,
        /// Its model's name.
        model: String,
        /// The format asked for.
        format: Format,
        /// Which models the format takes.
        reason: String,
    },
    /// An option the format cannot use.
    #[error("{option}: {message}")]
    BadOption {
        /// The option (`--call`, ...).
        option: String,
        /// What is wrong.
        message: String,
    },
    /// Two robots whose program (or file) names would be the same.
    #[error("robots {first} and {second} both give the program name {name}: rename one of them in the cell")]
    NameClash {
        /// The first robot.
        first: String,
        /// The second robot.
        second: String,
        /// The shared program name.
        name: String,
    },
    /// The output path cannot be an export folder.
    #[error("{}: {message}", path.display())]
    BadOutput {
        /// The path.
        path: PathBuf,
        /// What is wrong with it.
        message: String,
    },
    /// Writing failed; no partial files were left (see [`write_files`]).
    #[error("{}: cannot write: {source}", path.display())]
    Write {
        /// The file or folder.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
}

impl ExportError {
    /// True when the input is at fault (exit 2); false when the work failed (exit 1).
    pub fn is_bad_input(&self) -> bool {
        !matches!(self, ExportError::Write { .. })
    }
}

/// One robot's program to write: the cell robot, its path and the program name the
/// format allows.
#[derive(Clone, Copy, Debug)]
pub struct RobotJob<'a> {
    /// The cell's name (for header comments).
    pub cell_name: &'a str,
    /// The robot in the cell.
    pub robot: &'a CellRobot,
    /// Its path in the solution.
    pub path: &'a RobotPath,
    /// The program (and file) name, already valid for the format.
    pub program: &'a str,
    /// The solution's interlock zones (their order gives the I/O numbers).
    pub zones: &'a [crate::solution::Interlock],
}

impl RobotJob<'_> {
    /// The handshakes at path point `i`: `(zone, I/O number)` released, then acquired
    /// ([`interlocks`]).
    pub fn handshakes(&self, i: usize, opts: &ExportOptions) -> (interlocks::Signals, interlocks::Signals) {
        self.path.path.get(i).map_or_else(Default::default, |p| interlocks::handshakes(self.zones, p, opts.io_base))
    }

    /// True when path point `i` has a handshake (it must be an exact stop).
    pub fn has_handshake(&self, i: usize) -> bool {
        self.path.path.get(i).is_some_and(|p| !p.acquire.is_empty() || !p.release.is_empty())
    }

    /// Whether the robot stops exactly at path point `i`: always, except at a via point
    /// without a handshake when `opts.blend_vias` asks for blending.
    pub fn stops_at(&self, i: usize, opts: &ExportOptions) -> bool {
        let via = self.path.path.get(i).is_some_and(|p| p.kind == PointKind::Via);
        !(via && opts.blend_vias) || self.has_handshake(i)
    }

    /// Header comment lines (no comment marker): what the program is and where it came from.
    pub fn header(&self) -> Vec<String> {
        let targets = self.path.targets.len();
        vec![
            format!("takt {}: cell \"{}\"", env!("CARGO_PKG_VERSION"), self.cell_name),
            format!("robot {} ({})", self.robot.name, self.robot.model.display_name),
            format!("{} points, {targets} targets, motion {:.3} s, busy {:.3} s", self.path.path.len(), self.path.motion_time, self.path.busy_time),
        ]
    }
}

/// Builds the files of `sol` in `format`, one program per robot of the solution (a KRL
/// program is a `.src` and a `.dat`; a FANUC program too long for one file is split).
/// Nothing is written. Fails when the solution does not belong to `cell`
/// ([`ExportError::NotInCell`]), a robot's model has no mapping for the format
/// ([`ExportError::NoMapping`]), an option does not suit the format or two robots give
/// the same program name.
pub fn export(cell: &Cell, sol: &Solution, format: Format, opts: &ExportOptions) -> Result<Vec<ProgramFile>, ExportError> {
    let robots = check::robots_of(cell, sol)?;
    let mut controllers = Vec::with_capacity(robots.len());
    for (robot, _) in &robots {
        controllers.push(controller::for_format(robot, format)?);
    }
    if let Some(call) = &opts.call {
        names::check_call(call, format)?;
    }
    let programs = names::program_names(robots.iter().map(|(r, _)| r.name.as_str()), format)?;
    let mut files: Vec<ProgramFile> = Vec::new();
    for (((robot, path), controller), program) in robots.iter().zip(&controllers).zip(&programs) {
        let job = RobotJob { cell_name: &cell.name, robot, path, program, zones: &sol.interlocks };
        let written = match (format, controller) {
            (Format::Csv, _) => vec![csv::write(&job)],
            (Format::FanucLs, Some(c)) => fanuc_ls::write(&job, c, opts),
            (Format::KukaKrl, Some(c)) => kuka_krl::write(&job, c, opts),
            (Format::AbbRapid, Some(c)) => vec![abb_rapid::write(&job, c, opts)],
            (_, None) => return Err(controller::no_mapping(robot, format)),
        };
        for f in written {
            // A split FANUC part (`R1_1`) may meet another robot's program name.
            if let Some(other) = files.iter().find(|o| o.file_name.eq_ignore_ascii_case(&f.file_name)) {
                let name = f.file_name.rsplit_once('.').map_or(f.file_name.as_str(), |(stem, _)| stem).to_string();
                return Err(ExportError::NameClash { first: other.robot.clone(), second: f.robot.clone(), name });
            }
            files.push(f);
        }
    }
    files.extend(interlocks::csv(sol, opts.io_base));
    Ok(files)
}

/// Formats a number with `decimals` decimals, never as `-0.000`.
pub(crate) fn fixed(x: f64, decimals: usize) -> String {
    let s = format!("{x:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_names_round_trip() {
        for f in Format::ALL {
            assert_eq!(Format::from_name(f.name()), Some(f));
        }
        assert_eq!(Format::from_name("ls"), None);
        assert_eq!(Format::Csv.vendor(), None);
    }

    #[test]
    fn fixed_never_prints_negative_zero() {
        assert_eq!(fixed(-0.0001, 3), "0.000");
        assert_eq!(fixed(-0.0, 1), "0.0");
        assert_eq!(fixed(-1.26, 1), "-1.3");
        assert_eq!(fixed(12.3456, 3), "12.346");
    }

    #[test]
    fn only_writes_fail_as_work() {
        let w = ExportError::Write { path: "x".into(), source: std::io::Error::other("disk full") };
        assert!(!w.is_bad_input());
        assert!(ExportError::NotInCell(vec!["a".into()]).is_bad_input());
    }
}
