//! The Cherenkov threshold, angle and photon yield against the closed forms of REFERENCE.md, and the
//! dispersive yield of water against an independent integral.

use cherenkov_physics::constants::{
    ELECTRON_MASS_MEV, FINE_STRUCTURE, MUON_MASS_MEV, PROTON_MASS_MEV,
};
use cherenkov_physics::{frank_tamm, Band, Particle, RefractiveIndex, NAMED_MEDIA};
use std::f64::consts::PI;

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

#[test]
fn thresholds_match_closed_form() {
    for (p, m) in [
        (Particle::ELECTRON, ELECTRON_MASS_MEV),
        (Particle::MUON, MUON_MASS_MEV),
        (Particle::PROTON, PROTON_MASS_MEV),
    ] {
        for n in [1.000_277, 1.33, 1.5168, 2.4] {
            let closed = m * (1.0 / (1.0f64 - 1.0 / (n * n)).sqrt() - 1.0);
            assert!(rel(p.threshold_kinetic_energy_mev(n), closed) < 1e-9);
        }
    }
    // Electron in water at 550 nm (n = 1.334683): about 0.2605 MeV.
    let t = Particle::ELECTRON.threshold_kinetic_energy_mev(1.334_683);
    assert!((t - 0.2605).abs() < 1e-3, "{t}");
}

#[test]
fn angles_match_closed_form() {
    let water = RefractiveIndex::named("water").unwrap();
    let k = Particle::ELECTRON.at_kinetic_energy(2.0).unwrap();
    for (w, n) in [(400.0, 1.343_557), (550.0, 1.334_683), (700.0, 1.330_518)] {
        let closed = (1.0 / (k.beta * n)).acos();
        let got = frank_tamm::angle_at_rad(k.beta, &water, w).unwrap();
        // The index itself agrees to 1e-6 (spot values are rounded), so compare via the model's n.
        assert!(rel(got, (1.0 / (k.beta * water.n(w))).acos()) < 1e-12);
        assert!((got - closed).abs() < 2e-6);
    }
    // Blue leaves at a wider angle than red.
    assert!(
        frank_tamm::angle_at_rad(k.beta, &water, 400.0)
            > frank_tamm::angle_at_rad(k.beta, &water, 700.0)
    );
}

#[test]
fn constant_index_yields_match_closed_form() {
    let band = Band::new(300.0, 700.0).unwrap();
    for z in [1.0, 2.0] {
        for n in [1.33, 1.5, 2.0] {
            for beta in [0.76, 0.8, 0.9, 0.99, 0.999_999] {
                let idx = RefractiveIndex::constant(n);
                let closed = 2.0
                    * PI
                    * FINE_STRUCTURE
                    * z
                    * z
                    * (1.0 / 300e-7 - 1.0 / 700e-7)
                    * (1.0 - 1.0 / (beta * beta * n * n)).max(0.0);
                let got = frank_tamm::photons_per_cm(z, beta, &idx, band);
                if closed == 0.0 {
                    assert_eq!(got, 0.0);
                } else {
                    assert!(
                        rel(got, closed) < 1e-9,
                        "z {z} n {n} beta {beta}: {got} vs {closed}"
                    );
                }
                let spectral = frank_tamm::photons_per_cm_per_nm(z, beta, &idx, 500.0);
                let closed_spectral = 2.0 * PI * FINE_STRUCTURE * z * z / (500.0 * 500.0)
                    * 1e7
                    * (1.0 - 1.0 / (beta * beta * n * n)).max(0.0);
                assert!((spectral - closed_spectral).abs() <= 1e-9 * closed_spectral.max(1e-300));
            }
        }
    }
}

/// Trapezoid rule in wavelength on a fine grid: deliberately a different method and variable from the
/// library's Gauss-Legendre in 1/lambda.
fn trapezoid_yield(
    z: f64,
    beta: f64,
    idx: &RefractiveIndex,
    from: f64,
    to: f64,
    steps: usize,
) -> f64 {
    let h = (to - from) / steps as f64;
    let f = |w: f64| {
        let n = idx.n(w);
        let s2 = (1.0 - 1.0 / (beta * beta * n * n)).max(0.0);
        2.0 * PI * FINE_STRUCTURE * z * z / (w * w) * s2 * 1e7
    };
    let mut sum = 0.5 * (f(from) + f(to));
    for i in 1..steps {
        sum += f(from + h * i as f64);
    }
    sum * h
}

#[test]
fn dispersive_water_yield_matches_an_independent_integral() {
    let water = RefractiveIndex::named("water").unwrap();
    let band = Band::new(300.0, 700.0).unwrap();
    for t in [0.3, 0.5, 2.0, 10.0] {
        let beta = Particle::ELECTRON.beta_at(t);
        let got = frank_tamm::photons_per_cm(-1.0, beta, &water, band);
        let check = trapezoid_yield(-1.0, beta, &water, 300.0, 700.0, 400_000);
        assert!(rel(got, check) < 1e-7, "T = {t}: {got} vs {check}");
    }
    // Every named medium, in its valid range, near and far from threshold.
    for name in NAMED_MEDIA {
        let idx = RefractiveIndex::named(name).unwrap();
        let (lo, hi) = idx.valid_range_nm();
        let (from, to) = (lo.max(400.0), hi.min(800.0));
        let n_max = idx.max_n_in(from, to);
        for beta in [1.0 / n_max * 1.0005, 0.999] {
            let got = frank_tamm::photons_per_cm(1.0, beta, &idx, Band::new(from, to).unwrap());
            let check = trapezoid_yield(1.0, beta, &idx, from, to, 400_000);
            assert!(
                (got - check).abs() <= 1e-6 * check + 1e-9,
                "{name} beta {beta}: {got} vs {check}"
            );
        }
    }
}

#[test]
fn two_mev_electron_in_water() {
    let water = RefractiveIndex::named("water").unwrap();
    let beta = Particle::ELECTRON.beta_at(2.0);
    let n = frank_tamm::photons_per_cm(-1.0, beta, &water, Band::new(300.0, 700.0).unwrap());
    println!("2 MeV electron in water, 300-700 nm: {n:.3} photons/cm");
    // Between the constant-n yields at n(700) and n(300).
    let band = Band::new(300.0, 700.0).unwrap();
    let lo = frank_tamm::photons_per_cm_constant_n(-1.0, beta, water.n(700.0), band);
    let hi = frank_tamm::photons_per_cm_constant_n(-1.0, beta, water.n(300.0), band);
    assert!(lo < n && n < hi);
}

#[test]
fn energy_spectrum_is_photon_spectrum_times_photon_energy() {
    let water = RefractiveIndex::named("water").unwrap();
    let beta = 0.95;
    for w in [350.0, 500.0, 650.0] {
        let e = frank_tamm::energy_ev_per_cm_per_nm(-1.0, beta, &water, w);
        let n = frank_tamm::photons_per_cm_per_nm(-1.0, beta, &water, w);
        assert!(rel(e, n * 1_239.841_98 / w) < 1e-12);
    }
    let band = Band::new(300.0, 700.0).unwrap();
    let total = frank_tamm::energy_ev_per_cm(-1.0, beta, &water, band);
    let h = 400.0 / 200_000.0;
    let check: f64 = (0..200_000)
        .map(|i| {
            frank_tamm::energy_ev_per_cm_per_nm(-1.0, beta, &water, 300.0 + h * (i as f64 + 0.5))
                * h
        })
        .sum();
    assert!(rel(total, check) < 1e-7);
}
