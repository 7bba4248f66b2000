//! Camera, film, sampler, pixel filter and integrator settings, with pbrt's defaults; pbrt-v3 and
//! pbrt-v4 names (`Film "image"` / `"rgb"`, `xwidth` / `xradius`) map to one description.

use crate::description::*;
use crate::error::SceneError;
use crate::limits::{self, MAX_ITERATIONS, MAX_PHOTONS_PER_ITERATION, MAX_PIXEL_SAMPLES};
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
        time: None,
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

/// Positive and finite.
fn positive(v: f64) -> bool {
    v > 0.0 && v.is_finite()
}

/// `Camera "name" ...` with the given camera-to-world transform.
pub(crate) fn camera(
    name: &str,
    p: &mut Params,
    transform: Transform,
    loc: Loc,
    w: &mut Vec<Warning>,
) -> Result<CameraDesc, SceneError> {
    let kind = match name {
        "perspective" => CameraKind::Perspective {
            fov: p.float_where(
                "fov",
                90.0,
                "in (0, 180) degrees",
                |v| v > 0.0 && v < 180.0,
                w,
            )? as f32,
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
    let screen_window = match p.floats("screenwindow", w) {
        None => None,
        Some(v) if v.len() == 4 && v[0] < v[1] && v[2] < v[3] => {
            Some([v[0] as f32, v[1] as f32, v[2] as f32, v[3] as f32])
        }
        Some(v) => {
            return Err(SceneError::new(
                p.loc("screenwindow").unwrap_or_default(),
                format!("expected \"screenwindow\" as 4 numbers [x0 x1 y0 y1] with x0 < x1 and y0 < y1, found {v:?}"),
            ))
        }
    };
    // Time and aspect settings that do not change a still image of the default aspect.
    p.ignore(&["shutteropen", "shutterclose", "halffov"]);
    Ok(CameraDesc {
        kind,
        transform,
        lens_radius: p.float_where(
            "lensradius",
            0.0,
            "zero or positive",
            |v| v >= 0.0 && v.is_finite(),
            w,
        )? as f32,
        focal_distance: p.float_where("focaldistance", 1e6, "positive", positive, w)? as f32,
        screen_window,
        loc,
    })
}

/// `Film "image"` (v3), `"rgb"`, `"gbuffer"`, `"spectral"` (v4).
pub(crate) fn film(
    name: &str,
    p: &mut Params,
    loc: Loc,
    w: &mut Vec<Warning>,
) -> Result<FilmDesc, SceneError> {
    if !matches!(name, "image" | "rgb" | "gbuffer" | "spectral" | "transient") {
        w.push(Warning {
            loc: loc.clone(),
            message: format!("unknown film \"{name}\"; an RGB film is used instead"),
        });
    }
    let mut crop = [0.0, 1.0, 0.0, 1.0];
    if let Some(v) = p.floats("cropwindow", w) {
        // pbrt-v3 sorts each pair, so [x1 x0 y1 y0] is the same window.
        let ok = v.len() == 4
            && v.iter().all(|c| (0.0..=1.0).contains(c))
            && v[0] != v[1]
            && v[2] != v[3];
        if !ok {
            return Err(SceneError::new(
                p.loc("cropwindow").unwrap_or_default(),
                format!(
                    "expected \"cropwindow\" as 4 numbers [x0 x1 y0 y1] in [0, 1] with x0 != x1 and y0 != y1, found {v:?}"
                ),
            ));
        }
        crop = [
            v[0].min(v[1]) as f32,
            v[0].max(v[1]) as f32,
            v[2].min(v[3]) as f32,
            v[2].max(v[3]) as f32,
        ];
    }
    let max = i64::from(u32::MAX);
    let x_resolution = p.int_in("xresolution", 1280, 1, max, w)? as u32;
    let y_resolution = p.int_in("yresolution", 720, 1, max, w)? as u32;
    limits::check_film_size(x_resolution, y_resolution, crop).map_err(|m| {
        SceneError::new(
            p.loc("xresolution")
                .or_else(|| p.loc("yresolution"))
                .unwrap_or_else(|| loc.clone()),
            m,
        )
    })?;
    let time = film_time(p, &loc, w)?;
    Ok(FilmDesc {
        x_resolution,
        y_resolution,
        crop_window: crop,
        filename: p.string("filename", w),
        time,
        loc,
    })
}

/// Light speed in vacuum, metres per ns (exact), for time bins given in optical path length.
const C_M_PER_NS: f64 = 0.299_792_458;

/// The film's time bins, if `"integer timebins"` is given (docs/transient.md).
fn film_time(
    p: &mut Params,
    loc: &Loc,
    w: &mut Vec<Warning>,
) -> Result<Option<FilmTime>, SceneError> {
    let at = |p: &Params, name: &str| p.loc(name).unwrap_or_else(|| loc.clone());
    let unit = p.string("timeunit", w);
    let Some(bins) = p.int("timebins", w) else {
        for name in ["timestart", "timebin", "timeunwarped"] {
            if p.peek(name).is_some() {
                let l = at(p, name);
                p.ignore(&[name]);
                w.push(Warning {
                    loc: l,
                    message: format!("\"{name}\" without \"integer timebins\" is not used"),
                });
            }
        }
        return Ok(None);
    };
    if !(1..=100_000).contains(&bins) {
        return Err(SceneError::new(
            at(p, "timebins"),
            format!("expected \"timebins\" in 1..=100000, found {bins}"),
        ));
    }
    let scale = match unit.as_deref() {
        None | Some("ns") => 1.0,
        Some("m") => 1.0 / C_M_PER_NS,
        Some(other) => {
            return Err(SceneError::new(
                at(p, "timeunit"),
                format!("unknown \"timeunit\" \"{other}\" (expected ns or m)"),
            ))
        }
    };
    let start_loc = at(p, "timestart");
    let start = p.float("timestart", w).unwrap_or(0.0);
    if !start.is_finite() {
        return Err(SceneError::new(start_loc, "\"timestart\" must be finite"));
    }
    let bin_loc = at(p, "timebin");
    let bin = p.float("timebin", w).ok_or_else(|| {
        SceneError::new(
            bin_loc.clone(),
            "\"integer timebins\" needs \"float timebin\", the width of a bin",
        )
    })?;
    if !(bin > 0.0 && bin.is_finite()) {
        return Err(SceneError::new(
            bin_loc,
            format!("expected a positive \"timebin\", found {bin}"),
        ));
    }
    Ok(Some(FilmTime {
        start_ns: start * scale,
        bin_ns: bin * scale,
        bins: bins as u32,
        unwarped: p.bool("timeunwarped", w).unwrap_or(false),
    }))
}

/// `Sampler "name" ...`: keeps the name, the samples per pixel and the seed.
pub(crate) fn sampler(
    name: &str,
    p: &mut Params,
    loc: &Loc,
    w: &mut Vec<Warning>,
) -> Result<SamplerDesc, SceneError> {
    let max = i64::from(MAX_PIXEL_SAMPLES);
    let pixel_samples = if name == "stratified" {
        let x = p.int_in("xsamples", 4, 1, max, w)?;
        let y = p.int_in("ysamples", 4, 1, max, w)?;
        p.ignore(&["jitter"]);
        if x * y > max {
            return Err(SceneError::new(
                p.loc("xsamples").unwrap_or_else(|| loc.clone()),
                format!(
                    "expected at most {max} samples per pixel, found {x} x {y} = {}",
                    x * y
                ),
            ));
        }
        x * y
    } else {
        p.int_in("pixelsamples", 16, 1, max, w)?
    };
    p.ignore(&["dimensions", "randomization"]);
    Ok(SamplerDesc {
        name: name.into(),
        pixel_samples: pixel_samples as u32,
        seed: p.int("seed", w).map(|s| s as u64),
    })
}

/// `PixelFilter "name" ...`: v3 `xwidth`/`ywidth` and v4 `xradius`/`yradius` are both half-widths.
pub(crate) fn filter(
    name: &str,
    p: &mut Params,
    loc: Loc,
    w: &mut Vec<Warning>,
) -> Result<FilterDesc, SceneError> {
    let (kind, r) = match name {
        "box" => (FilterKind::Box, 0.5),
        "triangle" => (FilterKind::Triangle, 2.0),
        "gaussian" => (
            FilterKind::Gaussian {
                sigma: p.float_where("sigma", 0.5, "positive", positive, w)? as f32,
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
            return Ok(default_filter());
        }
    };
    let mut radius = [r; 2];
    for (i, (v4, v3)) in [("xradius", "xwidth"), ("yradius", "ywidth")]
        .into_iter()
        .enumerate()
    {
        let name = if p.peek(v4).is_some() { v4 } else { v3 };
        radius[i] = p.float_where(name, f64::from(r), "positive", positive, w)? as f32;
    }
    Ok(FilterDesc { kind, radius })
}

/// `Integrator "name" ...`: every parameter is kept; `maxdepth` defaults to 5.
pub(crate) fn integrator(
    name: &str,
    mut p: Params,
    loc: Loc,
    w: &mut Vec<Warning>,
) -> Result<IntegratorDesc, SceneError> {
    let max_depth = p.int_in("maxdepth", 5, 0, i64::from(u32::MAX), w)? as u32;
    // The SPPM settings the renderer reads from the raw list, checked here so they are located.
    let max_iterations = i64::from(MAX_ITERATIONS);
    for n in ["iterations", "numiterations"] {
        p.int_in(n, 1, 1, max_iterations, w)?;
    }
    // pbrt-v4's default -1 means one photon per pixel.
    if p.int_in(
        "photonsperiteration",
        -1,
        -1,
        MAX_PHOTONS_PER_ITERATION as i64,
        w,
    )? == 0
    {
        return Err(SceneError::new(
            p.loc("photonsperiteration").unwrap_or_default(),
            "expected \"photonsperiteration\" positive (or -1 for one per pixel), found 0",
        ));
    }
    p.float_where("radius", 1.0, "positive", positive, w)?;
    p.float_where("alpha", 0.5, "in (0, 1]", |a| a > 0.0 && a <= 1.0, w)?;
    Ok(IntegratorDesc {
        name: name.into(),
        max_depth,
        params: p.into_list(w),
        loc,
    })
}
