"""Model Exchange through fmpy's CVode and Euler solvers."""

import re

import numpy as np
import pytest
from fmpy import simulate_fmu

from fmu import FMU, reference

OUTPUTS = ["lift", "velocity", "pressure", "mode", "impact_count", "bypass_count", "release_count"]
RELEASE = re.compile(r"^release at t = (\S+):")


@pytest.fixture(scope="module")
def native():
    return reference("--t-end", 20, "--dt", 1e-3)


def run_me(**kw):
    messages = []

    def logger(env, name, status, category, message):
        messages.append((status, message.decode()))

    r = simulate_fmu(str(FMU), fmi_type="ModelExchange", output=OUTPUTS, debug_logging=True, logger=logger, **kw)
    return r, messages


def test_cvode_completes_every_chatter_and_releases_on_time(native):
    r, messages = run_me(relative_tolerance=1e-10, output_interval=1e-3)
    assert r["time"][-1] == pytest.approx(20.0, abs=1e-9)
    assert not [m for s, m in messages if s >= 3], "no call failed"
    releases = [float(RELEASE.match(m).group(1)) for _, m in messages if RELEASE.match(m)]
    expected = [e["time"] for e in native["events"] if e["kind"] == "release"]
    assert len(expected) >= 4
    assert len(releases) == len(expected)
    assert np.max(np.abs(np.array(releases) - np.array(expected))) < 1e-5
    # Every chatter sequence ends in the bypass, not in a stall of ever-smaller flights.
    assert r["bypass_count"][-1] == sum(e["kind"] == "bypass" for e in native["events"])
    n_impacts = sum(e["kind"] == "impact" for e in native["events"])
    assert r["impact_count"][-1] <= 2 * n_impacts
    # The plug never stays below the seat: only the importer's overshoot before an event.
    assert r["lift"].min() > -1e-9


def test_euler_never_falls_through_the_seat():
    h = 1e-3
    r, messages = run_me(solver="Euler", step_size=h, output_interval=h)
    assert r["time"][-1] == pytest.approx(20.0, abs=1e-9)
    assert not [m for s, m in messages if s >= 3]
    # Below the seat by at most one step's own motion (before the event update clamps it).
    assert r["lift"].min() >= -h * np.abs(r["velocity"]).max()
    assert r["impact_count"][-1] > 0
