"""Type stubs of the native module `cherenkov._cherenkov` (crates/python/src). The public API is the
`cherenkov` package, which wraps these; see docs/python.md."""

from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

class SceneError(ValueError):
    """A scene that cannot be read, built or rendered; the message starts with file:line:column."""

class TrackError(ValueError):
    """Bad track rows: the message names the row (0-based, attribute `row`) or file:line."""
    row: int

class PartialError(ValueError):
    """A partial file that cannot be read, merged or written; the message names the file."""

class CherenkovWarning(UserWarning):
    """A warning of the scene file or of the render setup."""

Image = npt.NDArray[np.float32]
Progress = Union[bool, None, Callable[[int, int], Any]]

class _Scene:
    """A parsed scene with tracks added from Python."""
    @staticmethod
    def load(path: str) -> "_Scene": ...
    @staticmethod
    def from_text(text: str, name: str = "<string>", base_dir: Optional[str] = None) -> "_Scene": ...
    @staticmethod
    def builtin() -> "_Scene": ...
    @property
    def name(self) -> str: ...
    @property
    def resolution(self) -> Tuple[int, int]: ...
    @property
    def integrator(self) -> str: ...
    @property
    def light_count(self) -> int: ...
    @property
    def warnings(self) -> List[str]: ...
    def add_tracks(
        self,
        track: npt.NDArray[np.int64],
        particle: Sequence[str],
        x: npt.NDArray[np.float64],
        y: npt.NDArray[np.float64],
        z: npt.NDArray[np.float64],
        energy: npt.NDArray[np.float64],
        time: npt.NDArray[np.float64],
        event: Optional[npt.NDArray[np.int64]] = None,
        rate: Optional[float] = None,
        meters_per_unit: Optional[float] = None,
    ) -> int: ...
    def render(
        self,
        *,
        integrator: Optional[str] = ...,
        spp: Optional[int] = ...,
        iterations: Optional[int] = ...,
        photons: Optional[int] = ...,
        radius: Optional[float] = ...,
        maxdepth: Optional[int] = ...,
        seed: int = 0,
        threads: Optional[int] = ...,
        resolution: Union[None, Tuple[int, int], str] = ...,
        time_limit: Optional[float] = ...,
        strict: bool = False,
        progress: Progress = True,
    ) -> Tuple[Image, Dict[str, str]]: ...
    def render_transient(
        self,
        time_bins: Optional[int] = None,
        time_range: Optional[Tuple[float, float]] = None,
        time_unwarped: bool = False,
        **overrides: Any,
    ) -> Tuple[npt.NDArray[np.float32], Image, Dict[str, str]]: ...
    def render_shard(
        self, output: str, shard: str, shard_mode: str = "contiguous", **overrides: Any
    ) -> Dict[str, Any]: ...

def merge(
    parts: List[str], outputs: List[str] = ..., complete: bool = False, exposure: float = 0.0
) -> Tuple[Image, Dict[str, str]]: ...
def read_exr(path: str) -> Image: ...
def write_image(
    path: str, image: Image, metadata: Optional[List[Tuple[str, str]]] = None, exposure: float = 0.0
) -> None: ...
def partial_info(path: str) -> Dict[str, Any]: ...
def read_tracks(path: str) -> Dict[str, Any]: ...

F64 = npt.NDArray[np.float64]
Medium = Union[str, float]
Band = Optional[Tuple[float, float]]

def physics_beta(energy_mev: F64, particle_name: str) -> F64: ...
def physics_gamma(energy_mev: F64, particle_name: str) -> F64: ...
def physics_photons_per_cm(energy_mev: F64, particle_name: str, medium_spec: Medium, band_nm: Band = None) -> F64: ...
def physics_photons_per_cm_per_nm(energy_mev: F64, wavelength_nm: F64, particle_name: str, medium_spec: Medium) -> F64: ...
def physics_angle_deg(energy_mev: F64, wavelength_nm: F64, particle_name: str, medium_spec: Medium) -> F64: ...
def physics_threshold_mev(particle_name: str, medium_spec: Medium, band_nm: Band = None) -> float: ...
def physics_threshold_mev_at(wavelength_nm: F64, particle_name: str, medium_spec: Medium) -> F64: ...
def physics_csda_range_cm(energy_mev: F64, particle_name: str, medium_spec: Medium) -> F64: ...
def physics_photons_to_threshold(energy_mev: F64, particle_name: str, medium_spec: Medium, band_nm: Band = None) -> F64: ...
def physics_refractive_index(medium_spec: Medium, wavelength_nm: F64) -> F64: ...
def physics_medium_info(medium_spec: Medium, band_nm: Band = None) -> Tuple[str, Tuple[float, float], Tuple[float, float]]: ...
def physics_particle_info(particle_name: str) -> Tuple[str, float, float]: ...
def physics_media() -> List[str]: ...
def physics_particles() -> List[str]: ...
