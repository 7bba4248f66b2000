//! Media from the scene description (`MakeNamedMedium`): pbrt-v3's `homogeneous` and
//! `heterogeneous`, pbrt-v4's `homogeneous`, `uniformgrid` and `rgbgrid`'s absence (an error), named
//! presets, and our `water`. docs/media.md has the syntax.

use super::presets::preset;
use super::{Coefficients, GridMedium, HomogeneousMedium, Medium, PhaseDesc};
use cherenkov_core::math::{Mat3, Vec3};
use cherenkov_physics::water_optics;
use cherenkov_scene::{MediumDesc, Param, ParamValue, Scene, SpectrumDesc};
use cherenkov_shading::{Spectrum, SpectrumUsage};

/// Builds every medium of `scene`, in order (ids are indices into `scene.media`).
pub fn build_media(scene: &Scene, warnings: &mut Vec<String>) -> Result<Vec<Medium>, String> {
    scene
        .media
        .iter()
        .map(|m| build_medium(m, warnings))
        .collect()
}

/// A parameter list being read, remembering what was used.
struct Reader<'a> {
    desc: &'a MediumDesc,
    used: Vec<bool>,
}

impl<'a> Reader<'a> {
    fn new(desc: &'a MediumDesc) -> Self {
        let mut used = vec![false; desc.params.0.len()];
        for (u, p) in used.iter_mut().zip(&desc.params.0) {
            *u = p.name == "type";
        }
        Reader { desc, used }
    }

    fn take(&mut self, name: &str) -> Option<&'a Param> {
        let i = self.desc.params.0.iter().position(|p| p.name == name)?;
        self.used[i] = true;
        Some(&self.desc.params.0[i])
    }

    fn err(&self, p: Option<&Param>, msg: String) -> String {
        let loc = p.map(|p| &p.loc).unwrap_or(&self.desc.loc);
        format!("{loc}: {msg}")
    }

    fn float(&mut self, name: &str, default: f64) -> Result<f64, String> {
        let Some(p) = self.take(name) else {
            return Ok(default);
        };
        match &p.value {
            ParamValue::Float(v) if v.len() == 1 => Ok(v[0]),
            ParamValue::Int(v) if v.len() == 1 => Ok(v[0] as f64),
            _ => Err(self.err(Some(p), format!("expected one number for \"{name}\""))),
        }
    }

    fn floats(&mut self, name: &str) -> Result<Option<&'a [f64]>, String> {
        let Some(p) = self.take(name) else {
            return Ok(None);
        };
        match &p.value {
            ParamValue::Float(v) => Ok(Some(v)),
            _ => Err(self.err(Some(p), format!("expected numbers for \"{name}\""))),
        }
    }

    fn int(&mut self, name: &str, default: i64) -> Result<i64, String> {
        let Some(p) = self.take(name) else {
            return Ok(default);
        };
        match &p.value {
            ParamValue::Int(v) if v.len() == 1 => Ok(v[0]),
            _ => Err(self.err(Some(p), format!("expected one integer for \"{name}\""))),
        }
    }

    fn point(&mut self, name: &str, default: [f64; 3]) -> Result<Vec3, String> {
        let v = match self.take(name) {
            None => default,
            Some(p) => match &p.value {
                ParamValue::Vec3(v) if v.len() == 1 => v[0],
                ParamValue::Float(v) if v.len() == 3 => [v[0], v[1], v[2]],
                _ => return Err(self.err(Some(p), format!("expected a point for \"{name}\""))),
            },
        };
        Ok(Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32))
    }

    fn string(&mut self, name: &str) -> Result<Option<&'a str>, String> {
        let Some(p) = self.take(name) else {
            return Ok(None);
        };
        match &p.value {
            ParamValue::String(v) if v.len() == 1 => Ok(Some(&v[0])),
            _ => Err(self.err(Some(p), format!("expected one string for \"{name}\""))),
        }
    }

    /// An unbounded spectrum parameter (RGB upsampled as pbrt-v4's `RGBUnboundedSpectrum`).
    fn spectrum(&mut self, name: &str) -> Result<Option<Spectrum>, String> {
        let Some(p) = self.take(name) else {
            return Ok(None);
        };
        let desc = match &p.value {
            ParamValue::Spectrum(s) => s.clone(),
            ParamValue::Float(v) if v.len() == 1 => SpectrumDesc::Constant(v[0] as f32),
            _ => {
                return Err(self.err(
                    Some(p),
                    format!("expected an rgb, spectrum or number for \"{name}\""),
                ))
            }
        };
        if let SpectrumDesc::Named(n) = &desc {
            if cherenkov_physics::RefractiveIndex::named(n).is_some() || n.starts_with("glass-") {
                return Err(self.err(
                    Some(p),
                    format!(
                        "\"{name}\" names the refractive index \"{n}\", not a coefficient; for \
                         water as a medium use MakeNamedMedium's \"string type\" \"water\""
                    ),
                ));
            }
        }
        let negative = match &desc {
            SpectrumDesc::Sampled(pairs) => pairs.iter().any(|(_, v)| *v < 0.0),
            SpectrumDesc::Rgb(rgb) => rgb.iter().any(|v| *v < 0.0),
            SpectrumDesc::Constant(c) => *c < 0.0,
            _ => false,
        };
        if negative {
            return Err(self.err(Some(p), format!("\"{name}\" has a negative value")));
        }
        Spectrum::from_desc(&desc, SpectrumUsage::Unbounded)
            .map(Some)
            .map_err(|e| self.err(Some(p), e))
    }

    /// Warns about parameters nobody read.
    fn finish(self, what: &str, warnings: &mut Vec<String>) {
        for (p, used) in self.desc.params.0.iter().zip(&self.used) {
            if !used {
                warnings.push(format!(
                    "{}: \"{} {}\" is not a parameter of {what}; ignored",
                    p.loc, p.ty, p.name
                ));
            }
        }
    }
}

/// The coefficients shared by all medium types: `sigma_a`, `sigma_s` (or a `preset`), `scale`, `g`.
fn coefficients(r: &mut Reader, warnings: &mut Vec<String>) -> Result<Coefficients, String> {
    let g = r.float("g", 0.0)?;
    if !(g > -1.0 && g < 1.0) {
        let p = r.desc.params.get("g");
        return Err(r.err(
            p,
            format!("\"g\" is {g}; it must lie strictly between -1 and 1"),
        ));
    }
    let scale = r.float("scale", 1.0)?;
    if !(scale.is_finite() && scale >= 0.0) {
        let p = r.desc.params.get("scale");
        return Err(r.err(p, format!("\"scale\" is {scale}; it must be non-negative")));
    }
    let named = match r.string("preset")? {
        Some(name) => {
            let Some((s, a)) = preset(name) else {
                let p = r.desc.params.get("preset");
                return Err(r.err(
                    p,
                    format!(
                        "unknown scattering preset \"{name}\"; known: {}",
                        super::presets::PRESETS.map(|p| p.0).join(", ")
                    ),
                ));
            };
            Some((
                Spectrum::rgb(a, SpectrumUsage::Unbounded),
                Spectrum::rgb(s, SpectrumUsage::Unbounded),
            ))
        }
        None => None,
    };
    let given = (r.spectrum("sigma_a")?, r.spectrum("sigma_s")?);
    let (sigma_a, sigma_s) = match (named, given) {
        (Some(p), (None, None)) => p,
        (Some(p), (a, s)) => {
            warnings.push(format!(
                "{}: medium \"{}\" has a preset and sigma_a / sigma_s; the preset wins (pbrt's rule)",
                r.desc.loc, r.desc.name
            ));
            let _ = (a, s);
            p
        }
        (None, (Some(a), Some(s))) => (a, s),
        (None, (a, s)) => {
            warnings.push(format!(
                "{}: medium \"{}\" lacks {}; using 1 per unit (pbrt-v4's default)",
                r.desc.loc,
                r.desc.name,
                if a.is_none() { "sigma_a" } else { "sigma_s" }
            ));
            (
                a.unwrap_or(Spectrum::Constant(1.0)),
                s.unwrap_or(Spectrum::Constant(1.0)),
            )
        }
    };
    let largest = sigma_a.max_value().max(sigma_s.max_value()) as f64 * scale;
    if !(largest.is_finite() && largest < 1e12) {
        return Err(r.err(
            None,
            format!(
                "medium \"{}\": a coefficient of {largest:e} per unit is out of range",
                r.desc.name
            ),
        ));
    }
    Ok(Coefficients {
        sigma_a,
        sigma_s,
        scale: scale as f32,
        phase: PhaseDesc::HenyeyGreenstein(g as f32),
    })
}

/// Null collisions in a grid cost time in proportion to the majorant's optical depth: refuse grids
/// whose densest optical depth across their box is beyond any useful medium (a hang otherwise).
const MAX_GRID_OPTICAL_DEPTH: f64 = 1e6;

/// World-to-medium (linear part, translation) of a medium's transform.
fn world_to_medium(desc: &MediumDesc) -> Result<(Mat3, Vec3), String> {
    let m = &desc.transform.m_inv;
    if m.iter().flatten().any(|v| !v.is_finite()) || m[3] != [0.0, 0.0, 0.0, 1.0] {
        return Err(format!(
            "{}: the medium's transform is not an invertible affine map",
            desc.loc
        ));
    }
    let c = |j: usize| Vec3::new(m[0][j] as f32, m[1][j] as f32, m[2][j] as f32);
    Ok((
        Mat3::from_cols(c(0), c(1), c(2)),
        Vec3::new(m[0][3] as f32, m[1][3] as f32, m[2][3] as f32),
    ))
}

/// One medium.
fn build_medium(desc: &MediumDesc, warnings: &mut Vec<String>) -> Result<Medium, String> {
    let mut r = Reader::new(desc);
    let what = format!("a \"{}\" medium", desc.kind);
    let medium = match desc.kind.as_str() {
        "homogeneous" => {
            no_emission(&mut r, warnings);
            Medium::Homogeneous(HomogeneousMedium {
                coefficients: coefficients(&mut r, warnings)?,
            })
        }
        "heterogeneous" | "uniformgrid" => grid(&mut r, warnings)?,
        "water" => water(&mut r)?,
        "rgbgrid" | "nanovdb" | "cloud" => {
            return Err(format!(
            "{}: medium \"{}\": \"{}\" media are not supported; use uniformgrid (a density grid \
                 with spectral sigma_a and sigma_s)",
            desc.loc, desc.name, desc.kind
        ))
        }
        other => {
            return Err(format!(
                "{}: medium \"{}\" has type \"{other}\"; supported: homogeneous, heterogeneous \
                 (pbrt-v3), uniformgrid (pbrt-v4), water (docs/media.md)",
                desc.loc, desc.name
            ))
        }
    };
    r.finish(&what, warnings);
    Ok(medium)
}

/// Emission (pbrt-v4 `Le`, `Lescale`, `temperature`) is not rendered: a warning, not silence.
fn no_emission(r: &mut Reader, warnings: &mut Vec<String>) {
    for name in [
        "Le",
        "Lescale",
        "temperature",
        "temperaturecutoff",
        "temperaturescale",
    ] {
        if let Some(p) = r.take(name) {
            warnings.push(format!(
                "{}: medium \"{}\": emission (\"{name}\") is not rendered; the medium only absorbs \
                 and scatters",
                p.loc, r.desc.name
            ));
        }
    }
}

/// A density grid (pbrt-v3 `heterogeneous`, pbrt-v4 `uniformgrid`).
fn grid(r: &mut Reader, warnings: &mut Vec<String>) -> Result<Medium, String> {
    no_emission(r, warnings);
    let coefficients = coefficients(r, warnings)?;
    let mut n = [0usize; 3];
    for (k, name) in ["nx", "ny", "nz"].iter().enumerate() {
        let v = r.int(name, 1)?;
        if !(1..=4096).contains(&v) {
            let p = r.desc.params.get(name);
            return Err(r.err(p, format!("\"{name}\" is {v}; it must be in 1..=4096")));
        }
        n[k] = v as usize;
    }
    let p0 = r.point("p0", [0.0; 3])?;
    let p1 = r.point("p1", [1.0; 3])?;
    let density_param = r.desc.params.get("density");
    let density = r.floats("density")?.ok_or_else(|| {
        r.err(
            None,
            format!("grid medium \"{}\" needs \"float density\"", r.desc.name),
        )
    })?;
    let density: Vec<f32> = density.iter().map(|&v| v as f32).collect();
    let w2m = world_to_medium(r.desc)?;
    let grid = GridMedium::new(coefficients, density, n, (p0, p1), w2m)
        .map_err(|e| r.err(density_param, e))?;
    // The box's diagonal in world units, through the medium's transform.
    let t = &r.desc.transform;
    let a = t.point([p0.x as f64, p0.y as f64, p0.z as f64]);
    let b = t.point([p1.x as f64, p1.y as f64, p1.z as f64]);
    let diag = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
    let c = &grid.coefficients;
    let sigma = (c.sigma_a.max_value() + c.sigma_s.max_value()) as f64 * c.scale as f64;
    let depth = sigma * grid.max_density() as f64 * diag;
    if !(depth <= MAX_GRID_OPTICAL_DEPTH) {
        return Err(r.err(
            density_param,
            format!(
                "grid medium \"{}\" is {depth:e} optical depths across; at most {MAX_GRID_OPTICAL_DEPTH:e} \
                 are rendered",
                r.desc.name
            ),
        ));
    }
    Ok(Medium::Grid(grid))
}

/// Pure (or turbid) water, per scene unit of `metersperunit` metres: absorption after Pope & Fry,
/// molecular scattering after Morel, particles of `turbidity` per metre at 550 nm with mean cosine
/// `g` (crates/physics/src/water_optics.rs).
fn water(r: &mut Reader) -> Result<Medium, String> {
    let m = r.float("metersperunit", 1.0)?;
    let turbidity = r.float("turbidity", 0.0)?;
    let g = r.float("g", water_optics::PARTICLE_MEAN_COSINE)?;
    let scale = r.float("scale", 1.0)?;
    for (name, v, ok) in [
        ("metersperunit", m, m > 0.0),
        ("turbidity", turbidity, turbidity >= 0.0),
        ("g", g, g > -1.0 && g < 1.0),
        ("scale", scale, scale >= 0.0),
    ] {
        if !(ok && v.is_finite()) {
            let p = r.desc.params.get(name);
            return Err(r.err(p, format!("\"{name}\" of {v} is out of range")));
        }
    }
    let coefficients =
        water_coefficients(m, turbidity, g as f32, scale as f32).ok_or_else(|| {
            r.err(
                None,
                format!(
                    "water medium \"{}\": coefficients out of range",
                    r.desc.name
                ),
            )
        })?;
    Ok(Medium::Homogeneous(HomogeneousMedium { coefficients }))
}

/// Water's coefficients per scene unit (`m` metres): the absorption table at its own knots (so it is
/// reproduced exactly), scattering at 5 nm steps, over 360-830 nm; `None` if they overflow.
pub fn water_coefficients(m: f64, turbidity: f64, g: f32, scale: f32) -> Option<Coefficients> {
    let mut knots: Vec<f64> = vec![360.0];
    knots.extend(
        (0..water_optics::POPE_FRY_1997.len())
            .map(|i| water_optics::POPE_FRY_START_NM + water_optics::POPE_FRY_STEP_NM * i as f64),
    );
    knots.extend((0..water_optics::SMITH_BAKER_1981_NIR.len()).map(|i| 730.0 + 10.0 * i as f64));
    knots.push(830.0);
    let table = |f: &dyn Fn(f64) -> f64, at: &[f64]| {
        let pairs: Vec<(f32, f32)> = at
            .iter()
            .map(|&l| (l as f32, (f(l) * m * scale as f64) as f32))
            .collect();
        Spectrum::piecewise_linear(&pairs).ok()
    };
    let every5: Vec<f64> = (0..=94).map(|i| 360.0 + 5.0 * i as f64).collect();
    let sigma_a = table(&water_optics::absorption_per_m, &knots)?;
    let total = |l: f64| {
        water_optics::molecular_scattering_per_m(l)
            + water_optics::particle_scattering_per_m(l, turbidity)
    };
    let sigma_s = table(&total, &every5)?;
    let particles = table(
        &|l| water_optics::particle_scattering_per_m(l, turbidity),
        &every5,
    )?;
    Some(Coefficients {
        sigma_a,
        sigma_s,
        scale: 1.0,
        phase: PhaseDesc::Water {
            particle_sigma_s: particles,
            g,
        },
    })
}
