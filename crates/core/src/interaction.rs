//! The record of a ray hitting a surface, handed from geometry to materials and integrators.

use crate::math::{Frame, Vec2, Vec3};

/// Marks "no material" / "no light" in [`SurfaceHit`].
pub const NONE: u32 = u32::MAX;

/// Where a ray hit a surface and what is there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceHit {
    /// Ray parameter of the hit.
    pub t: f32,
    /// World-space position.
    pub p: Vec3,
    /// Unit geometric normal: its side follows pbrt's orientation rules (winding, `ReverseOrientation`,
    /// handedness of the transform), so one-sided area lights emit towards it.
    pub ng: Vec3,
    /// Unit shading normal (interpolated vertex normals, or `ng`), in `ng`'s hemisphere.
    pub ns: Vec3,
    /// Surface parameterisation (texture coordinates).
    pub uv: Vec2,
    /// Partial derivative of position along u (world space; may be zero for degenerate uvs).
    pub dpdu: Vec3,
    /// Global primitive index.
    pub prim: u32,
    /// Index into the scene's materials (`scene.materials`), or [`NONE`] for an interface.
    pub material: u32,
    /// Index of the area light on this primitive, or [`NONE`].
    pub light: u32,
}

impl SurfaceHit {
    /// The shading frame: `ns` as normal, `dpdu` (made orthogonal) as first tangent.
    pub fn shading_frame(&self) -> Frame {
        Frame::from_normal_tangent(self.ns, self.dpdu)
    }
}
