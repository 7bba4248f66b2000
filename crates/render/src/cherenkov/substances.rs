//! Which substance a particle is in: the scene's dielectrics as the physics crate's [`SubstanceLookup`], by ray
//! casting over our [`Geometry`].
//!
//! Every material gets a role: a dielectric (its `eta` is the medium's refractive index, a named medium of
//! the physics crate, a number or a table), a pass-through surface (interfaces, thin dielectrics) or an
//! opaque surface (everything else), which absorbs the particle. A track keeps a stack of the closed
//! dielectric shapes around it: crossing a dielectric shape's surface removes it from the stack if it is
//! there (leaving) and pushes it otherwise (entering); the index is that of the innermost shape, the top of
//! the stack, or the ambient vacuum outside every one. The stack a track starts with is found, not
//! assumed: a ray from the start point counts the crossings of every dielectric shape (an odd count means
//! the point is inside it), and the enclosing shapes are stacked by the distance to their first crossing
//! (the innermost shape's surface is met first). Counting by parity needs no consistent winding of the
//! meshes, so the side a normal faces is never trusted.

use cherenkov_core::interaction::NONE;
use cherenkov_core::math::Vec3;
use cherenkov_core::ray::{spawn_ray, Ray};
use cherenkov_geometry::Geometry;
use cherenkov_physics::vector::Vec3 as Vec3d;
use cherenkov_physics::{BandGrid, Material, RefractiveIndex, SubstanceLookup};
use cherenkov_scene::{MaterialKind, Scene, SpectrumDesc};
use cherenkov_shading::{Spectrum, SpectrumUsage};
use std::cell::RefCell;

/// The medium index of the ambient vacuum.
pub const AMBIENT: usize = 0;

/// Most surfaces a single cast walks through before giving up.
const MAX_CROSSINGS: usize = 4096;

/// What a surface does to a particle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Role {
    /// Bounds a dielectric medium (an index into the media).
    Dielectric(u32),
    /// Lets the particle through unchanged.
    PassThrough,
    /// Absorbs the particle.
    Opaque,
}

/// The scene's media and the surface roles of its materials.
pub struct SceneSubstances {
    /// Refractive index per medium; index 0 is the ambient vacuum.
    pub indices: Vec<RefractiveIndex>,
    /// A name per medium, for reports.
    pub names: Vec<String>,
    roles: Vec<Role>,
    prim_shape: Vec<u32>,
    /// The material of every scene shape.
    shape_material: Vec<u32>,
    lo: Vec3,
    hi: Vec3,
    /// Distance beyond a boundary at which the next medium is looked up, scene units.
    pub nudge: f32,
    /// Energy-loss properties per medium (random-walk transport): the physics crate's material of a
    /// named medium; air for the ambient medium; water for a dielectric given only by a number or a
    /// table (the stand-in, reported as a warning when such a scene uses random walks).
    materials: Vec<Material>,
}

/// A refractive index from a dielectric's `eta`.
pub(crate) fn index_of(desc: &SpectrumDesc) -> Result<(RefractiveIndex, String), String> {
    match desc {
        SpectrumDesc::Constant(n) => Ok((RefractiveIndex::constant(*n as f64), format!("n = {n}"))),
        SpectrumDesc::Named(name) => match RefractiveIndex::named(name) {
            Some(ri) => Ok((ri, name.clone())),
            None => tabulated(desc, name.clone()),
        },
        SpectrumDesc::Sampled(pairs) => {
            let pairs: Vec<(f64, f64)> = pairs.iter().map(|&(l, n)| (l as f64, n as f64)).collect();
            RefractiveIndex::tabulated(&pairs)
                .map(|ri| (ri, "table".to_string()))
                .map_err(|e| e.to_string())
        }
        _ => tabulated(desc, "spectrum".to_string()),
    }
}

/// Any other index spectrum, tabulated on the visible grid ([`BandGrid::VISIBLE`], every 5 nm over
/// 360-830 nm).
fn tabulated(desc: &SpectrumDesc, name: String) -> Result<(RefractiveIndex, String), String> {
    let s = Spectrum::from_desc(desc, SpectrumUsage::Unbounded)?;
    let pairs: Vec<(f64, f64)> = BandGrid::VISIBLE
        .points()
        .map(|l| (l, s.eval(l as f32) as f64))
        .collect();
    if pairs.iter().any(|&(_, n)| !(n > 0.0 && n.is_finite())) {
        return Err(format!("eta '{name}' is not a positive index"));
    }
    RefractiveIndex::tabulated(&pairs)
        .map(|ri| (ri, name))
        .map_err(|e| e.to_string())
}

impl SceneSubstances {
    /// The media of `scene` as built into `geometry`; problems with an index become warnings (the surface
    /// then counts as opaque).
    pub fn new(scene: &Scene, geometry: &Geometry, warnings: &mut Vec<String>) -> SceneSubstances {
        let mut indices = vec![RefractiveIndex::constant(1.0)];
        let mut names = vec!["vacuum".to_string()];
        let water = Material::named("water").unwrap_or_else(unreachable_material);
        let mut materials = vec![Material::named("air").unwrap_or_else(|| water.clone())];
        let roles = scene
            .materials
            .iter()
            .map(|m| match &m.kind {
                MaterialKind::Dielectric { eta, .. } => match index_of(eta) {
                    Ok((ri, name)) => {
                        indices.push(ri);
                        materials.push(Material::named(&name).unwrap_or_else(|| water.clone()));
                        names.push(name);
                        Role::Dielectric(indices.len() as u32 - 1)
                    }
                    Err(e) => {
                        warnings.push(format!("{}: {e}; particles stop at this material", m.loc));
                        Role::Opaque
                    }
                },
                MaterialKind::ThinDielectric { .. } | MaterialKind::Interface => Role::PassThrough,
                _ => Role::Opaque,
            })
            .collect();
        let mut prim_shape = vec![u32::MAX; geometry.primitive_count()];
        for shape in 0..scene.shapes.len() {
            for p in geometry.shape_primitives(shape) {
                if let Some(s) = prim_shape.get_mut(p as usize) {
                    *s = shape as u32;
                }
            }
        }
        let (lo, hi) = geometry.bounds();
        let extent = if lo.x <= hi.x {
            (hi - lo)
                .max_element()
                .max(lo.abs().max_element())
                .max(hi.abs().max_element())
        } else {
            1.0
        };
        SceneSubstances {
            indices,
            names,
            roles,
            prim_shape,
            shape_material: scene.shapes.iter().map(|s| s.material).collect(),
            lo,
            hi,
            nudge: (extent * 2e-5).max(1e-6),
            materials,
        }
    }

    /// The energy-loss properties of medium `medium` (the ambient medium's for an unknown index).
    pub fn material(&self, medium: usize) -> &Material {
        self.materials
            .get(medium)
            .unwrap_or(&self.materials[AMBIENT])
    }

    /// Whether world primitive `prim` absorbs particles (its material is neither a dielectric nor a
    /// surface particles pass).
    pub fn absorbs_at(&self, prim: u32) -> bool {
        let material = self
            .shape_material
            .get(self.shape_of(prim) as usize)
            .copied()
            .unwrap_or(NONE);
        self.role(material) == Role::Opaque
    }

    /// The radiation length of every medium, cm (the spread of a step's cone, slowing.rs).
    pub fn radiation_lengths_cm(&self) -> Vec<f64> {
        (0..self.indices.len())
            .map(|m| self.material(m).radiation_length_cm())
            .collect()
    }

    fn role(&self, material: u32) -> Role {
        if material == NONE {
            return Role::PassThrough;
        }
        self.roles
            .get(material as usize)
            .copied()
            .unwrap_or(Role::Opaque)
    }

    fn shape_of(&self, prim: u32) -> u32 {
        self.prim_shape
            .get(prim as usize)
            .copied()
            .unwrap_or(u32::MAX)
    }

    /// The distance along unit `d` from `p` to where it leaves the (enlarged) bounds.
    fn exit_distance(&self, p: Vec3, d: Vec3) -> f32 {
        let e = Vec3::splat(8.0 * self.nudge);
        let (lo, hi) = (self.lo - e, self.hi + e);
        let mut t = f32::INFINITY;
        for k in 0..3 {
            if d[k] > 0.0 {
                t = t.min((hi[k] - p[k]) / d[k]);
            } else if d[k] < 0.0 {
                t = t.min((lo[k] - p[k]) / d[k]);
            }
        }
        t.max(0.0)
    }

    /// The dielectric shapes around `p` as a stack (outermost first) of (shape, medium).
    pub fn enclosing(&self, geometry: &Geometry, p: Vec3) -> Vec<(u32, u32)> {
        // A direction off every axis and diagonal, so a cast does not graze the edges of boxes.
        let d = Vec3::new(0.361_7, 0.589_3, 0.722_4).normalize();
        let mut seen: Vec<(u32, u32, u32, f32)> = Vec::new();
        let mut ray = Ray::new(p, d);
        for _ in 0..MAX_CROSSINGS {
            let Some(hit) = geometry.intersect(&ray) else {
                break;
            };
            if let Role::Dielectric(m) = self.role(hit.material) {
                let shape = self.shape_of(hit.prim);
                let t = (hit.p - p).dot(d);
                match seen.iter_mut().find(|s| s.0 == shape) {
                    Some(s) => s.2 += 1,
                    None => seen.push((shape, m, 1, t)),
                }
            }
            ray = spawn_ray(hit.p, hit.ng, d);
        }
        let mut inside: Vec<(u32, u32, u32, f32)> =
            seen.into_iter().filter(|s| s.2 % 2 == 1).collect();
        inside.sort_by(|a, b| b.3.total_cmp(&a.3));
        inside.into_iter().map(|s| (s.0, s.1)).collect()
    }
}

/// Water is always a named material of the physics crate; this only keeps construction total.
fn unreachable_material() -> Material {
    Material::named("glass-BK7").expect("the physics crate names water and glass-BK7")
}

/// What the next boundary along the current direction will do.
#[derive(Clone, Copy, Debug)]
enum Event {
    Cross { shape: u32, medium: u32 },
    Absorb,
    Leave,
}

/// The boundary found by the last distance query.
#[derive(Clone, Copy, Debug)]
struct Pending {
    origin_cm: Vec3d,
    direction: Vec3d,
    t_cm: f64,
    event: Event,
}

#[derive(Debug, Default)]
struct TrackState {
    started: bool,
    ended: bool,
    absorbed: bool,
    stack: Vec<(u32, u32)>,
    pending: Option<Pending>,
}

/// One track's view of the scene: the physics crate's [`SubstanceLookup`] with a stack of media that
/// boundary crossings update as the transport steps over them (the transport asks for the distance to a
/// boundary, steps onto it, then asks for the medium just beyond it). Lengths at this interface are cm.
pub struct Tracker<'a> {
    media: &'a SceneSubstances,
    geometry: &'a Geometry,
    cm_per_unit: f64,
    state: RefCell<TrackState>,
}

fn to_units(p: Vec3d, cm_per_unit: f64) -> Vec3 {
    Vec3::new(
        (p[0] / cm_per_unit) as f32,
        (p[1] / cm_per_unit) as f32,
        (p[2] / cm_per_unit) as f32,
    )
}

impl<'a> Tracker<'a> {
    /// A tracker over `geometry` with scene lengths of `cm_per_unit` cm.
    pub fn new(
        media: &'a SceneSubstances,
        geometry: &'a Geometry,
        cm_per_unit: f64,
    ) -> Tracker<'a> {
        Tracker {
            media,
            geometry,
            cm_per_unit,
            state: RefCell::new(TrackState::default()),
        }
    }

    /// Forgets the previous track.
    pub fn reset(&self) {
        let mut s = self.state.borrow_mut();
        s.started = false;
        s.ended = false;
        s.absorbed = false;
        s.stack.clear();
        s.pending = None;
    }
}

impl SubstanceLookup for Tracker<'_> {
    fn medium_at(&self, point_cm: Vec3d) -> Option<usize> {
        let p = to_units(point_cm, self.cm_per_unit);
        let mut s = self.state.borrow_mut();
        if !s.started {
            s.started = true;
            s.stack = self.media.enclosing(self.geometry, p);
        }
        if let Some(pend) = s.pending {
            let along = (0..3)
                .map(|k| (point_cm[k] - pend.origin_cm[k]) * pend.direction[k])
                .sum::<f64>();
            if along >= pend.t_cm {
                s.pending = None;
                match pend.event {
                    Event::Cross { shape, medium } => {
                        match s.stack.iter().position(|e| e.0 == shape) {
                            Some(i) => {
                                s.stack.remove(i);
                            }
                            None => s.stack.push((shape, medium)),
                        }
                    }
                    Event::Absorb => {
                        s.ended = true;
                        s.absorbed = true;
                    }
                    Event::Leave => s.ended = true,
                }
            }
        }
        if s.ended {
            return None;
        }
        Some(s.stack.last().map_or(AMBIENT, |e| e.1 as usize))
    }

    fn distance_to_boundary_cm(&self, point_cm: Vec3d, direction: Vec3d) -> f64 {
        let p = to_units(point_cm, self.cm_per_unit);
        let d = Vec3::new(
            direction[0] as f32,
            direction[1] as f32,
            direction[2] as f32,
        )
        .normalize_or_zero();
        let mut ray = Ray::new(p, d);
        let mut found = None;
        for _ in 0..MAX_CROSSINGS {
            let Some(hit) = self.geometry.intersect(&ray) else {
                break;
            };
            match self.media.role(hit.material) {
                Role::PassThrough => ray = spawn_ray(hit.p, hit.ng, d),
                Role::Opaque => {
                    found = Some((hit.p, Event::Absorb));
                    break;
                }
                Role::Dielectric(medium) => {
                    let shape = self.media.shape_of(hit.prim);
                    found = Some((hit.p, Event::Cross { shape, medium }));
                    break;
                }
            }
        }
        let (t_units, event) = match found {
            Some((q, e)) => (((q - p).dot(d)).max(0.0) as f64, e),
            None => (self.media.exit_distance(p, d) as f64, Event::Leave),
        };
        let t_cm = t_units * self.cm_per_unit;
        self.state.borrow_mut().pending = Some(Pending {
            origin_cm: point_cm,
            direction,
            t_cm,
            event,
        });
        t_cm
    }

    fn material(&self, medium: usize) -> &Material {
        self.media.material(medium)
    }

    fn absorbed(&self) -> bool {
        self.state.borrow().absorbed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_physics_visible_band_is_the_rendered_band() {
        use cherenkov_core::spectrum::{LAMBDA_MAX, LAMBDA_MIN};
        let band = BandGrid::VISIBLE.band;
        assert_eq!(band, cherenkov_physics::Band::VISIBLE);
        assert_eq!(
            (band.from_nm, band.to_nm),
            (LAMBDA_MIN as f64, LAMBDA_MAX as f64)
        );
    }
    use cherenkov_physics::{transport, Particle, SplitMix64, TrackEnd, TransportSettings};
    use std::path::Path;

    const BOX: &str = "Shape \"trianglemesh\" \"integer indices\" [ 0 1 2 0 2 3 4 6 5 4 7 6 0 4 5 0 5 1 3 2 6 3 6 7 0 3 7 0 7 4 1 5 6 1 6 2 ]
        \"point3 P\" [ -1 -1 -1  1 -1 -1  1 1 -1  -1 1 -1  -1 -1 1  1 -1 1  1 1 1  -1 1 1 ]";

    /// Transports a 2 MeV electron along +x from (x0, 0, 0) through `world` (after a water box), straight
    /// or by random walk: (medium, length in scene units) per segment and how the track ended.
    fn track_with(
        world: &str,
        x0: f64,
        settings: TransportSettings,
    ) -> (Vec<(usize, f64)>, TrackEnd) {
        let text = format!(
            "WorldBegin AttributeBegin Material \"dielectric\" \"spectrum eta\" \"water\" {BOX} AttributeEnd {world}"
        );
        let scene = cherenkov_scene::parse_str(&text, "t.pbrt", Path::new(".")).unwrap();
        let geometry = Geometry::from_scene(&scene).unwrap();
        let mut warnings = Vec::new();
        let media = SceneSubstances::new(&scene, &geometry, &mut warnings);
        assert!(warnings.is_empty());
        let tracker = Tracker::new(&media, &geometry, 100.0);
        let mut settings = settings;
        settings.boundary_nudge_cm = media.nudge as f64 * 100.0;
        let mut segs = Vec::new();
        let end = transport(
            &Particle::ELECTRON,
            [x0 * 100.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            2.0,
            &tracker,
            &settings,
            &mut SplitMix64::new(1),
            &mut segs,
        )
        .unwrap();
        let out = segs
            .iter()
            .map(|s| (s.medium, s.length_cm / 100.0))
            .collect();
        (out, end)
    }

    /// [`track_with`] on a straight track.
    fn track(world: &str, x0: f64) -> (Vec<(usize, f64)>, TrackEnd) {
        track_with(world, x0, TransportSettings::straight(1e6))
    }

    /// A diffuse (opaque) wall across the box at x = `x` scene units (100 cm each).
    fn wall(x: f64) -> String {
        format!(
            "AttributeBegin Material \"diffuse\" Shape \"trianglemesh\" \"integer indices\" [ 0 1 2 0 2 3 ]
            \"point3 P\" [ {x} -1 -1  {x} 1 -1  {x} 1 1  {x} -1 1 ] AttributeEnd"
        )
    }

    #[test]
    fn opaque_surfaces_absorb_and_interfaces_let_through() {
        // The wall at x = 0.5 absorbs the particle there: the track ends at the wall, absorbed.
        let (segs, end) = track(&wall(0.5), -0.9);
        assert_eq!(end, TrackEnd::Absorbed);
        assert_eq!(segs.len(), 1);
        assert_eq!(segs[0].0, 1);
        assert!((segs[0].1 - 1.4).abs() < 1e-4, "{segs:?}");
        // The same sheet as an interface: the particle crosses it and leaves the world at the box's
        // far side (x = 1) instead.
        let sheet = wall(0.5).replace("Material \"diffuse\"", "Material \"interface\"");
        let (segs, end) = track(&sheet, -0.9);
        assert_eq!(end, TrackEnd::LeftWorld);
        assert_eq!(segs[0].0, 1, "{segs:?}");
        assert!((segs[0].1 - 1.9).abs() < 1e-4, "{segs:?}");
        // No wall: it leaves the world too, past the box.
        let (_, end) = track("", -0.9);
        assert_eq!(end, TrackEnd::LeftWorld);
    }

    #[test]
    fn a_slowing_particle_stops_before_a_far_wall_and_is_absorbed_by_a_near_one() {
        // 2 MeV electrons walk about 0.98 cm of water; a wall 1 mm ahead absorbs them, one 50 cm
        // ahead is never reached: they stop at the cutoff inside the water.
        let walk = TransportSettings::random_walk(0.3);
        let (segs, end) = track_with(&wall(0.001), 0.0, walk);
        assert_eq!(end, TrackEnd::Absorbed, "{segs:?}");
        let (segs, end) = track_with(&wall(0.5), 0.0, walk);
        assert_eq!(end, TrackEnd::Stopped);
        assert!(segs.iter().all(|s| s.0 == 1));
        let path_cm: f64 = segs.iter().map(|s| s.1 * 100.0).sum();
        let water = Material::named("water").unwrap();
        let e = Particle::ELECTRON;
        let want = cherenkov_physics::csda::range_cm(&water, &e, 2.0)
            - cherenkov_physics::csda::range_cm(&water, &e, 0.3);
        assert!((path_cm / want - 1.0).abs() < 0.01, "{path_cm} {want}");
    }

    #[test]
    fn the_starting_medium_is_found_by_counting_crossings() {
        // Starting outside the box: vacuum, then water.
        let (segs, _) = track("", -1.5);
        assert_eq!(segs[0].0, AMBIENT);
        assert!((segs[0].1 - 0.5).abs() < 1e-4);
        assert_eq!(segs[1].0, 1);
        assert!((segs[1].1 - 2.0).abs() < 1e-4);
        // Starting inside: water first.
        let (segs, _) = track("", 0.25);
        assert_eq!(segs[0].0, 1);
        assert!((segs[0].1 - 0.75).abs() < 1e-4);
    }
}
