"""cherenkov: a spectral renderer with a Cherenkov-radiation light, and its physics, from Python.

The renderer is the one the ``cherenkov`` command runs (the same Rust crates, built into this module),
so a render from Python is the command's render of the same scene and seed, to the bit::

    import cherenkov
    image, meta = cherenkov.render(spp=4, resolution=(64, 64))   # the built-in example scene
    scene = cherenkov.Scene.load("scenes/water-shower.pbrt")
    scene.add_tracks(df)                                         # pandas / numpy track columns
    image, meta = scene.render(iterations=8, photons=100_000, seed=1)
    frames, image, meta = cherenkov.render_transient("scenes/transient-tank.pbrt")  # in time

``image`` is a float32 array of shape (height, width, 3): linear RGB, the pixels of the EXR the
command writes; ``meta`` holds the EXR header's attributes as strings. ``cherenkov.physics`` has the
Frank-Tamm yield, angles, thresholds, CSDA ranges and refractive indices over numpy arrays.

Render options are the command's flags: integrator, spp, iterations, photons, radius, maxdepth,
seed, threads, resolution, time_limit, strict, and progress (True: the command's progress bar on
standard error; False; "tqdm"; or a callable taking (done, total)). Ctrl-C stops a render after the
pass or iteration under way and raises KeyboardInterrupt; the GIL is released while it renders.
See docs/python.md.
"""

from __future__ import annotations

import os
from typing import Any, Callable, Dict, Iterable, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _cherenkov
from ._cherenkov import (
    CherenkovWarning,
    PartialError,
    SceneError,
    TrackError,
    __version__,
)
from . import physics

__all__ = [
    "Scene",
    "render",
    "render_transient",
    "merge",
    "read_tracks",
    "read_exr",
    "write_image",
    "partial_info",
    "physics",
    "SceneError",
    "TrackError",
    "PartialError",
    "CherenkovWarning",
    "TRACK_COLUMNS",
    "__version__",
]

#: The columns of a track table, as in a track file (docs/track-files.md); ``event`` is optional.
TRACK_COLUMNS = ("event", "track", "particle", "x", "y", "z", "energy", "time")

PathLike = Union[str, "os.PathLike[str]"]
Image = np.ndarray
Metadata = Dict[str, str]


def _progress(progress: Any) -> Any:
    """The ``progress`` option as the native module takes it ("tqdm" becomes a callable)."""
    if isinstance(progress, str):
        if progress != "tqdm":
            raise ValueError(f"progress: expected True, False, 'tqdm' or a callable, found {progress!r}")
        from tqdm.auto import tqdm  # optional dependency

        bar: Dict[str, Any] = {}

        def update(done: int, total: int) -> None:
            if "bar" not in bar:
                bar["bar"] = tqdm(total=total)
            b = bar["bar"]
            b.update(done - b.n)
            if done >= total:
                b.close()

        return update
    return progress


def _options(overrides: Dict[str, Any]) -> Dict[str, Any]:
    if "progress" in overrides:
        overrides = dict(overrides, progress=_progress(overrides["progress"]))
    return overrides


def _int_column(name: str, values: Any, n: Optional[int]) -> np.ndarray:
    """An id column as int64; float columns must hold integers (as the file reader demands)."""
    a = np.asarray(values)
    if a.ndim != 1:
        raise TrackError(f"column '{name}' must be one-dimensional, found shape {a.shape}")
    if a.dtype.kind in "iu":
        return a.astype(np.int64, copy=False)
    if a.dtype.kind == "f":
        bad = ~np.isfinite(a) | (a != np.round(a)) | (np.abs(a) >= 2.0**63)
        if bad.any():
            row = int(np.flatnonzero(bad)[0])
            err = TrackError(f"row {row}: {name} id '{a[row]}' is not an integer")
            err.row = row
            raise err
        return a.astype(np.int64)
    raise TrackError(f"column '{name}' must hold integers, found dtype {a.dtype}")


def _float_column(name: str, values: Any) -> np.ndarray:
    try:
        a = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise TrackError(f"column '{name}' must hold numbers: {e}") from None
    if a.ndim != 1:
        raise TrackError(f"column '{name}' must be one-dimensional, found shape {a.shape}")
    return np.ascontiguousarray(a)


def _particles(values: Any, n: int) -> list:
    if isinstance(values, str):
        return [values]
    a = np.asarray(values)
    if a.ndim != 1:
        raise TrackError(f"column 'particle' must be one-dimensional, found shape {a.shape}")
    out = []
    for i, v in enumerate(a.tolist()):
        if not isinstance(v, str):
            err = TrackError(f"row {i}: particle {v!r} is not a name")
            err.row = i
            raise err
        out.append(v)
    return out


class Scene:
    """A scene as ``cherenkov render`` reads it, with Cherenkov tracks added from Python.

    Make one with :meth:`load` (a scene file), :meth:`from_text` or :meth:`builtin` (the command's
    built-in example); add tracks with :meth:`add_tracks`; render with :meth:`render` or
    :meth:`render_shard`.
    """

    def __init__(self, native: "_cherenkov._Scene") -> None:
        self._s = native

    @classmethod
    def load(cls, path: PathLike) -> "Scene":
        """Reads a scene file (pbrt-v3 or pbrt-v4). Errors raise SceneError with file:line:column."""
        return cls(_cherenkov._Scene.load(os.fspath(path)))

    @classmethod
    def from_text(cls, text: str, name: str = "<string>", base_dir: Optional[PathLike] = None) -> "Scene":
        """Reads a scene from text; ``name`` stands for the file in errors and metadata, ``base_dir``
        is where relative file names of meshes, textures and Include are found (default: the current
        directory). A ``"string tracks"`` file is found, as in a file, beside the scene: relative to
        the directory of ``name`` (the current directory for "<string>")."""
        base = None if base_dir is None else os.fspath(base_dir)
        return cls(_cherenkov._Scene.from_text(text, name, base))

    @classmethod
    def builtin(cls) -> "Scene":
        """The command's built-in example: the Cornell box with a water block and an electron beam."""
        return cls(_cherenkov._Scene.builtin())

    @property
    def name(self) -> str:
        """The scene's name in metadata (the path as given, the text's name, or <built-in example>)."""
        return self._s.name

    @property
    def resolution(self) -> Tuple[int, int]:
        """The film's (width, height) in pixels (before a ``resolution`` override)."""
        return self._s.resolution

    @property
    def integrator(self) -> str:
        """The scene file's integrator name."""
        return self._s.integrator

    @property
    def light_count(self) -> int:
        """The number of lights, those of added tracks included."""
        return self._s.light_count

    @property
    def warnings(self) -> list:
        """The parser's warnings, ``file:line:column: message``."""
        return self._s.warnings

    def add_tracks(
        self,
        table: Any = None,
        *,
        track: Any = None,
        particle: Any = None,
        x: Any = None,
        y: Any = None,
        z: Any = None,
        energy: Any = None,
        time: Any = None,
        event: Any = None,
        position: Any = None,
        rate: Optional[float] = None,
        meters_per_unit: Optional[float] = None,
    ) -> int:
        """Adds a ``LightSource "cherenkov"`` emitting along the given particle tracks; returns the
        number of tracks.

        The rows are those of a track file (docs/track-files.md): one row per step point, with the
        track id, the particle name (one name for all rows, or one per row), the position x, y, z in
        scene units (world space), the kinetic energy in MeV, the time in ns and optionally the event
        id. Give them as ``table`` (a pandas DataFrame or a mapping of column name to values, with the
        columns of ``TRACK_COLUMNS``) or as keyword arrays; ``position`` may replace x, y, z as an
        (N, 3) array. ``rate`` (events per second) and ``meters_per_unit`` are the light's ``"float
        rate"`` and ``"float metersperunit"`` (the light's defaults when not given).

        The rows are checked as the file reader checks a file's (finite numbers, energies >= 0, known
        particles, a track keeps its particle); a bad row raises TrackError naming the row (0-based,
        also its ``row`` attribute).
        """
        cols: Dict[str, Any] = {}
        if table is not None:
            keys = list(table.keys()) if hasattr(table, "keys") else None
            if keys is None:
                raise TrackError("table must be a pandas DataFrame or a mapping of column names to values")
            unknown = [k for k in keys if k not in TRACK_COLUMNS]
            if unknown:
                raise TrackError(f"unknown column(s) {unknown}: the columns are {', '.join(TRACK_COLUMNS)}")
            for k in keys:
                v = table[k]
                cols[k] = v.to_numpy() if hasattr(v, "to_numpy") else v
        given = dict(track=track, particle=particle, x=x, y=y, z=z, energy=energy, time=time, event=event)
        for k, v in given.items():
            if v is not None:
                if k in cols:
                    raise TrackError(f"column '{k}' given twice (in the table and as an argument)")
                cols[k] = v
        if position is not None:
            p = _float_column_2d(position)
            for i, k in enumerate("xyz"):
                if k in cols:
                    raise TrackError(f"column '{k}' given twice (in position and on its own)")
                cols[k] = p[:, i]
        missing = [k for k in TRACK_COLUMNS[1:] if k not in cols]
        if missing:
            raise TrackError(f"missing column(s) {missing}: a track table has {', '.join(TRACK_COLUMNS)}")
        track_ids = _int_column("track", cols["track"], None)
        n = len(track_ids)
        event_ids = None if cols.get("event") is None else _int_column("event", cols["event"], n)
        return self._s.add_tracks(
            track_ids,
            _particles(cols["particle"], n),
            *(_float_column(k, cols[k]) for k in ("x", "y", "z", "energy", "time")),
            event=event_ids,
            rate=None if rate is None else float(rate),
            meters_per_unit=None if meters_per_unit is None else float(meters_per_unit),
        )

    def render(self, **overrides: Any) -> Tuple[Image, Metadata]:
        """Renders the whole image: ``(image, metadata)``, as ``cherenkov render`` with the same
        flags writes its EXR (pixels and header attributes). Options: see the module docstring."""
        return self._s.render(**_options(overrides))

    def render_transient(
        self,
        time_bins: Optional[int] = None,
        time_range: Optional[Tuple[float, float]] = None,
        time_unwarped: bool = False,
        **overrides: Any,
    ) -> Tuple[np.ndarray, Image, Metadata]:
        """Renders the whole image in time (docs/transient.md): ``(frames, image, metadata)``.

        ``frames`` is a float32 array of shape (bins, height, width, 3), frame k the light that
        arrived in time bin k; its sum over the bins is ``image``, the steady render of the same
        seed (to the film's rounding). The bins are ``time_bins`` over ``time_range`` = (t0, t1) in
        ns, as ``--time-bins N --time-range T0:T1``, else the film's own ("integer timebins");
        ``time_unwarped`` times the light at the first scene point the camera sees instead of at
        the sensor. Both integrators; the metadata adds timeStart, timeBinWidth (ns), timeBins and
        timeConvention."""
        return self._s.render_transient(
            time_bins=time_bins,
            time_range=None if time_range is None else (float(time_range[0]), float(time_range[1])),
            time_unwarped=bool(time_unwarped),
            **_options(overrides),
        )

    def render_shard(
        self, output: PathLike, shard: str, shard_mode: str = "contiguous", **overrides: Any
    ) -> Dict[str, Any]:
        """Renders shard ``shard`` ("K/N") of the SPPM iterations into the partial file ``output``
        (``.partial``), as ``cherenkov render --shard K/N --shard-mode MODE -o OUTPUT`` does; merge the
        shards with :func:`merge` or ``cherenkov merge``. Returns what the file holds."""
        return self._s.render_shard(os.fspath(output), shard, shard_mode, **_options(overrides))

    def __repr__(self) -> str:
        return repr(self._s)


def _float_column_2d(position: Any) -> np.ndarray:
    try:
        p = np.asarray(position, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise TrackError(f"position must hold numbers: {e}") from None
    if p.ndim != 2 or p.shape[1] != 3:
        raise TrackError(f"position must have shape (N, 3), found {p.shape}")
    return p


def _scene_of(scene: Any) -> Scene:
    if scene is None:
        return Scene.builtin()
    if isinstance(scene, Scene):
        return scene
    if isinstance(scene, os.PathLike):
        return Scene.load(scene)
    if isinstance(scene, str):
        if "\n" not in scene and (scene.endswith(".pbrt") or os.path.isfile(scene)):
            return Scene.load(scene)
        return Scene.from_text(scene)
    raise TypeError("scene: expected a Scene, a path, scene text or None (the built-in example)")


def render(scene: Union[None, Scene, PathLike] = None, **overrides: Any) -> Tuple[Image, Metadata]:
    """Renders a scene: ``(image, metadata)`` as ``cherenkov render SCENE`` writes them.

    ``scene`` is a :class:`Scene`, a path (a ``pathlib.Path``, or a string naming a file or ending in
    ``.pbrt``), scene text, or None for the command's built-in example. Options are the command's
    flags (see the module docstring), e.g. ``render("box.pbrt", spp=16, seed=3, resolution=(64, 64))``.
    """
    return _scene_of(scene).render(**overrides)


def render_transient(
    scene: Union[None, Scene, PathLike] = None,
    time_bins: Optional[int] = None,
    time_range: Optional[Tuple[float, float]] = None,
    time_unwarped: bool = False,
    **overrides: Any,
) -> Tuple[np.ndarray, Image, Metadata]:
    """Renders a scene in time: ``(frames, image, metadata)``, as :meth:`Scene.render_transient`;
    ``scene`` as for :func:`render`."""
    return _scene_of(scene).render_transient(time_bins, time_range, time_unwarped, **overrides)


def merge(
    parts: Iterable[PathLike],
    outputs: Sequence[PathLike] = (),
    complete: bool = False,
    exposure: float = 0.0,
) -> Tuple[Image, Metadata]:
    """Adds partial files (shards, checkpoints) exactly, as ``cherenkov merge`` does: returns the
    image and the metadata and writes each of ``outputs`` (.exr, .png, .partial). Parts of other
    scenes or settings and overlapping parts raise PartialError before anything is written."""
    return _cherenkov.merge(
        [os.fspath(p) for p in parts], [os.fspath(o) for o in outputs], complete, exposure
    )


def read_tracks(path: PathLike) -> Dict[str, Any]:
    """Reads a track file (CSV or JSON Lines) into columns: numpy arrays ``event``, ``track``, ``x``,
    ``y``, ``z``, ``energy``, ``time``, ``line`` and a list ``particle``; ``pandas.DataFrame(...)``
    of it is a track table. Errors raise TrackError with the file and line."""
    return _cherenkov.read_tracks(os.fspath(path))


def read_exr(path: PathLike) -> Image:
    """Reads an RGB EXR (half or float) into an HxWx3 float32 array (the film crate's reader)."""
    return _cherenkov.read_exr(os.fspath(path))


def write_image(
    path: PathLike, image: Any, metadata: Optional[Mapping[str, str]] = None, exposure: float = 0.0
) -> None:
    """Writes an HxWx3 linear-RGB image as the command does: .exr (32-bit float, ``metadata`` as
    string attributes) or .png (8-bit sRGB after ``exposure`` stops)."""
    a = np.ascontiguousarray(image, dtype=np.float32)
    meta = None if metadata is None else [(str(k), str(v)) for k, v in metadata.items()]
    _cherenkov.write_image(os.fspath(path), a, meta, float(exposure))


def partial_info(path: PathLike) -> Dict[str, Any]:
    """What a partial file holds: iterations, photons, seed, resolution, render time."""
    return _cherenkov.partial_info(os.fspath(path))
