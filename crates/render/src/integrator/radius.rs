//! SPPM radius schedules.
//!
//! Knaus & Zwicker 2011 ("Progressive photon mapping: a probabilistic approach"): one global radius per
//! iteration, r_i^2 = r_0^2 prod_{k=1..i} (k + alpha) / (k + 1) for 0-based iteration i. It depends on
//! the iteration index only, so every iteration is a pure function of (scene, settings, seed, i) and an
//! image is a plain sum over iterations: split renders add up exactly.

/// Squared radius of 0-based iteration `i` for initial radius `r0` and shrink parameter `alpha`.
pub fn radius_squared(r0: f64, alpha: f64, i: u32) -> f64 {
    let mut r2 = r0 * r0;
    for k in 1..=i as u64 {
        r2 *= (k as f64 + alpha) / (k as f64 + 1.0);
    }
    r2
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schedule_matches_the_recurrence_and_shrinks() {
        let (r0, a) = (0.025, 2.0 / 3.0);
        assert_eq!(radius_squared(r0, a, 0), r0 * r0);
        let mut prev = radius_squared(r0, a, 0);
        for i in 1..200u32 {
            let r2 = radius_squared(r0, a, i);
            let expected = prev * (i as f64 + a) / (i as f64 + 1.0);
            assert!((r2 - expected).abs() <= 1e-15 * expected);
            assert!(r2 < prev);
            prev = r2;
        }
        // Asymptotically r_i^2 ~ i^(alpha - 1): the exponent over a decade.
        let slope = (radius_squared(r0, a, 10_000) / radius_squared(r0, a, 1_000)).log10();
        assert!((slope - (a - 1.0)).abs() < 0.01, "{slope}");
    }

    #[test]
    fn alpha_one_keeps_the_radius() {
        assert!((radius_squared(0.1, 1.0, 500) - 0.01).abs() < 1e-15);
    }
}
