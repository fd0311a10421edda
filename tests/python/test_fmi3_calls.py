"""Every one of the 75 FMI 3.0 functions called through ctypes (in a subprocess), and the
directional derivatives of both FMUs against central finite differences at random states, in
flight and in stick."""

import pytest

from fmu import run_isolated


def test_every_fmi3_function_is_called():
    rc, out, err = run_isolated(r'''
from fmu3 import *
import ctypes as C
lib = Library3()
called = set()
def call(name, *args):
    called.add(name)
    return getattr(lib, name)(*args)
assert call("fmi3GetVersion") == b"3.0"
res = str(lib.dir / "resources").encode()
assert not call("fmi3InstantiateScheduledExecution", b"se", lib.token, res, False, False, None, lib.logger, None, None, None)
assert not call("fmi3InstantiateCoSimulation", b"bad", b"{wrong}", res, False, False, False, False, None, 0, None, lib.logger, None)
assert any("instantiationToken" in m for m in lib.errors())
cs = call("fmi3InstantiateCoSimulation", b"cs", lib.token, res, False, False, True, True, None, 0, None, lib.logger, None)
me = call("fmi3InstantiateModelExchange", b"me", lib.token, res, False, False, None, lib.logger)
assert cs and me
names = (C.c_char_p * 1)(b"logEvents")
assert call("fmi3SetDebugLogging", cs, True, 1, names) == OK
assert call("fmi3SetDebugLogging", cs, True, 1, (C.c_char_p * 1)(b"nope")) == ERROR
one = u32s(VR["q"])
for c in (cs, me):
    assert call("fmi3EnterInitializationMode", c, False, 0.0, 0.0, True, 20.0) == OK
    assert call("fmi3SetFloat64", c, one, 1, f64s(0.02), 1) == OK
    assert call("fmi3SetFloat64", c, one, 1, f64s(0.02), 2) == ERROR
    assert call("fmi3SetInt32", c, u32s(VR_INT["mode"]), 1, (C.c_int32 * 1)(1), 1) == ERROR
    assert call("fmi3SetInt64", c, u32s(VR_INT["mode"]), 1, (C.c_int64 * 1)(1), 1) == ERROR
    assert call("fmi3ExitInitializationMode", c) == OK
# Every getter and setter of a type without variables: an error for any reference, OK for none.
import ctypes
for name, t in [("Float32", C.c_float), ("Int8", C.c_int8), ("UInt8", C.c_uint8), ("Int16", C.c_int16),
                ("UInt16", C.c_uint16), ("UInt32", C.c_uint32), ("Int64", C.c_int64), ("UInt64", C.c_uint64),
                ("Boolean", C.c_bool), ("String", C.c_char_p)]:
    v = (t * 1)()
    assert call("fmi3Get" + name, cs, u32s(1), 1, v, 1) == ERROR
    assert call("fmi3Set" + name, cs, u32s(1), 1, v, 1) == ERROR
    assert getattr(lib, "fmi3Get" + name)(cs, None, 0, None, 0) == OK, "no references: nothing to do"
sizes = (C.c_size_t * 1)(); bins = (C.c_void_p * 1)()
assert call("fmi3GetBinary", cs, u32s(1), 1, sizes, bins, 1) == ERROR
assert call("fmi3SetBinary", cs, u32s(1), 1, sizes, bins, 1) == ERROR
clk = (C.c_bool * 1)()
assert call("fmi3GetClock", cs, u32s(1), 1, clk) == ERROR
assert call("fmi3SetClock", cs, u32s(1), 1, clk) == ERROR
d = (C.c_double * 1)(); q = (C.c_int * 1)(); u = (C.c_uint64 * 1)(); u2 = (C.c_uint64 * 1)()
assert call("fmi3GetIntervalDecimal", cs, u32s(1), 1, d, q) == ERROR
assert call("fmi3GetIntervalFraction", cs, u32s(1), 1, u, u2, q) == ERROR
assert call("fmi3GetShiftDecimal", cs, u32s(1), 1, d) == ERROR
assert call("fmi3GetShiftFraction", cs, u32s(1), 1, u, u2) == ERROR
assert call("fmi3SetIntervalDecimal", cs, u32s(1), 1, d) == ERROR
assert call("fmi3SetIntervalFraction", cs, u32s(1), 1, u, u2) == ERROR
assert call("fmi3SetShiftDecimal", cs, u32s(1), 1, d) == ERROR
assert call("fmi3SetShiftFraction", cs, u32s(1), 1, u, u2) == ERROR
assert call("fmi3ActivateModelPartition", cs, 1, 0.0) == ERROR
assert call("fmi3EnterConfigurationMode", cs) == ERROR
assert call("fmi3ExitConfigurationMode", cs) == ERROR
# CS with event mode: after initialization the instance is in Event Mode.
b1, b2, b3, b4, b5 = (C.c_bool() for _ in range(5)); nt = C.c_double()
assert call("fmi3EvaluateDiscreteStates", cs) == OK
assert call("fmi3UpdateDiscreteStates", cs, *(C.byref(x) for x in (b1, b2, b3, b4, b5)), C.byref(nt)) == OK
assert call("fmi3EnterStepMode", cs) == OK
r = (C.c_double * 3)(); i = (C.c_int32 * 1)()
assert call("fmi3GetFloat64", cs, u32s(VR["pressure"]), 1, r, 1) == OK and r[0] == 10.0
# The mode is an enumeration: Int64 in FMI 3.0, not Int32.
i64 = (C.c_int64 * 1)()
assert call("fmi3GetInt64", cs, u32s(VR_INT["mode"]), 1, i64, 1) == OK and i64[0] == 0
assert call("fmi3GetInt32", cs, u32s(VR_INT["mode"]), 1, i, 1) == ERROR
assert call("fmi3GetInt32", cs, u32s(VR_INT["impact_count"]), 1, i, 1) == OK and i[0] == 0
n = C.c_size_t()
assert call("fmi3GetNumberOfVariableDependencies", cs, VR["der(pressure)"], C.byref(n)) == OK and n.value == 3
ed, ind, ei, kinds = (C.c_size_t * 3)(), (C.c_uint32 * 3)(), (C.c_size_t * 3)(), (C.c_int * 3)()
assert call("fmi3GetVariableDependencies", cs, VR["der(pressure)"], ed, ind, ei, kinds, 3) == OK
assert sorted(ind) == sorted([VR["q"], VR["lift"], VR["pressure"]])
st = C.c_void_p()
assert call("fmi3GetFMUState", cs, C.byref(st)) == OK and st.value
size = C.c_size_t()
assert call("fmi3SerializedFMUStateSize", cs, st, C.byref(size)) == OK
buf = C.create_string_buffer(size.value)
assert call("fmi3SerializeFMUState", cs, st, buf, size) == OK
st2 = C.c_void_p()
assert call("fmi3DeserializeFMUState", cs, buf, size, C.byref(st2)) == OK
assert call("fmi3SetFMUState", cs, st2) == OK
assert call("fmi3FreeFMUState", cs, C.byref(st)) == OK and not st.value
assert call("fmi3FreeFMUState", cs, C.byref(st2)) == OK
sens = (C.c_double * 1)()
assert call("fmi3GetDirectionalDerivative", cs, u32s(VR["valve_flow"]), 1, u32s(VR["lift"]), 1, f64s(1.0), 1, sens, 1) == OK
assert sens[0] == 10.0 ** 0.5
assert call("fmi3GetAdjointDerivative", cs, u32s(VR["valve_flow"]), 1, u32s(VR["lift"]), 1, f64s(1.0), 1, sens, 1) == ERROR
assert call("fmi3GetOutputDerivatives", cs, u32s(VR["valve_flow"]), 1, (C.c_int32 * 1)(1), sens, 1) == ERROR
ev, term, early, last = C.c_bool(), C.c_bool(), C.c_bool(), C.c_double()
assert call("fmi3DoStep", cs, 0.0, 2.0, False, C.byref(ev), C.byref(term), C.byref(early), C.byref(last)) == OK
assert ev.value and early.value and 0 < last.value < 2.0, (ev.value, early.value, last.value)
assert call("fmi3EnterEventMode", cs) == OK
assert lib.fmi3UpdateDiscreteStates(cs, *(C.byref(x) for x in (b1, b2, b3, b4, b5)), C.byref(nt)) == OK
assert b4.value, "the impact changed the continuous states"
# Model Exchange.
assert call("fmi3UpdateDiscreteStates", me, *(C.byref(x) for x in (b1, b2, b3, b4, b5)), C.byref(nt)) == OK
assert call("fmi3EnterContinuousTimeMode", me) == OK
assert call("fmi3GetNumberOfContinuousStates", me, C.byref(n)) == OK and n.value == 3
assert call("fmi3GetNumberOfEventIndicators", me, C.byref(n)) == OK and n.value == 2
assert call("fmi3GetContinuousStates", me, r, 3) == OK and list(r) == [0.0, 0.0, 10.0]
assert call("fmi3GetNominalsOfContinuousStates", me, r, 3) == OK and list(r) == [0.01, 0.1, 10.0]
assert call("fmi3SetTime", me, 0.1) == OK
assert call("fmi3SetContinuousStates", me, f64s(0.0, 0.0, 10.5), 3) == OK
assert call("fmi3GetContinuousStateDerivatives", me, r, 3) == OK and abs(r[1] - 0.5) < 1e-15 and abs(r[2] - 0.4) < 1e-15
z = (C.c_double * 2)()
assert call("fmi3GetEventIndicators", me, z, 2) == OK and z[0] > 0 and z[1] == -1.0
assert call("fmi3CompletedIntegratorStep", me, True, C.byref(b1), C.byref(b2)) == OK and not b1.value
assert call("fmi3EnterEventMode", me) == OK
for c in (cs, me):
    assert call("fmi3Terminate", c) == OK
    assert call("fmi3Reset", c) == OK
    call("fmi3FreeInstance", c)
assert called == set(SIGNATURES3), set(SIGNATURES3) - called
print("ALL", len(called))
''')
    assert rc == 0, err
    assert "ALL 75" in out


DERIVATIVES = r'''
from fmu3 import *
import fmu
import ctypes as C
import random
random.seed(20240501)
U = ["der(lift)", "der(velocity)", "der(pressure)", "valve_flow"]
K = ["lift", "velocity", "pressure", "q"]

class V2:
    def __init__(self):
        self.lib = fmu.Library()
        self.c = self.lib.start(fmu.ME, params=START)
        info = fmu.EventInfo()
        assert self.lib.fmi2NewDiscreteStates(self.c, C.byref(info)) == OK
        assert self.lib.fmi2EnterContinuousTimeMode(self.c) == OK
        assert self.lib.get_int(self.c, "mode") == [MODE]
    def set(self, y, q):
        assert self.lib.fmi2SetContinuousStates(self.c, f64s(*y), 3) == OK
        assert self.lib.fmi2SetReal(self.c, u32s(VR["q"]), 1, f64s(q)) == OK
    def values(self):
        out = (C.c_double * 4)()
        assert self.lib.fmi2GetReal(self.c, u32s(*[VR[u] for u in U]), 4, out) == OK
        return list(out)
    def dd(self, known):
        out = (C.c_double * 4)()
        assert self.lib.fmi2GetDirectionalDerivative(self.c, u32s(*[VR[u] for u in U]), 4, u32s(VR[known]), 1, f64s(1.0), out) == OK, self.lib.errors()
        return list(out)

class V3:
    def __init__(self):
        self.lib = Library3()
        self.c = self.lib.start(ME, params=START)
        b = [C.c_bool() for _ in range(5)]; t = C.c_double()
        assert self.lib.fmi3UpdateDiscreteStates(self.c, *(C.byref(x) for x in b), C.byref(t)) == OK
        assert self.lib.fmi3EnterContinuousTimeMode(self.c) == OK
        assert self.lib.get_int(self.c, "mode") == [MODE]
    def set(self, y, q):
        assert self.lib.fmi3SetContinuousStates(self.c, f64s(*y), 3) == OK
        assert self.lib.fmi3SetFloat64(self.c, u32s(VR["q"]), 1, f64s(q), 1) == OK
    def values(self):
        out = (C.c_double * 4)()
        assert self.lib.fmi3GetFloat64(self.c, u32s(*[VR[u] for u in U]), 4, out, 4) == OK
        return list(out)
    def dd(self, known):
        out = (C.c_double * 4)()
        assert self.lib.fmi3GetDirectionalDerivative(self.c, u32s(*[VR[u] for u in U]), 4, u32s(VR[known]), 1, f64s(1.0), 1, out, 4) == OK, self.lib.errors()
        return list(out)

checked = nonzero = 0
for cls in (V2, V3):
    v = cls()
    for _ in range(50):
        y = [random.uniform(1e-3, 0.02), random.uniform(-0.1, 0.1), random.uniform(9.5, 10.5)]
        q = random.uniform(0.005, 0.03)
        v.set(y, q)
        for j, known in enumerate(K):
            exact = v.dd(known)
            h = 1e-6 * max(abs((y + [q])[j]), 1e-3)
            yp, ym, qp, qm = list(y), list(y), q, q
            if j < 3:
                yp[j] += h; ym[j] -= h
            else:
                qp += h; qm -= h
            v.set(yp, qp); fp = v.values()
            v.set(ym, qm); fm = v.values()
            v.set(y, q)
            for i in range(4):
                fd = (fp[i] - fm[i]) / (2 * h)
                assert abs(exact[i] - fd) <= 1e-6 * max(abs(exact[i]), abs(fd), 1.0), (cls.__name__, U[i], known, exact[i], fd)
                checked += 1
                nonzero += exact[i] != 0.0
print("CHECKED", checked, "NONZERO", nonzero)
'''


@pytest.mark.parametrize("mode,start,nonzero", [
    # Flight: the 3x3 field Jacobian has 6 structurally nonzero entries, plus d der(pressure)/dq
    # and the flow's d/d lift, d/d pressure: 9 of 16 per point.
    (0, {}, 9 * 100),
    # Stick (the release state below delta): only d der(pressure)/dq = beta and the flow's
    # gradient (d/d pressure vanishes with the lift, which is random here) remain.
    (1, {"pressure": 9.5}, 3 * 100),
])
def test_directional_derivatives_match_central_differences(mode, start, nonzero):
    rc, out, err = run_isolated("START = %r\nMODE = %d\n" % (start, mode) + DERIVATIVES)
    assert rc == 0, err
    assert f"CHECKED 1600 NONZERO {nonzero}" in out
