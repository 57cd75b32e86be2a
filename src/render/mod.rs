//! The 3D renderer on wgpu, shared by the app's viewport and headless PNG snapshots.
//!
//! - [`scene`] turns a cell, a solution and a roadmap into drawable lists on the CPU
//!   ([`build_scene`]); [`camera`] is the orbit camera with standard views and picking
//!   rays; [`palette`] the colours used everywhere (robot `i` has one colour in the
//!   view, the tables and the plots).
//! - [`gpu`] holds one pipeline per primitive kind (lit meshes, transparent meshes,
//!   lines, points; WGSL in `shaders/`), uploads only the layers whose content changed,
//!   renders into an offscreen [`RenderTarget`] (MSAA where supported, depth) and can
//!   [`Blit`] the result into another pass — the app does that inside an egui paint
//!   callback. It takes a device, a queue, a target format and a scene; nothing of egui.
//! - [`headless`] opens a device without a window and writes PNGs.

pub mod camera;
pub mod gpu;
pub mod headless;
pub mod palette;
pub mod primitives;
pub mod scene;

pub use camera::{Bounds, OrbitCamera, ViewPreset};
pub use gpu::{Blit, RenderTarget, Renderer};
pub use scene::{add_floor, build_scene, floor_scene, Layers, Progress, RoadmapView, Scene, SceneInput, Selection};
