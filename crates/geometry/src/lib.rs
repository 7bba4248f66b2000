//! Shapes, ray intersection and the BVH: everything that answers ray queries for a scene.
//!
//! ```text
//! AttributeBegin
//!     ReverseOrientation                       # normals (and one-sided emission) flip
//!     Shape "sphere" "float radius" [ 0.5 ] "float zmax" [ 0.25 ]
//! AttributeEnd
//! ObjectBegin "tile"  Shape "trianglemesh" ... ObjectEnd
//! ObjectInstance "tile"                        # prototypes get one BVH, instances point at it
//! ```
//! [`Geometry::from_scene`] turns the shapes of a `cherenkov_scene::Scene` into triangles (watertight
//! intersection) and analytic shapes (sphere, disk, cylinder), builds a binned-SAH BVH per object
//! prototype and one over the world's primitives and instances, and answers closest-hit and
//! occlusion queries plus the area-light sampling queries the integrators need.
//!
//! Orientation of `SurfaceHit::ng` follows pbrt-v4: a triangle's normal is
//! `normalize((p0 - p2) x (p1 - p2))` of its world-space vertices, an analytic shape's is its outward
//! (disk: +z) object-space normal mapped by the transform; either is negated when `ReverseOrientation`
//! XOR the transform swaps handedness. A mesh with vertex normals then turns `ng` to the side of the
//! interpolated normal (pbrt-v4 `SetShadingGeometry(.., true)`), the vertex normals themselves being
//! negated under `ReverseOrientation`. As in pbrt, a mirrored analytic shape thus faces inward.

// Comparisons written `!(x > 0.0)` are deliberate: they are also true for NaN, which must be rejected.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod aabb;
mod affine;
mod bvh;
mod error;
mod geometry;
mod primset;
mod sampling;
mod scene_build;
mod shapes;
mod traversal_ray;

pub use error::GeometryError;
pub use geometry::{Geometry, PrimitiveList};
pub use sampling::{AreaSample, DirectionalSample};
