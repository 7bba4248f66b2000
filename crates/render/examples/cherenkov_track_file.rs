//! Writes scenes/tracks/muon-deltas.csv, the track file that scenes/track-file.pbrt renders: one 1 GeV
//! muon crossing the water tank of the scene (a 6 x 4 x 6 cm box, scene units of 1 cm) and the delta-ray
//! electrons it knocks out, every track walked by the physics crate's random walk (energy loss, Highland
//! scattering). It stands in for the dump of a Geant4 stepping action (docs/track-files.md).
//!
//! `cargo run -p cherenkov-render --example cherenkov_track_file [OUTPUT]`.

use cherenkov_physics::rng::SplitMix64;
use cherenkov_physics::vector::Vec3;
use cherenkov_physics::{
    transport, Material, MediumLookup, Particle, TransportSettings, UniformSource,
};
use cherenkov_render::cherenkov::track_file::{self, FileTrack, TrackFormat};
use std::path::PathBuf;

/// The water tank of the scene: |x| < 3, 0 < y < 4, |z| < 3 (cm); nothing outside.
struct Tank(Material);

const LO: Vec3 = [-3.0, 0.0, -3.0];
const HI: Vec3 = [3.0, 4.0, 3.0];

impl MediumLookup for Tank {
    fn medium_at(&self, p: Vec3) -> Option<usize> {
        (0..3).all(|k| p[k] > LO[k] && p[k] < HI[k]).then_some(0)
    }
    fn distance_to_boundary_cm(&self, p: Vec3, d: Vec3) -> f64 {
        (0..3)
            .flat_map(|k| [(LO[k] - p[k]) / d[k], (HI[k] - p[k]) / d[k]])
            .filter(|&s| s > 0.0)
            .fold(f64::INFINITY, f64::min)
    }
    fn material(&self, _: usize) -> &Material {
        &self.0
    }
}

fn main() {
    let out = std::env::args().nth(1).map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/tracks/muon-deltas.csv"),
        PathBuf::from,
    );
    let tank = Tank(Material::named("water").expect("water is a named material"));
    let mut rng = SplitMix64::new(2026);
    let settings = TransportSettings::random_walk(0.2);
    let mut tracks = Vec::new();
    let walk = |particle: Particle, from: Vec3, dir: Vec3, mev: f64, rng: &mut SplitMix64| {
        let mut segments = Vec::new();
        transport(
            &particle,
            from,
            dir,
            mev,
            &tank,
            &settings,
            rng,
            &mut segments,
        )
        .map(|_| segments)
        .unwrap_or_default()
    };
    // The muon, entering the left wall at mid-height, heading right and slightly towards the camera.
    let muon = walk(
        Particle::MUON,
        [-2.999, 2.5, -0.5],
        [1.0, -0.08, 0.12],
        1000.0,
        &mut rng,
    );
    // Delta rays: 24 electrons of 0.6-3 MeV from points along the muon, forward-peaked.
    let length: f64 = muon.iter().map(|s| s.length_cm).sum();
    let mut deltas = Vec::new();
    for _ in 0..24 {
        let at = rng.uniform() * length;
        let mut left = at;
        let Some(s) = muon.iter().find(|s| {
            let inside = left <= s.length_cm;
            if !inside {
                left -= s.length_cm;
            }
            inside
        }) else {
            continue;
        };
        let from = s.end_cm();
        let from = [0, 1, 2].map(|k| from[k] - s.direction[k] * (s.length_cm - left));
        let mev = 0.6 + 2.4 * rng.uniform();
        // cos theta of a knock-on electron of kinetic energy T from a fast muon: sqrt(T / (T + 2m)).
        let cos = (mev / (mev + 2.0 * Particle::ELECTRON.mass_mev)).sqrt();
        let sin = (1.0 - cos * cos).sqrt();
        let phi = 2.0 * std::f64::consts::PI * rng.uniform();
        let (u, v) = cherenkov_physics::vector::orthonormal_basis(s.direction);
        let dir =
            [0, 1, 2].map(|k| cos * s.direction[k] + sin * (phi.cos() * u[k] + phi.sin() * v[k]));
        deltas.push(walk(Particle::ELECTRON, from, dir, mev, &mut rng));
    }
    tracks.push(FileTrack {
        id: 1,
        particle: Particle::MUON,
        segments: muon,
    });
    for (i, segments) in deltas.into_iter().enumerate() {
        tracks.push(FileTrack {
            id: i as i64 + 2,
            particle: Particle::ELECTRON,
            segments,
        });
    }
    let rows = track_file::rows(&tracks, 1.0).expect("named particles only");
    let mut text = String::from(
        "# A 1 GeV muon crossing the water tank of scenes/track-file.pbrt and its delta rays (cm, MeV, ns),\n\
         # written by cargo run -p cherenkov-render --example cherenkov_track_file.\n",
    );
    text.push_str(&track_file::write(&rows, TrackFormat::Csv));
    if let Some(dir) = out.parent() {
        let _ = std::fs::create_dir_all(dir);
    }
    match std::fs::write(&out, text) {
        Ok(()) => println!(
            "{}: {} tracks, {} rows",
            out.display(),
            tracks.len(),
            rows.len()
        ),
        Err(e) => {
            eprintln!("{}: {e}", out.display());
            std::process::exit(1);
        }
    }
}
