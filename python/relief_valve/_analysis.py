"""Simulation and the thesis's analyses, as NumPy arrays."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import _native
from ._options import (
    _DEFAULTS,
    THESIS_SECTION,
    Params,
    RegimeOptions,
    Solver,
    params_dict,
    solver_dict,
)

#: Names of the event kinds, by their code in ``Trajectory.events["kind_code"]``.
EVENT_KINDS: Tuple[str, ...] = tuple(_DEFAULTS["event_kinds"])


def table(columns: Sequence[Tuple[str, str, Any]]) -> np.ndarray:
    """A structured array from the native ``(name, dtype, bytes)`` columns, bits unchanged."""
    arrays = [
        (name, np.array(payload, dtype=object) if dtype == "O" else np.frombuffer(payload, dtype=dtype))
        for name, dtype, payload in columns
    ]
    n = len(arrays[0][1]) if arrays else 0
    out = np.empty(n, dtype=[(name, a.dtype) for name, a in arrays])
    for name, a in arrays:
        out[name] = a
    return out


@dataclass(frozen=True)
class Trajectory:
    """A simulated run.

    samples: structured array ``time, lift, velocity, pressure, valve_flow`` (float64) and
    ``mode`` (uint8: 0 flight, 1 stick), empty when run without ``dt``; events: structured
    array ``time, kind_code (uint8), kind (str), lift, velocity, pressure`` — the state just
    before each impact, bypass, settle or release; counts: events, steps and evaluations;
    final_time, final_state ``(lift, velocity, pressure)``, final_mode.
    """

    samples: np.ndarray
    events: np.ndarray
    counts: Dict[str, int]
    final_time: float
    final_state: Tuple[float, float, float]
    final_mode: str


def simulate(
    params: Optional[Params] = None,
    *,
    t_end: float,
    dt: Optional[float] = 0.001,
    solver: Optional[Solver] = None,
    initial: Optional[Tuple[float, float, float]] = None,
) -> Trajectory:
    """Simulates from ``initial`` (default: release ``(0, 0, δ)``) to ``t_end``.

    The same run as ``valve simulate --t-end T --dt DT --output … --events …``, bit for bit.
    ``dt=None`` keeps no samples (events only). Releases the GIL while it runs.
    """
    out = _native.simulate(params_dict(params), solver_dict(solver), float(t_end), dt, initial)
    events = table(out["events"])
    names = np.array(EVENT_KINDS)
    full = np.empty(
        len(events),
        dtype=[
            ("time", "<f8"),
            ("kind_code", "u1"),
            ("kind", "U7"),
            ("lift", "<f8"),
            ("velocity", "<f8"),
            ("pressure", "<f8"),
        ],
    )
    for name in ("time", "lift", "velocity", "pressure"):
        full[name] = events[name]
    full["kind_code"] = events["kind"]
    full["kind"] = names[events["kind"]] if len(events) else []
    return Trajectory(
        samples=table(out["samples"]),
        events=full,
        counts=dict(out["counts"]),
        final_time=out["final_time"],
        final_state=tuple(out["final_state"]),
        final_mode=out["final_mode"],
    )


def orbit(
    params: Optional[Params] = None, *, solver: Optional[Solver] = None, max_time: float = 100.0
) -> Dict[str, Any]:
    """The complete-chatter orbit from release to the next release, as ``valve orbit``:
    ``kind, period, stick_time, impacts, bypass_time, chatter_end_time, max_lift,
    pressure_min, pressure_max``."""
    return dict(_native.orbit(params_dict(params), solver_dict(solver), float(max_time)))


def border(
    params: Optional[Params] = None,
    *,
    q_lo: float = 0.014,
    q_hi: float = 0.0205,
    tol: float = 1e-10,
    section: float = THESIS_SECTION,
    solver: Optional[Solver] = None,
) -> Dict[str, Any]:
    """The border orbit ``q_c`` (stick time → 0) by bisection in ``[q_lo, q_hi]``, as
    ``valve border``: ``q_c, bracket, iterations, tolerance, stick_time_lo, impacts_lo,
    impacts_hi, section_point (time, lift, velocity)``."""
    return dict(
        _native.border(
            params_dict(params), solver_dict(solver), float(section), float(q_lo), float(q_hi), float(tol)
        )
    )


def poincare(
    params: Optional[Params] = None,
    *,
    section: float = THESIS_SECTION,
    transient: int = _DEFAULTS["transient"],
    samples: int = _DEFAULTS["samples"],
    max_return_time: float = _DEFAULTS["max_return_time"],
    solver: Optional[Solver] = None,
) -> np.ndarray:
    """The kept crossings of the falling section ``pressure = section`` from release, as
    ``valve poincare --output``: structured array ``index, time, lift, velocity, impacts,
    complete_chatter``, bit for bit."""
    return table(
        _native.poincare(
            params_dict(params),
            solver_dict(solver),
            float(section),
            int(transient),
            int(samples),
            float(max_return_time),
        )
    )


@dataclass(frozen=True)
class Bifurcation:
    """A brute-force bifurcation diagram: ``points`` (structured array ``value, index, time,
    lift, velocity, impacts, complete_chatter``, one row per kept section point) and the
    values that failed with their errors."""

    param: str
    points: np.ndarray
    failures: List[Tuple[float, str]]


def bifurcation(
    param: str,
    values: Sequence[float],
    params: Optional[Params] = None,
    *,
    section: float = THESIS_SECTION,
    transient: int = 300,
    samples: int = 100,
    max_return_time: float = _DEFAULTS["max_return_time"],
    continuation: bool = False,
    chains: int = 1,
    solver: Optional[Solver] = None,
) -> Bifurcation:
    """Section points against ``param`` (``"q"``, ``"delta"`` or ``"r"``) over ``values``, in
    parallel on all cores, as ``valve bifurcation``."""
    points, failures = _native.bifurcation(
        params_dict(params),
        solver_dict(solver),
        param,
        [float(v) for v in np.asarray(values, dtype=float).ravel()],
        float(section),
        int(transient),
        int(samples),
        float(max_return_time),
        bool(continuation),
        int(chains),
    )
    return Bifurcation(param=param, points=table(points), failures=list(failures))


@dataclass(frozen=True)
class Regime:
    """The regime of one point: ``kind`` (one of ``REGIME_KINDS``), ``period`` (returns per
    period, or None), ``impacts`` (per period when periodic, else over the kept returns),
    ``distinct_points`` (among the kept returns) and ``error`` (why it is unresolved)."""

    kind: str
    code: int
    period: Optional[int]
    impacts: int
    distinct_points: int
    error: Optional[str]


def regime(
    params: Optional[Params] = None,
    *,
    options: Optional[RegimeOptions] = None,
    solver: Optional[Solver] = None,
) -> Regime:
    """Classifies the steady state reached from release at ``params``."""
    r = _native.regime(params_dict(params), solver_dict(solver), (options or RegimeOptions()).as_dict())
    return Regime(**r)
