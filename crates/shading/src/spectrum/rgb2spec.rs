//! RGB -> spectrum upsampling by Jakob & Hanika, "A Low-Dimensional Function Space for Efficient
//! Spectral Upsampling" (Eurographics 2019): a reflectance is `s(c0 l^2 + c1 l + c2)` with the sigmoid
//! `s(x) = 1/2 + x / (2 sqrt(1 + x^2))`, its three coefficients fitted so that the spectrum, lit by D65
//! and seen through the CIE 1931 observer, has the RGB's colour, the error measured in CIELAB.
//!
//! Constants are fitted exactly (Gauss-Newton, continued from grey to the target, results cached); image
//! textures use a coarse precomputed table ([`SigmoidTable`]) interpolated trilinearly, which is built
//! once, on first use, in a fraction of a second.

use super::cie::{cie_xyz, CIE_LAMBDA_MAX, CIE_LAMBDA_MIN, CIE_SAMPLES, CIE_Y_INTEGRAL};
use super::color::srgb;
use super::illuminant::d65;
use std::collections::HashMap;
use std::sync::{OnceLock, RwLock};

/// The sigmoid of Jakob & Hanika, with its limits at +-infinity.
#[inline]
pub fn sigmoid(x: f32) -> f32 {
    if x.is_infinite() {
        return if x > 0.0 { 1.0 } else { 0.0 };
    }
    0.5 + x / (2.0 * (1.0 + x * x).sqrt())
}

/// A sigmoid-polynomial spectrum: `s(c0 l^2 + c1 l + c2)`, l in nm; values in [0, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SigmoidPolynomial {
    /// Coefficients (c0, c1, c2) of the polynomial in nm.
    pub c: [f32; 3],
}

impl SigmoidPolynomial {
    /// The spectrum that is zero everywhere.
    pub const BLACK: SigmoidPolynomial = SigmoidPolynomial {
        c: [0.0, 0.0, f32::NEG_INFINITY],
    };

    /// Value at `lambda_nm`.
    #[inline]
    pub fn eval(&self, lambda_nm: f32) -> f32 {
        let [a, b, c] = self.c;
        sigmoid((a * lambda_nm + b) * lambda_nm + c)
    }

    /// Largest value over 360-830 nm (at an end or at the vertex of the polynomial).
    pub fn max_value(&self) -> f32 {
        let mut m = self.eval(CIE_LAMBDA_MIN).max(self.eval(CIE_LAMBDA_MAX));
        let [a, b, _] = self.c;
        if a != 0.0 {
            let l = -b / (2.0 * a);
            if (CIE_LAMBDA_MIN..=CIE_LAMBDA_MAX).contains(&l) {
                m = m.max(self.eval(l));
            }
        }
        m
    }
}

const SPAN: f64 = (CIE_LAMBDA_MAX - CIE_LAMBDA_MIN) as f64;

/// Per-wavelength weights mapping a reflectance to XYZ under D65 (Y of a white reflector = 1).
struct FitWeights {
    t: Vec<f64>,
    w: Vec<[f64; 3]>,
    white: [f64; 3],
}

fn fit_weights() -> &'static FitWeights {
    static W: OnceLock<FitWeights> = OnceLock::new();
    W.get_or_init(|| {
        let mut t = Vec::with_capacity(CIE_SAMPLES);
        let mut w = Vec::with_capacity(CIE_SAMPLES);
        for i in 0..CIE_SAMPLES {
            let l = CIE_LAMBDA_MIN + i as f32;
            let c = cie_xyz(l);
            let e = d65(l) as f64 / CIE_Y_INTEGRAL as f64;
            t.push((l - CIE_LAMBDA_MIN) as f64 / SPAN);
            w.push([c[0] as f64 * e, c[1] as f64 * e, c[2] as f64 * e]);
        }
        FitWeights {
            t,
            w,
            white: srgb().white,
        }
    })
}

fn lab(xyz: [f64; 3], white: &[f64; 3]) -> [f64; 3] {
    let f = |t: f64| {
        const D: f64 = 6.0 / 29.0;
        if t > D * D * D {
            t.cbrt()
        } else {
            t / (3.0 * D * D) + 4.0 / 29.0
        }
    };
    let (fx, fy, fz) = (
        f(xyz[0] / white[0]),
        f(xyz[1] / white[1]),
        f(xyz[2] / white[2]),
    );
    [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
}

fn sigmoid64(x: f64) -> f64 {
    0.5 + x / (2.0 * (1.0 + x * x).sqrt())
}

/// XYZ under D65 of the sigmoid polynomial with normalised coefficients (polynomial in t in [0, 1]).
fn xyz_of(cn: &[f64; 3], fw: &FitWeights) -> [f64; 3] {
    let mut xyz = [0.0; 3];
    for (t, w) in fw.t.iter().zip(&fw.w) {
        let s = sigmoid64((cn[0] * t + cn[1]) * t + cn[2]);
        for k in 0..3 {
            xyz[k] += s * w[k];
        }
    }
    xyz
}

fn residual(cn: &[f64; 3], target_lab: &[f64; 3], fw: &FitWeights) -> [f64; 3] {
    let l = lab(xyz_of(cn, fw), &fw.white);
    [
        l[0] - target_lab[0],
        l[1] - target_lab[1],
        l[2] - target_lab[2],
    ]
}

fn norm(r: &[f64; 3]) -> f64 {
    (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt()
}

fn solve3(j: &[[f64; 3]; 3], r: &[f64; 3]) -> Option<[f64; 3]> {
    let inv = super::color::mat_inverse(j)?;
    Some(super::color::mat_vec(&inv, *r))
}

/// Gauss-Newton in CIELAB from `cn`; returns the final residual norm.
fn gauss_newton(cn: &mut [f64; 3], target_lab: &[f64; 3], fw: &FitWeights, iters: usize) -> f64 {
    let mut r = residual(cn, target_lab, fw);
    let mut err = norm(&r);
    for _ in 0..iters {
        if err < 1e-6 {
            break;
        }
        let mut j = [[0.0; 3]; 3];
        for k in 0..3 {
            let h = 1e-5 * cn[k].abs().max(1.0);
            let (mut a, mut b) = (*cn, *cn);
            a[k] += h;
            b[k] -= h;
            let (ra, rb) = (residual(&a, target_lab, fw), residual(&b, target_lab, fw));
            for i in 0..3 {
                j[i][k] = (ra[i] - rb[i]) / (2.0 * h);
            }
        }
        let Some(d) = solve3(&j, &r) else { break };
        // Damped step: halve until the residual decreases.
        let mut step = 1.0;
        let mut improved = false;
        for _ in 0..12 {
            let c = [
                cn[0] - step * d[0],
                cn[1] - step * d[1],
                cn[2] - step * d[2],
            ];
            if c.iter().all(|v| v.is_finite()) {
                let rc = residual(&c, target_lab, fw);
                let e = norm(&rc);
                if e < err {
                    *cn = c;
                    r = rc;
                    err = e;
                    improved = true;
                    break;
                }
            }
            step *= 0.5;
        }
        if !improved {
            break;
        }
    }
    err
}

fn target_lab(rgb: [f64; 3], fw: &FitWeights) -> [f64; 3] {
    let xyz = super::color::mat_vec(&srgb().rgb_to_xyz, rgb);
    lab(xyz, &fw.white)
}

/// Fits normalised coefficients for `rgb` starting from `start` (continuing from grey if needed).
fn fit_normalised(rgb: [f64; 3], start: Option<[f64; 3]>) -> [f64; 3] {
    let fw = fit_weights();
    let goal = target_lab(rgb, fw);
    if let Some(s) = start {
        let mut c = s;
        if gauss_newton(&mut c, &goal, fw, 30) < 1e-3 {
            return c;
        }
    }
    // Continuation from grey (c = 0 is exactly RGB 0.5) towards the target.
    let mut c = [0.0f64; 3];
    let mut t = 0.0f64;
    let mut step = 1.0f64;
    while t < 1.0 {
        let tn = (t + step).min(1.0);
        let mid = [0, 1, 2].map(|k| 0.5 + tn * (rgb[k] - 0.5));
        let g = target_lab(mid, fw);
        let mut cn = c;
        let e = gauss_newton(&mut cn, &g, fw, 30);
        if e < 1e-3 || step < 1.0 / 512.0 {
            c = cn;
            t = tn;
            step = (step * 2.0).min(1.0);
        } else {
            step *= 0.5;
        }
    }
    gauss_newton(&mut c, &goal, fw, 50);
    c
}

fn to_nm(cn: [f64; 3]) -> [f32; 3] {
    let (a, s) = (CIE_LAMBDA_MIN as f64, SPAN);
    let [ca, cb, cc] = cn;
    [
        (ca / (s * s)) as f32,
        (cb / s - 2.0 * ca * a / (s * s)) as f32,
        (ca * a * a / (s * s) - cb * a / s + cc) as f32,
    ]
}

/// The exact fit for a reflectance `rgb` (components clamped to [0, 1]); grey is handled in closed form.
pub fn fit_rgb(rgb: [f32; 3]) -> SigmoidPolynomial {
    let rgb = rgb.map(|v| {
        if v.is_finite() {
            v.clamp(0.0, 1.0)
        } else {
            0.0
        }
    });
    if rgb[0] == rgb[1] && rgb[1] == rgb[2] {
        let v = rgb[0];
        let c2 = if v <= 0.0 {
            f32::NEG_INFINITY
        } else if v >= 1.0 {
            f32::INFINITY
        } else {
            (v - 0.5) / (v * (1.0 - v)).sqrt()
        };
        return SigmoidPolynomial { c: [0.0, 0.0, c2] };
    }
    let cn = fit_normalised(rgb.map(|v| v as f64), None);
    SigmoidPolynomial { c: to_nm(cn) }
}

/// [`fit_rgb`] through a process-wide cache (scene constants are fitted once).
pub fn fit_rgb_cached(rgb: [f32; 3]) -> SigmoidPolynomial {
    static CACHE: OnceLock<RwLock<HashMap<[u32; 3], SigmoidPolynomial>>> = OnceLock::new();
    let key = rgb.map(f32::to_bits);
    let cache = CACHE.get_or_init(|| RwLock::new(HashMap::new()));
    if let Some(s) = cache.read().ok().and_then(|m| m.get(&key).copied()) {
        return s;
    }
    let s = fit_rgb(rgb);
    if let Ok(mut m) = cache.write() {
        m.insert(key, s);
    }
    s
}

/// Resolution of [`SigmoidTable`] along each axis.
pub const TABLE_RES: usize = 16;

/// A coarse table of fitted coefficients in pbrt-v4's layout: for the largest component's index, its
/// value z (on a smoothstep-squared grid that is denser near 0 and 1) and the other two components
/// divided by z.
pub struct SigmoidTable {
    z_grid: [f32; TABLE_RES],
    /// [largest][z][x][y] -> normalised-then-nm coefficients.
    coeffs: Vec<[f32; 3]>,
}

fn smoothstep(x: f64) -> f64 {
    x * x * (3.0 - 2.0 * x)
}

impl SigmoidTable {
    /// The table (built on first use).
    pub fn get() -> &'static SigmoidTable {
        static T: OnceLock<SigmoidTable> = OnceLock::new();
        T.get_or_init(SigmoidTable::build)
    }

    fn index(l: usize, zi: usize, xi: usize, yi: usize) -> usize {
        ((l * TABLE_RES + zi) * TABLE_RES + xi) * TABLE_RES + yi
    }

    fn build() -> SigmoidTable {
        let n = TABLE_RES;
        let z_grid: [f32; TABLE_RES] =
            std::array::from_fn(|k| smoothstep(smoothstep(k as f64 / (n - 1) as f64)) as f32);
        // One thread per largest component: the three slices are independent.
        let slices: Vec<Vec<[f32; 3]>> = std::thread::scope(|scope| {
            let handles: Vec<_> = (0..3)
                .map(|l| scope.spawn(move || Self::build_slice(l, &z_grid)))
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().unwrap_or_else(|_| vec![[0.0; 3]; n * n * n]))
                .collect()
        });
        SigmoidTable {
            z_grid,
            coeffs: slices.concat(),
        }
    }

    /// Fits the slice whose largest component is `l`, laid out [z][x][y].
    fn build_slice(l: usize, z_grid: &[f32; TABLE_RES]) -> Vec<[f32; 3]> {
        let n = TABLE_RES;
        let mut coeffs = vec![[0.0f32; 3]; n * n * n];
        let at = |zi: usize, xi: usize, yi: usize| (zi * n + xi) * n + yi;
        let start_z = n / 5;
        for xi in 0..n {
            for yi in 0..n {
                let x = xi as f64 / (n - 1) as f64;
                let y = yi as f64 / (n - 1) as f64;
                let rgb_at = |zi: usize| {
                    let z = (z_grid[zi] as f64).max(1e-3);
                    let mut rgb = [0.0; 3];
                    rgb[l] = z;
                    rgb[(l + 1) % 3] = x * z;
                    rgb[(l + 2) % 3] = y * z;
                    rgb
                };
                // Walk up and down in z from a middle value, each fit starting from its neighbour.
                let mid = fit_normalised(rgb_at(start_z), None);
                coeffs[at(start_z, xi, yi)] = to_nm(mid);
                let mut c = mid;
                for zi in start_z + 1..n {
                    c = fit_normalised(rgb_at(zi), Some(c));
                    coeffs[at(zi, xi, yi)] = to_nm(c);
                }
                let mut c = mid;
                for zi in (0..start_z).rev() {
                    c = fit_normalised(rgb_at(zi), Some(c));
                    coeffs[at(zi, xi, yi)] = to_nm(c);
                }
            }
        }
        coeffs
    }

    /// Interpolated coefficients for a reflectance `rgb` (clamped to [0, 1]).
    pub fn lookup(&self, rgb: [f32; 3]) -> SigmoidPolynomial {
        let rgb = rgb.map(|v| {
            if v.is_finite() {
                v.clamp(0.0, 1.0)
            } else {
                0.0
            }
        });
        if rgb[0] == rgb[1] && rgb[1] == rgb[2] {
            return fit_rgb(rgb);
        }
        let l = if rgb[0] > rgb[1] {
            if rgb[0] > rgb[2] {
                0
            } else {
                2
            }
        } else if rgb[1] > rgb[2] {
            1
        } else {
            2
        };
        let z = rgb[l];
        let n = TABLE_RES;
        let scale = (n - 1) as f32 / z;
        let x = (rgb[(l + 1) % 3] * scale).clamp(0.0, (n - 1) as f32);
        let y = (rgb[(l + 2) % 3] * scale).clamp(0.0, (n - 1) as f32);
        let xi = (x as usize).min(n - 2);
        let yi = (y as usize).min(n - 2);
        let zi = match self.z_grid.iter().position(|&g| g > z) {
            Some(0) => 0,
            Some(p) => (p - 1).min(n - 2),
            None => n - 2,
        };
        let (dx, dy) = (x - xi as f32, y - yi as f32);
        let dz = ((z - self.z_grid[zi]) / (self.z_grid[zi + 1] - self.z_grid[zi])).clamp(0.0, 1.0);
        let mut c = [0.0f32; 3];
        for (k, ck) in c.iter_mut().enumerate() {
            let g = |a: usize, b: usize, cc: usize| self.coeffs[Self::index(l, a, b, cc)][k];
            let lerp = |t: f32, a: f32, b: f32| a + t * (b - a);
            *ck = lerp(
                dz,
                lerp(
                    dy,
                    lerp(dx, g(zi, xi, yi), g(zi, xi + 1, yi)),
                    lerp(dx, g(zi, xi, yi + 1), g(zi, xi + 1, yi + 1)),
                ),
                lerp(
                    dy,
                    lerp(dx, g(zi + 1, xi, yi), g(zi + 1, xi + 1, yi)),
                    lerp(dx, g(zi + 1, xi, yi + 1), g(zi + 1, xi + 1, yi + 1)),
                ),
            );
        }
        SigmoidPolynomial { c }
    }
}

/// The linear sRGB of a reflectance spectrum lit by D65 (for round-trip checks), summed at 1 nm.
pub fn reflectance_to_rgb(f: impl Fn(f32) -> f32) -> [f32; 3] {
    let fw = fit_weights();
    let mut xyz = [0.0f64; 3];
    for (i, w) in fw.w.iter().enumerate() {
        let s = f(CIE_LAMBDA_MIN + i as f32) as f64;
        for k in 0..3 {
            xyz[k] += s * w[k];
        }
    }
    super::color::mat_vec(&srgb().xyz_to_rgb, xyz).map(|v| v as f32)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn max_err(a: [f32; 3], b: [f32; 3]) -> f32 {
        (0..3).map(|k| (a[k] - b[k]).abs()).fold(0.0, f32::max)
    }

    #[test]
    fn fitted_albedos_reproduce_their_rgb() {
        for rgb in [
            [0.63, 0.065, 0.05],
            [0.14, 0.45, 0.091],
            [0.725, 0.71, 0.68],
            [1.0, 0.378_676, 0.013_473],
            [0.1, 0.2, 0.9],
            [0.5, 0.5, 0.5],
            [0.02, 0.9, 0.3],
        ] {
            let s = fit_rgb(rgb);
            let back = reflectance_to_rgb(|l| s.eval(l));
            assert!(max_err(back, rgb) < 1e-3, "{rgb:?} -> {back:?}");
            assert!(s.max_value() <= 1.0);
        }
    }

    #[test]
    fn grey_and_black_are_closed_form() {
        assert_eq!(fit_rgb([0.0; 3]).eval(500.0), 0.0);
        assert_eq!(fit_rgb([1.0; 3]).eval(500.0), 1.0);
        assert!((fit_rgb([0.3; 3]).eval(700.0) - 0.3).abs() < 1e-6);
        assert_eq!(SigmoidPolynomial::BLACK.eval(400.0), 0.0);
    }

    #[test]
    fn cache_returns_the_fit() {
        let a = fit_rgb_cached([0.2, 0.4, 0.6]);
        assert_eq!(a, fit_rgb([0.2, 0.4, 0.6]));
        assert_eq!(a, fit_rgb_cached([0.2, 0.4, 0.6]));
    }
}
