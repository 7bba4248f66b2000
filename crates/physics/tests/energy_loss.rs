//! Stopping powers and CSDA ranges against NIST ESTAR for electrons in water, and Highland's angle against
//! hand-computed values.

use cherenkov_physics::{csda, estar, scattering, stopping_power, Material, Particle};

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

#[test]
fn bethe_collision_and_total_stopping_power_within_two_percent_of_estar() {
    let water = Material::named("water").unwrap();
    let e = Particle::ELECTRON;
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    for row in estar::water()
        .iter()
        .filter(|r| (0.5..=10.0).contains(&r.kinetic_energy_mev))
    {
        let t = row.kinetic_energy_mev;
        let col = stopping_power::collision_mev_cm2_g(&water, &e, t);
        let tot = stopping_power::total_mev_cm2_g(&water, &e, t);
        let rad = stopping_power::radiative_mev_cm2_g(&water, &e, t);
        assert!(
            rel(col, row.collision_mev_cm2_g) < 0.02,
            "collision at {t} MeV: {col} vs {}",
            row.collision_mev_cm2_g
        );
        assert!(
            rel(tot, row.total_mev_cm2_g) < 0.02,
            "total at {t} MeV: {tot} vs {}",
            row.total_mev_cm2_g
        );
        assert!(
            rel(rad, row.radiative_mev_cm2_g) < 0.16,
            "radiative at {t} MeV: {rad} vs {}",
            row.radiative_mev_cm2_g
        );
        worst.0 = worst.0.max(rel(col, row.collision_mev_cm2_g));
        worst.1 = worst.1.max(rel(tot, row.total_mev_cm2_g));
        worst.2 = worst.2.max(rel(rad, row.radiative_mev_cm2_g));
    }
    println!(
        "ESTAR water 0.5-10 MeV, largest deviation: collision {:.2} %, total {:.2} %, radiative {:.1} %",
        100.0 * worst.0,
        100.0 * worst.1,
        100.0 * worst.2
    );
}

#[test]
fn csda_range_within_two_percent_of_estar() {
    let water = Material::named("water").unwrap();
    let mut worst = 0.0f64;
    for row in estar::water()
        .iter()
        .filter(|r| (0.5..=10.0).contains(&r.kinetic_energy_mev))
    {
        let r = csda::range_g_cm2(&water, &Particle::ELECTRON, row.kinetic_energy_mev);
        assert!(
            rel(r, row.csda_range_g_cm2) < 0.02,
            "range at {} MeV: {r} vs {}",
            row.kinetic_energy_mev,
            row.csda_range_g_cm2
        );
        worst = worst.max(rel(r, row.csda_range_g_cm2));
    }
    println!(
        "ESTAR water CSDA range 0.5-10 MeV, largest deviation {:.2} %",
        100.0 * worst
    );
    // Density 1: the range in cm equals the range in g/cm^2.
    let cm = csda::range_cm(&water, &Particle::ELECTRON, 2.0);
    assert!(rel(cm, 0.9785) < 0.02);
}

#[test]
fn heavy_particles_follow_bethe_bloch() {
    // PDG tables (muon in water): minimum ionisation 1.992 MeV cm^2/g; a 10 GeV muon loses about
    // 2.48 MeV cm^2/g by collisions in water (relativistic rise, density effect included).
    let water = Material::named("water").unwrap();
    let s = stopping_power::collision_mev_cm2_g(&water, &Particle::MUON, 10_000.0);
    assert!((s - 2.48).abs() / 2.48 < 0.03, "{s}");
    // A 100 MeV proton in water: PSTAR gives 7.289 MeV cm^2/g.
    let s = stopping_power::collision_mev_cm2_g(&water, &Particle::PROTON, 100.0);
    assert!(rel(s, 7.289) < 0.02, "{s}");
    // PSTAR CSDA range of a 100 MeV proton in water: 7.718 g/cm^2.
    let r = csda::range_g_cm2(&water, &Particle::PROTON, 100.0);
    assert!(rel(r, 7.718) < 0.03, "{r}");
    // Alpha: z^2 = 4 times the proton at the same speed.
    let beta = Particle::PROTON.beta_at(100.0);
    let ta = Particle::ALPHA.at_beta(beta).unwrap().kinetic_energy_mev;
    let sa = stopping_power::collision_mev_cm2_g(&water, &Particle::ALPHA, ta);
    assert!((sa / s - 4.0).abs() < 0.01, "{}", sa / s);
}

#[test]
fn highland_against_hand_computation() {
    // A 1 MeV electron: p c = sqrt(1 * (1 + 2 * 0.51099895)) = 1.42196973 MeV, beta = p c / 1.51099895
    // = 0.94107923. Through 1 mm of water, x/X0 = 0.1/36.08 = 2.771619e-3, sqrt = 0.05264616;
    // bracket 1 + 0.038 ln(2.771619e-3 / 0.94107923^2) = 0.780859; 13.6 / (beta p c) = 10.163010;
    // theta0 = 10.163010 * 0.05264616 * 0.780859 = 0.417794 rad.
    let k = Particle::ELECTRON.at_kinetic_energy(1.0).unwrap();
    assert!(rel(k.momentum_mev, 1.421_969_73) < 1e-8);
    assert!(rel(k.beta, 0.941_079_23) < 1e-8);
    let th = scattering::highland_theta0_rad(k.momentum_mev, k.beta, -1.0, 0.1, 36.08);
    assert!(rel(th, 0.417_794) < 2e-6, "{th}");
    // 10 GeV/c, beta 1, 10 cm of water: x/X0 = 0.2771619, sqrt = 0.5264616, bracket = 1 + 0.038
    // ln 0.2771619 = 0.9512402, theta0 = 1.36e-3 * 0.5264616 * 0.9512402 = 6.810764e-4 rad.
    let th = scattering::highland_theta0_rad(10_000.0, 1.0, 1.0, 10.0, 36.08);
    assert!(rel(th, 6.810_764e-4) < 1e-6, "{th}");
}
