//! cherenkov's renderer: builds a scene description into geometry, materials, lights and a camera,
//! and runs the integrators over it.
