"""The SI FMUs through fmpy: the volume + valve FMU with parameters mapped from the thesis
point (kappa, delta, beta, q, r) = (1.25, 10, 20, 0.01, 0.8) reproduces the thesis FMU's run
scaled back (Co-Simulation and Model Exchange, events within 1e-9 relative), fmpy validates every
FMU, every Real has a defined unit, the mode is the enumeration Mode in every FMU, and bad
parameter values are refused with fmi2Error naming the parameter and its unit."""

import math
import re

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from fmu import TARGET

FMUS = TARGET / "fmu"
SI = FMUS / "ReliefValveSI.fmu"
ALL = sorted(FMUS.glob("*.fmu"))
SI_FMUS = [p for p in ALL if p.name.startswith(("ReliefValveSI", "ReliefValvePressure", "ReliefValveTLM"))]
# Every valve FMU, the thesis one included (the line, tank and volumes have no plug, so no mode).
VALVES = [p for p in ALL if p.name.startswith("ReliefValve")]
EVENT = re.compile(r"^(impact|bypass|settle|release) at t = (\S+):")

# The thesis point and the physical quantities that fix the scales (hydraulics.md §2).
KAPPA, DELTA, BETA, Q, R = 1.25, 10.0, 20.0, 0.01, 0.8
M, K, D, CD, RHO, E, P_SET = 0.05, 1.0e4, 0.01, 0.7, 1000.0, 2.0e9, 5.0e5


def mapped():
    """The SI parameters of the thesis point, computed here from hydraulics.md §2's formulas."""
    area = math.pi * D * D / 4
    x0 = P_SET * area / K
    x_ref = x0 / DELTA
    t_ref = math.sqrt(M / K)
    p_ref = K * x_ref / area
    cq = CD * math.pi * D * math.sqrt(2 / RHO)
    q_ref = cq * x_ref * math.sqrt(p_ref)
    start = {"mass": M, "stiffness": K, "damping": KAPPA * math.sqrt(K * M), "set_pressure": P_SET,
             "seat_diameter": D, "discharge_coefficient": CD, "density": RHO, "bulk_modulus": E,
             "volume": E * q_ref * t_ref / (BETA * p_ref), "restitution": R, "pump_flow": Q * q_ref}
    return start, {"x": x_ref, "t": t_ref, "p": p_ref, "v": x_ref / t_ref}


def run(path, **kw):
    messages = []

    def logger(*args):  # FMI 2.0: (env, name, status, category, message); FMI 3.0: no name
        messages.append((args[-3], args[-1].decode()))

    r = simulate_fmu(str(path), output=["lift", "velocity", "pressure", "mode", "bypass_count", "release_count"],
                     debug_logging=True, logger=logger, **kw)
    assert not [m for s, m in messages if s >= 3], "no call failed"
    events = [(h.group(1), float(h.group(2))) for h in (EVENT.match(m) for _, m in messages) if h]
    return r, events


def compare(thesis, si, scale, tol):
    (r0, e0), (r1, e1) = thesis, si
    assert len(e0) > 50, "chatter cycles with their impacts"
    assert [k for k, _ in e1] == [k for k, _ in e0]
    worst = max(abs(t / scale["t"] - tau) / tau for (_, t), (_, tau) in zip(e1, e0))
    print(f"{len(e0)} events, worst relative event time difference {worst:.3e}")
    assert worst < tol
    assert len(r0) == len(r1)
    assert np.max(np.abs(r1["time"] / scale["t"] - r0["time"])) < 1e-9
    for name, s in (("lift", "x"), ("velocity", "v"), ("pressure", "p")):
        d = np.max(np.abs(r1[name] / scale[s] - r0[name])) / np.max(np.abs(r0[name]))
        print(f"{name}: worst difference {d:.3e} of its range")
        assert d < tol, name
    assert np.array_equal(r0["mode"], r1["mode"])
    assert r0["bypass_count"][-1] == r1["bypass_count"][-1] and r0["release_count"][-1] == r1["release_count"][-1]


@pytest.mark.parametrize("version", ["fmi2", "fmi3"])
def test_si_cosimulation_is_the_thesis_run_scaled_back(version):
    suffix = "" if version == "fmi2" else "-fmi3"
    start, scale = mapped()
    thesis = run(FMUS / f"ReliefValve{suffix}.fmu", fmi_type="CoSimulation", stop_time=20.0, output_interval=1e-3)
    si = run(FMUS / f"ReliefValveSI{suffix}.fmu", fmi_type="CoSimulation", stop_time=20.0 * scale["t"],
             output_interval=1e-3 * scale["t"], start_values=start)
    compare(thesis, si, scale, 1e-9)


def test_si_fmi3_cosimulation_with_event_mode_returns_at_the_same_events():
    start, scale = mapped()
    kw = dict(fmi_type="CoSimulation", stop_time=20.0 * scale["t"], output_interval=1e-3 * scale["t"],
              start_values=start)
    (plain, e0), (early, e1) = run(FMUS / "ReliefValveSI-fmi3.fmu", **kw), run(
        FMUS / "ReliefValveSI-fmi3.fmu", use_event_mode=True, early_return_allowed=True, **kw)
    assert len(e0) > 50 and [k for k, _ in e1] == [k for k, _ in e0]
    assert max(abs(a - b) / a for (_, a), (_, b) in zip(e0, e1)) < 1e-12
    # Every event instant adds rows (the left limit and the handled event) off the output grid.
    assert len(early) > len(plain)
    assert early["release_count"][-1] == plain["release_count"][-1]


def test_si_model_exchange_is_the_thesis_run_scaled_back():
    # CVode is the integrator here, and its step decisions are not bit-invariant under the
    # scaling: with relative_tolerance 1e-10 the two runs' event times differ by up to 7.5e-9
    # (relative; measured), the integrator's own error. At 1e-12 they agree to about 6e-12.
    start, scale = mapped()
    thesis = run(FMUS / "ReliefValve.fmu", fmi_type="ModelExchange", relative_tolerance=1e-12, stop_time=20.0,
                 output_interval=1e-3)
    si = run(SI, fmi_type="ModelExchange", relative_tolerance=1e-12, stop_time=20.0 * scale["t"],
             output_interval=1e-3 * scale["t"], start_values=start)
    compare(thesis, si, scale, 1e-9)


@pytest.mark.parametrize("path", SI_FMUS, ids=lambda p: p.name)
def test_fmpy_validates_the_si_fmus(path):
    assert validate_fmu(str(path)) == []


@pytest.mark.parametrize("path", SI_FMUS, ids=lambda p: p.name)
def test_every_real_has_a_defined_unit_and_the_display_units_exist(path):
    md = read_model_description(str(path))
    units = {u.name: u for u in md.unitDefinitions}
    displays = {d.name for u in md.unitDefinitions for d in u.displayUnits}
    assert {"bar", "mm", "l/min"} <= displays
    assert units["Pa"].baseUnit.kg == 1 and units["Pa"].baseUnit.m == -1 and units["Pa"].baseUnit.s == -2
    reals = [v for v in md.modelVariables if v.type in ("Real", "Float64")]
    assert len(reals) > 20
    for v in reals:
        assert v.unit in units, f"{v.name} has unit {v.unit!r}"
    names = {v.name for v in md.modelVariables}
    expected = {"kappa", "delta", "r", "t_ref", "x_ref", "p_ref", "q_ref"}
    assert expected <= names
    for v in md.modelVariables:
        if v.name in expected | {"beta"}:
            assert v.causality == "calculatedParameter", v.name


@pytest.mark.parametrize("path", VALVES, ids=lambda p: p.name)
def test_the_mode_is_the_enumeration_mode_in_every_fmu(path):
    md = read_model_description(str(path))
    mode = next(v for v in md.modelVariables if v.name == "mode")
    assert mode.type == "Enumeration" and mode.declaredType.name == "Mode"
    assert [(i.name, int(i.value)) for i in mode.declaredType.items] == [("flight", 0), ("stick", 1)]


@pytest.mark.parametrize("path", [SI, FMUS / "ReliefValveTLM.fmu"], ids=lambda p: p.name)
@pytest.mark.parametrize("name,value,unit", [("mass", -0.05, "kg"), ("seat_diameter", 0.0, "m"),
                                             ("set_pressure", 0.0, "Pa"), ("set_pressure", -1e5, "Pa"),
                                             ("stiffness", float("nan"), "N/m")])
def test_bad_parameters_are_refused_with_fmi2_error_naming_parameter_and_unit(path, name, value, unit):
    messages = []

    def logger(env, instance, status, category, message):
        messages.append((status, message.decode()))

    with pytest.raises(FMICallException) as refused:
        simulate_fmu(str(path), fmi_type="CoSimulation", start_values={name: value}, logger=logger)
    assert refused.value.status == 3, "fmi2Error"
    errors = [m for s, m in messages if s == 3]
    assert errors and name in errors[-1] and unit in errors[-1], errors
    # The process is alive: the same FMU runs with good values right after.
    r = simulate_fmu(str(path), fmi_type="CoSimulation", stop_time=1e-3, start_values={name: 1.1 * P_SET}
                     if name == "set_pressure" else {})
    assert r["time"][-1] == pytest.approx(1e-3)
