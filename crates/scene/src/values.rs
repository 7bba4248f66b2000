//! Reading parameters that may be constants or texture references (`"texture Kd" "wood"`), with the
//! warnings that say what is used when a reference or a value cannot be used.

use crate::description::*;
use crate::params::Params;
use crate::parser::Tables;

fn warn(w: &mut Vec<Warning>, loc: Loc, message: String) {
    w.push(Warning { loc, message });
}

/// A spectrum parameter that may be a spectrum texture; `default` when absent.
pub(crate) fn spectrum_tex(
    p: &mut Params,
    name: &str,
    default: SpectrumDesc,
    t: &Tables,
    w: &mut Vec<Warning>,
) -> SpectrumTex {
    spectrum_tex_opt(p, name, t, w).unwrap_or(SpectrumTex::Value(default))
}

/// A spectrum parameter that may be a spectrum texture; `None` when absent.
pub(crate) fn spectrum_tex_opt(
    p: &mut Params,
    name: &str,
    t: &Tables,
    w: &mut Vec<Warning>,
) -> Option<SpectrumTex> {
    if let Some((tex, loc)) = p.texture(name) {
        if let Some(&i) = t.spectrum_textures.get(&tex) {
            return Some(SpectrumTex::Texture(i));
        }
        if t.float_textures.contains_key(&tex) {
            warn(w, loc, format!("texture \"{tex}\" is a float texture where a spectrum texture is expected; the default is used instead"));
        } else {
            warn(
                w,
                loc,
                format!("unknown texture \"{tex}\"; the default is used instead"),
            );
        }
        return None;
    }
    unscaled(p, name, w).map(SpectrumTex::Value)
}

/// A spectrum value whose pbrt-v3 blackbody scale cannot be folded anywhere: a scale other than 1 warns.
fn unscaled(p: &mut Params, name: &str, w: &mut Vec<Warning>) -> Option<SpectrumDesc> {
    let (s, k) = p.spectrum(name, w)?;
    if k != 1.0 {
        let loc = p.loc(name).unwrap_or_default();
        warn(
            w,
            loc,
            format!("the blackbody scale {k} of \"{name}\" cannot apply here; 1 is used instead"),
        );
    }
    Some(s)
}

/// A float parameter that may be a float texture; `default` when absent.
pub(crate) fn float_tex(
    p: &mut Params,
    name: &str,
    default: f32,
    t: &Tables,
    w: &mut Vec<Warning>,
) -> FloatTex {
    float_tex_opt(p, name, t, w).unwrap_or(FloatTex::Value(default))
}

/// A float parameter that may be a float texture; `None` when absent.
pub(crate) fn float_tex_opt(
    p: &mut Params,
    name: &str,
    t: &Tables,
    w: &mut Vec<Warning>,
) -> Option<FloatTex> {
    if let Some((tex, loc)) = p.texture(name) {
        if let Some(&i) = t.float_textures.get(&tex) {
            return Some(FloatTex::Texture(i));
        }
        if t.spectrum_textures.contains_key(&tex) {
            warn(w, loc, format!("texture \"{tex}\" is a spectrum texture where a float texture is expected; the default is used instead"));
        } else {
            warn(
                w,
                loc,
                format!("unknown texture \"{tex}\"; the default is used instead"),
            );
        }
        return None;
    }
    p.float(name, w).map(|v| FloatTex::Value(v as f32))
}

/// A spectrum that cannot be textured (an index of refraction); a texture reference warns.
pub(crate) fn spectrum(
    p: &mut Params,
    name: &str,
    default: SpectrumDesc,
    w: &mut Vec<Warning>,
) -> SpectrumDesc {
    if let Some((tex, loc)) = p.texture(name) {
        warn(
            w,
            loc,
            format!("\"{name}\" cannot be a texture (\"{tex}\") here; the default is used instead"),
        );
        return default;
    }
    unscaled(p, name, w).unwrap_or(default)
}

/// An illuminant spectrum and the factor to fold into its owner's scale (pbrt-v3 `blackbody [T s]`).
pub(crate) fn illuminant(
    p: &mut Params,
    name: &str,
    default: SpectrumDesc,
    w: &mut Vec<Warning>,
) -> (SpectrumDesc, f32) {
    if let Some((tex, loc)) = p.texture(name) {
        warn(
            w,
            loc,
            format!("\"{name}\" cannot be a texture (\"{tex}\") here; the default is used instead"),
        );
        return (default, 1.0);
    }
    p.spectrum(name, w).unwrap_or((default, 1.0))
}
