//! Cherenkov physics: particles, media, the Frank-Tamm formula, energy loss and transport.
//!
//! This crate knows nothing of rendering; the renderer depends on it, never the reverse. Units are in the
//! names: energies in MeV (`_mev`), wavelengths in vacuum nm (`_nm`), lengths in cm (`_cm`), mass
//! thicknesses in g/cm^2, times in ns. Everything is `f64`.
//!
//! ```
//! use cherenkov_physics::{frank_tamm, Band, Particle, RefractiveIndex};
//! let water = RefractiveIndex::named("water").unwrap();
//! let beta = Particle::ELECTRON.at_kinetic_energy(2.0).unwrap().beta;
//! let per_cm = frank_tamm::photons_per_cm(-1.0, beta, &water, Band::new(300.0, 700.0).unwrap());
//! assert!(per_cm > 350.0 && per_cm < 375.0);
//! ```
//!
//! Modules, one concept each: [`constants`], [`particle`], [`refractive_index`], [`material`],
//! [`density_effect`], [`substance`], [`band`], [`frank_tamm`], [`wavelength_sampler`], [`cone`], [`cone_spread`],
//! [`stopping_power`], [`delta_ray`], [`source_spectra`], [`estar`], [`csda`], [`scattering`], [`mod@transport`], [`rng`],
//! [`vector`], [`quadrature`], [`yield_table`], [`water_optics`].

pub mod band;
pub mod cone;
pub mod cone_spread;
pub mod constants;
pub mod csda;
pub mod delta_ray;
pub mod density_effect;
pub mod estar;
pub mod frank_tamm;
pub mod material;
pub mod particle;
pub mod quadrature;
pub mod refractive_index;
pub mod rng;
pub mod scattering;
pub mod source_spectra;
pub mod stopping_power;
pub mod substance;
pub mod transport;
pub mod vector;
pub mod water_optics;
pub mod wavelength_sampler;
pub mod yield_table;

pub use band::{Band, BandGrid};
pub use density_effect::DensityEffect;
pub use material::Material;
pub use particle::{Kinematics, Particle, ParticleError, Species, PARTICLE_NAMES};
pub use refractive_index::{
    RefractiveIndex, RefractiveIndexError, SellmeierForm, SellmeierTerm, NAMED_MEDIA,
};
pub use rng::{SplitMix64, UniformSource};
pub use substance::Substance;
pub use transport::{
    transport, SubstanceLookup, TrackEnd, TrackSegment, TransportError, TransportMode,
    TransportSettings,
};
pub use wavelength_sampler::WavelengthSampler;
pub use yield_table::YieldTable;
