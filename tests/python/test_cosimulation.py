"""Co-Simulation through fmpy against the native simulator."""

import re

import numpy as np
import pytest
from fmpy import simulate_fmu

from fmu import FMU, reference

OUTPUTS = ["lift", "velocity", "pressure", "mode", "impact_count", "bypass_count", "release_count", "q"]
EVENT = re.compile(r"^(impact|bypass|settle|release) at t = (\S+):")


def events_of(messages, kinds):
    out = []
    for m in messages:
        hit = EVENT.match(m)
        if hit and hit.group(1) in kinds:
            out.append((hit.group(1), float(hit.group(2))))
    return out


def run_cs(interval, **kw):
    messages = []

    def logger(env, name, status, category, message):
        messages.append(message.decode())

    r = simulate_fmu(str(FMU), fmi_type="CoSimulation", output_interval=interval, output=OUTPUTS,
                     debug_logging=True, logger=logger, **kw)
    return r, messages


@pytest.fixture(scope="module")
def native():
    return reference("--t-end", 20, "--dt", 1e-3)


def native_kinds(native, kinds):
    return [(e["kind"], e["time"]) for e in native["events"] if e["kind"] in kinds]


@pytest.mark.parametrize("interval", [1e-3, 1e-5, 0.1, 2.0])
def test_cs_matches_native(native, interval):
    r, messages = run_cs(interval)
    assert r["time"][-1] == pytest.approx(20.0, abs=1e-9)
    # The native run samples every 1e-3: compare at the communication points it contains.
    t_native = np.asarray(native["time"])
    stride = max(1, int(round(1e-3 / interval)))
    rows = r[::stride] if interval < 1e-3 else r
    idx = np.rint(rows["time"] / 1e-3).astype(int)
    assert np.max(np.abs(t_native[idx] - rows["time"])) < 1e-9
    for name in ("lift", "velocity", "pressure"):
        diff = np.max(np.abs(np.asarray(native[name])[idx] - rows[name]))
        assert diff < 1e-8, f"{name} differs from the native run by {diff} (interval {interval})"
    assert np.array_equal(np.asarray(native["mode"])[idx].astype(int), rows["mode"])
    # Events: the same releases and bypasses at the same times, the same counts.
    kinds = {"release", "bypass"}
    ours, theirs = events_of(messages, kinds), native_kinds(native, kinds)
    assert len(theirs) >= 8, "the default experiment has several chatter cycles"
    assert [k for k, _ in ours] == [k for k, _ in theirs]
    assert np.max(np.abs(np.array([t for _, t in ours]) - np.array([t for _, t in theirs]))) < 1e-8
    counts = {k: sum(e["kind"] == k for e in native["events"]) for k in ("impact", "bypass", "release")}
    assert r["impact_count"][-1] == counts["impact"]
    assert r["bypass_count"][-1] == counts["bypass"]
    assert r["release_count"][-1] == counts["release"]


def test_time_varying_input_matches_native(tmp_path):
    ramp = np.array([(0.0, 0.005), (20.0, 0.03)], dtype=[("time", np.float64), ("q", np.float64)])
    r, _ = run_cs(1e-3, input=ramp)
    q = r["q"]
    assert q[1] == pytest.approx(0.005) and q[-1] == pytest.approx(0.03, abs=1e-5)
    # fmpy sets q(t_k) before the step from t_k and records it after: row k + 1 holds it.
    schedule = tmp_path / "schedule.csv"
    schedule.write_text("".join(f"{float(t)!r},{float(qq)!r}\n" for t, qq in zip(r["time"][:-1], q[1:])))
    native = reference("--t-end", 20, "--dt", 1e-3, "--cut", "--schedule", schedule)
    for name in ("lift", "velocity", "pressure"):
        diff = np.max(np.abs(np.asarray(native[name]) - r[name]))
        assert diff < 1e-8, f"{name}: {diff}"
    assert r["release_count"][-1] == sum(e["kind"] == "release" for e in native["events"])
    assert r["bypass_count"][-1] == sum(e["kind"] == "bypass" for e in native["events"])
    # The input matters: the run differs from the constant-q run.
    constant = reference("--t-end", 20, "--dt", 1e-3)
    assert np.max(np.abs(np.asarray(constant["pressure"]) - r["pressure"])) > 1e-3
