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
    assert [(i.name, int(i.value)) for i in mode.declaredType.items] == [("flight", 0), ("stick", 1),
                                                                          ("at_stop", 2)]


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


# A real valve (hydraulics.md §6): the reservoir + valve case, m = 0.2 kg, D = 50 mm, p_set = 3 bar,
# x_max = 10 mm, k = A*0.1*p_set/x_max, c = 9.73 N.s/m, Cd = 0.7, r = r_s = 0.8, water
# (E = rho*1400^2), V = 10 m3; Q_nom = Cd*pi*D*x_max*sqrt(2*1.1*p_set/rho), about 28.2 l/s.
AREA6 = math.pi * 0.05 ** 2 / 4
STOP_CASE = {"mass": 0.2, "stiffness": AREA6 * 0.1 * 3e5 / 0.01, "damping": 9.73, "set_pressure": 3e5,
             "seat_diameter": 0.05, "discharge_coefficient": 0.7, "density": 1000.0, "restitution": 0.8,
             "bulk_modulus": 1000.0 * 1400.0 ** 2, "volume": 10.0, "max_lift": 0.01, "stop_restitution": 0.8}
Q_NOM = 0.7 * math.pi * 0.05 * 0.01 * math.sqrt(2 * 1.1 * 3e5 / 1000.0)
STOP_EVENT = re.compile(r"^(stop )?(impact|bypass|settle|release) at t = (\S+):")
SHAPE_UNITS = {"max_lift": "m", "stop_restitution": "1", "area_coefficient_1": "1", "area_coefficient_2": "1",
               "area_coefficient_3": "1", "area_cap": "1", "discharge_coefficient_1": "1",
               "discharge_coefficient_2": "1", "y1_max": "1"}


def run_stop(path, start, **kw):
    messages = []

    def logger(*args):
        messages.append((args[-3], args[-1].decode()))

    r = simulate_fmu(str(path), output=["lift", "pressure", "mode", "stop_impact_count", "impact_count"],
                     debug_logging=True, logger=logger, start_values={"lift_stop": 1, **start}, **kw)
    assert not [m for s, m in messages if s >= 3], "no call failed"
    events = [("stop " if h.group(1) else "") + h.group(2) for h in (STOP_EVENT.match(m) for _, m in messages) if h]
    times = [float(h.group(3)) for h in (STOP_EVENT.match(m) for _, m in messages) if h]
    return r, list(zip(events, times))


def native_stop_events(tmp_path, pump_flow, t_end):
    """The native simulator's events (valve simulate --params), kind and surface as the log shows them."""
    import subprocess
    text = "".join(f"{k} = {v!r}\n" for k, v in STOP_CASE.items()) + f"pump_flow = {pump_flow!r}\n"
    params = tmp_path / "stop.toml"
    params.write_text(text)
    events = tmp_path / "events.csv"
    subprocess.run([str(TARGET / "release" / "valve"), "simulate", "--params", str(params), "--t-end", str(t_end),
                    "--events", str(events)], check=True, capture_output=True)
    out = []
    for line in events.read_text().splitlines()[1:]:
        cols = line.split(",")
        out.append((("stop " if cols[-1] == "stop" else "") + cols[1], float(cols[0])))
    return out


@pytest.mark.parametrize("fmi_type,tol", [("CoSimulation", 1e-12), ("ModelExchange", 1e-6)])
@pytest.mark.parametrize("suffix", ["", "-fmi3"])
def test_si_with_a_stop_chatters_against_it_at_the_native_event_times(tmp_path, fmi_type, tol, suffix):
    """At 90 % of Q_nom the plug chatters against the stop (tests/stop_case.rs). Co-Simulation runs the
    native simulator inside on the same scaled valve as the CLI (measured: identical event times;
    1e-12 relative allowed for the SI conversion); Model Exchange is CVode's (rtol 1e-12) with its
    own event location (measured: 1.3e-7 relative at worst over 56 events; 1e-6 allowed)."""
    t_end = 0.3
    q = 0.9 * Q_NOM
    native = native_stop_events(tmp_path, q, t_end)
    r, events = run_stop(FMUS / f"ReliefValveSI{suffix}.fmu", {**STOP_CASE, "pump_flow": q}, fmi_type=fmi_type,
                         stop_time=t_end, output_interval=1e-4, relative_tolerance=1e-12)
    at_stop = [e for e in native if e[0] == "stop impact"]
    assert len(at_stop) > 5, native
    n = min(len(native), len(events))
    assert n >= 0.9 * len(native), (len(native), len(events))
    assert [k for k, _ in events[:n]] == [k for k, _ in native[:n]]
    worst = max(abs(a - b) / b for (_, a), (_, b) in zip(events[:n], native[:n]))
    print(f"{fmi_type}: {n} events ({len(at_stop)} stop impacts), worst relative time {worst:.2e}")
    assert worst < tol
    assert np.max(r["lift"]) <= 0.01 * (1 + 1e-9), "never past the stop"
    assert r["stop_impact_count"][-1] > 5


@pytest.mark.parametrize("fmi_type", ["CoSimulation", "ModelExchange"])
def test_at_rated_flow_the_si_fmu_rests_at_stop(fmi_type):
    """At 100 % of Q_nom the open equilibrium is on the stop (p = 1.1*p_set balances k*(x_max + x0)):
    started against it with 1 % more pressure the plug stays, mode at_stop, the pressure -> 3.3 bar."""
    start = {**STOP_CASE, "pump_flow": Q_NOM, "lift": 0.01, "pressure": 1.01 * 3.3e5}
    r, events = run_stop(SI, start, fmi_type=fmi_type, stop_time=1.0, output_interval=1e-2, relative_tolerance=1e-10)
    assert set(r["mode"]) == {2}, "at_stop throughout"
    assert np.all(r["lift"] == 0.01)
    assert abs(r["pressure"][-1] / 3.3e5 - 1) < 1e-5
    assert events == []


@pytest.mark.parametrize("name,value,needle", [("max_lift", -1e-3, "max_lift = -0.001 m"),
                                               ("stop_restitution", 1.0, "stop_restitution"),
                                               ("area_cap", 0.5, "area_cap"),
                                               ("area_coefficient_1", -3.0, "area_coefficients")])
def test_bad_shape_values_are_refused_with_fmi2_error_naming_them(name, value, needle):
    messages = []

    def logger(env, instance, status, category, message):
        messages.append((status, message.decode()))

    with pytest.raises(FMICallException) as refused:
        simulate_fmu(str(SI), fmi_type="CoSimulation", logger=logger,
                     start_values={"lift_stop": 1, "max_lift": 0.01, name: value})
    assert refused.value.status == 3, "fmi2Error"
    errors = [m for s, m in messages if s == 3]
    assert errors and needle in errors[-1], errors


@pytest.mark.parametrize("path", SI_FMUS, ids=lambda p: p.name)
def test_the_shape_parameters_have_their_units_and_the_switches_are_enumerations(path):
    md = read_model_description(str(path))
    by_name = {v.name: v for v in md.modelVariables}
    for name, unit in SHAPE_UNITS.items():
        assert by_name[name].unit == unit, name
    for name in ("lift_stop", "area_capped"):
        v = by_name[name]
        assert v.type == "Enumeration" and v.declaredType.name == "Switch" and v.causality == "parameter"
        assert int(v.start) == 0, "the default: the thesis valve"
    assert by_name["y1_max"].causality == "calculatedParameter"
