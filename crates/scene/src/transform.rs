//! 4x4 matrix arithmetic for the transform directives (`Translate`, `Rotate`, `LookAt`, ...).

use crate::description::Transform;

/// A row-major 4x4 matrix.
pub(crate) type Mat = [[f64; 4]; 4];

/// The product `a * b`.
pub(crate) fn mul(a: &Mat, b: &Mat) -> Mat {
    let mut r = [[0.0; 4]; 4];
    for (i, row) in r.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    r
}

/// The inverse by Gauss-Jordan elimination with partial pivoting; `None` when singular or not finite.
pub(crate) fn invert(m: &Mat) -> Option<Mat> {
    let mut a = *m;
    let mut inv = Transform::IDENTITY.m;
    for c in 0..4 {
        let p = (c..4).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c].abs() <= 1e-300 || !a[p][c].is_finite() {
            return None;
        }
        a.swap(c, p);
        inv.swap(c, p);
        let d = 1.0 / a[c][c];
        for j in 0..4 {
            a[c][j] *= d;
            inv[c][j] *= d;
        }
        for r in 0..4 {
            if r != c {
                let f = a[r][c];
                if f != 0.0 {
                    for j in 0..4 {
                        a[r][j] -= f * a[c][j];
                        inv[r][j] -= f * inv[c][j];
                    }
                }
            }
        }
    }
    inv.iter().flatten().all(|v| v.is_finite()).then_some(inv)
}

/// A transform from a matrix, computing its inverse; `None` when the matrix is singular.
pub(crate) fn from_matrix(m: Mat) -> Option<Transform> {
    invert(&m).map(|m_inv| Transform { m, m_inv })
}

/// The composition `a * b` (apply `b` first).
pub(crate) fn compose(a: &Transform, b: &Transform) -> Transform {
    Transform {
        m: mul(&a.m, &b.m),
        m_inv: mul(&b.m_inv, &a.m_inv),
    }
}

/// The inverse transform.
pub(crate) fn inverse(t: &Transform) -> Transform {
    Transform {
        m: t.m_inv,
        m_inv: t.m,
    }
}

/// A translation.
pub(crate) fn translate(d: [f64; 3]) -> Transform {
    let mut t = Transform::IDENTITY;
    for (i, v) in d.iter().enumerate() {
        t.m[i][3] = *v;
        t.m_inv[i][3] = -*v;
    }
    t
}

/// A scale; `None` when a factor is zero.
pub(crate) fn scale(s: [f64; 3]) -> Option<Transform> {
    let mut m = Transform::IDENTITY.m;
    for i in 0..3 {
        m[i][i] = s[i];
    }
    from_matrix(m)
}

/// A rotation by `deg` degrees about `axis` (right-handed, as pbrt).
pub(crate) fn rotate(deg: f64, axis: [f64; 3]) -> Option<Transform> {
    let len = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    if len.is_nan() || len <= 0.0 || !len.is_finite() {
        return None;
    }
    let [x, y, z] = axis.map(|v| v / len);
    let (s, c) = deg.to_radians().sin_cos();
    let k = 1.0 - c;
    let m = [
        [x * x * k + c, x * y * k - z * s, x * z * k + y * s, 0.0],
        [x * y * k + z * s, y * y * k + c, y * z * k - x * s, 0.0],
        [x * z * k - y * s, y * z * k + x * s, z * z * k + c, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    let mut m_inv = m;
    for (i, row) in m_inv.iter_mut().enumerate().take(3) {
        for (j, v) in row.iter_mut().enumerate().take(3) {
            *v = m[j][i];
        }
    }
    Some(Transform { m, m_inv })
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn normalize(a: [f64; 3]) -> Option<[f64; 3]> {
    let l = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    (l > 0.0 && l.is_finite()).then(|| a.map(|v| v / l))
}

/// pbrt's `LookAt`: the camera-from-world transform of an eye at `pos` looking at `look`.
pub(crate) fn look_at(pos: [f64; 3], look: [f64; 3], up: [f64; 3]) -> Option<Transform> {
    let dir = normalize([look[0] - pos[0], look[1] - pos[1], look[2] - pos[2]])?;
    let right = normalize(cross(normalize(up)?, dir))?;
    let new_up = cross(dir, right);
    let world_from_camera = [
        [right[0], new_up[0], dir[0], pos[0]],
        [right[1], new_up[1], dir[1], pos[1]],
        [right[2], new_up[2], dir[2], pos[2]],
        [0.0, 0.0, 0.0, 1.0],
    ];
    from_matrix(world_from_camera).map(|t| inverse(&t))
}

/// pbrt's `Transform`/`ConcatTransform` matrix: the 16 values are given column by column.
pub(crate) fn from_pbrt_values(v: &[f64; 16]) -> Mat {
    let mut m = [[0.0; 4]; 4];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = v[j * 4 + i];
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: [f64; 3], b: [f64; 3]) -> bool {
        (0..3).all(|i| (a[i] - b[i]).abs() < 1e-9)
    }

    #[test]
    fn rotate_about_z_turns_x_into_y() {
        let r = rotate(90.0, [0.0, 0.0, 1.0]).unwrap();
        assert!(close(r.point([1.0, 0.0, 0.0]), [0.0, 1.0, 0.0]));
        assert!(close(
            mul(&r.m, &r.m_inv)[0][..3].try_into().unwrap(),
            [1.0, 0.0, 0.0]
        ));
    }

    #[test]
    fn look_at_maps_eye_to_origin_and_target_to_plus_z() {
        let t = look_at([1.0, 2.0, 3.0], [1.0, 2.0, 10.0], [0.0, 1.0, 0.0]).unwrap();
        assert!(close(t.point([1.0, 2.0, 3.0]), [0.0, 0.0, 0.0]));
        assert!(close(t.point([1.0, 2.0, 10.0]), [0.0, 0.0, 7.0]));
        assert!(look_at([0.0; 3], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0]).is_none());
    }

    #[test]
    fn inverse_of_general_matrix() {
        let m = [
            [2.0, 1.0, 0.0, 3.0],
            [0.0, 1.0, 4.0, 1.0],
            [1.0, 0.0, 1.0, 2.0],
            [0.0, 0.0, 0.0, 1.0],
        ];
        let t = from_matrix(m).unwrap();
        let p = mul(&t.m, &t.m_inv);
        for (i, row) in p.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                assert!((v - if i == j { 1.0 } else { 0.0 }).abs() < 1e-12);
            }
        }
        assert!(scale([0.0, 1.0, 1.0]).is_none());
    }
}
