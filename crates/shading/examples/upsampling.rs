//! Prints figures of the RGB -> spectrum upsampling: time of one exact fit, time to build the coarse
//! texture table, and the round-trip errors (RGB -> spectrum -> RGB under D65) of both.
//!
//! `cargo run --release -p cherenkov-shading --example upsampling`

use cherenkov_core::rng::Pcg32;
use cherenkov_core::spectrum::SampledWavelengths;
use cherenkov_shading::spectrum::rgb2spec::{fit_rgb, reflectance_to_rgb, SigmoidTable, TABLE_RES};
use cherenkov_shading::texture::rgb_to_sampled;
use cherenkov_shading::SpectrumUsage;
use std::time::Instant;

fn main() {
    let mut rng = Pcg32::new(1, 1);
    let colours: Vec<[f32; 3]> = (0..500)
        .map(|_| [rng.next_f32(), rng.next_f32(), rng.next_f32()])
        .collect();
    let t = Instant::now();
    let fits: Vec<_> = colours.iter().map(|&c| fit_rgb(c)).collect();
    let per_fit = t.elapsed().as_secs_f64() / colours.len() as f64;
    let t = Instant::now();
    SigmoidTable::get();
    let build = t.elapsed().as_secs_f64();
    let (mut exact_max, mut exact_mean, mut table_max, mut table_mean) =
        (0.0f32, 0.0f64, 0.0f32, 0.0f64);
    for (c, f) in colours.iter().zip(&fits) {
        let e = reflectance_to_rgb(|l| f.eval(l));
        let tb = reflectance_to_rgb(|l| {
            let w = SampledWavelengths {
                lambda: [l; 4],
                pdf: [1.0; 4],
            };
            rgb_to_sampled(*c, &w, SpectrumUsage::Albedo)[0]
        });
        for k in 0..3 {
            exact_max = exact_max.max((e[k] - c[k]).abs());
            exact_mean += (e[k] - c[k]).abs() as f64;
            table_max = table_max.max((tb[k] - c[k]).abs());
            table_mean += (tb[k] - c[k]).abs() as f64;
        }
    }
    let n = (3 * colours.len()) as f64;
    println!(
        "exact fit: {:.3} ms per colour; |rgb error| mean {:.2e} max {:.2e}",
        per_fit * 1e3,
        exact_mean / n,
        exact_max
    );
    println!(
        "table {TABLE_RES}^3 x 3: built in {:.2} s; |rgb error| mean {:.2e} max {:.2e}",
        build,
        table_mean / n,
        table_max
    );
}
