"""Hot-judder stability maps for car disc brakes, from Python.

The same engine as the ``judder`` command line (one code path: every float
equals the one ``judder … --json`` prints, bit for bit). Units are SI
throughout: rotation speeds in Hz (revolutions per second), growth rates in
1/s, judder frequencies in Hz, s = σ + i·Im dimensionless (time scaled by
ω = 2πf); field names carry their units (``speed_hz``, ``growth_per_s``).

Bad input raises :class:`JudderError` (a ``ValueError``) with the message
the CLI prints after ``judder: error:``. Computations release the GIL.
"""

from __future__ import annotations

import collections.abc
import json
import os
from pathlib import Path
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

from . import _native
from ._native import JudderError, Root

collections.abc.Mapping.register(Root)

__all__ = [
    "JudderError",
    "Result",
    "Root",
    "modes",
    "params",
    "read",
    "roots",
    "simulate",
    "sweep",
    "thermal",
    "units",
]

__version__ = _native.__version__

PathLike = Union[str, "os.PathLike[str]"]
Params = Union[None, PathLike, Mapping[str, Any]]
Settings = Union[None, str, Mapping[str, float], Sequence[str]]


def roots(
    speed_hz: float,
    hot_spots: int,
    params: Params = None,
    set: Settings = None,
    alpha: Optional[float] = None,
    beta: Optional[float] = None,
    sigma_range: Tuple[float, float] = (-0.5, 0.5),
    sensitivity: bool = False,
) -> List[Root]:
    """Every characteristic root of one hot-spot strip at one speed (``judder roots``).

    Searches ``sigma_range[0] ≤ σ ≤ sigma_range[1]``, ``N − ½ ≤ Im s < N + ½``
    (N = ``hot_spots``) at rotation speed ``speed_hz`` (Hz), counting the
    roots by the argument principle. ``alpha``, ``beta``: the thermal rates of
    Eq. (9), dimensionless (None: 1, or ``set={"rates.alpha": …}``).

    Returns one :class:`Root` per root, sorted by σ (largest first), with the
    attributes (and, read-only mapping, the keys) ``sigma``, ``im`` (s = σ +
    i·Im, dimensionless: time scaled by ω = 2πf), ``growth_per_s`` (σ·ω,
    1/s), ``frequency_hz`` (Im·f, Hz), ``branch`` ("anti-phase", "in-phase",
    "mechanical", "unlabelled"), ``mode`` (x1, x2, x3, u_i, u_o as complex
    numbers, x1 = 1), ``phasors`` (the same as ``amplitude``, relative to
    |x1|, and ``phase_deg``, degrees, exactly as ``judder roots --json``'s
    ``mode``), ``certificate`` (``certified``, ``count``, ``status``,
    ``reason`` of the strip), and with ``sensitivity=True`` ``condition``,
    ``ill_conditioned`` and ``sensitivity`` (ranked ds/dθ per parameter).
    A record holds the solver's floats and builds the dicts when read;
    ``r.to_dict()`` is the plain dict of every key. Every float equals the
    one ``judder roots --json`` prints.
    """
    return _native.roots(
        speed_hz, hot_spots, params, set, alpha, beta, tuple(sigma_range), sensitivity
    )


def roots_document(
    speed_hz: float,
    hot_spots: int,
    params: Params = None,
    set: Settings = None,
    alpha: Optional[float] = None,
    beta: Optional[float] = None,
    sigma_range: Tuple[float, float] = (-0.5, 0.5),
    sensitivity: bool = False,
) -> Dict[str, Any]:
    """The whole ``judder roots --json`` document (region, count, certificate, roots)."""
    return _native.roots(
        speed_hz, hot_spots, params, set, alpha, beta, tuple(sigma_range), sensitivity, True
    )


def modes(params: Params = None, set: Settings = None) -> Dict[str, Any]:
    """Undamped natural modes (Table 3) as ``judder modes --json``: frequencies in Hz, shapes with x1 = 1."""
    return _native.modes(params, set)


def params(params: Params = None, set: Settings = None) -> Dict[str, Any]:
    """The merged parameter set as ``judder params --json`` (the parameter-file format, SI units).

    ``params``: None (the paper's Tables 1 and 2), a parameter file's path, or
    a parameter document as a dict (``{"mechanical": {"ki": 5e6}}``).
    ``set``: ``{"mechanical.ki": 8e6}``, ``["mechanical.ki=8e6"]`` or one
    ``"KEY=VALUE"``. Units: :func:`units`.
    """
    return _native.params(params, set)


def units() -> Dict[str, Dict[str, Any]]:
    """Every parameter key with its ``unit`` (SI, "-" dimensionless), ``symbol``, ``meaning`` and ``paper`` value."""
    return _native.units()


def thermal(
    speed_hz: Optional[float] = None,
    omega_rad_s: Optional[float] = None,
    duration_s: float = 10.0,
    refine: int = 4,
    steps_per_rev: Optional[int] = None,
    params: Params = None,
    set: Settings = None,
) -> Dict[str, Any]:
    """The Section 2 disc temperature model at one speed, as ``judder thermal --json``.

    Give ``speed_hz`` (Hz) or ``omega_rad_s`` (rad/s); ``duration_s`` the
    braking time (s). Temperatures in K, thickness in m, α and β of the last
    complete revolution.
    """
    return _native.thermal(speed_hz, omega_rad_s, duration_s, refine, steps_per_rev, params, set)


def simulate(
    speed_hz: float,
    duration_s: Optional[float] = None,
    steps_per_rev: Optional[int] = None,
    alpha: Optional[float] = None,
    beta: Optional[float] = None,
    initial_x1_m: Optional[float] = None,
    hot_spots_max: int = 30,
    dtv_um: Optional[float] = None,
    params: Params = None,
    set: Settings = None,
) -> Dict[str, Any]:
    """Time-domain simulation at one speed compared with the linear analysis, as ``judder simulate --json``.

    ``duration_s`` in s, ``initial_x1_m`` in m, ``dtv_um`` in µm peak-to-peak
    (None: the CLI's defaults).
    """
    return _native.simulate(
        speed_hz, duration_s, steps_per_rev, alpha, beta, initial_x1_m, hot_spots_max, dtv_um, params, set
    )


def sweep(
    spec: Union[None, PathLike, Mapping[str, Any]] = None,
    out: Optional[PathLike] = None,
    threads: Optional[int] = None,
    progress: Optional[Callable[[int, int], Any]] = None,
    resume: bool = False,
    restart: bool = False,
    max_cells: Optional[int] = None,
    force: bool = False,
    format: str = "csv",
) -> "Result":
    """Run a sweep or a parameter study (``judder sweep``) and read its results.

    ``spec``: a sweep file's path, or its content as a dict (relative paths
    from the working directory), or None for the built-in paper sweep.
    ``out``: the output directory (default ``results/<name>``). ``threads``:
    worker threads (None or 0: one per core). ``progress(cells_done,
    cells_total)`` is called on this thread at most every 0.1 s. ``format``:
    "csv" (roots.csv), "parquet" (roots.parquet: the same columns, zstd) or
    "both".

    Ctrl-C stops the run between units and raises ``KeyboardInterrupt``; the
    finished units are kept, and ``sweep(…, resume=True)`` continues.
    """
    kwargs: Dict[str, Any] = {}
    if isinstance(spec, Mapping):
        kwargs["spec_text"] = json.dumps(spec)
    elif spec is not None:
        kwargs["spec_path"] = os.fspath(spec)
    if max_cells is not None:
        kwargs["max_cells"] = max_cells
    directory = _native.sweep(
        out=None if out is None else os.fspath(out),
        threads=threads or 0,
        resume=resume,
        restart=restart,
        force=force,
        progress=progress,
        format=format,
        **kwargs,
    )
    return read(directory)


def read(directory: PathLike) -> "Result":
    """The results of a finished sweep or study directory, verified against its manifest."""
    return Result(Path(directory))


def _frame(columns: Dict[str, Any]) -> Any:
    """Columns as a pandas DataFrame, else a polars DataFrame, else the dict itself."""
    try:
        import pandas

        return pandas.DataFrame(columns)
    except ImportError:
        pass
    try:
        import polars

        return polars.DataFrame(columns)
    except ImportError:
        return columns


def _records_frame(records: List[Dict[str, Any]], names: Sequence[str]) -> Any:
    return _frame({name: [r[name] for r in records] for name in names})


def _roots_columns(directory: Path) -> Dict[str, Any]:
    import numpy

    raw = _native.read_roots(os.fspath(directory))
    names = numpy.array(raw.pop("branch_names"), dtype=object)
    dtypes = {
        "speed_hz": "<f8",
        "hot_spots": "<u4",
        "sigma": "<f8",
        "im": "<f8",
        "growth_per_s": "<f8",
        "frequency_hz": "<f8",
    }
    columns: Dict[str, Any] = {}
    for name in ["speed_hz", "hot_spots", "branch", "sigma", "im", "growth_per_s", "frequency_hz", "certified"]:
        if name == "branch":
            columns[name] = names[numpy.frombuffer(raw[name], dtype=numpy.uint8)]
        elif name == "certified":
            columns[name] = numpy.frombuffer(raw[name], dtype=numpy.uint8).astype(bool)
        else:
            columns[name] = numpy.frombuffer(raw[name], dtype=dtypes[name])
    return columns


class Result:
    """A finished sweep or study directory.

    A sweep: ``bands`` (bands.json's bands), ``summary`` (summary.json),
    ``roots`` (every root: pandas DataFrame, else polars, else a dict of
    numpy arrays; columns as roots.csv), ``critical_speeds`` and ``peaks``
    (frames). A study: ``study`` (study.json), ``bands`` (study.csv's rows:
    one per set, hot-spot number and series, with the varied parameters),
    ``sets`` (one Result per parameter set), ``summary`` (each set's),
    ``roots`` (every set's, with a ``set`` column).
    """

    def __init__(self, path: Path) -> None:
        self.path = Path(path)
        self.is_study = (self.path / "study.json").exists()
        self._roots: Any = None
        if self.is_study:
            doc = _native.read_study(os.fspath(self.path))
            self.study: Optional[Dict[str, Any]] = doc["study"]
            self.columns: List[str] = doc["columns"]
            self.bands: List[Dict[str, Any]] = doc["rows"]
            self.sets: List[Result] = [Result(self.path / s["dir"]) for s in doc["study"]["sets"]]
            self.summary: Any = [s.summary for s in self.sets]
            self._critical: List[Dict[str, Any]] = []
            self._peaks: List[Dict[str, Any]] = []
            for index, s in enumerate(self.sets):
                self._critical += [dict(r, set=index) for r in s._critical]
                self._peaks += [dict(r, set=index) for r in s._peaks]
        else:
            doc = _native.read_sweep(os.fspath(self.path))
            self.study = None
            self.columns = []
            self.sets = []
            self.bands = doc["bands"]["bands"]
            self.bands_file: Dict[str, Any] = doc["bands"]
            self.summary = doc["summary"]
            self._critical = doc["critical_speeds"]
            self._peaks = doc["peaks"]

    @property
    def roots(self) -> Any:
        """Every root of roots.csv (or roots.parquet), read on first use."""
        if self._roots is None:
            if self.is_study:
                import numpy

                parts = [_roots_columns(s.path) for s in self.sets]
                columns = {"set": numpy.concatenate([numpy.full(len(p["sigma"]), i, dtype="<u4") for i, p in enumerate(parts)])}
                for name in parts[0] if parts else []:
                    columns[name] = numpy.concatenate([p[name] for p in parts])
                self._roots = _frame(columns)
            else:
                self._roots = _frame(_roots_columns(self.path))
        return self._roots

    @property
    def critical_speeds(self) -> Any:
        """The unstable intervals of every band (critical_speeds.csv's rows): from_hz, to_hz in Hz (None at a grid end)."""
        names = ["hot_spots", "branch", "from_hz", "to_hz"] + (["set"] if self.is_study else [])
        return _records_frame(self._critical, names)

    @property
    def peaks(self) -> Any:
        """The growth peaks of every band (peaks.csv's rows): speed_hz, growth_per_s (1/s), frequency_hz."""
        names = ["hot_spots", "branch", "speed_hz", "growth_per_s", "frequency_hz", "is_global", "at_grid_edge"]
        return _records_frame(self._peaks, names + (["set"] if self.is_study else []))

    def __repr__(self) -> str:
        kind = f"study of {len(self.sets)} sets" if self.is_study else f"sweep, {len(self.bands)} bands"
        return f"judder.Result({str(self.path)!r}: {kind})"
