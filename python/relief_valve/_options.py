"""Parameters and options: frozen dataclasses whose defaults come from the Rust library."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Dict, Optional, Tuple

from . import _args, _native

_DEFAULTS: Dict[str, Any] = _native.defaults()
_P = _DEFAULTS["params"]
_S = _DEFAULTS["solver"]
_R = _DEFAULTS["regime"]

#: The Poincaré section of the thesis, ``y3 = 9.7`` crossed with the pressure falling.
THESIS_SECTION: float = _DEFAULTS["thesis_section"]
#: Maps with more points than this need ``force=True`` on one machine.
MAX_POINTS_UNFORCED: int = _DEFAULTS["max_points_unforced"]
#: The shape's parameters that are tuples, with their lengths.
_SHAPE_TUPLES = {"area_coefficients": 3, "discharge_coefficients": 2}
#: The real valve's shape parameters (hydraulics.md §6).
_SHAPE = ("max_lift", "stop_restitution", "area_coefficients", "area_cap", "discharge_coefficients")


@dataclass(frozen=True)
class Params:
    """The dimensionless valve parameters (spec §1); names as the ``valve`` flags.

    q: pump flow rate (>= 0); delta: spring precompression (> 0); r: coefficient of
    restitution (0 < r < 1); kappa: viscous damping (>= 0); beta: compliance to stiffness
    ratio (> 0); eps: bypass tolerance (> 0).

    A real valve's shape (hydraulics.md §6), dimensionless, with ``s = y1/max_lift``; the
    defaults are the thesis valve: max_lift: the lift stop y1_max (> 0; ``inf``: none);
    stop_restitution: the restitution at the stop (0 < r_s < 1); area_coefficients
    ``(a1, a2, a3)`` of the effective-area factor ``f = min(area_cap, 1 + a1·s + a2·s² +
    a3·s³)`` (> 0 on [0, 1]); area_cap: its cap (>= 1; ``inf``: none);
    discharge_coefficients ``(c1, c2)``: the discharge coefficient relative to the closed
    valve's, ``Cd/Cd(0) = 1 + c1·s + c2·s²`` (> 0 on [0, 1]). The polynomials need a stop.
    :func:`si_valve` gives the parameters of an SI parameter file.

    They are checked by the library when the parameters are built: a value outside its
    domain raises ``ValueError`` with the message ``valve`` prints, a value that is not a
    real number an ``ArgumentTypeError``.
    """

    q: float = _P["q"]
    delta: float = _P["delta"]
    r: float = _P["r"]
    kappa: float = _P["kappa"]
    beta: float = _P["beta"]
    eps: float = _P["eps"]
    max_lift: float = _P["max_lift"]
    stop_restitution: float = _P["stop_restitution"]
    area_coefficients: Tuple[float, float, float] = tuple(_P["area_coefficients"])  # type: ignore[assignment]
    area_cap: float = _P["area_cap"]
    discharge_coefficients: Tuple[float, float] = tuple(_P["discharge_coefficients"])  # type: ignore[assignment]

    def __post_init__(self) -> None:
        for name in _P:
            value = getattr(self, name)
            if name in _SHAPE_TUPLES:
                value = _args.pair(name, value, (_args.real,) * _SHAPE_TUPLES[name])
            else:
                value = _args.real(name, value)
            object.__setattr__(self, name, value)
        values = self.as_dict()
        # The shape's fields are checked together (the polynomials need the stop), after the
        # model's parameters, each of those on its own.
        thesis = {k: v for k, v in _P.items() if k in _SHAPE}
        model = {k: v for k, v in values.items() if k not in _SHAPE}
        _args.library_check(_native.check_params, dict(model, **thesis), _P)
        _native.check_params(values)

    @property
    def has_stop(self) -> bool:
        """Whether the plug has a lift stop."""
        return self.max_lift != float("inf")

    def replace(self, **changes: float) -> "Params":
        """A copy with some parameters changed."""
        return dataclasses.replace(self, **changes)

    def as_dict(self) -> Dict[str, Any]:
        return dataclasses.asdict(self)


@dataclass(frozen=True)
class Solver:
    """Integrator and impact options; names as the ``valve`` flags.

    method: ``"taylor"`` (the default, measured fastest), ``"dop853"`` or ``"dopri5"``;
    bypass: apply the chatter bypass (``False`` resolves every impact down to
    ``settle_speed``). Checked by the library when built.
    """

    rtol: float = _S["rtol"]
    atol: float = _S["atol"]
    method: str = _S["method"]
    bypass: bool = _S["bypass"]
    settle_speed: float = _S["settle_speed"]

    def __post_init__(self) -> None:
        for name in ("rtol", "atol", "settle_speed"):
            object.__setattr__(self, name, _args.real(name, getattr(self, name)))
        _args.text("method", self.method)
        object.__setattr__(self, "bypass", _args.flag("bypass", self.bypass))
        _args.library_check(_native.check_solver, self.as_dict(), _S)

    def as_dict(self) -> Dict[str, Any]:
        return dataclasses.asdict(self)


@dataclass(frozen=True)
class RegimeOptions:
    """How a point's regime is read off its section returns.

    section: the falling section ``pressure = section``; ``None`` for each point's
    equilibrium pressure. transient: returns discarded; samples: returns kept (a period p
    needs 2p); tol: section points closer than this are one point; max_period: longest
    period looked for; max_return_time: no crossing within this time means the trajectory
    came to rest. Checked when built; ``transient + samples`` is at most
    ``MAX_RETURNS``, ``samples`` at most ``MAX_REGIME_SAMPLES`` (the distinct points are
    counted in quadratic time), and ``max_period`` at most half of that.
    """

    section: Optional[float] = _R["section"]
    transient: int = _R["transient"]
    samples: int = _R["samples"]
    max_return_time: float = _R["max_return_time"]
    tol: float = _R["tol"]
    max_period: int = _R["max_period"]

    def __post_init__(self) -> None:
        if self.section is not None:
            object.__setattr__(self, "section", _args.real("section", self.section))
        for name in ("max_return_time", "tol"):
            object.__setattr__(self, name, _args.real(name, getattr(self, name)))
        transient = _args.count("transient", self.transient, 0, _args.MAX_RETURNS)
        samples = _args.count(
            "samples", self.samples, 0, _args.MAX_REGIME_SAMPLES, "its distinct points are counted in quadratic time"
        )
        max_period = _args.count(
            "max_period", self.max_period, 0, _args.MAX_REGIME_SAMPLES // 2, "a period p needs 2p kept returns"
        )
        object.__setattr__(self, "transient", transient)
        object.__setattr__(self, "samples", samples)
        object.__setattr__(self, "max_period", max_period)
        _args.library_check(_native.check_regime_options, self.as_dict(), _R)
        _args.returns_within("transient + samples", transient + samples)
        _args.time_at_most("max_return_time", self.max_return_time)

    def as_dict(self) -> Dict[str, Any]:
        return dataclasses.asdict(self)


def params_dict(params: Optional[Params]) -> Dict[str, Any]:
    return (_args.instance("params", params, Params) or Params()).as_dict()


def solver_dict(solver: Optional[Solver]) -> Dict[str, Any]:
    return (_args.instance("solver", solver, Solver) or Solver()).as_dict()


def regime_dict(options: Optional[RegimeOptions]) -> Dict[str, Any]:
    return (_args.instance("options", options, RegimeOptions) or RegimeOptions()).as_dict()
