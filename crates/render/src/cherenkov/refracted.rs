//! Connecting a receiver to the Cherenkov cone through one planar specular interface
//! (docs/cherenkov-light.md, "Through one planar interface"): the track is in medium 2 (index n2,
//! water), the receiver p in medium 1 (index n1, air) on the other side of the plane through q0 with
//! normal N. A photon leaves x(t) = a + t d on the cone, crosses the plane at y, refracts (Snell) and
//! reaches p.
//!
//! For a fixed emitting point x the refracted path from x to p is unique (Fermat's principle on a
//! plane): in the plane of incidence, with hx and hp the heights of x and p on either side and D the
//! distance between their feet, the foot offset u of y solves the monotone equation
//! n2 u / sqrt(u^2 + hx^2) = n1 (D - u) / sqrt((D - u)^2 + hp^2) on [0, D]. The remaining constraint,
//! the cone angle at the track, is the 1-D equation c(t) = w2(t).d - cos(theta) = 0 with w2 the
//! unit direction from x(t) to y(t). c is not monotone in general; the roots are bracketed by a scan
//! over [`SCAN`] sub-intervals of the part of the segment on medium 2's side and refined by the
//! Illinois method (roots closer together than one sub-interval may be missed).
//!
//! The irradiance at p normal to the arriving ray is the photon flux density of the map
//! F(t, phi) -> point on the plane through p normal to the arriving direction, phi being the azimuth
//! on the cone: N'/(2 pi) photons per unit t and unit phi, times the Fresnel transmittance T:
//!
//! ```text
//! E = N' T / (2 pi |det dF/d(t, phi)|)
//! ```
//!
//! with the Jacobian (the generalised geometry term of manifold next-event estimation) taken by
//! central differences in f64. Straight segments only (constant beta); slowing segments return no
//! point (their light falls back to photons).

use super::connection::EmittingSegment;
use cherenkov_core::math::DVec3;
use cherenkov_physics::frank_tamm;

/// Sub-intervals of the root scan along the segment.
pub const SCAN: usize = 32;
/// At most this many emitting points per segment, receiver and wavelength are returned.
pub const MAX_POINTS: usize = 4;

/// A planar interface: a point on the plane and its unit normal (either orientation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// A point of the plane.
    pub point: DVec3,
    /// Unit normal.
    pub normal: DVec3,
}

/// One refracted connection of a segment to a receiver at one wavelength.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RefractedPoint {
    /// Distance along the segment, scene units.
    pub t: f64,
    /// The emitting point.
    pub emit: DVec3,
    /// Where the photon crosses the interface.
    pub on_plane: DVec3,
    /// Unit direction of the photon arriving at the receiver (from the interface toward p).
    pub arriving: DVec3,
    /// Fresnel transmittance at the interface.
    pub transmittance: f64,
    /// Photons per nm per scene unit^2 of area normal to `arriving` at the receiver, per track,
    /// Fresnel transmittance included.
    pub photons: f64,
}

/// The result of [`connect_refracted`]: the points found and whether a root failed to refine.
#[derive(Clone, Copy, Debug, Default)]
pub struct Refracted {
    /// The emitting points; the first `count` are valid.
    pub points: [RefractedPoint; MAX_POINTS],
    /// How many points were found.
    pub count: usize,
    /// A bracketed root whose refined path missed p or whose Jacobian degenerated (its light is not
    /// in `points`; callers fall back to photons there and count it).
    pub failed: bool,
}

/// Unpolarised Fresnel reflectance for light in index `n_i` meeting index `n_t` at incidence cosine
/// `cos_i` (> 0); 1 under total internal reflection.
pub fn fresnel(cos_i: f64, n_i: f64, n_t: f64) -> f64 {
    let eta = n_t / n_i;
    let sin2_t = (1.0 - cos_i * cos_i).max(0.0) / (eta * eta);
    if sin2_t >= 1.0 {
        return 1.0;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let r_parl = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    let r_perp = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    0.5 * (r_parl * r_parl + r_perp * r_perp)
}

/// The point y of the plane (normal `nrm` pointing toward p, plane through `q0`) on the refracted
/// path from `x` (medium 2, below) to `p` (medium 1, above).
pub fn snell_point(x: DVec3, p: DVec3, q0: DVec3, nrm: DVec3, n1: f64, n2: f64) -> DVec3 {
    let hx = -(x - q0).dot(nrm);
    let hp = (p - q0).dot(nrm);
    let fx = x + hx * nrm;
    let fp = p - hp * nrm;
    let dv = fp - fx;
    let dist = dv.length();
    if !(dist > 1e-14 * (1.0 + hx + hp)) {
        return fx;
    }
    let e = dv / dist;
    // g(u) (Snell's law's residual along the plane) and its derivative, sharing the two square
    // roots: d/du of u / sqrt(u^2 + h^2) is h^2 / sqrt(u^2 + h^2)^3.
    let g_dg = |u: f64| {
        let (a, b) = (u * u + hx * hx, (dist - u).powi(2) + hp * hp);
        let (sa, sb) = (a.sqrt(), b.sqrt());
        let g = n2 * u / sa - n1 * (dist - u) / sb;
        let dg = n2 * hx * hx / (a * sa) + n1 * hp * hp / (b * sb);
        (g, dg)
    };
    let (mut lo, mut hi) = (0.0, dist);
    // The paraxial solution (sines taken for tangents: n2 u / hx = n1 (dist - u) / hp), exact for
    // rays near the normal and a close start elsewhere; the straight line's crossing ignores the
    // indices and costs Newton steps.
    let mut u = dist * n1 * hx / (n1 * hx + n2 * hp);
    if !(u > 0.0 && u < dist) {
        u = dist * hx / (hx + hp);
    }
    for _ in 0..100 {
        let (gu, dg) = g_dg(u);
        if gu < 0.0 {
            lo = u;
        } else {
            hi = u;
        }
        if gu == 0.0 || hi - lo <= 1e-15 * dist {
            break;
        }
        let next = u - gu / dg;
        let next = if next > lo && next < hi {
            next
        } else {
            0.5 * (lo + hi)
        };
        if (next - u).abs() <= 1e-15 * dist {
            u = next;
            break;
        }
        u = next;
    }
    fx + u * e
}

/// Orthonormal vectors perpendicular to unit `d`.
fn basis(d: DVec3) -> (DVec3, DVec3) {
    let a = if d.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
    let b1 = d.cross(a).normalize();
    (b1, d.cross(b1))
}

/// The connections of straight segment `seg` (in index `n2`) to the receiver `p` (in index `n1`)
/// through `plane` at `lambda`, for `cm_per_unit` cm per scene unit. Only the part of the segment on
/// the side of the plane away from p emits; p on the plane, a slowing segment or no emission give
/// no points.
pub fn connect_refracted(
    seg: &EmittingSegment,
    n2: f64,
    n1: f64,
    lambda: f64,
    cm_per_unit: f64,
    plane: &Plane,
    p: DVec3,
) -> Refracted {
    let mut out = Refracted::default();
    if seg.beta_start != seg.beta_end || !(seg.length > 0.0) || !(n1 > 0.0) || !(n2 > 0.0) {
        return out;
    }
    let Some(cos) = frank_tamm::cos_theta(seg.beta_start, n2) else {
        return out;
    };
    let sin = (1.0 - cos * cos).sqrt();
    let q0 = plane.point;
    let mut nrm = plane.normal.normalize();
    let mut hp = (p - q0).dot(nrm);
    if hp < 0.0 {
        nrm = -nrm;
        hp = -hp;
    }
    let scale = (p - q0).length() + 1.0;
    if !(hp > 1e-9 * scale) {
        return out;
    }
    let a = seg.start.as_dvec3();
    let d = seg.dir.as_dvec3().normalize();
    let len = seg.length as f64;
    // The part of the segment strictly below the plane: height(t) = h0 + t hd < 0.
    let h0 = (a - q0).dot(nrm);
    let hd = d.dot(nrm);
    let (mut t0, mut t1) = (0.0_f64, len);
    let eps = 1e-9 * scale;
    if hd.abs() < 1e-15 {
        if h0 >= -eps {
            return out;
        }
    } else {
        let tc = (-eps - h0) / hd;
        if hd > 0.0 {
            t1 = t1.min(tc);
        } else {
            t0 = t0.max(tc);
        }
    }
    if !(t1 > t0) {
        return out;
    }
    let x_at = |t: f64| a + t * d;
    let c = |t: f64| {
        let x = x_at(t);
        let y = snell_point(x, p, q0, nrm, n1, n2);
        (y - x).normalize().dot(d) - cos
    };
    let per_unit = frank_tamm::photons_per_cm_per_nm_at_n(seg.charge_e, seg.beta_start, n2, lambda)
        * cm_per_unit;
    let (b1, b2) = basis(d);
    let mut prev_t = t0;
    let mut prev_c = c(t0);
    for k in 1..=SCAN {
        let t = t0 + (t1 - t0) * k as f64 / SCAN as f64;
        let ct = c(t);
        let bracket = (prev_c <= 0.0) != (ct <= 0.0) || ct == 0.0;
        if bracket && prev_c.is_finite() && ct.is_finite() && out.count < MAX_POINTS {
            let root = illinois(&c, (prev_t, prev_c), (t, ct), 1e-14 * (1.0 + len));
            match refine(root, x_at, d, b1, b2, cos, sin, q0, nrm, n1, n2, p, scale) {
                Some(mut pt) => {
                    pt.photons *= per_unit;
                    if pt.photons > 0.0 && pt.photons.is_finite() {
                        out.points[out.count] = pt;
                        out.count += 1;
                    }
                }
                None => out.failed = true,
            }
        }
        prev_t = t;
        prev_c = ct;
    }
    out
}

/// The connection at the root `t` of the cone equation: the path, its Fresnel transmittance and its
/// flux density per unit N' (T / (2 pi |det dF/d(t, phi)|)); `None` if the path misses p or the
/// Jacobian degenerates.
#[allow(clippy::too_many_arguments)]
fn refine(
    t: f64,
    x_at: impl Fn(f64) -> DVec3,
    d: DVec3,
    b1: DVec3,
    b2: DVec3,
    cos: f64,
    sin: f64,
    q0: DVec3,
    nrm: DVec3,
    n1: f64,
    n2: f64,
    p: DVec3,
    scale: f64,
) -> Option<RefractedPoint> {
    let x = x_at(t);
    let y = snell_point(x, p, q0, nrm, n1, n2);
    let w2 = (y - x).normalize();
    let phi = w2.dot(b2).atan2(w2.dot(b1));
    let arriving = (p - y).normalize();
    // The photon of (t, phi): to the plane, refract, to the plane through p normal to `arriving`.
    let trace = |t: f64, phi: f64| -> Option<(DVec3, f64)> {
        let x = x_at(t);
        let w = cos * d + sin * (phi.cos() * b1 + phi.sin() * b2);
        let cos_i = w.dot(nrm);
        if !(cos_i > 0.0) {
            return None;
        }
        let y = x + (-(x - q0).dot(nrm) / cos_i) * w;
        let eta = n1 / n2;
        let sin2_t = (1.0 - cos_i * cos_i) / (eta * eta);
        if sin2_t >= 1.0 {
            return None;
        }
        let cos_t = (1.0 - sin2_t).sqrt();
        let wt = (w - cos_i * nrm) / eta + cos_t * nrm;
        let r = (p - y).dot(arriving) / wt.dot(arriving);
        Some((y + r * wt, cos_i))
    };
    let (q, cos_i) = trace(t, phi)?;
    if !((q - p).length() <= 1e-6 * scale) {
        return None;
    }
    let ht = 1e-6 * scale;
    let hphi = 1e-6;
    let dt = (trace(t + ht, phi)?.0 - trace(t - ht, phi)?.0) / (2.0 * ht);
    let dphi = (trace(t, phi + hphi)?.0 - trace(t, phi - hphi)?.0) / (2.0 * hphi);
    let det = dt.cross(dphi).length();
    if !(det > 0.0) || !det.is_finite() {
        return None;
    }
    let transmittance = 1.0 - fresnel(cos_i, n2, n1);
    Some(RefractedPoint {
        t,
        emit: x,
        on_plane: y,
        arriving,
        transmittance,
        photons: transmittance / (2.0 * std::f64::consts::PI * det),
    })
}

/// The root of `f` bracketed by (a, f(a)) and (b, f(b)) by the Illinois method.
pub(super) fn illinois(f: &impl Fn(f64) -> f64, a: (f64, f64), b: (f64, f64), tol: f64) -> f64 {
    let ((mut lo, mut flo), (mut hi, mut fhi)) = (a, b);
    if flo == 0.0 {
        return lo;
    }
    if fhi == 0.0 {
        return hi;
    }
    let mut side = 0;
    let mut root = 0.5 * (lo + hi);
    for _ in 0..100 {
        root = (lo * fhi - hi * flo) / (fhi - flo);
        if !(root > lo.min(hi) && root < lo.max(hi)) {
            root = 0.5 * (lo + hi);
        }
        let fr = f(root);
        if fr == 0.0 || (hi - lo).abs() <= tol {
            break;
        }
        if (fr <= 0.0) == (fhi <= 0.0) {
            hi = root;
            fhi = fr;
            if side == 1 {
                flo *= 0.5;
            }
            side = 1;
        } else {
            lo = root;
            flo = fr;
            if side == -1 {
                fhi *= 0.5;
            }
            side = -1;
        }
    }
    root
}
