//! Charged-particle tracks as a light source (*Rendering Cherenkov Radiation*, DESIGN.md section 5).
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
//! the tracks then emit photons for SPPM ([`light`]). Parameters: [`params`]; `cherenkov info`: [`report`].
//! Particles that slow down (`"string transport" "randomwalk"`) and tracks read from a file
//! (`"string tracks"`, [`track_file`]) emit along steps whose beta falls ([`slowing`]).

pub mod light;
pub mod media;
pub mod params;
pub mod report;
pub mod slowing;
pub mod track_file;
pub mod tracks;

pub use light::{CherenkovLight, TrackReport};
pub use media::SceneMedia;
pub use params::{EmitterParams, Sampling, Subluminal, SurfaceDirection};
pub use report::track_summary;
pub use tracks::{Segment, Source, TrackSet};

use cherenkov_core::math::Vec3;
use cherenkov_geometry::Geometry;
use cherenkov_scene::{ParamList, Transform};
use std::ops::Range;

fn v3(p: [f64; 3]) -> Vec3 {
    Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32)
}

/// The light of `LightSource "cherenkov"` with light-to-world `transform`; `key` (the light's position in
/// the scene) keeps the random streams of different emitters apart.
pub fn beam_light(
    params: &ParamList,
    transform: &Transform,
    media: &SceneMedia,
    geometry: &Geometry,
    key: u64,
    warnings: &mut Vec<String>,
) -> Result<CherenkovLight, String> {
    let p = EmitterParams::parse(params, false, warnings)?;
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
            &p, set, slowing, contents, media,
        ));
    }
    let (set, slowing) = tracks::trace(&p, &Source::Beam { from, axis }, media, geometry, key);
    Ok(CherenkovLight::with_slowing(&p, set, slowing, media))
}

/// The light of `AreaLightSource "cherenkov"` on the primitives `prims` of one shape.
pub fn surface_light(
    params: &ParamList,
    prims: Range<u32>,
    media: &SceneMedia,
    geometry: &Geometry,
    key: u64,
    warnings: &mut Vec<String>,
) -> Result<CherenkovLight, String> {
    let p = EmitterParams::parse(params, true, warnings)?;
    let source = Source::Surface { prims, geometry };
    let (set, slowing) = tracks::trace(&p, &source, media, geometry, key);
    Ok(CherenkovLight::with_slowing(&p, set, slowing, media))
}
