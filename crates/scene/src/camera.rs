//! Camera, film, sampler, pixel filter and integrator settings, with pbrt's defaults; pbrt-v3 and
//! pbrt-v4 names (`Film "image"` / `"rgb"`, `xwidth` / `xradius`) map to one description.

use crate::description::*;
use crate::params::Params;

/// pbrt's default camera: perspective, 90 degrees, at the origin looking down +z.
pub(crate) fn default_camera() -> CameraDesc {
    CameraDesc {
        kind: CameraKind::Perspective { fov: 90.0 },
        transform: Transform::IDENTITY,
        lens_radius: 0.0,
        focal_distance: 1e6,
        screen_window: None,
        loc: Loc::default(),
    }
}

/// pbrt-v4's default film: 1280x720, no crop.
pub(crate) fn default_film() -> FilmDesc {
    FilmDesc {
        x_resolution: 1280,
        y_resolution: 720,
        crop_window: [0.0, 1.0, 0.0, 1.0],
        filename: None,
        loc: Loc::default(),
    }
}

/// pbrt-v4's default sampler: zsobol, 16 samples per pixel.
pub(crate) fn default_sampler() -> SamplerDesc {
    SamplerDesc {
        name: "zsobol".into(),
        pixel_samples: 16,
        seed: None,
    }
}

/// pbrt-v4's default filter: Gaussian, radius 1.5, sigma 0.5.
pub(crate) fn default_filter() -> FilterDesc {
    FilterDesc {
        kind: FilterKind::Gaussian {
            sigma: 0.5,
            alpha: 2.0,
        },
        radius: [1.5, 1.5],
    }
}

/// The default integrator: path tracing, depth 5.
pub(crate) fn default_integrator() -> IntegratorDesc {
    IntegratorDesc {
        name: "path".into(),
        max_depth: 5,
        params: ParamList::default(),
        loc: Loc::default(),
    }
}

fn positive_u32(v: Option<i64>, default: u32) -> u32 {
    match v {
        Some(x) if x > 0 => x.min(u32::MAX as i64) as u32,
        _ => default,
    }
}

/// `Camera "name" ...` with the given camera-to-world transform.
pub(crate) fn camera(
    name: &str,
    p: &mut Params,
    transform: Transform,
    loc: Loc,
    w: &mut Vec<Warning>,
) -> CameraDesc {
    let kind = match name {
        "perspective" => CameraKind::Perspective {
            fov: p.f32_or("fov", 90.0, w),
        },
        "orthographic" => CameraKind::Orthographic,
        _ => {
            w.push(Warning {
                loc: loc.clone(),
                message: format!("unsupported camera \"{name}\"; a perspective camera with fov 90 is used instead"),
            });
            CameraKind::Perspective { fov: 90.0 }
        }
    };
    let screen_window = p
        .floats("screenwindow", w)
        .and_then(|v| (v.len() == 4).then(|| [v[0] as f32, v[1] as f32, v[2] as f32, v[3] as f32]));
    // Time and aspect settings that do not change a still image of the default aspect.
    p.ignore(&["shutteropen", "shutterclose", "halffov"]);
    CameraDesc {
        kind,
        transform,
        lens_radius: p.f32_or("lensradius", 0.0, w),
        focal_distance: p.f32_or("focaldistance", 1e6, w),
        screen_window,
        loc,
    }
}

/// `Film "image"` (v3), `"rgb"`, `"gbuffer"`, `"spectral"` (v4).
pub(crate) fn film(name: &str, p: &mut Params, loc: Loc, w: &mut Vec<Warning>) -> FilmDesc {
    if !matches!(name, "image" | "rgb" | "gbuffer" | "spectral") {
        w.push(Warning {
            loc: loc.clone(),
            message: format!("unknown film \"{name}\"; an RGB film is used instead"),
        });
    }
    let mut crop = [0.0, 1.0, 0.0, 1.0];
    if let Some(v) = p.floats("cropwindow", w) {
        if v.len() == 4 {
            let c = |a: f64| a.clamp(0.0, 1.0) as f32;
            crop = [
                c(v[0].min(v[1])),
                c(v[0].max(v[1])),
                c(v[2].min(v[3])),
                c(v[2].max(v[3])),
            ];
        } else if let Some(l) = p.loc("cropwindow") {
            w.push(Warning {
                loc: l,
                message: "cropwindow needs 4 values; the whole image is used instead".into(),
            });
        }
    }
    FilmDesc {
        x_resolution: positive_u32(p.int("xresolution", w), 1280),
        y_resolution: positive_u32(p.int("yresolution", w), 720),
        crop_window: crop,
        filename: p.string("filename", w),
        loc,
    }
}

/// `Sampler "name" ...`: keeps the name, the samples per pixel and the seed.
pub(crate) fn sampler(name: &str, p: &mut Params, w: &mut Vec<Warning>) -> SamplerDesc {
    let pixel_samples = if name == "stratified" {
        let x = positive_u32(p.int("xsamples", w), 4);
        let y = positive_u32(p.int("ysamples", w), 4);
        p.ignore(&["jitter"]);
        x.saturating_mul(y)
    } else {
        positive_u32(p.int("pixelsamples", w), 16)
    };
    p.ignore(&["dimensions", "randomization"]);
    SamplerDesc {
        name: name.into(),
        pixel_samples,
        seed: p.int("seed", w).map(|s| s as u64),
    }
}

/// `PixelFilter "name" ...`: v3 `xwidth`/`ywidth` and v4 `xradius`/`yradius` are both half-widths.
pub(crate) fn filter(name: &str, p: &mut Params, loc: Loc, w: &mut Vec<Warning>) -> FilterDesc {
    let (kind, r) = match name {
        "box" => (FilterKind::Box, 0.5),
        "triangle" => (FilterKind::Triangle, 2.0),
        "gaussian" => (
            FilterKind::Gaussian {
                sigma: p.f32_or("sigma", 0.5, w),
                alpha: p.f32_or("alpha", 2.0, w),
            },
            1.5,
        ),
        "mitchell" => (
            FilterKind::Mitchell {
                b: p.f32_or("B", 1.0 / 3.0, w),
                c: p.f32_or("C", 1.0 / 3.0, w),
            },
            2.0,
        ),
        "sinc" | "lanczos" => (
            FilterKind::Sinc {
                tau: p.f32_or("tau", 3.0, w),
            },
            4.0,
        ),
        _ => {
            w.push(Warning {
                loc,
                message: format!("unknown pixel filter \"{name}\"; a Gaussian filter (radius 1.5) is used instead"),
            });
            return default_filter();
        }
    };
    let rx = p.float("xradius", w).or_else(|| p.float("xwidth", w));
    let ry = p.float("yradius", w).or_else(|| p.float("ywidth", w));
    FilterDesc {
        kind,
        radius: [rx.map_or(r, |v| v as f32), ry.map_or(r, |v| v as f32)],
    }
}

/// `Integrator "name" ...`: every parameter is kept; `maxdepth` defaults to 5.
pub(crate) fn integrator(
    name: &str,
    mut p: Params,
    loc: Loc,
    w: &mut Vec<Warning>,
) -> IntegratorDesc {
    let max_depth = match p.int("maxdepth", w) {
        Some(d) if d >= 0 => d.min(u32::MAX as i64) as u32,
        Some(d) => {
            w.push(Warning {
                loc: p.loc("maxdepth").unwrap_or_else(|| loc.clone()),
                message: format!("maxdepth {d} is negative; 5 is used instead"),
            });
            5
        }
        None => 5,
    };
    IntegratorDesc {
        name: name.into(),
        max_depth,
        params: p.into_list(w),
        loc,
    }
}
