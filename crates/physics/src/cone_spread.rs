//! The angular spread of Cherenkov emission along the steps of a scattering particle
//! (docs/cherenkov-light.md, "The spread of a step's cone").
//!
//! A random walk ([`crate::transport`]) is a list of straight steps, each with the particle's
//! direction at its middle: the walk deflects the particle from the middle of one step to the middle
//! of the next by Highland's variance increment over that path
//! ([`crate::scattering::highland_theta0_step_rad`]). The real particle scatters continuously, so
//! between two such mid-step directions its direction wanders. In the small-angle (Gaussian)
//! picture of multiple scattering the projected direction angles are Brownian motions in the path
//! length, and given their values at the two mid-points, the direction in between is a Brownian
//! bridge:
//!
//! ```text
//! a(s) = (1 - u) d_k + u d_(k+1) + sqrt(u (1 - u)) width g,    u = (s - s_k) / (s_(k+1) - s_k),
//! ```
//!
//! s_k the mid-points, width^2 the variance increment between them, g a standard normal
//! deviation in the plane across the direction (tangent-plane offsets, then normalised). A photon
//! emitted at s leaves on the cone cos theta = 1/(beta n) around a(s). The bridge is exact for
//! Brownian paths: a walk at any step length plus its bridges has the statistics of the
//! continuous path, so rendering with it does not count the scattering twice (a spread added
//! around each step's direction without the interpolation would), and as the steps shrink both the
//! interpolation and the spread shrink (width^2 is proportional to the step). At a track's ends,
//! where a neighbour is missing, the bridge runs to the step's own direction over a mirrored step.
//!
//! g is truncated at [`TRUNCATION_SIGMAS`] (a share exp(-12.5) = 3.7e-6 cut and the rest
//! renormalised), so [`max_deviation_rad`] bounds the angle between a(s) and the step's direction:
//! a renderer can bound which steps reach a receiver.

use crate::scattering::highland_theta0_step_rad;
use crate::transport::TrackSegment;
use crate::vector::{add, add_scaled, dot, normalize, orthonormal_basis, scale, Vec3};

/// The deviation g stays below this many standard deviations.
pub const TRUNCATION_SIGMAS: f64 = 5.0;

/// A step as the bridge sees it: its direction and length and those of its neighbours on the
/// track, and the widths of the deflections between their mid-points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepBridge {
    /// The step's direction (at its middle), unit.
    pub dir: Vec3,
    /// Its length.
    pub length: f64,
    /// The previous step's direction and length (the step's own, mirrored, at a track's start).
    pub prev: (Vec3, f64),
    /// The next step's direction and length (the step's own at a track's end).
    pub next: (Vec3, f64),
    /// Projected width of the deflection from the previous step's middle to this one's, radians.
    pub width_in: f64,
    /// From this step's middle to the next one's.
    pub width_out: f64,
}

impl StepBridge {
    /// A step without scattering: the axis is its direction everywhere.
    pub fn sharp(dir: Vec3, length: f64) -> StepBridge {
        StepBridge {
            dir,
            length,
            prev: (dir, length),
            next: (dir, length),
            width_in: 0.0,
            width_out: 0.0,
        }
    }

    /// The mean axis, the standard deviation of the bridge and the bridge's fraction u at distance
    /// `t` along the step.
    pub fn mean_at(&self, t: f64) -> (Vec3, f64, f64) {
        let half = 0.5 * self.length;
        let (from, to, u, width) = if t < half {
            let span = 0.5 * (self.prev.1 + self.length);
            let u = ((t + 0.5 * self.prev.1) / span).clamp(0.0, 1.0);
            (self.prev.0, self.dir, u, self.width_in)
        } else {
            let span = 0.5 * (self.length + self.next.1);
            let u = ((t - half) / span).clamp(0.0, 1.0);
            (self.dir, self.next.0, u, self.width_out)
        };
        let mean = add(scale(from, 1.0 - u), scale(to, u));
        let mean = normalize(mean).unwrap_or(self.dir);
        (mean, width * (u * (1.0 - u)).sqrt(), u)
    }

    /// The cone axis at distance `t` along the step for the standard normal deviation `g`.
    pub fn axis_at(&self, t: f64, g: [f64; 2]) -> Vec3 {
        let (mean, sigma, _) = self.mean_at(t);
        if sigma == 0.0 || (g[0] == 0.0 && g[1] == 0.0) {
            return mean;
        }
        // Offsets in a frame fixed to the step's direction (continuous along it).
        let (e1, e2) = orthonormal_basis(self.dir);
        let v = add_scaled(add_scaled(mean, e1, sigma * g[0]), e2, sigma * g[1]);
        normalize(v).unwrap_or(mean)
    }
}

/// A standard normal deviation in the plane, truncated at [`TRUNCATION_SIGMAS`], from two uniform
/// numbers in [0, 1).
pub fn sample_normal2(u: [f64; 2]) -> [f64; 2] {
    let cut = (-0.5 * TRUNCATION_SIGMAS * TRUNCATION_SIGMAS).exp();
    let v = (u[0].clamp(0.0, 1.0) * (1.0 - cut)).min(1.0 - cut);
    let r = (-2.0 * (1.0 - v).ln()).sqrt();
    let phi = 2.0 * std::f64::consts::PI * u[1];
    [r * phi.cos(), r * phi.sin()]
}

/// The largest angle between the axis [`StepBridge::axis_at`] gives (for a truncated g) and the
/// step's direction.
pub fn max_deviation_rad(b: &StepBridge) -> f64 {
    let angle = |a: Vec3| dot(a, b.dir).clamp(-1.0, 1.0).acos();
    let interpolation = angle(b.prev.0).max(angle(b.next.0));
    let bridge = (0.5 * TRUNCATION_SIGMAS * b.width_in.max(b.width_out)).atan();
    (interpolation + bridge).min(std::f64::consts::PI)
}

/// p c in MeV of a particle of kinetic energy `kinetic_mev` moving at `beta` (its mass follows from the
/// two); `None` at rest or for inconsistent values.
pub fn momentum_mev(kinetic_mev: f64, beta: f64) -> Option<f64> {
    if !(kinetic_mev > 0.0 && beta > 0.0 && beta < 1.0) {
        return None;
    }
    let gamma = 1.0 / (1.0 - beta * beta).sqrt();
    let p = kinetic_mev * gamma * beta / (gamma - 1.0);
    (gamma > 1.0 && p.is_finite()).then_some(p)
}

/// The bridges of one track's steps (in order, as transport made them) for a particle of charge
/// `charge_e`, into `out` (cleared first). The width between two mid-points is Highland's
/// increment over the path between them at the thickness crossed before, at the momentum and speed
/// where the walk deflects (the end of the earlier step), as [`crate::transport`] does.
/// `radiation_length_cm(medium)` gives each medium's radiation length; a step in a medium without one
/// (`None`, not positive) or without kinetic energies (straight transport) is sharp, and so are its
/// links to its neighbours.
pub fn track_bridges(
    segments: &[TrackSegment],
    charge_e: f64,
    radiation_length_cm: impl Fn(usize) -> Option<f64>,
    out: &mut Vec<StepBridge>,
) {
    out.clear();
    let x0_of =
        |s: &TrackSegment| radiation_length_cm(s.medium).filter(|x| *x > 0.0 && x.is_finite());
    // Width of the deflection from the middle of `a` to the middle of `b`, `before` X0 crossed up to
    // the middle of `a`.
    let link = |a: &TrackSegment, b: &TrackSegment, before: f64| -> f64 {
        let (Some(xa), Some(xb)) = (x0_of(a), x0_of(b)) else {
            return 0.0;
        };
        let Some(p) = momentum_mev(a.kinetic_energy_end_mev, a.beta_end) else {
            return 0.0;
        };
        let step = 0.5 * a.length_cm / xa + 0.5 * b.length_cm / xb;
        let w = highland_theta0_step_rad(p, a.beta_end, charge_e, before, step);
        if w.is_finite() {
            w
        } else {
            0.0
        }
    };
    let mut before_mid = Vec::with_capacity(segments.len());
    let mut crossed = 0.0;
    for s in segments {
        let x = x0_of(s).map_or(0.0, |x0| s.length_cm / x0);
        before_mid.push(crossed + 0.5 * x);
        crossed += x;
    }
    let links: Vec<f64> = segments
        .windows(2)
        .enumerate()
        .map(|(k, w)| link(&w[0], &w[1], before_mid[k]))
        .collect();
    for (k, s) in segments.iter().enumerate() {
        let mut b = StepBridge::sharp(s.direction, s.length_cm);
        if x0_of(s).is_some() {
            if k > 0 && links[k - 1] > 0.0 {
                b.prev = (segments[k - 1].direction, segments[k - 1].length_cm);
                b.width_in = links[k - 1];
            } else if k + 1 < segments.len() {
                // The track's start: mirror the link to the next step.
                b.width_in = links[k];
            }
            if k + 1 < segments.len() && links[k] > 0.0 {
                b.next = (segments[k + 1].direction, segments[k + 1].length_cm);
                b.width_out = links[k];
            } else if k > 0 {
                b.width_out = links[k - 1];
            }
        }
        out.push(b);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{SplitMix64, UniformSource};

    fn gauss(rng: &mut SplitMix64) -> f64 {
        let (a, b) = (rng.uniform().max(1e-300), rng.uniform());
        (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
    }

    #[test]
    fn bridges_of_mid_step_directions_match_a_continuously_scattered_path() {
        // A projected direction angle as a Brownian path of variance `rate` per unit length over
        // three steps of length 1, sampled finely; the walk keeps its values at the mid-points (as
        // the transport does). At points inside the middle step the path's value minus the
        // interpolation of the mid-point values must be the bridge's N(0, u (1 - u) width^2), and
        // interpolation plus bridge must have the path's own variance there.
        let rate = 0.01;
        let fine = 300;
        let n = 20_000;
        let mut rng = SplitMix64::new(7);
        let probes = [0.1, 0.3, 0.5, 0.7, 0.9];
        let mut resid = [0.0; 5];
        let mut full = [0.0; 5];
        let mut model_full = [0.0; 5];
        for _ in 0..n {
            let mut path = vec![0.0; 3 * fine + 1];
            for i in 1..path.len() {
                path[i] = path[i - 1] + gauss(&mut rng) * (rate / fine as f64).sqrt();
            }
            let at = |s: f64| path[(s * fine as f64).round() as usize];
            let mids = [at(0.5), at(1.5), at(2.5)];
            let step = StepBridge {
                dir: [0.0, 0.0, 1.0],
                length: 1.0,
                prev: ([0.0, 0.0, 1.0], 1.0),
                next: ([0.0, 0.0, 1.0], 1.0),
                width_in: rate.sqrt(),
                width_out: rate.sqrt(),
            };
            for (j, &f) in probes.iter().enumerate() {
                let (_, sigma, u) = step.mean_at(f);
                let (a, b) = if f < 0.5 {
                    (mids[0], mids[1])
                } else {
                    (mids[1], mids[2])
                };
                let interp = (1.0 - u) * a + u * b;
                let r = at(1.0 + f) - interp;
                // At the middle the bridge is pinned: no deviation at all.
                resid[j] += if sigma > 0.0 {
                    r * r / (sigma * sigma)
                } else {
                    1.0 + r.abs()
                } / n as f64;
                full[j] += at(1.0 + f).powi(2) / n as f64;
                model_full[j] += (interp + sigma * gauss(&mut rng)).powi(2) / n as f64;
            }
        }
        for j in 0..probes.len() {
            assert!(
                (resid[j] - 1.0).abs() < 0.03,
                "f {}: {}",
                probes[j],
                resid[j]
            );
            assert!(
                (model_full[j] / full[j] - 1.0).abs() < 0.03,
                "f {}: {} {}",
                probes[j],
                model_full[j],
                full[j]
            );
        }
        // A spread around the step's own direction (no interpolation), as a naive model would add
        // it, overstates the variance in the step's first half.
        let naive = full[0] / (1.5 * rate);
        assert!(naive < 0.95, "{naive}");
    }

    #[test]
    fn axes_are_bounded_and_bridges_follow_the_walk() {
        let d = [0.0, 0.0, 1.0];
        let tilt = normalize([0.2, 0.0, 1.0]).unwrap();
        let b = StepBridge {
            dir: d,
            length: 0.1,
            prev: (tilt, 0.05),
            next: (normalize([-0.1, 0.1, 1.0]).unwrap(), 0.2),
            width_in: 0.05,
            width_out: 0.08,
        };
        let cap = max_deviation_rad(&b);
        let mut rng = SplitMix64::new(3);
        for _ in 0..20_000 {
            let g = sample_normal2([rng.uniform(), rng.uniform()]);
            assert!(g[0].hypot(g[1]) <= TRUNCATION_SIGMAS + 1e-12);
            let a = b.axis_at(rng.uniform() * 0.1, g);
            assert!(dot(a, d).clamp(-1.0, 1.0).acos() <= cap + 1e-12);
        }
        // At the middle the axis is the step's direction; at its start, halfway along the bridge
        // from the previous middle (0.025 back) to this one (0.05 on): u = 1/3.
        assert_eq!(b.axis_at(0.05, [1.0, -2.0]), d);
        let (mean, sigma, u) = b.mean_at(0.0);
        assert!((u - 1.0 / 3.0).abs() < 1e-12);
        assert!((sigma - 0.05 * (2.0f64 / 9.0).sqrt()).abs() < 1e-12);
        assert!(dot(mean, tilt) > dot(d, tilt) - 1e-12 && mean != d);
        assert_eq!(StepBridge::sharp(d, 1.0).axis_at(0.3, [1.0, 1.0]), d);

        // Widths from a walk: halving every step halves each link's variance.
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
        let x0 = |_: usize| Some(36.08);
        let (mut coarse, mut fine) = (Vec::new(), Vec::new());
        let c = [
            seg(0.02, 1.0, 0.99),
            seg(0.02, 0.99, 0.98),
            seg(0.02, 0.98, 0.97),
        ];
        track_bridges(&c, -1.0, x0, &mut coarse);
        let f: Vec<TrackSegment> = (0..6)
            .map(|k| seg(0.01, 1.0 - 0.005 * k as f64, 0.995 - 0.005 * k as f64))
            .collect();
        track_bridges(&f, -1.0, x0, &mut fine);
        let ratio = (fine[3].width_in / coarse[1].width_in).powi(2);
        assert!((ratio - 0.5).abs() < 0.05, "{ratio}");
        assert_eq!(coarse[1].width_out, coarse[2].width_in);
        // The ends mirror their one link; unknown media and straight tracks are sharp.
        assert_eq!(coarse[0].prev.0, d);
        assert_eq!(coarse[0].width_in, coarse[0].width_out);
        let mut out = Vec::new();
        track_bridges(&c, -1.0, |_| None, &mut out);
        assert!(out.iter().all(|b| *b == StepBridge::sharp(d, 0.02)));
        assert!(momentum_mev(0.0, 0.5).is_none());
    }
}
