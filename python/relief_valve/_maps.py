"""Regime maps over a grid of two parameters, on all local cores (rayon) or as Dask tasks.

The grid's points are numbered row by row (x fastest) and cut into chunks whose size depends
only on the number of points (the same cut as ``valve regimes``). Every point is classified on
its own, so the Dask map equals the local one bit for bit, whichever worker ran which chunk and
however often a chunk was recomputed after a worker died.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import _native
from ._analysis import table
from ._options import _DEFAULTS, Params, RegimeOptions, Solver, params_dict, solver_dict

#: ``(code, name, legend label, (r, g, b))`` of every regime kind, in code order.
REGIME_KINDS: Tuple[Tuple[int, str, str, Tuple[int, int, int]], ...] = tuple(
    tuple(k) for k in _DEFAULTS["regime_kinds"]
)

#: One axis: ``(parameter, first value, last value, number of values)``.
Axis = Tuple[str, float, float, int]
Progress = Callable[[int, int], None]

_COLUMNS = ("code", "period", "impacts", "distinct_points")


def _spec(
    x: Axis, y: Axis, params: Optional[Params], solver: Optional[Solver], options: Optional[RegimeOptions]
) -> Dict[str, Any]:
    def axis(a: Axis) -> Tuple[str, float, float, int]:
        name, lo, hi, n = a
        return (str(name), float(lo), float(hi), int(n))

    return {
        "x": axis(x),
        "y": axis(y),
        "params": params_dict(params),
        "solver": solver_dict(solver),
        "regime": (options or RegimeOptions()).as_dict(),
    }


def _arrays(columns: Sequence[Tuple[str, str, Any]]) -> Dict[str, np.ndarray]:
    t = table(columns)
    return {name: np.ascontiguousarray(t[name]) for name in t.dtype.names or ()}


def regime_chunk(spec: Dict[str, Any], start: int, stop: int) -> Dict[str, np.ndarray]:
    """The regimes of points ``start:stop`` of a map (one task; releases the GIL)."""
    return _arrays(_native.regime_chunk(spec, start, stop))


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
        same = lambda a, b: a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()
        return (
            self.spec == other.spec
            and all(same(getattr(self, c), getattr(other, c)) for c in _COLUMNS + ("x", "y"))
            and list(self.error.ravel()) == list(other.error.ravel())
        )

    def _columns(self) -> Dict[str, Any]:
        cols: Dict[str, Any] = {c: getattr(self, c).tobytes() for c in _COLUMNS}
        cols["error"] = list(self.error.ravel())
        return cols

    def border_curve(self, n: int = 9) -> List[Dict[str, Any]]:
        """The border orbit ``q_c(δ)`` at ``n`` rows of a (q, δ) map spread over its δ axis, each
        by bisection in the map's q range, with where the map's complete chatter ends in that
        row: dicts ``iy, delta, q_c, error, map_edge (last complete-chatter q, next q),
        on_edge``. The curve to draw is ``[(b["q_c"], b["delta"]) for b in ... if b["q_c"]]``."""
        return list(_native.border_curve(self.spec, self._columns(), int(n)))

    def to_csv(self, path: Optional[str] = None) -> str:
        """The CSV ``valve regimes --output`` writes (written to ``path`` if given)."""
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
                ("distinct_points", "<u4"),
                ("error", object),
            ],
        )
        t["ix"], t["iy"] = ix, iy
        t[self.x_name], t[self.y_name] = self.x[ix], self.y[iy]
        t["code"], t["kind"] = self.code.ravel(), self.kind.ravel()
        for c in ("period", "impacts", "distinct_points", "error"):
            t[c] = getattr(self, c).ravel()
        return t

    def to_parquet(self, path: str) -> None:
        """The table of ``to_table`` as Parquet (needs ``pyarrow``)."""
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
        svg = _native.regime_map_svg(
            self.spec, self._columns(), [tuple(map(float, p)) for p in curve] if curve else None, label or None
        )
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
        """A PNG of the map with a legend, drawn by matplotlib (Agg, its own fonts)."""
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
        ax.set_xlabel(self.x_name)
        ax.set_ylabel(self.y_name)
        ny, nx = self.code.shape
        ax.set_title(f"Regimes from release, {nx} × {ny} points")
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9)
        fig.tight_layout()
        fig.savefig(path, dpi=dpi)
        plt.close(fig)


def _edges(v: np.ndarray) -> np.ndarray:
    if len(v) < 2:
        half = max(abs(float(v[0])), 1e-12) * 1e-3
        return np.array([v[0] - half, v[0] + half])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])


def _assemble(spec: Dict[str, Any], parts: Sequence[Dict[str, np.ndarray]], backend: str, wall: float) -> RegimeMap:
    xs, ys = _native.regime_map_axes(spec)
    shape = (len(ys), len(xs))
    cols = {
        c: np.concatenate([p[c] for p in parts]).reshape(shape) for c in _COLUMNS + ("error",)
    }
    return RegimeMap(
        spec=spec,
        x=np.array(xs, dtype=np.float64),
        y=np.array(ys, dtype=np.float64),
        backend=backend,
        wall_time_s=wall,
        **cols,
    )


def _dask_parts(spec: Dict[str, Any], client: Any, total: int, progress: Optional[Progress]) -> List[Dict[str, np.ndarray]]:
    from distributed import as_completed

    chunks = _native.chunk_ranges(total)
    # Pure tasks with keys from the spec: a lost result is recomputed by the scheduler from
    # the same inputs, and a resubmitted map reuses what is still in memory.
    from dask.base import tokenize

    token = tokenize(spec)
    futures = [
        client.submit(regime_chunk, spec, a, b, key=f"relief-valve-regimes-{token}-{a}")
        for a, b in chunks
    ]
    sizes = {f.key: b - a for f, (a, b) in zip(futures, chunks)}
    done = 0
    for f in as_completed(futures):
        done += sizes[f.key]
        if progress is not None:
            progress(done, total)
    return client.gather(futures)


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
    total)`` is called as chunks finish. Bad input (an empty or reversed range, NaN, a
    parameter out of its domain, more than ``MAX_POINTS_UNFORCED`` points on one machine
    without ``force``) raises ``ValueError`` before any point is simulated.
    """
    import time

    spec = _spec(x, y, params, solver, options)
    if backend == "local":
        total = _native.check_regime_map(spec, force)
        started = time.perf_counter()
        callback = None if progress is None else (lambda done: progress(done, total))
        parts = [_arrays(_native.regime_map(spec, force, callback))]
    elif backend == "dask":
        if client is None:
            raise ValueError('backend "dask" needs a client (a distributed.Client)')
        # A cluster is not one machine: the point limit applies to the local backend only.
        total = _native.check_regime_map(spec, True)
        started = time.perf_counter()
        parts = _dask_parts(spec, client, total, progress)
    else:
        raise ValueError(f'unknown backend {backend!r}: "local" or "dask"')
    return _assemble(spec, parts, backend, time.perf_counter() - started)
