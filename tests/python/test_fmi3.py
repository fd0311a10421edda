"""The FMI 3.0 FMU: fmpy's validation, the 75 symbols (each called), Co-Simulation with and
without event mode / early return and Model Exchange through fmpy against the native simulator,
FMU state, and the FMI 2.0 and FMI 3.0 FMUs giving identical Co-Simulation results."""

import re
import subprocess
import sys
import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from fmu import FMU, reference, run_isolated
from fmu3 import FMU3, SIGNATURES3, SO3

OUTPUTS = ["lift", "velocity", "pressure", "mode", "impact_count", "bypass_count", "release_count", "valve_flow"]
EVENT = re.compile(r"^(impact|bypass|settle|release) at t = (\S+):")


def run3(**kw):
    messages = []

    def logger(env, status, category, message):
        messages.append((status, message.decode()))

    r = simulate_fmu(str(FMU3), output=OUTPUTS, debug_logging=True, logger=logger, **kw)
    return r, messages


def events_of(messages):
    return [(m.group(1), float(m.group(2))) for m in (EVENT.match(x) for _, x in messages) if m]


@pytest.fixture(scope="module")
def native():
    return reference("--t-end", 20, "--dt", 1e-3)


def native_events(native):
    return [(e["kind"], e["time"]) for e in native["events"]]


def test_fmpy_validate_finds_no_problems():
    assert validate_fmu(str(FMU3)) == []
    out = subprocess.run([sys.executable, "-m", "fmpy", "validate", str(FMU3)], capture_output=True, text=True)
    assert out.returncode == 0 and "No problems found" in out.stdout, out.stdout + out.stderr


def test_exports_all_75_functions(tmp_path):
    with zipfile.ZipFile(FMU3) as z:
        z.extract(SO3, tmp_path)
        names = set(z.namelist())
    assert {"documentation/index.html", "extra/reference/samples.csv", "extra/reference/events.csv",
            "modelDescription.xml"} <= names
    nm = subprocess.run(["nm", "-D", "--defined-only", str(tmp_path / SO3)],
                        capture_output=True, text=True, check=True).stdout
    text = {line.split()[-1] for line in nm.splitlines() if " T " in line and line.split()[-1].startswith("fmi3")}
    every = {line.split()[-1] for line in nm.splitlines() if line.split()[-1].startswith("fmi3")}
    assert len(SIGNATURES3) == 75
    assert text == every == set(SIGNATURES3)


def check_against_native(r, messages, native, tol):
    assert r["time"][-1] == pytest.approx(20.0, abs=1e-9)
    assert not [m for s, m in messages if s >= 3], "no call failed"
    ours, theirs = events_of(messages), native_events(native)
    assert len(theirs) > 50
    assert [k for k, _ in ours] == [k for k, _ in theirs]
    assert np.max(np.abs(np.array([t for _, t in ours]) - np.array([t for _, t in theirs]))) < tol
    counts = {k: sum(e["kind"] == k for e in native["events"]) for k in ("impact", "bypass", "release")}
    assert r["impact_count"][-1] == counts["impact"]
    assert r["bypass_count"][-1] == counts["bypass"]
    assert r["release_count"][-1] == counts["release"]


def test_cs_without_event_mode_matches_native(native):
    r, messages = run3(fmi_type="CoSimulation", output_interval=1e-3)
    check_against_native(r, messages, native, 1e-8)
    assert len(r) == 20001, "no early returns without event mode"
    idx = np.rint(r["time"] / 1e-3).astype(int)
    for name in ("lift", "velocity", "pressure"):
        assert np.max(np.abs(np.asarray(native[name])[idx] - r[name])) < 1e-8


def test_cs_with_event_mode_returns_early_at_every_event(native):
    r, messages = run3(fmi_type="CoSimulation", output_interval=1e-3, use_event_mode=True,
                       early_return_allowed=True)
    check_against_native(r, messages, native, 1e-8)
    # fmpy records a row after each early return (the left limit) and one after the event
    # update: every event instant of the native run appears twice, at exactly its time.
    instants = sorted({t for _, t in native_events(native)})
    t = r["time"]
    k = np.rint(t / 1e-3)
    off_grid = t[np.abs(t - k * 1e-3) > 1e-12]
    assert len(off_grid) == 2 * len(instants)
    assert np.array_equal(off_grid[::2], np.array(instants))
    assert np.array_equal(off_grid[1::2], np.array(instants))
    # Before/after rows: the counters step by the events of that instant; the plug is on the seat.
    for i in np.nonzero(np.abs(t - k * 1e-3) > 1e-12)[0][::2]:
        before, after = r[i], r[i + 1]
        total = lambda x: x["impact_count"] + x["bypass_count"] + x["release_count"]
        assert total(after) > total(before), f"t = {t[i]}"
        assert abs(before["lift"]) < 1e-9 and after["lift"] == 0.0
    # Between the events the run is the uninterrupted one: the grid rows equal the plain CS run.
    plain, _ = run3(fmi_type="CoSimulation", output_interval=1e-3)
    grid = np.abs(t - k * 1e-3) <= 1e-12
    rows = r[grid]
    _, first = np.unique(rows["time"], return_index=True)
    rows = rows[first]
    assert len(rows) == len(plain)
    for name in ("lift", "velocity", "pressure"):
        assert np.max(np.abs(rows[name] - plain[name])) < 1e-12, name


def test_me_with_cvode_matches_native(native):
    r, messages = run3(fmi_type="ModelExchange", relative_tolerance=1e-10, output_interval=1e-3)
    assert r["time"][-1] == pytest.approx(20.0, abs=1e-9)
    assert not [m for s, m in messages if s >= 3]
    ours = [t for k, t in events_of(messages) if k == "release"]
    theirs = [t for k, t in native_events(native) if k == "release"]
    assert len(theirs) >= 4 and len(ours) == len(theirs)
    assert np.max(np.abs(np.array(ours) - np.array(theirs))) < 1e-5
    assert r["bypass_count"][-1] == sum(k == "bypass" for k, _ in native_events(native))
    assert r["lift"].min() > -1e-9


@pytest.mark.parametrize("interval", [1e-3, 0.1])
def test_fmi2_and_fmi3_cosimulation_results_are_identical(interval):
    ramp = np.array([(0.0, 0.005), (20.0, 0.03)], dtype=[("time", np.float64), ("q", np.float64)])
    for kw in ({}, {"input": ramp}):
        r2 = simulate_fmu(str(FMU), fmi_type="CoSimulation", output_interval=interval, output=OUTPUTS, **kw)
        r3 = simulate_fmu(str(FMU3), fmi_type="CoSimulation", output_interval=interval, output=OUTPUTS, **kw)
        assert len(r2) == len(r3)
        for name in ["time"] + OUTPUTS:
            assert np.array_equal(r2[name], r3[name]), name


STATE = r'''
from fmu3 import *
import ctypes as C
lib = Library3()
c = lib.start(CS, params={"q": 0.012})
t = 0.0
def steps(n, h=0.1):
    global t
    out = []
    for _ in range(n):
        st, ev, early, last = lib.do_step(c, t, h)
        assert st == OK and not ev and not early, lib.errors()
        t += h
        out.append(lib.state_bytes(c))
    return out
steps(30)
st = C.c_void_p()
assert lib.fmi3GetFMUState(c, C.byref(st)) == OK
t0 = t
'''


def test_fmu_state_get_step_set_step_is_bit_identical():
    rc, out, err = run_isolated(STATE + r'''
a = steps(40)
assert lib.fmi3SetFMUState(c, st) == OK
t = t0
b = steps(40)
assert a == b and a[0] != a[-1]
print("SAME")
''')
    assert rc == 0, err
    assert "SAME" in out


def test_fmu_state_serialized_restores_in_a_fresh_process(tmp_path):
    blob, expected = tmp_path / "state.bin", tmp_path / "expected.txt"
    rc, out, err = run_isolated(STATE + r'''
size = C.c_size_t()
assert lib.fmi3SerializedFMUStateSize(c, st, C.byref(size)) == OK
buf = C.create_string_buffer(size.value)
assert lib.fmi3SerializeFMUState(c, st, buf, size) == OK
open(%r, "wb").write(buf.raw)
open(%r, "w").write("\n".join(x.hex() for x in steps(40)))
''' % (str(blob), str(expected)))
    assert rc == 0, err
    rc, out, err = run_isolated(r'''
from fmu3 import *
import ctypes as C
lib = Library3()
c = lib.instantiate(CS)
data = open(%r, "rb").read()
st = C.c_void_p()
assert lib.fmi3DeserializeFMUState(c, data, len(data), C.byref(st)) == OK, lib.errors()
assert lib.fmi3SetFMUState(c, st) == OK
t = lib.get_real(c, "time")[0]
got = []
for _ in range(40):
    s, ev, early, last = lib.do_step(c, t, 0.1)
    assert s == OK, lib.errors()
    t += 0.1
    got.append(lib.state_bytes(c).hex())
assert "\n".join(got) == open(%r).read()
# Altered or truncated blobs, and an FMI 2.0 blob, are refused.
for bad in (data[:-1], data[:10], bytes([data[0] ^ 1]) + data[1:], data[:40] + bytes([data[40] ^ 0x10]) + data[41:]):
    s2 = C.c_void_p()
    assert lib.fmi3DeserializeFMUState(c, bad, len(bad), C.byref(s2)) == ERROR and not s2.value
import fmu
lib2 = fmu.Library()
c2 = lib2.start(fmu.CS)
s2 = C.c_void_p()
assert lib2.fmi2GetFMUstate(c2, C.byref(s2)) == OK
size = C.c_size_t()
assert lib2.fmi2SerializedFMUstateSize(c2, s2, C.byref(size)) == OK
buf = C.create_string_buffer(size.value)
assert lib2.fmi2SerializeFMUstate(c2, s2, buf, size) == OK
s3 = C.c_void_p()
assert lib.fmi3DeserializeFMUState(c, buf.raw, size.value, C.byref(s3)) == ERROR
assert any("another FMU" in m for m in lib.errors()), lib.errors()
print("RESTORED")
''' % (str(blob), str(expected)))
    assert rc == 0, err
    assert "RESTORED" in out
