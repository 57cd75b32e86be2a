//! takt's integration tests, one module per file beside this one, built as one test
//! binary (`cargo test --test suite`; one module: `cargo test --test suite render::`).
//! One binary links once instead of once per file, and its tests share the cores
//! instead of each file's binary running after the last.

mod common;

mod app;
mod cell_file;
mod check;
mod cli_bench;
mod cli_bench_paper;
mod cli_cell;
mod cli_export;
mod cli_hardening;
mod cli_kinematics;
mod cli_pipeline;
mod cli_render;
mod cli_solve;
mod collide;
mod corridor;
mod export;
mod fuzz_corpus;
mod motion;
mod paper_ga;
mod plan;
mod real_mesh_clearance;
mod record;
mod render;
mod robot_fk;
mod robot_geometry;
mod robot_ik;
mod robot_urdf;
