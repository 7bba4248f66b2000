"""Cherenkov physics over numpy arrays: the physics crate's Frank-Tamm yield, angles, thresholds,
CSDA ranges and refractive indices, the numbers ``cherenkov spectrum --json`` prints.

Energies are kinetic, in MeV; wavelengths are in vacuum, in nm; lengths in cm. A particle is a name
(:data:`PARTICLES`: electron, positron, muon, antimuon, pion, proton, alpha, and aliases such as
``e-`` and ``mu+``); a medium is a name (:data:`MEDIA`: water, heavy-water, glass-BK7, fused-silica,
pmma, air) or a constant refractive index (a number). A band is ``(from_nm, to_nm)``; by default the
command's: 300-700 nm cut to the medium's valid range.

Array arguments broadcast against each other (numpy rules) and the result has their shape; scalars
give a float. A bad value (NaN, a negative energy, a wavelength <= 0) raises ValueError naming its
index in the flattened input::

    from cherenkov import physics
    physics.photons_per_cm(2.0, "electron", "water")          # 368.03 photons/cm, 300-700 nm
    physics.angle_deg([1.0, 2.0], 550.0)                      # degrees, NaN below threshold
    physics.csda_range_cm(np.geomspace(0.5, 10, 50), "e-", "water")
"""

from __future__ import annotations

from typing import Any, Dict, Optional, Tuple

import numpy as np

from . import _cherenkov as _c

__all__ = [
    "MEDIA",
    "PARTICLES",
    "beta",
    "gamma",
    "photons_per_cm",
    "photons_per_cm_per_nm",
    "angle_deg",
    "threshold_mev",
    "csda_range_cm",
    "photons_to_threshold",
    "refractive_index",
    "default_band",
    "spectrum_report",
]

#: The named media.
MEDIA = tuple(_c.physics_media())
#: The particle names.
PARTICLES = tuple(_c.physics_particles())

Band = Optional[Tuple[float, float]]


def _floats(name: str, values: Any) -> np.ndarray:
    try:
        return np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise ValueError(f"{name}: expected numbers, {e}") from None


def _apply(kernel: Any, names: Tuple[str, ...], arrays: Tuple[Any, ...], *rest: Any) -> Any:
    """``kernel`` over the broadcast, flattened ``arrays``, reshaped; a float for scalar input."""
    a = [_floats(n, v) for n, v in zip(names, arrays)]
    try:
        b = np.broadcast_arrays(*a)
    except ValueError:
        shapes = ", ".join(f"{n} {x.shape}" for n, x in zip(names, a))
        raise ValueError(f"shapes do not broadcast: {shapes}") from None
    shape = b[0].shape
    flat = [np.ascontiguousarray(x.ravel()) for x in b]
    out = kernel(*flat, *rest).reshape(shape)
    return float(out) if out.ndim == 0 else out


def _band(band_nm: Band) -> Optional[Tuple[float, float]]:
    if band_nm is None:
        return None
    lo, hi = band_nm
    return (float(lo), float(hi))


def beta(energy_mev: Any, particle: str = "electron") -> Any:
    """v/c at the kinetic energy ``energy_mev``."""
    return _apply(_c.physics_beta, ("energy_mev",), (energy_mev,), particle)


def gamma(energy_mev: Any, particle: str = "electron") -> Any:
    """The Lorentz factor at the kinetic energy ``energy_mev``."""
    return _apply(_c.physics_gamma, ("energy_mev",), (energy_mev,), particle)


def photons_per_cm(
    energy_mev: Any, particle: str = "electron", medium: Any = "water", band_nm: Band = None
) -> Any:
    """dN/dx, photons per cm over the band with the medium's dispersion integrated (Frank-Tamm), at
    kinetic energy ``energy_mev``; 0 below threshold."""
    return _apply(_c.physics_photons_per_cm, ("energy_mev",), (energy_mev,), particle, medium, _band(band_nm))


def photons_per_cm_per_nm(
    energy_mev: Any, wavelength_nm: Any, particle: str = "electron", medium: Any = "water"
) -> Any:
    """The spectrum d2N/(dx dlambda), photons per cm per nm, at each (energy, wavelength)."""
    return _apply(
        _c.physics_photons_per_cm_per_nm,
        ("energy_mev", "wavelength_nm"),
        (energy_mev, wavelength_nm),
        particle,
        medium,
    )


def angle_deg(energy_mev: Any, wavelength_nm: Any, particle: str = "electron", medium: Any = "water") -> Any:
    """The Cherenkov angle in degrees at each (energy, wavelength); NaN below threshold."""
    return _apply(
        _c.physics_angle_deg, ("energy_mev", "wavelength_nm"), (energy_mev, wavelength_nm), particle, medium
    )


def threshold_mev(
    particle: str = "electron", medium: Any = "water", band_nm: Band = None, wavelength_nm: Any = None
) -> Any:
    """The Cherenkov threshold in kinetic energy (MeV); infinite where n <= 1.

    Without ``wavelength_nm``: for the largest index over the band, the lowest energy at which any
    light in the band is emitted (what ``cherenkov spectrum`` reports). With it: the threshold at each
    wavelength."""
    if wavelength_nm is None:
        return _c.physics_threshold_mev(particle, medium, _band(band_nm))
    return _apply(_c.physics_threshold_mev_at, ("wavelength_nm",), (wavelength_nm,), particle, medium)


def csda_range_cm(energy_mev: Any, particle: str = "electron", medium: Any = "water") -> Any:
    """The CSDA range in cm at kinetic energy ``energy_mev`` (a named medium only)."""
    return _apply(_c.physics_csda_range_cm, ("energy_mev",), (energy_mev,), particle, medium)


def photons_to_threshold(
    energy_mev: Any, particle: str = "electron", medium: Any = "water", band_nm: Band = None
) -> Any:
    """The photons over the band emitted while slowing from ``energy_mev`` to threshold (CSDA)."""
    return _apply(
        _c.physics_photons_to_threshold, ("energy_mev",), (energy_mev,), particle, medium, _band(band_nm)
    )


def refractive_index(medium: Any, wavelength_nm: Any) -> Any:
    """The refractive index at each vacuum wavelength (nm); outside the model's valid range, that of
    the nearest valid wavelength."""
    return _apply(lambda w, m: _c.physics_refractive_index(m, w), ("wavelength_nm",), (wavelength_nm,), medium)


def default_band(medium: Any = "water") -> Tuple[float, float]:
    """The band used when none is given: 300-700 nm cut to the medium's valid range."""
    return _c.physics_medium_info(medium, None)[2]


def spectrum_report(
    energy_mev: float,
    particle: str = "electron",
    medium: Any = "water",
    band_nm: Band = None,
    csda: bool = False,
) -> Dict[str, Any]:
    """What ``cherenkov spectrum --particle P --energy E --medium M [--range A:B] [--csda] --json``
    prints, as a dict with the same keys (None where the JSON has null)."""
    name, _, band = _c.physics_medium_info(medium, _band(band_nm))
    pname = _c.physics_particle_info(particle)[0]
    angles = angle_deg(energy_mev, np.array([400.0, 550.0, 700.0]), particle, medium)
    threshold = threshold_mev(particle, medium, band)
    out: Dict[str, Any] = {
        "beta": beta(energy_mev, particle),
        "gamma": gamma(energy_mev, particle),
        "threshold_kinetic_energy_mev": threshold if np.isfinite(threshold) else None,
        "angle_deg": {
            k: (None if np.isnan(a) else float(a)) for k, a in zip(("400", "550", "700"), angles)
        },
        "photons_per_cm": photons_per_cm(energy_mev, particle, medium, band),
        "range_nm": [band[0], band[1]],
        "medium": name,
        "particle": pname,
    }
    if csda:
        out["csda_range_cm"] = csda_range_cm(energy_mev, particle, medium)
        out["photons_to_threshold"] = photons_to_threshold(energy_mev, particle, medium, band)
    return out
