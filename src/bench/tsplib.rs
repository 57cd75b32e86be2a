//! Readers for TSPLIB files (`TYPE : TSP` and the GLKH `TYPE : GTSP` extension with
//! `GTSP_SETS` / `GTSP_SET_SECTION`), for He & Hao's Set-I mTSP text files, and for
//! TSPLIB `.tour` files; plus the TSPLIB distance functions.
//!
//! Distances follow the TSPLIB 95 documentation and its FAQ: `EUC_2D` rounds to the
//! nearest integer, `CEIL_2D` rounds up, `ATT` is the pseudo-Euclidean distance and
//! `GEO` the great-circle distance with `PI = 3.141592`, coordinates in `DDD.MM`
//! (degrees, minutes; the degrees are the integer part, truncated as in the FAQ) and
//! the earth radius 6378.388 km. [`euclidean`] is the real (unrounded) distance the
//! mTSP benchmarks use.
//!
//! Every error names the file, the line where known, and what is wrong ([`ReadError`]).

use std::path::{Path, PathBuf};

/// A reader error: the file, the line (1-based, where one applies) and what is wrong.
#[derive(Debug, thiserror::Error)]
#[error("{}: {kind}", locate(.path, *.line))]
pub struct ReadError {
    /// The file read.
    pub path: PathBuf,
    /// The 1-based line the problem is on, when it is on one.
    pub line: Option<usize>,
    /// What is wrong.
    pub kind: ReadErrorKind,
}

fn locate(path: &Path, line: Option<usize>) -> String {
    match line {
        Some(l) => format!("{}:{l}", path.display()),
        None => path.display().to_string(),
    }
}

/// What is wrong with a benchmark file.
#[derive(Debug, thiserror::Error)]
pub enum ReadErrorKind {
    /// The file could not be read.
    #[error("cannot read the file: {0}")]
    Io(std::io::Error),
    /// The file holds nothing but blank lines.
    #[error("the file is empty")]
    Empty,
    /// A keyword the data needs is not there.
    #[error("no {0} keyword")]
    MissingKeyword(&'static str),
    /// A data section the problem needs is not there.
    #[error("no {0}")]
    MissingSection(&'static str),
    /// A keyword or section appears twice.
    #[error("{0} appears twice")]
    Duplicate(String),
    /// A line that is no keyword or section this reader knows.
    #[error("unknown keyword or section \"{0}\"")]
    UnknownKeyword(String),
    /// A value this reader does not support.
    #[error("unsupported {what} \"{value}\" (supported: {supported})")]
    Unsupported {
        /// The keyword or setting (`EDGE_WEIGHT_TYPE`, …).
        what: &'static str,
        /// The value found.
        value: String,
        /// The values that are supported.
        supported: &'static str,
    },
    /// A value that should be a (finite / integer) number is not.
    #[error("{what}: \"{token}\" is not {expected}")]
    NotANumber {
        /// Which value (`x coordinate of node 7`, `DIMENSION`, …).
        what: String,
        /// The text found.
        token: String,
        /// What it should have been (`a number`, `an integer`, …).
        expected: &'static str,
    },
    /// A section holds fewer entries than the header announces.
    #[error("{what}: expected {expected}, found {found}")]
    Count {
        /// What is counted.
        what: String,
        /// How many the header announces.
        expected: usize,
        /// How many there are.
        found: usize,
    },
    /// More data follows a section than the header announces.
    #[error("more data than expected after {section} ({expected})")]
    TooMuchData {
        /// The section.
        section: &'static str,
        /// What the header announces.
        expected: String,
    },
    /// The file ends in the middle of something.
    #[error("the file ends inside {0}")]
    UnexpectedEnd(String),
    /// A line of a data section with the wrong number of values.
    #[error("{section}: expected `{layout}`, found {found} value(s)")]
    BadLine {
        /// The section.
        section: &'static str,
        /// The expected layout (`id x y`).
        layout: &'static str,
        /// Values on the line.
        found: usize,
    },
    /// A node id outside `1..=DIMENSION` or given twice in a coordinate section.
    #[error("{0}")]
    BadNodeId(String),
    /// A set references a node that does not exist.
    #[error("set {set} references node {node}, but the nodes are numbered 1..={dimension}")]
    UnknownNode {
        /// The set id (1-based, as in the file).
        set: usize,
        /// The node id found.
        node: i64,
        /// The number of nodes.
        dimension: usize,
    },
    /// A node that is in two sets.
    #[error("{}", if first == second { format!("node {node} is listed twice in set {first}") } else { format!("node {node} is in set {first} and in set {second}") })]
    NodeInTwoSets {
        /// The node (1-based).
        node: usize,
        /// The first set it is in (1-based).
        first: usize,
        /// The second set it is in (1-based).
        second: usize,
    },
    /// A node that is in no set.
    #[error("node {node} is in no set (every node must be in exactly one)")]
    NodeInNoSet {
        /// The node (1-based).
        node: usize,
    },
    /// A set with a wrong id, given twice, or empty.
    #[error("{0}")]
    BadSet(String),
    /// A number of salesmen that does not fit the instance.
    #[error("{salesmen} salesmen for {cities} cities (depot included): need 1 <= m <= {}", .cities.saturating_sub(1))]
    Salesmen {
        /// The number of salesmen asked for.
        salesmen: i64,
        /// The number of cities, depot included.
        cities: usize,
    },
    /// A distance matrix entry that is unusable (negative, too large, asymmetric).
    #[error("{0}")]
    BadWeight(String),
    /// The data cannot be used for what was asked (e.g. an mTSP on an explicit matrix).
    #[error("{0}")]
    Unusable(String),
}

impl ReadError {
    fn new(path: &Path, line: Option<usize>, kind: ReadErrorKind) -> Self {
        ReadError { path: path.to_path_buf(), line, kind }
    }
}

/// The problem a file states (`TYPE`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProblemType {
    /// Symmetric TSP (also mTSPLib and Set-I files).
    Tsp,
    /// Symmetric generalised TSP (GLKH's GTSPLIB format).
    Gtsp,
}

/// How distances are given (`EDGE_WEIGHT_TYPE`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EdgeWeightType {
    /// Euclidean, rounded to the nearest integer.
    Euc2d,
    /// Euclidean, rounded up.
    Ceil2d,
    /// Geographical (great circle), `DDD.MM` coordinates.
    Geo,
    /// Pseudo-Euclidean (att48, att532).
    Att,
    /// An explicit matrix in `EDGE_WEIGHT_SECTION`.
    Explicit,
}

impl EdgeWeightType {
    fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "EUC_2D" => EdgeWeightType::Euc2d,
            "CEIL_2D" => EdgeWeightType::Ceil2d,
            "GEO" => EdgeWeightType::Geo,
            "ATT" => EdgeWeightType::Att,
            "EXPLICIT" => EdgeWeightType::Explicit,
            _ => return None,
        })
    }

    /// The TSPLIB name.
    pub fn name(self) -> &'static str {
        match self {
            EdgeWeightType::Euc2d => "EUC_2D",
            EdgeWeightType::Ceil2d => "CEIL_2D",
            EdgeWeightType::Geo => "GEO",
            EdgeWeightType::Att => "ATT",
            EdgeWeightType::Explicit => "EXPLICIT",
        }
    }
}

/// How an explicit matrix is laid out (`EDGE_WEIGHT_FORMAT`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EdgeWeightFormat {
    /// Distances come from a function of the coordinates.
    Function,
    /// All `n²` entries, row by row.
    FullMatrix,
    /// Upper triangle without diagonal, row by row.
    UpperRow,
    /// Lower triangle without diagonal, row by row.
    LowerRow,
    /// Upper triangle with diagonal, row by row.
    UpperDiagRow,
    /// Lower triangle with diagonal, row by row.
    LowerDiagRow,
    /// Upper triangle without diagonal, column by column.
    UpperCol,
    /// Lower triangle without diagonal, column by column.
    LowerCol,
    /// Upper triangle with diagonal, column by column.
    UpperDiagCol,
    /// Lower triangle with diagonal, column by column.
    LowerDiagCol,
}

impl EdgeWeightFormat {
    fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "FUNCTION" => EdgeWeightFormat::Function,
            "FULL_MATRIX" => EdgeWeightFormat::FullMatrix,
            "UPPER_ROW" => EdgeWeightFormat::UpperRow,
            "LOWER_ROW" => EdgeWeightFormat::LowerRow,
            "UPPER_DIAG_ROW" => EdgeWeightFormat::UpperDiagRow,
            "LOWER_DIAG_ROW" => EdgeWeightFormat::LowerDiagRow,
            "UPPER_COL" => EdgeWeightFormat::UpperCol,
            "LOWER_COL" => EdgeWeightFormat::LowerCol,
            "UPPER_DIAG_COL" => EdgeWeightFormat::UpperDiagCol,
            "LOWER_DIAG_COL" => EdgeWeightFormat::LowerDiagCol,
            _ => return None,
        })
    }

    /// The TSPLIB name.
    pub fn name(self) -> &'static str {
        match self {
            EdgeWeightFormat::Function => "FUNCTION",
            EdgeWeightFormat::FullMatrix => "FULL_MATRIX",
            EdgeWeightFormat::UpperRow => "UPPER_ROW",
            EdgeWeightFormat::LowerRow => "LOWER_ROW",
            EdgeWeightFormat::UpperDiagRow => "UPPER_DIAG_ROW",
            EdgeWeightFormat::LowerDiagRow => "LOWER_DIAG_ROW",
            EdgeWeightFormat::UpperCol => "UPPER_COL",
            EdgeWeightFormat::LowerCol => "LOWER_COL",
            EdgeWeightFormat::UpperDiagCol => "UPPER_DIAG_COL",
            EdgeWeightFormat::LowerDiagCol => "LOWER_DIAG_COL",
        }
    }

    /// The (row, column) cells the entries fill, in file order, for `n` nodes; `None`
    /// for [`EdgeWeightFormat::Function`]. A column-wise triangle of a symmetric matrix
    /// is the row-wise opposite triangle, so `UPPER_COL` reads like `LOWER_ROW` (etc.).
    fn cells(self, n: usize) -> Option<Box<dyn Iterator<Item = (usize, usize)>>> {
        use EdgeWeightFormat::*;
        Some(match self {
            Function => return None,
            FullMatrix => Box::new((0..n).flat_map(move |i| (0..n).map(move |j| (i, j)))),
            UpperRow | LowerCol => Box::new((0..n).flat_map(move |i| (i + 1..n).map(move |j| (i, j)))),
            LowerRow | UpperCol => Box::new((0..n).flat_map(move |i| (0..i).map(move |j| (i, j)))),
            UpperDiagRow | LowerDiagCol => Box::new((0..n).flat_map(move |i| (i..n).map(move |j| (i, j)))),
            LowerDiagRow | UpperDiagCol => Box::new((0..n).flat_map(move |i| (0..=i).map(move |j| (i, j)))),
        })
    }

    /// Number of entries for `n` nodes.
    fn entries(self, n: usize) -> usize {
        use EdgeWeightFormat::*;
        match self {
            Function => 0,
            FullMatrix => n * n,
            UpperRow | LowerRow | UpperCol | LowerCol => n * n.saturating_sub(1) / 2,
            UpperDiagRow | LowerDiagRow | UpperDiagCol | LowerDiagCol => n * (n + 1) / 2,
        }
    }
}

const SUPPORTED_TYPES: &str = "EUC_2D, CEIL_2D, GEO, ATT, EXPLICIT";
const SUPPORTED_FORMATS: &str = "FUNCTION, FULL_MATRIX, UPPER_ROW, LOWER_ROW, UPPER_DIAG_ROW, LOWER_DIAG_ROW, UPPER_COL, LOWER_COL, UPPER_DIAG_COL, LOWER_DIAG_COL";

/// Largest node count for which a full distance matrix is built (1 GiB of `i32`).
pub const MAX_MATRIX_NODES: usize = 16_384;

/// The largest coordinate or edge weight accepted (magnitude).
pub const MAX_MAGNITUDE: f64 = 1e12;

/// The most nodes (and sets) a file may declare: beyond, the allocations alone would
/// exhaust the memory of a workstation before a single coordinate is read.
pub const MAX_NODES: usize = 1_000_000;

/// A benchmark file, read: a TSPLIB TSP/GTSP file or a Set-I mTSP file.
#[derive(Clone, Debug)]
pub struct BenchFile {
    /// The file it was read from (for messages).
    pub path: PathBuf,
    /// `NAME` (TSPLIB) or the first word of line 1 (Set-I).
    pub name: String,
    /// `TYPE` (Set-I files are [`ProblemType::Tsp`]).
    pub problem: ProblemType,
    /// `DIMENSION`: the number of nodes (cities).
    pub dimension: usize,
    /// `EDGE_WEIGHT_TYPE` (for Set-I files the word on line 1).
    pub edge_weight_type: EdgeWeightType,
    /// `EDGE_WEIGHT_FORMAT` ([`EdgeWeightFormat::Function`] when absent).
    pub edge_weight_format: EdgeWeightFormat,
    /// Node coordinates `[x, y]`, indexed by 0-based node (`NODE_COORD_SECTION`).
    pub coords: Option<Vec<[f64; 2]>>,
    /// The explicit matrix, `n × n` row-major, filled symmetrically from the triangle
    /// formats (`EDGE_WEIGHT_SECTION`); the diagonal is 0 unless the file gives it.
    pub weights: Option<Vec<i32>>,
    /// The sets (`GTSP_SET_SECTION`) in id order, each the 0-based nodes in file order.
    pub sets: Option<Vec<Vec<u32>>>,
    /// The number of salesmen of a Set-I file (`None` for TSPLIB files).
    pub salesmen: Option<usize>,
}

impl BenchFile {
    /// The TSPLIB distance between 0-based nodes `i` and `j` (0 when `i == j` for
    /// coordinate types; the matrix entry for `EXPLICIT`). Panics on a hand-built value
    /// with neither `weights` nor `coords` (the readers always give one).
    pub fn distance(&self, i: usize, j: usize) -> i64 {
        if let Some(w) = &self.weights {
            return w[i * self.dimension + j] as i64;
        }
        if i == j {
            return 0;
        }
        let c = self.coords.as_ref().expect("coordinates or weights are always present");
        let (a, b) = (c[i], c[j]);
        match self.edge_weight_type {
            EdgeWeightType::Euc2d => euc_2d(a, b),
            EdgeWeightType::Ceil2d => ceil_2d(a, b),
            EdgeWeightType::Geo => geo(a, b),
            EdgeWeightType::Att => att(a, b),
            EdgeWeightType::Explicit => unreachable!("explicit files always have weights"),
        }
    }

    /// The full `n × n` matrix of TSPLIB distances, row-major.
    pub fn distance_matrix(&self) -> Result<Vec<i32>, ReadError> {
        if let Some(w) = &self.weights {
            return Ok(w.clone());
        }
        let n = self.dimension;
        if n > MAX_MATRIX_NODES {
            return Err(ReadError::new(&self.path, None, ReadErrorKind::Unusable(format!("{n} nodes: a distance matrix is built for at most {MAX_MATRIX_NODES}"))));
        }
        let mut m = vec![0i32; n * n];
        for i in 0..n {
            for j in i + 1..n {
                let d = self.distance(i, j);
                let d = i32::try_from(d)
                    .map_err(|_| ReadError::new(&self.path, None, ReadErrorKind::BadWeight(format!("distance {d} between nodes {} and {} does not fit a 32-bit integer", i + 1, j + 1))))?;
                m[i * n + j] = d;
                m[j * n + i] = d;
            }
        }
        Ok(m)
    }

    /// The real (unrounded) Euclidean distance between 0-based nodes `i` and `j`.
    /// Panics when the file has no coordinates.
    pub fn euclidean(&self, i: usize, j: usize) -> f64 {
        let c = self.coords.as_ref().expect("a file with coordinates");
        euclidean(c[i], c[j])
    }
}

/// TSPLIB's `nint`: the nearest integer, halfway cases away from zero.
#[inline]
pub fn nint(x: f64) -> i64 {
    // `(int)(x + 0.5)` for the non-negative values distances are, mirrored below 0.
    if x >= 0.0 {
        (x + 0.5) as i64
    } else {
        -((0.5 - x) as i64)
    }
}

/// The real (unrounded) Euclidean distance.
#[inline]
pub fn euclidean(a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (a[0] - b[0], a[1] - b[1]);
    (dx * dx + dy * dy).sqrt()
}

/// TSPLIB `EUC_2D`: `nint(sqrt(dx² + dy²))`.
#[inline]
pub fn euc_2d(a: [f64; 2], b: [f64; 2]) -> i64 {
    nint(euclidean(a, b))
}

/// TSPLIB `CEIL_2D`: `ceil(sqrt(dx² + dy²))`.
#[inline]
pub fn ceil_2d(a: [f64; 2], b: [f64; 2]) -> i64 {
    euclidean(a, b).ceil() as i64
}

/// TSPLIB `ATT` (pseudo-Euclidean): `r = sqrt((dx² + dy²) / 10)`, `t = nint(r)`,
/// `t + 1` when `t < r`, else `t`.
#[inline]
pub fn att(a: [f64; 2], b: [f64; 2]) -> i64 {
    let (dx, dy) = (a[0] - b[0], a[1] - b[1]);
    let r = ((dx * dx + dy * dy) / 10.0).sqrt();
    let t = nint(r);
    if (t as f64) < r {
        t + 1
    } else {
        t
    }
}

/// TSPLIB's value of π for `GEO` (sic: the distances are defined with it).
#[allow(clippy::approx_constant)]
pub const GEO_PI: f64 = 3.141592;
/// TSPLIB's earth radius for `GEO`, km.
pub const GEO_RADIUS: f64 = 6378.388;

/// A `DDD.MM` coordinate (degrees, minutes) in radians, as in the TSPLIB FAQ:
/// `deg = (int) x`, `min = x - deg`, `rad = PI·(deg + 5·min/3)/180`.
#[inline]
pub fn geo_radians(x: f64) -> f64 {
    let deg = x.trunc();
    let min = x - deg;
    GEO_PI * (deg + 5.0 * min / 3.0) / 180.0
}

/// TSPLIB `GEO`: `a`, `b` are `[latitude, longitude]` in `DDD.MM`;
/// `(int)(RRR·acos(½((1+q1)q2 − (1−q1)q3)) + 1)` with `q1 = cos(Δlongitude)`,
/// `q2 = cos(Δlatitude)`, `q3 = cos(Σlatitude)`. (The acos argument is clamped to
/// [−1, 1] against round-off; the formula gives 1 for two equal points.)
#[inline]
pub fn geo(a: [f64; 2], b: [f64; 2]) -> i64 {
    let (lat_a, lon_a) = (geo_radians(a[0]), geo_radians(a[1]));
    let (lat_b, lon_b) = (geo_radians(b[0]), geo_radians(b[1]));
    let q1 = (lon_a - lon_b).cos();
    let q2 = (lat_a - lat_b).cos();
    let q3 = (lat_a + lat_b).cos();
    let c = (0.5 * ((1.0 + q1) * q2 - (1.0 - q1) * q3)).clamp(-1.0, 1.0);
    (GEO_RADIUS * c.acos() + 1.0) as i64
}

/// Reads a benchmark file: TSPLIB (`KEY : value` header) or Set-I (line 1 =
/// `name TYPE m`), told apart by the first non-blank line.
pub fn read(path: &Path) -> Result<BenchFile, ReadError> {
    let text = std::fs::read_to_string(path).map_err(|e| ReadError::new(path, None, ReadErrorKind::Io(e)))?;
    parse(path, &text)
}

/// Parses the text of a benchmark file; `path` only names it in errors.
pub fn parse(path: &Path, text: &str) -> Result<BenchFile, ReadError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let lines: Vec<&str> = text.lines().collect();
    let Some(first) = lines.iter().position(|l| !l.trim().is_empty()) else {
        return Err(ReadError::new(path, None, ReadErrorKind::Empty));
    };
    if is_set_i_header(lines[first]) {
        parse_set_i(path, &lines, first)
    } else {
        Parser { path, lines: &lines, next: 0 }.tsplib(first)
    }
}

/// Line 1 of a Set-I file: three words, the last an integer, no `:`.
fn is_set_i_header(line: &str) -> bool {
    let t: Vec<&str> = line.split_whitespace().collect();
    !line.contains(':') && t.len() == 3 && t[2].parse::<i64>().is_ok() && t[1].parse::<f64>().is_err()
}

/// Parses a number token as a finite `f64`.
fn number(path: &Path, line: usize, token: &str, what: impl FnOnce() -> String) -> Result<f64, ReadError> {
    // Bounded so that sums of distances over a million nodes stay finite.
    match token.parse::<f64>() {
        Ok(v) if v.is_finite() && v.abs() <= MAX_MAGNITUDE => Ok(v),
        _ => Err(ReadError::new(path, Some(line), ReadErrorKind::NotANumber { what: what(), token: token.to_string(), expected: "a finite number of magnitude at most 1e12" })),
    }
}

/// Parses an integer token.
fn integer(path: &Path, line: usize, token: &str, what: impl FnOnce() -> String) -> Result<i64, ReadError> {
    token.parse::<i64>().map_err(|_| ReadError::new(path, Some(line), ReadErrorKind::NotANumber { what: what(), token: token.to_string(), expected: "an integer" }))
}

/// A token that starts a keyword line rather than data (upper-case word).
fn is_keyword(token: &str) -> bool {
    token.starts_with(|c: char| c.is_ascii_uppercase()) && token.chars().all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_' || c == ':')
}

/// Places `(id, [x, y])` entries by id, checking `1..=n`, each once.
fn place_coords(path: &Path, entries: &[(usize, i64, [f64; 2])], n: usize, section: &str) -> Result<Vec<[f64; 2]>, ReadError> {
    let mut coords = vec![[f64::NAN; 2]; n];
    let mut seen = vec![0usize; n];
    for &(line, id, xy) in entries {
        if id < 1 || id as u64 > n as u64 {
            return Err(ReadError::new(path, Some(line), ReadErrorKind::BadNodeId(format!("{section}: node id {id} outside 1..={n}"))));
        }
        let k = (id - 1) as usize;
        if seen[k] != 0 {
            return Err(ReadError::new(path, Some(line), ReadErrorKind::BadNodeId(format!("{section}: node {id} given twice (first on line {})", seen[k]))));
        }
        seen[k] = line;
        coords[k] = xy;
    }
    Ok(coords)
}

/// Reads `id x y` from one data line.
fn coord_line(path: &Path, line: usize, text: &str, section: &'static str) -> Result<(i64, [f64; 2]), ReadError> {
    let t: Vec<&str> = text.split_whitespace().collect();
    if t.len() != 3 {
        return Err(ReadError::new(path, Some(line), ReadErrorKind::BadLine { section, layout: "id x y", found: t.len() }));
    }
    let id = integer(path, line, t[0], || format!("{section}: node id"))?;
    let x = number(path, line, t[1], || format!("x coordinate of node {id}"))?;
    let y = number(path, line, t[2], || format!("y coordinate of node {id}"))?;
    Ok((id, [x, y]))
}

fn parse_set_i(path: &Path, lines: &[&str], first: usize) -> Result<BenchFile, ReadError> {
    let header_line = first + 1;
    let h: Vec<&str> = lines[first].split_whitespace().collect();
    let name = h[0].to_string();
    let edge_weight_type = match EdgeWeightType::parse(&h[1].to_ascii_uppercase()) {
        Some(t @ (EdgeWeightType::Euc2d | EdgeWeightType::Ceil2d | EdgeWeightType::Att)) => t,
        _ => {
            return Err(ReadError::new(
                path,
                Some(header_line),
                ReadErrorKind::Unsupported { what: "Set-I distance type", value: h[1].to_string(), supported: "EUC_2D, CEIL_2D, ATT (all read as real Euclidean for the mTSP)" },
            ))
        }
    };
    let m = integer(path, header_line, h[2], || "number of salesmen on line 1".to_string())?;
    let mut entries = Vec::new();
    for (k, l) in lines.iter().enumerate().skip(first + 1) {
        if l.trim().is_empty() {
            continue;
        }
        if l.trim() == "EOF" {
            break;
        }
        let (id, xy) = coord_line(path, k + 1, l, "Set-I node line")?;
        entries.push((k + 1, id, xy));
    }
    let n = entries.len();
    if n < 2 {
        return Err(ReadError::new(path, None, ReadErrorKind::Count { what: "cities (depot included)".into(), expected: 2, found: n }));
    }
    if m < 1 || m as u64 > (n - 1) as u64 {
        return Err(ReadError::new(path, Some(header_line), ReadErrorKind::Salesmen { salesmen: m, cities: n }));
    }
    let coords = place_coords(path, &entries, n, "Set-I")?;
    Ok(BenchFile {
        path: path.to_path_buf(),
        name,
        problem: ProblemType::Tsp,
        dimension: n,
        edge_weight_type,
        edge_weight_format: EdgeWeightFormat::Function,
        coords: Some(coords),
        weights: None,
        sets: None,
        salesmen: Some(m as usize),
    })
}

/// Line-and-token cursor over a TSPLIB file.
struct Parser<'a> {
    path: &'a Path,
    lines: &'a [&'a str],
    /// Index of the next unread line.
    next: usize,
}

/// A token stream over the lines, for sections whose entries wrap across lines.
struct Tokens<'a, 'p> {
    p: &'p mut Parser<'a>,
    current: std::str::SplitWhitespace<'a>,
    line: usize,
}

impl<'a> Tokens<'a, '_> {
    /// The next token and its 1-based line, or `None` at the end of the file.
    fn next(&mut self) -> Option<(usize, &'a str)> {
        loop {
            if let Some(t) = self.current.next() {
                return Some((self.line, t));
            }
            if self.p.next >= self.p.lines.len() {
                return None;
            }
            self.line = self.p.next + 1;
            self.current = self.p.lines[self.p.next].split_whitespace();
            self.p.next += 1;
        }
    }

    /// Errors when tokens are left on the line the section ended on.
    fn finish(mut self, section: &'static str, expected: String) -> Result<(), ReadError> {
        match self.current.next() {
            Some(_) => Err(ReadError::new(self.p.path, Some(self.line), ReadErrorKind::TooMuchData { section, expected })),
            None => Ok(()),
        }
    }
}

impl<'a> Parser<'a> {
    fn err(&self, line: usize, kind: ReadErrorKind) -> ReadError {
        ReadError::new(self.path, Some(line), kind)
    }

    fn tokens(&mut self) -> Tokens<'a, '_> {
        Tokens { p: self, current: "".split_whitespace(), line: 0 }
    }

    /// The next non-blank line and its 1-based number.
    fn data_line(&mut self) -> Option<(usize, &'a str)> {
        while self.next < self.lines.len() {
            let l = self.lines[self.next];
            self.next += 1;
            if !l.trim().is_empty() {
                return Some((self.next, l));
            }
        }
        None
    }
    /// NODE_COORD_SECTION or DISPLAY_DATA_SECTION: `n` lines `id x y`, placed by id.
    fn coordinate_section(&mut self, section: &'static str, n: usize) -> Result<Vec<[f64; 2]>, ReadError> {
        let mut entries = Vec::with_capacity(n);
        while entries.len() < n {
            let Some((l, t)) = self.data_line() else {
                return Err(ReadError::new(self.path, None, ReadErrorKind::Count { what: format!("{section} nodes (DIMENSION)"), expected: n, found: entries.len() }));
            };
            if t.split_whitespace().next().is_some_and(is_keyword) {
                return Err(self.err(l, ReadErrorKind::Count { what: format!("{section} nodes (DIMENSION)"), expected: n, found: entries.len() }));
            }
            let (id, xy) = coord_line(self.path, l, t, section)?;
            entries.push((l, id, xy));
        }
        place_coords(self.path, &entries, n, section)
    }

    /// EDGE_WEIGHT_SECTION in `format` for `n` nodes (the section's keyword on line
    /// `line`): the full symmetric matrix, row-major.
    fn edge_weight_section(&mut self, line: usize, n: usize, format: EdgeWeightFormat) -> Result<Vec<i32>, ReadError> {
        let cells = format.cells(n).ok_or_else(|| self.err(line, ReadErrorKind::Unusable("EDGE_WEIGHT_SECTION with EDGE_WEIGHT_FORMAT FUNCTION".into())))?;
        if n > MAX_MATRIX_NODES {
            return Err(self.err(line, ReadErrorKind::Unusable(format!("DIMENSION {n}: an explicit matrix is read for at most {MAX_MATRIX_NODES} nodes"))));
        }
        let expected = format.entries(n);
        let path = self.path;
        let mut w = vec![0i32; n * n];
        let mut toks = self.tokens();
        for (k, (i, j)) in cells.enumerate() {
            let what = || format!("EDGE_WEIGHT_SECTION ({} for DIMENSION {n}) entries", format.name());
            let Some((l, t)) = toks.next() else {
                return Err(ReadError::new(path, None, ReadErrorKind::Count { what: what(), expected, found: k }));
            };
            if is_keyword(t) {
                return Err(ReadError::new(path, Some(l), ReadErrorKind::Count { what: what(), expected, found: k }));
            }
            let v = number(path, l, t, || format!("edge weight ({}, {})", i + 1, j + 1))?;
            if v.fract() != 0.0 || v < 0.0 || v > i32::MAX as f64 {
                return Err(ReadError::new(path, Some(l), ReadErrorKind::BadWeight(format!("edge weight ({}, {}) = {t}: must be an integer in 0..={}", i + 1, j + 1, i32::MAX))));
            }
            let v = v as i32;
            if format == EdgeWeightFormat::FullMatrix {
                w[i * n + j] = v;
            } else {
                w[i * n + j] = v;
                w[j * n + i] = v;
            }
        }
        toks.finish("EDGE_WEIGHT_SECTION", format!("{} for DIMENSION {n} has {expected} entries", format.name()))?;
        if format == EdgeWeightFormat::FullMatrix {
            // TYPE TSP and GTSP are symmetric by definition.
            for i in 0..n {
                for j in i + 1..n {
                    if w[i * n + j] != w[j * n + i] {
                        return Err(self.err(
                            line,
                            ReadErrorKind::BadWeight(format!(
                                "FULL_MATRIX is not symmetric: ({}, {}) = {} but ({}, {}) = {} (asymmetric instances are not supported)",
                                i + 1,
                                j + 1,
                                w[i * n + j],
                                j + 1,
                                i + 1,
                                w[j * n + i]
                            )),
                        ));
                    }
                }
            }
        }
        Ok(w)
    }

    fn tsplib(mut self, first: usize) -> Result<BenchFile, ReadError> {
        let path = self.path;
        let mut name: Option<String> = None;
        let mut problem: Option<ProblemType> = None;
        let mut dimension: Option<usize> = None;
        let mut n_sets: Option<usize> = None;
        let mut ewt: Option<(usize, EdgeWeightType)> = None;
        let mut ewf: Option<EdgeWeightFormat> = None;
        let mut coords: Option<Vec<[f64; 2]>> = None;
        let mut weights: Option<Vec<i32>> = None;
        let mut sets: Option<Vec<Vec<u32>>> = None;
        let mut display = false;
        // The section that ended last, and what its header announced (for "too much data").
        let mut last_section: Option<(&'static str, String)> = None;

        while let Some((line, text)) = self.data_line() {
            let trimmed = text.trim();
            let (key, value) = match trimmed.split_once(':') {
                Some((k, v)) => (k.trim(), v.trim()),
                None => match trimmed.split_once(char::is_whitespace) {
                    Some((k, v)) => (k, v.trim()),
                    None => (trimmed, ""),
                },
            };
            let key_upper = key.to_ascii_uppercase();
            let need_dim = |dim: Option<usize>, section: &'static str| -> Result<usize, ReadError> {
                dim.ok_or_else(|| {
                    ReadError::new(
                        path,
                        Some(line),
                        ReadErrorKind::MissingKeyword(match section {
                            "NODE_COORD_SECTION" => "DIMENSION (before NODE_COORD_SECTION)",
                            "EDGE_WEIGHT_SECTION" => "DIMENSION (before EDGE_WEIGHT_SECTION)",
                            "DISPLAY_DATA_SECTION" => "DIMENSION (before DISPLAY_DATA_SECTION)",
                            _ => "DIMENSION (before GTSP_SET_SECTION)",
                        }),
                    )
                })
            };
            match key_upper.as_str() {
                "NAME" => name = Some(value.to_string()),
                "COMMENT" => {}
                "TYPE" => {
                    if problem.is_some() {
                        return Err(self.err(line, ReadErrorKind::Duplicate("TYPE".into())));
                    }
                    let word = value.split_whitespace().next().unwrap_or("").to_ascii_uppercase();
                    problem = Some(match word.as_str() {
                        "TSP" => ProblemType::Tsp,
                        "GTSP" => ProblemType::Gtsp,
                        _ => return Err(self.err(line, ReadErrorKind::Unsupported { what: "TYPE", value: value.to_string(), supported: "TSP, GTSP" })),
                    });
                }
                "DIMENSION" => {
                    if dimension.is_some() {
                        return Err(self.err(line, ReadErrorKind::Duplicate("DIMENSION".into())));
                    }
                    let d = integer(path, line, value, || "DIMENSION".into())?;
                    if d < 1 || d as u64 > MAX_NODES as u64 {
                        return Err(self.err(line, ReadErrorKind::Unusable(format!("DIMENSION {d}: must be from 1 to {MAX_NODES}"))));
                    }
                    dimension = Some(d as usize);
                }
                "GTSP_SETS" => {
                    if n_sets.is_some() {
                        return Err(self.err(line, ReadErrorKind::Duplicate("GTSP_SETS".into())));
                    }
                    let m = integer(path, line, value, || "GTSP_SETS".into())?;
                    if m < 1 || m as u64 > MAX_NODES as u64 {
                        return Err(self.err(line, ReadErrorKind::Unusable(format!("GTSP_SETS {m}: must be from 1 to {MAX_NODES}"))));
                    }
                    n_sets = Some(m as usize);
                }
                "EDGE_WEIGHT_TYPE" => {
                    if ewt.is_some() {
                        return Err(self.err(line, ReadErrorKind::Duplicate("EDGE_WEIGHT_TYPE".into())));
                    }
                    let t = EdgeWeightType::parse(&value.to_ascii_uppercase())
                        .ok_or_else(|| self.err(line, ReadErrorKind::Unsupported { what: "EDGE_WEIGHT_TYPE", value: value.to_string(), supported: SUPPORTED_TYPES }))?;
                    ewt = Some((line, t));
                }
                "EDGE_WEIGHT_FORMAT" => {
                    if ewf.is_some() {
                        return Err(self.err(line, ReadErrorKind::Duplicate("EDGE_WEIGHT_FORMAT".into())));
                    }
                    ewf = Some(
                        EdgeWeightFormat::parse(&value.to_ascii_uppercase())
                            .ok_or_else(|| self.err(line, ReadErrorKind::Unsupported { what: "EDGE_WEIGHT_FORMAT", value: value.to_string(), supported: SUPPORTED_FORMATS }))?,
                    );
                }
                "NODE_COORD_TYPE" => {
                    if !matches!(value.to_ascii_uppercase().as_str(), "TWOD_COORDS" | "NO_COORDS") {
                        return Err(self.err(line, ReadErrorKind::Unsupported { what: "NODE_COORD_TYPE", value: value.to_string(), supported: "TWOD_COORDS, NO_COORDS" }));
                    }
                }
                "DISPLAY_DATA_TYPE" => {}
                "NODE_COORD_SECTION" | "DISPLAY_DATA_SECTION" => {
                    let section: &'static str = if key_upper == "NODE_COORD_SECTION" { "NODE_COORD_SECTION" } else { "DISPLAY_DATA_SECTION" };
                    let is_display = section == "DISPLAY_DATA_SECTION";
                    if (is_display && display) || (!is_display && coords.is_some()) {
                        return Err(self.err(line, ReadErrorKind::Duplicate(section.into())));
                    }
                    let n = need_dim(dimension, section)?;
                    let c = self.coordinate_section(section, n)?;
                    if is_display {
                        display = true;
                    } else {
                        coords = Some(c);
                    }
                    last_section = Some((section, format!("DIMENSION is {n}")));
                }
                "EDGE_WEIGHT_SECTION" => {
                    if weights.is_some() {
                        return Err(self.err(line, ReadErrorKind::Duplicate("EDGE_WEIGHT_SECTION".into())));
                    }
                    let n = need_dim(dimension, "EDGE_WEIGHT_SECTION")?;
                    let format = ewf.ok_or_else(|| self.err(line, ReadErrorKind::MissingKeyword("EDGE_WEIGHT_FORMAT (before EDGE_WEIGHT_SECTION)")))?;
                    let w = self.edge_weight_section(line, n, format)?;
                    weights = Some(w);
                    last_section = Some(("EDGE_WEIGHT_SECTION", format!("{} for DIMENSION {n} has {} entries", format.name(), format.entries(n))));
                }
                "GTSP_SET_SECTION" => {
                    if sets.is_some() {
                        return Err(self.err(line, ReadErrorKind::Duplicate("GTSP_SET_SECTION".into())));
                    }
                    let n = need_dim(dimension, "GTSP_SET_SECTION")?;
                    let m = n_sets.ok_or_else(|| self.err(line, ReadErrorKind::MissingKeyword("GTSP_SETS (before GTSP_SET_SECTION)")))?;
                    let s = read_sets(self.tokens(), n, m)?;
                    sets = Some(s);
                    last_section = Some(("GTSP_SET_SECTION", format!("GTSP_SETS is {m}")));
                }
                "EOF" => break,
                _ => {
                    if let Some((section, expected)) = &last_section {
                        if trimmed.starts_with(|c: char| c.is_ascii_digit() || c == '-' || c == '+' || c == '.') {
                            return Err(self.err(line, ReadErrorKind::TooMuchData { section, expected: expected.clone() }));
                        }
                    }
                    let mut kind = ReadErrorKind::UnknownKeyword(key.to_string());
                    if line == first + 1 {
                        kind = ReadErrorKind::Unusable(format!("neither a TSPLIB file (`KEY : value` lines) nor a Set-I file (line 1 = `name TYPE m`): line 1 is \"{}\"", trimmed));
                    }
                    return Err(self.err(line, kind));
                }
            }
        }

        let dimension = dimension.ok_or_else(|| ReadError::new(path, None, ReadErrorKind::MissingKeyword("DIMENSION")))?;
        let (ewt_line, edge_weight_type) = ewt.ok_or_else(|| ReadError::new(path, None, ReadErrorKind::MissingKeyword("EDGE_WEIGHT_TYPE")))?;
        let edge_weight_format = ewf.unwrap_or(EdgeWeightFormat::Function);
        if edge_weight_type == EdgeWeightType::Explicit {
            if edge_weight_format == EdgeWeightFormat::Function {
                return Err(ReadError::new(path, Some(ewt_line), ReadErrorKind::MissingKeyword("EDGE_WEIGHT_FORMAT (a matrix layout, for EDGE_WEIGHT_TYPE EXPLICIT)")));
            }
            if weights.is_none() {
                return Err(ReadError::new(path, None, ReadErrorKind::MissingSection("EDGE_WEIGHT_SECTION (EDGE_WEIGHT_TYPE is EXPLICIT)")));
            }
        } else {
            if coords.is_none() {
                return Err(ReadError::new(path, None, ReadErrorKind::MissingSection("NODE_COORD_SECTION")));
            }
            // A matrix given although distances come from coordinates: the coordinates win.
            weights = None;
        }
        let problem = problem.unwrap_or(if sets.is_some() { ProblemType::Gtsp } else { ProblemType::Tsp });
        if problem == ProblemType::Gtsp {
            if n_sets.is_none() {
                return Err(ReadError::new(path, None, ReadErrorKind::MissingKeyword("GTSP_SETS")));
            }
            if sets.is_none() {
                return Err(ReadError::new(path, None, ReadErrorKind::MissingSection("GTSP_SET_SECTION")));
            }
        }
        Ok(BenchFile { path: path.to_path_buf(), name: name.unwrap_or_default(), problem, dimension, edge_weight_type, edge_weight_format, coords, weights, sets, salesmen: None })
    }
}

/// Reads `m` sets (`id node… -1`) for `n` nodes and checks that they partition them.
fn read_sets(mut toks: Tokens<'_, '_>, n: usize, m: usize) -> Result<Vec<Vec<u32>>, ReadError> {
    let path = toks.p.path;
    let mut sets: Vec<Option<Vec<u32>>> = vec![None; m];
    // For each node: (set id, line) of the set that holds it.
    let mut owner: Vec<Option<usize>> = vec![None; n];
    for k in 0..m {
        let count_err = |line: Option<usize>| ReadError::new(path, line, ReadErrorKind::Count { what: "GTSP_SET_SECTION sets (GTSP_SETS)".into(), expected: m, found: k });
        let Some((line, t)) = toks.next() else { return Err(count_err(None)) };
        if is_keyword(t) {
            return Err(count_err(Some(line)));
        }
        let id = integer(path, line, t, || "GTSP_SET_SECTION: set id".into())?;
        if id < 1 || id as u64 > m as u64 {
            return Err(ReadError::new(path, Some(line), ReadErrorKind::BadSet(format!("set id {id} outside 1..={m} (GTSP_SETS)"))));
        }
        let sid = id as usize;
        if sets[sid - 1].is_some() {
            return Err(ReadError::new(path, Some(line), ReadErrorKind::BadSet(format!("set {sid} is given twice"))));
        }
        let mut nodes = Vec::new();
        loop {
            let Some((l, t)) = toks.next() else {
                return Err(ReadError::new(path, None, ReadErrorKind::UnexpectedEnd(format!("set {sid} of GTSP_SET_SECTION (no terminating -1)"))));
            };
            if is_keyword(t) {
                return Err(ReadError::new(path, Some(l), ReadErrorKind::BadSet(format!("set {sid} is not terminated by -1 before \"{t}\""))));
            }
            let v = integer(path, l, t, || format!("node id in set {sid}"))?;
            if v == -1 {
                break;
            }
            if v < 1 || v as u64 > n as u64 {
                return Err(ReadError::new(path, Some(l), ReadErrorKind::UnknownNode { set: sid, node: v, dimension: n }));
            }
            let node = (v - 1) as usize;
            if let Some(first) = owner[node] {
                return Err(ReadError::new(path, Some(l), ReadErrorKind::NodeInTwoSets { node: node + 1, first, second: sid }));
            }
            owner[node] = Some(sid);
            nodes.push(node as u32);
        }
        if nodes.is_empty() {
            return Err(ReadError::new(path, Some(line), ReadErrorKind::BadSet(format!("set {sid} is empty"))));
        }
        sets[sid - 1] = Some(nodes);
    }
    toks.finish("GTSP_SET_SECTION", format!("GTSP_SETS is {m}"))?;
    if let Some(node) = owner.iter().position(Option::is_none) {
        return Err(ReadError::new(path, None, ReadErrorKind::NodeInNoSet { node: node + 1 }));
    }
    Ok(sets.into_iter().map(|s| s.expect("all m distinct ids in 1..=m were read")).collect())
}

/// Reads a TSPLIB `.tour` file: the 1-based node ids of `TOUR_SECTION` up to `-1`.
pub fn read_tour(path: &Path) -> Result<Vec<u32>, ReadError> {
    let text = std::fs::read_to_string(path).map_err(|e| ReadError::new(path, None, ReadErrorKind::Io(e)))?;
    parse_tour(path, &text)
}

/// Parses the text of a TSPLIB `.tour` file; `path` only names it in errors.
pub fn parse_tour(path: &Path, text: &str) -> Result<Vec<u32>, ReadError> {
    let mut in_section = false;
    let mut tour = Vec::new();
    for (k, l) in text.lines().enumerate() {
        let t = l.trim();
        if !in_section {
            if t.eq_ignore_ascii_case("TOUR_SECTION") || t.to_ascii_uppercase().starts_with("TOUR_SECTION") {
                in_section = true;
            }
            continue;
        }
        for tok in t.split_whitespace() {
            let v = integer(path, k + 1, tok, || "TOUR_SECTION node id".into())?;
            if v == -1 {
                return Ok(tour);
            }
            if v < 1 || v > u32::MAX as i64 {
                return Err(ReadError::new(path, Some(k + 1), ReadErrorKind::BadNodeId(format!("TOUR_SECTION: node id {v} is not positive"))));
            }
            tour.push(v as u32);
        }
    }
    if in_section {
        Err(ReadError::new(path, None, ReadErrorKind::UnexpectedEnd("TOUR_SECTION (no terminating -1)".into())))
    } else {
        Err(ReadError::new(path, None, ReadErrorKind::MissingSection("TOUR_SECTION")))
    }
}
