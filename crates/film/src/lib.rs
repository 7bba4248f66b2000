//! Cameras, pixel filters, the film and image output.
