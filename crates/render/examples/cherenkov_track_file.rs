//! Writes scenes/tracks/muon-deltas.csv, the track file that scenes/track-file.pbrt renders: one event,
//! a 1 GeV muon crossing the water tank of the scene (a 6 x 4 x 6 cm box, scene units of 1 cm) and the
//! delta-ray electrons it knocks out. It stands in for the dump of a Geant4 stepping action
//! (docs/track-files.md).
//!
//! The muon is stepped here: delta rays above a cut (the electrons' Cherenkov threshold in water, so
//! every delta ray that can shine is made) come at the mean rate of the knock-on spectrum and with its
//! energies (the physics crate's `delta_ray`), the energy below the cut is lost continuously (the
//! restricted loss), and Highland scattering turns the muon between steps. At each delta ray the muon's
//! energy drops by the delta ray's energy (two rows at the same point), so the muon's energy change is
//! the delta rays' energies plus the continuous loss. The electrons are walked by the physics crate's
//! random walk (energy loss, Highland scattering) to 0.2 MeV.
//!
//! `cargo run -p cherenkov-render --example cherenkov_track_file [OUTPUT]`.

use cherenkov_physics::delta_ray::{restricted_energy_after_mev, DeltaRays};
use cherenkov_physics::rng::SplitMix64;
use cherenkov_physics::scattering::{deflect, highland_theta0_rad};
use cherenkov_physics::vector::{add_scaled, around_axis, normalize, Vec3};
use cherenkov_physics::{
    transport, Band, Material, Particle, RefractiveIndex, SubstanceLookup, TransportSettings,
    UniformSource,
};
use cherenkov_render::cherenkov::track_file::{self, FileTrack, TrackFormat, TrackStep};
use std::path::PathBuf;

/// The water tank of the scene: |x| < 3, 0 < y < 4, |z| < 3 (cm); nothing outside.
struct Tank(Material);

const LO: Vec3 = [-3.0, 0.0, -3.0];
const HI: Vec3 = [3.0, 4.0, 3.0];

impl SubstanceLookup for Tank {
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

/// The longest muon step between deflections, cm.
const MAX_STEP_CM: f64 = 1.0;

/// A delta ray: where, which way, how much kinetic energy (MeV), when (ns).
struct Delta {
    from: Vec3,
    dir: Vec3,
    mev: f64,
    time_ns: f64,
}

/// Steps the muon through the tank from `from` along `dir` at `mev`, making delta rays above `cut`:
/// its rows (event 0, track 1) and the delta rays.
fn muon(
    tank: &Tank,
    from: Vec3,
    dir: Vec3,
    mev: f64,
    cut: f64,
    rng: &mut SplitMix64,
) -> (Vec<TrackStep>, Vec<Delta>) {
    let mu = Particle::MUON;
    let water = &tank.0;
    let (mut p, mut dir, mut t, mut time) = (from, normalize(dir).expect("a direction"), mev, 0.0);
    let row = |p: Vec3, t: f64, time: f64| TrackStep {
        event: 0,
        track: 1,
        particle: mu,
        position: p,
        kinetic_energy_mev: t,
        time_ns: time,
        line: 0,
    };
    let mut rows = vec![row(p, t, time)];
    let mut deltas = Vec::new();
    loop {
        let to_wall = tank.distance_to_boundary_cm(p, dir);
        let rays = DeltaRays::new(water, &mu, t, cut).expect("a muon above the cut");
        // The distance to the next delta ray (memoryless, so drawn afresh after every step).
        let free = -(1.0 - rng.uniform()).ln() / rays.mean_number_per_cm();
        let step = free.min(to_wall).min(MAX_STEP_CM);
        let t_end = restricted_energy_after_mev(water, &mu, t, step, cut);
        let beta = 0.5 * (mu.beta_at(t) + mu.beta_at(t_end));
        time += step / (beta * cherenkov_physics::constants::SPEED_OF_LIGHT_CM_PER_NS);
        p = add_scaled(p, dir, step);
        t = t_end;
        rows.push(row(p, t, time));
        if step == to_wall {
            return (rows, deltas);
        }
        if step == free {
            let rays = DeltaRays::new(water, &mu, t, cut).expect("a muon above the cut");
            let mev = rays.sample_energy_mev(rng);
            let phi = 2.0 * std::f64::consts::PI * rng.uniform();
            deltas.push(Delta {
                from: p,
                dir: around_axis(dir, rays.cos_theta(mev), phi),
                mev,
                time_ns: time,
            });
            t -= mev;
            rows.push(row(p, t, time));
        }
        let k = mu.at_kinetic_energy(t).expect("a muon energy");
        let theta0 = highland_theta0_rad(
            k.momentum_mev,
            k.beta,
            mu.charge_e,
            step,
            water.radiation_length_cm(),
        );
        let (a, b) = (rng.uniform(), rng.uniform());
        dir = deflect(dir, theta0, a, b);
    }
}

fn main() {
    let out = std::env::args().nth(1).map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/tracks/muon-deltas.csv"),
        PathBuf::from,
    );
    let tank = Tank(Material::named("water").expect("water is a named material"));
    let band = Band::VISIBLE;
    let n_max = RefractiveIndex::named("water")
        .expect("water")
        .max_n_in(band.from_nm, band.to_nm);
    let cut = Particle::ELECTRON.threshold_kinetic_energy_mev(n_max);
    let mut rng = SplitMix64::new(2026);
    // The muon, entering the left wall at mid-height, heading right and slightly towards the camera.
    let (mut rows, deltas) = muon(
        &tank,
        [-2.999, 2.5, -0.5],
        [1.0, -0.08, 0.12],
        1000.0,
        cut,
        &mut rng,
    );
    let settings = TransportSettings::random_walk(0.2);
    let mut tracks = Vec::new();
    for (i, d) in deltas.iter().enumerate() {
        let mut segments = Vec::new();
        let walked = transport(
            &Particle::ELECTRON,
            d.from,
            d.dir,
            d.mev,
            &tank,
            &settings,
            &mut rng,
            &mut segments,
        );
        if walked.is_ok() {
            // The walk's clock starts at the delta ray's birth.
            for s in &mut segments {
                s.time_start_ns += d.time_ns;
            }
            tracks.push(FileTrack {
                event: 0,
                id: i as i64 + 2,
                particle: Particle::ELECTRON,
                segments,
            });
        }
    }
    rows.extend(track_file::rows(&tracks, 1.0).expect("named particles only"));
    let (t0, t1) = (
        rows[0].kinetic_energy_mev,
        rows.iter()
            .rfind(|r| r.track == 1)
            .expect("muon rows")
            .kinetic_energy_mev,
    );
    let in_deltas: f64 = deltas.iter().map(|d| d.mev).sum();
    let summary = format!(
        "# The muon loses {:.4} MeV: {in_deltas:.4} MeV in {} delta rays above {cut:.4} MeV and {:.4} MeV \
         continuously.\n",
        t0 - t1,
        deltas.len(),
        t0 - t1 - in_deltas
    );
    let mut text = String::from(
        "# One event: a 1 GeV muon crossing the water tank of scenes/track-file.pbrt and its delta rays\n\
         # (cm, MeV, ns), written by cargo run -p cherenkov-render --example cherenkov_track_file.\n",
    );
    text.push_str(&summary);
    text.push_str(&track_file::write(&rows, TrackFormat::Csv));
    if let Some(dir) = out.parent() {
        let _ = std::fs::create_dir_all(dir);
    }
    match std::fs::write(&out, text) {
        Ok(()) => print!(
            "{}: {} tracks, {} rows\n{summary}",
            out.display(),
            tracks.len() + 1,
            rows.len()
        ),
        Err(e) => {
            eprintln!("{}: {e}", out.display());
            std::process::exit(1);
        }
    }
}
