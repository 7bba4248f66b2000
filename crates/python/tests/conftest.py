"""Shared fixtures: the `cherenkov` command built by cargo, tiny scenes, an EXR reader.

The command is found at $CHERENKOV_CLI, else target/release/cherenkov, else target/debug/cherenkov
of the repository (.ci/run builds the release one before running pytest).

Images the command writes are read with the OpenEXR package from PyPI (the reference
implementation's Python binding), not with this module's own reader, so a bug shared by our EXR
writer and reader cannot hide a difference.
"""

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import cherenkov

ROOT = Path(__file__).resolve().parents[3]


def _find_cli():
    env = os.environ.get("CHERENKOV_CLI")
    if env:
        return Path(env)
    for profile in ("release", "debug"):
        p = ROOT / "target" / profile / "cherenkov"
        if p.exists():
            return p
    return None


@pytest.fixture(scope="session")
def cli():
    """Runs the `cherenkov` command; returns its standard output."""
    exe = _find_cli()
    if exe is None or not exe.exists():
        pytest.fail("the cherenkov command is not built: run `cargo build --release -p cherenkov` "
                    "or set CHERENKOV_CLI")

    def run(*args, cwd=None):
        r = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True, cwd=cwd)
        if r.returncode != 0:
            raise AssertionError(f"cherenkov {' '.join(map(str, args))} failed:\n{r.stderr}")
        return r.stdout

    run.exe = exe
    return run


@pytest.fixture(scope="session")
def spectrum_json(cli):
    """`cherenkov spectrum ... --json` as a dict."""
    def get(*args):
        return json.loads(cli("spectrum", *args, "--json"))
    return get


def read_exr(path):
    """(pixels HxWx3 float32, header) of an EXR, read with the OpenEXR package."""
    import OpenEXR

    with OpenEXR.File(str(path)) as f:
        header = dict(f.header())
        pixels = np.array(f.channels()["RGB"].pixels, dtype=np.float32)
    return pixels, header


def same_bits(a, b):
    """Whether two float32 arrays hold the same bits (NaNs and signed zeros included)."""
    a = np.ascontiguousarray(a, dtype=np.float32)
    b = np.ascontiguousarray(b, dtype=np.float32)
    return a.shape == b.shape and np.array_equal(a.view(np.uint32), b.view(np.uint32))


# A small water box lit by nothing but the Cherenkov light of the tracks it is given: 16x16 pixels.
TRACK_SCENE = """\
Integrator "sppm" "integer maxdepth" [ 4 ] "integer iterations" [ 2 ] "integer photonsperiteration" [ 4000 ]
Sampler "independent" "integer pixelsamples" [ 1 ]
PixelFilter "box"
Film "rgb" "integer xresolution" [ 16 ] "integer yresolution" [ 16 ]
LookAt 0 1.2 3.5  0 0.3 0  0 1 0
Camera "perspective" "float fov" [ 40 ]
WorldBegin
Material "diffuse" "rgb reflectance" [ 0.7 0.7 0.7 ]
Shape "trianglemesh" "integer indices" [ 0 1 2 0 2 3 ] "point3 P" [ -3 0 -3 -3 0 3 3 0 3 3 0 -3 ]
AttributeBegin
    Material "dielectric" "spectrum eta" "water"
    Translate 0 0.301 0
    Shape "trianglemesh" "integer indices" [ 0 1 2 0 2 3 4 5 6 4 6 7 0 4 7 0 7 1 1 7 6 1 6 2 2 6 5 2 5 3 3 5 4 3 4 0 ]
        "point3 P" [ -0.5 -0.3 -0.5  -0.5 0.3 -0.5  0.5 0.3 -0.5  0.5 -0.3 -0.5
                     -0.5 -0.3 0.5  0.5 -0.3 0.5  0.5 0.3 0.5  -0.5 0.3 0.5 ]
AttributeEnd
"""


def track_columns():
    """A few electron and muon tracks through the box of TRACK_SCENE, as track-file columns."""
    rows = []
    for t, (x0, e0) in enumerate([(-0.3, 2.5), (0.0, 1.8), (0.25, 3.1)]):
        for k in range(6):
            rows.append((7, t + 1, "e-", x0 + 0.01 * k, 0.5 - 0.08 * k, -0.2 + 0.07 * k,
                         e0 - 0.3 * k, 0.01 * k))
    for k in range(4):
        rows.append((8, 1, "mu-", -0.4 + 0.25 * k, 0.2, 0.1, 900.0 - k, 0.02 * k))
    names = ["event", "track", "particle", "x", "y", "z", "energy", "time"]
    cols = {n: [r[i] for r in rows] for i, n in enumerate(names)}
    out = {n: np.array(cols[n], dtype=np.int64) for n in ("event", "track")}
    out["particle"] = cols["particle"]
    for n in ("x", "y", "z", "energy", "time"):
        out[n] = np.array(cols[n], dtype=np.float64)
    return out


def write_csv(path, cols):
    """The columns as a track file (repr keeps every float's bits)."""
    lines = ["event,track,particle,x,y,z,energy,time"]
    for i in range(len(cols["track"])):
        lines.append(",".join([str(int(cols["event"][i])), str(int(cols["track"][i])), cols["particle"][i]]
                              + [repr(float(cols[k][i])) for k in ("x", "y", "z", "energy", "time")]))
    Path(path).write_text("\n".join(lines) + "\n")
