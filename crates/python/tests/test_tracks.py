"""Tracks from numpy arrays or a DataFrame are the tracks of the same track file: the same rows, the
same render to the bit; bad arrays raise TrackError naming the row, never crash."""

import numpy as np
import pytest

import cherenkov
from conftest import TRACK_SCENE, same_bits, track_columns, write_csv

OPTIONS = dict(iterations=2, photons=4000, seed=3, progress=False)


def from_file(tmp_path, cols, light_params=""):
    write_csv(tmp_path / "tracks.csv", cols)
    path = tmp_path / "tracks.csv"
    text = TRACK_SCENE + f'LightSource "cherenkov" "string tracks" "{path}"{light_params}\n'
    return cherenkov.Scene.from_text(text)


def test_tracks_from_numpy_render_as_the_same_track_file(tmp_path):
    cols = track_columns()
    file_scene = from_file(tmp_path, cols, ' "float rate" [ 2e15 ]')
    file_image, _ = file_scene.render(**OPTIONS)
    scene = cherenkov.Scene.from_text(TRACK_SCENE)
    assert scene.add_tracks(cols, rate=2e15) == 4
    image, meta = scene.render(**OPTIONS)
    assert image.max() > 0, "the tracks must light the scene for the comparison to mean anything"
    assert same_bits(image, file_image)
    # Moved tracks are another image: the comparison can fail.
    moved = dict(cols, x=cols["x"] + 0.05)
    other = cherenkov.Scene.from_text(TRACK_SCENE)
    other.add_tracks(moved, rate=2e15)
    assert not same_bits(other.render(**OPTIONS)[0], file_image)


def test_keyword_columns_positions_and_dataframes_are_the_same_rows(tmp_path):
    cols = track_columns()
    reference = cherenkov.Scene.from_text(TRACK_SCENE)
    reference.add_tracks(cols)
    expected, _ = reference.render(**OPTIONS)
    by_keyword = cherenkov.Scene.from_text(TRACK_SCENE)
    by_keyword.add_tracks(track=cols["track"], event=cols["event"], particle=cols["particle"],
                          position=np.stack([cols["x"], cols["y"], cols["z"]], axis=1),
                          energy=cols["energy"], time=cols["time"])
    assert same_bits(by_keyword.render(**OPTIONS)[0], expected)
    pd = pytest.importorskip("pandas")
    frame = cherenkov.Scene.from_text(TRACK_SCENE)
    frame.add_tracks(pd.DataFrame(cols))
    assert same_bits(frame.render(**OPTIONS)[0], expected)


def test_a_track_file_reads_back_as_the_columns_written(tmp_path):
    cols = track_columns()
    write_csv(tmp_path / "t.csv", cols)
    back = cherenkov.read_tracks(tmp_path / "t.csv")
    for k in ("event", "track", "x", "y", "z", "energy", "time"):
        assert np.array_equal(back[k], cols[k]), k
    assert back["particle"] == ["electron"] * 18 + ["muon"] * 4
    assert list(back["line"][:2]) == [2, 3]
    (tmp_path / "bad.csv").write_text("1,e-,0,0,0,2,0\n1,e-,0,0,0,-2,0\n")
    with pytest.raises(cherenkov.TrackError, match=r"bad\.csv: line 2: energy -2 MeV is negative"):
        cherenkov.read_tracks(tmp_path / "bad.csv")


def bad(**changes):
    cols = track_columns()
    cols.update(changes)
    return cols


@pytest.mark.parametrize("cols, row, message", [
    (bad(energy=np.r_[track_columns()["energy"][:4], -1.0, track_columns()["energy"][5:]]), 4,
     "energy -1 MeV is negative"),
    (bad(x=np.r_[np.nan, track_columns()["x"][1:]]), 0, "x 'NaN' is not a finite number"),
    (bad(time=np.r_[track_columns()["time"][:7], np.inf, track_columns()["time"][8:]]), 7,
     "time 'inf' is not a finite number"),
    (bad(particle=["e-"] * 3 + ["tachyon"] + ["e-"] * 18), 3, "unknown particle 'tachyon'"),
    (bad(particle=["e-"] * 2 + ["mu-"] + ["e-"] * 19), 2, "track 1 changes particle"),
    (bad(track=np.r_[1.0, 1.5, np.ones(20)]), 1, "track id '1.5' is not an integer"),
])
def test_bad_rows_raise_track_error_naming_the_row(cols, row, message):
    scene = cherenkov.Scene.from_text(TRACK_SCENE)
    with pytest.raises(cherenkov.TrackError) as e:
        scene.add_tracks(cols)
    assert str(e.value) == f"row {row}: {message}"
    assert e.value.row == row
    assert scene.light_count == 0


@pytest.mark.parametrize("cols, message", [
    (bad(x=track_columns()["x"].reshape(2, 11)), "column 'x' must be one-dimensional"),
    (bad(y=track_columns()["y"][:-1]), "column 'y' has 21 rows but 'track' has 22"),
    (bad(energy=np.array(["a"] * 22)), "column 'energy' must hold numbers"),
    (bad(track=np.array(["a"] * 22)), "column 'track' must hold integers"),
    (bad(particle=[1] * 22), "particle 1 is not a name"),
    ({k: v for k, v in track_columns().items() if k != "time"}, "missing column(s) ['time']"),
    (dict(track_columns(), colour=np.zeros(22)), "unknown column(s) ['colour']"),
    ({k: v[:0] for k, v in track_columns().items()}, "no rows"),
])
def test_bad_arrays_raise_track_error(cols, message):
    scene = cherenkov.Scene.from_text(TRACK_SCENE)
    with pytest.raises(cherenkov.TrackError) as e:
        scene.add_tracks(cols)
    assert message in str(e.value)


def test_positions_must_be_n_by_3():
    c = track_columns()
    scene = cherenkov.Scene.from_text(TRACK_SCENE)
    with pytest.raises(cherenkov.TrackError, match=r"position must have shape \(N, 3\)"):
        scene.add_tracks(track=c["track"], particle="e-", position=np.zeros((22, 2)),
                         energy=c["energy"], time=c["time"])
    with pytest.raises(cherenkov.TrackError, match="rate must be finite"):
        scene.add_tracks(c, rate=float("nan"))
