//! The angular spread of Cherenkov emission over one step of a scattering particle
//! (docs/cherenkov-light.md, "The spread of a step's cone").
//!
//! A transported track is a list of straight steps (chords), each with one direction. The real particle
//! scatters continuously within the step, so the direction it emits its cone around wanders about the
//! chord. Model: over a step whose Highland variance increment is `width`^2 (the projected variance the
//! random walk adds over that step, [`crate::scattering::highland_theta0_step_rad`]), the projected
//! direction angles are Brownian motions with a constant variance rate `width`^2 per step. Relative to
//! the chord, which follows the mean direction over the step, the deviation at fraction f of the step
//! is Gaussian in each projected plane with variance
//!
//! ```text
//! sigma^2(f) = width^2 (f^2 - f + 1/3)
//! ```
//!
//! (for Brownian motion B on [0, 1]: Var(B(f) - int_0^1 B) = f - 2 (f - f^2/2) + 1/3), from width^2/12 at
//! mid-step to width^2/3 at the ends, width^2/6 on average. A photon emitted from the step leaves on the
//! cone cos theta = 1/(beta n) around the particle direction deflected by this deviation: over the step
//! its axis is the chord deflected by a scale mixture of Gaussians, f uniform, space angle Rayleigh with
//! scale sigma(f), azimuth uniform ([`sample_deflection`]). The deviation's position along the step is
//! not correlated with f (a renderer may place it anywhere on the step); this keeps the marginal spread
//! of the step exact. The spread shrinks as the steps shrink (width^2 is proportional to the step's
//! thickness), so a walk rendered with it converges to the same image as without, faster.
//!
//! The space angle is truncated at [`TRUNCATION_SIGMAS`] sigma(f) (a share exp(-12.5) = 3.7e-6 of the
//! Rayleigh distribution is cut and the rest renormalised), so [`max_deflection_rad`] bounds every
//! deflection: a renderer can bound which steps reach a receiver.

use crate::scattering::highland_theta0_step_rad;
use crate::transport::TrackSegment;
use crate::vector::{around_axis, Vec3};

/// The sampled space angle stays below this many sigma(f).
pub const TRUNCATION_SIGMAS: f64 = 5.0;

/// The projected width of a step's direction change: the increment of Highland's variance over
/// `step_x0` radiation lengths after `before_x0` of the same track, at momentum p c = `momentum_mev` and
/// speed `beta` (the deflection the random walk applies between steps).
pub fn step_width_rad(
    momentum_mev: f64,
    beta: f64,
    charge_e: f64,
    before_x0: f64,
    step_x0: f64,
) -> f64 {
    highland_theta0_step_rad(momentum_mev, beta, charge_e, before_x0, step_x0)
}

/// p c in MeV of a particle of kinetic energy `kinetic_mev` moving at `beta` (its mass follows from the
/// two); `None` at rest or for inconsistent values.
pub fn momentum_mev(kinetic_mev: f64, beta: f64) -> Option<f64> {
    if !(kinetic_mev > 0.0 && beta > 0.0 && beta < 1.0) {
        return None;
    }
    let gamma = 1.0 / (1.0 - beta * beta).sqrt();
    if !(gamma > 1.0) {
        return None;
    }
    let p = kinetic_mev * gamma * beta / (gamma - 1.0);
    p.is_finite().then_some(p)
}

/// The projected rms deviation of the particle direction from the chord at fraction `f` of a step of
/// width `width_rad`.
pub fn deviation_rms_at(width_rad: f64, f: f64) -> f64 {
    let f = f.clamp(0.0, 1.0);
    width_rad * (f * f - f + 1.0 / 3.0).sqrt()
}

/// The projected rms deviation over the whole step: `width_rad` / sqrt(6).
pub fn rms_deflection_rad(width_rad: f64) -> f64 {
    width_rad / 6f64.sqrt()
}

/// The largest space angle [`sample_deflection`] returns for `width_rad`.
pub fn max_deflection_rad(width_rad: f64) -> f64 {
    if width_rad > 0.0 {
        (TRUNCATION_SIGMAS * width_rad / 3f64.sqrt()).min(std::f64::consts::PI)
    } else {
        0.0
    }
}

/// A deflection of the particle direction within a step of width `width_rad`, from three uniform
/// numbers in [0, 1): (space angle, azimuth), both radians. `u[0]` places the deviation in the step
/// (its f), `u[1]` draws the truncated Rayleigh angle, `u[2]` the azimuth.
pub fn sample_deflection(width_rad: f64, u: [f64; 3]) -> (f64, f64) {
    if !(width_rad > 0.0) {
        return (0.0, 0.0);
    }
    let sigma = deviation_rms_at(width_rad, u[0]);
    // Truncated Rayleigh: P(angle > k sigma) = exp(-k^2 / 2) is cut.
    let cut = (-0.5 * TRUNCATION_SIGMAS * TRUNCATION_SIGMAS).exp();
    let v = (u[1].clamp(0.0, 1.0) * (1.0 - cut)).min(1.0 - cut);
    let angle = (sigma * (-2.0 * (1.0 - v).ln()).sqrt()).min(std::f64::consts::PI);
    (angle, 2.0 * std::f64::consts::PI * u[2])
}

/// The unit axis `dir` deflected by [`sample_deflection`]`(width_rad, u)`.
pub fn deflect_axis(dir: Vec3, width_rad: f64, u: [f64; 3]) -> Vec3 {
    let (angle, phi) = sample_deflection(width_rad, u);
    if angle == 0.0 {
        return dir;
    }
    around_axis(dir, angle.cos(), phi)
}

/// The width of every step of one track (in order, as transport made it) for a particle of charge
/// `charge_e`, into `out` (cleared first): Highland's increment over each step at the thickness the
/// track has crossed before it, at the momentum and speed of the step's mean kinetic energy.
/// `radiation_length_cm(medium)` gives each medium's radiation length (`None` or a non-positive value:
/// the step gets no width and adds no thickness). Steps without kinetic energies (straight transport)
/// get zero.
pub fn track_widths(
    segments: &[TrackSegment],
    charge_e: f64,
    radiation_length_cm: impl Fn(usize) -> Option<f64>,
    out: &mut Vec<f64>,
) {
    out.clear();
    let mut before_x0 = 0.0;
    for s in segments {
        let x0 = radiation_length_cm(s.medium).filter(|x| *x > 0.0 && x.is_finite());
        let Some(x0) = x0 else {
            out.push(0.0);
            continue;
        };
        let step_x0 = (s.length_cm / x0).max(0.0);
        let t_mid = 0.5 * (s.kinetic_energy_start_mev + s.kinetic_energy_end_mev);
        // The mass from the start state, then momentum and speed at the mean kinetic energy.
        let width = momentum_mev(s.kinetic_energy_start_mev, s.beta_start)
            .and_then(|p0| {
                let mass = p0 / (s.beta_start / (1.0 - s.beta_start * s.beta_start).sqrt());
                let e = t_mid + mass;
                let p = (t_mid * (t_mid + 2.0 * mass)).sqrt();
                (p > 0.0 && e > 0.0).then(|| (p, p / e))
            })
            .map_or(0.0, |(p, beta)| {
                step_width_rad(p, beta, charge_e, before_x0, step_x0)
            });
        out.push(if width.is_finite() { width } else { 0.0 });
        before_x0 += step_x0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{SplitMix64, UniformSource};
    use crate::scattering::highland_theta0_rad;
    use crate::vector::dot;

    fn gauss(rng: &mut SplitMix64) -> f64 {
        let (a, b) = (rng.uniform().max(1e-300), rng.uniform());
        (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
    }

    /// Brute force: a projected direction angle as a walk of `k` Gaussian increments whose variances
    /// are `increments` (summing to the step's), the chord as the mean direction over the step, and
    /// the deviation at a uniform point of the step.
    fn brute_deviations(increments: &[f64], n: usize, seed: u64) -> Vec<f64> {
        let mut rng = SplitMix64::new(seed);
        let k = increments.len();
        let mut path = vec![0.0; k];
        (0..n)
            .map(|_| {
                let mut a = 0.0;
                let mut mean = 0.0;
                for (j, var) in increments.iter().enumerate() {
                    // The direction at the middle of sub-step j: half its increment, then the rest.
                    let g1 = gauss(&mut rng) * (0.5 * var).sqrt();
                    let g2 = gauss(&mut rng) * (0.5 * var).sqrt();
                    path[j] = a + g1;
                    mean += path[j] / k as f64;
                    a += g1 + g2;
                }
                let j = ((rng.uniform() * k as f64) as usize).min(k - 1);
                path[j] - mean
            })
            .collect()
    }

    /// The model's projected deviations: the sampled space angle times cos(azimuth).
    fn model_deviations(width: f64, n: usize, seed: u64) -> Vec<f64> {
        let mut rng = SplitMix64::new(seed);
        (0..n)
            .map(|_| {
                let u = [rng.uniform(), rng.uniform(), rng.uniform()];
                let (angle, phi) = sample_deflection(width, u);
                angle * phi.cos()
            })
            .collect()
    }

    fn rms(v: &[f64]) -> f64 {
        (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
    }

    /// Largest difference of the two empirical distribution functions (Kolmogorov-Smirnov distance).
    fn ks(a: &mut [f64], b: &mut [f64]) -> f64 {
        a.sort_by(f64::total_cmp);
        b.sort_by(f64::total_cmp);
        let (mut i, mut j, mut d) = (0, 0, 0.0f64);
        while i < a.len() && j < b.len() {
            if a[i] <= b[j] {
                i += 1;
            } else {
                j += 1;
            }
            d = d.max((i as f64 / a.len() as f64 - j as f64 / b.len() as f64).abs());
        }
        d
    }

    #[test]
    fn mixture_matches_a_continuously_scattered_step() {
        // 0.05 rad over the step, in 64 equal sub-steps: the model's spread and its shape.
        let width = 0.05;
        let n = 100_000;
        let mut brute = brute_deviations(&vec![width * width / 64.0; 64], n, 7);
        let mut model = model_deviations(width, n, 8);
        let (rb, rm) = (rms(&brute), rms(&model));
        assert!((rm / rms_deflection_rad(width) - 1.0).abs() < 0.01, "{rm}");
        assert!((rb / rm - 1.0).abs() < 0.015, "brute {rb} model {rm}");
        // Same shape, the heavier-than-Gaussian tails of the mixture included.
        let d = ks(&mut brute, &mut model);
        assert!(d < 0.008, "KS distance {d}");
        // A single Gaussian of the same rms is told apart from both by its tails: the mixture puts
        // more of its weight beyond 2 rms.
        let beyond = |v: &[f64]| v.iter().filter(|x| x.abs() > 2.0 * rm).count() as f64 / n as f64;
        let gaussian_share = 0.0455;
        assert!(
            beyond(&model) > gaussian_share + 0.004,
            "{}",
            beyond(&model)
        );
        assert!((beyond(&model) - beyond(&brute)).abs() < 0.004);
    }

    #[test]
    fn highland_increments_within_a_step_are_close_to_uniform() {
        // A 1 MeV electron's step of 1e-3 X0 in water after 1e-2 X0 of track: the step's variance
        // cut into 32 Highland increments at the accumulated thickness (the rate changes along it).
        let (p, beta) = (1.422, 0.941);
        let (before, step) = (1e-2, 1e-3);
        let k = 32;
        let inc: Vec<f64> = (0..k)
            .map(|j| {
                let a = before + step * j as f64 / k as f64;
                highland_theta0_step_rad(p, beta, -1.0, a, step / k as f64).powi(2)
            })
            .collect();
        let width = step_width_rad(p, beta, -1.0, before, step);
        assert!((inc.iter().sum::<f64>().sqrt() / width - 1.0).abs() < 1e-9);
        let brute = brute_deviations(&inc, 60_000, 11);
        let r = rms(&brute) / rms_deflection_rad(width);
        assert!((r - 1.0).abs() < 0.02, "{r}");
        // And the width is the projected Highland theta0 of the step when the track starts with it.
        let first = step_width_rad(p, beta, -1.0, 0.0, step);
        assert!((first - highland_theta0_rad(p, beta, -1.0, step * 36.08, 36.08)).abs() < 1e-12);
    }

    #[test]
    fn deflections_are_bounded_and_shrink_with_the_step() {
        let d = [0.0, 0.0, 1.0];
        let mut rng = SplitMix64::new(3);
        for width in [1e-3, 0.02, 0.3] {
            let cap = max_deflection_rad(width);
            for _ in 0..10_000 {
                let u = [rng.uniform(), rng.uniform(), rng.uniform()];
                let out = deflect_axis(d, width, u);
                let angle = dot(out, d).clamp(-1.0, 1.0).acos();
                assert!(angle <= cap + 1e-12, "{angle} > {cap}");
            }
        }
        // The highest u[1] is still finite and at the cap of its f.
        let (a, _) = sample_deflection(0.1, [0.0, 1.0, 0.0]);
        assert!((a - max_deflection_rad(0.1)).abs() < 1e-9, "{a}");
        assert_eq!(sample_deflection(0.0, [0.5, 0.5, 0.5]), (0.0, 0.0));
        // Widths of a walk: halving every step halves the variance per step (sqrt 2 in width).
        let seg = |len: f64, t0: f64, t1: f64| TrackSegment {
            start_cm: [0.0; 3],
            direction: d,
            length_cm: len,
            medium: 0,
            beta_start: crate::Particle::ELECTRON.beta_at(t0),
            beta_end: crate::Particle::ELECTRON.beta_at(t1),
            kinetic_energy_start_mev: t0,
            kinetic_energy_end_mev: t1,
            time_start_ns: 0.0,
        };
        let mut coarse = Vec::new();
        let mut fine = Vec::new();
        let x0 = |_: usize| Some(36.08);
        track_widths(
            &[seg(0.02, 1.0, 0.99), seg(0.02, 0.99, 0.98)],
            -1.0,
            x0,
            &mut coarse,
        );
        let halves = [
            seg(0.01, 1.0, 0.995),
            seg(0.01, 0.995, 0.99),
            seg(0.01, 0.99, 0.985),
            seg(0.01, 0.985, 0.98),
        ];
        track_widths(&halves, -1.0, x0, &mut fine);
        let var = |v: &[f64]| v.iter().map(|w| w * w).sum::<f64>();
        assert!((var(&fine) / var(&coarse) - 1.0).abs() < 0.02);
        assert!(fine[1] < 0.8 * coarse[0]);
        // Unknown media and straight tracks (no kinetic energies) get no width.
        let mut out = Vec::new();
        track_widths(&[seg(0.02, 1.0, 0.99)], -1.0, |_| None, &mut out);
        assert_eq!(out, vec![0.0]);
        assert!(momentum_mev(0.0, 0.5).is_none());
    }
}
