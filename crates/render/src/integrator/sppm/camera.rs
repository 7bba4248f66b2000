//! The camera pass: one camera path per pixel, its direct light and its visible point (the first vertex
//! whose BSDF has a non-specular part), and the compact keys and grid the photon pass searches.

use super::wavelengths::bsdf_at;
use super::Iteration;
use crate::integrator::grid::VisiblePointGrid;
use crate::light::sampling::{connect_cherenkov, estimate_direct, ShadingPoint};
use crate::light::Light;
use crate::sampler::Sampler;
use crate::scene::RenderScene;
use cherenkov_core::interaction::NONE;
use cherenkov_core::math::{Vec2, Vec3};
use cherenkov_core::ray::{spawn_ray, Ray};
use cherenkov_core::rng::hash_key;
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths};
use cherenkov_core::SurfaceHit;
use cherenkov_film::PixelBounds;
use cherenkov_shading::{Bsdf, TransportMode};
use rayon::prelude::*;

/// Pixels per parallel task of the camera pass (at least): a camera path is short work, so tasks of a
/// few dozen pixels keep rayon's scheduling cost small. Any value gives the same image.
const CAMERA_PIXELS_PER_TASK: usize = 64;

/// A camera path's first non-specular vertex. Its BSDF is not stored (at 280 bytes it was most of the
/// visible point, and most visible points are Lambertian, whose value the key holds): the hit and the
/// material's random number are, and [`VisiblePoint::bsdf`] makes the same BSDF again where a photon
/// needs the general evaluation.
#[derive(Clone, Debug)]
pub(super) struct VisiblePoint {
    /// The surface hit the BSDF was made at.
    pub(super) hit: SurfaceHit,
    /// Geometric normal facing the camera side.
    pub(super) n_face: Vec3,
    pub(super) wo: Vec3,
    pub(super) beta: SampledSpectrum,
    /// What the key needs of the BSDF: its Lambertian value and shading normal, if it is one.
    lambert: Option<(SampledSpectrum, Vec3)>,
    /// The BSDF's geometric normal is not perpendicular to `wo`.
    wo_off_plane: bool,
    /// The BSDF transmits.
    transmits: bool,
    /// The random number the material was evaluated with.
    u_mat: f32,
    /// Camera-path vertex index of this point (1 = first hit).
    pub(super) depth: u32,
    /// Travel time of the camera sub-path from the point to the camera, ns (transient renders;
    /// 0 otherwise).
    pub(super) time: f32,
}

impl VisiblePoint {
    /// The visible point at `hit`, where the camera path arrived from `wo` with throughput `beta`
    /// and the material made `bsdf` with random number `u_mat`.
    pub(super) fn new(
        hit: &SurfaceHit,
        (bsdf, u_mat): (&Bsdf, f32),
        wo: Vec3,
        beta: SampledSpectrum,
        depth: u32,
        time: f32,
    ) -> Self {
        let n_face = if hit.ng.dot(wo) >= 0.0 {
            hit.ng
        } else {
            -hit.ng
        };
        VisiblePoint {
            hit: *hit,
            n_face,
            wo,
            beta,
            lambert: bsdf.lambertian(),
            wo_off_plane: bsdf.geometric_normal().dot(wo) != 0.0,
            transmits: bsdf.flags().is_transmissive(),
            u_mat,
            depth,
            time,
        }
    }

    /// The point's BSDF at the iteration's wavelengths `w`: the one the camera pass made (the
    /// material is a pure function of the hit, the wavelengths and `u_mat`).
    pub(super) fn bsdf(&self, scene: &RenderScene, w: &SampledWavelengths) -> Bsdf {
        let mut wl = *w;
        scene
            .materials
            .bsdf(self.hit.material, &self.hit, &mut wl, self.u_mat)
    }
}

/// What a photon needs to know of a visible point before evaluating its BSDF: compact (64 bytes), so
/// the candidate loop of the photon pass touches little memory. Most visible points are Lambertian,
/// and for them the key holds the BSDF's value too, so the full visible point is never touched.
#[derive(Clone, Copy, Debug)]
pub(super) struct VisiblePointKey {
    pub(super) p: Vec3,
    /// Squared search radius; 0 where the pixel has no visible point.
    pub(super) r2: f32,
    pub(super) n_face: Vec3,
    pub(super) depth: u32,
    /// Shading normal turned to the camera's side (Lambertian points only).
    pub(super) ns_face: Vec3,
    /// The BSDF is Lambertian with value `f`.
    pub(super) lambertian: bool,
    /// The BSDF transmits: photons arriving from the far side of the surface count.
    pub(super) transmits: bool,
    pub(super) f: SampledSpectrum,
}

/// The key of a pixel without a visible point: photons never deposit there.
pub(super) const NO_VISIBLE_POINT: VisiblePointKey = VisiblePointKey {
    p: Vec3::ZERO,
    r2: 0.0,
    n_face: Vec3::ZERO,
    depth: u32::MAX / 2,
    ns_face: Vec3::ZERO,
    lambertian: false,
    transmits: false,
    f: SampledSpectrum::zero(),
};

/// The camera pass's output that the photon pass reads: per pixel the visible point (if any) and its
/// key, and the grid over the keys. Allocated once per render and refilled by every iteration.
pub(super) struct VisiblePoints {
    /// Per pixel, the visible point of this iteration's camera path.
    pub(super) vps: Vec<Option<VisiblePoint>>,
    /// Per pixel, the visible point's key ([`NO_VISIBLE_POINT`] where there is none).
    pub(super) keys: Vec<VisiblePointKey>,
    /// Per pixel, the key's position and squared radius `[x, y, z, r2]`: the 16 bytes the photon
    /// pass reads for every candidate (most fail the distance test and need nothing else).
    pub(super) spheres: Vec<[f32; 4]>,
    /// Grid over the keys' search spheres.
    pub(super) grid: VisiblePointGrid,
}

impl VisiblePoints {
    /// Buffers for `npix` pixels.
    pub(super) fn new(npix: usize) -> Self {
        VisiblePoints {
            vps: vec![None; npix],
            keys: vec![NO_VISIBLE_POINT; npix],
            spheres: vec![[0.0; 4]; npix],
            grid: VisiblePointGrid::default(),
        }
    }

    /// Makes the keys of this iteration's visible points, pixel `i`'s with squared radius `r2_of(i)`,
    /// and rebuilds the grid over them; returns the grid's entry count.
    pub(super) fn rebuild(&mut self, r2_of: impl Fn(usize) -> f32 + Sync) -> usize {
        self.keys
            .par_iter_mut()
            .zip(self.spheres.par_iter_mut())
            .zip(self.vps.par_iter())
            .enumerate()
            .with_min_len(KEY_PIXELS_PER_TASK)
            .with_max_len(KEY_PIXELS_PER_TASK)
            .for_each(|(i, ((k, s), v))| {
                *k = match v {
                    Some(v) => key_of(v, r2_of(i)),
                    None => NO_VISIBLE_POINT,
                };
                *s = [k.p.x, k.p.y, k.p.z, k.r2];
            });
        let spheres = &self.spheres;
        self.grid.rebuild(spheres.len(), |i| {
            let s = spheres[i];
            (Vec3::new(s[0], s[1], s[2]), s[3].sqrt())
        });
        self.grid.entry_count()
    }
}

/// Pixels per parallel task when the keys are made (at least). Any value gives the same keys.
const KEY_PIXELS_PER_TASK: usize = 1024;

/// The key of visible point `v` with squared search radius `r2`.
fn key_of(v: &VisiblePoint, r2: f32) -> VisiblePointKey {
    let (f, ns) = v.lambert.unwrap_or((SampledSpectrum::zero(), Vec3::ZERO));
    // Lambertian only if the shading normal's and the geometric normal's sides agree
    // for wo (otherwise the general path decides).
    let ns_face = if ns.dot(v.wo) >= 0.0 { ns } else { -ns };
    VisiblePointKey {
        p: v.hit.p,
        r2,
        n_face: v.n_face,
        depth: v.depth,
        ns_face,
        lambertian: v.lambert.is_some() && v.wo_off_plane,
        transmits: v.transmits,
        f,
    }
}

/// Camera pass over the pixels of `b` in parallel: pixel `i` (row-major) gets its direct estimate in
/// `lds[i]`, the part of it made at wavelengths of its own in `direct_rgb[i]` (linear sRGB; the
/// connection to Cherenkov cones, [`cherenkov_direct`]) and its visible point in `vps[i]`.
pub(super) fn camera_pass(
    ctx: &Iteration,
    b: PixelBounds,
    lds: &mut [SampledSpectrum],
    direct_rgb: &mut [[f32; 3]],
    vps: &mut [Option<VisiblePoint>],
) {
    lds.par_iter_mut()
        .zip(direct_rgb.par_iter_mut())
        .zip(vps.par_iter_mut())
        .enumerate()
        .with_min_len(CAMERA_PIXELS_PER_TASK)
        .with_max_len(CAMERA_PIXELS_PER_TASK)
        .for_each(|(i, ((ld, rgb), vp))| {
            let (x, y) = super::pixel_at(b, i);
            (*ld, *rgb, *vp) = camera_path(ctx, x, y);
        });
}

/// The direct light of Cherenkov lights at a camera vertex by connecting to their cones (SPPM with
/// the connection): (in the iteration's wavelengths, in linear sRGB). Where the throughput `beta` is
/// the same at every wavelength and no wavelength was singled out on the way (nothing along the
/// camera path depends on the wavelength), the connection is made at wavelengths of the pixel's own
/// (stratified over the iterations: the base-2 radical inverse of the iteration shifted by a hash
/// of the seed and the pixel), with the BSDF evaluated there again with `u_mat`: the rings of a
/// dispersive medium then average over many wavelengths per pixel instead of the iteration's four
/// (the image of one iteration is four sharp rings otherwise). Elsewhere it is made at the
/// iteration's.
fn cherenkov_direct(
    ctx: &Iteration,
    (x, y): (u32, u32),
    hit: &cherenkov_core::SurfaceHit,
    sp: &ShadingPoint,
    (beta, single): (SampledSpectrum, bool),
    u_mat: f32,
    sampler: &mut Sampler,
) -> (SampledSpectrum, [f32; 3]) {
    let scene = ctx.scene;
    let shift = hash_key(&[
        ctx.settings.seed,
        ((y as u64) << 32) | x as u64,
        PIXEL_WAVELENGTHS,
    ]);
    let bits = ctx.index.reverse_bits().wrapping_add((shift >> 32) as u32);
    let u_lambda = (bits as f32 / 4_294_967_296.0).min(1.0 - f32::EPSILON / 2.0);
    let flat = (1..beta.0.len()).all(|k| beta[k] == beta[0]);
    if flat && !single {
        let mut wl = SampledWavelengths::sample_visible(u_lambda);
        let bsdf = scene.materials.bsdf(hit.material, hit, &mut wl, u_mat);
        if !wl.secondary_terminated() {
            let own = ShadingPoint {
                hit,
                wo: sp.wo,
                bsdf: &bsdf,
            };
            let l = connect_cherenkov(scene, &own, &wl, ctx.near, sampler);
            let rgb = if l.is_black() {
                [0.0; 3]
            } else {
                crate::color::to_linear_srgb(beta * l, &wl)
            };
            return (SampledSpectrum::zero(), rgb);
        }
    }
    // Wavelengths the throughput dropped (a dispersive event kept one) need no shadow rays.
    let mut w = *ctx.w;
    for k in 0..beta.0.len() {
        if beta[k] == 0.0 {
            w.pdf[k] = 0.0;
        }
    }
    (
        beta * connect_cherenkov(scene, sp, &w, ctx.near, sampler),
        [0.0; 3],
    )
}

/// Glossy lobes narrower than this (microfacet alpha) make no visible point: photons would have to arrive
/// inside the lobe to be seen there, which they practically never do (a `substrate` floor of alpha 0.001
/// came out 15-24 % too dark), so the camera path samples them instead.
pub const SHARP_GLOSSY_ALPHA: f32 = 0.01;

/// Last word of the key of a pixel's wavelength shift for the connection: "CONE" in ASCII.
const PIXEL_WAVELENGTHS: u64 = 0x434f_4e45;

/// Camera pass for one pixel: the direct estimate (and its part in linear sRGB) and the visible
/// point, if any.
fn camera_path(
    ctx: &Iteration,
    x: u32,
    y: u32,
) -> (SampledSpectrum, [f32; 3], Option<VisiblePoint>) {
    let Iteration {
        scene,
        settings,
        w,
        index: iteration,
        ..
    } = *ctx;
    let mut sampler = super::camera_sampler(settings.seed, iteration, x, y);
    let fs = scene.filter.sample(sampler.get_2d());
    let p_raster = Vec2::new(x as f32 + 0.5, y as f32 + 0.5) + fs.offset;
    let mut ray: Ray = scene.camera.generate_ray(p_raster, sampler.get_2d());
    let mut beta = SampledSpectrum::splat(fs.weight);
    let mut ld = SampledSpectrum::zero();
    let mut rgb = [0.0f32; 3];
    let connects = settings.cherenkov.connects();
    let mut single = false;
    let mut depth = 0u32;
    let mut specular = true;
    // A transient render's camera clock (time.rs), at the camera's wavelength (slot 0).
    let mut clock = ctx.time.map(|t| t.camera_clock(w.lambda[0]));
    loop {
        let Some(hit) = scene.intersect_surface(&ray) else {
            // After a specular chain the full emission counts; after a sharp glossy bounce its
            // direct light (MIS over light and BSDF samples) already holds it.
            if specular {
                for &i in &scene.infinite_lights {
                    ld += beta * scene.lights[i].le_escaped(ray.d, w);
                }
            }
            break;
        };
        let wo = -ray.d.normalize();
        if let (Some(c), Some(setup)) = (clock.as_mut(), ctx.time) {
            c.leg(setup, ray.o, hit.p);
        }
        if hit.light != NONE && specular {
            if let Light::Area(area) = &scene.lights[hit.light as usize] {
                ld += beta * area.l(hit.ng, wo, w);
            }
        }
        if depth == settings.max_depth {
            break;
        }
        depth += 1;
        let u = sampler.get_1d();
        let bsdf = bsdf_at(scene, &hit, w, &mut single, &mut beta, u);
        // A glossy lobe too sharp for a density estimate to resolve is followed like a specular one
        // (after its direct light), as pbrt-v3's SPPM follows glossy surfaces; at the last bounce
        // the visible point is made anyway.
        let sharp = depth < settings.max_depth
            && bsdf
                .sharpest_glossy_alpha()
                .is_some_and(|a| a < SHARP_GLOSSY_ALPHA);
        let sp = ShadingPoint {
            hit: &hit,
            wo,
            bsdf: &bsdf,
        };
        if sharp || bsdf.flags().has_non_specular() {
            ld += beta * estimate_direct(scene, &sp, w, &mut sampler, false);
            if connects {
                let (l, c) =
                    cherenkov_direct(ctx, (x, y), &hit, &sp, (beta, single), u, &mut sampler);
                ld += l;
                for (acc, v) in rgb.iter_mut().zip(c) {
                    *acc += v;
                }
            }
        }
        if !sharp && bsdf.flags().has_non_specular() {
            let time = clock.map_or(0.0, |c| c.t as f32);
            let vp = VisiblePoint::new(&hit, (&bsdf, u), wo, beta, depth, time);
            return (ld, rgb, Some(vp));
        }
        let (uc, u2) = (sampler.get_1d(), sampler.get_2d());
        let Some(bs) = bsdf.sample_f(wo, uc, u2, TransportMode::Radiance) else {
            break;
        };
        if !(bs.pdf > 0.0) || bs.f.is_black() {
            break;
        }
        beta *= bs.f * (bs.wi.dot(hit.ns).abs() / bs.pdf);
        if beta.has_non_finite() || beta.is_black() {
            break;
        }
        specular = bs.flags.is_specular();
        if let (Some(c), Some(setup)) = (clock.as_mut(), ctx.time) {
            c.bounce(setup, &hit, wo, bs.wi);
        }
        ray = spawn_ray(hit.p, hit.ng, bs.wi);
    }
    (ld, rgb, None)
}
