//! Benchmark instances for the sequencing solver: readers for the public TSP-family
//! libraries and their conversion into [`crate::solve::Instance`].
//!
//! - [`tsplib`]: TSPLIB files (`TYPE : TSP` / `GTSP`, the coordinate types `EUC_2D`,
//!   `CEIL_2D`, `GEO`, `ATT` and `EXPLICIT` matrices in every row/column layout), GLKH's
//!   `GTSP_SETS` / `GTSP_SET_SECTION` extension, He & Hao's Set-I mTSP text files
//!   (line 1 = `name TYPE m`, then `id x y`), TSPLIB `.tour` files, and the TSPLIB
//!   distance functions.
//! - [`instances`]: an mTSP (depot = city 1, real Euclidean distances, as mTSPLib and
//!   Set-I are scored) or a GTSP (one closed tour, TSPLIB-rounded distances) as a
//!   solver instance, and the solver's plan back as 1-based tours with their lengths.
//!
//! `takt bench mtsp` and `takt bench gtsp` are built on these; the data sets live in
//! `../shared/bench/` (see its `SOURCES.md`).

pub mod instances;
pub mod topp;
pub mod tsplib;

pub use instances::{gtsp, gtsp_outcome, instance_name, mtsp, mtsp_outcome, tours_one_based, EuclideanCost, GtspOutcome, MatrixCost, MtspOutcome};
pub use tsplib::{read, read_tour, BenchFile, EdgeWeightFormat, EdgeWeightType, ProblemType, ReadError, ReadErrorKind};

#[cfg(test)]
mod tests;
