"""Type stubs of judder._native, the Rust half of the module (use the `judder` package)."""

from typing import Any, Callable, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple, Union
import os

__version__: str

class JudderError(ValueError):
    """Bad input: the one-line message the CLI prints after `judder: error:`."""

class Root:
    """One characteristic root of `judder.roots`: the solver's values, Python objects built on access.

    Also a read-only mapping of the same keys (`r["sigma"]`); `to_dict()` is the plain dict.
    """

    @property
    def sigma(self) -> float:
        """σ = Re s, dimensionless (growth rate over ω = 2πf)."""
    @property
    def im(self) -> float:
        """Im s, dimensionless (vibration frequency over the rotation speed)."""
    @property
    def growth_per_s(self) -> float:
        """Growth rate σ·ω, 1/s (positive: unstable)."""
    @property
    def frequency_hz(self) -> float:
        """Vibration (judder) frequency Im s · f, Hz."""
    @property
    def branch(self) -> str:
        """"anti-phase", "in-phase", "mechanical" or "unlabelled"."""
    @property
    def mode(self) -> Dict[str, complex]:
        """x1, x2, x3, u_i, u_o → complex (x1 = 1), a new dict per read."""
    @property
    def phasors(self) -> Dict[str, Dict[str, float]]:
        """x1, … → {"amplitude": relative to |x1|, "phase_deg": degrees}, as `judder roots --json`'s "mode"."""
    @property
    def certificate(self) -> Dict[str, Any]:
        """The strip's {"certified": bool, "count": int or None, "status": str, "reason": str}."""
    @property
    def condition(self) -> Optional[float]:
        """With sensitivity=True: the root's condition figure (≥ 1, dimensionless); else None."""
    @property
    def ill_conditioned(self) -> Optional[bool]:
        """With sensitivity=True: whether the root is nearly double (no sensitivities); else None."""
    @property
    def sensitivity(self) -> Optional[Any]:
        """With sensitivity=True: ranked ds/dθ per parameter as `judder roots --sensitivity --json` (empty when ill-conditioned); else None."""
    def __getitem__(self, key: str) -> Any: ...
    def __len__(self) -> int: ...
    def __iter__(self) -> Iterator[str]: ...
    def __contains__(self, key: object) -> bool: ...
    def keys(self) -> List[str]: ...
    def values(self) -> List[Any]: ...
    def items(self) -> List[Tuple[str, Any]]: ...
    def get(self, key: str, default: Any = None) -> Any: ...
    def to_dict(self) -> Dict[str, Any]:
        """sigma, im, growth_per_s, frequency_hz, branch, mode, phasors, (condition, ill_conditioned, sensitivity,) certificate."""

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
