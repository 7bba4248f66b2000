//! Chi-square tests that the wavelength and direction samplers follow the Frank-Tamm distribution and
//! their own pdfs, in dispersive and constant media and near threshold.

use cherenkov_physics::vector::{dot, normalize, orthonormal_basis};
use cherenkov_physics::{
    cone, frank_tamm, Band, RefractiveIndex, SplitMix64, UniformSource, WavelengthSampler,
};
use std::f64::consts::PI;

const SAMPLES: usize = 200_000;

/// The chi-square value above which a correct sampler fails once in about 10^4 runs (Wilson-Hilferty).
fn chi2_critical(dof: usize) -> f64 {
    let k = dof as f64;
    let z = 3.719;
    k * (1.0 - 2.0 / (9.0 * k) + z * (2.0 / (9.0 * k)).sqrt()).powi(3)
}

/// Pearson's chi-square of `counts` against `expected` probabilities; bins expected below 5 are pooled.
fn chi2(counts: &[usize], expected: &[f64], total: usize) -> (f64, usize) {
    let (mut stat, mut dof) = (0.0, 0usize);
    let (mut pooled_c, mut pooled_e) = (0.0, 0.0);
    for (&c, &p) in counts.iter().zip(expected) {
        let e = p * total as f64;
        if e < 5.0 {
            pooled_c += c as f64;
            pooled_e += e;
            continue;
        }
        stat += (c as f64 - e).powi(2) / e;
        dof += 1;
    }
    if pooled_e >= 5.0 {
        stat += (pooled_c - pooled_e).powi(2) / pooled_e;
        dof += 1;
    } else {
        // Bins the distribution almost never reaches must stay almost empty.
        assert!(
            pooled_c <= pooled_e + 5.0 * pooled_e.sqrt() + 3.0,
            "{pooled_c} samples where {pooled_e} expected"
        );
    }
    (stat, dof.saturating_sub(1))
}

/// The Frank-Tamm probability of [a, b] (nm) within the band, by a fine midpoint rule in wavelength.
fn frank_tamm_probability(beta: f64, idx: &RefractiveIndex, a: f64, b: f64, total: f64) -> f64 {
    let steps = 2_000;
    let h = (b - a) / steps as f64;
    (0..steps)
        .map(|i| frank_tamm::photons_per_cm_per_nm(1.0, beta, idx, a + h * (i as f64 + 0.5)) * h)
        .sum::<f64>()
        / total
}

fn cases() -> Vec<(&'static str, RefractiveIndex, f64, Band)> {
    let water = RefractiveIndex::named("water").unwrap();
    let bk7 = RefractiveIndex::named("glass-BK7").unwrap();
    let band = Band::new(300.0, 700.0).unwrap();
    let water_near = 1.0 / water.max_n_in(300.0, 700.0) * 1.003;
    let bk7_near = 1.0 / bk7.max_n_in(300.0, 700.0) * 1.002;
    vec![
        ("water, 2 MeV electron", water.clone(), 0.979, band),
        ("water near threshold", water, water_near, band),
        ("N-BK7 near threshold", bk7, bk7_near, band),
        (
            "constant n = 1.33",
            RefractiveIndex::constant(1.33),
            0.9,
            band,
        ),
        (
            "constant n = 1.33 near threshold",
            RefractiveIndex::constant(1.33),
            1.0 / 1.33 + 1e-4,
            band,
        ),
    ]
}

#[test]
fn wavelength_sampler_follows_frank_tamm() {
    for (name, idx, beta, band) in cases() {
        let sampler = WavelengthSampler::new(beta, &idx, band).unwrap();
        // Bins over the part of the band that emits (up to where beta n = 1).
        let top = if idx.is_dispersive() {
            wavelength_at_cos(&idx, beta, 1.0, band)
        } else {
            band.to_nm
        };
        let bins = 40;
        let width = (top - band.from_nm) / bins as f64;
        let edges: Vec<f64> = (0..=bins)
            .map(|i| band.from_nm + width * i as f64)
            .collect();
        let total = frank_tamm_probability(beta, &idx, band.from_nm, band.to_nm, 1.0);
        let expected: Vec<f64> = edges
            .windows(2)
            .map(|e| frank_tamm_probability(beta, &idx, e[0], e[1], total))
            .collect();
        // The sampler's own pdf and CDF agree with Frank-Tamm bin by bin.
        for (e, p) in edges.windows(2).zip(&expected) {
            let own = sampler.probability_between(e[0], e[1]);
            assert!(
                (own - p).abs() < 2e-5,
                "{name}: bin {e:?} sampler {own} vs Frank-Tamm {p}"
            );
        }
        let mut rng = SplitMix64::new(0x5eed);
        let mut counts = vec![0usize; bins];
        for _ in 0..SAMPLES {
            let (w, pdf) = sampler.sample(rng.uniform());
            assert!(
                pdf > 0.0 && (band.from_nm..=top).contains(&w),
                "{name}: {w} {pdf}"
            );
            counts[(((w - band.from_nm) / width) as usize).min(bins - 1)] += 1;
        }
        let (stat, dof) = chi2(&counts, &expected, SAMPLES);
        println!(
            "{name}: wavelength chi2 {stat:.1} on {dof} dof (critical {:.1})",
            chi2_critical(dof)
        );
        assert!(
            stat < chi2_critical(dof),
            "{name}: chi2 {stat} on {dof} dof"
        );
    }
}

#[test]
fn direction_sampler_follows_its_pdf() {
    let axis = normalize([0.3, -0.5, 0.81]).unwrap();
    let (u, v) = orthonormal_basis(axis);
    for (name, idx, beta, band) in cases() {
        let sampler = WavelengthSampler::new(beta, &idx, band).unwrap();
        let mut rng = SplitMix64::new(0xd1ec);
        // cos theta ranges over [1/(beta n_max), 1/(beta n_min)] in the emitting part of the band.
        let cos_lo = 1.0 / (beta * idx.max_n_in(band.from_nm, band.to_nm));
        let cos_hi = (1.0 / (beta * idx.n(band.to_nm))).min(1.0);
        let (phi_bins, cos_bins) = (8usize, if idx.is_dispersive() { 10usize } else { 1 });
        let mut counts = vec![0usize; phi_bins * cos_bins];
        for _ in 0..SAMPLES {
            let (w, _) = sampler.sample(rng.uniform());
            let d = cone::direction(axis, beta, &idx, w, rng.uniform()).unwrap();
            let c = dot(d, axis);
            // The polar angle is exactly the Cherenkov angle at the sampled wavelength.
            assert!((c - 1.0 / (beta * idx.n(w))).abs() < 1e-9, "{name}");
            let phi = dot(d, v).atan2(dot(d, u)).rem_euclid(2.0 * PI);
            let pb = ((phi / (2.0 * PI) * phi_bins as f64) as usize).min(phi_bins - 1);
            let cb = if cos_bins == 1 {
                0
            } else {
                (((c - cos_lo) / (cos_hi - cos_lo) * cos_bins as f64).max(0.0) as usize)
                    .min(cos_bins - 1)
            };
            counts[cb * phi_bins + pb] += 1;
        }
        // Expected: azimuth pdf 1/(2 pi) times the probability of the wavelengths whose angle falls in the
        // cos bin; n decreases with wavelength here, so cos theta increases with it.
        let mut expected = Vec::with_capacity(counts.len());
        for cb in 0..cos_bins {
            let p_cos = if cos_bins == 1 {
                1.0
            } else {
                let c0 = cos_lo + (cos_hi - cos_lo) * cb as f64 / cos_bins as f64;
                let c1 = cos_lo + (cos_hi - cos_lo) * (cb + 1) as f64 / cos_bins as f64;
                let w_at = |c: f64| wavelength_at_cos(&idx, beta, c, band);
                sampler.probability_between(w_at(c0), w_at(c1))
            };
            for _ in 0..phi_bins {
                expected.push(p_cos * cone::AZIMUTH_PDF * (2.0 * PI / phi_bins as f64));
            }
        }
        let (stat, dof) = chi2(&counts, &expected, SAMPLES);
        println!(
            "{name}: direction chi2 {stat:.1} on {dof} dof (critical {:.1})",
            chi2_critical(dof)
        );
        assert!(
            stat < chi2_critical(dof),
            "{name}: chi2 {stat} on {dof} dof"
        );
    }
}

/// The wavelength in the band at which cos theta = c (bisection; n falls with wavelength).
fn wavelength_at_cos(idx: &RefractiveIndex, beta: f64, c: f64, band: Band) -> f64 {
    let g = |w: f64| 1.0 / (beta * idx.n(w)) - c;
    let (mut a, mut b) = (band.from_nm, band.to_nm);
    if g(a) >= 0.0 {
        return a;
    }
    if g(b) <= 0.0 {
        return b;
    }
    for _ in 0..100 {
        let m = 0.5 * (a + b);
        if g(m) < 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

#[test]
fn the_chi_square_harness_rejects_a_wrong_sampler() {
    // Uniform in wavelength instead of 1/lambda^2: must fail, or the tests above prove nothing.
    let idx = RefractiveIndex::named("water").unwrap();
    let band = Band::new(300.0, 700.0).unwrap();
    let bins = 40;
    let width = 400.0 / bins as f64;
    let total = frank_tamm_probability(0.979, &idx, 300.0, 700.0, 1.0);
    let expected: Vec<f64> = (0..bins)
        .map(|i| {
            frank_tamm_probability(
                0.979,
                &idx,
                300.0 + width * i as f64,
                300.0 + width * (i + 1) as f64,
                total,
            )
        })
        .collect();
    let mut rng = SplitMix64::new(1);
    let mut counts = vec![0usize; bins];
    for _ in 0..SAMPLES {
        let w = band.from_nm + 400.0 * rng.uniform();
        counts[(((w - 300.0) / width) as usize).min(bins - 1)] += 1;
    }
    let (stat, dof) = chi2(&counts, &expected, SAMPLES);
    assert!(stat > 10.0 * chi2_critical(dof));
}
