//! The optimiser. Steps 1–2 of the paper: assign targets to robots, order every tour
//! and pick one IK configuration per target, minimising `α·Σ_k C_k + β·max_k C_k`.
//!
//! The search works on a generic min(sum-max) multiple generalised TSP
//! ([`instance::Instance`]): clusters (targets) with per-vehicle node options
//! (configurations), a depot (home) per vehicle, service times, and a node-to-node cost
//! ([`instance::NodeCost`]). A robot cell ([`problem`]), an mTSP and a GTSP benchmark
//! file all become one; the solvers in [`sequence`] never know which.

pub mod configs;
pub mod coord;
pub mod entry;
pub mod eval;
pub mod home_blocks;
pub mod instance;
pub mod output;
pub mod pipeline;
pub mod plan;
pub mod problem;
pub mod sequence;
pub mod stop;
#[cfg(test)]
pub(crate) mod testing;

pub use eval::{evaluate, Evaluation, Weights};
pub use instance::{Instance, NodeCost, NodeId, Plan, Route, Vehicle};
pub use stop::{Progress, Stop};
