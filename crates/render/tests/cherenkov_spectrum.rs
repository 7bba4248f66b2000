//! Electrons of many energies (`"string spectrum"`, docs/cherenkov-light.md): the light's photon rate
//! is rate x the mean photons per track over the spectrum, against a quadrature of the physics crate's
//! yield over the spectrum (absolute, with the sampling noise of the tracks as the tolerance); tracks
//! below threshold emit nothing and count in the rate; `"string direction" "isotropic"` sends half of a
//! surface's particles into it.

use cherenkov_physics::csda::photons_to_threshold;
use cherenkov_physics::source_spectra::{beta_emitter, EnergySpectrum};
use cherenkov_physics::{frank_tamm, Band, Particle, RefractiveIndex, Substance};
use cherenkov_render::light::Light;
use cherenkov_render::scene::RenderScene;

/// A water box of +-1 scene units of 10 cm with `light` inside.
fn scene(light: &str) -> RenderScene {
    let text = format!(
        "Film \"rgb\" \"integer xresolution\" [ 8 ] \"integer yresolution\" [ 8 ]
         Camera \"perspective\"
         WorldBegin
         {light}
         AttributeBegin Material \"dielectric\" \"spectrum eta\" \"water\"
         Shape \"trianglemesh\" \"integer indices\" [ 0 1 2 0 2 3 4 6 5 4 7 6 0 4 5 0 5 1 3 2 6 3 6 7 0 3 7 0 7 4 1 5 6 1 6 2 ]
         \"point3 P\" [ -1 -1 -1  1 -1 -1  1 1 -1  -1 1 -1  -1 -1 1  1 -1 1  1 1 1  -1 1 1 ]
         AttributeEnd"
    );
    let desc =
        cherenkov_scene::parse_str(&text, "spectrum.pbrt", std::path::Path::new(".")).unwrap();
    assert!(desc.warnings.is_empty(), "{:?}", desc.warnings);
    RenderScene::build(&desc).unwrap()
}

/// Photons per second over 360-830 nm of the scene's Cherenkov lights.
fn photons_per_s(s: &RenderScene) -> f64 {
    s.lights
        .iter()
        .map(|l| match l {
            Light::Cherenkov(c) => c.report().photons_per_s,
            _ => 0.0,
        })
        .sum()
}

/// The mean and the standard deviation over `spectrum` of `photons(T)`, by the midpoint rule over 2000
/// intervals of the tabulated distribution.
fn over_spectrum(spectrum: &EnergySpectrum, photons: impl Fn(f64) -> f64) -> (f64, f64) {
    let k = 2000;
    let h = spectrum.max_mev() / k as f64;
    let (mut m1, mut m2) = (0.0, 0.0);
    for i in 0..k {
        let p = spectrum.probability_between(i as f64 * h, (i + 1) as f64 * h);
        let n = photons((i as f64 + 0.5) * h);
        m1 += p * n;
        m2 += p * n * n;
    }
    (m1, (m2 - m1 * m1).max(0.0).sqrt())
}

const RATE: f64 = 1e9;

#[test]
fn walked_beta_electrons_emit_the_mean_of_the_spectrum() {
    let tracks = 10_000;
    let s = scene(&format!(
        "LightSource \"cherenkov\" \"string spectrum\" \"beta\" \"string nuclide\" \"Y-90\"
         \"float spread\" [ 180 ] \"integer particles\" [ {tracks} ] \"float rate\" [ {RATE} ]
         \"float metersperunit\" [ 0.1 ] \"string transport\" \"randomwalk\""
    ));
    let y90 = beta_emitter("Y-90").unwrap();
    let spectrum = EnergySpectrum::beta(y90.endpoint_mev, y90.daughter_z, y90.shape).unwrap();
    let water = Substance::named("water").unwrap();
    let band = Band::VISIBLE;
    let (mean, sd) = over_spectrum(&spectrum, |t| {
        photons_to_threshold(&water, &Particle::ELECTRON, t, band)
    });
    let got = photons_per_s(&s) / RATE;
    let sigma = sd / (tracks as f64).sqrt();
    let below = 1.0
        - spectrum.fraction_above(Particle::ELECTRON.threshold_kinetic_energy_mev(
            water.refractive_index.max_n_in(band.from_nm, band.to_nm),
        ));
    eprintln!(
        "Y-90 walked: {got:.3} photons per track, quadrature {mean:.3} (sd of the mean {sigma:.3}, \
         {:.1} % of the electrons below threshold)",
        100.0 * below
    );
    // Below-threshold tracks count: leaving them out would raise the mean by 1 / (1 - below).
    assert!(below > 0.05 && sigma < 0.015 * mean);
    // The walk's linear yield density along steps emits 0.2-0.4 % less than the physics crate's
    // count to threshold (docs/track-files.md); 4 sigma of the tracks' noise besides.
    assert!(
        (got - mean).abs() < 4.0 * sigma + 0.006 * mean,
        "{got} vs {mean} +- {sigma}"
    );
    // A spectrum entirely below threshold (tritium) emits nothing, and builds.
    let t = scene(
        "LightSource \"cherenkov\" \"string spectrum\" \"beta\" \"string nuclide\" \"H-3\"
         \"integer particles\" [ 100 ] \"string transport\" \"randomwalk\"",
    );
    assert_eq!(photons_per_s(&t), 0.0);
}

#[test]
fn straight_compton_electrons_emit_the_mean_of_the_spectrum() {
    // Straight tracks from the centre along +x: 10 cm of water each, then vacuum.
    let tracks = 20_000;
    let s = scene(&format!(
        "LightSource \"cherenkov\" \"string spectrum\" \"compton\" \"float gammaenergy\" [ 1.333 ]
         \"point3 to\" [ 1 0 0 ] \"integer particles\" [ {tracks} ] \"float rate\" [ {RATE} ]
         \"float metersperunit\" [ 0.1 ]"
    ));
    let spectrum = EnergySpectrum::compton(1.333).unwrap();
    let water = RefractiveIndex::named("water").unwrap();
    let band = Band::VISIBLE;
    let (mean, sd) = over_spectrum(&spectrum, |t| {
        10.0 * frank_tamm::photons_per_cm(-1.0, Particle::ELECTRON.beta_at(t), &water, band)
    });
    let got = photons_per_s(&s) / RATE;
    let sigma = sd / (tracks as f64).sqrt();
    eprintln!(
        "Co-60 Compton straight: {got:.3} photons per track, quadrature {mean:.3} (+- {sigma:.3})"
    );
    assert!(sigma < 0.01 * mean);
    assert!(
        (got - mean).abs() < 4.0 * sigma,
        "{got} vs {mean} +- {sigma}"
    );
    // One energy at the spectrum's mean is not the same light (the yield is not linear in T).
    let mono = scene(&format!(
        "LightSource \"cherenkov\" \"float energy\" [ {} ] \"point3 to\" [ 1 0 0 ]
         \"integer particles\" [ 10 ] \"float rate\" [ {RATE} ] \"float metersperunit\" [ 0.1 ]",
        spectrum.mean_mev()
    ));
    let at_mean = photons_per_s(&mono) / RATE;
    assert!((at_mean - mean).abs() > 10.0 * sigma, "{at_mean} vs {mean}");
    // The energies are a fixed part of the scene: a second build gives the same bits.
    let again = scene(&format!(
        "LightSource \"cherenkov\" \"string spectrum\" \"compton\" \"float gammaenergy\" [ 1.333 ]
         \"point3 to\" [ 1 0 0 ] \"integer particles\" [ {tracks} ] \"float rate\" [ {RATE} ]
         \"float metersperunit\" [ 0.1 ]"
    ));
    assert_eq!(photons_per_s(&again).to_bits(), photons_per_s(&s).to_bits());
}

#[test]
fn isotropic_surface_emission_sends_half_the_particles_into_the_shape() {
    // An opaque sphere of radius 0.2 in the water box; straight 2 MeV tracks.
    let light = |direction: &str| {
        scene(&format!(
            "AttributeBegin Material \"diffuse\"
             AreaLightSource \"cherenkov\" \"string direction\" \"{direction}\" \"integer particles\" [ 4000 ]
                 \"float rate\" [ {RATE} ] \"float metersperunit\" [ 0.1 ] \"float maxlength\" [ 0.5 ]
             Shape \"sphere\" \"float radius\" [ 0.2 ]
             AttributeEnd"
        ))
    };
    let uniform = photons_per_s(&light("uniform"));
    let isotropic = photons_per_s(&light("isotropic"));
    let ratio = isotropic / uniform;
    eprintln!("isotropic / uniform: {ratio:.4}");
    // Binomial noise of 4000 tracks: sd 0.008 in the fraction that leaves outward.
    assert!((ratio - 0.5).abs() < 0.035, "{ratio}");
}
