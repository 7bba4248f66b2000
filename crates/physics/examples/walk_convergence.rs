//! The random walk's convergence in its step limits: 2 MeV electrons in water walked to the Cherenkov
//! threshold with the default step limits times 4, 2, 1, 1/2 and 1/4, and for each the steps per track,
//! the rms deflection at threshold and the angular distribution of the photons they emit (relative to the
//! primary's initial direction). The tables of docs/validation.md ("Random-walk convergence") are this
//! program's output.
//!
//! `cargo run --release -p cherenkov-physics --example walk_convergence [-- TRACKS]`

#[path = "../tests/common/walk_angles.rs"]
mod walk_angles;

use walk_angles::{measure, noise_total_variation, total_variation, WalkStats, BINS, BIN_DEG};

fn main() {
    let tracks: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(20_000);
    let rows: Vec<WalkStats> = [4.0, 2.0, 1.0, 0.5, 0.25]
        .iter()
        .enumerate()
        .map(|(i, &k)| measure(2.0, k, tracks, 100 + i as u64))
        .collect();
    println!("2 MeV electrons in water to the Cherenkov threshold, {tracks} tracks per row");
    println!();
    println!("| step limits x | steps per track | rms deflection at threshold (rad) | photons on an undeflected first step | change of the photon angular distribution from the row above (total variation; noise alone) |");
    println!("|---|---|---|---|---|");
    for (i, r) in rows.iter().enumerate() {
        let change = if i == 0 {
            "-".to_string()
        } else {
            format!(
                "{:.2} % ({:.2} %)",
                100.0 * total_variation(&rows[i - 1], r),
                100.0 * noise_total_variation(&rows[i - 1], r)
            )
        };
        println!(
            "| {} | {:.1} | {:.4} | {:.2} % | {change} |",
            r.scale,
            r.steps,
            r.rms_deflection_rad,
            100.0 * r.undeflected
        );
    }
    println!();
    print!("| angle to the initial direction (deg) |");
    for r in &rows {
        print!(" x {} |", r.scale);
    }
    println!();
    print!("|---|");
    for _ in &rows {
        print!("---|");
    }
    println!();
    for b in 0..BINS {
        print!(
            "| {:.0}-{:.0} |",
            b as f64 * BIN_DEG,
            (b + 1) as f64 * BIN_DEG
        );
        for r in &rows {
            print!(" {:.2} % |", 100.0 * r.hist[b]);
        }
        println!();
    }
}
