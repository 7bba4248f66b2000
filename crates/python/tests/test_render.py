"""Rendering from Python is `cherenkov render`: the same pixels to the bit, the EXR header as metadata;
options by the command's flag names; Ctrl-C stops cleanly; errors are exceptions with file:line:col."""

import _thread
import os
import threading
import numpy as np
import pytest

import cherenkov
from conftest import read_exr, same_bits

PATH_SCENE = """\
Integrator "path" "integer maxdepth" [ 3 ]
Sampler "independent" "integer pixelsamples" [ 2 ]
Film "rgb" "integer xresolution" [ 16 ] "integer yresolution" [ 12 ]
LookAt 0 1 4  0 0.5 0  0 1 0
Camera "perspective" "float fov" [ 45 ]
WorldBegin
LightSource "point" "point3 from" [ 1 3 2 ] "blackbody I" [ 5500 ] "float scale" [ 8 ]
Material "diffuse" "rgb reflectance" [ 0.6 0.3 0.2 ]
Shape "sphere" "float radius" [ 0.5 ]
Material "conductor"
Shape "trianglemesh" "integer indices" [ 0 1 2 0 2 3 ] "point3 P" [ -3 -0.5 -3 -3 -0.5 3 3 -0.5 3 3 -0.5 -3 ]
"""

# Flags of the command and the same options from Python.
TINY_SPPM = (["--resolution", "16x16", "--iterations", "3", "--photons", "3000", "--seed", "5"],
             dict(resolution=(16, 16), iterations=3, photons=3000, seed=5))


def check_metadata(meta, header):
    """Every metadata entry is the EXR header's (the render time apart), and every string attribute
    of the header but `software` is in the metadata."""
    for k, v in meta.items():
        assert isinstance(v, str), k
        if k != "renderTimeSeconds":
            assert header[k] == v, k
    custom = {k for k, v in header.items() if isinstance(v, str)} - {"software"}
    assert custom == set(meta), (custom, set(meta))


def test_sppm_render_of_the_builtin_scene_is_the_commands(cli, tmp_path):
    flags, options = TINY_SPPM
    cli("render", *flags, "-q", "-o", tmp_path / "cli.exr")
    image, meta = cherenkov.render(progress=False, **options)
    pixels, header = read_exr(tmp_path / "cli.exr")
    assert image.dtype == np.float32 and image.shape == (16, 16, 3)
    assert image.max() > 0
    assert same_bits(image, pixels)
    check_metadata(meta, header)
    assert meta["scene"] == "<built-in example>" and meta["iterations"] == "3"


def test_path_traced_render_of_a_scene_file_is_the_commands(cli, tmp_path):
    scene = tmp_path / "sphere.pbrt"
    scene.write_text(PATH_SCENE)
    cli("render", scene, "--spp", "3", "--seed", "11", "-q", "-o", tmp_path / "cli.exr")
    image, meta = cherenkov.render(scene, spp=3, seed=11, progress=False)
    pixels, header = read_exr(tmp_path / "cli.exr")
    assert image.shape == (12, 16, 3) and image.max() > 0
    assert same_bits(image, pixels)
    check_metadata(meta, header)
    assert meta["samples"] == "3" and meta["integrator"] == "path"
    # A path given as a string, and the scene's own text, render the same pixels.
    assert same_bits(cherenkov.render(str(scene), spp=3, seed=11, progress=False)[0], image)
    text_image, text_meta = cherenkov.render(PATH_SCENE, spp=3, seed=11, progress=False)
    assert same_bits(text_image, image) and text_meta["scene"] == "<string>"
    # Another seed is another image: the comparison above can fail.
    assert not same_bits(cherenkov.render(scene, spp=3, seed=12, progress=False)[0], image)


def test_the_thread_count_never_changes_the_image():
    _, options = TINY_SPPM
    one, _ = cherenkov.render(threads=1, progress=False, **options)
    two, _ = cherenkov.render(threads=2, progress=False, **options)
    assert same_bits(one, two)


def test_progress_callbacks_see_the_count_grow():
    seen = []
    cherenkov.render(resolution=(8, 8), iterations=4, photons=500, progress=lambda d, t: seen.append((d, t)))
    assert seen and seen[-1] == (4, 4)
    assert [d for d, _ in seen] == sorted(d for d, _ in seen)


@pytest.mark.parametrize("options", [dict(iterations=10**6, photons=200),
                                     dict(integrator="path", spp=10**6)])
def test_ctrl_c_stops_the_render_and_raises_keyboard_interrupt(options):
    threads = threading.active_count()
    seen = []

    def interrupt(done, total):
        # Ctrl-C, as the signal handler sees it, once the render is under way.
        seen.append(done)
        if done >= 1:
            _thread.interrupt_main()

    with pytest.raises(KeyboardInterrupt):
        # The time limit only keeps a broken stop from running for ever.
        cherenkov.render(resolution=(8, 8), time_limit=30, progress=interrupt, **options)
    # It stopped after the pass or iteration under way, far from the million asked for.
    assert max(seen) < 1000
    assert threading.active_count() == threads
    # The module is usable afterwards.
    image, _ = cherenkov.render(resolution=(8, 8), iterations=1, photons=100, progress=False)
    assert image.shape == (8, 8, 3)


def test_an_exception_in_the_progress_callback_stops_the_render():
    def fail(done, total):
        if done >= 1:
            raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        cherenkov.render(resolution=(8, 8), iterations=10**6, photons=200, time_limit=120, progress=fail)


def test_warnings_are_python_warnings_and_strict_makes_them_errors():
    with pytest.warns(cherenkov.CherenkovWarning, match="straight tracks"):
        cherenkov.render(resolution=(8, 8), iterations=1, photons=100, progress=False)
    with pytest.raises(cherenkov.SceneError, match="strict=True makes warnings errors"):
        cherenkov.render(resolution=(8, 8), iterations=1, photons=100, progress=False, strict=True)


def test_scene_errors_carry_file_line_and_column(tmp_path):
    with pytest.raises(cherenkov.SceneError, match=r"<string>:2:1"):
        cherenkov.Scene.from_text("WorldBegin\nBogusDirective 1\n")
    bad = tmp_path / "bad.pbrt"
    bad.write_text('WorldBegin\nShape "sphere" "float radius" [ "one" ]\n')
    with pytest.raises(cherenkov.SceneError, match=r"bad\.pbrt:2:"):
        cherenkov.render(bad)
    with pytest.raises(cherenkov.SceneError, match="missing.pbrt"):
        cherenkov.render(tmp_path / "missing.pbrt")


def test_options_are_checked_as_the_command_checks_its_flags():
    with pytest.raises(TypeError, match="unknown render option 'sppp'"):
        cherenkov.render(sppp=4)
    for bad in [dict(spp=0), dict(iterations=-1), dict(resolution=(0, 4)), dict(resolution="4y4"),
                dict(time_limit=-1.0), dict(seed=-1)]:
        with pytest.raises(ValueError):
            cherenkov.render(progress=False, **bad)
    with pytest.raises(cherenkov.SceneError, match="unknown integrator"):
        cherenkov.render(integrator="photon-magic", progress=False)


def test_cherenkov_estimator_and_direct_view_options_are_the_commands_flags(cli, tmp_path):
    flags, options = TINY_SPPM
    cli("render", *flags, "--cherenkov", "both", "--cherenkov-direct", "off", "-q",
        "-o", tmp_path / "cli.exr")
    image, _ = cherenkov.render(progress=False, cherenkov="both", cherenkov_direct="off", **options)
    pixels, _ = read_exr(tmp_path / "cli.exr")
    assert same_bits(image, pixels)
    also, _ = cherenkov.render(progress=False, cherenkov="both", cherenkov_direct=False, **options)
    assert same_bits(also, pixels)
    with pytest.raises(ValueError, match="cherenkov"):
        cherenkov.render(progress=False, cherenkov="magic", **options)
    with pytest.raises(ValueError, match="cherenkov_direct"):
        cherenkov.render(progress=False, cherenkov_direct="sometimes", **options)


def test_a_time_resolved_film_is_rendered_steady_with_a_warning(tmp_path):
    scene = tmp_path / "timed.pbrt"
    scene.write_text(PATH_SCENE.replace(
        'Film "rgb"', 'Film "rgb" "float timestart" [ 0 ] "float timebin" [ 0.1 ] "integer timebins" [ 4 ]'
    ).replace('Integrator "path"', 'Integrator "sppm"').replace('"integer maxdepth" [ 3 ]', ''))
    with pytest.warns(cherenkov.CherenkovWarning, match="time bins"):
        image, _ = cherenkov.render(scene, iterations=1, photons=500, progress=False)
    assert image.shape == (12, 16, 3)


TANK = os.path.join(os.path.dirname(__file__), "..", "..", "..", "scenes", "transient-tank.pbrt")


@pytest.mark.parametrize("integrator", ["sppm", "path"])
def test_a_transient_render_gives_frames_that_sum_to_the_steady_image(integrator):
    opts = dict(resolution=(40, 24), seed=2, progress=False, integrator=integrator)
    opts.update(dict(iterations=2, photons=20_000) if integrator == "sppm" else dict(spp=2))
    frames, image, meta = cherenkov.render_transient(TANK, **opts)
    # The film's own bins (64 of 0.0625 ns from 10.5 ns).
    assert frames.shape == (64, 24, 40, 3) and frames.dtype == np.float32
    assert (meta["timeBins"], float(meta["timeStart"]), float(meta["timeBinWidth"])) == ("64", 10.5, 0.0625)
    assert meta["timeConvention"] == "sensor" and meta["integrator"] == integrator
    assert np.isfinite(frames).all()
    # Luminance (Y, never negative; linear sRGB channels of the blue glow can be).
    lum = lambda a: a.astype(np.float64) @ np.array([0.2126, 0.7152, 0.0722])
    # Light arrives in some bins, not all: the front is in flight.
    per_bin = lum(frames).sum(axis=(1, 2))
    assert per_bin.max() > 0.0 and (np.abs(per_bin) < 1e-12).any()
    # The bins hold the light of the steady render of the same seed that arrives within their span
    # (light outside it is in no frame, so a pixel's sum may fall short of it, never exceed it).
    y = lum(image)
    assert np.all(lum(frames).sum(axis=0) <= y * (1 + 1e-5) + 1e-6 * y.max())
    steady, _ = cherenkov.render(TANK, **opts)
    assert np.array_equal(steady, image)
    # Over a span that holds every arrival, the frames sum to the steady image.
    wide, image2, meta2 = cherenkov.render_transient(TANK, time_bins=8, time_range=(0.0, 40.0), **opts)
    assert wide.shape == (8, 24, 40, 3) and np.array_equal(image2, image)
    lit = np.abs(image) > 1e-3 * np.abs(image).max()
    np.testing.assert_allclose(wide.astype(np.float64).sum(axis=0)[lit], image[lit], rtol=1e-5)
    # Unwarped: the light arrives earlier (the camera's own leg is not counted).
    early, _, meta3 = cherenkov.render_transient(
        TANK, time_bins=8, time_range=(0.0, 40.0), time_unwarped=True, **opts)
    assert meta3["timeConvention"] == "unwarped"
    t = (np.arange(8) + 0.5) * 5.0
    mean_time = lambda f: (lum(f).sum(axis=(1, 2)) * t).sum() / lum(f).sum()
    assert mean_time(early) < mean_time(wide)


def test_a_transient_render_needs_bins():
    with pytest.raises(ValueError, match="no time bins"):
        cherenkov.render_transient(resolution=(8, 8), iterations=1, photons=100, progress=False)
    with pytest.raises(ValueError, match="go together"):
        cherenkov.render_transient(time_bins=4, resolution=(8, 8), iterations=1, photons=100, progress=False)


def test_images_written_from_python_are_the_commands_files(tmp_path):
    image, meta = cherenkov.render(resolution=(8, 8), iterations=1, photons=200, progress=False)
    cherenkov.write_image(tmp_path / "a.exr", image, meta)
    pixels, header = read_exr(tmp_path / "a.exr")
    assert same_bits(pixels, image)
    check_metadata(meta, header)
    assert same_bits(cherenkov.read_exr(tmp_path / "a.exr"), image)
    cherenkov.write_image(tmp_path / "a.png", image)
    assert (tmp_path / "a.png").read_bytes().startswith(b"\x89PNG")
    with pytest.raises(ValueError, match="shape"):
        cherenkov.write_image(tmp_path / "b.exr", image[:, :, :2])


def test_a_real_sigint_stops_a_render_in_another_interpreter():
    import signal
    import subprocess
    import sys

    child = subprocess.Popen([sys.executable, "-W", "ignore", "-c", """if True:
        import sys, cherenkov
        said = []
        def started(done, total):
            if done >= 1 and not said:
                said.append(done)
                print("rendering", flush=True)
        try:
            cherenkov.render(resolution=(8, 8), iterations=10**6, photons=200, time_limit=60, progress=started)
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            sys.exit(3)
        """], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert child.stdout.readline().strip() == "rendering"
    child.send_signal(signal.SIGINT)
    out, err = child.communicate(timeout=120)
    assert (child.returncode, out.strip()) == (3, "interrupted"), err
