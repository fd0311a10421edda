"""Regime maps over a grid of two parameters, on all local cores (rayon) or as Dask tasks.

The grid's points are numbered row by row (x fastest) and cut into chunks whose size depends
only on the number of points (the same cut as ``valve regimes``). Every point is classified on
its own, so the Dask map equals the local one bit for bit, whichever worker ran which chunk and
however often a chunk was recomputed after a worker died.

The SI plane (``si_regime_map``) maps the valve of an SI parameter file over pump flow (m³/s)
and set pressure (Pa), each point through the exact scaling onto the dimensionless model (its
shape included), with the same chunks and backends: it equals ``valve regimes --params FILE
--x flow --y set_pressure`` bit for bit.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any, Callable, ClassVar, Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import _args, _native
from ._analysis import table
from ._options import _DEFAULTS, Params, RegimeOptions, Solver, params_dict, regime_dict, solver_dict

#: ``(code, name, legend label, (r, g, b))`` of every regime kind, in code order.
REGIME_KINDS: Tuple[Tuple[int, str, str, Tuple[int, int, int]], ...] = tuple(
    tuple(k) for k in _DEFAULTS["regime_kinds"]
)

#: One axis: ``(parameter, first value, last value, number of values)``.
Axis = Tuple[str, float, float, int]
Progress = Callable[[int, int], None]

_COLUMNS = ("code", "period", "impacts", "distinct_points")


_PARAMS = ("q", "delta", "r")
_SPEC_KEYS = ("x", "y", "params", "solver", "regime")


def _axis(name: str, a: Any) -> Tuple[str, float, float, int]:
    """One axis, checked for types and size (the library checks its range)."""
    param = lambda k, v: _args.text(k, v, _PARAMS)  # noqa: E731
    n = lambda k, v: _args.count(k, v, 0, _args.MAX_MAP_POINTS)  # noqa: E731
    return _args.pair(name, a, (param, _args.real, _args.real, n))  # type: ignore[return-value]


def _spec(
    x: Axis,
    y: Axis,
    params: Optional[Params],
    solver: Optional[Solver],
    options: Optional[RegimeOptions],
    where: str = "",
) -> Dict[str, Any]:
    """A map's plain-value spec (what a Dask task carries), its types and size checked."""
    spec = {
        "x": _axis(f"{where}x", x),
        "y": _axis(f"{where}y", y),
        "params": params_dict(params),
        "solver": solver_dict(solver),
        "regime": regime_dict(options),
    }
    points = spec["x"][3] * spec["y"][3]
    if points > _args.MAX_MAP_POINTS:
        raise _args.outside(
            f"{where}x[3] × {where}y[3]", points, f"points <= {_args.MAX_MAP_POINTS:.0e}", "the arrays and tasks of a map"
        )
    return spec


def checked_spec(spec: Any) -> Dict[str, Any]:
    """A spec as ``_spec`` makes it, from anything a caller passes."""
    d = _args.fields("spec", spec, _SPEC_KEYS)
    missing = [k for k in _SPEC_KEYS if k not in d]
    if missing:
        raise ValueError(f"spec has no {', '.join(map(repr, missing))}: the keys are {', '.join(_SPEC_KEYS)}")
    parts = []
    for key, cls in (("params", Params), ("solver", Solver), ("regime", RegimeOptions)):
        name = f"spec[{key!r}]"
        values = _args.fields(name, d[key], [f.name for f in dataclasses.fields(cls)])
        with _args.about(name):
            parts.append(cls(**values))
    return _spec(d["x"], d["y"], *parts, where="spec: ")


def _check_map(spec: Dict[str, Any], force: bool) -> int:
    """The library's check of a map (axes, every point's parameters, size unless forced), its
    message about the axis it concerns when one axis alone is refused; the number of points."""
    try:
        return _native.check_regime_map(spec, force)
    except ValueError as whole:
        if spec["x"][0] != spec["y"][0]:
            for name, other in (("x", "y"), ("y", "x")):
                param = spec[other][0]
                value = spec["params"][param]
                try:
                    _native.check_regime_map(dict(spec, **{other: (param, value, value, 1)}), True)
                except ValueError as e:
                    raise ValueError(_args.blame(name, str(e))) from None
        raise ValueError(str(whole)) from None


def _returns_of(spec: Dict[str, Any]) -> int:
    r = spec["regime"]
    return int(r["transient"]) + int(r["samples"])


def _arrays(columns: Sequence[Tuple[str, str, Any]]) -> Dict[str, np.ndarray]:
    t = table(columns)
    return {name: np.ascontiguousarray(t[name]) for name in t.dtype.names or ()}


def regime_chunk(spec: Dict[str, Any], start: int, stop: int) -> Dict[str, np.ndarray]:
    """The regimes of points ``start:stop`` of a map (one task; releases the GIL)."""
    spec = checked_spec(spec)
    points = spec["x"][3] * spec["y"][3]
    start = _args.count("start", start, 0, points)
    stop = _args.count("stop", stop, start, points)
    try:
        return _arrays(_native.regime_chunk(spec, start, stop))
    except ValueError:
        _check_map(spec, True)  # names the axis the refusal is about (each task checks once)
        raise


@dataclass
class RegimeMap:
    """A regime map: per point (arrays of shape ``(ny, nx)``, row ``iy`` at ``y[iy]``)
    ``code`` (uint8, see ``REGIME_KINDS``), ``period`` (uint32, 0 for none), ``impacts``
    (uint64), ``distinct_points`` (uint32) and ``error`` (object: str or None)."""

    spec: Dict[str, Any]
    x: np.ndarray
    y: np.ndarray
    code: np.ndarray
    period: np.ndarray
    impacts: np.ndarray
    distinct_points: np.ndarray
    error: np.ndarray
    backend: str = "local"
    wall_time_s: float = field(default=float("nan"), compare=False)

    #: The per-point columns besides ``error``, in their order.
    _column_names: ClassVar[Tuple[str, ...]] = _COLUMNS

    def _checked_spec(self, spec: Any) -> Dict[str, Any]:
        return checked_spec(spec)

    def _axes(self) -> Tuple[List[float], List[float]]:
        return _native.regime_map_axes(self.spec)

    def _labels(self) -> Tuple[str, str, str]:
        """The x and y axis labels and the title of a figure."""
        ny, nx = self.code.shape
        return self.x_name, self.y_name, f"Regimes from release, {nx} × {ny} points"

    def __post_init__(self) -> None:
        self.spec = self._checked_spec(self.spec)
        xs, ys = self._axes()
        shape = (len(ys), len(xs))
        dtypes = {"code": np.uint8, "period": np.uint32, "impacts": np.uint64, "distinct_points": np.uint32,
                  "stop_impacts": np.uint64}
        for name, dtype, want in (
            ("x", np.float64, (len(xs),)),
            ("y", np.float64, (len(ys),)),
            *((c, dtypes[c], shape) for c in self._column_names),
            ("error", np.object_, shape),
        ):
            a = getattr(self, name)
            if not (isinstance(a, np.ndarray) and a.dtype == dtype and a.shape == want):
                got = f"{a.dtype} array of shape {a.shape}" if isinstance(a, np.ndarray) else type(a).__name__
                raise ValueError(f"RegimeMap.{name} must be a {np.dtype(dtype)} array of shape {want}, not {got}")
        self.backend = _args.text("backend", self.backend, ("local", "dask"))

    @property
    def x_name(self) -> str:
        return self.spec["x"][0]

    @property
    def y_name(self) -> str:
        return self.spec["y"][0]

    @property
    def kind(self) -> np.ndarray:
        """The regime names, shape ``(ny, nx)``."""
        return np.array([k[1] for k in REGIME_KINDS])[self.code]

    def counts(self) -> Dict[str, int]:
        """Points of each kind that occurs."""
        codes, n = np.unique(self.code, return_counts=True)
        return {REGIME_KINDS[c][1]: int(k) for c, k in zip(codes, n)}

    def identical(self, other: "RegimeMap") -> bool:
        """Same grid and the same regime at every point, bit for bit."""
        _args.instance("other", other, RegimeMap, optional=False)
        same = lambda a, b: a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()
        return (
            self.spec == other.spec
            and type(self) is type(other)
            and all(same(getattr(self, c), getattr(other, c)) for c in self._column_names + ("x", "y"))
            and list(self.error.ravel()) == list(other.error.ravel())
        )

    def _columns(self) -> Dict[str, Any]:
        cols: Dict[str, Any] = {c: getattr(self, c).tobytes() for c in self._column_names}
        cols["error"] = list(self.error.ravel())
        return cols

    def border_curve(self, n: int = 9) -> List[Dict[str, Any]]:
        """The border orbit ``q_c(δ)`` at ``n`` rows of a (q, δ) map spread over its δ axis, each
        by bisection in the map's q range, with where the map's complete chatter ends in that
        row: dicts ``iy, delta, q_c, error, map_edge (last complete-chatter q, next q),
        on_edge``. The curve to draw is ``[(b["q_c"], b["delta"]) for b in ... if b["q_c"]]``.
        ``n`` is at most the number of rows."""
        n = _args.count("n", n, 0, self.spec["y"][3], "at most one per row of the map")
        return list(_native.border_curve(self.spec, self._columns(), n))

    def to_csv(self, path: Optional[str] = None) -> str:
        """The CSV ``valve regimes --output`` writes (written to ``path`` if given)."""
        path = _args.path("path", path)
        text = _native.regime_map_csv(self.spec, self._columns())
        if path is not None:
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
        return text

    def to_table(self) -> np.ndarray:
        """One row per point: ``ix, iy, <x name>, <y name>, code, kind, period, impacts,
        distinct_points, error``."""
        ny, nx = self.code.shape
        iy, ix = np.divmod(np.arange(nx * ny), nx)
        t = np.empty(
            nx * ny,
            dtype=[
                ("ix", "<u4"),
                ("iy", "<u4"),
                (self.x_name, "<f8"),
                (self.y_name, "<f8"),
                ("code", "u1"),
                ("kind", "U20"),
                ("period", "<u4"),
                ("impacts", "<u8"),
                *((("stop_impacts", "<u8"),) if "stop_impacts" in self._column_names else ()),
                ("distinct_points", "<u4"),
                ("error", object),
            ],
        )
        t["ix"], t["iy"] = ix, iy
        t[self.x_name], t[self.y_name] = self.x[ix], self.y[iy]
        t["code"], t["kind"] = self.code.ravel(), self.kind.ravel()
        for c in self._column_names[1:] + ("error",):
            t[c] = getattr(self, c).ravel()
        return t

    def to_parquet(self, path: str) -> None:
        """The table of ``to_table`` as Parquet (needs ``pyarrow``)."""
        path = _args.path("path", path, optional=False)
        import pyarrow as pa
        import pyarrow.parquet as pq

        t = self.to_table()
        columns = {
            name: pa.array(t[name].tolist() if t[name].dtype == object else t[name])
            for name in t.dtype.names or ()
        }
        pq.write_table(pa.table(columns), path)

    def to_svg(
        self, path: Optional[str] = None, curve: Optional[Sequence[Tuple[float, float]]] = None, label: str = ""
    ) -> str:
        """The SVG map with a legend (the renderer of ``valve regimes --plot``), with an optional
        curve ``[(x, y), ...]`` drawn over it."""
        path = _args.path("path", path)
        points = _curve(curve)
        label = _args.text("label", label)
        svg = _native.regime_map_svg(self.spec, self._columns(), points or None, label or None)
        if path is not None:
            with open(path, "w", encoding="utf-8") as f:
                f.write(svg)
        return svg

    def to_png(
        self,
        path: str,
        curve: Optional[Sequence[Tuple[float, float]]] = None,
        label: str = "",
        dpi: int = 120,
    ) -> None:
        """A PNG of the map with a legend, drawn by matplotlib (Agg, its own fonts); ``dpi``
        is at most ``MAX_DPI``."""
        path = _args.path("path", path, optional=False)
        curve = _curve(curve)
        label = _args.text("label", label)
        dpi = _args.count("dpi", dpi, 1, _args.MAX_DPI, "the pixels of the figure")
        import matplotlib

        matplotlib.use("Agg")
        from matplotlib.colors import BoundaryNorm, ListedColormap
        from matplotlib.patches import Patch
        import matplotlib.pyplot as plt

        colours = [tuple(c / 255 for c in k[3]) for k in REGIME_KINDS]
        cmap = ListedColormap(colours)
        norm = BoundaryNorm(np.arange(len(colours) + 1) - 0.5, len(colours))
        fig, ax = plt.subplots(figsize=(9.5, 6.5))
        ax.pcolormesh(_edges(self.x), _edges(self.y), self.code, cmap=cmap, norm=norm, shading="flat")
        handles: List[Any] = [
            Patch(facecolor=colours[c], label=REGIME_KINDS[c][2]) for c in sorted(set(self.code.ravel().tolist()))
        ]
        if curve:
            cx, cy = zip(*curve)
            (line,) = ax.plot(cx, cy, "o-", color="black", mfc="white", lw=2, label=label or "curve")
            handles.append(line)
        x_label, y_label, title = self._labels()
        ax.set_xlabel(x_label)
        ax.set_ylabel(y_label)
        ax.set_title(title)
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9)
        fig.tight_layout()
        fig.savefig(path, dpi=dpi)
        plt.close(fig)


def _curve(curve: Any) -> List[Tuple[float, float]]:
    """A curve ``[(x, y), ...]`` of finite points, or [] for None."""
    if curve is None:
        return []
    if isinstance(curve, np.ndarray):
        curve = curve.tolist()
    if not isinstance(curve, Sequence) or isinstance(curve, (str, bytes)):
        raise _args.wrong_type("curve", "a sequence of (x, y) points", curve)
    if len(curve) > _args.MAX_CURVE_POINTS:
        raise _args.outside("len(curve)", len(curve), f"len(curve) <= {_args.MAX_CURVE_POINTS:.0e}")
    return [_args.pair(f"curve[{i}]", p, (_args.finite, _args.finite)) for i, p in enumerate(curve)]  # type: ignore[misc]


def _edges(v: np.ndarray) -> np.ndarray:
    if len(v) < 2:
        half = max(abs(float(v[0])), 1e-12) * 1e-3
        return np.array([v[0] - half, v[0] + half])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])


def _assemble(
    spec: Dict[str, Any],
    parts: Sequence[Dict[str, np.ndarray]],
    backend: str,
    wall: float,
    cls: type = RegimeMap,
    axes: Callable[[Dict[str, Any]], Tuple[List[float], List[float]]] = _native.regime_map_axes,
) -> Any:
    xs, ys = axes(spec)
    shape = (len(ys), len(xs))
    cols = {
        c: np.concatenate([p[c] for p in parts]).reshape(shape) for c in cls._column_names + ("error",)
    }
    return cls(
        spec=spec,
        x=np.array(xs, dtype=np.float64),
        y=np.array(ys, dtype=np.float64),
        backend=backend,
        wall_time_s=wall,
        **cols,
    )


def _dask_parts(
    spec: Dict[str, Any],
    client: Any,
    total: int,
    progress: Optional[Progress],
    task: Callable[..., Dict[str, np.ndarray]] = None,  # type: ignore[assignment]
    name: str = "relief-valve-regimes",
) -> List[Dict[str, np.ndarray]]:
    from distributed import as_completed

    task = regime_chunk if task is None else task
    chunks = _native.chunk_ranges(total)
    # Pure tasks with keys from the spec: a lost result is recomputed by the scheduler from
    # the same inputs, and a resubmitted map reuses what is still in memory.
    from dask.base import tokenize

    token = tokenize(spec)
    futures = [
        client.submit(task, spec, a, b, key=f"{name}-{token}-{a}")
        for a, b in chunks
    ]
    sizes = {f.key: b - a for f, (a, b) in zip(futures, chunks)}
    done = 0
    try:
        for f in as_completed(futures):
            done += sizes[f.key]
            if progress is not None:
                progress(done, total)
        return client.gather(futures)
    except BaseException:
        # A failing progress callback (or an interrupt) ends the map: its tasks are not left
        # running on the cluster.
        client.cancel(futures)
        raise


def regime_map(
    x: Axis,
    y: Axis,
    params: Optional[Params] = None,
    *,
    options: Optional[RegimeOptions] = None,
    solver: Optional[Solver] = None,
    backend: str = "local",
    client: Any = None,
    force: bool = False,
    progress: Optional[Progress] = None,
) -> RegimeMap:
    """The regime of every point of the grid ``x × y``; each axis is ``(parameter, first,
    last, n)`` with the parameter one of ``"q"``, ``"delta"``, ``"r"``; the other parameters
    come from ``params``.

    backend ``"local"`` runs on all cores of this machine (rayon, GIL released); ``"dask"``
    runs the chunks as tasks on the cluster ``client`` (a ``distributed.Client``; the package
    must be installed on its workers). Both give the same map bit for bit. ``progress(done,
    total)`` is called as chunks finish; an exception it raises ends the map and propagates.
    Bad input (an empty or reversed range, NaN, a parameter out of its domain, more than
    ``MAX_POINTS_UNFORCED`` points on one machine without ``force``, more than
    ``MAX_MAP_POINTS`` points, more section returns in all than ``MAX_RETURNS_ONE_MACHINE``
    locally or ``MAX_RETURNS_CLUSTER`` on a cluster; a client or ``force`` where they have no
    effect) raises ``ValueError`` before any point is simulated.
    """
    spec = _spec(x, y, params, solver, options)
    backend = _args.text("backend", backend, ("local", "dask"))
    force = _args.flag("force", force)
    progress = _args.callback("progress", progress)
    parts, seconds = _run_backend(spec, backend, force, progress, client, _check_map, _native.regime_map)
    return _assemble(spec, parts, backend, seconds)



# ---------------------------------------------------------------------------------------
# The SI plane: flow × set pressure of an SI valve (hydraulics.md §1, §6).

#: The quantities of the SI plane's axes, with their units.
SI_AXES: Dict[str, str] = {"flow": "m3/s", "set_pressure": "Pa"}
_SI_LABELS = {"flow": "pump flow Q (m³/s)", "set_pressure": "set pressure p_set (Pa)"}
_SI_SPEC_KEYS = ("valve", "x", "y", "solver", "regime")


def _si_axis(name: str, a: Any) -> Tuple[str, float, float, int]:
    """One SI axis, checked for types and size (the library checks its range)."""
    quantity = lambda k, v: _args.text(k, v, tuple(SI_AXES))  # noqa: E731
    n = lambda k, v: _args.count(k, v, 0, _args.MAX_MAP_POINTS)  # noqa: E731
    return _args.pair(name, a, (quantity, _args.real, _args.real, n))  # type: ignore[return-value]


def _si_spec(
    valve: Tuple[str, bool], x: Any, y: Any, solver: Optional[Solver], options: Optional[RegimeOptions],
    where: str = "",
) -> Dict[str, Any]:
    """The plain-value spec of an SI map; ``valve`` is the file's text and whether it is JSON
    (the library checks the text when it builds the plane)."""
    spec = {
        "valve": valve,
        "x": _si_axis(f"{where}x", x),
        "y": _si_axis(f"{where}y", y),
        "solver": solver_dict(solver),
        "regime": regime_dict(options),
    }
    points = spec["x"][3] * spec["y"][3]
    if points > _args.MAX_MAP_POINTS:
        raise _args.outside(
            f"{where}x[3] × {where}y[3]", points, f"points <= {_args.MAX_MAP_POINTS:.0e}", "the arrays and tasks of a map"
        )
    return spec


def checked_si_spec(spec: Any) -> Dict[str, Any]:
    """An SI map's spec as ``_si_spec`` makes it, from anything a caller passes."""
    d = _args.fields("spec", spec, _SI_SPEC_KEYS)
    missing = [k for k in _SI_SPEC_KEYS if k not in d]
    if missing:
        raise ValueError(f"spec has no {', '.join(map(repr, missing))}: the keys are {', '.join(_SI_SPEC_KEYS)}")
    valve = d["valve"]
    if not (isinstance(valve, (tuple, list)) and len(valve) == 2 and isinstance(valve[0], str)
            and isinstance(valve[1], bool)):
        raise _args.wrong_type("spec['valve']", "a (file text, is JSON) pair", valve)
    parts = []
    for key, cls in (("solver", Solver), ("regime", RegimeOptions)):
        name = f"spec[{key!r}]"
        values = _args.fields(name, d[key], [f.name for f in dataclasses.fields(cls)])
        with _args.about(name):
            parts.append(cls(**values))
    return _si_spec((valve[0], valve[1]), d["x"], d["y"], *parts, where="spec: ")


def _si_blame(spec: Dict[str, Any], message: str) -> str:
    """The library's message, prefixed with the axis whose quantity (or range) it is about."""
    for name in ("x", "y"):
        q = spec[name][0]
        if message.startswith(f"{q} = ") or message.startswith(f"the {q} "):
            return _args.blame(name, message)
    return message


def _check_si_map(spec: Dict[str, Any], force: bool) -> int:
    try:
        return _native.check_si_regime_map(spec, force)
    except ValueError as e:
        raise ValueError(_si_blame(spec, str(e))) from None


def si_regime_chunk(spec: Dict[str, Any], start: int, stop: int) -> Dict[str, np.ndarray]:
    """The regimes of points ``start:stop`` of an SI map (one task; releases the GIL)."""
    spec = checked_si_spec(spec)
    points = spec["x"][3] * spec["y"][3]
    start = _args.count("start", start, 0, points)
    stop = _args.count("stop", stop, start, points)
    try:
        return _arrays(_native.si_regime_chunk(spec, start, stop))
    except ValueError as e:
        raise ValueError(_si_blame(spec, str(e))) from None


@dataclass
class SiRegimeMap(RegimeMap):
    """A regime map of the SI plane: as :class:`RegimeMap`, ``x`` and ``y`` in SI units (flow
    m³/s, set pressure Pa), with ``stop_impacts`` (uint64, impacts on the lift stop per
    period, or over the kept returns) beside ``impacts`` (the seat's)."""

    stop_impacts: np.ndarray = field(default=None)  # type: ignore[assignment]

    _column_names: ClassVar[Tuple[str, ...]] = _COLUMNS[:3] + ("stop_impacts",) + _COLUMNS[3:]

    def _checked_spec(self, spec: Any) -> Dict[str, Any]:
        return checked_si_spec(spec)

    def _axes(self) -> Tuple[List[float], List[float]]:
        return _native.si_regime_map_axes(self.spec)

    def _labels(self) -> Tuple[str, str, str]:
        ny, nx = self.code.shape
        return (_SI_LABELS[self.x_name], _SI_LABELS[self.y_name],
                f"Regimes from release (SI valve), {nx} × {ny} points")

    def border_curve(self, n: int = 9) -> List[Dict[str, Any]]:
        """Not of the SI plane: the border orbit is a curve of the dimensionless (q, δ) plane."""
        raise ValueError("border_curve is of the dimensionless (q, delta) plane, not of the SI plane")

    def to_csv(self, path: Optional[str] = None) -> str:
        """The CSV ``valve regimes --params FILE --x flow --y set_pressure --output`` writes:
        also ``stop_impacts`` and each point's ``kappa, delta, beta, q, y1_max``."""
        path = _args.path("path", path)
        text = _native.si_regime_map_csv(self.spec, self._columns())
        if path is not None:
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
        return text

    def to_svg(  # type: ignore[override]
        self, path: Optional[str] = None
    ) -> str:
        """The SVG map with a legend (as ``valve regimes --params --plot``)."""
        path = _args.path("path", path)
        svg = _native.si_regime_map_svg(self.spec, self._columns())
        if path is not None:
            with open(path, "w", encoding="utf-8") as f:
                f.write(svg)
        return svg


def si_regime_map(
    valve: Any,
    x: Axis,
    y: Axis,
    *,
    options: Optional[RegimeOptions] = None,
    solver: Optional[Solver] = None,
    backend: str = "local",
    client: Any = None,
    force: bool = False,
    progress: Optional[Progress] = None,
) -> SiRegimeMap:
    """The regime of every point of the SI plane of ``valve`` (an :class:`SiValve`, from
    :func:`si_valve`): each axis is ``(quantity, first, last, n)`` with the quantity
    ``"flow"`` (the pump flow into the valve's volume, m³/s) or ``"set_pressure"`` (Pa); the
    file's own pump flow and set pressure are replaced by the axes'. Each point is mapped by
    the exact scaling (hydraulics.md §2, x_ref = x0/10) onto the dimensionless model, its
    shape included, and classified there, from release: the map of ``valve regimes --params
    FILE --x flow --y set_pressure``, bit for bit, on either backend (as :func:`regime_map`).
    Bad input (a flow that is not positive, a reversed or empty range, a value out of its
    domain, an initial state in the file, a grid too large without ``force``) raises
    ``ValueError`` naming the axis, the quantity, its value and unit, before any point is
    simulated."""
    from ._si import SiValve

    valve = _args.instance("valve", valve, SiValve, optional=False)
    spec = _si_spec((valve.text, bool(valve.is_json)), x, y, solver, options)
    backend = _args.text("backend", backend, ("local", "dask"))
    force = _args.flag("force", force)
    progress = _args.callback("progress", progress)
    parts, seconds = _run_backend(
        spec, backend, force, progress, client, _check_si_map, _native.si_regime_map,
        (si_regime_chunk, "relief-valve-si-regimes"),
    )
    return _assemble(spec, parts, backend, seconds, SiRegimeMap, _native.si_regime_map_axes)


def _run_backend(spec, backend, force, progress, client, check, native_map, dask_chunk=()):
    """The points of a checked map on ``backend``: (parts, seconds). ``check(spec, force)``
    counts the points (refusing bad input), ``native_map`` runs them all locally, and
    ``dask_chunk`` names the chunk function and key prefix of the Dask tasks."""
    import time

    points = spec["x"][3] * spec["y"][3]
    if backend == "local":
        if client is not None:
            raise ValueError('client has no effect with backend "local": pass backend="dask" to use it')
        _args.returns_budget("x[3] × y[3]", points, _returns_of(spec), _args.MAX_RETURNS_ONE_MACHINE, "on one machine")
        total = check(spec, force)
        started = time.perf_counter()
        callback = None if progress is None else (lambda done: progress(done, total))
        parts = [_arrays(native_map(spec, force, callback))]
    else:
        if force:
            raise ValueError('force has no effect with backend "dask": the point limit is for one machine only')
        from distributed import Client

        if not isinstance(client, Client):
            raise _args.wrong_type("client", 'a distributed.Client with backend "dask"', client)
        _args.returns_budget("x[3] × y[3]", points, _returns_of(spec), _args.MAX_RETURNS_CLUSTER, "on a cluster")
        # A cluster is not one machine: the point limit applies to the local backend only.
        total = check(spec, True)
        started = time.perf_counter()
        parts = _dask_parts(spec, client, total, progress, *dask_chunk)
    return parts, time.perf_counter() - started
