//! Charged-particle tracks as a light source (*Rendering Cherenkov Radiation*; docs/cherenkov-light.md).
//!
//! ```text
//! LightSource "cherenkov" "string particle" "electron" "float energy" [ 2 ]
//!     "point3 from" [ 0 0.5 -1 ] "point3 to" [ 0 0.5 1 ] "integer particles" [ 1000 ] "float rate" [ 1e17 ]
//! AttributeBegin
//!     AreaLightSource "cherenkov" "float energy" [ 1.5 ] "integer particles" [ 200 ]
//!     Shape "cylinder" "float radius" [ 0.02 ] "float zmin" [ 0 ] "float zmax" [ 0.4 ]
//! AttributeEnd
//! ```
//! At scene build every emitter traces its particles through the scene's media ([`media`], [`tracks`]);
//! the tracks then emit photons for SPPM ([`light`]). The scene crate reads and checks the parameters
//! ([`CherenkovLightDesc`], `crates/scene/src/cherenkov_light.rs`); `cherenkov info`: [`report`].
//! Particles that slow down (`"string transport" "randomwalk"`) and tracks read from a file
//! (`"string tracks"`, [`track_file`]) emit along steps whose beta falls ([`slowing`]). Surfaces connect
//! to the cones ([`connection`], [`refracted`]); the camera sees the tracks directly ([`direct_view`]).

pub mod connection;
pub mod direct_view;
pub mod light;
pub mod light_trace;
pub mod refracted;
pub mod report;
pub mod segment_tree;
pub mod slowing;
pub mod substances;
pub mod timing;
pub mod track_file;
pub mod tracks;

pub use cherenkov_scene::cherenkov_light::{
    CherenkovLightDesc, EnergySpectrumDesc, Sampling, Subluminal, SurfaceDirection, Transport,
};
pub use connection::Connector;
pub use light::{CherenkovLight, TrackReport};
pub use report::track_summary;
pub use substances::SceneSubstances;
pub use tracks::{Segment, Source, TrackSet};

use cherenkov_core::math::Vec3;
use cherenkov_geometry::Geometry;
use cherenkov_scene::Transform;
use std::ops::Range;

fn v3(p: [f64; 3]) -> Vec3 {
    Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32)
}

/// The light of `LightSource "cherenkov"` with light-to-world `transform`; `key` (the light's position in
/// the scene) keeps the random streams of different emitters apart. A track file is read here.
pub fn beam_light(
    p: &CherenkovLightDesc,
    transform: &Transform,
    media: &SceneSubstances,
    geometry: &Geometry,
    key: u64,
    warnings: &mut Vec<String>,
) -> Result<CherenkovLight, String> {
    let from = v3(transform.point(p.from));
    let axis = (v3(transform.point(p.to)) - from).normalize_or_zero();
    if axis == Vec3::ZERO || !axis.is_finite() {
        return Err("cherenkov beam with from == to".to_string());
    }
    if let Some(path) = &p.tracks {
        let cm_per_unit = p.meters_per_unit * 100.0;
        let (set, slowing, contents) =
            track_file::load(path, transform, media, geometry, cm_per_unit)?;
        return Ok(CherenkovLight::from_track_file(
            p, set, slowing, contents, media,
        ));
    }
    let (set, slowing) = tracks::trace(p, &Source::Beam { from, axis }, media, geometry, key);
    let light = CherenkovLight::with_slowing(p, set, slowing, media);
    warn_of_range_excess(&light, p, media, warnings);
    Ok(light)
}

/// The light of `AreaLightSource "cherenkov"` on the primitives `prims` of one shape.
pub fn surface_light(
    p: &CherenkovLightDesc,
    prims: Range<u32>,
    media: &SceneSubstances,
    geometry: &Geometry,
    key: u64,
    warnings: &mut Vec<String>,
) -> CherenkovLight {
    let source = Source::Surface { prims, geometry };
    let (set, slowing) = tracks::trace(p, &source, media, geometry, key);
    let light = CherenkovLight::with_slowing(p, set, slowing, media);
    warn_of_range_excess(&light, p, media, warnings);
    light
}

/// Warns, with the numbers, where straight tracks (constant beta, the paper's model) stay superluminal
/// over more than their particle's CSDA range in a medium: they emit more light than the particle can
/// before it stops. The warning points at `"string transport"` when the scene gives it, else at the
/// light.
fn warn_of_range_excess(
    light: &CherenkovLight,
    p: &CherenkovLightDesc,
    media: &SceneSubstances,
    warnings: &mut Vec<String>,
) {
    let loc = format!("{}: ", p.transport_loc);
    for e in light.range_excess(media) {
        warnings.push(format!(
            "{loc}cherenkov light: straight tracks keep beta {:.4} ({} MeV {}) over {:.4} m above \
             threshold in {} per track, but its CSDA range in {} is {:.4} cm: each track emits {:.0} \
             photons (360-830 nm) where the particle can emit {:.1} before it stops ({:.1}x); this \
             is the paper's straight model, as asked; \"string transport\" \"randomwalk\" gives the \
             physical result",
            p.beta(),
            p.kinetic_energy_mev,
            p.particle.name(),
            e.superluminal_cm / 100.0,
            e.medium,
            e.material,
            e.csda_range_cm,
            e.photons_emitted,
            e.photons_possible,
            e.photons_emitted / e.photons_possible.max(1e-300),
        ));
    }
}
