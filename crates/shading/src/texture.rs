//! Float and spectrum textures: constant, imagemap (bilinear, repeat/black/clamp, scale, invert), 2D
//! checkerboard, scale and mix, all with pbrt's (u, v) mapping `s = su u + du`, `t = sv v + dv`.
//!
//! ```text
//! Texture "wood" "spectrum" "imagemap" "string filename" "textures/wood1.tga" "float uscale" 4
//! Texture "checks" "spectrum" "checkerboard" "rgb tex1" [0.1 0.1 0.1] "rgb tex2" [0.9 0.9 0.9]
//! Material "diffuse" "texture reflectance" "wood"
//! ```
//!
//! Image textures keep their RGB texels and turn a looked-up RGB into a spectrum per lookup, through the
//! coarse Jakob-Hanika table ([`crate::spectrum::rgb2spec::SigmoidTable`]), as an albedo (clamped to
//! [0, 1]) or, for unbounded parameters, scaled into range first.

use crate::image::{load_image_encoded, RgbImage};
use crate::spectrum::rgb2spec::SigmoidTable;
use crate::spectrum::{Spectrum, SpectrumUsage};
use cherenkov_core::math::Vec2;
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths, N_WAVELENGTHS};
use cherenkov_scene::{
    FloatTex, Scene, SpectrumDesc, SpectrumTex, TextureKind, TextureMapping, WrapMode,
};
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;

/// Deepest chain of textures referring to textures (guards cycles).
const MAX_DEPTH: u32 = 16;

/// A constant spectrum prepared for every use it may be put to.
#[derive(Clone, Debug, PartialEq)]
pub struct ConstSpectrum {
    /// As a reflectance.
    pub albedo: Spectrum,
    /// As an unbounded quantity.
    pub unbounded: Spectrum,
    /// As a float (mean of the unbounded spectrum, or the value itself).
    pub float: f32,
}

impl ConstSpectrum {
    /// Prepares `desc`.
    pub fn new(desc: &SpectrumDesc) -> Result<ConstSpectrum, String> {
        let albedo = Spectrum::from_desc(desc, SpectrumUsage::Albedo)?;
        let unbounded = Spectrum::from_desc(desc, SpectrumUsage::Unbounded)?;
        let float = match desc {
            SpectrumDesc::Constant(v) => *v,
            SpectrumDesc::Rgb(c) => (c[0] + c[1] + c[2]) / 3.0,
            _ => unbounded.mean(),
        };
        Ok(ConstSpectrum {
            albedo,
            unbounded,
            float,
        })
    }

    /// A constant float.
    pub fn from_float(v: f32) -> ConstSpectrum {
        ConstSpectrum {
            albedo: Spectrum::Constant(v.clamp(0.0, 1.0)),
            unbounded: Spectrum::Constant(v),
            float: v,
        }
    }

    fn spectrum(&self, usage: SpectrumUsage) -> &Spectrum {
        match usage {
            SpectrumUsage::Albedo => &self.albedo,
            _ => &self.unbounded,
        }
    }
}

/// A texture input: a constant or another texture.
#[derive(Clone, Debug, PartialEq)]
pub enum TexInput {
    /// A constant.
    Const(ConstSpectrum),
    /// Index into [`Textures`].
    Tex(u32),
}

impl TexInput {
    /// From a scene spectrum parameter.
    pub fn from_spectrum(t: &SpectrumTex) -> Result<TexInput, String> {
        Ok(match t {
            SpectrumTex::Value(d) => TexInput::Const(ConstSpectrum::new(d)?),
            SpectrumTex::Texture(i) => TexInput::Tex(*i),
        })
    }

    /// From a scene float parameter.
    pub fn from_float(t: &FloatTex) -> TexInput {
        match t {
            FloatTex::Value(v) => TexInput::Const(ConstSpectrum::from_float(*v)),
            FloatTex::Texture(i) => TexInput::Tex(*i),
        }
    }

    /// The constant value as a float, if constant.
    pub fn as_const_float(&self) -> Option<f32> {
        match self {
            TexInput::Const(c) => Some(c.float),
            TexInput::Tex(_) => None,
        }
    }
}

/// The (u, v) -> (s, t) mapping.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UvMapping {
    su: f32,
    sv: f32,
    du: f32,
    dv: f32,
}

impl UvMapping {
    fn map(&self, uv: Vec2) -> Vec2 {
        Vec2::new(self.su * uv.x + self.du, self.sv * uv.y + self.dv)
    }
}

#[derive(Clone, Debug)]
enum Node {
    Const(ConstSpectrum),
    Image {
        image: Arc<RgbImage>,
        wrap: WrapMode,
        scale: f32,
        invert: bool,
    },
    Checkerboard(TexInput, TexInput),
    Scale(TexInput, TexInput),
    Mix(TexInput, TexInput, TexInput),
}

#[derive(Clone, Debug)]
struct Texture {
    node: Node,
    mapping: UvMapping,
}

/// All textures of a scene, indexed as `scene.textures`.
#[derive(Clone, Debug, Default)]
pub struct Textures {
    textures: Vec<Texture>,
    warnings: Vec<String>,
}

fn wrap_coord(i: i64, n: u32, wrap: WrapMode) -> Option<i64> {
    let n = n as i64;
    match wrap {
        WrapMode::Repeat => Some(i.rem_euclid(n)),
        WrapMode::Clamp => Some(i.clamp(0, n - 1)),
        WrapMode::Black => (0..n).contains(&i).then_some(i),
    }
}

/// Bilinear lookup at (s, t) with t = 0 at the bottom of the image (pbrt's convention).
pub fn bilerp(image: &RgbImage, st: Vec2, wrap: WrapMode) -> [f32; 3] {
    let x = st.x * image.width as f32 - 0.5;
    let y = (1.0 - st.y) * image.height as f32 - 0.5;
    if !x.is_finite() || !y.is_finite() {
        return [0.0; 3];
    }
    let (x0, y0) = (x.floor(), y.floor());
    let (dx, dy) = (x - x0, y - y0);
    let (x0, y0) = (x0 as i64, y0 as i64);
    let texel = |xi: i64, yi: i64| -> [f32; 3] {
        match (
            wrap_coord(xi, image.width, wrap),
            wrap_coord(yi, image.height, wrap),
        ) {
            (Some(a), Some(b)) => image.get(a, b),
            _ => [0.0; 3],
        }
    };
    let (a, b, c, d) = (
        texel(x0, y0),
        texel(x0 + 1, y0),
        texel(x0, y0 + 1),
        texel(x0 + 1, y0 + 1),
    );
    [0, 1, 2].map(|k| {
        (1.0 - dx) * (1.0 - dy) * a[k]
            + dx * (1.0 - dy) * b[k]
            + (1.0 - dx) * dy * c[k]
            + dx * dy * d[k]
    })
}

/// An RGB triple as spectral values at `w`, through the coarse upsampling table.
pub fn rgb_to_sampled(
    rgb: [f32; 3],
    w: &SampledWavelengths,
    usage: SpectrumUsage,
) -> SampledSpectrum {
    let rgb = rgb.map(|v| if v.is_finite() { v.max(0.0) } else { 0.0 });
    let (poly, scale) = match usage {
        SpectrumUsage::Albedo => (SigmoidTable::get().lookup(rgb.map(|v| v.min(1.0))), 1.0),
        _ => {
            let m = rgb[0].max(rgb[1]).max(rgb[2]);
            if m == 0.0 {
                return SampledSpectrum::zero();
            }
            (
                SigmoidTable::get().lookup(rgb.map(|v| v / (2.0 * m))),
                2.0 * m,
            )
        }
    };
    let mut s = [0.0; N_WAVELENGTHS];
    for (si, &l) in s.iter_mut().zip(&w.lambda) {
        *si = scale * poly.eval(l);
    }
    let mut out = SampledSpectrum(s);
    if usage == SpectrumUsage::Illuminant {
        for i in 0..N_WAVELENGTHS {
            out.0[i] *= crate::spectrum::illuminant::d65(w.lambda[i]);
        }
    }
    out
}

impl Textures {
    /// Builds every texture of `scene`, loading each image file once. A texture whose image cannot be
    /// read becomes a constant 0.5 grey with a warning.
    pub fn from_scene(scene: &Scene) -> Result<Textures, String> {
        let mut images: HashMap<(PathBuf, bool), Arc<RgbImage>> = HashMap::new();
        let mut textures = Vec::with_capacity(scene.textures.len());
        let mut warnings = Vec::new();
        let mut any_image = false;
        for t in &scene.textures {
            let TextureMapping::Uv { su, sv, du, dv } = t.mapping;
            let mapping = UvMapping { su, sv, du, dv };
            let ctx = |e: String| format!("{}: texture \"{}\": {e}", t.loc, t.name);
            let node = match &t.kind {
                TextureKind::Constant(v) => match TexInput::from_spectrum(v).map_err(ctx)? {
                    TexInput::Const(c) => Node::Const(c),
                    TexInput::Tex(i) => Node::Scale(
                        TexInput::Tex(i),
                        TexInput::Const(ConstSpectrum::from_float(1.0)),
                    ),
                },
                TextureKind::ImageMap {
                    filename,
                    wrap,
                    scale,
                    invert,
                    srgb,
                } => {
                    let key = (filename.clone(), *srgb);
                    let loaded = match images.get(&key) {
                        Some(i) => Ok(i.clone()),
                        None => load_image_encoded(filename, *srgb).map(Arc::new),
                    };
                    match loaded {
                        Ok(image) => {
                            images.insert(key, image.clone());
                            any_image = true;
                            Node::Image {
                                image,
                                wrap: *wrap,
                                scale: if scale.is_finite() { *scale } else { 1.0 },
                                invert: *invert,
                            }
                        }
                        Err(e) => {
                            warnings.push(ctx(format!("{e}; using a constant 0.5 instead")));
                            Node::Const(ConstSpectrum::from_float(0.5))
                        }
                    }
                }
                TextureKind::Checkerboard { tex1, tex2 } => Node::Checkerboard(
                    TexInput::from_spectrum(tex1).map_err(ctx)?,
                    TexInput::from_spectrum(tex2).map_err(ctx)?,
                ),
                TextureKind::Scale { tex, scale } => Node::Scale(
                    TexInput::from_spectrum(tex).map_err(ctx)?,
                    TexInput::from_spectrum(scale).map_err(ctx)?,
                ),
                TextureKind::Mix { tex1, tex2, amount } => Node::Mix(
                    TexInput::from_spectrum(tex1).map_err(ctx)?,
                    TexInput::from_spectrum(tex2).map_err(ctx)?,
                    TexInput::from_float(amount),
                ),
            };
            textures.push(Texture { node, mapping });
        }
        if any_image {
            // Build the upsampling table now rather than on the first lookup of a render thread.
            SigmoidTable::get();
        }
        Ok(Textures { textures, warnings })
    }

    /// Number of textures.
    pub fn len(&self) -> usize {
        self.textures.len()
    }

    /// True if there are none.
    pub fn is_empty(&self) -> bool {
        self.textures.is_empty()
    }

    /// Problems met while building (unreadable images).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// Evaluates a float input at surface coordinates `uv`.
    pub fn eval_float(&self, input: &TexInput, uv: Vec2) -> f32 {
        self.float_at(input, uv, 0)
    }

    /// Evaluates a spectrum input at `uv` and the path's wavelengths, for the given use.
    pub fn eval_spectrum(
        &self,
        input: &TexInput,
        uv: Vec2,
        w: &SampledWavelengths,
        usage: SpectrumUsage,
    ) -> SampledSpectrum {
        let s = self.spectrum_at(input, uv, w, usage, 0);
        match usage {
            SpectrumUsage::Albedo => s.map(|v| v.clamp(0.0, 1.0)),
            _ => s.map(|v| if v.is_finite() { v } else { 0.0 }),
        }
    }

    fn float_at(&self, input: &TexInput, uv: Vec2, depth: u32) -> f32 {
        match input {
            TexInput::Const(c) => c.float,
            TexInput::Tex(i) => {
                let Some(t) = self.textures.get(*i as usize) else {
                    return 0.0;
                };
                if depth > MAX_DEPTH {
                    return 0.0;
                }
                let st = t.mapping.map(uv);
                match &t.node {
                    Node::Const(c) => c.float,
                    Node::Image {
                        image,
                        wrap,
                        scale,
                        invert,
                    } => {
                        let rgb = bilerp(image, st, *wrap);
                        let v = (rgb[0] + rgb[1] + rgb[2]) / 3.0 * scale;
                        if *invert {
                            (1.0 - v).max(0.0)
                        } else {
                            v
                        }
                    }
                    Node::Checkerboard(a, b) => {
                        if checker_first(st) {
                            self.float_at(a, uv, depth + 1)
                        } else {
                            self.float_at(b, uv, depth + 1)
                        }
                    }
                    Node::Scale(a, b) => {
                        self.float_at(a, uv, depth + 1) * self.float_at(b, uv, depth + 1)
                    }
                    Node::Mix(a, b, amt) => {
                        let m = self.float_at(amt, uv, depth + 1);
                        (1.0 - m) * self.float_at(a, uv, depth + 1)
                            + m * self.float_at(b, uv, depth + 1)
                    }
                }
            }
        }
    }

    fn spectrum_at(
        &self,
        input: &TexInput,
        uv: Vec2,
        w: &SampledWavelengths,
        usage: SpectrumUsage,
        depth: u32,
    ) -> SampledSpectrum {
        match input {
            TexInput::Const(c) => c.spectrum(usage).sample(w),
            TexInput::Tex(i) => {
                let Some(t) = self.textures.get(*i as usize) else {
                    return SampledSpectrum::zero();
                };
                if depth > MAX_DEPTH {
                    return SampledSpectrum::zero();
                }
                let st = t.mapping.map(uv);
                match &t.node {
                    Node::Const(c) => c.spectrum(usage).sample(w),
                    Node::Image {
                        image,
                        wrap,
                        scale,
                        invert,
                    } => {
                        let mut rgb = bilerp(image, st, *wrap).map(|v| v * scale);
                        if *invert {
                            rgb = rgb.map(|v| (1.0 - v).max(0.0));
                        }
                        rgb_to_sampled(rgb, w, usage)
                    }
                    Node::Checkerboard(a, b) => {
                        if checker_first(st) {
                            self.spectrum_at(a, uv, w, usage, depth + 1)
                        } else {
                            self.spectrum_at(b, uv, w, usage, depth + 1)
                        }
                    }
                    Node::Scale(a, b) => {
                        // The scale is unbounded whatever the use of the product.
                        let sa = self.spectrum_at(a, uv, w, usage, depth + 1);
                        let sb = match b {
                            TexInput::Const(c) if matches!(c.unbounded, Spectrum::Constant(_)) => {
                                SampledSpectrum::splat(c.float)
                            }
                            _ => self.spectrum_at(b, uv, w, SpectrumUsage::Unbounded, depth + 1),
                        };
                        sa * sb
                    }
                    Node::Mix(a, b, amt) => {
                        let m = self.float_at(amt, uv, depth + 1);
                        self.spectrum_at(a, uv, w, usage, depth + 1) * (1.0 - m)
                            + self.spectrum_at(b, uv, w, usage, depth + 1) * m
                    }
                }
            }
        }
    }
}

fn checker_first(st: Vec2) -> bool {
    if !st.x.is_finite() || !st.y.is_finite() {
        return true;
    }
    ((st.x.floor() as i64) + (st.y.floor() as i64)).rem_euclid(2) == 0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bilerp_wraps_and_interpolates() {
        let img = RgbImage {
            width: 2,
            height: 1,
            pixels: vec![[0.0; 3], [1.0; 3]],
        };
        // Texel centres at s = 0.25 and 0.75.
        assert!((bilerp(&img, Vec2::new(0.5, 0.5), WrapMode::Clamp)[0] - 0.5).abs() < 1e-6);
        assert!((bilerp(&img, Vec2::new(0.25, 0.5), WrapMode::Clamp)[0]).abs() < 1e-6);
        // Repeat: s = 1.0 sits halfway between the last and the first texel.
        assert!((bilerp(&img, Vec2::new(1.0, 0.5), WrapMode::Repeat)[0] - 0.5).abs() < 1e-6);
        assert_eq!(bilerp(&img, Vec2::new(3.0, 0.5), WrapMode::Black), [0.0; 3]);
        assert!((bilerp(&img, Vec2::new(3.0, 0.5), WrapMode::Clamp)[0] - 1.0).abs() < 1e-6);
    }

    #[test]
    fn checkerboard_alternates() {
        assert!(checker_first(Vec2::new(0.5, 0.5)));
        assert!(!checker_first(Vec2::new(1.5, 0.5)));
        assert!(checker_first(Vec2::new(-0.5, 0.5)) != checker_first(Vec2::new(0.5, 0.5)));
    }
}
