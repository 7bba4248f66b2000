//! The scene's media: which medium lies on each side of a surface, which medium a ray is in after it
//! crosses one, the camera's medium, and the transmittance of shadow rays through media and the
//! interfaces between them.

use super::{transmittance, Medium, MediumId, ShadowWeights, VACUUM};
use crate::sampler::Sampler;
use crate::scene::{RenderScene, MAX_INTERFACE_CROSSINGS};
use cherenkov_core::interaction::NONE;
use cherenkov_core::math::Vec3;
use cherenkov_core::ray::{spawn_ray, spawn_ray_to, Ray};
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths};
use cherenkov_core::SurfaceHit;
use cherenkov_geometry::Geometry;
use cherenkov_scene::Scene;

/// What [`RenderScene::cross_boundary`] found at a hit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Crossing {
    /// A boundary: the ray continues past it, in the medium beyond.
    Passed,
    /// A boundary, but the path has crossed too many: end it.
    TooMany,
    /// A real surface: scatter there.
    Surface,
}
/// The media on the two sides of a surface: `inside` is behind the geometric normal, `outside` in
/// front of it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MediumInterface {
    /// Medium behind the normal.
    pub inside: MediumId,
    /// Medium in front of the normal.
    pub outside: MediumId,
}

impl MediumInterface {
    /// The same medium on both sides: not a transition (crossing keeps the ray's medium).
    pub const NONE: MediumInterface = MediumInterface {
        inside: NONE,
        outside: NONE,
    };

    /// True if the two sides differ.
    #[inline]
    pub fn is_transition(&self) -> bool {
        self.inside != self.outside
    }

    /// The medium on the side that direction `w` leaves to from a surface with normal `ng`.
    #[inline]
    pub fn toward(&self, ng: Vec3, w: Vec3) -> MediumId {
        if ng.dot(w) > 0.0 {
            self.outside
        } else {
            self.inside
        }
    }
}

/// Per primitive id (world primitives, then prototype primitives), the medium interface of its
/// shape; empty when no shape has a transition.
pub(crate) fn interface_table(scene: &Scene, geometry: &Geometry) -> Vec<MediumInterface> {
    let id = |m: Option<u32>| m.unwrap_or(VACUUM);
    let transition = |s: &cherenkov_scene::ShapeDesc| {
        s.medium_interface
            .map(|(i, o)| MediumInterface {
                inside: id(i),
                outside: id(o),
            })
            .filter(|mi| mi.is_transition())
    };
    let any = scene
        .shapes
        .iter()
        .chain(scene.objects.iter().flat_map(|o| o.shapes.iter()))
        .any(|s| transition(s).is_some());
    if !any {
        return Vec::new();
    }
    let n = geometry.primitive_count() + geometry.prototype_primitive_count();
    let mut table = vec![MediumInterface::NONE; n];
    let mut set = |range: std::ops::Range<u32>, mi: MediumInterface| {
        for p in range {
            if let Some(slot) = table.get_mut(p as usize) {
                *slot = mi;
            }
        }
    };
    for (i, s) in scene.shapes.iter().enumerate() {
        if let Some(mi) = transition(s) {
            set(geometry.shape_primitives(i), mi);
        }
    }
    for (o, obj) in scene.objects.iter().enumerate() {
        for (i, s) in obj.shapes.iter().enumerate() {
            if let Some(mi) = transition(s) {
                set(geometry.prototype_shape_primitives(o, i), mi);
            }
        }
    }
    table
}

impl RenderScene {
    /// True if the scene has participating media (the path tracer then runs its volumetric version).
    #[inline]
    pub fn has_media(&self) -> bool {
        !self.media.is_empty()
    }

    /// The medium `id` (`None` for vacuum).
    #[inline]
    pub fn medium(&self, id: MediumId) -> Option<&Medium> {
        self.media.get(id as usize)
    }

    /// The medium interface of primitive `prim`, if it is a transition between two media.
    #[inline]
    pub fn medium_interface(&self, prim: u32) -> Option<MediumInterface> {
        self.prim_media
            .get(prim as usize)
            .copied()
            .filter(|m| m.is_transition())
    }

    /// The medium a ray is in after leaving the surface of `hit` in direction `w`, if it was in
    /// `current` before: the side `w` leaves to for a transition, `current` for any other surface.
    #[inline]
    pub fn medium_after(&self, hit: &SurfaceHit, w: Vec3, current: MediumId) -> MediumId {
        match self.medium_interface(hit.prim) {
            Some(mi) => mi.toward(hit.ng, w),
            None => current,
        }
    }

    /// True if `hit` is only a boundary between media (no material): rays pass it.
    #[inline]
    pub fn is_boundary(&self, hit: &SurfaceHit) -> bool {
        hit.material == NONE || self.materials.is_interface(hit.material)
    }

    /// For a path that carries its medium: if `hit` (of `ray`) is only a boundary, moves `ray` past
    /// it into the medium beyond and counts the crossing ([`Crossing::Passed`], or
    /// [`Crossing::TooMany`] past [`MAX_INTERFACE_CROSSINGS`]); a real surface is
    /// [`Crossing::Surface`] and changes nothing.
    #[inline]
    pub fn cross_boundary(
        &self,
        hit: &SurfaceHit,
        ray: &mut Ray,
        medium: &mut MediumId,
        crossings: &mut u32,
    ) -> Crossing {
        if !self.is_boundary(hit) {
            return Crossing::Surface;
        }
        *crossings += 1;
        if *crossings > MAX_INTERFACE_CROSSINGS {
            return Crossing::TooMany;
        }
        *medium = self.medium_after(hit, ray.d, *medium);
        *ray = spawn_ray(hit.p, hit.ng, ray.d);
        Crossing::Passed
    }

    /// Transmittance of the shadow ray from `p` (geometric normal `ng`, zero for a point in a
    /// medium; the ray starts in `medium`) to `target`, through media and the interfaces between them:
    /// `false` if a surface blocks it, otherwise the estimate and its spectral-MIS ratios multiplied
    /// into `sw` as [`transmittance`](super::transmittance) makes them. Draws from `sampler` only
    /// inside heterogeneous media.
    #[allow(clippy::too_many_arguments)]
    pub fn transmittance_to(
        &self,
        mut p: Vec3,
        mut ng: Vec3,
        mut medium: MediumId,
        target: Vec3,
        w: &SampledWavelengths,
        sampler: &mut Sampler,
        sw: &mut ShadowWeights,
    ) -> bool {
        for _ in 0..=MAX_INTERFACE_CROSSINGS {
            let ray = spawn_ray_to(p, ng, target);
            let hit = self.intersect(&ray);
            if let Some(h) = &hit {
                if !self.is_boundary(h) {
                    return false;
                }
            }
            if let Some(m) = self.medium(medium) {
                let len = ray.d.length();
                let t_end = hit.as_ref().map_or(ray.t_max, |h| h.t);
                if len > 0.0 && !transmittance(m, (ray.o, ray.d / len, t_end * len), w, sampler, sw)
                {
                    return false;
                }
            }
            let Some(h) = hit else {
                return true;
            };
            medium = self.medium_after(&h, ray.d, medium);
            p = h.p;
            ng = h.ng;
        }
        false
    }

    /// Transmittance between `p` (normal `ng`, zero in a medium; in `medium`) and `target`: an
    /// unbiased estimate at each wavelength on its own (exact in homogeneous media, ratio tracking in
    /// grids), without spectral MIS, so it holds for any fixed wavelengths; zero if blocked.
    pub fn transmittance_between(
        &self,
        p: Vec3,
        ng: Vec3,
        medium: MediumId,
        target: Vec3,
        w: &SampledWavelengths,
        sampler: &mut Sampler,
    ) -> SampledSpectrum {
        let mut sw = ShadowWeights::new();
        if !self.transmittance_to(p, ng, medium, target, w, sampler, &mut sw) {
            return SampledSpectrum::zero();
        }
        sw.tr
    }
}

/// A fixed, slightly skewed direction for point-location rays (no axis-aligned edge on its path).
const LOCATE_DIR: Vec3 = Vec3::new(0.267_261_24, 0.534_522_5, 0.801_783_7);

impl RenderScene {
    /// The medium at point `p`, found by following a ray from `p` to the first surface that is a
    /// transition between media and taking the medium on `p`'s side of it ([`VACUUM`] if there is
    /// none). Relies on the interfaces being consistent, as pbrt does; for lights and tests, not for
    /// rays (rays carry their medium).
    pub fn medium_at(&self, p: Vec3) -> MediumId {
        if self.prim_media.is_empty() {
            return VACUUM;
        }
        let mut ray = cherenkov_core::ray::Ray::new(p, LOCATE_DIR);
        for _ in 0..=MAX_INTERFACE_CROSSINGS {
            let Some(hit) = self.intersect(&ray) else {
                return VACUUM;
            };
            if let Some(mi) = self.medium_interface(hit.prim) {
                return mi.toward(hit.ng, -LOCATE_DIR);
            }
            ray = cherenkov_core::ray::spawn_ray(hit.p, hit.ng, LOCATE_DIR);
        }
        VACUUM
    }

    /// The medium a photon of light `light` starts in when it leaves along `dir` from a point whose
    /// surface normal is `n` (zero for point-like lights): for an area light on a transition, the
    /// side `dir` leaves to; otherwise the medium around the light (found once at scene build).
    pub fn light_medium(&self, light: usize, dir: Vec3, n: Vec3) -> MediumId {
        if let Some(crate::light::Light::Area(a)) = self.lights.get(light) {
            if let Some(mi) = self.medium_interface(a.prim) {
                return mi.toward(n, dir);
            }
        }
        self.light_media.get(light).copied().unwrap_or(VACUUM)
    }

    /// Per light, the medium around it (see [`light_medium`](Self::light_medium)).
    pub(crate) fn locate_lights(&mut self) {
        if self.prim_media.is_empty() {
            return;
        }
        let media: Vec<MediumId> = self
            .lights
            .iter()
            .map(|l| match l {
                crate::light::Light::Area(a) => {
                    let s = self
                        .geometry
                        .sample_area(a.prim, cherenkov_core::math::Vec2::splat(0.5));
                    self.medium_at(s.p + s.n * 1e-4 * self.scene_radius)
                }
                crate::light::Light::Point(l) => self.medium_at(l.position),
                crate::light::Light::Spot(l) => self.medium_at(l.position),
                _ => VACUUM,
            })
            .collect();
        self.light_media = media;
    }
}
