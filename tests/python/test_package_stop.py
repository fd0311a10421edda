"""A real valve in the relief_valve package (issue 18, hydraulics.md §6): the shape in Params
and in SI parameter files, stop events and the "stick at stop" mode against the `valve`
command, the equilibrium's Jacobian with f'(x) and Cd'(x), the static characteristic, and
bad shapes refused before any run."""

import csv
import math
import os
import pathlib
import subprocess

import numpy as np
import pytest

import relief_valve as rv

ROOT = pathlib.Path(__file__).resolve().parents[2]
TARGET = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
VALVE = TARGET / "release" / "valve"
S6 = ROOT / "docs" / "figures" / "characteristic-s6.toml"

# The §6 valve (m = 0.2 kg, D = 50 mm, p_set = 3 bar, 10 mm stop), with a small volume.
BASE = dict(
    mass=0.2,
    stiffness=5890.486225480862,
    damping=9.73,
    set_pressure=3.0e5,
    seat_diameter=0.05,
    discharge_coefficient=0.7,
    density=1000.0,
    bulk_modulus=1.96e9,
    volume=0.1,
    pump_flow=0.01,
    max_lift=0.01,
    stop_restitution=0.8,
)


def valve(*args, check=True):
    return subprocess.run([str(VALVE), *map(str, args)], capture_output=True, text=True, check=check)


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def toml(path, values):
    lines = []
    for k, v in values.items():
        lines.append(f"{k} = [{', '.join(map(repr, v))}]" if isinstance(v, (list, tuple)) else f"{k} = {v!r}")
    path.write_text("\n".join(lines) + "\n")
    return path


def relative(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-300)) if len(a) else 0.0


@pytest.mark.parametrize(
    "changes, t_end, surfaces",
    [
        # Against the seat and the stop in turn (a period-one orbit with one impact at each).
        ({}, 0.2, {"seat", "stop"}),
        # Above the stop's flow: chatter against the stop, the bypass, then resting on it.
        ({"volume": 1.0, "pump_flow": 0.03}, 0.3, {"stop"}),
    ],
)
def test_a_stop_run_agrees_with_the_command(tmp_path, changes, t_end, surfaces):
    path = toml(tmp_path / "valve.toml", dict(BASE, **changes))
    samples, events = tmp_path / "s.csv", tmp_path / "e.csv"
    dt = 1e-3
    valve("simulate", "--params", path, "--t-end", t_end, "--dt", dt, "--output", samples, "--events", events)
    si = rv.si_valve(path)
    t_ref = si.scales["t_ref"]
    run = rv.simulate(si.params, initial=si.initial, t_end=t_end / t_ref, dt=dt / t_ref)
    cli = read_csv(events)
    assert len(cli) == len(run.events) > 20
    assert [r["kind"] for r in cli] == list(run.events["kind"])
    assert [r["surface"] for r in cli] == list(run.events["surface"])
    assert set(run.events["surface"]) == surfaces
    # The command writes SI: its seconds are the model's times times t_ref.
    assert relative(run.events["time"] * t_ref, [float(r["time [s]"]) for r in cli]) < 1e-12
    assert relative(run.events["lift"] * si.scales["x_ref"], [float(r["lift [m]"]) for r in cli]) < 1e-12
    cli_samples = read_csv(samples)
    n = min(len(cli_samples), len(run.samples))
    assert n > 150
    modes = [rv.MODES[m] for m in run.samples["mode"][:n]]
    assert modes == [r["mode"] for r in cli_samples[:n]]
    if "bypass" in set(run.events["kind"]):
        # Resting on the stop: the lift is the stop's, in the samples and at the end.
        assert run.final_mode == "stick at stop"
        resting = run.samples["mode"] == rv.MODES.index("stick at stop")
        assert resting.sum() > 100
        assert np.all(run.samples["lift"][resting] == si.params.max_lift)
        # The valve flow there is Cd·π·D·x_max·√(2p/ρ), in model units g·y1_max·√y3 (g = 1).
        flow = si.params.max_lift * np.sqrt(run.samples["pressure"][resting])
        assert np.allclose(run.samples["valve_flow"][resting], flow, rtol=1e-15)


def test_a_thesis_run_has_no_stop_events():
    run = rv.simulate(rv.Params(q=0.012), t_end=8, dt=None)
    assert len(run.events) > 40
    assert set(run.events["surface"]) == {"seat"}


def f_and_slope(a, y_max, y1):
    s = y1 / y_max
    f = 1 + a[0] * s + a[1] * s**2 + a[2] * s**3
    return f, (a[0] + 2 * a[1] * s + 3 * a[2] * s**2) / y_max


def test_the_equilibrium_jacobian_is_the_hand_derived_one():
    # Flight field (model.md §2 with hydraulics.md §6): y1' = y2,
    # y2' = −κ·y2 − (y1 + δ) + f(y1)·y3, y3' = β·(q − g(y1)·y1·√y3). At rest its Jacobian is
    # [[0, 1, 0], [f'·y3 − 1, −κ, f], [−β·(g'·y1 + g)·√y3, 0, −β·g·y1/(2·√y3)]].
    a, c = (0.3, -0.2, 0.05), (0.25, -0.15)
    p = rv.Params(q=3.0, kappa=1.25, beta=20.0, max_lift=2.0, area_coefficients=a, discharge_coefficients=c)
    e = rv.equilibrium(p)
    y1, y3 = e["lift"], e["pressure"]
    assert not e["on_stop"] and 0 < y1 < p.max_lift
    f, df = f_and_slope(a, p.max_lift, y1)
    s = y1 / p.max_lift
    g, dg = 1 + c[0] * s + c[1] * s**2, (c[0] + 2 * c[1] * s) / p.max_lift
    # The equilibrium: the spring balances f·y3 and the valve passes q.
    assert abs(f * y3 - (y1 + p.delta)) < 1e-12 * y3
    assert abs(g * y1 * math.sqrt(y3) - p.q) < 1e-12 * p.q
    hand = np.array(
        [
            [0.0, 1.0, 0.0],
            [df * y3 - 1.0, -p.kappa, f],
            [-p.beta * (dg * y1 + g) * math.sqrt(y3), 0.0, -p.beta * g * y1 / (2 * math.sqrt(y3))],
        ]
    )
    assert np.allclose(np.array(e["jacobian"]), hand, rtol=1e-13, atol=1e-13)
    # f' and g' matter here: without them the Jacobian differs in its first column.
    assert abs(df * y3) > 0.1 and abs(dg * y1 * math.sqrt(y3)) > 0.1
    key = lambda z: (z.real, z.imag)  # noqa: E731
    ours = sorted((complex(*z) for z in e["eigenvalues"]), key=key)
    numpy = sorted(np.linalg.eigvals(hand), key=key)
    assert np.allclose(ours, numpy, rtol=1e-10)


def test_the_equilibrium_of_a_file_agrees_with_the_command():
    si = rv.si_valve(S6)
    out = valve("equilibrium", "--params", S6).stdout
    import json

    cli = json.loads(out)
    e = rv.equilibrium(si.params)
    assert cli["lift"] == e["lift"] and cli["pressure"] == e["pressure"]
    assert [tuple(z) for z in cli["eigenvalues"]] == e["eigenvalues"]
    si_eig = [complex(*z) for z in cli["si"]["eigenvalues"]]
    assert np.allclose(si_eig, [complex(*z) / si.scales["t_ref"] for z in e["eigenvalues"]], rtol=1e-15)


def test_the_characteristic_equals_the_command_s(tmp_path):
    out = tmp_path / "c.csv"
    valve("characteristic", "--params", S6, "--n", 21, "--output", out)
    cli = read_csv(out)
    si = rv.si_valve(S6)
    flows = [float(r["flow [m3/s]"]) for r in cli]
    c = rv.characteristic(si, flows=flows)
    assert list(c["lift"]) == [float(r["lift [m]"]) for r in cli]
    assert list(c["gauge_pressure"]) == [float(r["gauge_pressure [Pa]"]) for r in cli]
    assert list(c["on_stop"]) == [r["on_stop"] == "true" for r in cli]
    assert c["on_stop"].any() and not c["on_stop"].all()
    # On the stop the plug is held: no eigenvalues.
    assert np.isnan(c["eig1_re"][c["on_stop"]]).all()
    # The stop's flow is where the characteristic reaches the stop (hydraulics.md §6: Q_nom,
    # at 1.1·p_set and full lift: Cd·π·D·x_max·√(2·1.1·p_set/ρ)).
    q_nom = 0.7 * math.pi * 0.05 * 0.01 * math.sqrt(2 * 1.1 * 3e5 / 1000)
    assert abs(si.stop_flow - q_nom) < 1e-12 * q_nom


@pytest.mark.parametrize(
    "key, value, needle",
    [
        ("max_lift", 0.0, "max_lift = 0 m"),
        ("max_lift", -1e-3, "max_lift = -0.001 m"),
        ("stop_restitution", 1.0, "stop_restitution = 1 1"),
        ("stop_restitution", 0.0, "stop_restitution = 0 1"),
        ("area_coefficients", [-1.5, 0.0, 0.0], "area_coefficients = -0.5 1"),
        ("area_cap", 0.9, "area_cap = 0.9 1"),
        ("discharge_coefficients", [-0.8, 0.0], "discharge_coefficients"),
        # The initial state is the library's check too: its numbers read as the command's.
        ("lift", -1e-9, r"lift = -1e-9 m is outside its domain$"),
        ("pressure", -1e7, r"pressure = -1e7 Pa is outside its domain$"),
    ],
)
def test_bad_shapes_in_a_file_are_refused_with_parameter_and_unit(tmp_path, key, value, needle):
    path = toml(tmp_path / "bad.toml", dict(BASE, **{key: value}))
    with pytest.raises(ValueError, match=needle) as e:
        rv.si_valve(path)
    cli = valve("simulate", "--params", path, "--t-end", 0.01, check=False)
    assert cli.returncode == 2
    # The package's message is the command's (after the file's name).
    assert str(e.value).split(": ", 1)[1] in cli.stderr
    with pytest.raises(ValueError, match=needle):
        rv.si_valve(dict(BASE, **{key: value}))


@pytest.mark.parametrize(
    "changes, needle",
    [
        ({"max_lift": 0.0}, "max_lift = 0 is outside"),
        ({"max_lift": float("nan")}, "max_lift = NaN"),
        ({"max_lift": 1.0, "stop_restitution": 1.5}, "stop_restitution = 1.5"),
        ({"max_lift": 1.0, "area_coefficients": (-2.0, 0.0, 0.0)}, "area_coefficients = -1"),
        ({"max_lift": 1.0, "area_cap": 0.5}, "area_cap = 0.5"),
        ({"max_lift": 1.0, "discharge_coefficients": (0.0, -1.5)}, "discharge_coefficients = -0.5"),
        ({"area_coefficients": (0.1, 0.0, 0.0)}, "finite when area or discharge coefficients"),
    ],
)
def test_bad_dimensionless_shapes_are_refused(changes, needle):
    with pytest.raises(ValueError, match=needle):
        rv.Params(**changes)


@pytest.mark.parametrize(
    "value", [(0.1, 0.2), "abc", None, (0.1, 0.2, "x"), 1.0]
)
def test_shape_coefficients_must_be_tuples_of_reals(value):
    with pytest.raises(ValueError, match="area_coefficients"):
        rv.Params(max_lift=1.0, area_coefficients=value)


def test_thesis_analyses_refuse_a_shape_rather_than_ignore_it():
    p = rv.Params(q=3.0, max_lift=1.0)
    for call in (
        lambda: rv.orbit(p),
        lambda: rv.poincare(p, samples=2),
        lambda: rv.regime(p),
        lambda: rv.border(p),
    ):
        with pytest.raises(ValueError, match="max_lift: this analysis takes the thesis valve"):
            call()


def test_an_si_dict_is_checked_before_any_run():
    with pytest.raises(ValueError, match="unknown keys 'max_lfit'"):
        rv.si_valve(dict(BASE, max_lfit=0.01))
    with pytest.raises(ValueError, match="missing field `mass`"):
        rv.si_valve({k: v for k, v in BASE.items() if k != "mass"})
    with pytest.raises(ValueError, match="max_lift = inf"):
        rv.si_valve(dict(BASE, max_lift=float("inf")))
    with pytest.raises(ValueError, match="max_lift"):
        rv.si_valve(dict(BASE, max_lift="0.01"))
    # A start past the stop is refused as the simulator would.
    with pytest.raises(ValueError, match="lift"):
        rv.si_valve(dict(BASE, lift=0.02))
