//! Scenes built by hand for the geometry tests and benchmarks.
#![allow(dead_code)]

use std::sync::Arc;

use cherenkov_scene::*;

/// 4x4 product `a * b`.
fn mul(a: &[[f64; 4]; 4], b: &[[f64; 4]; 4]) -> [[f64; 4]; 4] {
    let mut r = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            r[i][j] = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    r
}

/// `a` after `b`: maps `p` to `a(b(p))`.
pub fn compose(a: &Transform, b: &Transform) -> Transform {
    Transform {
        m: mul(&a.m, &b.m),
        m_inv: mul(&b.m_inv, &a.m_inv),
    }
}

/// Translation.
pub fn translate(x: f64, y: f64, z: f64) -> Transform {
    let mut t = Transform::IDENTITY;
    t.m[0][3] = x;
    t.m[1][3] = y;
    t.m[2][3] = z;
    t.m_inv[0][3] = -x;
    t.m_inv[1][3] = -y;
    t.m_inv[2][3] = -z;
    t
}

/// Axis-aligned scale.
pub fn scale(x: f64, y: f64, z: f64) -> Transform {
    let mut t = Transform::IDENTITY;
    for (i, s) in [x, y, z].into_iter().enumerate() {
        t.m[i][i] = s;
        t.m_inv[i][i] = 1.0 / s;
    }
    t
}

/// Rotation by `deg` degrees about unit axis `a` (Rodrigues).
pub fn rotate(deg: f64, a: [f64; 3]) -> Transform {
    let l = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    let (x, y, z) = (a[0] / l, a[1] / l, a[2] / l);
    let (s, c) = deg.to_radians().sin_cos();
    let m = [
        [
            c + x * x * (1.0 - c),
            x * y * (1.0 - c) - z * s,
            x * z * (1.0 - c) + y * s,
            0.0,
        ],
        [
            y * x * (1.0 - c) + z * s,
            c + y * y * (1.0 - c),
            y * z * (1.0 - c) - x * s,
            0.0,
        ],
        [
            z * x * (1.0 - c) - y * s,
            z * y * (1.0 - c) + x * s,
            c + z * z * (1.0 - c),
            0.0,
        ],
        [0.0, 0.0, 0.0, 1.0],
    ];
    let mut inv = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            inv[i][j] = m[j][i];
        }
    }
    Transform { m, m_inv: inv }
}

/// A location naming the test shape `n`.
pub fn loc(n: u32) -> Loc {
    Loc {
        file: Arc::from("test.pbrt"),
        line: n,
        col: 1,
    }
}

/// A shape with default attributes.
pub fn shape(kind: ShapeKind, transform: Transform) -> ShapeDesc {
    ShapeDesc {
        kind,
        transform,
        reverse_orientation: false,
        material: 0,
        area_light: None,
        medium_interface: None,
        alpha: None,
        loc: loc(1),
    }
}

/// A triangle mesh shape.
pub fn mesh(positions: Vec<[f32; 3]>, indices: Vec<u32>, transform: Transform) -> ShapeDesc {
    shape(
        ShapeKind::Mesh(Arc::new(Mesh {
            positions,
            indices,
            normals: None,
            uvs: None,
        })),
        transform,
    )
}

/// A full sphere.
pub fn sphere(radius: f32, transform: Transform) -> ShapeDesc {
    shape(
        ShapeKind::Sphere {
            radius,
            zmin: -radius,
            zmax: radius,
            phimax: 360.0,
        },
        transform,
    )
}

/// A scene holding only geometry.
pub fn scene(
    shapes: Vec<ShapeDesc>,
    objects: Vec<ObjectDesc>,
    instances: Vec<InstanceDesc>,
) -> Scene {
    Scene {
        camera: CameraDesc {
            kind: CameraKind::Perspective { fov: 45.0 },
            transform: Transform::IDENTITY,
            lens_radius: 0.0,
            focal_distance: 1e6,
            screen_window: None,
            loc: Loc::default(),
        },
        film: FilmDesc {
            x_resolution: 16,
            y_resolution: 16,
            crop_window: [0.0, 1.0, 0.0, 1.0],
            filename: None,
            loc: Loc::default(),
            time: None,
        },
        sampler: SamplerDesc {
            name: "random".into(),
            pixel_samples: 1,
            seed: None,
        },
        filter: FilterDesc {
            kind: FilterKind::Box,
            radius: [0.5, 0.5],
        },
        integrator: IntegratorDesc {
            name: "path".into(),
            max_depth: 5,
            params: ParamList::default(),
            loc: Loc::default(),
        },
        shapes,
        materials: Vec::new(),
        textures: Vec::new(),
        lights: Vec::new(),
        media: Vec::new(),
        objects,
        instances,
        camera_medium: None,
        warnings: Vec::new(),
    }
}

/// A closed icosphere of radius `r` (subdivided `levels` times), vertices shared between faces,
/// wound counter-clockwise seen from outside.
pub fn icosphere(levels: u32, r: f32) -> (Vec<[f32; 3]>, Vec<u32>) {
    let t = (1.0 + 5f32.sqrt()) / 2.0;
    let mut v: Vec<[f32; 3]> = vec![
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ];
    let mut f: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..levels {
        let mut mid = std::collections::HashMap::new();
        let mut nf = Vec::new();
        let mut midpoint = |a: u32, b: u32, v: &mut Vec<[f32; 3]>| {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                let (p, q) = (v[a as usize], v[b as usize]);
                v.push([
                    (p[0] + q[0]) / 2.0,
                    (p[1] + q[1]) / 2.0,
                    (p[2] + q[2]) / 2.0,
                ]);
                v.len() as u32 - 1
            })
        };
        for [a, b, c] in f {
            let ab = midpoint(a, b, &mut v);
            let bc = midpoint(b, c, &mut v);
            let ca = midpoint(c, a, &mut v);
            nf.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        f = nf;
    }
    for p in v.iter_mut() {
        let l = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        *p = [p[0] * r / l, p[1] * r / l, p[2] * r / l];
    }
    (v, f.into_iter().flatten().collect())
}
