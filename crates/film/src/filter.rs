//! Pixel reconstruction filters, applied by importance sampling (pbrt-v4's approach).
//!
//! ```text
//! PixelFilter "gaussian" "float xradius" [ 1.5 ] "float yradius" [ 1.5 ] "float sigma" [ 0.5 ]
//! ```
//!
//! Each camera sample is offset from its pixel centre by a draw from the filter and carries the weight
//! f / pdf; the film divides the weighted radiance sum by the weight sum. All of pbrt's filters are
//! separable, so each axis is sampled on its own. Box and triangle are sampled exactly (weight 1). The
//! others draw from a fine piecewise-constant table of |f| and weight by the exact f at the drawn point,
//! so the estimate is unbiased for the true filter; weights are near 1 for the Gaussian and carry the
//! sign of the negative lobes for Mitchell and sinc. Weights are normalised by the integral of |f| so
//! that they are O(1).
//!
//! Definitions (pbrt-v3 `filters/*.cpp`, pbrt-v4 `filters.h`), per axis with radius r:
//! - gaussian: exp(-x^2 / (2 sigma^2)) - exp(-r^2 / (2 sigma^2)); pbrt-v3's alpha is 1 / (2 sigma^2)
//! - mitchell: the Mitchell-Netravali cubic of (B, C) evaluated at 2|x| / r
//! - sinc: sinc(x) sinc(x / tau) for |x| <= r (Lanczos window), sinc(x) = sin(pi x) / (pi x)

use cherenkov_core::math::Vec2;
use cherenkov_scene::description::{FilterDesc, FilterKind};

/// One importance-sampled filter offset.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilterSample {
    /// Offset from the pixel centre, in pixels.
    pub offset: Vec2,
    /// f / pdf, normalised by the integral of |f| (1 for box and triangle; signed on negative lobes).
    pub weight: f32,
}

/// Cells per pixel of radius in the tabulated sampling distributions.
const CELLS_PER_PIXEL: f32 = 64.0;

/// A pixel filter ready to sample.
#[derive(Clone, Debug, PartialEq)]
pub struct Filter {
    radius: Vec2,
    kind: Kind,
}

#[derive(Clone, Debug, PartialEq)]
enum Kind {
    Box,
    Triangle,
    Tabulated { x: Tabulated1D, y: Tabulated1D },
}

/// The 1D filter profile of one axis.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Profile {
    Gaussian { inv_two_sigma2: f32, edge: f32 },
    Mitchell { b: f32, c: f32, inv_radius: f32 },
    Sinc { tau: f32 },
}

impl Profile {
    fn eval(&self, x: f32, radius: f32) -> f32 {
        if x.abs() > radius {
            return 0.0;
        }
        match *self {
            Profile::Gaussian {
                inv_two_sigma2,
                edge,
            } => ((-x * x * inv_two_sigma2).exp() - edge).max(0.0),
            Profile::Mitchell { b, c, inv_radius } => mitchell(2.0 * x * inv_radius, b, c),
            Profile::Sinc { tau } => sinc(x) * sinc(x / tau),
        }
    }
}

/// Mitchell-Netravali cubic on [-2, 2].
fn mitchell(x: f32, b: f32, c: f32) -> f32 {
    let x = x.abs();
    let v = if x <= 1.0 {
        (12.0 - 9.0 * b - 6.0 * c) * x * x * x
            + (-18.0 + 12.0 * b + 6.0 * c) * x * x
            + (6.0 - 2.0 * b)
    } else if x <= 2.0 {
        (-b - 6.0 * c) * x * x * x
            + (6.0 * b + 30.0 * c) * x * x
            + (-12.0 * b - 48.0 * c) * x
            + (8.0 * b + 24.0 * c)
    } else {
        0.0
    };
    v * (1.0 / 6.0)
}

/// sin(pi x) / (pi x).
fn sinc(x: f32) -> f32 {
    let px = std::f32::consts::PI * x;
    if px.abs() < 1e-5 {
        1.0 - px * px / 6.0
    } else {
        px.sin() / px
    }
}

/// Piecewise-constant sampling table of |f| over [-r, r], with the exact profile for the weight.
#[derive(Clone, Debug, PartialEq)]
struct Tabulated1D {
    profile: Profile,
    radius: f32,
    /// Cumulative |f| integral at the cell edges, normalised to end at 1 (len = cells + 1).
    cdf: Vec<f32>,
    /// For each of `cells` equal slices of [0, 1), the cell holding the slice's lower end: the search
    /// for a cell starts there and scans forward, O(1) on average.
    guide: Vec<u32>,
    /// Integral of |f| over [-r, r].
    abs_integral: f32,
}

impl Tabulated1D {
    fn new(profile: Profile, radius: f32) -> Tabulated1D {
        let cells = ((CELLS_PER_PIXEL * radius).ceil() as usize).clamp(16, 4096);
        let width = 2.0 * radius / cells as f32;
        // Midpoint rule with a few points per cell: |f| has kinks at the zero crossings.
        const SUB: usize = 8;
        let mut cdf = Vec::with_capacity(cells + 1);
        cdf.push(0.0f64);
        let mut total = 0.0f64;
        for i in 0..cells {
            let x0 = -radius + i as f32 * width;
            let mut s = 0.0f64;
            for k in 0..SUB {
                let x = x0 + (k as f32 + 0.5) * width / SUB as f32;
                s += f64::from(profile.eval(x, radius).abs());
            }
            total += s * f64::from(width) / SUB as f64;
            cdf.push(total);
        }
        let abs_integral = total as f32;
        let cdf: Vec<f32> = cdf
            .iter()
            .map(|&c| if total > 0.0 { (c / total) as f32 } else { 0.0 })
            .collect();
        let guide = (0..cells)
            .map(|k| {
                let u = k as f32 / cells as f32;
                Tabulated1D::find(&cdf, 0, u) as u32
            })
            .collect();
        Tabulated1D {
            profile,
            radius,
            cdf,
            guide,
            abs_integral,
        }
    }

    /// The cell i (from `start` on) with cdf[i] <= u < cdf[i + 1], or the last cell.
    #[inline]
    fn find(cdf: &[f32], start: usize, u: f32) -> usize {
        let last = cdf.len() - 2;
        let mut i = start.min(last);
        while i < last && cdf[i + 1] <= u {
            i += 1;
        }
        i
    }

    /// Offset and weight f(x) / (pdf(x) * integral |f|).
    #[inline]
    fn sample(&self, u: f32) -> (f32, f32) {
        let cells = self.cdf.len() - 1;
        if self.abs_integral <= 0.0 || self.abs_integral.is_nan() {
            return (0.0, 0.0);
        }
        let u = u.clamp(0.0, 1.0 - f32::EPSILON * 0.5);
        let slice = ((u * cells as f32) as usize).min(cells - 1);
        let i = Tabulated1D::find(&self.cdf, self.guide[slice] as usize, u);
        let (c0, c1) = (self.cdf[i], self.cdf[i + 1]);
        let p_cell = c1 - c0;
        let t = if p_cell > 0.0 {
            ((u - c0) / p_cell).clamp(0.0, 1.0)
        } else {
            0.5
        };
        let width = 2.0 * self.radius / cells as f32;
        let x = -self.radius + (i as f32 + t) * width;
        let pdf = p_cell / width; // density of x, integrates to 1
        let f = self.profile.eval(x, self.radius);
        let w = if pdf > 0.0 {
            f / (pdf * self.abs_integral)
        } else {
            0.0
        };
        (x, w)
    }
}

/// Draws from the tent of half-width r exactly (density (r - |x|) / r^2).
#[inline]
fn sample_tent(u: f32, r: f32) -> f32 {
    if u < 0.5 {
        let v = 2.0 * u;
        -r + r * v.sqrt()
    } else {
        let v = 2.0 * u - 1.0;
        r - r * (1.0 - v).max(0.0).sqrt()
    }
}

impl Filter {
    /// Builds the filter a scene asked for. A non-positive or non-finite radius falls back to 0.5
    /// (a box over the pixel); Gaussian uses `sigma` when it is positive, else pbrt-v3's `alpha`.
    pub fn from_desc(desc: &FilterDesc) -> Filter {
        let fix = |r: f32| {
            if r.is_finite() && r > 0.0 {
                r.min(64.0)
            } else {
                0.5
            }
        };
        let radius = Vec2::new(fix(desc.radius[0]), fix(desc.radius[1]));
        let table = |p: Profile| Kind::Tabulated {
            x: Tabulated1D::new(p, radius.x),
            y: Tabulated1D::new(p, radius.y),
        };
        let kind = match desc.kind {
            FilterKind::Box => Kind::Box,
            FilterKind::Triangle => Kind::Triangle,
            FilterKind::Gaussian { sigma, alpha } => {
                let inv_two_sigma2 = if sigma.is_finite() && sigma > 0.0 {
                    1.0 / (2.0 * sigma * sigma)
                } else if alpha.is_finite() && alpha > 0.0 {
                    alpha
                } else {
                    2.0 // pbrt's defaults: sigma 0.5 (v4), alpha 2 (v3)
                };
                Kind::Tabulated {
                    x: Tabulated1D::new(
                        Profile::Gaussian {
                            inv_two_sigma2,
                            edge: (-radius.x * radius.x * inv_two_sigma2).exp(),
                        },
                        radius.x,
                    ),
                    y: Tabulated1D::new(
                        Profile::Gaussian {
                            inv_two_sigma2,
                            edge: (-radius.y * radius.y * inv_two_sigma2).exp(),
                        },
                        radius.y,
                    ),
                }
            }
            FilterKind::Mitchell { b, c } => {
                let (b, c) = if b.is_finite() && c.is_finite() {
                    (b, c)
                } else {
                    (1.0 / 3.0, 1.0 / 3.0)
                };
                Kind::Tabulated {
                    x: Tabulated1D::new(
                        Profile::Mitchell {
                            b,
                            c,
                            inv_radius: 1.0 / radius.x,
                        },
                        radius.x,
                    ),
                    y: Tabulated1D::new(
                        Profile::Mitchell {
                            b,
                            c,
                            inv_radius: 1.0 / radius.y,
                        },
                        radius.y,
                    ),
                }
            }
            FilterKind::Sinc { tau } => {
                let tau = if tau.is_finite() && tau > 0.0 {
                    tau
                } else {
                    3.0
                };
                table(Profile::Sinc { tau })
            }
        };
        Filter { radius, kind }
    }

    /// A box filter of the given radius (0.5 covers exactly one pixel).
    pub fn new_box(radius: f32) -> Filter {
        Filter::from_desc(&FilterDesc {
            kind: FilterKind::Box,
            radius: [radius, radius],
        })
    }

    /// Draws an offset from the pixel centre with density proportional to |f|, for `u` in [0,1)^2.
    #[inline]
    pub fn sample(&self, u: Vec2) -> FilterSample {
        let unit = |v: f32| if v.is_nan() { 0.5 } else { v.clamp(0.0, 1.0) };
        let u = Vec2::new(unit(u.x), unit(u.y));
        match &self.kind {
            Kind::Box => FilterSample {
                offset: Vec2::new(
                    (2.0 * u.x - 1.0) * self.radius.x,
                    (2.0 * u.y - 1.0) * self.radius.y,
                ),
                weight: 1.0,
            },
            Kind::Triangle => FilterSample {
                offset: Vec2::new(
                    sample_tent(u.x, self.radius.x),
                    sample_tent(u.y, self.radius.y),
                ),
                weight: 1.0,
            },
            Kind::Tabulated { x, y } => {
                let (ox, wx) = x.sample(u.x);
                let (oy, wy) = y.sample(u.y);
                FilterSample {
                    offset: Vec2::new(ox, oy),
                    weight: wx * wy,
                }
            }
        }
    }

    /// Half-width of the filter's support in x and y, in pixels.
    pub fn radius(&self) -> Vec2 {
        self.radius
    }

    /// The filter's value at an offset from the pixel centre (unnormalised, pbrt's definition).
    pub fn evaluate(&self, p: Vec2) -> f32 {
        if p.x.abs() > self.radius.x || p.y.abs() > self.radius.y {
            return 0.0;
        }
        match &self.kind {
            Kind::Box => 1.0,
            Kind::Triangle => (self.radius.x - p.x.abs()) * (self.radius.y - p.y.abs()),
            Kind::Tabulated { x, y } => {
                x.profile.eval(p.x, x.radius) * y.profile.eval(p.y, y.radius)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cherenkov_core::rng::Pcg32;

    fn desc(kind: FilterKind, r: f32) -> FilterDesc {
        FilterDesc {
            kind,
            radius: [r, r],
        }
    }

    /// Checks, on a histogram of the x offsets, that the weighted sample density matches the
    /// filter's normalised x marginal: sum of weights per bin / n ~ f_x(bin) / integral f_x.
    fn check_follows_filter(filter: &Filter, tol: f32) {
        let r = filter.radius().x;
        const BINS: usize = 24;
        const N: usize = 200_000;
        let mut rng = Pcg32::new(7, 11);
        let mut hist = [0.0f64; BINS];
        let mut total_w = 0.0f64;
        for _ in 0..N {
            let s = filter.sample(Vec2::new(rng.next_f32(), rng.next_f32()));
            assert!(s.offset.x.abs() <= r && s.offset.y.abs() <= r);
            assert!(s.weight.is_finite());
            let b = (((s.offset.x + r) / (2.0 * r)) * BINS as f32) as usize;
            hist[b.min(BINS - 1)] += f64::from(s.weight);
            total_w += f64::from(s.weight);
        }
        // Expected: the filter's integral over each bin (numerically, y integrated out).
        let mut expect = [0.0f64; BINS];
        let steps = 64;
        for (b, e) in expect.iter_mut().enumerate() {
            for k in 0..steps {
                let x = -r + (b as f32 + (k as f32 + 0.5) / steps as f32) * 2.0 * r / BINS as f32;
                *e += f64::from(filter.evaluate(Vec2::new(x, 0.0)));
            }
        }
        let et: f64 = expect.iter().sum();
        let peak = expect.iter().fold(0.0f64, |m, &e| m.max(e.abs())) / et;
        for b in 0..BINS {
            let got = hist[b] / total_w;
            let want = expect[b] / et;
            assert!(
                (got - want).abs() < f64::from(tol) * peak,
                "bin {b}: got {got:.5}, want {want:.5}"
            );
        }
    }

    #[test]
    fn box_is_uniform() {
        let f = Filter::from_desc(&desc(FilterKind::Box, 0.5));
        assert_eq!(f.sample(Vec2::ZERO).offset, Vec2::splat(-0.5));
        assert_eq!(f.sample(Vec2::splat(0.5)).offset, Vec2::ZERO);
        check_follows_filter(&f, 0.03);
    }

    #[test]
    fn triangle_follows_the_tent() {
        let f = Filter::from_desc(&desc(FilterKind::Triangle, 1.0));
        assert_eq!(f.sample(Vec2::splat(0.5)).offset, Vec2::ZERO);
        assert!((f.sample(Vec2::ZERO).offset.x + 1.0).abs() < 1e-6);
        check_follows_filter(&f, 0.03);
    }

    #[test]
    fn gaussian_follows_the_filter_in_both_parameterisations() {
        let v4 = Filter::from_desc(&desc(
            FilterKind::Gaussian {
                sigma: 0.5,
                alpha: 0.0,
            },
            1.5,
        ));
        check_follows_filter(&v4, 0.03);
        let v3 = Filter::from_desc(&desc(
            FilterKind::Gaussian {
                sigma: 0.0,
                alpha: 2.0,
            },
            1.5,
        ));
        // alpha = 1 / (2 sigma^2): the same filter.
        let p = Vec2::new(0.3, -0.7);
        assert!((v3.evaluate(p) - v4.evaluate(p)).abs() < 1e-6);
        let s = v4.sample(Vec2::new(0.3, 0.6));
        assert!((s.weight - 1.0).abs() < 0.05, "{}", s.weight);
    }

    #[test]
    fn mitchell_has_negative_lobes_and_follows_the_filter() {
        let f = Filter::from_desc(&desc(
            FilterKind::Mitchell {
                b: 1.0 / 3.0,
                c: 1.0 / 3.0,
            },
            2.0,
        ));
        assert!(f.evaluate(Vec2::new(1.5, 0.0)) < 0.0);
        check_follows_filter(&f, 0.03);
        let mut rng = Pcg32::new(1, 2);
        let negative = (0..10_000)
            .filter(|_| f.sample(Vec2::new(rng.next_f32(), rng.next_f32())).weight < 0.0)
            .count();
        assert!(negative > 100);
    }

    #[test]
    fn sinc_follows_the_filter() {
        let f = Filter::from_desc(&desc(FilterKind::Sinc { tau: 3.0 }, 4.0));
        check_follows_filter(&f, 0.04);
    }

    #[test]
    fn bad_parameters_do_not_panic() {
        let f = Filter::from_desc(&desc(FilterKind::Box, f32::NAN));
        assert_eq!(f.radius(), Vec2::splat(0.5));
        let g = Filter::from_desc(&desc(
            FilterKind::Gaussian {
                sigma: -1.0,
                alpha: f32::INFINITY,
            },
            -3.0,
        ));
        for u in [0.0, 0.5, 1.0, f32::NAN] {
            let s = g.sample(Vec2::splat(u));
            assert!(s.offset.is_finite() && s.weight.is_finite());
        }
    }
}
