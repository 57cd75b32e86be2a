//! Target lists from CSV: one target per line, `id,x,y,z,w,p,r[,process_time]`
//! (mm, degrees, seconds).
//!
//! - An optional header row: the first row whose `x` field is not a number and whose
//!   fields are the column names (any case), e.g. `id,x,y,z,w,p,r,process_time`.
//! - `#` starts a comment (a whole line or the rest of one); blank lines are skipped;
//!   whitespace around fields is ignored; a field may be quoted (`"W 1"`, `""` for a
//!   quote inside), and a quoted `#` or `,` is part of the field.
//! - Every bad line is reported, with its line number and column name:
//!   `targets.csv: line 7, column "y": "abc" is not a number`; so are ids given twice.
//!
//! Add the result to a cell with [`super::Cell::add_targets`].

use super::error::{CellError, Problem};
use super::Target;
use crate::geom::Pose;
use std::collections::HashMap;
use std::path::Path;

/// The column names, in order; the last one is optional.
pub const COLUMNS: [&str; 8] = ["id", "x", "y", "z", "w", "p", "r", "process_time"];

/// Reads a CSV target file (see the module docs).
pub fn read_targets(path: &Path) -> Result<Vec<Target>, CellError> {
    let text = std::fs::read_to_string(path).map_err(|source| CellError::Read { path: path.to_path_buf(), source })?;
    import_targets(&text, path)
}

/// Parses CSV target text; `origin` names it in messages. Either every line is good
/// and all targets come back, or every problem is reported.
pub fn import_targets(text: &str, origin: &Path) -> Result<Vec<Target>, CellError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut problems = Vec::new();
    let mut targets = Vec::new();
    let mut first_line_of: HashMap<String, usize> = HashMap::new();
    let mut seen_content = false;
    for (n, line) in text.lines().enumerate() {
        let line_no = n + 1;
        let fields = match split_fields(line) {
            Ok(Some(f)) => f,
            Ok(None) => continue,
            Err(message) => {
                problems.push(Problem::new(format!("line {line_no}"), message));
                continue;
            }
        };
        let first_row = !seen_content;
        seen_content = true;
        if first_row && is_header(&fields) {
            continue;
        }
        match parse_row(&fields, line_no, first_row, &mut problems) {
            Some(target) => {
                if let Some(&first) = first_line_of.get(&target.id) {
                    problems.push(Problem::new(at(line_no, "id"), format!("duplicate id {:?}, also on line {first}", target.id)));
                } else {
                    first_line_of.insert(target.id.clone(), line_no);
                    targets.push(target);
                }
            }
            None => continue,
        }
    }
    if problems.is_empty() {
        Ok(targets)
    } else {
        Err(CellError::Invalid { path: origin.to_path_buf(), problems })
    }
}

/// `line 7, column "y"`.
fn at(line_no: usize, column: &str) -> String {
    format!("line {line_no}, column {column:?}")
}

/// A header row: 7 or 8 fields naming the columns in order, any case, `x` not a number.
fn is_header(fields: &[Field]) -> bool {
    (fields.len() == 7 || fields.len() == 8) && fields[1].text.parse::<f64>().is_err() && fields.iter().zip(COLUMNS).all(|(f, name)| f.text.eq_ignore_ascii_case(name))
}

/// One data row; problems are pushed and `None` returned when it is bad.
fn parse_row(fields: &[Field], line_no: usize, first_row: bool, problems: &mut Vec<Problem>) -> Option<Target> {
    if fields.len() != 7 && fields.len() != 8 {
        problems.push(Problem::new(format!("line {line_no}"), format!("expected 7 or 8 fields (id,x,y,z,w,p,r[,process_time]), found {}", fields.len())));
        return None;
    }
    let before = problems.len();
    let id = fields[0].text.clone();
    if id.trim().is_empty() {
        problems.push(Problem::new(at(line_no, "id"), "empty id"));
    }
    let mut numbers = [0.0f64; 7];
    for (k, field) in fields.iter().enumerate().skip(1) {
        let column = COLUMNS[k];
        let s = field.text.as_str();
        match s.parse::<f64>() {
            _ if s.is_empty() => problems.push(Problem::new(at(line_no, column), "empty (a number is needed)")),
            Ok(v) if !v.is_finite() => problems.push(Problem::new(at(line_no, column), format!("{s:?} is not a finite number"))),
            Ok(v) if column == "process_time" && v < 0.0 => problems.push(Problem::new(at(line_no, column), format!("must not be negative (found {s})"))),
            Ok(v) => numbers[k - 1] = v,
            Err(_) => {
                let hint = if first_row && k == 1 { " (a header row must read id,x,y,z,w,p,r or id,x,y,z,w,p,r,process_time)" } else { "" };
                problems.push(Problem::new(at(line_no, column), format!("{s:?} is not a number{hint}")));
            }
        }
    }
    if problems.len() > before {
        return None;
    }
    let [x, y, z, w, p, r, process_time] = numbers;
    let mut target = Target::new(id, Pose::from_xyz_wpr([x, y, z], [w, p, r]));
    target.process_time = process_time;
    Some(target)
}

/// A field's text, trimmed unless it was quoted.
#[derive(Debug, PartialEq)]
struct Field {
    text: String,
}

/// Splits a line into fields, dropping a `#` comment; `None` for a blank or comment line.
fn split_fields(line: &str) -> Result<Option<Vec<Field>>, String> {
    let mut fields = Vec::new();
    let mut current = String::new();
    let mut quoted = false; // the current field was quoted
    let mut in_quotes = false;
    let mut chars = line.chars().peekable();
    let finish = |current: &mut String, quoted: &mut bool, fields: &mut Vec<Field>| {
        let text = if *quoted { std::mem::take(current) } else { std::mem::take(current).trim().to_string() };
        fields.push(Field { text });
        *quoted = false;
    };
    while let Some(c) = chars.next() {
        if in_quotes {
            if c == '"' {
                if chars.peek() == Some(&'"') {
                    chars.next();
                    current.push('"');
                } else {
                    in_quotes = false;
                }
            } else {
                current.push(c);
            }
            continue;
        }
        match c {
            '#' => break,
            ',' => finish(&mut current, &mut quoted, &mut fields),
            '"' if !quoted && current.trim().is_empty() => {
                current.clear();
                quoted = true;
                in_quotes = true;
            }
            c if quoted && !c.is_whitespace() => return Err(format!("unexpected {c:?} after a closing quote")),
            _ if quoted => {} // whitespace after a closing quote
            c => current.push(c),
        }
    }
    if in_quotes {
        return Err("a quote is not closed".into());
    }
    let blank = fields.is_empty() && !quoted && current.trim().is_empty();
    if blank {
        return Ok(None);
    }
    finish(&mut current, &mut quoted, &mut fields);
    Ok(Some(fields))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn texts(line: &str) -> Option<Vec<String>> {
        split_fields(line).unwrap().map(|f| f.into_iter().map(|f| f.text).collect())
    }

    #[test]
    fn splitting() {
        assert_eq!(texts("  a , 1,2 # note"), Some(vec!["a".into(), "1".into(), "2".into()]));
        assert_eq!(texts("# only a comment"), None);
        assert_eq!(texts("   "), None);
        assert_eq!(texts(r#""W, #1" , "say ""hi""",3"#), Some(vec!["W, #1".into(), "say \"hi\"".into(), "3".into()]));
        assert_eq!(texts("a,,b"), Some(vec!["a".into(), "".into(), "b".into()]));
        assert!(split_fields(r#""open"#).is_err());
        assert!(split_fields(r#""a"b,1"#).is_err());
    }

    #[test]
    fn header_comments_and_values() {
        let text = "\u{feff}# weld spots\nID, X, Y, Z, W, P, R, Process_Time\n\nW1, 1200, -400, 1100, 180, 0, 0, 0.5 # first\nW2,0,0,0,0,0,90\n";
        let t = import_targets(text, Path::new("t.csv")).unwrap();
        assert_eq!(t.len(), 2);
        assert_eq!(t[0].id, "W1");
        assert_eq!(t[0].pose, Pose::from_xyz_wpr([1200.0, -400.0, 1100.0], [180.0, 0.0, 0.0]));
        assert_eq!(t[0].process_time, 0.5);
        assert_eq!(t[1].process_time, 0.0);
    }

    #[test]
    fn every_bad_line_is_reported() {
        let text = "id,x,y,z,w,p,r\nA,1,abc,3,0,0,0\nB,1,2\nC,1,2,3,0,0,nan,-1\nA,1,2,3,0,0,0\n,1,2,3,4,5,6\nD,1,2,3,0,0,0\nD,1,2,3,0,0,0\n";
        let err = import_targets(text, Path::new("targets.csv")).unwrap_err();
        let lines: Vec<String> = err.problems().iter().map(|p| p.to_string()).collect();
        assert_eq!(
            lines,
            [
                "line 2, column \"y\": \"abc\" is not a number",
                "line 3: expected 7 or 8 fields (id,x,y,z,w,p,r[,process_time]), found 3",
                "line 4, column \"r\": \"nan\" is not a finite number",
                "line 4, column \"process_time\": must not be negative (found -1)",
                "line 6, column \"id\": empty id",
                "line 8, column \"id\": duplicate id \"D\", also on line 7",
            ]
        );
        assert!(err.to_string().starts_with("targets.csv: 6 problems:"));
    }

    #[test]
    fn a_first_row_that_is_not_a_header_says_so() {
        let err = import_targets("name,xx,y,z,w,p,r\n", Path::new("t.csv")).unwrap_err();
        assert!(err.to_string().contains("a header row must read"), "{err}");
    }
}
