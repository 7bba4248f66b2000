//! cherenkov's renderer: builds a scene description into geometry, materials, lights and a camera,
//! and runs the integrators over it.
//!
//! Data flows one way: [`scene::RenderScene::build`] turns a `cherenkov_scene::Scene` into what the
//! integrators query; [`render::render_path`] fills a `cherenkov_film::Film`; the caller writes images.

pub mod cherenkov;
pub mod color;
pub mod distribution;
pub mod integrator;
pub mod light;
pub mod medium;
pub mod partial;
pub mod render;
pub mod sampler;
pub mod scene;
pub mod settings;
pub mod transient;
