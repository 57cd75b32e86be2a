//! Errors of reading, checking and writing cells: each names the file, the place in it
//! (a field path such as `targets[2] (id "W003").xyz[1]`, or a CSV line and column)
//! and what is wrong. Validation collects every [`Problem`] before it fails.

use std::fmt;
use std::path::{Path, PathBuf};

/// One thing wrong with a cell, a target list or a CSV file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    /// Where: a field path like `robots[0] (name "R1").home[2]`, `settings.alpha`, or
    /// `line 7, column "y"` for CSV input.
    pub location: String,
    /// What is wrong, for people.
    pub message: String,
}

impl Problem {
    /// A problem at `location`.
    pub fn new(location: impl Into<String>, message: impl Into<String>) -> Self {
        Self { location: location.into(), message: message.into() }
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.location.is_empty() {
            f.write_str(&self.message)
        } else {
            write!(f, "{}: {}", self.location, self.message)
        }
    }
}

/// What can go wrong with a cell file, a CSV target list or a save.
#[derive(Debug, thiserror::Error)]
pub enum CellError {
    /// The file could not be read.
    #[error("{}: cannot read: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The file could not be written (nothing was replaced).
    #[error("{}: cannot write: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The text is not JSON (a missing comma, an unclosed bracket, ...).
    #[error("{}: {message} at line {line} column {column}", path.display())]
    Syntax {
        /// The file.
        path: PathBuf,
        /// The parser's message (without the position).
        message: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
    },
    /// The text is JSON but a value has the wrong type, a key is unknown or missing.
    #[error("{}: {}{message} at line {line} column {column}", path.display(), field_prefix(field))]
    Data {
        /// The file.
        path: PathBuf,
        /// The field path, e.g. `targets[3].xyz[1]` (empty for the whole document).
        field: String,
        /// The parser's message (without the position).
        message: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
    },
    /// The content is wrong in one or more places; every problem found is listed.
    #[error("{}", display_invalid(path, problems))]
    Invalid {
        /// The file (or a name such as `<cell>` for a cell built in memory).
        path: PathBuf,
        /// Every problem, in file order.
        problems: Vec<Problem>,
    },
}

impl CellError {
    /// The file the error is about.
    pub fn path(&self) -> &Path {
        match self {
            CellError::Read { path, .. } | CellError::Write { path, .. } | CellError::Syntax { path, .. } | CellError::Data { path, .. } | CellError::Invalid { path, .. } => path,
        }
    }

    /// The problems, for [`CellError::Invalid`]; empty for the other kinds.
    pub fn problems(&self) -> &[Problem] {
        match self {
            CellError::Invalid { problems, .. } => problems,
            _ => &[],
        }
    }
}

fn field_prefix(field: &str) -> String {
    if field.is_empty() {
        String::new()
    } else {
        format!("{field}: ")
    }
}

/// `path: location: message` for one problem, else `path: N problems:` and one
/// indented line per problem.
fn display_invalid(path: &Path, problems: &[Problem]) -> String {
    match problems {
        [] => format!("{}: invalid (no details)", path.display()),
        [one] => format!("{}: {one}", path.display()),
        many => {
            let mut s = format!("{}: {} problems:", path.display(), many.len());
            for p in many {
                s.push_str("\n  ");
                s.push_str(&p.to_string());
            }
            s
        }
    }
}

/// Collects problems and hands them back in file order: format and name first, then
/// robots, targets, obstacles and settings, each by index (the order they were found in
/// within one element).
#[derive(Debug, Default)]
pub(crate) struct Report {
    problems: Vec<Problem>,
}

impl Report {
    pub(crate) fn push(&mut self, location: impl Into<String>, message: impl Into<String>) {
        self.problems.push(Problem::new(location, message));
    }

    pub(crate) fn extend(&mut self, problems: impl IntoIterator<Item = Problem>) {
        self.problems.extend(problems);
    }

    pub(crate) fn is_empty(&self) -> bool {
        self.problems.is_empty()
    }

    /// Drops the problems for which `keep` is false.
    pub(crate) fn retain(&mut self, keep: impl FnMut(&Problem) -> bool) {
        self.problems.retain(keep);
    }

    /// The problems sorted into file order (stable).
    pub(crate) fn into_sorted(mut self) -> Vec<Problem> {
        self.problems.sort_by_key(|p| order_key(&p.location));
        self.problems
    }
}

/// Sort key of a location: its section, then the element index.
fn order_key(location: &str) -> (u8, usize) {
    const SECTIONS: [&str; 6] = ["format", "name", "robots", "targets", "obstacles", "settings"];
    let head_len = location.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).unwrap_or(location.len());
    let head = &location[..head_len];
    let section = SECTIONS.iter().position(|s| *s == head).map_or(SECTIONS.len() as u8, |i| i as u8);
    let index = location[head_len..].strip_prefix('[').and_then(|rest| rest.split(']').next()).and_then(|n| n.parse().ok()).unwrap_or(0);
    (section, index)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_problem_on_one_line_many_listed() {
        let one = CellError::Invalid { path: "a.cell.json".into(), problems: vec![Problem::new("settings.alpha", "negative")] };
        assert_eq!(one.to_string(), "a.cell.json: settings.alpha: negative");
        let two = CellError::Invalid { path: "a.cell.json".into(), problems: vec![Problem::new("settings.alpha", "negative"), Problem::new("targets[0] (id \"W\").id", "dup")] };
        assert_eq!(two.to_string(), "a.cell.json: 2 problems:\n  settings.alpha: negative\n  targets[0] (id \"W\").id: dup");
    }

    #[test]
    fn report_sorts_by_section_and_index() {
        let mut r = Report::default();
        r.push("settings.seconds", "s");
        r.push("targets[10] (id \"a\").xyz[0]", "t10");
        r.push("targets[2] (id \"b\").id", "t2");
        r.push("robots[1] (name \"R2\").model", "r1");
        r.push("format", "f");
        let order: Vec<_> = r.into_sorted().into_iter().map(|p| p.message).collect();
        assert_eq!(order, ["f", "r1", "t2", "t10", "s"]);
    }

    #[test]
    fn data_error_shows_field_and_position() {
        let e = CellError::Data { path: "c.json".into(), field: "targets[3].xyz[1]".into(), message: "invalid type".into(), line: 12, column: 30 };
        assert_eq!(e.to_string(), "c.json: targets[3].xyz[1]: invalid type at line 12 column 30");
    }
}
