//! Lights: `point spot distant infinite` (v3 and v4 parameters), `diffuse` area lights and the
//! `cherenkov` light and area light (read by `cherenkov_light.rs`; docs/cherenkov-light.md, "Scene
//! syntax").
//!
//! A pbrt-v3 `"blackbody" [T scale]` folds its scale into the light's `scale`.

use crate::cherenkov_light;
use crate::description::*;
use crate::error::SceneError;
use crate::params::Params;
use crate::values::illuminant;
use std::path::Path;

fn p3(v: Option<[f64; 3]>, d: [f32; 3]) -> [f32; 3] {
    v.map_or(d, |v| v.map(|x| x as f32))
}

fn white() -> SpectrumDesc {
    SpectrumDesc::Rgb([1.0, 1.0, 1.0])
}

/// A grey factor from a spectrum: a constant, or an RGB triple with equal parts.
fn grey(s: &SpectrumDesc) -> Option<f32> {
    match s {
        SpectrumDesc::Constant(v) => Some(*v),
        SpectrumDesc::Rgb([r, g, b]) if r == g && g == b => Some(*r),
        _ => None,
    }
}

/// A light's `scale`: a float (v4) or a spectrum (v3 `"rgb scale"`), which must be grey.
fn light_scale(p: &mut Params, loc: &Loc, w: &mut Vec<Warning>) -> f32 {
    let Some((s, k)) = p.spectrum("scale", w) else {
        return 1.0;
    };
    grey(&s).map(|g| g * k).unwrap_or_else(|| {
        w.push(Warning {
            loc: p.loc("scale").unwrap_or_else(|| loc.clone()),
            message: format!("a coloured light scale ({s:?}) is not supported; 1 is used instead"),
        });
        1.0
    })
}

/// `LightSource "ty" ...`; `None` (with a warning) for light types that are not supported, an error
/// for a Cherenkov light's impossible values.
pub(crate) fn light(
    ty: &str,
    p: &mut Params,
    loc: Loc,
    base: &Path,
    w: &mut Vec<Warning>,
) -> Result<Option<LightKind>, SceneError> {
    if ty == "cherenkov" {
        let desc = cherenkov_light::read(p, false, &loc, w)?;
        return Ok(Some(LightKind::Cherenkov(desc)));
    }
    let mut scale = light_scale(p, &loc, w);
    Ok(Some(match ty {
        "point" => {
            let (intensity, k) = illuminant(p, "I", white(), w);
            LightKind::Point {
                from: p3(p.vec3("from", w), [0.0; 3]),
                intensity,
                scale: scale * k,
                power: p.float("power", w).map(|v| v as f32),
            }
        }
        "spot" => {
            let (intensity, k) = illuminant(p, "I", white(), w);
            LightKind::Spot {
                from: p3(p.vec3("from", w), [0.0; 3]),
                to: p3(p.vec3("to", w), [0.0, 0.0, 1.0]),
                cone_angle: p.f32_or("coneangle", 30.0, w),
                cone_delta: p.f32_or("conedelta", 5.0, w),
                intensity,
                scale: scale * k,
                power: p.float("power", w).map(|v| v as f32),
            }
        }
        "distant" => {
            let (radiance, k) = illuminant(p, "L", white(), w);
            LightKind::Distant {
                from: p3(p.vec3("from", w), [0.0; 3]),
                to: p3(p.vec3("to", w), [0.0, 0.0, 1.0]),
                radiance,
                scale: scale * k,
                illuminance: p.float("illuminance", w).map(|v| v as f32),
            }
        }
        "infinite" => {
            let (v3, v4) = (p.string("mapname", w), p.string("filename", w));
            let equal_area = v4.is_some();
            let file = v4.or(v3).filter(|f| !f.is_empty());
            let has_l = p.peek("L").is_some();
            let (radiance, k) = illuminant(p, "L", white(), w);
            if file.is_some() && has_l {
                // pbrt-v3 multiplies the map by L; a grey L folds into the scale.
                match grey(&radiance) {
                    Some(g) => scale *= g * k,
                    None => w.push(Warning {
                        loc: p.loc("L").unwrap_or_else(|| loc.clone()),
                        message:
                            "a coloured \"L\" multiplying an environment image is not supported; \
                                  the image is used without it instead"
                                .into(),
                    }),
                }
            } else {
                scale *= k;
            }
            p.ignore(&["samples", "portal"]);
            let filename = file.map(|f| base.join(f));
            if let Some(f) = &filename {
                if !f.is_file() {
                    w.push(Warning {
                        loc: loc.clone(),
                        message: format!("environment image {} does not exist; the renderer will fail to load it", f.display()),
                    });
                }
            }
            LightKind::Infinite {
                radiance: if filename.is_none() {
                    Some(radiance)
                } else {
                    None
                },
                filename,
                equal_area,
                scale,
                illuminance: p.float("illuminance", w).map(|v| v as f32),
            }
        }
        _ => {
            w.push(Warning {
                loc,
                message: format!("unsupported light \"{ty}\"; it is left out of the scene"),
            });
            p.ignore_all();
            return Ok(None);
        }
    }))
}

/// `AreaLightSource "ty" ...`: applies to the shapes that follow in the same attribute block.
pub(crate) fn area_light(
    ty: &str,
    p: &mut Params,
    loc: Loc,
    w: &mut Vec<Warning>,
) -> Result<Option<AreaLightDesc>, SceneError> {
    Ok(match ty {
        "diffuse" => {
            let (l, k) = illuminant(p, "L", white(), w);
            p.ignore(&["samples", "nsamples"]);
            if let Some(l) = p.loc("filename") {
                p.ignore(&["filename"]);
                w.push(Warning {
                    loc: l,
                    message:
                        "image area lights are not supported; the constant \"L\" is used instead"
                            .into(),
                });
            }
            Some(AreaLightDesc::Diffuse {
                l,
                two_sided: p.bool("twosided", w).unwrap_or(false),
                scale: p.f32_or("scale", 1.0, w) * k,
                power: p.float("power", w).map(|v| v as f32),
            })
        }
        "cherenkov" => Some(AreaLightDesc::Cherenkov(cherenkov_light::read(
            p, true, &loc, w,
        )?)),
        _ => {
            w.push(Warning {
                loc,
                message: format!(
                    "unsupported area light \"{ty}\"; the shapes that follow do not emit"
                ),
            });
            p.ignore_all();
            None
        }
    })
}
