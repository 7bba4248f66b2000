"""The example script runs (tiny render) and its two ways of giving tracks agree."""

import subprocess
import sys
from pathlib import Path

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "spectrum_and_tracks.py"


def test_the_example_reproduces_the_spectrum_and_renders_its_tracks(tmp_path):
    r = subprocess.run([sys.executable, "-W", "ignore", str(EXAMPLE), "--out", str(tmp_path), "--quick"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "the track file and the numpy columns give the same pixels" in r.stdout
    assert "photons_per_cm                368.03" in r.stdout
    for name in ("spectrum.csv", "tracks.csv", "tracks.exr", "tracks.png"):
        assert (tmp_path / name).stat().st_size > 0, name
    rows = (tmp_path / "spectrum.csv").read_text().splitlines()
    assert rows[0] == "wavelength_nm,photons_per_cm_per_nm,angle_deg" and len(rows) == 482
