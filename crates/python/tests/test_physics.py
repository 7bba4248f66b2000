"""cherenkov.physics gives the numbers of `cherenkov spectrum --json` (to the bit), over arrays."""

import numpy as np
import pytest

from cherenkov import physics

CASES = [
    # particle, kinetic energy (MeV), medium, band, with --csda
    ("electron", 2.0, "water", None, True),
    ("muon", 1000.0, "glass-BK7", None, True),
    ("proton", 1500.0, "fused-silica", (350.0, 600.0), True),
    ("alpha", 5.0, "water", None, True),          # below threshold: angles are null
    ("positron", 0.5, 1.5, None, False),          # a constant index
    ("e-", 0.9, "heavy-water", (520.0, 900.0), False),
    ("pion", 300.0, "pmma", None, True),          # pmma's index is valid from 420 nm: the band is cut
]


def flags(particle, energy, medium, band, csda):
    f = ["--particle", particle, "--energy", repr(energy), "--medium", str(medium)]
    if band:
        f += ["--range", f"{band[0]!r}:{band[1]!r}"]
    return f + (["--csda"] if csda else [])


@pytest.mark.parametrize("case", CASES, ids=lambda c: f"{c[0]}-{c[1]}-{c[2]}")
def test_the_report_is_the_commands_json(spectrum_json, case):
    particle, energy, medium, band, csda = case
    expected = spectrum_json(*flags(*case))
    assert physics.spectrum_report(energy, particle, medium, band, csda) == expected


@pytest.mark.parametrize("case", CASES, ids=lambda c: f"{c[0]}-{c[1]}-{c[2]}")
def test_each_function_is_the_commands_number(spectrum_json, case):
    particle, energy, medium, band, csda = case
    j = spectrum_json(*flags(*case))
    assert physics.beta(energy, particle) == j["beta"]
    assert physics.gamma(energy, particle) == j["gamma"]
    assert physics.photons_per_cm(energy, particle, medium, band) == j["photons_per_cm"]
    t = physics.threshold_mev(particle, medium, band)
    assert (t if np.isfinite(t) else None) == j["threshold_kinetic_energy_mev"]
    angles = physics.angle_deg(energy, [400.0, 550.0, 700.0], particle, medium)
    for a, w in zip(angles, ("400", "550", "700")):
        assert (None if np.isnan(a) else a) == j["angle_deg"][w]
    if csda:
        assert physics.csda_range_cm(energy, particle, medium) == j["csda_range_cm"]
        assert physics.photons_to_threshold(energy, particle, medium, band) == j["photons_to_threshold"]
    assert list(physics.default_band(medium) if band is None else band) == j["range_nm"]


def test_functions_are_vectorised_elementwise(spectrum_json):
    energies = np.array([[0.3, 0.8], [2.0, 7.5]])
    per_cm = physics.photons_per_cm(energies, "electron", "water")
    ranges = physics.csda_range_cm(energies, "electron", "water")
    assert per_cm.shape == ranges.shape == (2, 2)
    for e, n, r in zip(energies.ravel(), per_cm.ravel(), ranges.ravel()):
        j = spectrum_json("--energy", repr(float(e)), "--csda")
        assert (n, r) == (j["photons_per_cm"], j["csda_range_cm"])
    # Energies and wavelengths broadcast: a spectrum per energy.
    w = np.linspace(300.0, 700.0, 5)
    spectra = physics.photons_per_cm_per_nm(energies.ravel()[:, None], w, "electron", "water")
    assert spectra.shape == (4, 5)
    assert spectra[3, 0] == physics.photons_per_cm_per_nm(7.5, 300.0)
    # The spectrum integrates to the yield (the crate integrates it more finely).
    fine = np.linspace(300.0, 700.0, 4001)
    s = physics.photons_per_cm_per_nm(2.0, fine)
    assert np.sum((s[1:] + s[:-1]) / 2 * np.diff(fine)) == pytest.approx(physics.photons_per_cm(2.0), rel=1e-5)


def test_refractive_indices_and_thresholds_per_wavelength():
    n = physics.refractive_index("water", [400.0, 589.3, 700.0])
    assert n[0] > n[1] > n[2] and n[1] == pytest.approx(1.333, abs=2e-3)
    assert physics.refractive_index(1.5, 500.0) == 1.5
    t = physics.threshold_mev("electron", "water", wavelength_nm=[400.0, 700.0])
    m_e = 0.51099895
    for ti, ni in zip(t, physics.refractive_index("water", [400.0, 700.0])):
        assert ti == pytest.approx(m_e * (1 / np.sqrt(1 - 1 / ni**2) - 1), rel=1e-12)
    assert np.isinf(physics.threshold_mev("electron", 1.0))
    assert "water" in physics.MEDIA and "electron" in physics.PARTICLES


@pytest.mark.parametrize("call, message", [
    (lambda: physics.photons_per_cm([1.0, np.nan]), r"energy_mev\[1\] = NaN"),
    (lambda: physics.photons_per_cm([[1.0, 2.0], [3.0, -2.0]]), r"energy_mev\[3\] = -2"),
    (lambda: physics.angle_deg(2.0, [500.0, 0.0]), r"wavelength_nm\[1\] = 0"),
    (lambda: physics.refractive_index("water", [np.inf]), "wavelength"),
    (lambda: physics.angle_deg(np.ones(3), np.ones(2) * 500), "do not broadcast"),
    (lambda: physics.beta("fast"), "expected numbers"),
    (lambda: physics.beta(1.0, "tachyon"), "unknown particle 'tachyon'"),
    (lambda: physics.photons_per_cm(1.0, medium="custard"), "unknown medium 'custard'"),
    (lambda: physics.photons_per_cm(1.0, medium=-1.3), "positive number"),
    (lambda: physics.csda_range_cm(1.0, medium=1.33), "named medium"),
    (lambda: physics.photons_per_cm(1.0, medium="pmma", band_nm=(300, 700)), "outside the valid range"),
    (lambda: physics.photons_per_cm(1.0, band_nm=(700, 300)), "0 < from < to"),
])
def test_bad_values_raise_value_error(call, message):
    with pytest.raises(ValueError, match=message):
        call()
