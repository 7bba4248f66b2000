//! The few three-vector operations transport and emission need, on plain `[f64; 3]` (lengths in cm,
//! directions unit length), so the crate depends on no linear-algebra library.

/// A point or direction in three dimensions.
pub type Vec3 = [f64; 3];

/// a + b.
pub fn add(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// a + s b: the point `s` along direction `b` from `a`.
pub fn add_scaled(a: Vec3, b: Vec3, s: f64) -> Vec3 {
    [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]]
}

/// s a.
pub fn scale(a: Vec3, s: f64) -> Vec3 {
    [s * a[0], s * a[1], s * a[2]]
}

/// The dot product a . b.
pub fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The Euclidean length of a.
pub fn length(a: Vec3) -> f64 {
    dot(a, a).sqrt()
}

/// a scaled to unit length, or `None` for a zero or non-finite vector.
pub fn normalize(a: Vec3) -> Option<Vec3> {
    let l = length(a);
    if l > 0.0 && l.is_finite() {
        Some(scale(a, 1.0 / l))
    } else {
        None
    }
}

/// Two unit vectors that with the unit vector `w` form a right-handed orthonormal frame (Duff et al.,
/// "Building an orthonormal basis, revisited", JCGT 2017), continuous everywhere except across w_z = 0.
pub fn orthonormal_basis(w: Vec3) -> (Vec3, Vec3) {
    let sign = 1.0f64.copysign(w[2]);
    let a = -1.0 / (sign + w[2]);
    let b = w[0] * w[1] * a;
    let u = [1.0 + sign * w[0] * w[0] * a, sign * b, -sign * w[0]];
    let v = [b, sign + w[1] * w[1] * a, -w[1]];
    (u, v)
}

/// The unit direction at polar angle acos(`cos_theta`) and azimuth `phi` (radians) around the unit axis `w`.
pub fn around_axis(w: Vec3, cos_theta: f64, phi: f64) -> Vec3 {
    let (u, v) = orthonormal_basis(w);
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    let (s, c) = phi.sin_cos();
    let d = add(
        add(scale(u, sin_theta * c), scale(v, sin_theta * s)),
        scale(w, cos_theta),
    );
    normalize(d).unwrap_or(w)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn basis_is_orthonormal() {
        for w in [
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
            [0.6, 0.0, 0.8],
            [0.36, 0.48, -0.8],
        ] {
            let (u, v) = orthonormal_basis(w);
            for (a, b) in [(u, v), (u, w), (v, w)] {
                assert!(dot(a, b).abs() < 1e-12);
            }
            for a in [u, v] {
                assert!((length(a) - 1.0).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn around_axis_keeps_the_polar_angle() {
        let w = normalize([1.0, 2.0, -0.5]).unwrap();
        for phi in [0.0, 1.0, 4.0] {
            let d = around_axis(w, 0.7, phi);
            assert!((dot(d, w) - 0.7).abs() < 1e-12);
            assert!((length(d) - 1.0).abs() < 1e-12);
        }
        assert!(normalize([0.0; 3]).is_none());
    }
}
