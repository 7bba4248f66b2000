//! The tracks as the camera sees them: light tracing from the Cherenkov cones to the pinhole
//! (docs/cherenkov-light.md, "The direct view").
//!
//! With the receiver at the camera's position c, each segment and wavelength has its emitting point
//! x(t*) and the irradiance E at c normal to the arriving ray in closed form (connection.rs; through
//! one flat refracting face, refracted.rs). A pinhole camera records a delta light of irradiance E
//! arriving from the direction of x in one pixel, with the value
//!
//! ```text
//! I = E dA_raster / d(omega)          (= E / (A cos^3 theta) for a camera without scale)
//! ```
//!
//! for a pixel of unit raster area (a box pixel), A the pixel's area on the image plane z = 1 and
//! theta the angle to the optical axis ([`cherenkov_film::Camera::pinhole_view`]; pbrt-v4's pinhole
//! importance We = 1/(A cos^4 theta) times the receiver's cos theta). One view sample chooses a
//! Cherenkov light by power, four wavelengths of its own, a segment by the segment tree's bound for
//! c, and connects it; it also chooses a segment (half the time by the tree's bound for the camera's
//! paraxial image below the face its axis meets, half uniformly) and, if the ray from c toward its
//! midpoint first meets a flat face of a smooth dielectric, connects through that face's plane (c in
//! index 1) at one of its wavelengths chosen uniformly. Both legs are shadow-tested (and attenuated
//! by the media they cross). Every splat is `I / (pmf_light pmf_segment)` (times 4 for the one
//! refracted wavelength), divided by the number of samples of the pass.
//!
//! Scattering particles (`EmittingSegment::scatter`, the physics crate's `cone_spread`): the cone's
//! axis a(t) runs along a Brownian bridge between the walk's mid-step directions. A sample draws one
//! bridge deviation (wavelength independent, as it is the particle's) and every segment it connects
//! uses it: the emitting points solve h(t) = angle(a(t), c - x(t)) - theta(t) = 0 on the segment (a
//! scan over [`SPREAD_SCAN`] sub-intervals refined by the Illinois method; up to two roots), with
//!
//! ```text
//! E = N'(t) / (2 pi r^2 sin(theta) |h'(t)|)
//! ```
//!
//! (r = |c - x|; a fixed axis gives r h' = sin(theta) and E = N'/(2 pi rho sin theta) back). The mean
//! over deviations is the image of the spread emission (a consistent estimator); the spread itself
//! shrinks with the steps. Among a leaf's segments a scattering one is chosen by length over squared
//! distance (positive for all, so every segment that reaches the camera can be chosen), a sharp one
//! by its exact irradiance.
//!
//! Photons never reach a pinhole and camera paths never meet a track, so this light is counted by
//! nothing else. Determinism: sample j of pass k draws from the stream keyed by (seed, k, j,
//! [`VIEW_STREAM`]); samples run in chunks of [`VIEW_CHUNK`] in parallel and their splats are added
//! in chunk order.

use super::connection::{connect_segment, ConePoint, Connector, EmittingSegment};
use super::refracted::{illinois, Plane};
use super::slowing;
use crate::sampler::Sampler;
use crate::scene::RenderScene;
use cherenkov_core::interaction::NONE;
use cherenkov_core::math::{DVec3, Vec2, Vec3};
use cherenkov_core::ray::Ray;
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths, N_WAVELENGTHS};
use cherenkov_film::PixelBounds;
use cherenkov_physics::cone_spread;
use rayon::prelude::*;

/// Last word of the random-number key of a view sample: (seed, pass, sample, this). SPPM's camera
/// and photon streams end in 1 and 2.
pub const VIEW_STREAM: u64 = 3;
/// View samples per parallel task.
pub const VIEW_CHUNK: u64 = 1024;
/// View samples per pass per pixel of the full image ([`samples_per_pass`]).
pub const SAMPLES_PER_PIXEL: f64 = 0.25;

/// Sub-intervals of the root scan for spread cones.
pub const SPREAD_SCAN: usize = 32;

/// One contribution to the image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Splat {
    /// Raster position (pixel (x, y) covers [x, x + 1) x [y, y + 1)).
    pub raster: Vec2,
    /// The wavelength slot it carries.
    pub slot: usize,
    /// The pixel value at that wavelength for this one sample: E dA_raster/d(omega) over the
    /// probabilities of the choices (spectral radiance, as the rest of the image).
    pub value: f32,
    /// The emitting point.
    pub emit: Vec3,
    /// Through a refracting face.
    pub refracted: bool,
    /// The particle's time at the emitting point, ns (`CherenkovLight::emission_time_ns`).
    pub emitted_ns: f64,
    /// The optical length of the legs to the camera at the group index (scene units): the
    /// straight leg in the segment's medium, or the leg to the face in it plus the leg from the
    /// face in vacuum (docs/transient.md).
    pub optical_length: f64,
}

/// The random numbers of one view sample, drawn in this order.
#[derive(Clone, Copy, Debug)]
pub struct ViewNumbers {
    /// Chooses the light.
    pub light: f32,
    /// Places the four wavelengths.
    pub wavelength: f32,
    /// Chooses the segment (the tree's descent and its leaf).
    pub segment: Vec2,
    /// The bridge deviation of scattering particles' cones.
    pub deflection: [f32; 2],
    /// Chooses the segment connected through a face uniformly (x) and its wavelength (y).
    pub refracted: Vec2,
    /// Chooses between the tree and the uniform choice for the face.
    pub face_choice: f32,
    /// The tree's descent for the face.
    pub face_tree: Vec2,
}

impl ViewNumbers {
    /// Draws the numbers of one sample from `s`.
    pub fn draw(s: &mut Sampler) -> ViewNumbers {
        ViewNumbers {
            light: s.get_1d(),
            wavelength: s.get_1d(),
            segment: s.get_2d(),
            deflection: [s.get_1d(), s.get_1d()],
            refracted: s.get_2d(),
            face_choice: s.get_1d(),
            face_tree: s.get_2d(),
        }
    }
}

/// Counts of a view pass.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ViewStats {
    /// Samples taken.
    pub samples: u64,
    /// Splats that landed on the film.
    pub splats: u64,
    /// Shadow rays traced.
    pub shadow_rays: u64,
    /// Refracted connections whose root failed to refine (their light is missing).
    pub failed: u64,
}

impl std::ops::AddAssign for ViewStats {
    fn add_assign(&mut self, o: ViewStats) {
        self.samples += o.samples;
        self.splats += o.splats;
        self.shadow_rays += o.shadow_rays;
        self.failed += o.failed;
    }
}

/// The view samples of one pass for a full image of `width` x `height` pixels:
/// [`SAMPLES_PER_PIXEL`] per pixel, at least [`VIEW_CHUNK`].
pub fn samples_per_pass(width: u32, height: u32) -> u64 {
    ((width as f64 * height as f64 * SAMPLES_PER_PIXEL) as u64).max(VIEW_CHUNK)
}

/// Whether the direct view can be taken: a pinhole perspective camera and a Cherenkov light with a
/// connector (light on the cone only).
pub fn available(scene: &RenderScene) -> bool {
    scene.camera.is_pinhole() && !scene.nee_lights().cherenkov_choice().1.is_empty()
}

/// The emitting points of `seg` (in index `n` at `lambda`, `cm_per_unit` cm per scene unit) toward
/// `p` when the cone's axis along it is `axis(t)` (unit; the scattered particle's direction), with
/// their photons per nm per scene unit^2 normal to the ray, per track: up to two. With `sharp` (the
/// axis is the segment's direction) this is [`connect_segment`]'s one point. Otherwise the points
/// solve h(t) = angle(axis(t), p - x(t)) - theta(t) = 0 (scan and Illinois) and
/// E = N'(t) / (2 pi r^2 sin(theta) |h'(t)|), h' by central differences.
pub fn connect_axis(
    seg: &EmittingSegment,
    axis: impl Fn(f64) -> DVec3,
    sharp: bool,
    (n, lambda, cm_per_unit): (f64, f64, f64),
    p: Vec3,
) -> ([ConePoint; 2], usize) {
    let none = ConePoint {
        t: 0.0,
        point: DVec3::ZERO,
        photons: 0.0,
    };
    let mut out = ([none; 2], 0);
    if sharp {
        if let Some(c) = connect_segment(seg, n, lambda, cm_per_unit, p) {
            out.0[0] = c;
            out.1 = 1;
        }
        return out;
    }
    let len = seg.length as f64;
    if !(len > 0.0) {
        return out;
    }
    let Some(e) = slowing::emission(seg.charge_e, seg.beta_start, seg.beta_end, n, lambda) else {
        return out;
    };
    let (t0, t1) = (e.from * len, e.to * len);
    let slope = (seg.beta_end - seg.beta_start) / len;
    let a = seg.start.as_dvec3();
    let d = seg.dir.as_dvec3();
    let pd = p.as_dvec3();
    let theta_at = |t: f64| (1.0 / ((seg.beta_start + slope * t) * n)).min(1.0).acos();
    let h = |t: f64| {
        let v = pd - (a + t * d);
        let ax = axis(t);
        ax.cross(v).length().atan2(ax.dot(v)) - theta_at(t)
    };
    let half = 0.5 * len;
    let delta = 1e-6 * len;
    let mut prev = (t0, h(t0));
    for k in 1..=SPREAD_SCAN {
        let t = t0 + (t1 - t0) * k as f64 / SPREAD_SCAN as f64;
        let ht = h(t);
        if (prev.1 <= 0.0) != (ht <= 0.0) && prev.1.is_finite() && ht.is_finite() && out.1 < 2 {
            let root = illinois(&h, prev, (t, ht), 1e-13 * (1.0 + len));
            // h' by central differences, one-sided at the kink of the axis (the step's middle) and
            // at the ends of the emitting part.
            let (lo, hi) = if (root - half).abs() < 2.0 * delta {
                if root < half {
                    (root - delta, root)
                } else {
                    (root, root + delta)
                }
            } else {
                ((root - delta).max(t0), (root + delta).min(t1))
            };
            let dh = (h(hi) - h(lo)) / (hi - lo);
            let theta = theta_at(root);
            let sin = theta.sin();
            let x = a + root * d;
            let r = (pd - x).length();
            let frac = if e.to > e.from {
                ((root / len - e.from) / (e.to - e.from)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let per_unit = (e.yield_from + (e.yield_to - e.yield_from) * frac) * cm_per_unit;
            let photons = per_unit / (2.0 * std::f64::consts::PI * r * r * sin * dh.abs());
            if hi > lo && sin > 1e-9 && photons.is_finite() && photons > 0.0 {
                out.0[out.1] = ConePoint {
                    t: root,
                    point: x,
                    photons,
                };
                out.1 += 1;
            }
        }
        prev = (t, ht);
    }
    out
}

/// The refracted connections of `seg` (in index `n2` at `lambda`) to `p` (index `n1`) through
/// `plane` when the cone's axis along the segment is `axis(t)`: refracted.rs's solution for a
/// scattering or slowing particle. The roots of c(t) = axis(t) . w2(t) - cos(theta(t)) (w2 from x(t)
/// toward the Snell point of the plane) on the emitting part below the plane, by a scan over
/// [`SPREAD_SCAN`] sub-intervals and the Illinois method (up to two), and
/// E = N'(t) T / (2 pi |dF/dt x dF/dphi|) with F the photon of (t, phi) on the cone about axis(t)
/// traced to the plane, refracted and continued to the plane through p normal to its arrival
/// (central differences). Returns (points as refracted.rs's, any root failed).
#[allow(clippy::too_many_arguments)]
pub fn connect_refracted_axis(
    seg: &EmittingSegment,
    axis: impl Fn(f64) -> DVec3,
    (n2, n1, lambda, cm_per_unit): (f64, f64, f64, f64),
    plane: &Plane,
    p: DVec3,
) -> ([super::refracted::RefractedPoint; 2], usize, bool) {
    use super::refracted::{fresnel, snell_point, RefractedPoint};
    let mut out = ([RefractedPoint::default(); 2], 0, false);
    let len = seg.length as f64;
    if !(len > 0.0) || !(n1 > 0.0) || !(n2 > 0.0) {
        return out;
    }
    let Some(e) = slowing::emission(seg.charge_e, seg.beta_start, seg.beta_end, n2, lambda) else {
        return out;
    };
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
    let d = seg.dir.as_dvec3();
    // The emitting part strictly below the plane.
    let (mut t0, mut t1) = (e.from * len, e.to * len);
    let (h0, hd) = ((a - q0).dot(nrm), d.dot(nrm));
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
    let slope = (seg.beta_end - seg.beta_start) / len;
    let cos_at = |t: f64| (1.0 / ((seg.beta_start + slope * t) * n2)).min(1.0);
    let c = |t: f64| {
        let x = a + t * d;
        let y = snell_point(x, p, q0, nrm, n1, n2);
        axis(t).dot((y - x).normalize()) - cos_at(t)
    };
    let frame = |ax: DVec3| {
        let r = if ax.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
        let b1 = ax.cross(r).normalize();
        (b1, ax.cross(b1))
    };
    let mut prev = (t0, c(t0));
    for k in 1..=SPREAD_SCAN {
        let t = t0 + (t1 - t0) * k as f64 / SPREAD_SCAN as f64;
        let ct = c(t);
        if (prev.1 <= 0.0) != (ct <= 0.0) && prev.1.is_finite() && ct.is_finite() && out.1 < 2 {
            let root = illinois(&c, prev, (t, ct), 1e-13 * (1.0 + len));
            let x = a + root * d;
            let y = snell_point(x, p, q0, nrm, n1, n2);
            let w2 = (y - x).normalize();
            let ax = axis(root);
            let (b1, b2) = frame(ax);
            let phi = w2.dot(b2).atan2(w2.dot(b1));
            let arriving = (p - y).normalize();
            let trace = |t: f64, phi: f64| -> Option<(DVec3, f64)> {
                let x = a + t * d;
                let ax = axis(t);
                let (b1, b2) = frame(ax);
                let cos = cos_at(t);
                let sin = (1.0 - cos * cos).max(0.0).sqrt();
                let w = cos * ax + sin * (phi.cos() * b1 + phi.sin() * b2);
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
                let wt = (w - cos_i * nrm) / eta + (1.0 - sin2_t).sqrt() * nrm;
                let r = (p - y).dot(arriving) / wt.dot(arriving);
                Some((y + r * wt, cos_i))
            };
            let found = (|| {
                let (q, cos_i) = trace(root, phi)?;
                if !((q - p).length() <= 1e-6 * scale) {
                    return None;
                }
                let ht = (1e-6 * scale).min(0.25 * (t1 - t0));
                let (lo, hi) = ((root - ht).max(t0), (root + ht).min(t1));
                let dt = (trace(hi, phi)?.0 - trace(lo, phi)?.0) / (hi - lo);
                let hphi = 1e-6;
                let dphi = (trace(root, phi + hphi)?.0 - trace(root, phi - hphi)?.0) / (2.0 * hphi);
                let det = dt.cross(dphi).length();
                (det > 0.0 && det.is_finite()).then_some((cos_i, det))
            })();
            match found {
                Some((cos_i, det)) => {
                    let frac = if e.to > e.from {
                        ((root / len - e.from) / (e.to - e.from)).clamp(0.0, 1.0)
                    } else {
                        0.0
                    };
                    let per_unit =
                        (e.yield_from + (e.yield_to - e.yield_from) * frac) * cm_per_unit;
                    let transmittance = 1.0 - fresnel(cos_i, n2, n1);
                    let photons = per_unit * transmittance / (2.0 * std::f64::consts::PI * det);
                    if photons > 0.0 && photons.is_finite() {
                        out.0[out.1] = RefractedPoint {
                            t: root,
                            emit: x,
                            on_plane: y,
                            arriving,
                            transmittance,
                            photons,
                        };
                        out.1 += 1;
                    }
                }
                None => out.2 = true,
            }
        }
        prev = (t, ct);
    }
    out
}

/// The connections of segment `i` of `c` to `p` at the carried wavelengths of `w` with the bridge
/// deviation drawn from `u`: per wavelength up to two points with irradiances (spectral power per
/// scene unit^2).
#[inline]
fn connect_view(
    c: &Connector,
    i: usize,
    p: Vec3,
    w: &SampledWavelengths,
    u: [f32; 2],
) -> [([ConePoint; 2], usize); N_WAVELENGTHS] {
    let seg = &c.segments()[i];
    let sharp = seg.scatter.is_sharp();
    let bridge = seg.scatter.bridge(seg.dir, seg.length);
    let g = cone_spread::sample_normal2([u[0] as f64, u[1] as f64]);
    let axis = |t: f64| {
        let v = bridge.axis_at(t, g);
        DVec3::new(v[0], v[1], v[2])
    };
    std::array::from_fn(|k| {
        let none = (
            [ConePoint {
                t: 0.0,
                point: DVec3::ZERO,
                photons: 0.0,
            }; 2],
            0,
        );
        if !(w.pdf[k] > 0.0) {
            return none;
        }
        let lambda = w.lambda[k] as f64;
        let Some(n) = c.index_n(i, lambda) else {
            return none;
        };
        let (mut pts, count) = connect_axis(seg, axis, sharp, (n, lambda, c.cm_per_unit()), p);
        for pt in &mut pts[..count] {
            pt.photons *= c.watts_nm() / lambda;
        }
        (pts, count)
    })
}

/// The weight of segment `i` among its leaf's for a receiver at `p`: its irradiance there for a
/// sharp cone, length over squared distance for a scattering particle's (positive for every
/// segment, so every one that reaches the receiver can be chosen; only the chosen one is
/// connected).
fn leaf_weight(c: &Connector, i: usize, p: Vec3, w: &SampledWavelengths, u: [f32; 2]) -> f64 {
    let seg = &c.segments()[i];
    if !seg.scatter.is_sharp() {
        let mid = seg.start + seg.dir * (0.5 * seg.length);
        return seg.length as f64 / (mid - p).length_squared().max(1e-30) as f64;
    }
    connect_view(c, i, p, w, u)
        .iter()
        .map(|(pts, n)| pts[..*n].iter().map(|q| q.photons).sum::<f64>())
        .sum()
}

/// A flat face of a smooth dielectric: the plane of `hit` if its material is one (shading normal
/// = geometric normal, specular transmission, nothing diffuse).
fn flat_dielectric(
    scene: &RenderScene,
    hit: &cherenkov_core::SurfaceHit,
    w: &SampledWavelengths,
) -> Option<Plane> {
    use cherenkov_shading::BsdfFlags;
    if hit.material == NONE || (hit.ns - hit.ng).length_squared() > 1e-10 {
        return None;
    }
    let mut wl = *w;
    let face = scene.materials.bsdf(hit.material, hit, &mut wl, 0.5);
    let specular = BsdfFlags(BsdfFlags::SPECULAR.0 | BsdfFlags::TRANSMISSION.0);
    if !face.flags().contains(specular) || face.flags().contains(BsdfFlags::DIFFUSE) {
        return None;
    }
    Some(Plane {
        point: hit.p.as_dvec3(),
        normal: hit.ng.as_dvec3(),
    })
}

/// Where the camera at `cam` appears from below the flat dielectric face its optical axis meets
/// first (the paraxial image across a plane: n times its height above it, n the index around the
/// light's first segment at 550 nm), for choosing the segments to connect through a face; `None`
/// without such a face.
fn apparent_camera(
    scene: &RenderScene,
    c: &Connector,
    cam: Vec3,
    w: &SampledWavelengths,
    stats: &mut ViewStats,
) -> Option<Vec3> {
    stats.shadow_rays += 1;
    let axis = Ray {
        o: cam,
        d: scene.camera.forward(),
        t_max: f32::INFINITY,
    };
    let hit = scene.intersect(&axis)?;
    let plane = flat_dielectric(scene, &hit, w)?;
    let n = c.index_n(0, 550.0)?;
    let nrm = plane.normal;
    let h = (cam.as_dvec3() - plane.point).dot(nrm);
    let foot = cam.as_dvec3() - h * nrm;
    Some((foot + n * h * nrm).as_vec3())
}

/// Whether the straight leg from the camera at `o` to `x` is open, and its transmittance (media).
fn leg(
    scene: &RenderScene,
    o: Vec3,
    x: Vec3,
    w: &SampledWavelengths,
    sampler: &mut Sampler,
    stats: &mut ViewStats,
) -> Option<SampledSpectrum> {
    stats.shadow_rays += 1;
    if scene.has_media() {
        let tr = scene.transmittance_between(o, Vec3::ZERO, scene.camera_medium, x, w, sampler);
        return (!tr.is_black()).then_some(tr);
    }
    let ray = Ray {
        o,
        d: x - o,
        t_max: 1.0 - 1e-4,
    };
    (!scene.occluded(&ray)).then_some(SampledSpectrum::one())
}

/// The splats of one view sample with the numbers `u` at wavelengths `w`, handed to `emit`;
/// `sampler` serves the transmittance estimates of grid media.
pub fn sample_splats(
    scene: &RenderScene,
    w: &SampledWavelengths,
    u: &ViewNumbers,
    sampler: &mut Sampler,
    stats: &mut ViewStats,
    emit: &mut impl FnMut(Splat),
) {
    stats.samples += 1;
    let nee = scene.nee_lights();
    let (choice, lights) = nee.cherenkov_choice();
    if lights.is_empty() || !scene.camera.is_pinhole() {
        return;
    }
    let (k, pmf_light, _) = choice.sample_discrete(u.light);
    let Some(c) = nee.connectors[lights[k]].as_ref() else {
        return;
    };
    if !(pmf_light > 0.0) {
        return;
    }
    let light = match &scene.lights[lights[k]] {
        crate::light::Light::Cherenkov(l) => Some(l),
        _ => None,
    };
    let emitted =
        |i: usize, x: Vec3| light.map_or(0.0, |l| l.emission_time_ns(c.source(i).unwrap_or(0), x));
    let cam = scene.camera.position();
    // Straight legs: a segment by the tree's bound, among a leaf's in proportion to its irradiance
    // at the camera with this sample's deflection.
    let weight = |i: usize| leaf_weight(c, i, cam, w, u.deflection);
    if let Some((i, pmf)) = c.choose(cam, u.segment, weight) {
        let found = connect_view(c, i, cam, w, u.deflection);
        let scale = 1.0 / (pmf_light as f64 * pmf as f64);
        // One shadow ray per distinct point (wavelengths share it in a medium of constant index).
        let mut last: Option<(DVec3, Option<SampledSpectrum>)> = None;
        for (slot, (pts, count)) in found.iter().enumerate() {
            for pt in &pts[..*count] {
                let x = pt.point.as_vec3();
                let Some((raster, per_sr)) = scene.camera.pinhole_view(x) else {
                    continue;
                };
                let tr = match last {
                    Some((q, tr)) if q == pt.point => tr,
                    _ => {
                        let tr = leg(scene, cam, x, w, sampler, stats);
                        last = Some((pt.point, tr));
                        tr
                    }
                };
                let Some(tr) = tr else {
                    continue;
                };
                let value = (pt.photons * per_sr as f64 * scale) as f32 * tr[slot];
                if value > 0.0 && value.is_finite() {
                    let ng = c.group_index(i, w.lambda[slot] as f64).unwrap_or(1.0);
                    emit(Splat {
                        raster,
                        slot,
                        value,
                        emit: x,
                        refracted: false,
                        emitted_ns: emitted(i, x),
                        optical_length: (cam - x).length() as f64 * ng,
                    });
                }
            }
        }
    }
    through_face(scene, (c, light), w, u, pmf_light, sampler, stats, emit);
}

/// The refracted half of a view sample: a segment chosen uniformly, connected through the flat
/// dielectric face the ray from the camera toward its midpoint meets first (if it is one), at one
/// of the carried wavelengths chosen uniformly.
#[allow(clippy::too_many_arguments)]
fn through_face(
    scene: &RenderScene,
    (c, light): (&Connector, Option<&super::CherenkovLight>),
    w: &SampledWavelengths,
    u: &ViewNumbers,
    pmf_light: f32,
    sampler: &mut Sampler,
    stats: &mut ViewStats,
    emit: &mut impl FnMut(Splat),
) {
    let count = c.segments().len();
    if count == 0 {
        return;
    }
    let cam = scene.camera.position();
    // The segment: half the time by the segment tree's bound for the camera's paraxial image below
    // the face its axis meets (if any), half the time uniformly; its probability is the mixture's,
    // positive for every segment.
    let uniform = 1.0 / count as f64;
    let apparent = apparent_camera(scene, c, cam, w, stats);
    let (j, pmf) = match apparent {
        Some(pv) => {
            let weight = |i: usize| leaf_weight(c, i, pv, w, u.deflection);
            let j = if u.face_choice < 0.5 {
                c.choose(pv, u.face_tree, weight).map(|(j, _)| j)
            } else {
                Some(((u.refracted.x * count as f32) as usize).min(count - 1))
            };
            let Some(j) = j else {
                return;
            };
            (j, 0.5 * c.choose_pmf(pv, j, weight) as f64 + 0.5 * uniform)
        }
        None => (
            ((u.refracted.x * count as f32) as usize).min(count - 1),
            uniform,
        ),
    };
    let seg = c.segments()[j];
    let mid = seg.start + seg.dir * (0.5 * seg.length);
    stats.shadow_rays += 1;
    let toward = Ray {
        o: cam,
        d: mid - cam,
        t_max: 1.0 - 1e-4,
    };
    let Some(hit) = scene.intersect(&toward) else {
        return;
    };
    let Some(plane) = flat_dielectric(scene, &hit, w) else {
        return;
    };
    // One of the carried wavelengths, chosen uniformly (a refracted solve is the costly part of a
    // sample): its splat counts for all of them.
    let carried = (0..N_WAVELENGTHS).filter(|&k| w.pdf[k] > 0.0).count();
    if carried == 0 {
        return;
    }
    let pick = ((u.refracted.y * carried as f32) as usize).min(carried - 1);
    let Some(slot) = (0..N_WAVELENGTHS).filter(|&k| w.pdf[k] > 0.0).nth(pick) else {
        return;
    };
    let scale = carried as f64 / (pmf * pmf_light as f64);
    {
        let lambda = w.lambda[slot] as f64;
        let mut r = super::refracted::Refracted::default();
        if seg.scatter.is_sharp() && seg.beta_start == seg.beta_end {
            r = c.connect_refracted(j, cam, lambda, 1.0, &plane);
        } else if let Some(n2) = c.index_n(j, lambda) {
            // A scattering or slowing particle: the cone about its bridge axis.
            let bridge = seg.scatter.bridge(seg.dir, seg.length);
            let g = cone_spread::sample_normal2([u.deflection[0] as f64, u.deflection[1] as f64]);
            let axis = |t: f64| {
                let v = bridge.axis_at(t, g);
                DVec3::new(v[0], v[1], v[2])
            };
            let (pts, count, failed) = connect_refracted_axis(
                &seg,
                axis,
                (n2, 1.0, lambda, c.cm_per_unit()),
                &plane,
                cam.as_dvec3(),
            );
            for (k, pt) in pts[..count].iter().enumerate() {
                r.points[k] = *pt;
                r.points[k].photons *= c.watts_nm() / lambda;
            }
            r.count = count;
            r.failed = failed;
        }
        if r.failed {
            stats.failed += 1;
        }
        for pt in &r.points[..r.count] {
            let y = pt.on_plane.as_vec3();
            let e = pt.emit.as_vec3();
            let Some((raster, per_sr)) = scene.camera.pinhole_view(y) else {
                continue;
            };
            // The leg from the camera must meet the face's plane at y (not pass beside the face).
            stats.shadow_rays += 2;
            let to_y = Ray {
                o: cam,
                d: y - cam,
                t_max: 1.0 + 1e-3,
            };
            let Some(at) = scene.intersect(&to_y) else {
                continue;
            };
            let tol = 1e-4 * (1.0 + (y - cam).length());
            if (at.p - y).length() > tol || at.ng.dot(hit.ng).abs() < 1.0 - 1e-5 {
                continue;
            }
            let mut tr = SampledSpectrum::one();
            if scene.has_media() {
                let before = y + (cam - y) * 1e-4;
                tr = scene.transmittance_between(
                    cam,
                    Vec3::ZERO,
                    scene.camera_medium,
                    before,
                    w,
                    sampler,
                );
                let inside = scene.medium_at(e);
                let after = y + (e - y) * 1e-4;
                tr *= scene.transmittance_between(e, Vec3::ZERO, inside, after, w, sampler);
            } else {
                let from_track = Ray {
                    o: e,
                    d: y - e,
                    t_max: 1.0 - 1e-4,
                };
                if scene.occluded(&from_track) {
                    continue;
                }
            }
            let value = (pt.photons * per_sr as f64 * scale) as f32 * tr[slot];
            if value > 0.0 && value.is_finite() {
                let ng = c.group_index(j, lambda).unwrap_or(1.0);
                emit(Splat {
                    raster,
                    slot,
                    value,
                    emit: e,
                    refracted: true,
                    emitted_ns: light
                        .map_or(0.0, |l| l.emission_time_ns(c.source(j).unwrap_or(0), e)),
                    optical_length: (e - y).length() as f64 * ng + (y - cam).length() as f64,
                });
            }
        }
    }
}

/// The splats of one chunk of samples: (pixel index, linear sRGB, emission time ns, optical
/// length of the legs to the camera), in sample order.
type ChunkSplats = Vec<(usize, [f32; 3], f64, f64)>;

/// Adds `samples` view samples of pass `pass` (an SPPM iteration, a path-traced sample index)
/// under `seed` to `out`, the linear sRGB of the pixels of `bounds` in row-major order: each splat
/// divided by `samples`, converted with its sample's wavelengths. Deterministic for any thread
/// count. With `time` (a time-resolved render, docs/transient.md) it also pushes every splat with its
/// time: the particle's time at the emitting point plus the legs to the camera at the
/// group index, or unwarped the emission time alone (the camera sees the track itself, directly
/// or through a face).
pub fn add_view(
    scene: &RenderScene,
    seed: u64,
    pass: u64,
    samples: u64,
    bounds: PixelBounds,
    out: &mut [[f32; 3]],
    time: Option<(
        &crate::transient::TransientSetup,
        &mut Vec<crate::transient::ViewArrival>,
    )>,
) -> ViewStats {
    let mut stats = ViewStats::default();
    if samples == 0 || !available(scene) {
        return stats;
    }
    let inv = 1.0 / samples as f64;
    let chunks = samples.div_ceil(VIEW_CHUNK);
    let parts: Vec<(ChunkSplats, ViewStats)> = (0..chunks as usize)
        .into_par_iter()
        .with_max_len(1)
        .map(|chunk| {
            let chunk = chunk as u64;
            let mut splats = Vec::new();
            let mut st = ViewStats::default();
            for j in chunk * VIEW_CHUNK..((chunk + 1) * VIEW_CHUNK).min(samples) {
                let mut sampler = Sampler::for_key(&[seed, pass, j, VIEW_STREAM]);
                let u = ViewNumbers::draw(&mut sampler);
                let w = SampledWavelengths::sample_visible(u.wavelength);
                sample_splats(scene, &w, &u, &mut sampler, &mut st, &mut |s| {
                    let (x, y) = (s.raster.x.floor(), s.raster.y.floor());
                    if !(x >= 0.0 && y >= 0.0) {
                        return;
                    }
                    if let Some(i) = bounds.index_of(x as u32, y as u32) {
                        let mut l = SampledSpectrum::zero();
                        l[s.slot] = (s.value as f64 * inv) as f32;
                        let rgb = crate::color::to_linear_srgb(l, &w);
                        splats.push((i, rgb, s.emitted_ns, s.optical_length));
                    }
                });
            }
            st.splats = splats.len() as u64;
            (splats, st)
        })
        .collect();
    let mut time = time;
    for (splats, st) in parts {
        for (i, rgb, emitted, optical) in splats {
            for (o, v) in out[i].iter_mut().zip(rgb) {
                *o += v;
            }
            if let Some((setup, list)) = time.as_mut() {
                let t_ns = if setup.unwarped {
                    emitted
                } else {
                    emitted + optical * setup.ns_per_unit()
                };
                list.push(crate::transient::ViewArrival {
                    pixel: i as u32,
                    rgb,
                    t_ns,
                });
            }
        }
        stats += st;
    }
    stats
}

/// The image of `samples` view samples of pass `pass` alone (linear sRGB over `bounds`), for
/// tests and studies.
pub fn view_image(
    scene: &RenderScene,
    seed: u64,
    pass: u64,
    samples: u64,
    bounds: PixelBounds,
) -> (Vec<[f32; 3]>, ViewStats) {
    let mut out = vec![[0.0f32; 3]; bounds.area()];
    let stats = add_view(scene, seed, pass, samples, bounds, &mut out, None);
    (out, stats)
}
