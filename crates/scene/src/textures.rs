//! Textures: `imagemap`, `constant`, `checkerboard`, `scale`, `mix`, with pbrt-v3 and pbrt-v4 parameter
//! names (`gamma` / `encoding`, `tex1 * tex2` / `tex * scale`).

use crate::description::*;
use crate::params::Params;
use crate::parser::Tables;
use crate::values::{float_tex, float_tex_opt, spectrum_tex};
use std::path::Path;

fn warn(w: &mut Vec<Warning>, loc: Loc, message: String) {
    w.push(Warning { loc, message });
}

/// A float or spectrum texture parameter (by the texture's own value type), `default` when absent.
fn tex(
    p: &mut Params,
    name: &str,
    value: TextureValue,
    default: f32,
    t: &Tables,
    w: &mut Vec<Warning>,
) -> SpectrumTex {
    match value {
        TextureValue::Spectrum => spectrum_tex(p, name, SpectrumDesc::Constant(default), t, w),
        TextureValue::Float => match float_tex(p, name, default, t, w) {
            FloatTex::Value(v) => SpectrumTex::Value(SpectrumDesc::Constant(v)),
            FloatTex::Texture(i) => SpectrumTex::Texture(i),
        },
    }
}

fn mapping(p: &mut Params, loc: &Loc, w: &mut Vec<Warning>) -> TextureMapping {
    if let Some(m) = p.string("mapping", w) {
        if m != "uv" {
            warn(
                w,
                p.loc("mapping").unwrap_or_else(|| loc.clone()),
                format!("texture mapping \"{m}\" is not supported; uv mapping is used instead"),
            );
        }
    }
    TextureMapping::Uv {
        su: p.f32_or("uscale", 1.0, w),
        sv: p.f32_or("vscale", 1.0, w),
        du: p.f32_or("udelta", 0.0, w),
        dv: p.f32_or("vdelta", 0.0, w),
    }
}

/// Builds the texture `Texture "name" "value" "class" ...`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn build(
    name: String,
    value: TextureValue,
    class: &str,
    p: &mut Params,
    loc: Loc,
    base: &Path,
    t: &Tables,
    w: &mut Vec<Warning>,
) -> TextureDesc {
    let mapping = mapping(p, &loc, w);
    let kind = match class {
        "constant" => TextureKind::Constant(tex(p, "value", value, 1.0, t, w)),
        "imagemap" => {
            let file = p.string("filename", w).unwrap_or_default();
            if file.is_empty() {
                warn(
                    w,
                    loc.clone(),
                    format!(
                        "imagemap texture \"{name}\" has no filename; a constant 1 is used instead"
                    ),
                );
                TextureKind::Constant(SpectrumTex::Value(SpectrumDesc::Constant(1.0)))
            } else {
                let lower = file.to_ascii_lowercase();
                let eight_bit = lower.ends_with(".png")
                    || lower.ends_with(".tga")
                    || lower.ends_with(".jpg")
                    || lower.ends_with(".jpeg")
                    || lower.ends_with(".bmp");
                let srgb = if let Some(g) = p.bool("gamma", w) {
                    g
                } else if let Some(e) = p.string("encoding", w) {
                    match e.as_str() {
                        "sRGB" => true,
                        "linear" => false,
                        _ => {
                            warn(
                                w,
                                p.loc("encoding").unwrap_or_else(|| loc.clone()),
                                format!(
                                    "image encoding \"{e}\" is not supported; sRGB is used instead"
                                ),
                            );
                            true
                        }
                    }
                } else {
                    eight_bit
                };
                let wrap = match p.string("wrap", w).as_deref() {
                    None | Some("repeat") => WrapMode::Repeat,
                    Some("black") => WrapMode::Black,
                    Some("clamp") => WrapMode::Clamp,
                    Some(other) => {
                        warn(
                            w,
                            p.loc("wrap").unwrap_or_else(|| loc.clone()),
                            format!("unknown wrap mode \"{other}\"; repeat is used instead"),
                        );
                        WrapMode::Repeat
                    }
                };
                p.ignore(&["filter", "maxanisotropy", "trilinear"]);
                let path = base.join(&file);
                if !path.is_file() {
                    warn(
                        w,
                        p.loc("filename").unwrap_or_else(|| loc.clone()),
                        format!(
                            "image file {} does not exist; the renderer will fail to load it",
                            path.display()
                        ),
                    );
                }
                TextureKind::ImageMap {
                    filename: path,
                    wrap,
                    scale: p.f32_or("scale", 1.0, w),
                    invert: p.bool("invert", w).unwrap_or(false),
                    srgb,
                }
            }
        }
        "checkerboard" => {
            if let Some(d) = p.int("dimension", w) {
                if d != 2 {
                    warn(w, p.loc("dimension").unwrap_or_else(|| loc.clone()), format!("checkerboard dimension {d} is not supported; a 2D checkerboard is used instead"));
                }
            }
            p.ignore(&["aamode"]);
            TextureKind::Checkerboard {
                tex1: tex(p, "tex1", value, 1.0, t, w),
                tex2: tex(p, "tex2", value, 0.0, t, w),
            }
        }
        "scale" => {
            if p.peek("tex").is_some() || p.peek("scale").is_some() {
                TextureKind::Scale {
                    tex: tex(p, "tex", value, 1.0, t, w),
                    scale: match float_tex(p, "scale", 1.0, t, w) {
                        FloatTex::Value(v) => SpectrumTex::Value(SpectrumDesc::Constant(v)),
                        FloatTex::Texture(i) => SpectrumTex::Texture(i),
                    },
                }
            } else {
                TextureKind::Scale {
                    tex: tex(p, "tex1", value, 1.0, t, w),
                    scale: tex(p, "tex2", value, 1.0, t, w),
                }
            }
        }
        "mix" => TextureKind::Mix {
            tex1: tex(p, "tex1", value, 0.0, t, w),
            tex2: tex(p, "tex2", value, 1.0, t, w),
            amount: float_tex_opt(p, "amount", t, w).unwrap_or(FloatTex::Value(0.5)),
        },
        _ => {
            warn(
                w,
                loc.clone(),
                format!("unsupported texture class \"{class}\"; a constant 0.5 is used instead"),
            );
            p.ignore_all();
            TextureKind::Constant(SpectrumTex::Value(SpectrumDesc::Constant(0.5)))
        }
    };
    TextureDesc {
        name,
        value,
        kind,
        mapping,
        loc,
    }
}
