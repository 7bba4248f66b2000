//! Sampling points on primitives for area lights: uniform by area, and toward a reference point
//! (solid-angle density), with the matching density for multiple importance sampling.
//!
//! Full spheres under similarity transforms seen from outside are sampled by the cone of directions
//! they subtend (uniform in solid angle over the visible cap, pbrt-v4 `Sphere::Sample(ctx, u)`), which
//! wastes no samples on the far side. Everything else samples by area and converts with
//! `dist^2 / |cos|`. Analytic shapes are sampled uniformly by *object-space* area; under a transform
//! that is not a similarity the world-space density then varies over the surface, and every density
//! returned here is that exact world density (the object density divided by the local area scale).

use cherenkov_core::math::{Frame, Vec2, Vec3, PI};
use cherenkov_core::sampling::sample_uniform_triangle;

use crate::geometry::Geometry;
use crate::primset::{Item, QuadricPrim};

/// A point sampled on a primitive by area.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct AreaSample {
    /// World-space position.
    pub p: Vec3,
    /// Unit normal, oriented as `SurfaceHit::ng` would be there.
    pub n: Vec3,
    /// Surface (u, v).
    pub uv: Vec2,
    /// Density with respect to world-space area (0 if the primitive cannot be sampled).
    pub pdf_area: f32,
}

/// A point sampled on a primitive as seen from a reference point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DirectionalSample {
    /// World-space position.
    pub p: Vec3,
    /// Unit normal, oriented as `SurfaceHit::ng` would be there.
    pub n: Vec3,
    /// Unit direction from the reference point to `p`.
    pub wi: Vec3,
    /// Distance from the reference point to `p`.
    pub dist: f32,
    /// Density with respect to solid angle at the reference point.
    pub pdf_solid_angle: f32,
}

/// The cone a full sphere subtends from an outside point.
struct Cone {
    centre: Vec3,
    radius: f32,
    /// Distance from the reference point to the centre.
    dc: f32,
    /// 1 - cos(theta_max), computed without cancellation.
    one_minus_cos_max: f32,
}

impl Cone {
    fn pdf(&self) -> f32 {
        1.0 / (2.0 * PI * self.one_minus_cos_max)
    }
}

/// The subtended cone of `q` from `reference`, if `q` is a full sphere under a similarity transform
/// and `reference` lies clearly outside it.
fn sphere_cone(q: &QuadricPrim, reference: Vec3) -> Option<Cone> {
    if !q.q.is_full_sphere() {
        return None;
    }
    let s = q.xf.similarity?;
    let r_obj = match q.q {
        crate::shapes::quadric::Quadric::Sphere { radius, .. } => radius,
        _ => return None,
    };
    let centre = q.xf.point(Vec3::ZERO);
    let radius = r_obj * s;
    let dc2 = (reference - centre).length_squared();
    if !(dc2 > radius * radius * 1.0001) {
        return None;
    }
    let sin2_max = radius * radius / dc2;
    let cos_max = (1.0 - sin2_max).max(0.0).sqrt();
    Some(Cone {
        centre,
        radius,
        dc: dc2.sqrt(),
        one_minus_cos_max: sin2_max / (1.0 + cos_max),
    })
}

impl Geometry {
    /// A point on world primitive `prim`, uniform by area (for analytic shapes under non-similarity
    /// transforms: uniform by object area, with the exact world density).
    pub fn sample_area(&self, prim: u32, u: Vec2) -> AreaSample {
        match self.prim_items.get(prim as usize) {
            Some(&Item::Tri(k)) => {
                let area = self.areas[prim as usize];
                if !(area > 0.0) {
                    return AreaSample::default();
                }
                let b = sample_uniform_triangle(u);
                let s = self.world.tri_surface(k, Vec3::from_array(b), &self.shapes);
                AreaSample {
                    p: s.p,
                    n: s.ng,
                    uv: s.uv,
                    pdf_area: 1.0 / area,
                }
            }
            Some(&Item::Quadric(k)) => {
                let q = &self.world.quadrics[k as usize];
                let p_obj = q.q.sample_point(u);
                let s = self.world.quadric_surface(k, p_obj, &self.shapes);
                AreaSample {
                    p: s.p,
                    n: s.ng,
                    uv: s.uv,
                    pdf_area: quadric_pdf_area(q, p_obj),
                }
            }
            _ => AreaSample::default(),
        }
    }

    /// A point on world primitive `prim` as seen from `reference`, with its solid-angle density;
    /// `None` when no usable sample results (degenerate primitive, grazing or coincident point).
    pub fn sample_toward(&self, prim: u32, reference: Vec3, u: Vec2) -> Option<DirectionalSample> {
        if let Some(&Item::Quadric(k)) = self.prim_items.get(prim as usize) {
            let q = &self.world.quadrics[k as usize];
            if let Some(cone) = sphere_cone(q, reference) {
                return sample_cone(q, &cone, reference, u);
            }
        }
        let s = self.sample_area(prim, u);
        if !(s.pdf_area > 0.0) {
            return None;
        }
        let v = s.p - reference;
        let dist2 = v.length_squared();
        if !(dist2 > 0.0) {
            return None;
        }
        let dist = dist2.sqrt();
        let wi = v / dist;
        let cos = s.n.dot(wi).abs();
        let pdf = s.pdf_area * dist2 / cos;
        if !(cos > 0.0) || !pdf.is_finite() {
            return None;
        }
        Some(DirectionalSample {
            p: s.p,
            n: s.n,
            wi,
            dist,
            pdf_solid_angle: pdf,
        })
    }

    /// Solid-angle density with which [`Geometry::sample_toward`] from `reference` produces point `p`
    /// (normal `n`) on world primitive `prim`; 0 if it cannot. For a cone-sampled sphere this is the
    /// cone's density whatever `p` is: meant for the first hit seen from `reference` (the visible cap).
    pub fn pdf_toward(&self, prim: u32, reference: Vec3, p: Vec3, n: Vec3) -> f32 {
        let pdf_area = match self.prim_items.get(prim as usize) {
            Some(&Item::Tri(..)) => {
                let a = self.areas[prim as usize];
                if a > 0.0 {
                    1.0 / a
                } else {
                    0.0
                }
            }
            Some(&Item::Quadric(k)) => {
                let q = &self.world.quadrics[k as usize];
                if let Some(cone) = sphere_cone(q, reference) {
                    return cone.pdf();
                }
                quadric_pdf_area(q, q.xf.inv_point(p))
            }
            _ => 0.0,
        };
        let v = p - reference;
        let dist2 = v.length_squared();
        let cos = n.dot(v).abs() / dist2.sqrt();
        let pdf = pdf_area * dist2 / cos;
        if pdf.is_finite() && cos > 0.0 {
            pdf
        } else {
            0.0
        }
    }
}

/// World-area density of uniform object-area sampling of `q` at object point `p_obj`.
fn quadric_pdf_area(q: &QuadricPrim, p_obj: Vec3) -> f32 {
    let a = q.q.object_area();
    let scale = q.xf.area_scale(q.q.surface(p_obj).n);
    let pdf = 1.0 / (a * scale);
    if pdf.is_finite() {
        pdf
    } else {
        0.0
    }
}

/// Uniform direction in the sphere's cone; the point is the nearer intersection with the sphere.
fn sample_cone(
    q: &QuadricPrim,
    cone: &Cone,
    reference: Vec3,
    u: Vec2,
) -> Option<DirectionalSample> {
    let om = u.x * cone.one_minus_cos_max;
    let cos_t = 1.0 - om;
    let sin2_t = (om * (2.0 - om)).max(0.0);
    let sin_t = sin2_t.sqrt();
    let phi = 2.0 * PI * u.y;
    let axis = (cone.centre - reference) / cone.dc;
    let frame = Frame::from_normal(axis);
    let dir = frame.from_local(Vec3::new(sin_t * phi.cos(), sin_t * phi.sin(), cos_t));
    let r2 = cone.radius * cone.radius;
    let t = cone.dc * cos_t - (r2 - cone.dc * cone.dc * sin2_t).max(0.0).sqrt();
    // Project onto the sphere to remove the rounding of t.
    let outward = (reference + dir * t - cone.centre).normalize_or_zero();
    if outward == Vec3::ZERO {
        return None;
    }
    let p = cone.centre + outward * cone.radius;
    let v = p - reference;
    let dist = v.length();
    if !(dist > 0.0) {
        return None;
    }
    // Orientation as a hit would report it: the object-space outward normal mapped by the transform,
    // negated by `flip`. For a similarity that is the world outward direction.
    let n_obj = q.xf.inv_normal(outward).normalize_or_zero();
    let n_obj = if q.flip { -n_obj } else { n_obj };
    let n = q.xf.normal(n_obj).normalize_or_zero();
    Some(DirectionalSample {
        p,
        n,
        wi: v / dist,
        dist,
        pdf_solid_angle: cone.pdf(),
    })
}
