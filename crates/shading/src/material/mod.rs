//! Materials: the scene's material descriptions compiled once, then turned into a [`Bsdf`] per hit at
//! the path's wavelengths.
//!
//! ```text
//! Material "dielectric" "spectrum eta" "glass-F11"            # dispersive: keeps one wavelength
//! Material "conductor" "spectrum eta" "metal-Au-eta" "spectrum k" "metal-Au-k" "float roughness" 0.1
//! Material "coateddiffuse" "rgb reflectance" [0.6 0.2 0.1] "float roughness" 0
//! Material "plastic" "rgb Kd" [0.5 0.5 0.5] "rgb Ks" [0.2 0.2 0.2] "float roughness" 0.05   # pbrt-v3
//! ```
//!
//! pbrt-v4 materials follow pbrt-v4; pbrt-v3's `plastic`, `substrate`, `uber` and `translucent` are
//! built from pbrt-v3's own lobes ([`crate::bxdf::lobes`]), `plastic` with pbrt-v3's Fresnel
//! (`FresnelDielectric(1.5, 1)`, i.e. reflectance for light leaving a 1.5 medium, as pbrt-v3 has it).
//! `coateddiffuse` is pbrt-v4's stochastic layered BSDF ([`crate::bxdf::layered`]). Bump maps are
//! ignored with a warning.

pub mod roughness;

use crate::bsdf::{Bsdf, Bxdf};
use crate::bxdf::conductor::{ConductorBxdf, ConductorFresnel};
use crate::bxdf::dielectric::{DielectricBxdf, ThinDielectricBxdf};
use crate::bxdf::diffuse::{DiffuseBxdf, DiffuseTransmissionBxdf};
use crate::bxdf::layered::CoatedDiffuseBxdf;
use crate::bxdf::lobes::{Lobe, LobeFresnel, Lobes};
use crate::bxdf::microfacet::TrowbridgeReitz;
use crate::spectrum::{Spectrum, SpectrumUsage};
use crate::texture::{TexInput, Textures};
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths};
use cherenkov_core::SurfaceHit;
use cherenkov_scene::{MaterialKind, Scene, SpectrumDesc, SpectrumTex};
pub use roughness::{RoughnessConvention, RoughnessParam};

/// Deepest nesting of mix materials followed.
const MAX_MIX_DEPTH: u32 = 8;

/// An index of refraction that may vary with wavelength.
#[derive(Clone, Debug, PartialEq)]
pub struct Eta {
    spectrum: Spectrum,
    constant: bool,
}

impl Eta {
    fn new(desc: &SpectrumDesc, warn: &mut dyn FnMut(String)) -> Eta {
        let spectrum = match Spectrum::from_desc(desc, SpectrumUsage::Unbounded) {
            Ok(s) => s,
            Err(e) => {
                warn(format!("eta: {e}; using 1.5"));
                Spectrum::Constant(1.5)
            }
        };
        let e = spectrum.eval(550.0);
        let spectrum = if !e.is_finite() || e <= 0.0 {
            warn(format!("eta {e} at 550 nm is not positive; using 1"));
            Spectrum::Constant(1.0)
        } else {
            spectrum
        };
        Eta {
            constant: spectrum.is_constant(),
            spectrum,
        }
    }

    /// The index at the hero wavelength; a dispersive index keeps only that wavelength.
    fn sample(&self, w: &mut SampledWavelengths) -> f32 {
        let e = self.spectrum.eval(w.lambda[0]);
        if !self.constant {
            w.terminate_secondary();
        }
        if e > 0.0 && e.is_finite() {
            e
        } else {
            1.0
        }
    }

    /// The spectrum.
    pub fn spectrum(&self) -> &Spectrum {
        &self.spectrum
    }
}

#[derive(Clone, Debug, PartialEq)]
enum Compiled {
    Diffuse(TexInput),
    Dielectric {
        eta: Eta,
        rough: RoughnessParam,
    },
    ThinDielectric(Eta),
    Conductor {
        eta: TexInput,
        k: TexInput,
        rough: RoughnessParam,
    },
    ConductorReflectance {
        r: TexInput,
        rough: RoughnessParam,
    },
    Mirror(TexInput),
    CoatedDiffuse {
        r: TexInput,
        rough: RoughnessParam,
        eta: Eta,
        thickness: TexInput,
    },
    Plastic {
        kd: TexInput,
        ks: TexInput,
        rough: RoughnessParam,
    },
    Substrate {
        kd: TexInput,
        ks: TexInput,
        rough: RoughnessParam,
    },
    Uber {
        kd: TexInput,
        ks: TexInput,
        kr: TexInput,
        kt: TexInput,
        rough: RoughnessParam,
        eta: Eta,
        opacity: TexInput,
    },
    Translucent {
        kd: TexInput,
        ks: TexInput,
        reflect: TexInput,
        transmit: TexInput,
        rough: RoughnessParam,
    },
    DiffuseTransmission {
        r: TexInput,
        t: TexInput,
        scale: f32,
    },
    Mix {
        materials: [u32; 2],
        amount: TexInput,
    },
    Interface,
}

/// The scene's materials, indexed as `scene.materials`, with the textures they use.
#[derive(Clone, Debug)]
pub struct Materials {
    materials: Vec<Compiled>,
    textures: Textures,
    warnings: Vec<String>,
}

fn spec_input(
    t: &SpectrumTex,
    what: &str,
    usage: SpectrumUsage,
    warn: &mut dyn FnMut(String),
) -> TexInput {
    if let SpectrumTex::Value(SpectrumDesc::Rgb(c)) = t {
        if usage == SpectrumUsage::Albedo && c.iter().any(|&v| !(0.0..=1.0).contains(&v)) {
            warn(format!("{what} rgb {c:?} is outside [0, 1]; clamped"));
        }
    }
    if let SpectrumTex::Value(SpectrumDesc::Constant(v)) = t {
        if usage == SpectrumUsage::Albedo && !(0.0..=1.0).contains(v) {
            warn(format!("{what} {v} is outside [0, 1]; clamped"));
        }
    }
    if usage == SpectrumUsage::Unbounded {
        let negative = match t {
            SpectrumTex::Value(SpectrumDesc::Rgb(c)) => c.iter().any(|&v| v < 0.0),
            SpectrumTex::Value(SpectrumDesc::Constant(v)) => *v < 0.0,
            SpectrumTex::Value(SpectrumDesc::Sampled(p)) => p.iter().any(|&(_, v)| v < 0.0),
            _ => false,
        };
        if negative {
            warn(format!("{what} has negative values; clamped to 0"));
        }
    }
    match TexInput::from_spectrum(t) {
        Ok(i) => i,
        Err(e) => {
            warn(format!("{what}: {e}; using 0.5"));
            TexInput::Const(crate::texture::ConstSpectrum::from_float(0.5))
        }
    }
}

impl Materials {
    /// Compiles every material of `scene` (and its textures), guessing the roughness convention.
    pub fn from_scene(scene: &Scene) -> Result<Materials, String> {
        Materials::from_scene_with(scene, RoughnessConvention::detect(scene))
    }

    /// As [`from_scene`](Self::from_scene) with an explicit roughness convention.
    pub fn from_scene_with(scene: &Scene, conv: RoughnessConvention) -> Result<Materials, String> {
        let textures = Textures::from_scene(scene)?;
        let mut warnings: Vec<String> = textures.warnings().to_vec();
        let mut materials = Vec::with_capacity(scene.materials.len());
        let n = scene.materials.len() as u32;
        for m in &scene.materials {
            let label = if m.name.is_empty() {
                format!("{}", m.loc)
            } else {
                format!("{}: material \"{}\"", m.loc, m.name)
            };
            let mut w = |s: String| warnings.push(format!("{label}: {s}"));
            if m.bump.is_some() {
                w("bump mapping is not supported; ignored".into());
            }
            use SpectrumUsage::{Albedo, Unbounded};
            let c = match &m.kind {
                MaterialKind::Diffuse { reflectance } => {
                    Compiled::Diffuse(spec_input(reflectance, "reflectance", Albedo, &mut w))
                }
                MaterialKind::Dielectric { eta, roughness } => Compiled::Dielectric {
                    eta: Eta::new(eta, &mut w),
                    rough: RoughnessParam::new(roughness, conv, &mut w),
                },
                MaterialKind::ThinDielectric { eta } => {
                    Compiled::ThinDielectric(Eta::new(eta, &mut w))
                }
                MaterialKind::Conductor {
                    eta,
                    k,
                    reflectance,
                    roughness,
                } => {
                    let rough = RoughnessParam::new(roughness, conv, &mut w);
                    match reflectance {
                        Some(r) => Compiled::ConductorReflectance {
                            r: spec_input(r, "reflectance", Albedo, &mut w),
                            rough,
                        },
                        None => Compiled::Conductor {
                            eta: spec_input(eta, "eta", Unbounded, &mut w),
                            k: spec_input(k, "k", Unbounded, &mut w),
                            rough,
                        },
                    }
                }
                MaterialKind::Mirror { reflectance } => {
                    Compiled::Mirror(spec_input(reflectance, "Kr", Albedo, &mut w))
                }
                MaterialKind::CoatedDiffuse {
                    reflectance,
                    roughness,
                    thickness,
                    eta,
                } => Compiled::CoatedDiffuse {
                    thickness: TexInput::from_float(thickness),
                    r: spec_input(reflectance, "reflectance", Albedo, &mut w),
                    rough: RoughnessParam::new(roughness, conv, &mut w),
                    eta: Eta::new(eta, &mut w),
                },
                MaterialKind::Plastic {
                    kd,
                    ks,
                    roughness,
                    remap,
                } => Compiled::Plastic {
                    kd: spec_input(kd, "Kd", Albedo, &mut w),
                    ks: spec_input(ks, "Ks", Albedo, &mut w),
                    rough: RoughnessParam::isotropic(
                        TexInput::from_float(roughness),
                        *remap,
                        RoughnessConvention::V3,
                    ),
                },
                MaterialKind::Substrate { kd, ks, roughness } => Compiled::Substrate {
                    kd: spec_input(kd, "Kd", Albedo, &mut w),
                    ks: spec_input(ks, "Ks", Albedo, &mut w),
                    rough: RoughnessParam::new(roughness, RoughnessConvention::V3, &mut w),
                },
                MaterialKind::Uber {
                    kd,
                    ks,
                    kr,
                    kt,
                    roughness,
                    eta,
                    opacity,
                } => Compiled::Uber {
                    kd: spec_input(kd, "Kd", Albedo, &mut w),
                    ks: spec_input(ks, "Ks", Albedo, &mut w),
                    kr: spec_input(kr, "Kr", Albedo, &mut w),
                    kt: spec_input(kt, "Kt", Albedo, &mut w),
                    rough: RoughnessParam::new(roughness, RoughnessConvention::V3, &mut w),
                    eta: Eta::new(eta, &mut w),
                    opacity: spec_input(opacity, "opacity", Albedo, &mut w),
                },
                MaterialKind::Translucent {
                    kd,
                    ks,
                    reflect,
                    transmit,
                    roughness,
                    remap,
                } => Compiled::Translucent {
                    kd: spec_input(kd, "Kd", Albedo, &mut w),
                    ks: spec_input(ks, "Ks", Albedo, &mut w),
                    reflect: spec_input(reflect, "reflect", Albedo, &mut w),
                    transmit: spec_input(transmit, "transmit", Albedo, &mut w),
                    rough: RoughnessParam::isotropic(
                        TexInput::from_float(roughness),
                        *remap,
                        RoughnessConvention::V3,
                    ),
                },
                MaterialKind::DiffuseTransmission {
                    reflectance,
                    transmittance,
                    scale,
                } => {
                    let scale = if scale.is_finite() && *scale >= 0.0 {
                        *scale
                    } else {
                        w(format!("scale {scale} is negative; using 1"));
                        1.0
                    };
                    Compiled::DiffuseTransmission {
                        r: spec_input(reflectance, "reflectance", Albedo, &mut w),
                        t: spec_input(transmittance, "transmittance", Albedo, &mut w),
                        scale,
                    }
                }
                MaterialKind::Mix { materials, amount } => {
                    if materials.iter().any(|&i| i >= n) {
                        w(
                            "mix refers to a material that does not exist; treated as an interface"
                                .into(),
                        );
                        Compiled::Interface
                    } else {
                        Compiled::Mix {
                            materials: *materials,
                            amount: TexInput::from_float(amount),
                        }
                    }
                }
                MaterialKind::Interface => Compiled::Interface,
            };
            materials.push(c);
        }
        Ok(Materials {
            materials,
            textures,
            warnings,
        })
    }

    /// Number of materials.
    pub fn len(&self) -> usize {
        self.materials.len()
    }

    /// True if there are none.
    pub fn is_empty(&self) -> bool {
        self.materials.is_empty()
    }

    /// The textures the materials use.
    pub fn textures(&self) -> &Textures {
        &self.textures
    }

    /// True if material `id` is only a boundary between media (no scattering); also for unknown ids.
    pub fn is_interface(&self, id: u32) -> bool {
        !matches!(self.materials.get(id as usize), Some(c) if !matches!(c, Compiled::Interface))
    }

    /// Approximations used and unsupported features met while compiling.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// The BSDF of material `id` at `hit` for the path's wavelengths. `u` chooses among mixed materials;
    /// a dispersive dielectric terminates the secondary wavelengths of `w`. An interface or unknown id
    /// gives a BSDF that does not scatter.
    pub fn bsdf(&self, id: u32, hit: &SurfaceHit, w: &mut SampledWavelengths, u: f32) -> Bsdf {
        Bsdf::new(hit, self.bxdf(id, hit, w, u, 0))
    }

    fn bxdf(
        &self,
        id: u32,
        hit: &SurfaceHit,
        w: &mut SampledWavelengths,
        u: f32,
        depth: u32,
    ) -> Bxdf {
        let black = Bxdf::Diffuse(DiffuseBxdf {
            r: SampledSpectrum::zero(),
        });
        let Some(m) = self.materials.get(id as usize) else {
            return black;
        };
        let tex = &self.textures;
        let uv = hit.uv;
        let albedo = |t: &TexInput, w: &SampledWavelengths| {
            tex.eval_spectrum(t, uv, w, SpectrumUsage::Albedo)
        };
        let unbounded = |t: &TexInput, w: &SampledWavelengths| {
            tex.eval_spectrum(t, uv, w, SpectrumUsage::Unbounded)
        };
        match m {
            Compiled::Diffuse(r) => Bxdf::Diffuse(DiffuseBxdf { r: albedo(r, w) }),
            Compiled::Dielectric { eta, rough } => {
                let distrib = rough.distribution(tex, uv);
                Bxdf::Dielectric(DielectricBxdf {
                    eta: eta.sample(w),
                    distrib,
                })
            }
            Compiled::ThinDielectric(eta) => {
                Bxdf::ThinDielectric(ThinDielectricBxdf { eta: eta.sample(w) })
            }
            Compiled::Conductor { eta, k, rough } => Bxdf::Conductor(ConductorBxdf {
                distrib: rough.distribution(tex, uv),
                fresnel: ConductorFresnel::Complex {
                    eta: unbounded(eta, w).map(|v| v.max(1e-4)),
                    k: unbounded(k, w).map(|v| v.max(0.0)),
                },
            }),
            Compiled::ConductorReflectance { r, rough } => {
                // pbrt-v4: eta = 1 and k = 2 sqrt(r) / sqrt(1 - r) reproduce r at normal incidence.
                let r = albedo(r, w).map(|v| v.clamp(0.0, 0.9999));
                Bxdf::Conductor(ConductorBxdf {
                    distrib: rough.distribution(tex, uv),
                    fresnel: ConductorFresnel::Complex {
                        eta: SampledSpectrum::one(),
                        k: r.map(|v| 2.0 * v.sqrt() / (1.0 - v).sqrt()),
                    },
                })
            }
            Compiled::Mirror(r) => Bxdf::Conductor(ConductorBxdf {
                distrib: TrowbridgeReitz::new(0.0, 0.0),
                fresnel: ConductorFresnel::Constant(albedo(r, w)),
            }),
            Compiled::CoatedDiffuse {
                r,
                rough,
                eta,
                thickness,
            } => {
                let r = albedo(r, w);
                let distrib = rough.distribution(tex, uv);
                let thickness = tex.eval_float(thickness, uv);
                Bxdf::CoatedDiffuse(CoatedDiffuseBxdf::new(r, eta.sample(w), distrib, thickness))
            }
            Compiled::Plastic { kd, ks, rough } => {
                let mut l = Lobes::default();
                l.push(Lobe::Lambert(albedo(kd, w)));
                l.push(Lobe::MicrofacetReflection {
                    r: albedo(ks, w),
                    distrib: rough.distribution(tex, uv),
                    fresnel: LobeFresnel::Dielectric {
                        eta_i: 1.5,
                        eta_t: 1.0,
                    },
                });
                Bxdf::Lobes(l)
            }
            Compiled::Substrate { kd, ks, rough } => {
                let mut l = Lobes::default();
                l.push(Lobe::FresnelBlend {
                    rd: albedo(kd, w),
                    rs: albedo(ks, w),
                    distrib: rough.distribution(tex, uv),
                });
                Bxdf::Lobes(l)
            }
            Compiled::Uber {
                kd,
                ks,
                kr,
                kt,
                rough,
                eta,
                opacity,
            } => {
                let op = albedo(opacity, w);
                let e = eta.spectrum.eval(w.lambda[0]).max(1e-3);
                let mut l = Lobes::default();
                l.push(Lobe::SpecularTransmission {
                    t: SampledSpectrum::one() - op,
                    eta: 1.0,
                });
                l.push(Lobe::Lambert(albedo(kd, w) * op));
                let fresnel = LobeFresnel::Dielectric {
                    eta_i: 1.0,
                    eta_t: e,
                };
                l.push(Lobe::MicrofacetReflection {
                    r: albedo(ks, w) * op,
                    distrib: rough.distribution(tex, uv),
                    fresnel,
                });
                l.push(Lobe::SpecularReflection {
                    r: albedo(kr, w) * op,
                    fresnel,
                });
                l.push(Lobe::SpecularTransmission {
                    t: albedo(kt, w) * op,
                    eta: e,
                });
                Bxdf::Lobes(l)
            }
            Compiled::Translucent {
                kd,
                ks,
                reflect,
                transmit,
                rough,
            } => {
                let (r, t) = (albedo(reflect, w), albedo(transmit, w));
                let (kd, ks) = (albedo(kd, w), albedo(ks, w));
                let distrib = rough.distribution(tex, uv);
                let mut l = Lobes::default();
                l.push(Lobe::Lambert(kd * r));
                l.push(Lobe::LambertTransmission(kd * t));
                l.push(Lobe::MicrofacetReflection {
                    r: ks * r,
                    distrib,
                    fresnel: LobeFresnel::Dielectric {
                        eta_i: 1.0,
                        eta_t: 1.5,
                    },
                });
                l.push(Lobe::MicrofacetTransmission {
                    t: ks * t,
                    distrib,
                    eta: 1.5,
                });
                Bxdf::Lobes(l)
            }
            Compiled::DiffuseTransmission { r, t, scale } => {
                Bxdf::DiffuseTransmission(DiffuseTransmissionBxdf {
                    r: (albedo(r, w) * *scale).map(|v| v.clamp(0.0, 1.0)),
                    t: (albedo(t, w) * *scale).map(|v| v.clamp(0.0, 1.0)),
                })
            }
            Compiled::Mix { materials, amount } => {
                if depth >= MAX_MIX_DEPTH {
                    return black;
                }
                let a = tex.eval_float(amount, uv).clamp(0.0, 1.0);
                let u = if u.is_finite() {
                    u.clamp(0.0, 1.0)
                } else {
                    0.5
                };
                let (next, u2) = if u < a {
                    (materials[1], u / a)
                } else {
                    (
                        materials[0],
                        if a < 1.0 { (u - a) / (1.0 - a) } else { 0.5 },
                    )
                };
                self.bxdf(next, hit, w, u2.clamp(0.0, 0.999_999_94), depth + 1)
            }
            Compiled::Interface => black,
        }
    }
}
