//! Media from the scene description (`MakeNamedMedium`): pbrt-v3's `homogeneous` and
//! `heterogeneous`, pbrt-v4's `homogeneous` and `uniformgrid`. docs/media.md has the syntax.

use super::{Coefficients, GridMedium, HomogeneousMedium, Medium, PhaseDesc};
use cherenkov_core::math::{Mat3, Vec3};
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

    #[allow(dead_code)] // presets read it (step 2)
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
    let (sigma_a, sigma_s) = match (r.spectrum("sigma_a")?, r.spectrum("sigma_s")?) {
        (Some(a), Some(s)) => (a, s),
        (a, s) => {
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
    Ok(Coefficients {
        sigma_a,
        sigma_s,
        scale: scale as f32,
        phase: PhaseDesc::HenyeyGreenstein(g as f32),
    })
}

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
        "homogeneous" => Medium::Homogeneous(HomogeneousMedium {
            coefficients: coefficients(&mut r, warnings)?,
        }),
        "heterogeneous" | "uniformgrid" => grid(&mut r, warnings)?,
        other => {
            return Err(format!(
                "{}: medium \"{}\" has type \"{other}\"; supported: homogeneous, heterogeneous \
                 (pbrt-v3), uniformgrid (pbrt-v4)",
                desc.loc, desc.name
            ))
        }
    };
    r.finish(&what, warnings);
    Ok(medium)
}

/// A density grid (pbrt-v3 `heterogeneous`, pbrt-v4 `uniformgrid`).
fn grid(r: &mut Reader, warnings: &mut Vec<String>) -> Result<Medium, String> {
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
    GridMedium::new(coefficients, density, n, (p0, p1), w2m)
        .map(Medium::Grid)
        .map_err(|e| r.err(density_param, e))
}
