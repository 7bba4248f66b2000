//! Random-walk transport of electrons in water: the mean path length against ESTAR's CSDA range, and the
//! Cherenkov photons emitted while slowing to threshold, with their spread.

use cherenkov_physics::rng::poisson;
use cherenkov_physics::vector::Vec3;
use cherenkov_physics::{
    csda, estar, frank_tamm, transport, Band, Material, Particle, SplitMix64, Substance,
    SubstanceLookup, TrackEnd, TrackSegment, TransportSettings,
};

/// An unbounded pool of water.
struct Pool {
    water: Material,
}

impl SubstanceLookup for Pool {
    fn medium_at(&self, _: Vec3) -> Option<usize> {
        Some(0)
    }
    fn distance_to_boundary_cm(&self, _: Vec3, _: Vec3) -> f64 {
        f64::INFINITY
    }
    fn material(&self, _: usize) -> &Material {
        &self.water
    }
}

const ELECTRONS: usize = 200;

struct Summary {
    mean_path_cm: f64,
    mean_photons: f64,
    sd_photons: f64,
    mean_displacement_cm: f64,
}

fn walk(kinetic_energy_mev: f64, seed: u64) -> Summary {
    let medium = Substance::named("water").unwrap();
    let pool = Pool {
        water: medium.material.clone(),
    };
    let band = Band::new(300.0, 700.0).unwrap();
    let settings = TransportSettings::random_walk(0.001);
    let mut rng = SplitMix64::new(seed);
    let mut segments: Vec<TrackSegment> = Vec::new();
    let (mut paths, mut photons, mut displacement) = (Vec::new(), Vec::new(), 0.0);
    let yield_at =
        |beta: f64| frank_tamm::photons_per_cm(-1.0, beta, &medium.refractive_index, band);
    for _ in 0..ELECTRONS {
        let end = transport(
            &Particle::ELECTRON,
            [0.0; 3],
            [0.0, 0.0, 1.0],
            kinetic_energy_mev,
            &pool,
            &settings,
            &mut rng,
            &mut segments,
        )
        .unwrap();
        assert_eq!(end, TrackEnd::Stopped);
        paths.push(segments.iter().map(|s| s.length_cm).sum::<f64>());
        let mut count = 0u64;
        for s in &segments {
            count += poisson(
                s.mean_photons(yield_at(s.beta_start), yield_at(s.beta_end)),
                &mut rng,
            );
        }
        photons.push(count as f64);
        let last = segments.last().unwrap().end_cm();
        displacement += (last[0] * last[0] + last[1] * last[1] + last[2] * last[2]).sqrt();
    }
    let n = ELECTRONS as f64;
    let mean = photons.iter().sum::<f64>() / n;
    let var = photons.iter().map(|p| (p - mean) * (p - mean)).sum::<f64>() / (n - 1.0);
    Summary {
        mean_path_cm: paths.iter().sum::<f64>() / n,
        mean_photons: mean,
        sd_photons: var.sqrt(),
        mean_displacement_cm: displacement / n,
    }
}

#[test]
fn mean_path_matches_csda_range_and_photons_are_reported() {
    let medium = Substance::named("water").unwrap();
    let band = Band::new(300.0, 700.0).unwrap();
    for (t, seed) in [(1.0, 1u64), (2.0, 2)] {
        let s = walk(t, seed);
        let estar_range_cm = estar::water_at(t, |r| r.csda_range_g_cm2).unwrap();
        let expected_photons = csda::photons_to_threshold(&medium, &Particle::ELECTRON, t, band);
        println!(
            "{t} MeV electron in water: mean path {:.4} cm (ESTAR CSDA {estar_range_cm:.4} cm, {:+.2} %), mean displacement {:.4} cm, \
             photons 300-700 nm to threshold {:.2} +- {:.2} (sd; CSDA integral {expected_photons:.2})",
            s.mean_path_cm,
            100.0 * (s.mean_path_cm / estar_range_cm - 1.0),
            s.mean_displacement_cm,
            s.mean_photons,
            s.sd_photons,
        );
        assert!((s.mean_path_cm / estar_range_cm - 1.0).abs() < 0.05);
        // Scattering makes the track wander: the net displacement is well short of the path.
        assert!(s.mean_displacement_cm < 0.9 * s.mean_path_cm);
        // The photon count agrees with the slowing-down integral within its statistical error plus the
        // trapezoid rule of the per-step yield (a few percent).
        let stat = 4.0 * s.sd_photons / (ELECTRONS as f64).sqrt();
        assert!(
            (s.mean_photons - expected_photons).abs() < stat + 0.03 * expected_photons,
            "{} vs {expected_photons}",
            s.mean_photons
        );
        // Poisson counts: spread near sqrt(mean).
        assert!(
            s.sd_photons > 0.7 * s.mean_photons.sqrt()
                && s.sd_photons < 1.4 * s.mean_photons.sqrt()
        );
    }
}
