"""The Cherenkov spectrum of `cherenkov spectrum --plot`, and a render of tracks made in Python.

    python crates/python/examples/spectrum_and_tracks.py [--out DIR] [--quick]

1. The spectrum: d2N/(dx dlambda) and the cone angle against wavelength for a 2 MeV electron in
   water, the curves `cherenkov spectrum --energy 2 --medium water --plot spectrum.png` draws, with
   the numbers of `--json --csda`. Saved as spectrum.png (with matplotlib) and spectrum.csv.
2. Tracks: electrons slowing down in a water block, each step's kinetic energy from the CSDA range
   (cherenkov.physics), written as a track file (tracks.csv) and rendered by a scene naming it;
   the same columns added from numpy render the same image. Saved as tracks.exr and tracks.png.

--quick renders a tiny image (what the tests run).
"""

import argparse
import csv
from pathlib import Path

import numpy as np

import cherenkov
from cherenkov import physics

# A 4 cm water block on a floor, in centimetres (the light's metersperunit is 0.01).
SCENE = """\
Integrator "sppm" "integer maxdepth" [ 5 ]
Sampler "independent" "integer pixelsamples" [ 1 ]
PixelFilter "box"
Film "rgb" "integer xresolution" [ 160 ] "integer yresolution" [ 120 ]
LookAt 0 4 9  0 0.8 0  0 1 0
Camera "perspective" "float fov" [ 35 ]
WorldBegin
Material "diffuse" "rgb reflectance" [ 0.75 0.75 0.75 ]
Shape "trianglemesh" "integer indices" [ 0 1 2 0 2 3 ] "point3 P" [ -20 0 -20 -20 0 20 20 0 20 20 0 -20 ]
AttributeBegin
    Material "dielectric" "spectrum eta" "water"
    Translate 0 1.001 0
    Shape "trianglemesh" "integer indices" [ 0 1 2 0 2 3 4 5 6 4 6 7 0 4 7 0 7 1 1 7 6 1 6 2 2 6 5 2 5 3 3 5 4 3 4 0 ]
        "point3 P" [ -2 -1 -2  -2 1 -2  2 1 -2  2 -1 -2  -2 -1 2  2 -1 2  2 1 2  -2 1 2 ]
AttributeEnd
"""


def spectrum(out: Path) -> None:
    energy, medium = 2.0, "water"
    report = physics.spectrum_report(energy, "electron", medium, csda=True)
    print("cherenkov spectrum --energy 2 --medium water --json --csda:")
    for k, v in report.items():
        print(f"  {k:30}{v}")
    lo, hi = report["range_nm"]
    w = np.linspace(lo, hi, 481)  # the command's plot has 481 points
    d2n = physics.photons_per_cm_per_nm(energy, w, "electron", medium)
    angle = physics.angle_deg(energy, w, "electron", medium)
    with open(out / "spectrum.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["wavelength_nm", "photons_per_cm_per_nm", "angle_deg"])
        writer.writerows(zip(w, d2n, angle))
    # The curve integrates to the yield.
    print(f"  trapezoid sum of the spectrum: {np.sum((d2n[1:] + d2n[:-1]) / 2 * np.diff(w)):.3f} photons/cm")
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("  (matplotlib not installed: spectrum.csv only)")
        return
    fig, (a, b) = plt.subplots(2, 1, sharex=True, figsize=(6, 6))
    a.plot(w, d2n)
    a.set_ylabel("d2N/(dx dlambda)  [photons/cm/nm]")
    a.set_title(f"electron, T = {energy} MeV, beta = {report['beta']:.5f}, in {medium}")
    b.plot(w, angle)
    b.set_ylabel("cone angle [deg]")
    b.set_xlabel("wavelength [nm]")
    fig.tight_layout()
    fig.savefig(out / "spectrum.png", dpi=100)


def slowing_tracks(n_tracks: int, rng: np.random.Generator) -> dict:
    """Electrons entering the block's top face, their energy falling along the CSDA range."""
    grid = np.geomspace(0.05, 5.0, 400)  # MeV
    ranges = physics.csda_range_cm(grid, "electron", "water")
    rows = {k: [] for k in ("event", "track", "particle", "x", "y", "z", "energy", "time")}
    for t in range(n_tracks):
        e0 = rng.uniform(1.5, 4.0)
        start = np.array([rng.uniform(-1.2, 1.2), 2.0, rng.uniform(-1.2, 1.2)])
        d = np.array([rng.normal(0, 0.4), -1.0, rng.normal(0, 0.4)])
        d /= np.linalg.norm(d)
        r0 = np.interp(e0, grid, ranges)
        s = np.linspace(0.0, r0 * 0.999, 12)  # path length, cm
        e = np.interp(r0 - s, ranges, grid)  # the energy left with range r0 - s
        beta = physics.beta(e, "electron")
        t_ns = np.concatenate([[0.0], np.cumsum(np.diff(s) / (29.9792458 * beta[1:]))])
        for k in range(len(s)):
            p = start + s[k] * d
            for key, v in zip(rows, (t // 4, t, "e-", p[0], p[1], p[2], e[k], t_ns[k])):
                rows[key].append(v)
    out = {k: np.asarray(v) for k, v in rows.items() if k != "particle"}
    out["particle"] = rows["particle"]
    return out


def tracks(out: Path, quick: bool) -> None:
    cols = slowing_tracks(8 if quick else 40, np.random.default_rng(1))
    path = out / "tracks.csv"
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        names = list(cherenkov.TRACK_COLUMNS)
        writer.writerow(names)
        for i in range(len(cols["track"])):
            writer.writerow([cols[k][i] if k == "particle" else repr(cols[k][i].item()) for k in names])
    options = dict(resolution=(32, 24), iterations=2, photons=20_000) if quick else \
        dict(iterations=16, photons=1_000_000)
    light = '"float rate" [ 1e12 ] "float metersperunit" [ 0.01 ]'
    from_file = cherenkov.Scene.from_text(
        SCENE + f'LightSource "cherenkov" "string tracks" "{path.resolve()}" {light}\n', name="tracks-demo")
    image, meta = from_file.render(seed=1, **options)
    from_numpy = cherenkov.Scene.from_text(SCENE, name="tracks-demo")
    n = from_numpy.add_tracks(cols, rate=1e12, meters_per_unit=0.01)
    same, _ = from_numpy.render(seed=1, **options)
    print(f"{n} tracks: {meta['iterations']} iterations x {meta['photonsPerIteration']} photons; "
          f"the track file and the numpy columns give {'the same' if np.array_equal(image, same) else 'DIFFERENT'} pixels")
    cherenkov.write_image(out / "tracks.exr", image, meta)
    bright = float(np.percentile(image, 99.5)) or 1.0
    cherenkov.write_image(out / "tracks.png", image, exposure=float(-np.log2(bright)))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=Path("."), help="where the files go")
    ap.add_argument("--quick", action="store_true", help="a tiny render")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    spectrum(args.out)
    tracks(args.out, args.quick)


if __name__ == "__main__":
    main()
