"""The FMU as files: fmpy's validation, the exported symbols, the model description."""

import pathlib
import subprocess
import sys
import zipfile

from fmpy.validation import validate_fmu

from fmu import FMU, ROOT, SIGNATURES, VR, VR_INT, VR_STOP_INT, run_isolated, value_references


def test_fmpy_validate_finds_no_problems():
    assert validate_fmu(str(FMU)) == []
    out = subprocess.run([sys.executable, "-m", "fmpy", "validate", str(FMU)], capture_output=True, text=True)
    assert out.returncode == 0 and "No problems found" in out.stdout, out.stdout + out.stderr


def test_exports_all_44_functions_and_no_other_fmi_symbol(tmp_path):
    with zipfile.ZipFile(FMU) as z:
        z.extract("binaries/linux64/ReliefValve.so", tmp_path)
    nm = subprocess.run(["nm", "-D", "--defined-only", str(tmp_path / "binaries/linux64/ReliefValve.so")],
                        capture_output=True, text=True, check=True).stdout
    exported = {line.split()[-1] for line in nm.splitlines() if line.split()[-1].startswith("fmi2")}
    text = {line.split()[-1] for line in nm.splitlines() if " T " in line and line.split()[-1].startswith("fmi2")}
    assert len(SIGNATURES) == 44
    assert exported == set(SIGNATURES)
    assert text == set(SIGNATURES), "every fmi2 symbol must be a function"


def test_the_tests_use_the_value_references_of_the_model_description():
    declared = value_references()
    assert {**VR, **VR_INT, **VR_STOP_INT} == declared


def test_the_packaged_model_description_is_the_checked_in_one():
    with zipfile.ZipFile(FMU) as z:
        packaged = z.read("modelDescription.xml").decode()
        names = set(z.namelist())
    assert packaged == (ROOT / "modelDescription" / "ReliefValve" / "fmi2" / "modelDescription.xml").read_text()
    assert {"documentation/index.html", "extra/reference/samples.csv", "extra/reference/events.csv"} <= names
    html = zipfile.ZipFile(FMU).read("documentation/index.html").decode()
    for needle in ("y3' = β·(q − y1·√y3)", "bypass", "valve_flow", "How to use"):
        assert needle in html


def test_every_function_is_called_from_a_test():
    """Calls each of the 44 functions (ME and CS instances) and checks it answers with a status
    (or, for the three without one, a value); unsupported ones return fmi2Error and log."""
    rc, out, err = run_isolated(r'''
import ctypes as C
lib = Library()
called = set()
def call(name, *args):
    called.add(name)
    return getattr(lib, name)(*args)
assert call("fmi2GetTypesPlatform") == b"default"
assert call("fmi2GetVersion") == b"2.0"
cs = call("fmi2Instantiate", b"cs", CS, lib.guid, lib.dir.as_uri().encode(), C.byref(lib.callbacks), 0, 0)
me = call("fmi2Instantiate", b"me", ME, lib.guid, lib.dir.as_uri().encode(), C.byref(lib.callbacks), 0, 0)
assert cs and me
names = (C.c_char_p * 1)(b"logEvents")
assert call("fmi2SetDebugLogging", cs, 1, 1, names) == OK
for c in (cs, me):
    assert call("fmi2SetupExperiment", c, 0, 0.0, 0.0, 0, 0.0) == OK
    assert call("fmi2EnterInitializationMode", c) == OK
    v = (C.c_double * 1)(0.02)
    assert call("fmi2SetReal", c, (C.c_uint * 1)(VR["q"]), 1, v) == OK
    assert call("fmi2SetInteger", c, (C.c_uint * 1)(1), 1, (C.c_int * 1)(1)) == ERROR
    assert call("fmi2SetBoolean", c, (C.c_uint * 1)(1), 1, (C.c_int * 1)(1)) == ERROR
    assert call("fmi2SetString", c, (C.c_uint * 1)(1), 1, (C.c_char_p * 1)(b"x")) == ERROR
    assert call("fmi2ExitInitializationMode", c) == OK
r = (C.c_double * 3)(); i = (C.c_int * 1)(); b = (C.c_int * 1)(); s = (C.c_char_p * 1)()
assert call("fmi2GetReal", cs, (C.c_uint * 1)(VR["pressure"]), 1, r) == OK and r[0] == 10.0
assert call("fmi2GetInteger", cs, (C.c_uint * 1)(VR_INT["mode"]), 1, i) == OK and i[0] == 0
assert call("fmi2GetBoolean", cs, (C.c_uint * 1)(1), 1, b) == ERROR
assert call("fmi2GetString", cs, (C.c_uint * 1)(1), 1, s) == ERROR
st = C.c_void_p()
assert call("fmi2GetFMUstate", cs, C.byref(st)) == OK and st.value
size = C.c_size_t()
assert call("fmi2SerializedFMUstateSize", cs, st, C.byref(size)) == OK and size.value > 0
buf = C.create_string_buffer(size.value)
assert call("fmi2SerializeFMUstate", cs, st, buf, size) == OK
st2 = C.c_void_p()
assert call("fmi2DeSerializeFMUstate", cs, buf, size, C.byref(st2)) == OK and st2.value
assert call("fmi2SetFMUstate", cs, st2) == OK
assert call("fmi2FreeFMUstate", cs, C.byref(st)) == OK and not st.value
assert call("fmi2FreeFMUstate", cs, C.byref(st2)) == OK
assert call("fmi2GetDirectionalDerivative", cs, (C.c_uint * 1)(9), 1, (C.c_uint * 1)(8), 1, (C.c_double * 1)(1), r) == ERROR
assert call("fmi2GetDirectionalDerivative", cs, (C.c_uint * 1)(15), 1, (C.c_uint * 1)(9), 1, (C.c_double * 1)(1), r) == OK
assert r[0] == 10.0 ** 0.5, "d valve_flow / d lift = sqrt(pressure) at (0, 0, 10)"
assert call("fmi2SetRealInputDerivatives", cs, (C.c_uint * 1)(8), 1, (C.c_int * 1)(1), r) == ERROR
assert call("fmi2GetRealOutputDerivatives", cs, (C.c_uint * 1)(15), 1, (C.c_int * 1)(1), r) == ERROR
assert call("fmi2DoStep", cs, 0.0, 0.5, 1) == OK
assert call("fmi2CancelStep", cs) == ERROR
assert call("fmi2GetStatus", cs, 0, i) == ERROR
t = (C.c_double * 1)()
assert call("fmi2GetRealStatus", cs, 2, t) == OK and t[0] == 0.5
assert call("fmi2GetIntegerStatus", cs, 0, i) == ERROR
assert call("fmi2GetBooleanStatus", cs, 3, b) == OK and b[0] == 0
assert call("fmi2GetStringStatus", cs, 1, s) == ERROR
info = EventInfo()
assert call("fmi2NewDiscreteStates", me, C.byref(info)) == OK
assert call("fmi2EnterContinuousTimeMode", me) == OK
assert call("fmi2GetContinuousStates", me, r, 3) == OK and list(r) == [0.0, 0.0, 10.0]
assert call("fmi2GetNominalsOfContinuousStates", me, r, 3) == OK and list(r) == [0.01, 0.1, 10.0]
assert call("fmi2SetTime", me, 0.1) == OK
assert call("fmi2SetContinuousStates", me, (C.c_double * 3)(0.0, 0.0, 10.5), 3) == OK
assert call("fmi2GetDerivatives", me, r, 3) == OK and abs(r[1] - 0.5) < 1e-15 and abs(r[2] - 0.4) < 1e-15
z = (C.c_double * 2)()
assert call("fmi2GetEventIndicators", me, z, 2) == OK and z[0] > 0 and z[1] == -1.0
e, term = C.c_int(), C.c_int()
assert call("fmi2CompletedIntegratorStep", me, 1, C.byref(e), C.byref(term)) == OK
assert call("fmi2EnterEventMode", me) == OK
for c in (cs, me):
    assert call("fmi2Terminate", c) == OK
    assert call("fmi2Reset", c) == OK
    call("fmi2FreeInstance", c)
assert called == set(SIGNATURES), set(SIGNATURES) - called
assert any("not an unknown of the Jacobian" in m for m in lib.errors()), lib.errors()
print("ALL", len(called))
''')
    assert rc == 0, err
    assert "ALL 44" in out
