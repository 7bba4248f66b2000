//! Materials: pbrt-v3 (`matte glass metal mirror plastic substrate uber translucent mix`) and pbrt-v4
//! (`diffuse dielectric thindielectric conductor coateddiffuse diffusetransmission mix`) names and
//! parameters mapped onto [`MaterialKind`].

use crate::description::*;
use crate::error::SceneError;
use crate::params::Params;
use crate::parser::Tables;
use crate::values::{float_tex, float_tex_opt, spectrum, spectrum_tex, spectrum_tex_opt};

/// pbrt's default material: diffuse with reflectance 0.5.
pub(crate) fn default_material() -> MaterialDesc {
    MaterialDesc {
        name: String::new(),
        kind: MaterialKind::Diffuse {
            reflectance: SpectrumTex::Value(SpectrumDesc::Constant(0.5)),
        },
        bump: None,
        loc: Loc::default(),
    }
}

fn c(v: f32) -> SpectrumDesc {
    SpectrumDesc::Constant(v)
}

/// Roughness from `roughness` (both directions) overridden by `uroughness`/`vroughness`.
fn roughness(p: &mut Params, default: f32, t: &Tables, w: &mut Vec<Warning>) -> Roughness {
    let both = float_tex(p, "roughness", default, t, w);
    let u = float_tex_opt(p, "uroughness", t, w).unwrap_or_else(|| both.clone());
    let v = float_tex_opt(p, "vroughness", t, w).unwrap_or(both);
    Roughness {
        u,
        v,
        remap: p.bool("remaproughness", w).unwrap_or(true),
    }
}

/// The index of refraction: v4 `eta`, v3 `index` (glass, uber), default 1.5.
fn eta(p: &mut Params, w: &mut Vec<Warning>) -> SpectrumDesc {
    if p.peek("eta").is_some() {
        spectrum(p, "eta", c(1.5), w)
    } else {
        spectrum(p, "index", c(1.5), w)
    }
}

fn warn_if_not(
    p: &mut Params,
    name: &str,
    expected: f32,
    what: &str,
    t: &Tables,
    w: &mut Vec<Warning>,
) {
    let loc = p.loc(name);
    match spectrum_tex_opt(p, name, t, w) {
        None => {}
        Some(SpectrumTex::Value(SpectrumDesc::Constant(v))) if v == expected => {}
        Some(SpectrumTex::Value(SpectrumDesc::Rgb(v))) if v.iter().all(|&x| x == expected) => {}
        Some(_) => w.push(Warning {
            loc: loc.unwrap_or_default(),
            message: format!("\"{name}\" other than {expected} is not supported for {what}; {expected} is used instead"),
        }),
    }
}

fn mix_materials(
    p: &mut Params,
    loc: &Loc,
    t: &Tables,
    w: &mut Vec<Warning>,
) -> Result<[u32; 2], SceneError> {
    let names = match p.strings("materials", w) {
        Some(v) => v,
        None => {
            let a = p.string("namedmaterial1", w).unwrap_or_default();
            let b = p.string("namedmaterial2", w).unwrap_or_default();
            vec![a, b]
        }
    };
    if names.len() != 2 {
        return Err(SceneError::new(
            p.loc("materials").unwrap_or_else(|| loc.clone()),
            format!(
                "expected two material names for \"mix\", found {}",
                names.len()
            ),
        ));
    }
    let mut out = [0; 2];
    for (o, n) in out.iter_mut().zip(&names) {
        *o = *t.named_materials.get(n).ok_or_else(|| {
            SceneError::new(
                loc.clone(),
                format!("expected the name of a material defined by MakeNamedMaterial for \"mix\", found \"{n}\""),
            )
        })?;
    }
    Ok(out)
}

/// Builds a material of pbrt type `ty`.
pub(crate) fn build(
    name: String,
    ty: &str,
    p: &mut Params,
    loc: Loc,
    t: &Tables,
    w: &mut Vec<Warning>,
) -> Result<MaterialDesc, SceneError> {
    let kind = match ty {
        "matte" => {
            let sigma_loc = p.loc("sigma");
            if let Some(FloatTex::Value(s)) = float_tex_opt(p, "sigma", t, w) {
                if s != 0.0 {
                    w.push(Warning {
                        loc: sigma_loc.unwrap_or_default(),
                        message: format!("matte \"sigma\" {s} (Oren-Nayar) is not supported; Lambertian is used instead"),
                    });
                }
            }
            MaterialKind::Diffuse {
                reflectance: spectrum_tex(p, "Kd", c(0.5), t, w),
            }
        }
        "diffuse" => MaterialKind::Diffuse {
            reflectance: spectrum_tex(p, "reflectance", c(0.5), t, w),
        },
        "glass" => {
            warn_if_not(p, "Kr", 1.0, "glass", t, w);
            warn_if_not(p, "Kt", 1.0, "glass", t, w);
            MaterialKind::Dielectric {
                eta: eta(p, w),
                roughness: roughness(p, 0.0, t, w),
            }
        }
        "dielectric" => MaterialKind::Dielectric {
            eta: eta(p, w),
            roughness: roughness(p, 0.0, t, w),
        },
        "thindielectric" => MaterialKind::ThinDielectric { eta: eta(p, w) },
        "metal" | "conductor" => {
            let reflectance = spectrum_tex_opt(p, "reflectance", t, w);
            MaterialKind::Conductor {
                eta: spectrum_tex(p, "eta", SpectrumDesc::Named("metal-Cu-eta".into()), t, w),
                k: spectrum_tex(p, "k", SpectrumDesc::Named("metal-Cu-k".into()), t, w),
                reflectance,
                roughness: roughness(p, if ty == "metal" { 0.01 } else { 0.0 }, t, w),
            }
        }
        "mirror" => MaterialKind::Mirror {
            reflectance: spectrum_tex(p, "Kr", c(0.9), t, w),
        },
        "coateddiffuse" => {
            p.ignore(&["maxdepth", "nsamples", "seed"]);
            for n in ["albedo", "g"] {
                if let Some(l) = p.loc(n) {
                    p.ignore(&[n]);
                    w.push(Warning {
                        loc: l,
                        message: format!("coateddiffuse \"{n}\" (a scattering coat) is not supported; a clear coat is used instead"),
                    });
                }
            }
            MaterialKind::CoatedDiffuse {
                reflectance: spectrum_tex(p, "reflectance", c(0.5), t, w),
                roughness: roughness(p, 0.0, t, w),
                thickness: float_tex(p, "thickness", 0.01, t, w),
                eta: eta(p, w),
            }
        }
        "plastic" => MaterialKind::Plastic {
            kd: spectrum_tex(p, "Kd", c(0.25), t, w),
            ks: spectrum_tex(p, "Ks", c(0.25), t, w),
            roughness: float_tex(p, "roughness", 0.1, t, w),
            remap: p.bool("remaproughness", w).unwrap_or(true),
        },
        "substrate" => {
            let u = float_tex(p, "uroughness", 0.1, t, w);
            let v = float_tex(p, "vroughness", 0.1, t, w);
            MaterialKind::Substrate {
                kd: spectrum_tex(p, "Kd", c(0.5), t, w),
                ks: spectrum_tex(p, "Ks", c(0.5), t, w),
                roughness: Roughness {
                    u,
                    v,
                    remap: p.bool("remaproughness", w).unwrap_or(true),
                },
            }
        }
        "uber" => MaterialKind::Uber {
            kd: spectrum_tex(p, "Kd", c(0.25), t, w),
            ks: spectrum_tex(p, "Ks", c(0.25), t, w),
            kr: spectrum_tex(p, "Kr", c(0.0), t, w),
            kt: spectrum_tex(p, "Kt", c(0.0), t, w),
            roughness: roughness(p, 0.1, t, w),
            eta: eta(p, w),
            opacity: spectrum_tex(p, "opacity", c(1.0), t, w),
        },
        "translucent" => MaterialKind::Translucent {
            kd: spectrum_tex(p, "Kd", c(0.25), t, w),
            ks: spectrum_tex(p, "Ks", c(0.25), t, w),
            reflect: spectrum_tex(p, "reflect", c(0.5), t, w),
            transmit: spectrum_tex(p, "transmit", c(0.5), t, w),
            roughness: float_tex(p, "roughness", 0.1, t, w),
            remap: p.bool("remaproughness", w).unwrap_or(true),
        },
        "diffusetransmission" => MaterialKind::DiffuseTransmission {
            reflectance: spectrum_tex(p, "reflectance", c(0.25), t, w),
            transmittance: spectrum_tex(p, "transmittance", c(0.25), t, w),
            scale: p.f32_or("scale", 1.0, w),
        },
        "mix" => MaterialKind::Mix {
            materials: mix_materials(p, &loc, t, w)?,
            amount: float_tex(p, "amount", 0.5, t, w),
        },
        "" | "none" | "interface" => MaterialKind::Interface,
        _ => {
            w.push(Warning {
                loc: loc.clone(),
                message: format!(
                    "unknown material \"{ty}\"; diffuse with reflectance 0.5 is used instead"
                ),
            });
            p.ignore_all();
            default_material().kind
        }
    };
    let bump = float_tex_opt(p, "bumpmap", t, w).or_else(|| float_tex_opt(p, "displacement", t, w));
    if let Some(l) = p.loc("normalmap") {
        p.ignore(&["normalmap"]);
        w.push(Warning {
            loc: l,
            message: "normal maps are not supported; the geometric shading normal is used instead"
                .into(),
        });
    }
    Ok(MaterialDesc {
        name,
        kind,
        bump,
        loc,
    })
}
