//! sRGB <-> CIE XYZ and luminance.
//!
//! The matrices are derived, as pbrt-v4's `RGBColorSpace` derives them, from the sRGB primaries and the
//! chromaticity of the tabulated D65 spectrum under the tabulated matching functions, so that the D65
//! spectrum maps to RGB (1, 1, 1) exactly and the colour pipeline is consistent with itself.

use super::cie::{cie_xyz, CIE_LAMBDA_MAX, CIE_LAMBDA_MIN};
use super::illuminant::d65;
use std::sync::OnceLock;

/// A 3x3 matrix, row-major.
pub type Mat3x3 = [[f64; 3]; 3];

/// Product of two matrices.
pub fn mat_mul(a: &Mat3x3, b: &Mat3x3) -> Mat3x3 {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    r
}

/// Matrix times vector.
pub fn mat_vec(m: &Mat3x3, v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2])
}

/// Inverse of a 3x3 matrix (None if singular).
pub fn mat_inverse(m: &Mat3x3) -> Option<Mat3x3> {
    let c =
        |r0: usize, r1: usize, c0: usize, c1: usize| m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0];
    let cof = [
        [c(1, 2, 1, 2), -c(1, 2, 0, 2), c(1, 2, 0, 1)],
        [-c(0, 2, 1, 2), c(0, 2, 0, 2), -c(0, 2, 0, 1)],
        [c(0, 1, 1, 2), -c(0, 1, 0, 2), c(0, 1, 0, 1)],
    ];
    let det = m[0][0] * cof[0][0] + m[0][1] * cof[0][1] + m[0][2] * cof[0][2];
    if det.abs() < 1e-300 || !det.is_finite() {
        return None;
    }
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = cof[j][i] / det;
        }
    }
    Some(r)
}

/// The sRGB / XYZ matrices and the white point.
#[derive(Clone, Copy, Debug)]
pub struct SrgbSpace {
    /// Linear sRGB -> XYZ.
    pub rgb_to_xyz: Mat3x3,
    /// XYZ -> linear sRGB.
    pub xyz_to_rgb: Mat3x3,
    /// XYZ of the white point (D65 spectrum, Y = 1).
    pub white: [f64; 3],
}

/// The sRGB colour space (computed once).
pub fn srgb() -> &'static SrgbSpace {
    static S: OnceLock<SrgbSpace> = OnceLock::new();
    S.get_or_init(|| {
        let mut w = [0.0f64; 3];
        let mut l = CIE_LAMBDA_MIN;
        while l <= CIE_LAMBDA_MAX {
            let c = cie_xyz(l);
            let e = d65(l) as f64;
            for k in 0..3 {
                w[k] += c[k] as f64 * e;
            }
            l += 1.0;
        }
        let (wx, wy) = (w[0] / (w[0] + w[1] + w[2]), w[1] / (w[0] + w[1] + w[2]));
        let white = [wx / wy, 1.0, (1.0 - wx - wy) / wy];
        // IEC 61966-2-1 primaries.
        let prim = [(0.64, 0.33), (0.30, 0.60), (0.15, 0.06)];
        let mut p = [[0.0; 3]; 3];
        for (j, &(x, y)) in prim.iter().enumerate() {
            p[0][j] = x / y;
            p[1][j] = 1.0;
            p[2][j] = (1.0 - x - y) / y;
        }
        let pinv = mat_inverse(&p).expect("sRGB primaries are independent");
        let s = mat_vec(&pinv, white);
        let mut m = p;
        for row in m.iter_mut() {
            for j in 0..3 {
                row[j] *= s[j];
            }
        }
        SrgbSpace {
            rgb_to_xyz: m,
            xyz_to_rgb: mat_inverse(&m).expect("invertible"),
            white,
        }
    })
}

fn apply(m: &Mat3x3, v: [f32; 3]) -> [f32; 3] {
    mat_vec(m, v.map(|x| x as f64)).map(|x| x as f32)
}

/// CIE XYZ -> linear sRGB (D65 white).
pub fn xyz_to_linear_srgb(xyz: [f32; 3]) -> [f32; 3] {
    apply(&srgb().xyz_to_rgb, xyz)
}

/// Linear sRGB -> CIE XYZ.
pub fn linear_srgb_to_xyz(rgb: [f32; 3]) -> [f32; 3] {
    apply(&srgb().rgb_to_xyz, rgb)
}

/// Luminance Y of a linear sRGB colour.
pub fn luminance(rgb: [f32; 3]) -> f32 {
    let m = &srgb().rgb_to_xyz;
    (m[1][0] * rgb[0] as f64 + m[1][1] * rgb[1] as f64 + m[1][2] * rgb[2] as f64) as f32
}

/// sRGB transfer function: encoded [0, 1] -> linear.
#[inline]
pub fn srgb_decode(v: f32) -> f32 {
    if v <= 0.04045 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

/// sRGB transfer function: linear -> encoded [0, 1] (input clamped to [0, 1]).
#[inline]
pub fn srgb_encode(v: f32) -> f32 {
    let v = v.clamp(0.0, 1.0);
    if v <= 0.003_130_8 {
        v * 12.92
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matrices_are_srgb_and_invert() {
        let m = &srgb().rgb_to_xyz;
        // IEC 61966-2-1 matrix to 3 decimals (the white point differs from 0.3127/0.3290 in the 4th).
        let want = [
            [0.4124, 0.3576, 0.1805],
            [0.2126, 0.7152, 0.0722],
            [0.0193, 0.1192, 0.9505],
        ];
        for i in 0..3 {
            for j in 0..3 {
                assert!((m[i][j] - want[i][j]).abs() < 2e-3, "{i}{j} {}", m[i][j]);
            }
        }
        let rgb = [0.3, 0.6, 0.1];
        let back = xyz_to_linear_srgb(linear_srgb_to_xyz(rgb));
        for k in 0..3 {
            assert!((back[k] - rgb[k]).abs() < 1e-6);
        }
        assert!((luminance([1.0, 1.0, 1.0]) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn srgb_curve_round_trips() {
        for i in 0..=20 {
            let v = i as f32 / 20.0;
            assert!((srgb_encode(srgb_decode(v)) - v).abs() < 1e-5);
        }
    }
}
