//! Compares two EXR images by the mean relative error of block means (the references' metric).
//!
//! `cargo run --release -p cherenkov-film --example compare -- ours.exr reference.exr [block]`

use cherenkov_film::{compare, read_exr};
use std::path::Path;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 3 {
        eprintln!("usage: compare A.exr B.exr [block]");
        std::process::exit(2);
    }
    let block: u32 = args.get(3).and_then(|b| b.parse().ok()).unwrap_or(16);
    let (a, b) = match (read_exr(Path::new(&args[1])), read_exr(Path::new(&args[2]))) {
        (Ok(a), Ok(b)) => (a, b),
        (Err(e), _) | (_, Err(e)) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    let e = compare::block_mean_rel_error(&a, &b, block);
    let l = compare::luminance_block_error(&a, &b, block);
    println!("{} vs {} (blocks {block}x{block}):", args[1], args[2]);
    println!("  luminance: mean rel. error {:.3} %", l * 100.0);
    println!("  per channel: {e:?}");
}
