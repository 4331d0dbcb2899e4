"""Type stubs of judder._native, the Rust half of the module (use the `judder` package)."""

from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union
import os

__version__: str

class JudderError(ValueError):
    """Bad input: the one-line message the CLI prints after `judder: error:`."""

_Params = Union[None, str, os.PathLike, Mapping[str, Any]]
_Settings = Union[None, str, Mapping[str, float], Sequence[str]]

def roots(
    speed_hz: float,
    hot_spots: int,
    params: _Params = None,
    set: _Settings = None,
    alpha: Optional[float] = None,
    beta: Optional[float] = None,
    sigma_range: Tuple[float, float] = (-0.5, 0.5),
    sensitivity: bool = False,
    document: bool = False,
) -> Any: ...
def modes(params: _Params = None, set: _Settings = None) -> Dict[str, Any]: ...
def params(params: _Params = None, set: _Settings = None) -> Dict[str, Any]: ...
def units() -> Dict[str, Dict[str, Any]]: ...
def thermal(
    speed_hz: Optional[float] = None,
    omega_rad_s: Optional[float] = None,
    duration_s: float = 10.0,
    refine: int = 4,
    steps_per_rev: Optional[int] = None,
    params: _Params = None,
    set: _Settings = None,
) -> Dict[str, Any]: ...
def simulate(
    speed_hz: float,
    duration_s: Optional[float] = None,
    steps_per_rev: Optional[int] = None,
    alpha: Optional[float] = None,
    beta: Optional[float] = None,
    initial_x1_m: Optional[float] = None,
    hot_spots_max: int = 30,
    dtv_um: Optional[float] = None,
    params: _Params = None,
    set: _Settings = None,
) -> Dict[str, Any]: ...
def sweep(
    spec_text: Optional[str] = None,
    spec_path: Optional[str] = None,
    origin: str = "sweep (dict)",
    out: Optional[str] = None,
    threads: int = 0,
    resume: bool = False,
    restart: bool = False,
    max_cells: int = 100_000_000,
    force: bool = False,
    progress: Optional[Callable[[int, int], Any]] = None,
    format: str = "csv",
) -> str: ...
def read_sweep(dir: str) -> Dict[str, Any]: ...
def read_study(dir: str) -> Dict[str, Any]: ...
def read_roots(dir: str) -> Dict[str, Any]: ...
