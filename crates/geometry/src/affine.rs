//! Affine transforms in `f32`, made from the scene's `f64` transforms.
//!
//! Rays are intersected with analytic shapes and instances in their own space; these carry the
//! object-to-world map, its inverse and the normal matrix (inverse transpose) side by side.

use cherenkov_core::math::{Mat3, Vec3};
use cherenkov_scene::Transform;

/// `x -> m x + t`, with its inverse.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Affine {
    /// Linear part, object to world.
    pub m: Mat3,
    /// Translation, object to world.
    pub t: Vec3,
    /// Linear part of the inverse.
    pub m_inv: Mat3,
    /// Translation of the inverse.
    pub t_inv: Vec3,
    /// Normal matrix: the transpose of `m_inv`.
    pub n: Mat3,
    /// The linear part has a negative determinant.
    pub swaps_handedness: bool,
    /// Uniform scale factor if the linear part is a rotation (or reflection) times a scale.
    pub similarity: Option<f32>,
    /// |det m|: how volumes scale.
    pub abs_det: f32,
}

impl Affine {
    /// Converts a scene transform, refusing projective, singular or non-finite ones.
    pub fn from_transform(tr: &Transform) -> Result<Affine, String> {
        let m = &tr.m;
        let mi = &tr.m_inv;
        let finite = m.iter().chain(mi.iter()).flatten().all(|x| x.is_finite());
        if !finite {
            return Err("transform has non-finite entries".into());
        }
        if m[3] != [0.0, 0.0, 0.0, 1.0] {
            return Err("projective transforms are not supported for shapes".into());
        }
        let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
        let scale = (0..3)
            .flat_map(|i| (0..3).map(move |j| (i, j)))
            .map(|(i, j)| m[i][j].abs())
            .fold(0.0f64, f64::max);
        if !(det.abs() > 1e-30 * scale * scale * scale) || !(det.abs() as f32).is_normal() {
            return Err("transform is singular".into());
        }
        // Recompute the inverse of the affine part in f64 rather than trusting m_inv blindly:
        // both must agree, but ours is exact to rounding for the 3x4 part.
        let inv = invert3(m, det);
        let inv_t = [
            -(inv[0][0] * m[0][3] + inv[0][1] * m[1][3] + inv[0][2] * m[2][3]),
            -(inv[1][0] * m[0][3] + inv[1][1] * m[1][3] + inv[1][2] * m[2][3]),
            -(inv[2][0] * m[0][3] + inv[2][1] * m[1][3] + inv[2][2] * m[2][3]),
        ];
        let mat = |a: &[[f64; 4]; 4]| {
            Mat3::from_cols(
                Vec3::new(a[0][0] as f32, a[1][0] as f32, a[2][0] as f32),
                Vec3::new(a[0][1] as f32, a[1][1] as f32, a[2][1] as f32),
                Vec3::new(a[0][2] as f32, a[1][2] as f32, a[2][2] as f32),
            )
        };
        let m3 = mat(m);
        let inv4 = [
            [inv[0][0], inv[0][1], inv[0][2], inv_t[0]],
            [inv[1][0], inv[1][1], inv[1][2], inv_t[1]],
            [inv[2][0], inv[2][1], inv[2][2], inv_t[2]],
            [0.0, 0.0, 0.0, 1.0],
        ];
        let mi3 = mat(&inv4);
        // Similarity: columns orthogonal and of equal length.
        let cols = [
            [m[0][0], m[1][0], m[2][0]],
            [m[0][1], m[1][1], m[2][1]],
            [m[0][2], m[1][2], m[2][2]],
        ];
        let dot = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let l2 = [
            dot(&cols[0], &cols[0]),
            dot(&cols[1], &cols[1]),
            dot(&cols[2], &cols[2]),
        ];
        let tol = 1e-6 * l2[0];
        let similarity = if (l2[1] - l2[0]).abs() <= tol
            && (l2[2] - l2[0]).abs() <= tol
            && dot(&cols[0], &cols[1]).abs() <= tol
            && dot(&cols[1], &cols[2]).abs() <= tol
            && dot(&cols[0], &cols[2]).abs() <= tol
        {
            Some(l2[0].sqrt() as f32)
        } else {
            None
        };
        Ok(Affine {
            m: m3,
            t: Vec3::new(m[0][3] as f32, m[1][3] as f32, m[2][3] as f32),
            m_inv: mi3,
            t_inv: Vec3::new(inv_t[0] as f32, inv_t[1] as f32, inv_t[2] as f32),
            n: mi3.transpose(),
            swaps_handedness: det < 0.0,
            similarity,
            abs_det: det.abs() as f32,
        })
    }

    /// Object-space point to world space.
    #[inline]
    pub fn point(&self, p: Vec3) -> Vec3 {
        self.m * p + self.t
    }

    /// Object-space vector to world space.
    #[inline]
    pub fn vector(&self, v: Vec3) -> Vec3 {
        self.m * v
    }

    /// Object-space normal to world space (not normalised).
    #[inline]
    pub fn normal(&self, n: Vec3) -> Vec3 {
        self.n * n
    }

    /// World-space point to object space.
    #[inline]
    pub fn inv_point(&self, p: Vec3) -> Vec3 {
        self.m_inv * p + self.t_inv
    }

    /// World-space vector to object space.
    #[inline]
    pub fn inv_vector(&self, v: Vec3) -> Vec3 {
        self.m_inv * v
    }

    /// World-space normal to object space (not normalised).
    #[inline]
    pub fn inv_normal(&self, n: Vec3) -> Vec3 {
        self.m.transpose() * n
    }

    /// How an object-space area element with unit normal `n_obj` scales into world space.
    #[inline]
    pub fn area_scale(&self, n_obj: Vec3) -> f32 {
        self.abs_det * self.normal(n_obj).length()
    }
}

/// Inverse of the upper-left 3x3 block of `m`, whose determinant is `det`.
fn invert3(m: &[[f64; 4]; 4], det: f64) -> [[f64; 3]; 3] {
    let id = 1.0 / det;
    [
        [
            (m[1][1] * m[2][2] - m[1][2] * m[2][1]) * id,
            (m[0][2] * m[2][1] - m[0][1] * m[2][2]) * id,
            (m[0][1] * m[1][2] - m[0][2] * m[1][1]) * id,
        ],
        [
            (m[1][2] * m[2][0] - m[1][0] * m[2][2]) * id,
            (m[0][0] * m[2][2] - m[0][2] * m[2][0]) * id,
            (m[0][2] * m[1][0] - m[0][0] * m[1][2]) * id,
        ],
        [
            (m[1][0] * m[2][1] - m[1][1] * m[2][0]) * id,
            (m[0][1] * m[2][0] - m[0][0] * m[2][1]) * id,
            (m[0][0] * m[1][1] - m[0][1] * m[1][0]) * id,
        ],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tr(m: [[f64; 4]; 4]) -> Transform {
        Transform { m, m_inv: m }
    }

    #[test]
    fn round_trips_and_flags() {
        let t = tr([
            [0.0, -2.0, 0.0, 1.0],
            [2.0, 0.0, 0.0, 2.0],
            [0.0, 0.0, -2.0, 3.0],
            [0.0, 0.0, 0.0, 1.0],
        ]);
        let a = Affine::from_transform(&t).unwrap();
        let p = Vec3::new(0.3, -1.0, 2.5);
        assert!((a.inv_point(a.point(p)) - p).length() < 1e-5);
        assert!(a.swaps_handedness);
        assert!((a.similarity.unwrap() - 2.0).abs() < 1e-6);
        assert!((a.area_scale(Vec3::Z) - 4.0).abs() < 1e-5);
        let shear = tr([
            [1.0, 1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ]);
        let s = Affine::from_transform(&shear).unwrap();
        assert!(s.similarity.is_none() && !s.swaps_handedness);
        // A normal stays perpendicular to transformed tangents.
        let n = s.normal(Vec3::X);
        assert!(n.dot(s.vector(Vec3::Y)).abs() < 1e-6 && n.dot(s.vector(Vec3::Z)).abs() < 1e-6);
    }

    #[test]
    fn refuses_bad_transforms() {
        let mut z = Transform::IDENTITY;
        z.m[2][2] = 0.0;
        assert!(Affine::from_transform(&z).is_err());
        let mut p = Transform::IDENTITY;
        p.m[3][2] = 1.0;
        assert!(Affine::from_transform(&p).is_err());
        let mut n = Transform::IDENTITY;
        n.m[0][3] = f64::NAN;
        assert!(Affine::from_transform(&n).is_err());
    }
}
