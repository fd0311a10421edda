"""The stability chart (issue 19, hydraulics.md §8): a tank-fed SI valve on an inlet pipe over
a grid of flow × pipe length — the linear critical length ``L_c(Q)``, the regime of every point
from the open equilibrium and from chatter, the bistable region, the Hopf criticality and the
API 520 3 % line — as ``valve chart`` computes it, on all cores of this machine or as point
chunks on a Dask cluster, bit for bit the same."""

import json
import math
import os
import time
from dataclasses import dataclass
from typing import Any, Callable, Dict, List, Mapping, Optional, Tuple, Union

from . import _args, _native

Progress = Callable[[int, int], None]
ChartAxis = Tuple[float, float, int]

#: The most flows or lengths on a chart axis (as ``valve chart --nflow/--nlength``).
MAX_CHART_AXIS = 100_000


@dataclass(frozen=True)
class StabilityChart:
    """A computed chart: ``points_csv`` is ``valve chart --output``'s CSV (one row per grid
    point, flow fastest), ``curves_csv`` its ``--curves`` CSV (one row per flow)."""

    spec: Dict[str, Any]
    points_csv: str
    curves_csv: str
    backend: str
    wall_time_s: float

    def identical(self, other: "StabilityChart") -> bool:
        """The same chart, bit for bit (the CSVs print every float in its shortest exact form)."""
        return self.points_csv == other.points_csv and self.curves_csv == other.curves_csv

    def to_csv(self, path: Union[str, "os.PathLike[str]"]) -> None:
        """Writes the points CSV to ``path``."""
        _write(_args.path("path", path, optional=False), self.points_csv)

    def to_curves_csv(self, path: Union[str, "os.PathLike[str]"]) -> None:
        """Writes the per-flow curves CSV to ``path``."""
        _write(_args.path("path", path, optional=False), self.curves_csv)


def _write(path: Optional[str], text: str) -> None:
    assert path is not None
    with open(path, "w", encoding="utf-8", newline="") as f:
        f.write(text)


def _pipe(source: Any) -> Tuple[str, bool]:
    """A pipe file's text (a path: TOML, or JSON by its ``.json`` name) or a dict's JSON."""
    if isinstance(source, Mapping):
        clean: Dict[str, Any] = {}
        for k, v in source.items():
            if not isinstance(k, str):
                raise _args.wrong_type("pipe key", "a str", k)
            if isinstance(v, str):
                clean[k] = v
            else:
                x = _args.real(f"pipe: {k}", v)
                # JSON has no NaN or infinity: refused here, naming the key.
                if not math.isfinite(x):
                    raise _args.outside(f"pipe: {k}", x, f"finite {k}")
                clean[k] = int(v) if isinstance(v, int) and k == "reaches" else x
        return json.dumps(clean), True
    path = _args.path("pipe", source, optional=False)
    assert path is not None
    try:
        with open(path, encoding="utf-8") as f:
            return f.read(), path.endswith(".json")
    except OSError as e:
        raise ValueError(f"pipe: cannot read {path}: {e}") from None


def _axis(name: str, a: Any, unit: str) -> ChartAxis:
    n = lambda k, v: _args.count(k, v, 2, MAX_CHART_AXIS)  # noqa: E731
    lo, hi, count = _args.pair(name, a, (_args.finite, _args.finite, n))
    if not lo < hi:
        raise ValueError(f"{name}: the range [{lo:g}, {hi:g}] {unit} is reversed or empty: it needs from < to")
    return (lo, hi, count)


def _check(spec: Dict[str, Any], force: bool) -> int:
    """The library's checks of the whole chart (its messages name the file, the quantity, its
    value and unit), before any run; the number of points."""
    return _native.check_chart(spec, force)


def chart_chunk(spec: Dict[str, Any], start: int, stop: int) -> List[Any]:
    """The points ``start..stop`` of a chart (one Dask task; the package must be installed on
    the workers)."""
    return _native.chart_chunk(spec, start, stop)


def chart(
    valve: Any,
    pipe: Any,
    flows: ChartAxis,
    lengths: ChartAxis,
    *,
    rated_flow: Optional[float] = None,
    kick: float = 1e-3,
    steps_per_delay: int = 8,
    cycles: float = 80.0,
    hopf: bool = True,
    backend: str = "local",
    client: Any = None,
    force: bool = False,
    progress: Optional[Progress] = None,
) -> StabilityChart:
    """The stability chart of ``valve`` (an :class:`SiValve`, from :func:`si_valve`; its volume
    and pump flow are not used) on the pipe ``pipe`` (a pipe file's path, TOML or JSON by its
    ``.json`` name, or a dict of its keys; the chart's lengths replace its length and keep its
    reach length), over ``flows = (from, to, n)`` (m³/s) × ``lengths = (from, to, n)`` (m):
    ``valve chart --params --pipe --flows --lengths --nflow --nlength`` bit for bit.
    ``rated_flow`` (m³/s, default the largest flow) is the API 520 3 % rule's; ``kick``,
    ``steps_per_delay``, ``cycles`` and ``hopf`` are the command's ``--kick``,
    ``--steps-per-delay``, ``--cycles`` and ``not --no-hopf``.

    backend ``"local"`` runs on all cores (rayon, GIL released; ``progress(total, total)`` once
    at the end); ``"dask"`` runs point chunks on ``client`` (``progress(done, total)`` as chunks
    finish; a lost worker costs only its chunks). An exception raised by ``progress`` ends the
    chart and propagates. Bad input (a reversed range, a flow at which the valve cannot open, a
    pipe shorter than a reach, a grid over 6400 points without ``force`` locally) raises
    ``ValueError`` before any point is simulated."""
    from ._si import SiValve

    valve = _args.instance("valve", valve, SiValve, optional=False)
    pipe_text = _pipe(pipe)
    flows = _axis("flows", flows, "m3/s")
    lengths = _axis("lengths", lengths, "m")
    if rated_flow is not None:
        rated_flow = _args.finite("rated_flow", rated_flow)
        if rated_flow <= 0:
            raise _args.outside("rated_flow", rated_flow, "rated_flow > 0 m3/s")
    spec: Dict[str, Any] = {
        "valve": (valve.text, bool(valve.is_json)),
        "pipe": pipe_text,
        "flows": flows,
        "lengths": lengths,
        "rated_flow": rated_flow,
        "kick": _args.interval("kick", kick, -1.0, 1.0),
        "steps_per_delay": _args.count("steps_per_delay", steps_per_delay, 2, 10_000),
        "cycles": _args.interval("cycles", cycles, 8.0, 1e5),
        "hopf": _args.flag("hopf", hopf),
    }
    backend = _args.text("backend", backend, ("local", "dask"))
    force = _args.flag("force", force)
    progress = _args.callback("progress", progress)
    if backend == "local":
        if client is not None:
            raise ValueError('client has no effect with backend "local": pass backend="dask" to use it')
        total = _check(spec, force)
        started = time.perf_counter()
        points_csv, curves_csv = _native.chart_local(spec, force)
        if progress is not None:
            progress(total, total)
    else:
        if force:
            raise ValueError('force has no effect with backend "dask": the point limit is for one machine only')
        from distributed import Client

        if not isinstance(client, Client):
            raise _args.wrong_type("client", 'a distributed.Client with backend "dask"', client)
        total = _check(spec, True)
        started = time.perf_counter()
        from ._maps import _dask_parts

        parts = _dask_parts(spec, client, total, progress, chart_chunk, "relief-valve-chart")  # type: ignore[arg-type]
        points = [p for part in parts for p in part]
        points_csv, curves_csv = _native.chart_assemble(spec, points)
    return StabilityChart(spec, points_csv, curves_csv, backend, time.perf_counter() - started)
