"""Bad input to every public call of the relief_valve package (issue 20): each is refused
before any work with a ValueError naming the argument (a wrong type is an ArgumentTypeError,
also a TypeError), never an OverflowError, a pyo3 extraction error, a silent truncation or a
call that runs without end; an exception raised in a progress callback propagates.

The public API is enumerated from the package itself: a new function, class, method or
argument without hostile cases here fails `test_every_public_argument_has_hostile_cases`."""

import dataclasses
import inspect
import math
import pathlib
import re

import numpy as np
import pytest

import relief_valve as rv
from relief_valve import _args

NAN, INF = float("nan"), float("inf")
S6_VALVE = rv.si_valve(pathlib.Path(__file__).resolve().parents[2] / "docs" / "figures" / "characteristic-s6.toml")
TYPE = rv.ArgumentTypeError

# A small SI map of the §6 valve (4 points).
SI_SMALL = (("flow", 0.01, 0.02, 2), ("set_pressure", 2.5e5, 3e5, 2))

# A small stability chart of the worked-example valve on the 20 mm steel pipe (4 points).
CHART_VALVE = rv.si_valve(pathlib.Path(__file__).resolve().parents[2] / "examples" / "valve-si.toml")
CHART_PIPE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "pipe-steel-20mm.toml"
CHART_SMALL = ((0.001, 0.002, 2), (2.0, 4.0, 2))

# A small map, cheap to compute (12 points, a few returns each), for the methods of RegimeMap.
SMALL = dict(x=("q", 0.016, 0.024, 4), y=("delta", 9.5, 10.5, 3), options=rv.RegimeOptions(transient=4, samples=4, max_period=2))


@pytest.fixture(scope="module")
def small_map():
    return rv.regime_map(SMALL["x"], SMALL["y"], options=SMALL["options"])


# ---------------------------------------------------------------------------------------
# Argument kinds: the values each kind refuses, with the exception and a pattern its message
# must match (the argument's name is checked separately, in every case).

WRONG_TYPES_FOR_REAL = [None, "0.5", True, np.bool_(False), [0.5], 1j, b"1"]
NON_FINITE = [NAN, INF, -INF]


def real_kind(finite=True, huge_ok=False):
    cases = [(v, TYPE, r"must be a real number, not") for v in WRONG_TYPES_FOR_REAL]
    cases.append((10**400, ValueError, r"too large for a float"))
    if finite:
        cases += [(v, ValueError, r"(?i)nan|inf") for v in NON_FINITE]
    return cases


def count_kind(lo, hi):
    cases = [(v, TYPE, r"must be an integer, not") for v in (2.5, 2.0, np.float64(3.0), "3", None, True, [3])]
    if lo > -(2**63):
        cases.append((lo - 1, ValueError, r"is outside its domain"))
    cases += [(hi + 1, ValueError, r"is outside its domain"), (2**64, ValueError, r"is outside its domain"),
              (10**400, ValueError, r"is outside its domain")]
    return cases


FLAG = [(v, TYPE, r"must be True or False, not") for v in (1, 0, np.int64(1), "yes", None, 1.0)]


def text_kind(bad_values):
    return [(v, TYPE, r"must be a str, not") for v in (None, 1, b"q", ["q"])] + [
        (v, ValueError, r"is not one of") for v in bad_values
    ]


def object_kind(cls):
    return [(v, TYPE, rf"must be a relief_valve\.{cls}") for v in ({"q": 0.01}, "x", 1, [])]


PATH = [(v, TYPE, r"must be a file path") for v in (1, 2.0, True, b"/tmp/x", [])]
CALLBACK = [(v, TYPE, r"must be a callable or None") for v in (1, "print", [])]

# (callable, argument, call with the value, kind). A call reaches its argument's check only
# when its other arguments are valid; valid values are small so that nothing runs long even
# if a check were missing in the wrong place.
ARGUMENTS = [
    ("Params", a, (lambda a: lambda v: rv.Params(**{a: v}))(a), real_kind())
    for a in ("q", "delta", "r", "kappa", "beta", "eps")
] + [
    ("Solver", "rtol", lambda v: rv.Solver(rtol=v), real_kind()),
    ("Solver", "atol", lambda v: rv.Solver(atol=v), real_kind()),
    ("Solver", "settle_speed", lambda v: rv.Solver(settle_speed=v), real_kind()),
    ("Solver", "method", lambda v: rv.Solver(method=v), text_kind([])),
    ("Solver", "bypass", lambda v: rv.Solver(bypass=v), FLAG),
    ("RegimeOptions", "section", lambda v: rv.RegimeOptions(section=v), [c for c in real_kind() if c[0] is not None]),
    ("RegimeOptions", "transient", lambda v: rv.RegimeOptions(transient=v), count_kind(0, 10**6 - 64)),
    ("RegimeOptions", "samples", lambda v: rv.RegimeOptions(samples=v), count_kind(0, 10**4)),
    ("RegimeOptions", "max_period", lambda v: rv.RegimeOptions(max_period=v), count_kind(0, 5000)),
    ("RegimeOptions", "max_return_time", lambda v: rv.RegimeOptions(max_return_time=v), real_kind()),
    ("RegimeOptions", "tol", lambda v: rv.RegimeOptions(tol=v), real_kind()),
    ("simulate", "params", lambda v: rv.simulate(v, t_end=1), object_kind("Params")),
    ("simulate", "t_end", lambda v: rv.simulate(t_end=v), real_kind()),
    ("simulate", "dt", lambda v: rv.simulate(t_end=1, dt=v), [c for c in real_kind() if c[0] is not None]),
    ("simulate", "solver", lambda v: rv.simulate(t_end=1, solver=v), object_kind("Solver")),
    ("simulate", "initial", lambda v: rv.simulate(t_end=1, initial=(0.0, 0.0, v)), real_kind()),
    ("simulate", "events", lambda v: rv.simulate(t_end=1, events=v), FLAG),
    ("orbit", "params", lambda v: rv.orbit(v), object_kind("Params")),
    ("orbit", "solver", lambda v: rv.orbit(solver=v), object_kind("Solver")),
    ("orbit", "max_time", lambda v: rv.orbit(max_time=v), real_kind()),
    ("border", "params", lambda v: rv.border(v), object_kind("Params")),
    ("border", "q_lo", lambda v: rv.border(q_lo=v), real_kind()),
    ("border", "q_hi", lambda v: rv.border(q_hi=v), real_kind()),
    ("border", "tol", lambda v: rv.border(tol=v), real_kind()),
    ("border", "section", lambda v: rv.border(section=v), real_kind()),
    ("border", "solver", lambda v: rv.border(solver=v), object_kind("Solver")),
    ("poincare", "params", lambda v: rv.poincare(v), object_kind("Params")),
    ("poincare", "section", lambda v: rv.poincare(section=v), real_kind()),
    ("poincare", "transient", lambda v: rv.poincare(transient=v, samples=1), count_kind(0, 10**6 - 1)),
    ("poincare", "samples", lambda v: rv.poincare(transient=0, samples=v), count_kind(1, 10**6)),
    ("poincare", "max_return_time", lambda v: rv.poincare(max_return_time=v), real_kind()),
    ("poincare", "solver", lambda v: rv.poincare(solver=v), object_kind("Solver")),
    ("bifurcation", "param", lambda v: rv.bifurcation(v, [0.01]), text_kind(["Q", "kappa", ""])),
    ("bifurcation", "values", lambda v: rv.bifurcation("q", [0.016, v]), real_kind()),
    ("bifurcation", "params", lambda v: rv.bifurcation("q", [0.016], v), object_kind("Params")),
    ("bifurcation", "section", lambda v: rv.bifurcation("q", [0.016], section=v), real_kind()),
    ("bifurcation", "transient", lambda v: rv.bifurcation("q", [0.016], transient=v, samples=1), count_kind(0, 10**6 - 1)),
    ("bifurcation", "samples", lambda v: rv.bifurcation("q", [0.016], transient=0, samples=v), count_kind(1, 10**6)),
    ("bifurcation", "max_return_time", lambda v: rv.bifurcation("q", [0.016], max_return_time=v), real_kind()),
    ("bifurcation", "continuation", lambda v: rv.bifurcation("q", [0.016], continuation=v), FLAG),
    ("bifurcation", "chains", lambda v: rv.bifurcation("q", [0.016, 0.017], continuation=True, chains=v), count_kind(1, 2)),
    ("bifurcation", "solver", lambda v: rv.bifurcation("q", [0.016], solver=v), object_kind("Solver")),
    ("regime", "params", lambda v: rv.regime(v), object_kind("Params")),
    ("regime", "options", lambda v: rv.regime(options=v), object_kind("RegimeOptions")),
    ("regime", "solver", lambda v: rv.regime(solver=v), object_kind("Solver")),
    ("regime_map", "x", lambda v: rv.regime_map(("q", 0.01, v, 3), ("delta", 9.0, 10.0, 3)), real_kind()),
    ("regime_map", "y", lambda v: rv.regime_map(("q", 0.01, 0.02, 3), ("delta", 9.0, 10.0, v)), count_kind(0, 10**7)),
    ("regime_map", "params", lambda v: rv.regime_map(SMALL["x"], SMALL["y"], v), object_kind("Params")),
    ("regime_map", "options", lambda v: rv.regime_map(SMALL["x"], SMALL["y"], options=v), object_kind("RegimeOptions")),
    ("regime_map", "solver", lambda v: rv.regime_map(SMALL["x"], SMALL["y"], solver=v), object_kind("Solver")),
    ("regime_map", "backend", lambda v: rv.regime_map(SMALL["x"], SMALL["y"], backend=v), text_kind(["Dask", "spark"])),
    ("regime_map", "client", lambda v: rv.regime_map(SMALL["x"], SMALL["y"], backend="dask", client=v),
     [(v, TYPE, r"must be a distributed\.Client") for v in (None, 1, "tcp://127.0.0.1:8786", object())]),
    ("regime_map", "force", lambda v: rv.regime_map(SMALL["x"], SMALL["y"], force=v), FLAG),
    ("regime_map", "progress", lambda v: rv.regime_map(SMALL["x"], SMALL["y"], progress=v), CALLBACK),
    ("regime_chunk", "spec", lambda v: rv.regime_chunk(v, 0, 1),
     [(v, TYPE, r"spec must be a dict, not") for v in (None, 1, "spec", [("x", 1)])]),
    ("regime_chunk", "start", lambda v: rv.regime_chunk(spec_of_small(), v, 12), count_kind(0, 12)),
    ("regime_chunk", "stop", lambda v: rv.regime_chunk(spec_of_small(), 0, v), count_kind(0, 12)),
    # The SI plane (issue 19), of the §6 valve.
    ("si_regime_map", "valve", lambda v: rv.si_regime_map(v, *SI_SMALL), object_kind("SiValve")),
    ("si_regime_map", "x", lambda v: rv.si_regime_map(S6_VALVE, ("flow", 0.01, v, 2), SI_SMALL[1]), real_kind()),
    ("si_regime_map", "y", lambda v: rv.si_regime_map(S6_VALVE, SI_SMALL[0], ("set_pressure", 2.5e5, 3e5, v)),
     count_kind(0, 10**7)),
    ("si_regime_map", "options", lambda v: rv.si_regime_map(S6_VALVE, *SI_SMALL, options=v), object_kind("RegimeOptions")),
    ("si_regime_map", "solver", lambda v: rv.si_regime_map(S6_VALVE, *SI_SMALL, solver=v), object_kind("Solver")),
    ("si_regime_map", "backend", lambda v: rv.si_regime_map(S6_VALVE, *SI_SMALL, backend=v), text_kind(["Dask", "spark"])),
    ("si_regime_map", "client", lambda v: rv.si_regime_map(S6_VALVE, *SI_SMALL, backend="dask", client=v),
     [(v, TYPE, r"must be a distributed\.Client") for v in (None, 1, "tcp://127.0.0.1:8786", object())]),
    ("si_regime_map", "force", lambda v: rv.si_regime_map(S6_VALVE, *SI_SMALL, force=v), FLAG),
    ("si_regime_map", "progress", lambda v: rv.si_regime_map(S6_VALVE, *SI_SMALL, progress=v), CALLBACK),
    # The stability chart (issue 19): every argument refused before any point is simulated.
    ("chart", "valve", lambda v: rv.chart(v, CHART_PIPE, *CHART_SMALL), object_kind("SiValve")),
    ("chart", "pipe", lambda v: rv.chart(CHART_VALVE, v, *CHART_SMALL),
     [(v, TYPE, r"must be a file path") for v in (None, 1, b"x", 2.5)]
     + [({"length": v}, ValueError, r"(?i)nan|inf") for v in NON_FINITE]
     + [({"length": "x", 3: 1.0}, TYPE, r"pipe key must be a str")]),
    ("chart", "flows", lambda v: rv.chart(CHART_VALVE, CHART_PIPE, (v, 0.002, 2), CHART_SMALL[1]), real_kind()),
    ("chart", "lengths", lambda v: rv.chart(CHART_VALVE, CHART_PIPE, CHART_SMALL[0], (2.0, 4.0, v)),
     count_kind(2, rv.MAX_CHART_AXIS)),
    ("chart", "rated_flow", lambda v: rv.chart(CHART_VALVE, CHART_PIPE, *CHART_SMALL, rated_flow=v),
     [c for c in real_kind() if c[0] is not None] + [(0.0, ValueError, r"rated_flow > 0")]),
    ("chart", "kick", lambda v: rv.chart(CHART_VALVE, CHART_PIPE, *CHART_SMALL, kick=v), real_kind()),
    ("chart", "steps_per_delay", lambda v: rv.chart(CHART_VALVE, CHART_PIPE, *CHART_SMALL, steps_per_delay=v),
     count_kind(2, 10_000)),
    ("chart", "cycles", lambda v: rv.chart(CHART_VALVE, CHART_PIPE, *CHART_SMALL, cycles=v), real_kind()),
    ("chart", "hopf", lambda v: rv.chart(CHART_VALVE, CHART_PIPE, *CHART_SMALL, hopf=v), FLAG),
    ("chart", "backend", lambda v: rv.chart(CHART_VALVE, CHART_PIPE, *CHART_SMALL, backend=v), text_kind(["Dask", "spark"])),
    ("chart", "client", lambda v: rv.chart(CHART_VALVE, CHART_PIPE, *CHART_SMALL, backend="dask", client=v),
     [(v, TYPE, r"must be a distributed\.Client") for v in (None, 1, "tcp://127.0.0.1:8786", object())]),
    ("chart", "force", lambda v: rv.chart(CHART_VALVE, CHART_PIPE, *CHART_SMALL, force=v), FLAG),
    ("chart", "progress", lambda v: rv.chart(CHART_VALVE, CHART_PIPE, *CHART_SMALL, progress=v), CALLBACK),
    ("fmu_path", "fmi_version", lambda v: rv.fmu_path(v), count_kind(2, 3) + [(True, TYPE, "must be an integer")]),
    ("fmu_path", "model", lambda v: rv.fmu_path(2, v), [(v, TYPE, r"must be a str, not") for v in (None, 1, b"x")]),
] + [
    # A real valve's shape (issue 18): the stop and the cap may be infinite (none), not NaN.
    ("Params", "max_lift", lambda v: rv.Params(max_lift=v),
     real_kind(finite=False) + [(NAN, ValueError, r"max_lift = NaN"), (-INF, ValueError, r"max_lift = -inf")]),
    ("Params", "area_cap", lambda v: rv.Params(max_lift=1.0, area_cap=v),
     real_kind(finite=False) + [(NAN, ValueError, r"area_cap = NaN"), (0.5, ValueError, r"area_cap = 0.5")]),
    ("Params", "stop_restitution", lambda v: rv.Params(max_lift=1.0, stop_restitution=v), real_kind()),
] + [
    ("Params", a, (lambda a, n: lambda v: rv.Params(max_lift=1.0, **{a: (v,) + (0.0,) * (n - 1)}))(a, n),
     real_kind() + [(-5.0, ValueError, a)])
    for a, n in (("area_coefficients", 3), ("discharge_coefficients", 2))
] + [
    ("Params", a, (lambda a: lambda v: rv.Params(max_lift=1.0, **{a: v}))(a),
     [(v, TYPE, r"must be a tuple of") for v in (None, "abc", (0.1,), 1.0, (0.1, 0.2, 0.3, 0.4))])
    for a in ("area_coefficients", "discharge_coefficients")
] + [
    ("equilibrium", "params", lambda v: rv.equilibrium(v), object_kind("Params")),
    ("si_valve", "source", lambda v: rv.si_valve(v), PATH),
    ("characteristic", "valve", lambda v: rv.characteristic(v), object_kind("SiValve")),
    ("characteristic", "flows", lambda v: rv.characteristic(S6_VALVE, flows=[0.0, v]),
     real_kind() + [(-1.0, ValueError, r"pump_flow = -1 m3/s")]),
    ("characteristic", "start", lambda v: rv.characteristic(S6_VALVE, start=v, n=3), real_kind()),
    ("characteristic", "stop", lambda v: rv.characteristic(S6_VALVE, stop=v, n=3),
     [c for c in real_kind() if c[0] is not None] + [(-1.0, ValueError, r"stop = -1\.0 is outside")]),
    ("characteristic", "n", lambda v: rv.characteristic(S6_VALVE, n=v), count_kind(1, 100_000)),
]


def spec_of_small():
    return {
        "x": SMALL["x"], "y": SMALL["y"], "params": rv.Params().as_dict(), "solver": rv.Solver().as_dict(),
        "regime": SMALL["options"].as_dict(),
    }


def _expand(table):
    for target, arg, call, kind in table:
        for value, exc, pattern in kind:
            yield pytest.param(arg, call, value, exc, pattern, id=f"{target}-{arg}-{value!r}"[:90])


def _assert_refused(call, exc, pattern, names):
    with pytest.raises(exc) as e:
        call()
    message = str(e.value)
    assert re.search(pattern, message), message
    assert any(n in message for n in names), (names, message)
    assert "failed to extract" not in message and "OverflowError" not in message
    return message


@pytest.mark.parametrize("arg, call, value, exc, pattern", list(_expand(ARGUMENTS)))
def test_each_argument_refuses_each_hostile_kind(arg, call, value, exc, pattern):
    # Library messages name a parameter by its domain name (bypass_tolerance for eps), the
    # Python layer by the argument; either way the argument is named.
    names = {arg, "bypass_tolerance" if arg == "eps" else arg}
    _assert_refused(lambda: call(value), exc, pattern, names)


# ---------------------------------------------------------------------------------------
# The examples, and the domains and bounds of each call, message by message.

def raises_in_callback(*_):
    raise KeyError("from the progress callback")


class Interrupt(Exception):
    pass


CASES = [
    # The Python examples.
    ("bifurcation", lambda: rv.bifurcation("q", [0.016], max_return_time=NAN), ValueError,
     r"^max_return_time = NaN must be a finite time > 0$"),
    ("poincare", lambda: rv.poincare(samples=10**9), ValueError,
     r"^samples = 1000000000 is outside its domain 1 <= samples <= 1000000$"),
    ("poincare", lambda: rv.poincare(samples=2.5), TYPE, r"^samples must be an integer, not float 2\.5$"),
    ("poincare", lambda: rv.poincare(samples=2**64), ValueError, r"^samples = 1\.844e\+19 is outside its domain"),
    ("poincare", lambda: rv.poincare(samples=-1), ValueError, r"^samples = -1 is outside its domain 1 <= samples"),
    ("Params", lambda: rv.Params(q="a"), TYPE, r"^q must be a real number, not str 'a'$"),
    ("Params", lambda: rv.Params(q=None), TYPE, r"^q must be a real number, not None$"),
    ("Params", lambda: rv.Params(q=NAN), ValueError, r"^q = NaN is outside its domain q >= 0$"),
    ("Params", lambda: rv.Params(r=1.5), ValueError, r"^r = 1\.5 is outside its domain 0 < r < 1$"),
    ("Params", lambda: rv.Params(eps=0.0), ValueError,
     r"^eps: bypass_tolerance = 0 is outside its domain bypass_tolerance > 0$"),
    ("Params", lambda: rv.Params().replace(delta=-1.0), ValueError, r"^delta = -1 is outside its domain delta > 0$"),
    ("regime_map", lambda: rv.regime_map(SMALL["x"], SMALL["y"], options=SMALL["options"], progress=raises_in_callback),
     KeyError, r"from the progress callback"),
    # Solver and regime options: the library's messages, with the argument.
    ("Solver", lambda: rv.Solver(method="euler"), ValueError, r"^method: .*euler"),
    ("Solver", lambda: rv.Solver(rtol=0.0), ValueError, r"^rtol: .*rtol = 0e0 must be finite and in"),
    ("Solver", lambda: rv.Solver(settle_speed=-1.0), ValueError, r"^settle_speed: settle speed -1 must be finite and >= 0$"),
    ("RegimeOptions", lambda: rv.RegimeOptions(samples=1), ValueError,
     r"^samples: at least 2 returns must be kept to look for a period$"),
    ("RegimeOptions", lambda: rv.RegimeOptions(max_period=0), ValueError, r"^max_period: the longest period"),
    ("RegimeOptions", lambda: rv.RegimeOptions(tol=-1.0), ValueError, r"^tol: tolerance -1 must be finite and >= 0$"),
    ("RegimeOptions", lambda: rv.RegimeOptions(samples=10**4 + 1), ValueError,
     r"^samples = 10001 is outside its domain 0 <= samples <= 10000 \(its distinct points are counted in quadratic time\)$"),
    ("RegimeOptions", lambda: rv.RegimeOptions(transient=10**6), ValueError,
     r"^transient \+ samples = 1000064 is outside its domain transient \+ samples <= 1e\+06"),
    ("RegimeOptions", lambda: rv.RegimeOptions(max_return_time=1e9), ValueError,
     r"^max_return_time = 1000000000\.0 is outside its domain max_return_time <= 1e\+08"),
    # simulate: times, samples and events are bounded; the initial state is the library's.
    ("simulate", lambda: rv.simulate(t_end=1e308, dt=None), ValueError,
     r"^t_end = 1e\+308 is outside its domain t_end <= 1e\+08"),
    ("simulate", lambda: rv.simulate(t_end=-1.0), ValueError, r"^t_end = -1\.0 is outside its domain 0 <= t_end <= 1e\+08$"),
    ("simulate", lambda: rv.simulate(t_end=1e4, dt=1e-4), ValueError,
     r"^t_end 10000\.0 with dt 0\.0001 would make 1e\+08 samples \(at most 1e\+07\); use a larger dt, or dt=None$"),
    ("simulate", lambda: rv.simulate(t_end=1.0, dt=0.0), ValueError, r"^dt = 0\.0 is outside its domain dt > 0"),
    ("simulate", lambda: rv.simulate(t_end=1.0, initial=(-1.0, 0.0, 10.0)), ValueError,
     r"^initial: at t = 0: lift = -1 is outside its domain lift >= 0$"),
    ("simulate", lambda: rv.simulate(t_end=1.0, initial=(0.0, 0.0)), TYPE, r"^initial must be a tuple of 3, not a tuple of 2$"),
    ("simulate", lambda: rv.simulate(t_end=1.0, initial="000"), TYPE, r"^initial must be a tuple of 3, not str"),
    ("orbit", lambda: rv.orbit(max_time=1e300), ValueError, r"^max_time = 1e\+300 is outside its domain max_time <= 1e\+08"),
    ("orbit", lambda: rv.orbit(max_time=0.0), ValueError, r"^max_time = 0\.0 is outside its domain 0 < max_time"),
    # border: the bracket, its ends' domain and the tolerance.
    ("border", lambda: rv.border(q_lo=-1.0), ValueError, r"^q_lo: q = -1 is outside its domain q >= 0$"),
    ("border", lambda: rv.border(q_lo=0.03, q_hi=0.02), ValueError, r"^tol: the bracket \[0\.03, 0\.02\] must be finite with q_lo < q_hi$"),
    ("border", lambda: rv.border(tol=0.0), ValueError, r"^tol: tolerance 0 must be positive and finite$"),
    # poincare and bifurcation: the returns of one trajectory, and of a diagram in all.
    ("poincare", lambda: rv.poincare(transient=10**6, samples=1), ValueError,
     r"^transient \+ samples = 1000001 is outside its domain transient \+ samples <= 1e\+06"),
    ("poincare", lambda: rv.poincare(max_return_time=-1.0), ValueError,
     r"^max_return_time = -1 must be a finite time > 0$"),
    ("poincare", lambda: rv.poincare(max_return_time=1e12), ValueError,
     r"^max_return_time = 1000000000000\.0 is outside its domain max_return_time <= 1e\+08"),
    ("bifurcation", lambda: rv.bifurcation("q", []), ValueError, r"^len\(values\) = 0 is outside its domain 1 <= len\(values\)"),
    ("bifurcation", lambda: rv.bifurcation("q", np.zeros((2, 2))), ValueError, r"^values\.ndim = 2 is outside its domain"),
    ("bifurcation", lambda: rv.bifurcation("q", np.array(["0.01"])), TYPE, r"^values must be real numbers"),
    ("bifurcation", lambda: rv.bifurcation("q", "0.01"), TYPE, r"^values must be a sequence of real numbers, not str"),
    ("bifurcation", lambda: rv.bifurcation("q", (v for v in [0.01])), TYPE, r"^values must be a sequence of real numbers, not generator"),
    ("bifurcation", lambda: rv.bifurcation("q", np.zeros(250_001)), ValueError,
     r"^len\(values\) = 250001 is outside its domain 1 <= len\(values\) <= 250000$"),
    ("bifurcation", lambda: rv.bifurcation("q", [0.016, -1.0]), ValueError, r"^values: q = -1 is outside its domain q >= 0$"),
    ("bifurcation", lambda: rv.bifurcation("r", [0.5, 1.0]), ValueError, r"^values: r = 1 is outside its domain 0 < r < 1$"),
    ("bifurcation", lambda: rv.bifurcation("q", [0.016, 0.017], chains=2), ValueError,
     r"^chains = 2 has no effect without continuation=True$"),
    ("bifurcation", lambda: rv.bifurcation("q", [0.016, 0.017], continuation=True, chains=3), ValueError,
     r"^chains = 3 is outside its domain 1 <= chains <= 2 \(at most one chain per value\)$"),
    ("bifurcation", lambda: rv.bifurcation("q", np.linspace(0.016, 0.02, 200_000), transient=5000, samples=10), ValueError,
     r"^values: 200000 runs × 5010 returns \(transient \+ samples\) are 1002000000 section returns, more than 1e\+09 on one machine"),
    ("bifurcation", lambda: rv.bifurcation("q", np.linspace(0.016, 0.02, 200_000), transient=0, samples=100), ValueError,
     r"^len\(values\) × samples = 20000000 is outside its domain len\(values\) × samples <= 1e\+07 \(rows kept\)$"),
    # regime maps: axes, size, backends and their options.
    ("regime_map", lambda: rv.regime_map(("q", 0.01, 0.02), ("delta", 9.0, 10.0, 3)), TYPE, r"^x must be a tuple of 4, not a tuple of 3$"),
    ("regime_map", lambda: rv.regime_map(("kappa", 0.01, 0.02, 3), ("delta", 9.0, 10.0, 3)), ValueError,
     r"^x\[0\] 'kappa' is not one of 'q', 'delta', 'r'$"),
    ("regime_map", lambda: rv.regime_map(("q", 0.01, 0.02, 2.5), ("delta", 9.0, 10.0, 3)), TYPE,
     r"^x\[3\] must be an integer, not float 2\.5$"),
    ("regime_map", lambda: rv.regime_map(("q", 0.01, 0.02, 2**70), ("delta", 9.0, 10.0, 3)), ValueError,
     r"^x\[3\] = 1\.180e\+21 is outside its domain 0 <= x\[3\] <= 10000000$"),
    ("regime_map", lambda: rv.regime_map(("q", 0.01, 0.02, 10**4), ("delta", 9.0, 10.0, 10**4), force=True), ValueError,
     r"^x\[3\] × y\[3\] = 100000000 is outside its domain points <= 1e\+07"),
    ("regime_map", lambda: rv.regime_map(("q", 0.01, 0.02, 1000), ("delta", 9.0, 10.0, 1000),
                                          options=rv.RegimeOptions(transient=2000), force=True), ValueError,
     r"^x\[3\] × y\[3\]: 1000000 runs × 2064 returns \(transient \+ samples\) are 2064000000 section returns, "
     r"more than 1e\+09 on one machine"),
    ("regime_map", lambda: rv.regime_map(("q", 0.01, 0.02, 501), ("delta", 9.0, 10.0, 500)), ValueError, r"force it"),
    ("regime_map", lambda: rv.regime_map(("q", 0.02, 0.01, 4), ("delta", 9.0, 10.0, 3)), ValueError, r"reversed"),
    ("regime_map", lambda: rv.regime_map(("q", 0.01, 0.02, 4), ("q", 0.01, 0.02, 3)), ValueError, r"both axes are q"),
    ("regime_map", lambda: rv.regime_map(SMALL["x"], SMALL["y"], client=object()), ValueError,
     r'^client has no effect with backend "local"'),
    ("regime_map", lambda: rv.regime_map(SMALL["x"], SMALL["y"], backend="dask", force=True), ValueError,
     r'^force has no effect with backend "dask"'),
    # regime_chunk: a spec from anywhere (a Dask task carries it).
    ("regime_chunk", lambda: rv.regime_chunk({"x": SMALL["x"]}, 0, 1), ValueError, r"^spec has no 'y', 'params', 'solver', 'regime'"),
    ("regime_chunk", lambda: rv.regime_chunk(dict(spec_of_small(), z=1), 0, 1), ValueError, r"^spec has unknown keys 'z'"),
    ("regime_chunk", lambda: rv.regime_chunk(dict(spec_of_small(), params={"q": NAN}), 0, 1), ValueError,
     r"^spec\['params'\]: q = NaN is outside its domain q >= 0$"),
    ("regime_chunk", lambda: rv.regime_chunk(dict(spec_of_small(), params={"Q": 0.01}), 0, 1), ValueError,
     r"^spec\['params'\] has unknown keys 'Q'"),
    ("regime_chunk", lambda: rv.regime_chunk(dict(spec_of_small(), x=("q", 0.01, 0.02, 2**70)), 0, 1), ValueError,
     r"^spec: x\[3\] = 1\.180e\+21 is outside its domain"),
    ("regime_chunk", lambda: rv.regime_chunk(dict(spec_of_small(), x=("q", 0.01, NAN, 4)), 0, 1), ValueError,
     r"^x: the q range \[0\.01, NaN\] must be finite$"),
    ("regime_chunk", lambda: rv.regime_chunk(spec_of_small(), 5, 4), ValueError, r"^stop = 4 is outside its domain 5 <= stop <= 12$"),
    # fmu_path: a plain name, never a path out of the folder.
    ("fmu_path", lambda: rv.fmu_path(2.0), TYPE, r"^fmi_version must be an integer, not float 2\.0$"),
    ("fmu_path", lambda: rv.fmu_path(4), ValueError, r"^fmi_version = 4 is outside its domain 2 <= fmi_version <= 3$"),
    ("fmu_path", lambda: rv.fmu_path(2, "../../etc/passwd"), ValueError, r"^model '\.\./\.\./etc/passwd' must be a plain name"),
]


@pytest.mark.parametrize("target, call, exc, pattern", CASES, ids=[f"{c[0]}-{i}" for i, c in enumerate(CASES)])
def test_each_call_refuses_with_a_message_naming_the_argument(target, call, exc, pattern):
    with pytest.raises(exc) as e:
        call()
    message = str(e.value)
    assert re.search(pattern, message), message
    assert "failed to extract" not in message


def test_wrong_types_are_also_type_errors():
    with pytest.raises(TypeError):
        rv.Params(q="a")
    with pytest.raises(ValueError):
        rv.Params(q="a")


# ---------------------------------------------------------------------------------------
# RegimeMap: its constructor and every method.

METHODS = {
    ("RegimeMap.border_curve", "n"): (lambda m, v: m.border_curve(v), count_kind(0, 3)),
    ("RegimeMap.to_csv", "path"): (lambda m, v: m.to_csv(v), PATH),
    ("RegimeMap.to_svg", "path"): (lambda m, v: m.to_svg(v), PATH),
    ("RegimeMap.to_svg", "curve"): (lambda m, v: m.to_svg(curve=[(0.02, 10.0), (0.021, v)]), real_kind()),
    ("RegimeMap.to_svg", "label"): (lambda m, v: m.to_svg(label=v), [(v, TYPE, r"label must be a str") for v in (None, 1, b"x")]),
    ("RegimeMap.to_png", "path"): (lambda m, v: m.to_png(v), PATH + [(None, TYPE, r"must be a file path")]),
    ("RegimeMap.to_png", "curve"): (lambda m, v: m.to_png("/nonexistent/m.png", curve=v),
                                    [(v, TYPE, r"curve(\[0\])? must be a") for v in (1, "ab", [(1.0,)], [1.0, 2.0])]),
    ("RegimeMap.to_png", "label"): (lambda m, v: m.to_png("/nonexistent/m.png", label=v), [(v, TYPE, r"label must be a str") for v in (None, 1)]),
    ("RegimeMap.to_png", "dpi"): (lambda m, v: m.to_png("/nonexistent/m.png", dpi=v), count_kind(1, 1000)),
    ("RegimeMap.to_parquet", "path"): (lambda m, v: m.to_parquet(v), PATH + [(None, TYPE, r"must be a file path")]),
    ("RegimeMap.identical", "other"): (lambda m, v: m.identical(v), [(v, TYPE, r"must be a relief_valve\.RegimeMap") for v in (None, 1, {})]),
}
# Methods without arguments: they only read the map, which was checked when built.
NO_ARGUMENTS = {"RegimeMap.to_table", "RegimeMap.counts"}


@pytest.mark.parametrize(
    "key, value, exc, pattern",
    [pytest.param(k, v, e, p, id=f"{k[0]}-{k[1]}-{v!r}"[:90]) for k, (_, kind) in METHODS.items() for v, e, p in kind],
)
def test_each_method_refuses_each_hostile_kind(small_map, key, value, exc, pattern, tmp_path):
    call, _ = METHODS[key]
    _assert_refused(lambda: call(small_map, value), exc, pattern, {key[1]})
    assert not list(tmp_path.iterdir())


def test_border_curve_is_bounded_by_the_rows(small_map):
    with pytest.raises(ValueError, match=r"^n = 4 is outside its domain 0 <= n <= 3 \(at most one per row of the map\)$"):
        small_map.border_curve(4)


def test_a_regime_map_checks_its_arrays_and_spec_when_built(small_map):
    fields = {f.name: getattr(small_map, f.name) for f in dataclasses.fields(small_map)}
    with pytest.raises(ValueError, match=r"^RegimeMap\.code must be a uint8 array of shape \(3, 4\), not int64 array of shape \(12,\)$"):
        rv.RegimeMap(**dict(fields, code=np.zeros(12, dtype=np.int64)))
    with pytest.raises(ValueError, match=r"^RegimeMap\.error must be a object array of shape \(3, 4\), not list$"):
        rv.RegimeMap(**dict(fields, error=[None] * 12))
    with pytest.raises(ValueError, match=r"^spec\['regime'\]: samples: at least 2 returns"):
        rv.RegimeMap(**dict(fields, spec=dict(small_map.spec, regime=dict(small_map.spec["regime"], samples=1))))
    with pytest.raises(ValueError, match=r"^backend 'spark' is not one of"):
        rv.RegimeMap(**dict(fields, backend="spark"))
    assert rv.RegimeMap(**fields).identical(small_map)


# ---------------------------------------------------------------------------------------
# Callbacks, budgets that are checked as the call runs, and what is still accepted.

def test_a_raising_progress_callback_ends_the_map_and_propagates():
    calls = []

    def progress(done, total):
        calls.append(done)
        raise Interrupt(f"stop at {done} of {total}")

    with pytest.raises(Interrupt, match=r"^stop at \d+ of 12$"):
        rv.regime_map(SMALL["x"], SMALL["y"], options=SMALL["options"], progress=progress)
    # The map ends at the first exception: the callback is not called again.
    assert len(calls) == 1


def test_a_run_keeps_at_most_max_rows_events(monkeypatch):
    # The bound as it runs: with a bound of 100 events, a run that makes about 11 a time unit
    # is refused when it gets there, naming t_end and the way out.
    monkeypatch.setattr(_args, "MAX_ROWS", 100)
    with pytest.raises(ValueError, match=r"^t_end: the run made more than 100 events .* by t = [0-9.]+; .*events=False"):
        rv.simulate(t_end=50.0, dt=None)
    run = rv.simulate(t_end=50.0, dt=None, events=False)
    assert len(run.events) == 0 and run.counts["impacts"] > 100


def test_ordinary_values_of_every_kind_are_accepted():
    # Integers where reals go, NumPy scalars, integral NumPy counts; values are kept as floats.
    p = rv.Params(q=np.float64(0.016), delta=10, r=np.float32(0.5))
    assert p.delta == 10.0 and isinstance(p.delta, float) and p.r == float(np.float32(0.5))
    assert rv.RegimeOptions(samples=np.int64(8), max_period=4).samples == 8
    points = rv.poincare(p, transient=np.int32(2), samples=3)
    assert len(points) == 3
    run = rv.simulate(t_end=np.float64(1.0), dt=None, initial=[0, 0, 10])
    assert run.final_time == 1.0


def test_numbers_in_messages_are_short():
    with pytest.raises(ValueError) as e:
        rv.poincare(samples=2**200)
    assert len(str(e.value)) < 120, str(e.value)
    with pytest.raises(ValueError) as e:
        rv.Params(q=10**400)
    assert len(str(e.value)) < 120, str(e.value)


# ---------------------------------------------------------------------------------------
# The public API, enumerated from the package: every callable and every argument has cases.

CONSTANTS = {"__version__", "THESIS_SECTION", "MAX_POINTS_UNFORCED", "EVENT_KINDS", "REGIME_KINDS", "MAX_TIME",
             "MAX_ROWS", "MAX_RETURNS", "MAX_REGIME_SAMPLES", "MAX_RETURNS_ONE_MACHINE", "MAX_RETURNS_CLUSTER",
             "MAX_MAP_POINTS", "MAX_DPI", "MODES", "SURFACES", "SI_KEYS", "MAX_CHARACTERISTIC_POINTS",
             "SI_AXES", "MAX_CHART_AXIS"}
# Results the package returns (plain records it builds), and its exception.
RESULTS = {"Trajectory", "Bifurcation", "Regime", "ArgumentTypeError", "SiValve", "StabilityChart"}
# RegimeMap's fields are checked as a whole (test_a_regime_map_checks_its_arrays_and_spec_when_built).
BUILT_AS_A_WHOLE = {"RegimeMap", "SiRegimeMap"}


def _covered():
    covered = {(t, a) for t, a, _, _ in ARGUMENTS} | set(METHODS)
    covered |= {(t, None) for t, _, _, _ in CASES}
    return covered


def test_every_public_argument_has_hostile_cases():
    covered = _covered()
    names = set(rv.__all__)
    assert CONSTANTS | RESULTS | BUILT_AS_A_WHOLE <= names
    for name in sorted(names - CONSTANTS - RESULTS - BUILT_AS_A_WHOLE):
        obj = getattr(rv, name)
        assert callable(obj), name
        for arg in inspect.signature(obj).parameters:
            assert (name, arg) in covered, f"no hostile cases for argument {arg!r} of rv.{name}"
    for name, member in inspect.getmembers(rv.RegimeMap, inspect.isfunction):
        if name.startswith("_"):
            continue
        key = f"RegimeMap.{name}"
        args = [a for a in inspect.signature(member).parameters if a != "self"]
        if not args:
            assert key in NO_ARGUMENTS, f"rv.{key} is new: list it or give it cases"
        for arg in args:
            assert (key, arg) in covered, f"no hostile cases for argument {arg!r} of rv.{key}"
    for constant in CONSTANTS:
        assert not callable(getattr(rv, constant)), constant


# Parameters in their domain but near the ends of the float range: every call ends, with a
# result or a RuntimeError saying why (never a hang, a panic or another exception).
NEAR_THE_RANGE = [dict(beta=1e308), dict(kappa=1e308), dict(q=1e308), dict(delta=1e308), dict(delta=5e-324),
                  dict(eps=1e308), dict(eps=5e-324), dict(r=5e-324), dict(r=1 - 2**-53), dict(beta=5e-324)]
SHORT = dict(transient=1, samples=1, max_return_time=10.0)
CALLS_WITH_PARAMS = {
    "simulate": lambda p: rv.simulate(p, t_end=10.0, dt=None),
    "orbit": lambda p: rv.orbit(p, max_time=10.0),
    "poincare": lambda p: rv.poincare(p, **SHORT),
    "regime": lambda p: rv.regime(p, options=rv.RegimeOptions(transient=2, samples=2, max_period=1, max_return_time=10.0)),
    "bifurcation": lambda p: rv.bifurcation("r", [0.5], p, **SHORT),
}


@pytest.mark.parametrize("name", sorted(CALLS_WITH_PARAMS))
@pytest.mark.parametrize("changes", NEAR_THE_RANGE, ids=[str(c) for c in NEAR_THE_RANGE])
def test_parameters_near_the_float_range_end_with_a_result_or_an_error(name, changes):
    try:
        CALLS_WITH_PARAMS[name](rv.Params(**changes))
    except RuntimeError as e:
        assert str(e) and "panicked" not in str(e), str(e)
