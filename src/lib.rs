//! takt: multi-robot cell planning — task sequencing, IK configuration choice and
//! collision-free paths for cycle-time optimisation (after Touzani et al., RA-L 2021).
//!
//! Layers, lowest first: [`geom`] → [`robot`] → [`cell`] → (solver, renderer, exports)
//! → [`cli`]. A lower layer never uses a higher one.
#![warn(missing_docs)]

pub mod app;
mod atomic;
pub mod bench;
pub mod cell;
pub mod check;
pub mod cli;
pub mod collide;
pub mod export;
mod fast_hash;
mod fixed_array;
pub mod fuzzing;
pub mod geom;
pub mod motion;
pub mod record;
pub mod render;
pub mod robot;
pub mod solution;
pub mod solve;
pub mod timeline;
