//! The built scene: geometry, materials, lights and camera made from a scene description.
//!
//! Light normalisation follows pbrt-v4 where pbrt-v3 and v4 agree or v3 is silent: an RGB emission
//! `L` is the RGB-illuminant spectrum (the colour space's D65 times a sigmoid), so RGB (1,1,1) has
//! luminance 1 as in pbrt-v3's RGB build; any other emission spectrum (blackbody, named, tabulated)
//! is scaled to luminance 1 before `scale` applies (pbrt-v4 semantics). `power` / `illuminance`
//! (pbrt-v4) replace the scale so the light emits exactly that power.

use crate::cherenkov::{beam_light, surface_light, SceneSubstances};
use crate::color::photometric;
use crate::light::sampling::NeeLights;
use crate::light::{
    AreaLight, DistantLight, InfiniteLight, Light, LightSampler, PointLight, SpotLight,
};
use crate::medium::scene_media::interface_table;
use crate::medium::{build_media, Medium, MediumId, MediumInterface, VACUUM};
use cherenkov_core::interaction::NONE;
use cherenkov_core::math::{Frame, Mat3, Vec3, PI};
use cherenkov_core::ray::{offset_origin, Ray};
use cherenkov_core::rng::hash_key;
use cherenkov_core::SurfaceHit;
use cherenkov_film::{Camera, Filter};
use cherenkov_geometry::{Geometry, PrimitiveList};
use cherenkov_scene::{
    AreaLightDesc, CherenkovLightDesc, FloatTex, LightDesc, LightKind, Scene, ShapeDesc,
    SpectrumDesc, Transform,
};
use cherenkov_shading::texture::TexInput;
use cherenkov_shading::{Materials, Spectrum, SpectrumUsage};
use std::path::Path;

/// Most area-light primitives [`RenderScene::reach_light`] tests one by one; scenes with more
/// (emissive meshes) take the closest-hit query.
const MAX_LISTED_EMITTERS: usize = 16;

/// What a ray reaches first of the scene's light ([`RenderScene::reach_light`]).
#[derive(Clone, Copy, Debug)]
pub enum LightReached {
    /// An area light's primitive, with nothing in the way.
    Emitter(SurfaceHit),
    /// Nothing in the way: the ray leaves the scene (towards its infinite lights).
    Escapes,
    /// Something that does not emit, or nothing at all in a scene without infinite lights.
    Nothing,
}

/// Everything the integrators need, built once per render.
pub struct RenderScene {
    /// Ray queries.
    pub geometry: Geometry,
    /// BSDFs per material id.
    pub materials: Materials,
    /// All lights (area lights first, one per emitting primitive).
    pub lights: Vec<Light>,
    /// Indices of infinite lights in `lights`.
    pub infinite_lights: Vec<usize>,
    /// Power-proportional light choice among the lights next-event estimation reaches by sampling
    /// a point (Cherenkov lights have power 0 here: SPPM's direct light with photons only).
    pub light_sampler: LightSampler,
    /// The lights next-event estimation reaches when it connects to Cherenkov cones (path tracer,
    /// SPPM with the connection), built on first use.
    nee_lights: std::sync::OnceLock<NeeLights>,
    /// Whether the path tracer light-traces Cherenkov photons to the camera, found on first use.
    light_traced: std::sync::OnceLock<bool>,
    /// Per Cherenkov light, the participating medium of each emitting segment, found on first use.
    segment_media: std::sync::OnceLock<Vec<Vec<MediumId>>>,
    /// The camera.
    pub camera: Camera,
    /// The pixel filter.
    pub filter: Filter,
    /// The film settings (resolution, crop window).
    pub film: cherenkov_scene::FilmDesc,
    /// Centre of the scene's bounding sphere.
    pub scene_center: Vec3,
    /// Radius of the scene's bounding sphere.
    pub scene_radius: f32,
    /// Approximations and unsupported features met while building.
    pub warnings: Vec<String>,
    /// Alpha cut-outs: per world primitive, an index into `alpha_inputs` (or `NONE`); empty when no
    /// shape has alpha.
    prim_alpha: Vec<u32>,
    /// The primitives of the area lights when they are few and the scene has neither cut-outs nor
    /// interfaces: then a ray contributes emission only if it reaches one of them first, which
    /// [`RenderScene::reach_light`] answers without a full closest-hit query.
    few_emitters: Option<PrimitiveList>,
    alpha_inputs: Vec<TexInput>,
    /// Some shape is only a boundary between media (`interface`, pbrt-v3's `Material ""`): rays pass
    /// through it, shadow rays included.
    has_interfaces: bool,
    /// Participating media, indexed by `MediumId` (`crate::medium`).
    pub media: Vec<Medium>,
    /// The medium the camera is in ([`VACUUM`] if none).
    pub camera_medium: MediumId,
    /// Per primitive id, the medium interface of its shape; empty if no shape is a transition.
    pub(crate) prim_media: Vec<MediumInterface>,
    /// Per light, the medium around it; empty if the scene has no medium interfaces.
    pub(crate) light_media: Vec<MediumId>,
}

/// Interfaces a ray passes before it is given up (a bound against degenerate geometry).
pub const MAX_INTERFACE_CROSSINGS: u32 = 256;

/// A fixed per-point random number in [0, 1) for stochastic alpha: the same surface point always lets
/// the same fraction of rays through, whichever ray asks (so shadows and camera rays agree).
#[inline]
fn alpha_hash(p: Vec3) -> f32 {
    let h = hash_key(&[
        p.x.to_bits() as u64,
        p.y.to_bits() as u64,
        p.z.to_bits() as u64,
    ]);
    (h >> 40) as f32 / (1u64 << 24) as f32
}

/// The rest of `ray` beyond `hit` (a cut-out point or an interface), along the same line and ending
/// where `ray` ends; `None` if nothing is left.
#[inline]
fn continue_past(ray: &Ray, hit: &SurfaceHit) -> Option<Ray> {
    let o = offset_origin(hit.p, hit.ng, ray.d);
    let travelled = (o - ray.o).dot(ray.d) / ray.d.length_squared();
    let r = Ray {
        o,
        d: ray.d,
        t_max: ray.t_max - travelled,
    };
    (r.t_max > 0.0).then_some(r)
}

impl RenderScene {
    /// Closest surface along `ray` that is not cut out by its shape's alpha (pbrt's stochastic alpha
    /// test: a point with alpha a stops the ray with probability a).
    #[inline]
    pub fn intersect(&self, ray: &Ray) -> Option<SurfaceHit> {
        if self.prim_alpha.is_empty() {
            return self.geometry.intersect(ray);
        }
        let mut r = *ray;
        for _ in 0..64 {
            let hit = self.geometry.intersect(&r)?;
            if !self.cut_out(&hit) {
                return Some(hit);
            }
            r = continue_past(&r, &hit)?;
        }
        None
    }

    /// True if something that is not cut out and not an interface blocks `ray` within its extent:
    /// shadow rays pass interfaces as camera and photon rays do.
    #[inline]
    pub fn occluded(&self, ray: &Ray) -> bool {
        if self.has_interfaces {
            return self.intersect_past_interfaces(ray).is_some();
        }
        if self.prim_alpha.is_empty() {
            return self.geometry.occluded(ray);
        }
        self.intersect(ray).is_some()
    }

    /// What `ray` first reaches of the scene's light, if the scene's area lights are few: an emitter
    /// with nothing before it, the sky (nothing in the way, and the scene has infinite lights), or
    /// nothing that emits. `None` when the scene has too many emitters (or cut-outs, or
    /// interfaces) for this shortcut: then ask [`intersect_surface`](Self::intersect_surface). The
    /// emitters are tested one by one, and only when one is hit does an any-hit query check the way
    /// to it, so a ray that can only contribute by reaching a light (the BSDF-sampled ray of
    /// next-event estimation) costs no closest-hit query.
    #[inline]
    pub fn reach_light(&self, ray: &Ray) -> Option<LightReached> {
        let emitters = self.few_emitters.as_ref()?;
        Some(match self.geometry.intersect_among(ray, emitters) {
            Some(hit) => {
                let before = Ray {
                    t_max: hit.t * (1.0 - 1e-4),
                    ..*ray
                };
                if self.geometry.occluded(&before) {
                    LightReached::Nothing
                } else {
                    LightReached::Emitter(hit)
                }
            }
            None if !self.infinite_lights.is_empty() && !self.geometry.occluded(ray) => {
                LightReached::Escapes
            }
            None => LightReached::Nothing,
        })
    }

    /// Closest hit along `ray` that scatters: interfaces (surfaces that only bound media) are passed
    /// along the same line, at most [`MAX_INTERFACE_CROSSINGS`] of them.
    #[inline(always)]
    pub fn intersect_surface(&self, ray: &Ray) -> Option<SurfaceHit> {
        if !self.has_interfaces {
            return self.intersect(ray);
        }
        self.intersect_past_interfaces(ray)
    }

    /// [`intersect_surface`](Self::intersect_surface) in a scene with interfaces: kept out of line
    /// so the common case stays one call.
    #[inline(never)]
    fn intersect_past_interfaces(&self, ray: &Ray) -> Option<SurfaceHit> {
        let mut r = *ray;
        for _ in 0..=MAX_INTERFACE_CROSSINGS {
            let hit = self.intersect(&r)?;
            if !self.materials.is_interface(hit.material) {
                return Some(hit);
            }
            r = continue_past(&r, &hit)?;
        }
        None
    }

    /// The lights next-event estimation reaches when it connects to Cherenkov cones (with their
    /// connectors), built on the first call.
    pub fn nee_lights(&self) -> &NeeLights {
        self.nee_lights
            .get_or_init(|| NeeLights::new(&self.lights, &self.geometry))
    }

    /// Whether the path tracer traces Cherenkov photons to the camera for the light its connection
    /// cannot reach (`crate::cherenkov::light_trace`: a pinhole camera, no media, an emitting
    /// Cherenkov light), found on the first call.
    pub fn cherenkov_light_traced(&self) -> bool {
        *self
            .light_traced
            .get_or_init(|| crate::cherenkov::light_trace::available(self))
    }

    /// Per Cherenkov light (empty for other lights), the participating medium of each of its
    /// emitting segments (the vote SPPM's photons start by, docs/media.md), found on the first call.
    pub fn cherenkov_segment_media(&self) -> &[Vec<MediumId>] {
        self.segment_media
            .get_or_init(|| crate::integrator::sppm::volume::cherenkov_start_media(self))
    }

    /// What an integrator leaves out of this scene, as warnings: the path tracer renders Cherenkov
    /// lights by connecting to their cones, except those that emit off the cone too (straight tracks
    /// with `"string subluminal" "isotropic"` below threshold), which stay black there.
    pub fn integrator_warnings(&self, integrator: &str) -> Vec<String> {
        let off_cone = self
            .lights
            .iter()
            .filter(|l| matches!(l, Light::Cherenkov(c) if c.connection_input().is_none()))
            .count();
        if integrator == "path" && self.cherenkov_light_traced() {
            if self.cherenkov_inside_dielectrics() == 0 && off_cone == 0 {
                return Vec::new();
            }
            let what = if off_cone > 0 {
                format!(
                    "{off_cone} Cherenkov light(s) emit off the cone (\"string subluminal\" \
                     \"isotropic\"), which the path tracer reaches only by light tracing: their \
                     light seen through a specular surface is missing; "
                )
            } else {
                String::new()
            };
            vec![format!(
                "the path tracer traces Cherenkov photons to the camera for the light its connection \
                 cannot reach; {what}light that needs two or more specular bounces from the track \
                 and is seen through a specular surface (the floor seen through a water block) is \
                 missing from this render; render it with --integrator sppm for all of it"
            )]
        } else if integrator == "path" && off_cone == 0 && self.cherenkov_inside_dielectrics() > 0 {
            let n = self.cherenkov_inside_dielectrics();
            vec![format!(
                "the path tracer reaches the light of {n} Cherenkov light(s) inside dielectrics only \
                 where it crosses at most one flat face; light that needs more specular bounces (total \
                 internal reflection, curved glass) is missing from this render; render it with \
                 --integrator sppm for all of it"
            )]
        } else if integrator == "path" && off_cone > 0 {
            vec![format!(
                "the path tracer connects only to Cherenkov cones: {off_cone} Cherenkov light(s) of \
                 this scene emit isotropically below threshold (\"string subluminal\" \"isotropic\") \
                 and stay black; render it with --integrator sppm"
            )]
        } else {
            Vec::new()
        }
    }

    /// How many Cherenkov lights emit from inside a dielectric (a segment in a substance other than the
    /// ambient vacuum), whose light reaches the rest of the scene through its surfaces.
    fn cherenkov_inside_dielectrics(&self) -> usize {
        self.lights
            .iter()
            .filter(|l| match l {
                Light::Cherenkov(c) => c.connection_input().is_some_and(|ci| {
                    ci.segments
                        .iter()
                        .any(|g| g.medium != crate::cherenkov::substances::AMBIENT as u32)
                }),
                _ => false,
            })
            .count()
    }

    /// True if the hit point is cut away by its shape's alpha.
    #[inline]
    fn cut_out(&self, hit: &SurfaceHit) -> bool {
        let Some(&a) = self.prim_alpha.get(hit.prim as usize) else {
            return false;
        };
        if a == NONE {
            return false;
        }
        let alpha = self
            .materials
            .textures()
            .eval_float(&self.alpha_inputs[a as usize], hit.uv);
        alpha <= 0.0 || (alpha < 1.0 && alpha_hash(hit.p) >= alpha)
    }
}

fn v3(p: [f64; 3]) -> Vec3 {
    Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32)
}

fn p3(p: [f32; 3]) -> [f64; 3] {
    [p[0] as f64, p[1] as f64, p[2] as f64]
}

/// An emission spectrum and the factor that normalises it (1 for RGB, 1/luminance otherwise).
fn illuminant(desc: &SpectrumDesc) -> Result<(Spectrum, f32), String> {
    let s = Spectrum::from_desc(desc, SpectrumUsage::Illuminant)?;
    let norm = match desc {
        // RGB (and a bare grey value, an RGB grey illuminant) keep their luminance.
        SpectrumDesc::Rgb(_) | SpectrumDesc::Constant(_) => 1.0,
        _ => {
            let y = photometric(&s);
            if y > 0.0 {
                1.0 / y
            } else {
                1.0
            }
        }
    };
    Ok((s, norm))
}

/// `message` located at `loc`, unless it already starts with a location (`file:line:col: `) of its
/// own, which is more precise (a parameter, or a line of a file the directive reads): one location
/// per message.
fn located(loc: &cherenkov_scene::Loc, message: String) -> String {
    let has_location = message.match_indices(": ").any(|(i, _)| {
        let mut parts = message[..i].rsplitn(3, ':');
        let col = parts.next().unwrap_or("");
        let line = parts.next().unwrap_or("");
        let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
        digits(col) && digits(line) && parts.next().is_some_and(|f| !f.is_empty())
    });
    if has_location {
        message
    } else {
        format!("{loc}: {message}")
    }
}

/// Per world primitive, the alpha input of its shape (partial or textured alpha only).
fn alpha_table(scene: &Scene, geometry: &Geometry) -> (Vec<u32>, Vec<TexInput>) {
    let mut inputs = Vec::new();
    let mut table = Vec::new();
    for (i, shape) in scene.shapes.iter().enumerate() {
        let needs = match &shape.alpha {
            Some(FloatTex::Value(a)) => *a > 0.0 && *a < 1.0,
            Some(FloatTex::Texture(_)) => true,
            None => false,
        };
        if !needs {
            continue;
        }
        if table.is_empty() {
            table = vec![NONE; geometry.primitive_count()];
        }
        let id = inputs.len() as u32;
        inputs.push(TexInput::from_float(
            shape.alpha.as_ref().expect("checked above"),
        ));
        for prim in geometry.shape_primitives(i) {
            if let Some(slot) = table.get_mut(prim as usize) {
                *slot = id;
            }
        }
    }
    (table, inputs)
}

fn rotation(t: &Transform) -> Mat3 {
    let m = &t.m;
    Mat3::from_cols(
        Vec3::new(m[0][0] as f32, m[1][0] as f32, m[2][0] as f32),
        Vec3::new(m[0][1] as f32, m[1][1] as f32, m[2][1] as f32),
        Vec3::new(m[0][2] as f32, m[1][2] as f32, m[2][2] as f32),
    )
}

impl RenderScene {
    /// Builds the scene; errors name the directive's location.
    pub fn build(scene: &Scene) -> Result<RenderScene, String> {
        let mut warnings = Vec::new();
        let mut geometry = Geometry::from_scene(scene).map_err(|e| e.to_string())?;
        let materials = Materials::from_scene(scene)?;
        warnings.extend(materials.warnings().iter().cloned());
        let (scene_center, scene_radius) = bounding_sphere(&geometry);
        let mut builder = LightBuilder {
            scene,
            geometry: &mut geometry,
            warnings: &mut warnings,
            lights: Vec::new(),
            cherenkov_media: None,
        };
        for (shape_index, shape) in scene.shapes.iter().enumerate() {
            builder.shape_lights(shape_index, shape)?;
        }
        for (index, light) in scene.lights.iter().enumerate() {
            builder.light_source(index, light)?;
        }
        let lights = builder.lights;
        Self::assemble(
            scene,
            geometry,
            materials,
            lights,
            (scene_center, scene_radius),
            warnings,
        )
    }

    /// The final assembly: light preprocessing and sampling, alpha, interfaces, media, camera.
    fn assemble(
        scene: &Scene,
        geometry: Geometry,
        materials: Materials,
        mut lights: Vec<Light>,
        (scene_center, scene_radius): (Vec3, f32),
        mut warnings: Vec<String>,
    ) -> Result<RenderScene, String> {
        for l in &mut lights {
            l.preprocess(scene_center, scene_radius);
        }
        let infinite_lights = lights
            .iter()
            .enumerate()
            .filter(|(_, l)| l.is_infinite())
            .map(|(i, _)| i)
            .collect();
        let light_sampler = LightSampler::new(&lights, &geometry);
        let (prim_alpha, alpha_inputs) = alpha_table(scene, &geometry);
        let has_interfaces = scene
            .shapes
            .iter()
            .chain(scene.objects.iter().flat_map(|o| o.shapes.iter()))
            .any(|s| materials.is_interface(s.material));
        let media = build_media(scene, &mut warnings)?;
        let prim_media = interface_table(scene, &geometry);
        let camera_medium = scene.camera_medium.unwrap_or(VACUUM);
        let emitters: Vec<u32> = lights
            .iter()
            .filter_map(|l| match l {
                Light::Area(a) => Some(a.prim),
                _ => None,
            })
            .collect();
        let few_emitters =
            (emitters.len() <= MAX_LISTED_EMITTERS && prim_alpha.is_empty() && !has_interfaces)
                .then(|| geometry.primitive_list(&emitters));
        let camera = Camera::from_scene(&scene.camera, &scene.film)?;
        let filter = Filter::from_desc(&scene.filter);
        let mut built = RenderScene {
            geometry,
            materials,
            lights,
            infinite_lights,
            light_sampler,
            nee_lights: std::sync::OnceLock::new(),
            light_traced: std::sync::OnceLock::new(),
            segment_media: std::sync::OnceLock::new(),
            camera,
            filter,
            film: scene.film.clone(),
            scene_center,
            scene_radius,
            warnings,
            prim_alpha,
            few_emitters,
            alpha_inputs,
            has_interfaces,
            media,
            camera_medium,
            prim_media,
            light_media: Vec::new(),
        };
        built.locate_lights();
        Ok(built)
    }
}

/// Centre and radius of the geometry's bounding sphere (the origin and 1 for an empty scene).
fn bounding_sphere(geometry: &Geometry) -> (Vec3, f32) {
    let (lo, hi) = geometry.bounds();
    if lo.x <= hi.x {
        ((lo + hi) * 0.5, ((hi - lo) * 0.5).length().max(1e-3))
    } else {
        (Vec3::ZERO, 1.0)
    }
}

/// The scene's lights while they are built: area lights first, then `LightSource` lights.
struct LightBuilder<'a> {
    scene: &'a Scene,
    geometry: &'a mut Geometry,
    warnings: &'a mut Vec<String>,
    lights: Vec<Light>,
    /// The scene's media for particle tracking, made when the first Cherenkov light needs them.
    cherenkov_media: Option<SceneSubstances>,
}

impl LightBuilder<'_> {
    /// Adds the lights of one shape's area light, if it has one.
    fn shape_lights(&mut self, shape_index: usize, shape: &ShapeDesc) -> Result<(), String> {
        let Some(area) = &shape.area_light else {
            return Ok(());
        };
        match area {
            AreaLightDesc::Diffuse {
                l,
                two_sided,
                scale,
                power,
            } => self.area_lights(shape_index, shape, l, *two_sided, *scale, *power),
            AreaLightDesc::Cherenkov(desc) => self.surface_light(shape_index, desc),
        }
    }

    /// Adds a diffuse area light: one light per primitive of the shape, `power` shared by area.
    fn area_lights(
        &mut self,
        shape_index: usize,
        shape: &ShapeDesc,
        l: &SpectrumDesc,
        two_sided: bool,
        scale: f32,
        power: Option<f32>,
    ) -> Result<(), String> {
        let geometry = &mut *self.geometry;
        let (spectrum, norm) = illuminant(l).map_err(|e| located(&shape.loc, e))?;
        let mut k = scale * norm;
        let prims = geometry.shape_primitives(shape_index);
        if let Some(phi) = power {
            let area: f32 = prims.clone().map(|p| geometry.primitive_area(p)).sum();
            let sides = if two_sided { 2.0 } else { 1.0 };
            let k_e = area * PI * sides;
            if k_e > 0.0 {
                k *= phi / k_e;
            }
        }
        for prim in prims {
            let id = self.lights.len() as u32;
            geometry.set_primitive_light(prim, id);
            self.lights.push(Light::Area(AreaLight {
                prim,
                l: spectrum.clone(),
                scale: k,
                two_sided,
            }));
        }
        Ok(())
    }

    /// Adds a Cherenkov surface light: particles leaving the shape's surface.
    fn surface_light(
        &mut self,
        shape_index: usize,
        desc: &CherenkovLightDesc,
    ) -> Result<(), String> {
        let (scene, geometry) = (self.scene, &*self.geometry);
        let warnings = &mut *self.warnings;
        let media = self
            .cherenkov_media
            .get_or_insert_with(|| SceneSubstances::new(scene, geometry, warnings));
        let prims = geometry.shape_primitives(shape_index);
        let key = 1 << 32 | shape_index as u64;
        let light = surface_light(desc, prims, media, geometry, key, warnings);
        self.lights.push(Light::Cherenkov(light));
        Ok(())
    }

    /// Adds the light of one `LightSource` directive (`index` keys a Cherenkov beam's particles).
    fn light_source(&mut self, index: usize, light: &LightDesc) -> Result<(), String> {
        let built = match &light.kind {
            LightKind::Point { .. } | LightKind::Spot { .. } | LightKind::Distant { .. } => {
                analytic_light(light)?
            }
            LightKind::Infinite {
                radiance,
                filename,
                equal_area,
                scale,
                illuminance,
            } => infinite_light(
                light,
                radiance.as_ref(),
                filename.as_deref(),
                *equal_area,
                *scale,
                *illuminance,
                self.warnings,
            )?,
            LightKind::Cherenkov(desc) => {
                let (scene, geometry) = (self.scene, &*self.geometry);
                let warnings = &mut *self.warnings;
                let media = self
                    .cherenkov_media
                    .get_or_insert_with(|| SceneSubstances::new(scene, geometry, warnings));
                let t = &light.transform;
                let l = beam_light(desc, t, media, geometry, index as u64, warnings)
                    .map_err(|e| located(&light.loc, e))?;
                Light::Cherenkov(l)
            }
        };
        self.lights.push(built);
        Ok(())
    }
}

/// A point, spot or distant light, placed by the light's transform (any other kind is a caller's
/// mistake, reported as an error).
fn analytic_light(light: &LightDesc) -> Result<Light, String> {
    let t = &light.transform;
    let err = |e: String| located(&light.loc, e);
    match &light.kind {
        LightKind::Point {
            from,
            intensity,
            scale,
            power,
        } => {
            let (i, norm) = illuminant(intensity).map_err(err)?;
            let mut k = scale * norm;
            if let Some(phi) = power {
                k *= phi / (4.0 * PI);
            }
            Ok(Light::Point(PointLight {
                position: v3(t.point(p3(*from))),
                i,
                scale: k,
            }))
        }
        LightKind::Spot {
            from,
            to,
            cone_angle,
            cone_delta,
            intensity,
            scale,
            power,
        } => {
            let (i, norm) = illuminant(intensity).map_err(err)?;
            let pos = v3(t.point(p3(*from)));
            let axis = (v3(t.point(p3(*to))) - pos).normalize_or_zero();
            if axis == Vec3::ZERO {
                return Err(format!("{}: spot light with from == to", light.loc));
            }
            let cos_total_width = cone_angle.to_radians().cos();
            let cos_falloff_start = (cone_angle - cone_delta).max(0.0).to_radians().cos();
            let mut k = scale * norm;
            if let Some(phi) = power {
                let solid = 2.0
                    * PI
                    * ((1.0 - cos_falloff_start) + (cos_falloff_start - cos_total_width) / 2.0);
                k *= phi / solid;
            }
            Ok(Light::Spot(SpotLight {
                position: pos,
                frame: Frame::from_normal(axis),
                i,
                scale: k,
                cos_falloff_start,
                cos_total_width,
            }))
        }
        LightKind::Distant {
            from,
            to,
            radiance,
            scale,
            illuminance,
        } => {
            let (l, norm) = illuminant(radiance).map_err(err)?;
            let w = v3(t.vector([
                (from[0] - to[0]) as f64,
                (from[1] - to[1]) as f64,
                (from[2] - to[2]) as f64,
            ]));
            if w.length_squared() == 0.0 {
                return Err(format!("{}: distant light with from == to", light.loc));
            }
            let k = match illuminance {
                Some(e) => scale * norm * e,
                None => scale * norm,
            };
            Ok(Light::Distant(DistantLight::new(w, l, k)))
        }
        LightKind::Infinite { .. } | LightKind::Cherenkov(_) => Err(format!(
            "{}: expected a point, spot or distant light",
            light.loc
        )),
    }
}

/// An infinite light: an environment image (scaled by an RGB `L`, as pbrt-v3 does) or a constant
/// radiance.
fn infinite_light(
    light: &LightDesc,
    radiance: Option<&SpectrumDesc>,
    filename: Option<&Path>,
    equal_area: bool,
    scale: f32,
    illuminance: Option<f32>,
    warnings: &mut Vec<String>,
) -> Result<Light, String> {
    let err = |e: String| located(&light.loc, e);
    if illuminance.is_some() {
        warnings.push(format!(
            "{}: infinite light 'illuminance' is not supported; using 'scale'",
            light.loc
        ));
    }
    match filename {
        Some(path) => {
            if equal_area {
                warnings.push(format!(
                    "{}: equal-area environment maps are read as equirectangular",
                    light.loc
                ));
            }
            let img = cherenkov_shading::load_image(path).map_err(err)?;
            let map = crate::light::EnvironmentMap::new(img.width, img.height, img.pixels);
            let mut k = scale;
            if let Some(SpectrumDesc::Rgb(rgb)) = radiance {
                // pbrt-v3 multiplies the map by L.
                k *= (rgb[0] + rgb[1] + rgb[2]) / 3.0;
            }
            Ok(Light::Infinite(InfiniteLight::image(
                map,
                k,
                rotation(&light.transform),
            )))
        }
        None => {
            let desc = radiance
                .cloned()
                .unwrap_or(SpectrumDesc::Rgb([1.0, 1.0, 1.0]));
            let (l, norm) = illuminant(&desc).map_err(err)?;
            Ok(Light::Infinite(InfiniteLight::constant(l, scale * norm)))
        }
    }
}
