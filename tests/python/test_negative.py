"""Misuse: each case runs in its own process, must return an error status, log a message, and
leave the process alive (a crash is a non-zero exit code, i.e. a failed test)."""

import pytest

from fmu import run_isolated

PRELUDE = r'''
import ctypes as C
lib = Library()
def refused(status, needle):
    """An error status, and a new error message containing `needle` since the last check."""
    assert status == ERROR, status
    msgs = lib.errors()
    assert msgs and needle in msgs[-1], (needle, msgs)
    lib.messages.clear()
def real(*v): return (C.c_double * len(v))(*v)
def vrs(*v): return (C.c_uint * len(v))(*v)
'''

CASES = {
    "wrong_state_cs": r'''
c = lib.instantiate(CS)
refused(lib.fmi2DoStep(c, 0.0, 0.1, 0), "not allowed in state Instantiated")
refused(lib.fmi2GetReal(c, vrs(9), 1, real(0)), "not allowed in state Instantiated")
refused(lib.fmi2ExitInitializationMode(c), "not allowed")
refused(lib.fmi2NewDiscreteStates(c, C.byref(EventInfo())), "not available")
c2 = lib.start(CS)
refused(lib.fmi2SetupExperiment(c2, 0, 0.0, 0.0, 0, 0.0), "not allowed in state StepComplete")
refused(lib.fmi2EnterInitializationMode(c2), "not allowed")
''',
    "wrong_state_me": r'''
c = lib.instantiate(ME)
refused(lib.fmi2GetDerivatives(c, real(0, 0, 0), 3), "not allowed in state Instantiated")
refused(lib.fmi2DoStep(c, 0.0, 0.1, 0), "not available")
c = lib.start(ME)
refused(lib.fmi2CompletedIntegratorStep(c, 1, C.byref(C.c_int()), C.byref(C.c_int())), "not allowed in state EventMode")
assert lib.fmi2NewDiscreteStates(c, C.byref(EventInfo())) == OK
assert lib.fmi2EnterContinuousTimeMode(c) == OK
refused(lib.fmi2NewDiscreteStates(c, C.byref(EventInfo())), "not allowed in state ContinuousTimeMode")
refused(lib.fmi2EnterContinuousTimeMode(c), "not allowed")
''',
    "invalid_value_references": r'''
c = lib.start(CS)
refused(lib.fmi2GetReal(c, vrs(999), 1, real(0)), "value reference 999")
refused(lib.fmi2SetReal(c, vrs(999), 1, real(1)), "value reference 999")
out = (C.c_int * 1)()
refused(lib.fmi2GetInteger(c, vrs(77), 1, out), "value reference 77")
refused(lib.fmi2GetBoolean(c, vrs(0), 1, out), "no Boolean")
''',
    "fixed_parameter_after_initialization_cs": r'''
c = lib.start(CS)
for name in ("kappa", "beta", "delta", "r", "bypass_tolerance", "rtol", "atol", "lift", "pressure"):
    refused(lib.set_real(c, name, 0.5), "cannot set " + name)
assert lib.get_real(c, "kappa") == [1.25]
''',
    "fixed_parameter_after_initialization_me": r'''
c = lib.start(ME)
refused(lib.set_real(c, "kappa", 2.0), "fixed parameter")
info = EventInfo()
assert lib.fmi2NewDiscreteStates(c, C.byref(info)) == OK
assert lib.fmi2EnterContinuousTimeMode(c) == OK
refused(lib.set_real(c, "delta", 9.0), "fixed parameter")
refused(lib.set_real(c, "velocity", 1.0), "fmi2SetContinuousStates")
assert lib.set_real(c, "q", 0.02) == OK
''',
    "nan_and_inf_inputs_and_steps": r'''
c = lib.start(CS, stop=20.0)
for bad in (float("nan"), float("inf"), -float("inf")):
    refused(lib.set_real(c, "q", bad), "not a finite number")
for h in (float("nan"), float("inf"), 0.0, -0.1):
    refused(lib.fmi2DoStep(c, 0.0, h, 0), "communication step size")
refused(lib.fmi2DoStep(c, 0.5, 0.1, 0), "does not match")
refused(lib.fmi2DoStep(c, float("nan"), 0.1, 0), "does not match")
refused(lib.fmi2DoStep(c, 0.0, 20.5, 0), "past the declared stop time")
assert lib.fmi2DoStep(c, 0.0, 0.1, 0) == OK, "the refusals left the instance usable"
me = lib.start(ME)
refused(lib.fmi2SetContinuousStates(me, real(0, float("nan"), 10), 3), "not finite")
refused(lib.fmi2SetTime(me, float("inf")), "not finite")
''',
    "out_of_domain_parameters": r'''
c = lib.instantiate(CS)
assert lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) == OK
for name, value, needle in (("r", 1.5, "0 < r < 1"), ("beta", 0.0, "beta > 0"), ("delta", -1.0, "delta > 0"),
                            ("kappa", -1.0, "kappa >= 0"), ("bypass_tolerance", 0.0, "bypass_tolerance > 0"),
                            ("q", -0.01, "q >= 0"), ("lift", -1.0, "lift >= 0"), ("pressure", -1.0, "pressure >= 0"),
                            ("rtol", 0.0, "rtol")):
    refused(lib.set_real(c, name, value), needle)
assert lib.fmi2EnterInitializationMode(c) == OK
assert lib.fmi2ExitInitializationMode(c) == OK
refused(lib.set_real(c, "q", -1.0), "q >= 0")
''',
    "null_pointers_and_bad_sizes": r'''
c = lib.start(CS)
refused(lib.fmi2GetReal(c, None, 1, real(0)), "null pointer")
refused(lib.fmi2GetReal(c, vrs(9), 1, None), "null pointer")
refused(lib.fmi2SetReal(c, vrs(8), 1, None), "null pointer")
refused(lib.fmi2GetFMUstate(c, None), "null pointer")
refused(lib.fmi2SetFMUstate(c, None), "null pointer")
refused(lib.fmi2DeSerializeFMUstate(c, None, 10, C.byref(C.c_void_p())), "null pointer")
refused(lib.fmi2SerializedFMUstateSize(c, None, C.byref(C.c_size_t())), "null pointer")
refused(lib.fmi2GetRealStatus(c, 2, None), "null pointer")
assert lib.fmi2GetReal(None, vrs(9), 1, real(0)) == ERROR
assert lib.fmi2DoStep(None, 0.0, 0.1, 0) == ERROR
lib.fmi2FreeInstance(None)
me = lib.start(ME)
refused(lib.fmi2GetContinuousStates(me, real(0, 0), 2), "got 2 elements")
refused(lib.fmi2GetEventIndicators(me, real(0), 1), "got 1 elements")
refused(lib.fmi2GetDerivatives(me, None, 3), "null pointer")
refused(lib.fmi2NewDiscreteStates(me, None), "null pointer")
''',
    "bad_instantiation": r'''
assert not lib.instantiate(CS, guid=b"{not-the-guid}")
assert "does not match" in lib.errors()[-1]
assert not lib.instantiate(7)
assert "unknown fmuType 7" in lib.errors()[-1]
assert not lib.fmi2Instantiate(b"x", CS, lib.guid, b"", None, 0, 0)
assert not lib.instantiate(CS, name=None)
assert "instanceName" in lib.errors()[-1]
c = lib.instantiate(CS)
names = (C.c_char_p * 1)(b"noSuchCategory")
refused(lib.fmi2SetDebugLogging(c, 1, 1, names), "unknown log category")
''',
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_misuse_is_refused_and_logged(case):
    body = PRELUDE + CASES[case] + '\nprint("ALIVE")\n'
    rc, out, err = run_isolated(body)
    assert rc == 0, err
    assert "ALIVE" in out
