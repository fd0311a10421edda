"""Simulation and the thesis's analyses, as NumPy arrays."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import _args, _native
from ._options import (
    _DEFAULTS,
    THESIS_SECTION,
    Params,
    RegimeOptions,
    Solver,
    params_dict,
    regime_dict,
    solver_dict,
)

#: Names of the event kinds, by their code in ``Trajectory.events["kind_code"]``.
EVENT_KINDS: Tuple[str, ...] = tuple(_DEFAULTS["event_kinds"])
#: Names of the samples' modes, by their code in ``Trajectory.samples["mode"]``: flight,
#: resting on the seat (``"stick"``), resting on the lift stop (``"stick at stop"``).
MODES: Tuple[str, ...] = tuple(_DEFAULTS["mode_names"])
#: Names of the constraint surfaces, by their code in ``Trajectory.events["surface_code"]``.
SURFACES: Tuple[str, ...] = ("seat", "stop")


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
    ``mode`` (uint8, names in ``MODES``: 0 flight, 1 stick on the seat, 2 stick at the
    stop), empty when run without ``dt``; events: structured array ``time, kind_code
    (uint8), kind (str), surface_code (uint8), surface (str: ``"seat"`` or ``"stop"``),
    lift, velocity, pressure`` — the state just before each impact, bypass, settle or
    release, and the surface it happens at; counts: events, steps and evaluations;
    final_time, final_state ``(lift, velocity, pressure)``, final_mode (``"flight"``,
    ``"stick"`` or ``"stick at stop"``).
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
    events: bool = True,
) -> Trajectory:
    """Simulates from ``initial`` (default: release ``(0, 0, δ)``) to ``t_end``.

    The same run as ``valve simulate --t-end T --dt DT --output … --events …``, bit for bit.
    ``dt=None`` keeps no samples, ``events=False`` no events (the counts are always kept: a
    long run's counts need neither). ``t_end`` is at most ``MAX_TIME``; a run keeps at most
    ``MAX_ROWS`` samples (refused before it starts) and ``MAX_ROWS`` events (refused when it
    gets there). Releases the GIL while it runs.
    """
    t_end = _args.time_at_most("t_end", _args.real("t_end", t_end))
    if not (math.isfinite(t_end) and t_end >= 0):
        raise _args.outside("t_end", t_end, f"0 <= t_end <= {_args.MAX_TIME:g}")
    if dt is not None:
        dt = _args.real("dt", dt)
        if not (math.isfinite(dt) and dt > 0):
            raise _args.outside("dt", dt, "dt > 0, finite")
        if t_end / dt > _args.MAX_ROWS:
            raise ValueError(
                f"t_end {_args.show(t_end)} with dt {_args.show(dt)} would make {t_end / dt:.3g} samples "
                f"(at most {_args.MAX_ROWS:.0e}); use a larger dt, or dt=None"
            )
    start = None
    if initial is not None:
        start = _args.pair("initial", initial, (_args.real,) * 3)
    keep_events = _args.flag("events", events)
    out = _native.simulate(params_dict(params), solver_dict(solver), t_end, dt, start, _args.MAX_ROWS if keep_events else 0)
    events = table(out["events"])
    names = np.array(EVENT_KINDS)
    full = np.empty(
        len(events),
        dtype=[
            ("time", "<f8"),
            ("kind_code", "u1"),
            ("kind", "U7"),
            ("surface_code", "u1"),
            ("surface", "U4"),
            ("lift", "<f8"),
            ("velocity", "<f8"),
            ("pressure", "<f8"),
        ],
    )
    for name in ("time", "lift", "velocity", "pressure"):
        full[name] = events[name]
    full["kind_code"] = events["kind"]
    full["kind"] = names[events["kind"]] if len(events) else []
    full["surface_code"] = events["surface"]
    full["surface"] = np.array(SURFACES)[events["surface"]] if len(events) else []
    return Trajectory(
        samples=table(out["samples"]),
        events=full,
        counts=dict(out["counts"]),
        final_time=out["final_time"],
        final_state=tuple(out["final_state"]),
        final_mode=out["final_mode"],
    )


def equilibrium(params: Optional[Params] = None) -> Dict[str, Any]:
    """The free-flight equilibrium of the valve, with its shape, as ``valve equilibrium``:
    ``lift, velocity, pressure, on_stop`` (the open equilibrium lies beyond the stop: the plug
    rests on it, and the eigenvalues are the flight field's there), ``jacobian`` (3 × 3, by
    rows: with a shape ``[[0, 1, 0], [f'·y3 − 1, −κ, f], [−β·(g'·y1 + g)·√y3, 0,
    −β·g·y1/(2·√y3)]]``), ``eigenvalues`` ``[(re, im), ...]`` (the real one first),
    ``saddle_focus``, ``shilnikov``, ``shilnikov_ratio``, ``saddle_quantity``."""
    return dict(_native.equilibrium(params_dict(params)))


def orbit(
    params: Optional[Params] = None, *, solver: Optional[Solver] = None, max_time: float = 100.0
) -> Dict[str, Any]:
    """The complete-chatter orbit from release to the next release, as ``valve orbit``:
    ``kind, period, stick_time, impacts, bypass_time, chatter_end_time, max_lift,
    pressure_min, pressure_max``. ``max_time`` is at most ``MAX_TIME``."""
    max_time = _args.time_at_most("max_time", _args.real("max_time", max_time))
    if not (math.isfinite(max_time) and max_time > 0):
        raise _args.outside("max_time", max_time, f"0 < max_time <= {_args.MAX_TIME:g}")
    return dict(_native.orbit(params_dict(params), solver_dict(solver), max_time))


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
    base = _args.instance("params", params, Params) or Params()
    section = _args.finite("section", section)
    q_lo, q_hi, tol = _args.real("q_lo", q_lo), _args.real("q_hi", q_hi), _args.real("tol", tol)
    for name, q in (("q_lo", q_lo), ("q_hi", q_hi)):
        with _args.about(name):
            base.replace(q=q)
    with _args.about("tol"):
        return dict(_native.border(base.as_dict(), solver_dict(solver), section, q_lo, q_hi, tol))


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
    complete_chatter``, bit for bit. ``transient + samples`` is at most ``MAX_RETURNS``."""
    section, transient, samples, max_return_time = _returns(section, transient, samples, max_return_time)
    return table(
        _native.poincare(params_dict(params), solver_dict(solver), section, transient, samples, max_return_time)
    )


def _returns(section: Any, transient: Any, samples: Any, max_return_time: Any) -> Tuple[float, int, int, float]:
    """The section and return options of one trajectory, checked."""
    section = _args.finite("section", section)
    transient = _args.count("transient", transient, 0, _args.MAX_RETURNS)
    samples = _args.count("samples", samples, 1, _args.MAX_RETURNS)
    _args.returns_within("transient + samples", transient + samples)
    max_return_time = _args.time_at_most("max_return_time", _args.real("max_return_time", max_return_time))
    with _args.about("max_return_time"):
        _native.check_returns(transient, samples, max_return_time)
    return section, transient, samples, max_return_time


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
    parallel on all cores, as ``valve bifurcation``. ``chains`` (the contiguous chains run in
    parallel, at most one per value) needs ``continuation=True``. At most
    ``MAX_POINTS_UNFORCED`` values, ``MAX_ROWS`` points kept in all, and
    ``MAX_RETURNS_ONE_MACHINE`` section returns in all."""
    param = _args.text("param", param, ("q", "delta", "r"))
    swept = _args.reals("values", values, 1, _DEFAULTS["max_points_unforced"])
    section, transient, samples, max_return_time = _returns(section, transient, samples, max_return_time)
    continuation = _args.flag("continuation", continuation)
    chains = _args.count("chains", chains, 1, len(swept), "at most one chain per value")
    if chains != 1 and not continuation:
        raise ValueError(f"chains = {chains} has no effect without continuation=True")
    _args.returns_budget("values", len(swept), transient + samples, _args.MAX_RETURNS_ONE_MACHINE, "on one machine")
    if len(swept) * samples > _args.MAX_ROWS:
        raise _args.outside(
            "len(values) × samples", len(swept) * samples, f"len(values) × samples <= {_args.MAX_ROWS:.0e}", "rows kept"
        )
    base, options = params_dict(params), solver_dict(solver)
    with _args.about("values"):  # the rest is checked: only a value can be refused here
        points, failures = _native.bifurcation(
            base, options, param, swept, section, transient, samples, max_return_time, continuation, chains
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
    r = _native.regime(params_dict(params), solver_dict(solver), regime_dict(options))
    return Regime(**r)
