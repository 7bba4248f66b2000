//! `cherenkov spectrum`: the Cherenkov light of one particle in one medium.
//!
//! ```text
//! cherenkov spectrum --particle electron --energy 2 --medium water [--range 300:700] [--json] [--csda]
//!                    [--plot spectrum.svg | --plot spectrum.png]
//! ```
//!
//! Prints beta, gamma, the threshold kinetic energy (for the largest index in the band, i.e. the lowest
//! energy at which any light in the band is emitted), the Cherenkov angle at 400, 550 and 700 nm, and the
//! photons per cm over the band with dispersion integrated. `--csda` adds the CSDA range and the photons
//! emitted while the particle slows to threshold; `--plot` draws d2N/(dx dlambda) and the angle against
//! wavelength as SVG or PNG (by the file's extension; [`plot`]). A medium is a name (water, heavy-water, glass-BK7, fused-silica, pmma, air) or a number,
//! a constant index. Without `--range` the band is 300-700 nm cut to the model's valid range; an explicit
//! band outside the valid range is refused.

mod plot;

use cherenkov_physics::{
    csda, frank_tamm, Band, Kinematics, Particle, RefractiveIndex, Substance, NAMED_MEDIA,
    PARTICLE_NAMES,
};
use serde_json::{json, Map, Value};
use std::path::PathBuf;
use std::process::ExitCode;

/// Wavelengths (nm) at which the angle is reported.
const ANGLE_WAVELENGTHS_NM: [f64; 3] = [400.0, 550.0, 700.0];
/// The band used when none is given, nm.
const DEFAULT_BAND_NM: (f64, f64) = (300.0, 700.0);
/// Points of the plotted curves.
const PLOT_POINTS: usize = 481;

/// Arguments of `cherenkov spectrum`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Particle: electron, positron, muon, antimuon, pion, proton, alpha, or custom (with --mass, --charge).
    #[arg(long, default_value = "electron")]
    particle: String,
    /// Rest energy of a custom particle, MeV.
    #[arg(long, allow_hyphen_values = true)]
    mass: Option<f64>,
    /// Charge of a custom particle, in elementary charges.
    #[arg(long, allow_hyphen_values = true)]
    charge: Option<f64>,
    /// Kinetic energy, MeV.
    #[arg(long, allow_hyphen_values = true)]
    energy: Option<f64>,
    /// Speed v/c, instead of --energy.
    #[arg(long, allow_hyphen_values = true)]
    beta: Option<f64>,
    /// Medium: water, heavy-water, glass-BK7, fused-silica, pmma, air, or a constant refractive index.
    #[arg(long, default_value = "water", allow_hyphen_values = true)]
    medium: String,
    /// Wavelength band FROM:TO in nm (default 300:700 within the model's valid range).
    #[arg(long, allow_hyphen_values = true)]
    range: Option<String>,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
    /// Also give the CSDA range and the photons emitted while slowing to threshold.
    #[arg(long)]
    csda: bool,
    /// Draw the spectrum and the angle against wavelength into this file: SVG or PNG by its extension.
    #[arg(long)]
    plot: Option<PathBuf>,
}

/// A medium as given on the command line: a named one (with energy-loss data) or a constant index.
struct ChosenMedium {
    name: String,
    index: RefractiveIndex,
    full: Option<Substance>,
}

/// Everything the command prints.
struct Report {
    particle: Particle,
    medium: ChosenMedium,
    kinematics: Kinematics,
    band: Band,
    threshold_kinetic_energy_mev: f64,
    n_max: f64,
    angles_deg: [Option<f64>; 3],
    photons_per_cm: f64,
    csda: Option<(f64, f64)>,
    notes: Vec<String>,
}

/// Runs `cherenkov spectrum`.
pub fn run(args: Args) -> ExitCode {
    match report(&args).and_then(|r| {
        if let Some(path) = &args.plot {
            draw(&r, path)?;
        }
        Ok(r)
    }) {
        Ok(r) => {
            for note in &r.notes {
                eprintln!("note: {note}");
            }
            if args.json {
                println!(
                    "{}",
                    serde_json::to_string_pretty(&to_json(&r)).unwrap_or_default()
                );
            } else {
                print!("{}", to_text(&r));
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("cherenkov spectrum: {e}");
            ExitCode::FAILURE
        }
    }
}

fn choose_particle(args: &Args) -> Result<Particle, String> {
    if args.particle.eq_ignore_ascii_case("custom") {
        let (Some(m), Some(z)) = (args.mass, args.charge) else {
            return Err(
                "--particle custom needs --mass (MeV) and --charge (elementary charges)".into(),
            );
        };
        return Particle::custom(m, z).map_err(|e| e.to_string());
    }
    if args.mass.is_some() || args.charge.is_some() {
        return Err("--mass and --charge apply to --particle custom only".into());
    }
    Particle::named(&args.particle).ok_or_else(|| {
        format!(
            "unknown particle '{}': use one of {}, or custom with --mass and --charge",
            args.particle,
            PARTICLE_NAMES.join(", ")
        )
    })
}

fn choose_medium(name: &str) -> Result<ChosenMedium, String> {
    if let Some(m) = Substance::named(name) {
        return Ok(ChosenMedium {
            name: m.name().to_string(),
            index: m.refractive_index.clone(),
            full: Some(m),
        });
    }
    match name.trim().parse::<f64>() {
        Ok(n) if n.is_finite() && n > 0.0 => Ok(ChosenMedium {
            name: format!("n={n}"),
            index: RefractiveIndex::constant(n),
            full: None,
        }),
        Ok(n) => Err(format!(
            "a constant refractive index must be a positive number, got {n}"
        )),
        Err(_) => Err(format!(
            "unknown medium '{name}': use one of {}, or a constant refractive index such as 1.33",
            NAMED_MEDIA.join(", ")
        )),
    }
}

fn choose_kinematics(args: &Args, particle: &Particle) -> Result<Kinematics, String> {
    match (args.energy, args.beta) {
        (Some(_), Some(_)) => Err("give either --energy or --beta, not both".into()),
        (None, None) => {
            Err("give the kinetic energy with --energy (MeV) or the speed with --beta".into())
        }
        (Some(t), None) => particle.at_kinetic_energy(t).map_err(|e| e.to_string()),
        (None, Some(b)) => particle.at_beta(b).map_err(|e| e.to_string()),
    }
}

fn choose_band(
    range: Option<&str>,
    index: &RefractiveIndex,
    medium: &str,
    notes: &mut Vec<String>,
) -> Result<Band, String> {
    let (lo, hi) = index.valid_range_nm();
    let Some(text) = range else {
        let (from, to) = (DEFAULT_BAND_NM.0.max(lo), DEFAULT_BAND_NM.1.min(hi));
        let band = Band::new(from, to)
            .ok_or_else(|| format!("{medium} has no valid wavelengths in 300-700 nm"))?;
        if (from, to) != DEFAULT_BAND_NM {
            notes.push(format!(
                "band cut to {from}-{to} nm, the valid range of {medium}'s index ({lo}-{hi} nm)"
            ));
        }
        return Ok(band);
    };
    let bad = || format!("--range must be FROM:TO in nm with 0 < FROM < TO, got '{text}'");
    let (a, b) = text.split_once(':').ok_or_else(bad)?;
    let (a, b): (f64, f64) = (
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    );
    let band = Band::new(a, b).ok_or_else(bad)?;
    if !band.within((lo, hi)) {
        return Err(format!("range {a}-{b} nm lies outside the valid range of {medium}'s refractive index ({lo}-{hi} nm)"));
    }
    Ok(band)
}

fn report(args: &Args) -> Result<Report, String> {
    let particle = choose_particle(args)?;
    let medium = choose_medium(&args.medium)?;
    let kinematics = choose_kinematics(args, &particle)?;
    let mut notes = Vec::new();
    let band = choose_band(
        args.range.as_deref(),
        &medium.index,
        &medium.name,
        &mut notes,
    )?;
    let beta = kinematics.beta;
    let (lo, hi) = medium.index.valid_range_nm();
    let angles_deg = ANGLE_WAVELENGTHS_NM.map(|w| {
        if !(lo..=hi).contains(&w) {
            notes.push(format!("{w} nm is outside {}'s valid range: the angle uses n at the nearest valid wavelength", medium.name));
        }
        frank_tamm::angle_at_rad(beta, &medium.index, w).map(f64::to_degrees)
    });
    let n_max = medium.index.max_n_in(band.from_nm, band.to_nm);
    let threshold_kinetic_energy_mev = particle.threshold_kinetic_energy_mev(n_max);
    let photons_per_cm = frank_tamm::photons_per_cm(particle.charge_e, beta, &medium.index, band);
    let csda = if args.csda {
        let Some(full) = &medium.full else {
            return Err(format!(
                "--csda needs a named medium with energy-loss data ({}), not a bare index",
                NAMED_MEDIA.join(", ")
            ));
        };
        let t = kinematics.kinetic_energy_mev;
        Some((
            csda::range_cm(&full.material, &particle, t),
            csda::photons_to_threshold(full, &particle, t, band),
        ))
    } else {
        None
    };
    Ok(Report {
        particle,
        medium,
        kinematics,
        band,
        threshold_kinetic_energy_mev,
        n_max,
        angles_deg,
        photons_per_cm,
        csda,
        notes,
    })
}

fn finite_or_null(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else {
        Value::Null
    }
}

fn to_json(r: &Report) -> Value {
    let mut angles = Map::new();
    for (w, a) in ANGLE_WAVELENGTHS_NM.iter().zip(r.angles_deg) {
        angles.insert(format!("{w}"), a.map_or(Value::Null, |a| json!(a)));
    }
    let mut out = Map::new();
    out.insert("beta".into(), json!(r.kinematics.beta));
    out.insert("gamma".into(), json!(r.kinematics.gamma));
    out.insert(
        "threshold_kinetic_energy_mev".into(),
        finite_or_null(r.threshold_kinetic_energy_mev),
    );
    out.insert("angle_deg".into(), Value::Object(angles));
    out.insert("photons_per_cm".into(), json!(r.photons_per_cm));
    out.insert("range_nm".into(), json!([r.band.from_nm, r.band.to_nm]));
    out.insert("medium".into(), json!(r.medium.name));
    out.insert("particle".into(), json!(r.particle.name()));
    if let Some((range_cm, photons)) = r.csda {
        out.insert("csda_range_cm".into(), json!(range_cm));
        out.insert("photons_to_threshold".into(), json!(photons));
    }
    Value::Object(out)
}

fn to_text(r: &Report) -> String {
    let mut s = String::new();
    let p = &r.particle;
    let (lo, hi) = r.medium.index.valid_range_nm();
    let line = |s: &mut String, k: &str, v: String| s.push_str(&format!("{k:<28}{v}\n"));
    line(
        &mut s,
        "particle",
        format!("{} (m = {} MeV, z = {})", p.name(), p.mass_mev, p.charge_e),
    );
    let valid = if hi.is_finite() {
        format!("index valid {lo}-{hi} nm")
    } else {
        "constant index".to_string()
    };
    line(&mut s, "medium", format!("{} ({valid})", r.medium.name));
    line(
        &mut s,
        "kinetic energy",
        format!("{:.6} MeV", r.kinematics.kinetic_energy_mev),
    );
    line(&mut s, "beta", format!("{:.9}", r.kinematics.beta));
    line(&mut s, "gamma", format!("{:.9}", r.kinematics.gamma));
    let band = format!("{}-{} nm", r.band.from_nm, r.band.to_nm);
    let threshold = if r.threshold_kinetic_energy_mev.is_finite() {
        format!(
            "{:.6} MeV (largest n in {band}: {:.6})",
            r.threshold_kinetic_energy_mev, r.n_max
        )
    } else {
        "none: n <= 1, no light at any energy".to_string()
    };
    line(&mut s, "threshold kinetic energy", threshold);
    for (w, a) in ANGLE_WAVELENGTHS_NM.iter().zip(r.angles_deg) {
        let v = a.map_or("below threshold".to_string(), |a| format!("{a:.4} deg"));
        line(&mut s, &format!("angle at {w} nm"), v);
    }
    line(
        &mut s,
        "photons per cm",
        format!("{:.4} ({band})", r.photons_per_cm),
    );
    if let Some((range_cm, photons)) = r.csda {
        line(&mut s, "csda range", format!("{range_cm:.6} cm"));
        line(
            &mut s,
            "photons to threshold",
            format!("{photons:.3} ({band})"),
        );
    }
    s
}

fn draw(r: &Report, path: &std::path::Path) -> Result<(), String> {
    let (from, to) = (r.band.from_nm, r.band.to_nm);
    let wavelengths: Vec<f64> = (0..PLOT_POINTS)
        .map(|i| from + (to - from) * i as f64 / (PLOT_POINTS - 1) as f64)
        .collect();
    let beta = r.kinematics.beta;
    let z = r.particle.charge_e;
    let photons: Vec<f64> = wavelengths
        .iter()
        .map(|&w| frank_tamm::photons_per_cm_per_nm(z, beta, &r.medium.index, w))
        .collect();
    let angles: Vec<Option<f64>> = wavelengths
        .iter()
        .map(|&w| frank_tamm::angle_at_rad(beta, &r.medium.index, w).map(f64::to_degrees))
        .collect();
    let title = format!(
        "{}, T = {:.4} MeV, β = {:.5}, in {}",
        r.particle.name(),
        r.kinematics.kinetic_energy_mev,
        beta,
        r.medium.name
    );
    plot::write(
        &plot::Curves {
            title: &title,
            wavelengths_nm: &wavelengths,
            photons_per_cm_per_nm: &photons,
            angle_deg: &angles,
        },
        path,
    )
}
