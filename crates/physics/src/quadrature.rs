//! Composite Gauss-Legendre quadrature, the integrator behind band-integrated yields and ranges.

/// Nodes (positive half) of the 8-point Gauss-Legendre rule on [-1, 1].
const NODES: [f64; 4] = [
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
/// Weights matching [`NODES`].
const WEIGHTS: [f64; 4] = [
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_5,
    0.101_228_536_290_376_3,
];

/// The integral of `f` over [a, b] by the 8-point Gauss-Legendre rule.
pub fn gauss_legendre_8(f: &mut impl FnMut(f64) -> f64, a: f64, b: f64) -> f64 {
    let half = 0.5 * (b - a);
    let mid = 0.5 * (a + b);
    let mut sum = 0.0;
    for (x, w) in NODES.iter().zip(WEIGHTS) {
        sum += w * (f(mid - half * x) + f(mid + half * x));
    }
    sum * half
}

/// The integral of `f` over [a, b] on `panels` equal panels of 8-point Gauss-Legendre.
pub fn composite(mut f: impl FnMut(f64) -> f64, a: f64, b: f64, panels: usize) -> f64 {
    let panels = panels.max(1);
    let h = (b - a) / panels as f64;
    (0..panels)
        .map(|i| gauss_legendre_8(&mut f, a + h * i as f64, a + h * (i + 1) as f64))
        .sum()
}

/// A root of `g` in [a, b] by bisection, given that g(a) and g(b) differ in sign.
pub fn bisect(g: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let ga = g(a);
    for _ in 0..100 {
        let m = 0.5 * (a + b);
        if m == a || m == b {
            break;
        }
        if (g(m) > 0.0) == (ga > 0.0) {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrates_polynomials_exactly_and_smooth_functions_well() {
        let p = composite(|x| 3.0 * x.powi(7) - x * x + 1.0, -1.0, 2.0, 1);
        let exact = 3.0 / 8.0 * (256.0 - 1.0) - (8.0 + 1.0) / 3.0 + 3.0;
        assert!((p - exact).abs() < 1e-11);
        let e = composite(f64::exp, 0.0, 1.0, 4);
        assert!((e - (std::f64::consts::E - 1.0)).abs() < 1e-14);
        let r = bisect(|x| x * x - 2.0, 0.0, 2.0);
        assert!((r - 2f64.sqrt()).abs() < 1e-14);
    }
}
