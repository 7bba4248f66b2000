//! Connecting a receiving point to the Cherenkov cone (docs/cherenkov-light.md, "Connecting to the
//! cone"): for a segment and a point p, the one point of the segment that emits toward p at each
//! wavelength, and the irradiance it makes there. The light is then a delta light per segment and
//! wavelength, which next-event estimation can sample (path tracer; SPPM's direct light).
//!
//! Straight segment x(t) = a + t d (|d| = 1, 0 <= t <= L), constant beta: with q = p - a, s = q.d and
//! rho = |q - s d| (the distance of p from the track's line), the direction from x(t) to p makes the angle
//! phi(t) = atan2(rho, s - t) with d, which grows monotonically with t, so exactly one point emits toward
//! p at the Cherenkov angle theta(lambda) (cos theta = 1/(beta n(lambda))):
//!
//! ```text
//! t* = s - rho cot(theta)            (valid if 0 <= t* <= L)
//! E  = N'(lambda) / (2 pi rho sin(theta))
//! ```
//!
//! E is the irradiance normal to the ray from x(t*) to p, for N' photons (or watts) per unit length and
//! per nm: the photons emitted from [t, t + dt] leave on the cone with uniform azimuth and cross the
//! cylinder of radius rho around the line in a ring of circumference 2 pi rho and axial width dt, so
//! the flux per unit area of the cylinder is N' / (2 pi rho); the ray meets the cylinder at the angle
//! 90 deg - theta to its normal, which divides by sin(theta).
//!
//! Slowing segment (beta falls linearly along it, slowing.rs): theta(t) falls while phi(t) grows, so
//! phi(t) - theta(t) is increasing and has at most one root on the emitting part of the segment,
//! found by Newton's method safeguarded by bisection. The photons of [t, t + dt] now land on the
//! cylinder at z(t) = t + rho cot(theta(t)), a strip of width dz = z'(t) dt, with
//! z'(t) = 1 + rho (beta_0 - beta_1) / (L beta^2 n sin^3 theta), so E = N'(t*) / (2 pi rho sin(theta) z'(t*)).
//! N'(t) is the linear density of slowing.rs (Geant4's), zero beyond threshold. A segment whose beta
//! rises (no physical transport makes one) is solved by bisection where its ends bracket a root.
//!
//! Every wavelength has its own emitting point where the medium disperses (n depends on lambda), so a
//! connection has up to four points for the four wavelengths of a path; callers trace one shadow ray
//! per distinct point (one in a medium of constant index).

use super::segment_tree::SegmentTree;
use super::slowing;
use cherenkov_core::math::{DVec3, Vec2, Vec3};
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths, N_WAVELENGTHS};
use cherenkov_physics::{frank_tamm, Band, RefractiveIndex};

/// A segment that emits on the cone, as the connection sees it: straight tracks have equal betas at
/// both ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EmittingSegment {
    /// Start point, scene units.
    pub start: Vec3,
    /// Unit direction.
    pub dir: Vec3,
    /// Length, scene units.
    pub length: f32,
    /// Scene medium index (into the connector's indices).
    pub medium: u32,
    /// Charge of the particle, elementary charges.
    pub charge_e: f64,
    /// beta at the start.
    pub beta_start: f64,
    /// beta at the end.
    pub beta_end: f64,
    /// How the particle scatters along the segment: the direct view spreads the cone's axis by it
    /// (`Scatter::NONE`: a sharp cone about the segment).
    pub scatter: slowing::Scatter,
}

/// The point of a segment that emits toward a receiver at one wavelength.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConePoint {
    /// Distance along the segment, scene units.
    pub t: f64,
    /// The emitting point.
    pub point: DVec3,
    /// Photons per nm per scene unit^2 of area normal to the ray arriving at the receiver, per track.
    pub photons: f64,
}

/// Everything a connector needs of a Cherenkov light ([`super::CherenkovLight::connection_input`]).
#[derive(Clone, Debug)]
pub struct ConnectionInput {
    /// The segments that emit on the cone.
    pub segments: Vec<EmittingSegment>,
    /// Refractive index per scene medium.
    pub indices: Vec<RefractiveIndex>,
    /// cm per scene unit.
    pub cm_per_unit: f64,
    /// Watts (times the light's scale and 1 / metersperunit^2) per photon times lambda in nm: a photon
    /// rate per track of r at lambda is the power r * `watts_nm` / lambda.
    pub watts_nm: f64,
}

/// The photons per nm at the receiver `p` (normal to the ray) from segment `seg` at `lambda` in index
/// `n`, and where they leave; `None` if no point of the segment emits toward `p` at `lambda`.
#[inline]
pub fn connect_segment(
    seg: &EmittingSegment,
    n: f64,
    lambda: f64,
    cm_per_unit: f64,
    p: Vec3,
) -> Option<ConePoint> {
    let a = seg.start.as_dvec3();
    let d = seg.dir.as_dvec3();
    let len = seg.length as f64;
    let q = p.as_dvec3() - a;
    let s = q.dot(d);
    let rho = (q - s * d).length();
    if !(rho > 1e-9 * (1.0 + s.abs())) || !(len > 0.0) {
        return None;
    }
    let tau = 2.0 * std::f64::consts::PI;
    if seg.beta_start == seg.beta_end {
        let cos = frank_tamm::cos_theta(seg.beta_start, n)?;
        let sin = (1.0 - cos * cos).sqrt();
        let t = s - rho * cos / sin;
        if !(0.0..=len).contains(&t) {
            return None;
        }
        let per_unit =
            frank_tamm::photons_per_cm_per_nm_at_n(seg.charge_e, seg.beta_start, n, lambda)
                * cm_per_unit;
        return Some(ConePoint {
            t,
            point: a + t * d,
            photons: per_unit / (tau * rho * sin),
        });
    }
    let e = slowing::emission(seg.charge_e, seg.beta_start, seg.beta_end, n, lambda)?;
    let (t0, t1) = (e.from * len, e.to * len);
    let slope = (seg.beta_end - seg.beta_start) / len;
    let beta_at = |t: f64| seg.beta_start + slope * t;
    let theta_at = |t: f64| (1.0 / (beta_at(t) * n)).min(1.0).acos();
    let f = |t: f64| rho.atan2(s - t) - theta_at(t);
    let (f0, f1) = (f(t0), f(t1));
    let monotone = slope <= 0.0;
    if !(f0 <= 0.0 && f1 >= 0.0) {
        return None;
    }
    let (mut lo, mut hi) = (t0, t1);
    let mut t = if f1 - f0 > 0.0 {
        t0 - f0 * (t1 - t0) / (f1 - f0)
    } else {
        0.5 * (t0 + t1)
    };
    for _ in 0..64 {
        let ft = f(t);
        if ft == 0.0 {
            break;
        }
        if ft < 0.0 {
            lo = t;
        } else {
            hi = t;
        }
        if hi - lo <= 1e-12 * (1.0 + len) {
            break;
        }
        // Newton where the derivative is finite and the step stays in the bracket, else bisection.
        let beta = beta_at(t);
        let cos = 1.0 / (beta * n);
        let sin = (1.0 - cos * cos).max(0.0).sqrt();
        let dphi = rho / ((s - t) * (s - t) + rho * rho);
        let next = if monotone && sin > 1e-6 {
            let dtheta = slope / (beta * beta * n * sin);
            let g = dphi - dtheta;
            t - ft / g
        } else {
            f64::NAN
        };
        t = if next > lo && next < hi {
            next
        } else {
            0.5 * (lo + hi)
        };
    }
    let beta = beta_at(t);
    let cos = 1.0 / (beta * n);
    let sin2 = 1.0 - cos * cos;
    if !(sin2 > 0.0) {
        return None;
    }
    let sin = sin2.sqrt();
    let frac = if e.to > e.from {
        ((t / len - e.from) / (e.to - e.from)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let per_unit = (e.yield_from + (e.yield_to - e.yield_from) * frac) * cm_per_unit;
    let dz = 1.0 - rho * slope / (beta * beta * n * sin2 * sin);
    if !(dz > 0.0) {
        return None;
    }
    Some(ConePoint {
        t,
        point: a + t * d,
        photons: per_unit / (tau * rho * sin * dz),
    })
}

/// A sampled connection: per wavelength the emitting point and the irradiance normal to the ray.
#[derive(Clone, Copy, Debug)]
pub struct ConnectionSample {
    /// Per wavelength, the emitting point (meaningless where `irradiance` is zero).
    pub points: [Vec3; N_WAVELENGTHS],
    /// Per wavelength, the irradiance normal to the ray at the receiver: spectral power (W/nm times
    /// the light's scale and 1/metersperunit^2) per scene unit^2, as the photon pass's density
    /// estimate measures it.
    pub irradiance: SampledSpectrum,
    /// Probability of the chosen segment.
    pub pmf: f32,
    /// Index of the chosen segment (in [`Connector::segments`] order).
    pub segment: u32,
}

/// The connection to one Cherenkov light: its emitting segments in a tree that chooses among them
/// by an importance bound (segment_tree.rs).
#[derive(Clone, Debug)]
pub struct Connector {
    tree: SegmentTree,
    indices: Vec<RefractiveIndex>,
    cm_per_unit: f64,
    watts_nm: f64,
}

impl Connector {
    /// The connector of a light's segments.
    pub fn new(input: ConnectionInput) -> Connector {
        let band = Band::VISIBLE;
        let n_range: Vec<(f64, f64)> = input
            .indices
            .iter()
            .map(|i| {
                let lo = (0..=94)
                    .map(|k| i.n(band.from_nm + 5.0 * k as f64))
                    .fold(f64::INFINITY, f64::min);
                (lo, i.max_n_in(band.from_nm, band.to_nm))
            })
            .collect();
        let tree = SegmentTree::build(input.segments, &n_range);
        Connector {
            tree,
            indices: input.indices,
            cm_per_unit: input.cm_per_unit,
            watts_nm: input.watts_nm,
        }
    }

    /// The segments, in the tree's order.
    pub fn segments(&self) -> &[EmittingSegment] {
        self.tree.segments()
    }

    /// The connection of segment `i` to `p` at `lambda`, with its irradiance in spectral power per
    /// scene unit^2 (see [`ConnectionSample::irradiance`]).
    #[inline]
    pub fn connect(&self, i: usize, p: Vec3, lambda: f64) -> Option<ConePoint> {
        let seg = &self.tree.segments()[i];
        let n = self.indices.get(seg.medium as usize)?.n(lambda);
        let mut c = connect_segment(seg, n, lambda, self.cm_per_unit, p)?;
        c.photons *= self.watts_nm / lambda;
        (c.photons > 0.0 && c.photons.is_finite()).then_some(c)
    }

    /// The connections of segment `i` to `p` at `lambda` through the planar interface `plane`, `p`
    /// being in index `n1` (refracted.rs), with irradiances in spectral power per scene unit^2 as
    /// [`Connector::connect`]'s.
    pub fn connect_refracted(
        &self,
        i: usize,
        p: Vec3,
        lambda: f64,
        n1: f64,
        plane: &super::refracted::Plane,
    ) -> super::refracted::Refracted {
        let seg = &self.tree.segments()[i];
        let Some(index) = self.indices.get(seg.medium as usize) else {
            return super::refracted::Refracted::default();
        };
        let mut r = super::refracted::connect_refracted(
            seg,
            index.n(lambda),
            n1,
            lambda,
            self.cm_per_unit,
            plane,
            p.as_dvec3(),
        );
        for pt in &mut r.points[..r.count] {
            pt.photons *= self.watts_nm / lambda;
        }
        r
    }

    /// Chooses a segment for the receiver `p` with `u` as [`Connector::sample`] does (the tree's
    /// importance bound down to a leaf), but among the leaf's segments in proportion to `weight(i)`
    /// (>= 0): (segment, probability). The direct view weighs by the irradiance of spread cones.
    #[inline]
    pub fn choose(&self, p: Vec3, u: Vec2, weight: impl Fn(usize) -> f64) -> Option<(usize, f32)> {
        self.tree
            .sample(p, u, |i| {
                let mut e = SampledSpectrum::zero();
                e[0] = weight(i) as f32;
                ([Vec3::ZERO; N_WAVELENGTHS], e)
            })
            .map(|s| (s.segment as usize, s.pmf))
    }

    /// The probability that [`Connector::choose`] with the same `weight` chooses segment `i` for `p`.
    pub fn choose_pmf(&self, p: Vec3, i: usize, weight: impl Fn(usize) -> f64) -> f32 {
        self.tree.pmf(p, i, |k| {
            let mut e = SampledSpectrum::zero();
            e[0] = weight(k) as f32;
            ([Vec3::ZERO; N_WAVELENGTHS], e)
        })
    }

    /// The refractive index around segment `i` at `lambda`.
    #[inline]
    pub fn index_n(&self, i: usize, lambda: f64) -> Option<f64> {
        let seg = self.tree.segments().get(i)?;
        Some(self.indices.get(seg.medium as usize)?.n(lambda))
    }

    /// The group index around segment `i` at `lambda` (the speed of its light,
    /// `RefractiveIndex::group_index`; docs/transient.md).
    #[inline]
    pub fn group_index(&self, i: usize, lambda: f64) -> Option<f64> {
        let seg = self.tree.segments().get(i)?;
        Some(self.indices.get(seg.medium as usize)?.group_index(lambda))
    }

    /// The light's own index of segment `i` (tree order): the order of
    /// `CherenkovLight::emitting_segments`, which `CherenkovLight::emission_time_ns` takes.
    #[inline]
    pub fn source(&self, i: usize) -> Option<usize> {
        self.tree.source(i)
    }

    /// cm per scene unit.
    pub fn cm_per_unit(&self) -> f64 {
        self.cm_per_unit
    }

    /// The power factor: a photon rate r per track at `lambda` is the power r * `watts_nm` / lambda
    /// ([`ConnectionInput::watts_nm`]).
    pub fn watts_nm(&self) -> f64 {
        self.watts_nm
    }

    /// The total irradiance at `p` normal to the rays, summed over all segments (no visibility): the
    /// exact value that [`Connector::sample`] estimates, for tests. Spectral power per scene unit^2.
    pub fn irradiance(&self, p: Vec3, lambda: f64) -> f64 {
        (0..self.segments().len())
            .filter_map(|i| self.connect(i, p, lambda))
            .map(|c| c.photons)
            .sum()
    }

    /// Chooses a segment for the receiver `p` with `u` (importance bound down the tree, exact
    /// irradiance among a leaf's segments) and connects it at the wavelengths of `w` that are still
    /// carried (pdf > 0). `None` if the chosen segment emits toward `p` at none of them.
    #[inline]
    pub fn sample(&self, p: Vec3, w: &SampledWavelengths, u: Vec2) -> Option<ConnectionSample> {
        self.tree.sample(p, u, |i| self.connect_all(i, p, w))
    }

    /// The probability that [`Connector::sample`] chooses segment `i` at `p` (tests).
    pub fn pmf(&self, p: Vec3, w: &SampledWavelengths, i: usize) -> f32 {
        self.tree.pmf(p, i, |j| self.connect_all(j, p, w))
    }

    /// The connections of segment `i` at the carried wavelengths of `w`: (points, irradiance).
    #[inline]
    fn connect_all(
        &self,
        i: usize,
        p: Vec3,
        w: &SampledWavelengths,
    ) -> ([Vec3; N_WAVELENGTHS], SampledSpectrum) {
        let mut points = [Vec3::ZERO; N_WAVELENGTHS];
        let mut e = SampledSpectrum::zero();
        let mut last: Option<(f32, ConePoint)> = None;
        for k in 0..N_WAVELENGTHS {
            if !(w.pdf[k] > 0.0) {
                continue;
            }
            // Wavelengths repeat where a caller fixed them (tests): connect once.
            let c = match last {
                Some((l, c)) if l == w.lambda[k] => Some(c),
                _ => self.connect(i, p, w.lambda[k] as f64),
            };
            if let Some(c) = c {
                points[k] = c.point.as_vec3();
                e[k] = c.photons as f32;
                last = Some((w.lambda[k], c));
            }
        }
        (points, e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute force: the photons per nm that cross a small sphere of radius `eps` around `p`, divided by
    /// its cross-section, by quadrature over the segment of the azimuthal fraction of each point's cone
    /// that meets the sphere (exact: a ray meets the sphere iff its angle to the centre is below
    /// asin(eps / r)).
    fn brute_force(seg: &EmittingSegment, n: f64, lambda: f64, p: Vec3, eps: f64) -> f64 {
        let a = seg.start.as_dvec3();
        let d = seg.dir.as_dvec3();
        let len = seg.length as f64;
        let steps = 400_000;
        let mut flux = 0.0;
        for i in 0..steps {
            let t = (i as f64 + 0.5) / steps as f64 * len;
            let frac = t / len;
            let beta = seg.beta_start + (seg.beta_end - seg.beta_start) * frac;
            let Some(cos) = frank_tamm::cos_theta(beta, n) else {
                continue;
            };
            let sin = (1.0 - cos * cos).sqrt();
            let v = p.as_dvec3() - (a + t * d);
            let r = v.length();
            let cos_u = v.dot(d) / r;
            let sin_u = (1.0 - cos_u * cos_u).max(0.0).sqrt();
            let cos_alpha = (1.0 - (eps / r).powi(2)).sqrt();
            let c = (cos_alpha - cos * cos_u) / (sin * sin_u);
            let share = if c <= -1.0 {
                1.0
            } else if c >= 1.0 {
                0.0
            } else {
                c.acos() / std::f64::consts::PI
            };
            // The linear density of slowing.rs between the yields at the emitting part's ends.
            let Some(e) = slowing::emission(seg.charge_e, seg.beta_start, seg.beta_end, n, lambda)
            else {
                continue;
            };
            if frac < e.from || frac > e.to {
                continue;
            }
            let x = (frac - e.from) / (e.to - e.from);
            let yield_ = e.yield_from + (e.yield_to - e.yield_from) * x;
            flux += yield_ * share * len / steps as f64;
        }
        flux / (std::f64::consts::PI * eps * eps)
    }

    fn seg(beta_start: f64, beta_end: f64) -> EmittingSegment {
        EmittingSegment {
            start: Vec3::new(0.1, -0.2, 0.0),
            dir: Vec3::new(0.0, 0.6, 0.8),
            length: 0.5,
            medium: 0,
            charge_e: -1.0,
            beta_start,
            beta_end,
            scatter: slowing::Scatter::NONE,
        }
    }

    #[test]
    fn straight_closed_form_matches_brute_force_integration() {
        let s = seg(0.95, 0.95);
        let n: f64 = 1.33;
        let cos: f64 = 1.0 / (0.95 * n);
        let tan = (1.0 - cos * cos).sqrt() / cos;
        // Receivers at several distances, whose emitting points lie inside the segment.
        for (t, rho) in [(0.2, 0.05), (0.1, 0.3), (0.45, 0.01)] {
            let axial = t + rho / tan;
            let perp = Vec3::new(1.0, 0.0, 0.0);
            let p = s.start + s.dir * axial as f32 + perp * rho as f32;
            let c = connect_segment(&s, n, 450.0, 1.0, p).expect("a point");
            assert!((c.t - t).abs() < 1e-5, "{} {t}", c.t);
            let brute = brute_force(&s, n, 450.0, p, 1e-3 * rho);
            let rel = (c.photons - brute).abs() / brute;
            assert!(rel < 2e-3, "rho {rho}: closed {} brute {brute}", c.photons);
        }
        // Behind the start or beyond the end: no point emits.
        let before = s.start + Vec3::new(0.3, 0.0, 0.0) - s.dir * 0.1;
        assert!(connect_segment(&s, n, 450.0, 1.0, before).is_none());
        let below = seg(0.7, 0.7);
        assert!(connect_segment(&below, n, 450.0, 1.0, Vec3::new(0.3, 0.1, 0.2)).is_none());
    }

    #[test]
    fn slowing_root_matches_brute_force_integration() {
        // beta falls through threshold (1/1.33 = 0.752) inside the segment.
        let s = seg(0.96, 0.72);
        let n = 1.33;
        let mut checked = 0;
        for (axial, rho) in [(0.25, 0.02), (0.3, 0.1), (0.6, 0.2), (0.35, 0.005)] {
            let perp = Vec3::new(1.0, 0.0, 0.0);
            let p = s.start + s.dir * axial as f32 + perp * rho as f32;
            let Some(c) = connect_segment(&s, n, 500.0, 1.0, p) else {
                continue;
            };
            // The point found is on the local cone.
            let frac = c.t / s.length as f64;
            let beta = 0.96 + (0.72 - 0.96) * frac;
            let v = p.as_dvec3() - c.point;
            let angle = (v.dot(s.dir.as_dvec3()) / v.length()).acos();
            let want = (1.0 / (beta * n)).acos();
            assert!(
                (angle - want).abs() < 1e-6,
                "angle {angle} cone {want} t {}",
                c.t
            );
            let brute = brute_force(&s, n, 500.0, p, 1e-3 * rho);
            let rel = (c.photons - brute).abs() / brute;
            assert!(
                rel < 3e-3,
                "({axial}, {rho}): root {} brute {brute}",
                c.photons
            );
            checked += 1;
        }
        assert!(checked >= 3, "{checked}");
    }
}
