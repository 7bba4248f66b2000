//! The physics crate's numbers over numpy arrays: the kernels behind `cherenkov.physics`
//! (python/cherenkov/physics.py broadcasts and reshapes; each kernel takes 1-D float64 arrays).
//!
//! A particle is a name (`Particle::named`), a medium a name (`Substance::named`) or a constant
//! refractive index, and a band defaults to what `cherenkov spectrum` uses: 300-700 nm cut to the
//! medium's valid range (crates/cli/src/spectrum.rs). Values are computed by the same functions the
//! command calls, so they are its `--json` numbers to the bit. A bad value (NaN, a negative energy, a
//! wavelength <= 0) is a `ValueError` naming its index, never a NaN in the result.

use cherenkov_physics::{
    csda, frank_tamm, Band, Particle, RefractiveIndex, Substance, NAMED_MEDIA, PARTICLE_NAMES,
};
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// A wavelength range (from, to), nm.
type Range = (f64, f64);

/// The band `cherenkov spectrum` uses when none is given, nm.
const DEFAULT_BAND_NM: (f64, f64) = (300.0, 700.0);

/// A medium: its name and index, and its energy-loss data if it is a named one.
struct Medium {
    name: String,
    index: RefractiveIndex,
    full: Option<Substance>,
}

fn particle(name: &str) -> PyResult<Particle> {
    Particle::named(name).ok_or_else(|| {
        PyValueError::new_err(format!(
            "unknown particle '{name}': use one of {}",
            PARTICLE_NAMES.join(", ")
        ))
    })
}

/// A medium by name, or a constant index given as a number (or a string holding one).
fn medium(m: &Bound<'_, PyAny>) -> PyResult<Medium> {
    let constant = |n: f64| {
        if n.is_finite() && n > 0.0 {
            Ok(Medium {
                name: format!("n={n}"),
                index: RefractiveIndex::constant(n),
                full: None,
            })
        } else {
            Err(PyValueError::new_err(format!(
                "a constant refractive index must be a positive number, got {n}"
            )))
        }
    };
    if let Ok(name) = m.extract::<String>() {
        if let Some(s) = Substance::named(&name) {
            return Ok(Medium {
                name: s.name().to_string(),
                index: s.refractive_index.clone(),
                full: Some(s),
            });
        }
        return match name.trim().parse::<f64>() {
            Ok(n) => constant(n),
            Err(_) => Err(PyValueError::new_err(format!(
                "unknown medium '{name}': use one of {}, or a constant refractive index such as 1.33",
                NAMED_MEDIA.join(", ")
            ))),
        };
    }
    let n: f64 = m.extract().map_err(|_| {
        PyValueError::new_err("medium: expected a name such as \"water\" or a refractive index")
    })?;
    constant(n)
}

/// The band: `band` if given (it must lie in the medium's valid range), else 300-700 nm cut to it.
fn band(band: Option<(f64, f64)>, m: &Medium) -> PyResult<Band> {
    let (lo, hi) = m.index.valid_range_nm();
    match band {
        None => {
            let (from, to) = (DEFAULT_BAND_NM.0.max(lo), DEFAULT_BAND_NM.1.min(hi));
            Band::new(from, to).ok_or_else(|| {
                PyValueError::new_err(format!("{} has no valid wavelengths in 300-700 nm", m.name))
            })
        }
        Some((a, b)) => {
            let band = Band::new(a, b).ok_or_else(|| {
                PyValueError::new_err(format!(
                    "band must be (from_nm, to_nm) with 0 < from < to, got ({a}, {b})"
                ))
            })?;
            if !band.within((lo, hi)) {
                return Err(PyValueError::new_err(format!(
                    "band {a}-{b} nm lies outside the valid range of {}'s refractive index ({lo}-{hi} nm)",
                    m.name
                )));
            }
            Ok(band)
        }
    }
}

/// Applies `f` to every value of `values`, after `check` (which says what is wrong with a value).
fn map<'py>(
    py: Python<'py>,
    what: &str,
    values: &PyReadonlyArray1<'_, f64>,
    check: impl Fn(f64) -> Option<&'static str>,
    f: impl Fn(f64) -> f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let a = values.as_array();
    let mut out = Vec::with_capacity(a.len());
    for (i, &v) in a.iter().enumerate() {
        if let Some(why) = check(v) {
            return Err(PyValueError::new_err(format!("{what}[{i}] = {v}: {why}")));
        }
        out.push(f(v));
    }
    Ok(out.into_pyarray(py))
}

fn bad_energy(t: f64) -> Option<&'static str> {
    (!(t.is_finite() && t >= 0.0)).then_some("a kinetic energy must be finite and >= 0 MeV")
}

fn bad_wavelength(w: f64) -> Option<&'static str> {
    (!(w.is_finite() && w > 0.0)).then_some("a wavelength must be finite and > 0 nm")
}

/// beta (v/c) at each kinetic energy (MeV).
#[pyfunction]
fn beta<'py>(
    py: Python<'py>,
    energy_mev: PyReadonlyArray1<'_, f64>,
    particle_name: &str,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let p = particle(particle_name)?;
    map(py, "energy_mev", &energy_mev, bad_energy, |t| p.beta_at(t))
}

/// The Lorentz factor at each kinetic energy (MeV).
#[pyfunction]
fn gamma<'py>(
    py: Python<'py>,
    energy_mev: PyReadonlyArray1<'_, f64>,
    particle_name: &str,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let p = particle(particle_name)?;
    map(py, "energy_mev", &energy_mev, bad_energy, |t| {
        p.at_kinetic_energy(t).map_or(f64::NAN, |k| k.gamma)
    })
}

/// Photons per cm over the band, dispersion integrated (Frank-Tamm), at each kinetic energy.
#[pyfunction]
#[pyo3(signature = (energy_mev, particle_name, medium_spec, band_nm = None))]
fn photons_per_cm<'py>(
    py: Python<'py>,
    energy_mev: PyReadonlyArray1<'_, f64>,
    particle_name: &str,
    medium_spec: &Bound<'_, PyAny>,
    band_nm: Option<(f64, f64)>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let p = particle(particle_name)?;
    let m = medium(medium_spec)?;
    let b = band(band_nm, &m)?;
    map(py, "energy_mev", &energy_mev, bad_energy, |t| {
        frank_tamm::photons_per_cm(p.charge_e, p.beta_at(t), &m.index, b)
    })
}

/// d2N/(dx dlambda), photons per cm per nm, at each (kinetic energy, wavelength) pair.
#[pyfunction]
fn photons_per_cm_per_nm<'py>(
    py: Python<'py>,
    energy_mev: PyReadonlyArray1<'_, f64>,
    wavelength_nm: PyReadonlyArray1<'_, f64>,
    particle_name: &str,
    medium_spec: &Bound<'_, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let p = particle(particle_name)?;
    let m = medium(medium_spec)?;
    pairs(py, &energy_mev, &wavelength_nm, |t, w| {
        frank_tamm::photons_per_cm_per_nm(p.charge_e, p.beta_at(t), &m.index, w)
    })
}

/// The Cherenkov angle in degrees at each (kinetic energy, wavelength) pair; NaN below threshold.
#[pyfunction]
fn angle_deg<'py>(
    py: Python<'py>,
    energy_mev: PyReadonlyArray1<'_, f64>,
    wavelength_nm: PyReadonlyArray1<'_, f64>,
    particle_name: &str,
    medium_spec: &Bound<'_, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let p = particle(particle_name)?;
    let m = medium(medium_spec)?;
    pairs(py, &energy_mev, &wavelength_nm, |t, w| {
        frank_tamm::angle_at_rad(p.beta_at(t), &m.index, w).map_or(f64::NAN, f64::to_degrees)
    })
}

/// `f` over pairs of (energy, wavelength) arrays of one length, each value checked.
fn pairs<'py>(
    py: Python<'py>,
    energy_mev: &PyReadonlyArray1<'_, f64>,
    wavelength_nm: &PyReadonlyArray1<'_, f64>,
    f: impl Fn(f64, f64) -> f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let (e, w) = (energy_mev.as_array(), wavelength_nm.as_array());
    if e.len() != w.len() {
        return Err(PyValueError::new_err(format!(
            "energy_mev has {} values but wavelength_nm has {}",
            e.len(),
            w.len()
        )));
    }
    let mut out = Vec::with_capacity(e.len());
    for (i, (&t, &l)) in e.iter().zip(w.iter()).enumerate() {
        if let Some(why) = bad_energy(t) {
            return Err(PyValueError::new_err(format!(
                "energy_mev[{i}] = {t}: {why}"
            )));
        }
        if let Some(why) = bad_wavelength(l) {
            return Err(PyValueError::new_err(format!(
                "wavelength_nm[{i}] = {l}: {why}"
            )));
        }
        out.push(f(t, l));
    }
    Ok(out.into_pyarray(py))
}

/// The threshold kinetic energy (MeV) for the largest index over the band: the lowest energy at
/// which any light in the band is emitted (infinite where n <= 1), as `cherenkov spectrum` reports it.
#[pyfunction]
#[pyo3(signature = (particle_name, medium_spec, band_nm = None))]
fn threshold_mev(
    particle_name: &str,
    medium_spec: &Bound<'_, PyAny>,
    band_nm: Option<(f64, f64)>,
) -> PyResult<f64> {
    let p = particle(particle_name)?;
    let m = medium(medium_spec)?;
    let b = band(band_nm, &m)?;
    Ok(p.threshold_kinetic_energy_mev(m.index.max_n_in(b.from_nm, b.to_nm)))
}

/// The threshold kinetic energy (MeV) at each wavelength: the energy below which no light of that
/// wavelength is emitted.
#[pyfunction]
fn threshold_mev_at<'py>(
    py: Python<'py>,
    wavelength_nm: PyReadonlyArray1<'_, f64>,
    particle_name: &str,
    medium_spec: &Bound<'_, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let p = particle(particle_name)?;
    let m = medium(medium_spec)?;
    map(py, "wavelength_nm", &wavelength_nm, bad_wavelength, |w| {
        p.threshold_kinetic_energy_mev(m.index.n(w))
    })
}

/// The named medium's energy-loss data, or why a bare index has none.
fn substance(m: &Medium) -> PyResult<&Substance> {
    m.full.as_ref().ok_or_else(|| {
        PyValueError::new_err(format!(
            "{}: the CSDA range needs a named medium with energy-loss data ({}), not a bare index",
            m.name,
            NAMED_MEDIA.join(", ")
        ))
    })
}

/// The CSDA range (cm) at each kinetic energy.
#[pyfunction]
fn csda_range_cm<'py>(
    py: Python<'py>,
    energy_mev: PyReadonlyArray1<'_, f64>,
    particle_name: &str,
    medium_spec: &Bound<'_, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let p = particle(particle_name)?;
    let m = medium(medium_spec)?;
    let s = substance(&m)?;
    map(py, "energy_mev", &energy_mev, bad_energy, |t| {
        csda::range_cm(&s.material, &p, t)
    })
}

/// The photons over the band emitted while slowing from each kinetic energy to threshold.
#[pyfunction]
#[pyo3(signature = (energy_mev, particle_name, medium_spec, band_nm = None))]
fn photons_to_threshold<'py>(
    py: Python<'py>,
    energy_mev: PyReadonlyArray1<'_, f64>,
    particle_name: &str,
    medium_spec: &Bound<'_, PyAny>,
    band_nm: Option<(f64, f64)>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let p = particle(particle_name)?;
    let m = medium(medium_spec)?;
    let s = substance(&m)?;
    let b = band(band_nm, &m)?;
    map(py, "energy_mev", &energy_mev, bad_energy, |t| {
        csda::photons_to_threshold(s, &p, t, b)
    })
}

/// The refractive index at each vacuum wavelength (nm); outside the model's valid range the nearest
/// valid wavelength's.
#[pyfunction]
fn refractive_index<'py>(
    py: Python<'py>,
    medium_spec: &Bound<'_, PyAny>,
    wavelength_nm: PyReadonlyArray1<'_, f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let m = medium(medium_spec)?;
    map(py, "wavelength_nm", &wavelength_nm, bad_wavelength, |w| {
        m.index.n(w)
    })
}

/// The medium's canonical name, its index's valid range (nm) and the band used for it.
#[pyfunction]
#[pyo3(signature = (medium_spec, band_nm = None))]
fn medium_info(
    medium_spec: &Bound<'_, PyAny>,
    band_nm: Option<(f64, f64)>,
) -> PyResult<(String, Range, Range)> {
    let m = medium(medium_spec)?;
    let b = band(band_nm, &m)?;
    Ok((
        m.name.clone(),
        m.index.valid_range_nm(),
        (b.from_nm, b.to_nm),
    ))
}

/// The particle's canonical name, rest energy (MeV) and charge (elementary charges).
#[pyfunction]
fn particle_info(particle_name: &str) -> PyResult<(String, f64, f64)> {
    let p = particle(particle_name)?;
    Ok((p.name().to_string(), p.mass_mev, p.charge_e))
}

/// The named media.
#[pyfunction]
fn media() -> Vec<&'static str> {
    NAMED_MEDIA.to_vec()
}

/// The particle names.
#[pyfunction]
fn particles() -> Vec<&'static str> {
    PARTICLE_NAMES.to_vec()
}

/// Adds the kernels to `m`, each prefixed `physics_`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let functions = [
        wrap_pyfunction!(beta, m)?,
        wrap_pyfunction!(gamma, m)?,
        wrap_pyfunction!(photons_per_cm, m)?,
        wrap_pyfunction!(photons_per_cm_per_nm, m)?,
        wrap_pyfunction!(angle_deg, m)?,
        wrap_pyfunction!(threshold_mev, m)?,
        wrap_pyfunction!(threshold_mev_at, m)?,
        wrap_pyfunction!(csda_range_cm, m)?,
        wrap_pyfunction!(photons_to_threshold, m)?,
        wrap_pyfunction!(refractive_index, m)?,
        wrap_pyfunction!(medium_info, m)?,
        wrap_pyfunction!(particle_info, m)?,
        wrap_pyfunction!(media, m)?,
        wrap_pyfunction!(particles, m)?,
    ];
    for f in functions {
        let name: String = f.getattr("__name__")?.extract()?;
        m.add(format!("physics_{name}").as_str(), f)?;
    }
    Ok(())
}
