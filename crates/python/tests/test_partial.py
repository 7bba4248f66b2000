"""Shards rendered from Python merge exactly, with each other and with the command's, into the bits
of one whole render; merges refuse parts that do not belong together."""

import pytest

import cherenkov
from conftest import TRACK_SCENE, read_exr, same_bits, track_columns, write_csv

FLAGS = ["--iterations", "4", "--photons", "3000", "--seed", "9"]
OPTIONS = dict(iterations=4, photons=3000, seed=9, progress=False)


def scene():
    s = cherenkov.Scene.from_text(TRACK_SCENE, name="box.pbrt")
    s.add_tracks(track_columns(), rate=1e15)
    return s


def test_python_shards_merge_into_the_whole_render(tmp_path):
    whole, _ = scene().render(**OPTIONS)
    parts = []
    for k, mode in [(0, "interleaved"), (1, "interleaved")]:
        info = scene().render_shard(tmp_path / f"p{k}.partial", f"{k}/2", mode, **OPTIONS)
        assert info["iterations_done"] == 2 and info["total_iterations"] == 4
        parts.append(tmp_path / f"p{k}.partial")
    image, meta = cherenkov.merge(parts, [tmp_path / "m.exr", tmp_path / "m.partial"])
    assert whole.max() > 0
    assert same_bits(image, whole)
    assert meta["iterations"] == "4" and meta["partials"] == "2"
    assert same_bits(read_exr(tmp_path / "m.exr")[0], whole)
    assert cherenkov.partial_info(tmp_path / "m.partial")["iterations_done"] == 4
    # One shard alone is not the whole image, and says what is missing.
    with pytest.warns(cherenkov.CherenkovWarning, match="are in no partial"):
        half, _ = cherenkov.merge(parts[:1])
    assert not same_bits(half, whole)
    with pytest.raises(cherenkov.PartialError, match="in no partial"):
        cherenkov.merge(parts[:1], complete=True)


def test_python_and_command_shards_are_one_render(cli, tmp_path):
    write_csv(tmp_path / "tracks.csv", track_columns())
    box = tmp_path / "box.pbrt"
    box.write_text(TRACK_SCENE + 'LightSource "cherenkov" "string tracks" "tracks.csv" "float rate" [ 1e15 ]\n')
    cli("render", box, *FLAGS, "--shard", "0/2", "-q", "-o", tmp_path / "cli0.partial")
    cli("render", box, *FLAGS, "-q", "-o", tmp_path / "whole.exr")
    cherenkov.Scene.load(box).render_shard(tmp_path / "py1.partial", "1/2", **OPTIONS)
    # The command merges a Python shard with its own, and so does Python.
    cli("merge", tmp_path / "cli0.partial", tmp_path / "py1.partial", "--complete", "-q",
        "-o", tmp_path / "merged.exr")
    whole = read_exr(tmp_path / "whole.exr")[0]
    assert whole.max() > 0
    assert same_bits(read_exr(tmp_path / "merged.exr")[0], whole)
    image, _ = cherenkov.merge([tmp_path / "cli0.partial", tmp_path / "py1.partial"], complete=True)
    assert same_bits(image, whole)


def test_parts_that_do_not_belong_together_are_refused(tmp_path):
    s = scene()
    s.render_shard(tmp_path / "a.partial", "0/2", **OPTIONS)
    s.render_shard(tmp_path / "b.partial", "0/2", **OPTIONS)
    with pytest.raises(cherenkov.PartialError, match="overlap"):
        cherenkov.merge([tmp_path / "a.partial", tmp_path / "b.partial"])
    other = dict(OPTIONS, seed=10)
    s.render_shard(tmp_path / "c.partial", "1/2", **other)
    with pytest.raises(cherenkov.PartialError, match="cannot be merged"):
        cherenkov.merge([tmp_path / "a.partial", tmp_path / "c.partial"], [tmp_path / "out.exr"])
    assert not (tmp_path / "out.exr").exists()
    (tmp_path / "junk.partial").write_bytes(b"not a partial")
    with pytest.raises(cherenkov.PartialError, match="junk.partial"):
        cherenkov.merge([tmp_path / "junk.partial"])


def test_shards_need_sppm_and_a_partial_output(tmp_path):
    with pytest.raises(ValueError, match=r"\.partial"):
        scene().render_shard(tmp_path / "a.exr", "0/2", **OPTIONS)
    with pytest.raises(cherenkov.SceneError, match="SPPM"):
        scene().render_shard(tmp_path / "a.partial", "0/2", integrator="path", spp=1, progress=False)
    with pytest.raises(ValueError):
        scene().render_shard(tmp_path / "a.partial", "2/2", **OPTIONS)
