//! BxDFs in the local shading frame (normal = +z), following pbrt-v4's conventions: `wo` and `wi` point
//! away from the surface, `f` carries no cosine, and specular lobes return their delta weights from
//! `sample_f` only (`f` and `pdf` are 0 for them).

pub mod conductor;
pub mod dielectric;
pub mod diffuse;
pub mod fresnel;
pub mod layered;
pub mod lobes;
pub mod microfacet;

use cherenkov_core::math::Vec3;
use cherenkov_core::spectrum::SampledSpectrum;

/// Radiance (camera paths) or importance (light paths, SPPM photons): decides the 1/eta^2 scaling of
/// transmitted radiance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TransportMode {
    /// Paths traced from the camera.
    Radiance,
    /// Paths traced from lights.
    Importance,
}

/// What kind of scattering a BSDF or a sample is: reflection/transmission x diffuse/glossy/specular.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct BsdfFlags(pub u8);

impl BsdfFlags {
    /// No scattering.
    pub const NONE: BsdfFlags = BsdfFlags(0);
    /// Reflects.
    pub const REFLECTION: BsdfFlags = BsdfFlags(1);
    /// Transmits.
    pub const TRANSMISSION: BsdfFlags = BsdfFlags(2);
    /// Diffuse lobe.
    pub const DIFFUSE: BsdfFlags = BsdfFlags(4);
    /// Glossy lobe.
    pub const GLOSSY: BsdfFlags = BsdfFlags(8);
    /// Delta lobe.
    pub const SPECULAR: BsdfFlags = BsdfFlags(16);
    /// Diffuse reflection.
    pub const DIFFUSE_REFLECTION: BsdfFlags = BsdfFlags(1 | 4);
    /// Diffuse transmission.
    pub const DIFFUSE_TRANSMISSION: BsdfFlags = BsdfFlags(2 | 4);
    /// Glossy reflection.
    pub const GLOSSY_REFLECTION: BsdfFlags = BsdfFlags(1 | 8);
    /// Glossy transmission.
    pub const GLOSSY_TRANSMISSION: BsdfFlags = BsdfFlags(2 | 8);
    /// Specular reflection.
    pub const SPECULAR_REFLECTION: BsdfFlags = BsdfFlags(1 | 16);
    /// Specular transmission.
    pub const SPECULAR_TRANSMISSION: BsdfFlags = BsdfFlags(2 | 16);

    /// True if every bit of `o` is set.
    #[inline]
    pub fn contains(self, o: BsdfFlags) -> bool {
        self.0 & o.0 == o.0
    }
    /// True if any bit of `o` is set.
    #[inline]
    pub fn intersects(self, o: BsdfFlags) -> bool {
        self.0 & o.0 != 0
    }
    /// Has a reflective part.
    #[inline]
    pub fn is_reflective(self) -> bool {
        self.intersects(Self::REFLECTION)
    }
    /// Has a transmissive part.
    #[inline]
    pub fn is_transmissive(self) -> bool {
        self.intersects(Self::TRANSMISSION)
    }
    /// Has a diffuse part.
    #[inline]
    pub fn is_diffuse(self) -> bool {
        self.intersects(Self::DIFFUSE)
    }
    /// Has a glossy part.
    #[inline]
    pub fn is_glossy(self) -> bool {
        self.intersects(Self::GLOSSY)
    }
    /// Has a delta part.
    #[inline]
    pub fn is_specular(self) -> bool {
        self.intersects(Self::SPECULAR)
    }
    /// Has a diffuse or glossy part (light sampling can help).
    #[inline]
    pub fn has_non_specular(self) -> bool {
        self.intersects(BsdfFlags(4 | 8))
    }
    /// Scatters at all.
    #[inline]
    pub fn is_non_zero(self) -> bool {
        self.0 != 0
    }
}

impl std::ops::BitOr for BsdfFlags {
    type Output = BsdfFlags;
    fn bitor(self, o: BsdfFlags) -> BsdfFlags {
        BsdfFlags(self.0 | o.0)
    }
}

/// A sampled scattering direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BsdfSample {
    /// BSDF value (for a delta lobe: its weight, to be divided by `pdf` like any other sample).
    pub f: SampledSpectrum,
    /// Incident direction (world space from [`crate::Bsdf`], local inside BxDFs).
    pub wi: Vec3,
    /// Density of `wi` (for a delta lobe: the probability of choosing it).
    pub pdf: f32,
    /// The lobe sampled.
    pub flags: BsdfFlags,
    /// Relative index of refraction across a transmission (1 for reflection).
    pub eta: f32,
    /// `pdf` is only proportional to the true density (stochastic BSDFs); false here.
    pub pdf_is_proportional: bool,
}

impl BsdfSample {
    /// A sample with eta 1.
    #[inline]
    pub fn new(f: SampledSpectrum, wi: Vec3, pdf: f32, flags: BsdfFlags) -> BsdfSample {
        BsdfSample {
            f,
            wi,
            pdf,
            flags,
            eta: 1.0,
            pdf_is_proportional: false,
        }
    }
}

/// cos(theta) in the local frame.
#[inline]
pub fn cos_theta(w: Vec3) -> f32 {
    w.z
}

/// |cos(theta)|.
#[inline]
pub fn abs_cos_theta(w: Vec3) -> f32 {
    w.z.abs()
}

/// Both directions on the same side of the surface.
#[inline]
pub fn same_hemisphere(a: Vec3, b: Vec3) -> bool {
    a.z * b.z > 0.0
}
