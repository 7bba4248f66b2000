//! pbrt's analytic shapes: sphere, disk and cylinder, intersected in object space.
//!
//! Each shape is centred on its object-space z axis (pbrt-v4 `shapes.h`). The ray is moved into
//! object space, the quadratic is solved in `f64` (so the roots are accurate to well below the `f32`
//! ulp of the hit), and the hit point is then projected back onto the surface ("refined") before its
//! cut-offs (z range, inner radius, phi sweep) are checked.

use std::f64::consts::PI as PI64;

use cherenkov_core::math::{Vec2, Vec3, PI};

/// The geometry of an analytic shape, with pbrt's parameters already clamped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Quadric {
    /// Sphere of `radius` at the origin, cut to `z` in `[zmin, zmax]` and phi in `[0, phi_max]`.
    Sphere {
        /// Radius.
        radius: f32,
        /// Lower z cut, in `[-radius, radius]`.
        zmin: f32,
        /// Upper z cut, in `[zmin, radius]`.
        zmax: f32,
        /// Polar angle of `zmin`.
        theta_zmin: f32,
        /// Polar angle of `zmax`.
        theta_zmax: f32,
        /// Sweep in radians.
        phi_max: f32,
    },
    /// Disk (annulus) in the plane `z = height`.
    Disk {
        /// Plane height.
        height: f32,
        /// Outer radius.
        radius: f32,
        /// Inner radius.
        inner_radius: f32,
        /// Sweep in radians.
        phi_max: f32,
    },
    /// Open cylinder around z.
    Cylinder {
        /// Radius.
        radius: f32,
        /// Lower z.
        zmin: f32,
        /// Upper z.
        zmax: f32,
        /// Sweep in radians.
        phi_max: f32,
    },
}

/// Where a ray met a quadric, in object space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct QuadricHit {
    /// Ray parameter.
    pub t: f32,
    /// Refined object-space hit point.
    pub p: Vec3,
}

/// Surface quantities at an object-space point of a quadric.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct QuadricSurface {
    /// Outward (disk: +z) unit normal before any orientation flip.
    pub n: Vec3,
    /// (u, v) parameterisation.
    pub uv: Vec2,
    /// dp/du in object space.
    pub dpdu: Vec3,
}

/// Clamps a sweep in degrees to pbrt's `[0, 360]` and converts it to radians.
pub(crate) fn phi_max_radians(degrees: f32) -> f32 {
    degrees.clamp(0.0, 360.0).to_radians()
}

#[inline]
fn phi_of(x: f64, y: f64) -> f64 {
    let phi = y.atan2(x);
    if phi < 0.0 {
        phi + 2.0 * PI64
    } else {
        phi
    }
}

/// The two roots of `a t^2 + b t + c` in increasing order, computed without cancellation.
#[inline]
fn quadratic(a: f64, b: f64, c: f64) -> Option<(f64, f64)> {
    if a == 0.0 {
        return None;
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return None;
    }
    let root = disc.sqrt();
    let q = if b < 0.0 {
        -0.5 * (b - root)
    } else {
        -0.5 * (b + root)
    };
    if q == 0.0 {
        return Some((0.0, 0.0));
    }
    let (t0, t1) = (q / a, c / q);
    Some(if t0 <= t1 { (t0, t1) } else { (t1, t0) })
}

impl Quadric {
    /// Builds a sphere with pbrt's clamping of the cut-offs.
    pub fn sphere(radius: f32, z0: f32, z1: f32, phimax_deg: f32) -> Quadric {
        let zmin = z0.min(z1).clamp(-radius, radius);
        let zmax = z0.max(z1).clamp(-radius, radius);
        Quadric::Sphere {
            radius,
            zmin,
            zmax,
            theta_zmin: (zmin / radius).clamp(-1.0, 1.0).acos(),
            theta_zmax: (zmax / radius).clamp(-1.0, 1.0).acos(),
            phi_max: phi_max_radians(phimax_deg),
        }
    }

    /// Sweep angle in radians.
    pub fn phi_max(&self) -> f32 {
        match *self {
            Quadric::Sphere { phi_max, .. }
            | Quadric::Disk { phi_max, .. }
            | Quadric::Cylinder { phi_max, .. } => phi_max,
        }
    }

    /// True for a sphere that is not cut at all (eligible for cone sampling).
    pub fn is_full_sphere(&self) -> bool {
        match *self {
            Quadric::Sphere {
                radius,
                zmin,
                zmax,
                phi_max,
                ..
            } => zmin <= -radius && zmax >= radius && phi_max >= 2.0 * PI,
            _ => false,
        }
    }

    /// Object-space bounding box (min, max).
    pub fn object_bounds(&self) -> (Vec3, Vec3) {
        match *self {
            Quadric::Sphere {
                radius, zmin, zmax, ..
            } => (
                Vec3::new(-radius, -radius, zmin),
                Vec3::new(radius, radius, zmax),
            ),
            Quadric::Disk { height, radius, .. } => (
                Vec3::new(-radius, -radius, height),
                Vec3::new(radius, radius, height),
            ),
            Quadric::Cylinder {
                radius, zmin, zmax, ..
            } => (
                Vec3::new(-radius, -radius, zmin),
                Vec3::new(radius, radius, zmax),
            ),
        }
    }

    /// Object-space surface area.
    pub fn object_area(&self) -> f32 {
        match *self {
            Quadric::Sphere {
                radius,
                zmin,
                zmax,
                phi_max,
                ..
            } => phi_max * radius * (zmax - zmin),
            Quadric::Disk {
                radius,
                inner_radius,
                phi_max,
                ..
            } => 0.5 * phi_max * (radius * radius - inner_radius * inner_radius),
            Quadric::Cylinder {
                radius,
                zmin,
                zmax,
                phi_max,
            } => (zmax - zmin) * radius * phi_max,
        }
    }

    /// Closest intersection in `(0, t_max)` of the object-space ray `o + t d`.
    #[inline]
    pub fn intersect(&self, o: Vec3, d: Vec3, t_max: f32) -> Option<QuadricHit> {
        let (ox, oy, oz) = (o.x as f64, o.y as f64, o.z as f64);
        let (dx, dy, dz) = (d.x as f64, d.y as f64, d.z as f64);
        let t_max = t_max as f64;
        match *self {
            Quadric::Sphere {
                radius,
                zmin,
                zmax,
                phi_max,
                ..
            } => {
                let r = radius as f64;
                let a = dx * dx + dy * dy + dz * dz;
                let b = 2.0 * (dx * ox + dy * oy + dz * oz);
                let c = ox * ox + oy * oy + oz * oz - r * r;
                let (t0, t1) = quadratic(a, b, c)?;
                for t in [t0, t1] {
                    if !(t > 0.0 && t < t_max) {
                        continue;
                    }
                    let (mut x, mut y, mut z) = (ox + t * dx, oy + t * dy, oz + t * dz);
                    let len = (x * x + y * y + z * z).sqrt();
                    if len == 0.0 {
                        continue;
                    }
                    let s = r / len;
                    x *= s;
                    y *= s;
                    z *= s;
                    if x == 0.0 && y == 0.0 {
                        x = 1e-5 * r;
                    }
                    let phi = phi_of(x, y);
                    if (zmin > -radius && z < zmin as f64)
                        || (zmax < radius && z > zmax as f64)
                        || phi > phi_max as f64
                    {
                        continue;
                    }
                    return Some(QuadricHit {
                        t: t as f32,
                        p: Vec3::new(x as f32, y as f32, z as f32),
                    });
                }
                None
            }
            Quadric::Disk {
                height,
                radius,
                inner_radius,
                phi_max,
            } => {
                if dz == 0.0 {
                    return None;
                }
                let t = (height as f64 - oz) / dz;
                if !(t > 0.0 && t < t_max) {
                    return None;
                }
                let (x, y) = (ox + t * dx, oy + t * dy);
                let dist2 = x * x + y * y;
                let (r, ri) = (radius as f64, inner_radius as f64);
                if dist2 > r * r || dist2 < ri * ri {
                    return None;
                }
                if phi_of(x, y) > phi_max as f64 {
                    return None;
                }
                Some(QuadricHit {
                    t: t as f32,
                    p: Vec3::new(x as f32, y as f32, height),
                })
            }
            Quadric::Cylinder {
                radius,
                zmin,
                zmax,
                phi_max,
            } => {
                let r = radius as f64;
                let a = dx * dx + dy * dy;
                let b = 2.0 * (dx * ox + dy * oy);
                let c = ox * ox + oy * oy - r * r;
                let (t0, t1) = quadratic(a, b, c)?;
                for t in [t0, t1] {
                    if !(t > 0.0 && t < t_max) {
                        continue;
                    }
                    let (mut x, mut y, z) = (ox + t * dx, oy + t * dy, oz + t * dz);
                    let len = (x * x + y * y).sqrt();
                    if len == 0.0 {
                        continue;
                    }
                    x *= r / len;
                    y *= r / len;
                    let phi = phi_of(x, y);
                    if z < zmin as f64 || z > zmax as f64 || phi > phi_max as f64 {
                        continue;
                    }
                    return Some(QuadricHit {
                        t: t as f32,
                        p: Vec3::new(x as f32, y as f32, z as f32),
                    });
                }
                None
            }
        }
    }

    /// Normal, (u, v) and dp/du at an object-space point on the surface.
    pub fn surface(&self, p: Vec3) -> QuadricSurface {
        let phi = phi_of(p.x as f64, p.y as f64) as f32;
        let phi_max = self.phi_max();
        let u = if phi_max > 0.0 { phi / phi_max } else { 0.0 };
        let dpdu = Vec3::new(-phi_max * p.y, phi_max * p.x, 0.0);
        match *self {
            Quadric::Sphere {
                radius,
                theta_zmin,
                theta_zmax,
                ..
            } => {
                let theta = (p.z / radius).clamp(-1.0, 1.0).acos();
                let dt = theta_zmax - theta_zmin;
                let v = if dt != 0.0 {
                    (theta - theta_zmin) / dt
                } else {
                    0.0
                };
                QuadricSurface {
                    n: (p / radius).normalize_or_zero(),
                    uv: Vec2::new(u, v),
                    dpdu,
                }
            }
            Quadric::Disk {
                radius,
                inner_radius,
                ..
            } => {
                let r = (p.x * p.x + p.y * p.y).sqrt();
                let dr = radius - inner_radius;
                let v = if dr > 0.0 { (radius - r) / dr } else { 0.0 };
                QuadricSurface {
                    n: Vec3::Z,
                    uv: Vec2::new(u, v),
                    dpdu,
                }
            }
            Quadric::Cylinder { zmin, zmax, .. } => {
                let dz = zmax - zmin;
                let v = if dz > 0.0 { (p.z - zmin) / dz } else { 0.0 };
                QuadricSurface {
                    n: Vec3::new(p.x, p.y, 0.0).normalize_or_zero(),
                    uv: Vec2::new(u, v),
                    dpdu,
                }
            }
        }
    }

    /// A point distributed uniformly by object-space area.
    pub fn sample_point(&self, u: Vec2) -> Vec3 {
        let phi = u.y * self.phi_max();
        let (s, c) = phi.sin_cos();
        match *self {
            Quadric::Sphere {
                radius, zmin, zmax, ..
            } => {
                // Archimedes: z uniform on [zmin, zmax] is uniform by area on the sphere.
                let z = zmin + u.x * (zmax - zmin);
                let r = (radius * radius - z * z).max(0.0).sqrt();
                Vec3::new(r * c, r * s, z)
            }
            Quadric::Disk {
                height,
                radius,
                inner_radius,
                ..
            } => {
                let ri2 = inner_radius * inner_radius;
                let r = (ri2 + u.x * (radius * radius - ri2)).max(0.0).sqrt();
                Vec3::new(r * c, r * s, height)
            }
            Quadric::Cylinder {
                radius, zmin, zmax, ..
            } => Vec3::new(radius * c, radius * s, zmin + u.x * (zmax - zmin)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_cuts_and_refinement() {
        let s = Quadric::sphere(2.0, -2.0, 1.0, 360.0);
        let h = s
            .intersect(Vec3::new(0.0, 0.0, -5.0), Vec3::Z, f32::INFINITY)
            .unwrap();
        assert!((h.t - 3.0).abs() < 1e-6 && (h.p.z + 2.0).abs() < 1e-6);
        // From above, the cap above z = 1 is cut away: the ray enters through the inside.
        let h = s
            .intersect(Vec3::new(0.0, 0.0, 5.0), -Vec3::Z, f32::INFINITY)
            .unwrap();
        assert!((h.p.z + 2.0).abs() < 1e-5, "{:?}", h);
        let half = Quadric::sphere(1.0, -1.0, 1.0, 180.0);
        assert!(half
            .intersect(Vec3::new(0.5, -5.0, 0.0), Vec3::Y, f32::INFINITY)
            .map(|h| h.p.y > 0.0)
            .unwrap());
    }

    #[test]
    fn disk_and_cylinder() {
        let d = Quadric::Disk {
            height: 1.0,
            radius: 2.0,
            inner_radius: 0.5,
            phi_max: 2.0 * PI,
        };
        assert!(d
            .intersect(Vec3::new(0.1, 0.1, 0.0), Vec3::Z, 10.0)
            .is_none());
        let h = d
            .intersect(Vec3::new(1.0, 0.0, 0.0), Vec3::Z, 10.0)
            .unwrap();
        assert!((h.t - 1.0).abs() < 1e-6);
        assert!((d.surface(h.p).uv.y - 2.0 / 3.0).abs() < 1e-6);
        let c = Quadric::Cylinder {
            radius: 1.0,
            zmin: 0.0,
            zmax: 1.0,
            phi_max: 2.0 * PI,
        };
        let h = c
            .intersect(Vec3::new(-3.0, 0.0, 0.5), Vec3::X, 10.0)
            .unwrap();
        assert!((h.t - 2.0).abs() < 1e-6 && (c.surface(h.p).n + Vec3::X).length() < 1e-6);
        assert!(c
            .intersect(Vec3::new(-3.0, 0.0, 1.5), Vec3::X, 10.0)
            .is_none());
    }
}
