//! Compares two EXR images by the mean relative error of block means (the references' metric).
//!
//! `cargo run --release -p cherenkov-film --example compare -- ours.exr reference.exr [block] [X0 Y0]`
//!
//! A test image k times the reference's width and height is averaged over k x k pixels first. With
//! X0 Y0, the reference's region of A's size at that offset is compared (a crop render against a
//! full-frame reference).

use cherenkov_film::{compare, read_exr};
use std::path::Path;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 3 {
        eprintln!("usage: compare A.exr B.exr [block]");
        std::process::exit(2);
    }
    let block: u32 = args.get(3).and_then(|b| b.parse().ok()).unwrap_or(16);
    let (mut a, mut b) = match (read_exr(Path::new(&args[1])), read_exr(Path::new(&args[2]))) {
        (Ok(a), Ok(b)) => (a, b),
        (Err(e), _) | (_, Err(e)) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    // A test image an integer multiple of the reference's size is averaged down to it (a 512x512
    // render against a 256x256 reference).
    if a.width > b.width && a.width % b.width == 0 && a.height == a.width / b.width * b.height {
        let k = a.width / b.width;
        let mut small = cherenkov_film::Image::new(b.width, b.height);
        for y in 0..b.height {
            for x in 0..b.width {
                let mut sum = [0.0f64; 3];
                for dy in 0..k {
                    for dx in 0..k {
                        let p = a.pixels[((y * k + dy) * a.width + x * k + dx) as usize];
                        for c in 0..3 {
                            sum[c] += p[c] as f64;
                        }
                    }
                }
                let n = (k * k) as f64;
                small.pixels[(y * b.width + x) as usize] = sum.map(|v| (v / n) as f32);
            }
        }
        a = small;
    }
    if let (Some(x0), Some(y0)) = (
        args.get(4).and_then(|v| v.parse::<u32>().ok()),
        args.get(5).and_then(|v| v.parse::<u32>().ok()),
    ) {
        let mut crop = cherenkov_film::Image::new(a.width, a.height);
        for y in 0..a.height {
            for x in 0..a.width {
                if let Some(p) = b.get(x0 + x, y0 + y) {
                    crop.pixels[(y * a.width + x) as usize] = p;
                }
            }
        }
        b = crop;
    }
    if std::env::var_os("COMPARE_BLOCKS").is_some() {
        // Per-block luminance ratio a/b, one row of blocks per line.
        let lum = |p: [f32; 3]| 0.2126 * p[0] as f64 + 0.7152 * p[1] as f64 + 0.0722 * p[2] as f64;
        for by in 0..a.height / block {
            let mut row = String::new();
            for bx in 0..a.width / block {
                let (mut sa, mut sb) = (0.0, 0.0);
                for y in by * block..(by + 1) * block {
                    for x in bx * block..(bx + 1) * block {
                        sa += lum(a.pixels[(y * a.width + x) as usize]);
                        sb += lum(b.pixels[(y * b.width + x) as usize]);
                    }
                }
                row.push_str(&format!(" {:6.3}", sa / sb.max(1e-30)));
            }
            println!("{row}");
        }
    }
    let e = compare::block_mean_rel_error(&a, &b, block);
    let l = compare::luminance_block_error(&a, &b, block);
    println!("{} vs {} (blocks {block}x{block}):", args[1], args[2]);
    println!("  luminance: mean rel. error {:.3} %", l * 100.0);
    println!("  per channel: {e:?}");
}
