"""A raw ctypes binding of all 75 FMI 3.0 functions of the FMI 3.0 FMU (independent of fmpy's
wrappers, so every status can be checked), for tests run in subprocesses (`from fmu3 import *`)."""

import atexit
import ctypes as C
import os
import pathlib
import shutil
import tempfile
import zipfile

from fmu import ROOT, TARGET, VR, VR_INT, OK, WARNING, DISCARD, ERROR, FATAL  # noqa: F401

FMU3 = pathlib.Path(os.environ.get("RELIEF_VALVE_FMU3", TARGET / "fmu" / "ReliefValve-fmi3.fmu"))
SO3 = "binaries/x86_64-linux/ReliefValve.so"

P, D, S, U32 = C.c_void_p, C.c_double, C.c_size_t, C.c_uint32
B = C.c_bool
PB, PD, PS, PU, PP = C.POINTER(C.c_bool), C.POINTER(C.c_double), C.POINTER(C.c_size_t), C.POINTER(C.c_uint32), C.POINTER(C.c_void_p)
I = C.c_int
LOG3 = C.CFUNCTYPE(None, C.c_void_p, C.c_int, C.c_char_p, C.c_char_p)


def getset(t):
    return [([P, PU, S, C.POINTER(t), S], I), ([P, PU, S, C.POINTER(t), S], I)]


SIGNATURES3 = {
    "fmi3GetVersion": ([], C.c_char_p),
    "fmi3SetDebugLogging": ([P, B, S, C.POINTER(C.c_char_p)], I),
    "fmi3InstantiateModelExchange": ([C.c_char_p, C.c_char_p, C.c_char_p, B, B, P, LOG3], P),
    "fmi3InstantiateCoSimulation": ([C.c_char_p, C.c_char_p, C.c_char_p, B, B, B, B, PU, S, P, LOG3, P], P),
    "fmi3InstantiateScheduledExecution": ([C.c_char_p, C.c_char_p, C.c_char_p, B, B, P, LOG3, P, P, P], P),
    "fmi3FreeInstance": ([P], None),
    "fmi3EnterInitializationMode": ([P, B, D, D, B, D], I),
    "fmi3ExitInitializationMode": ([P], I),
    "fmi3EnterEventMode": ([P], I),
    "fmi3Terminate": ([P], I),
    "fmi3Reset": ([P], I),
}
for name, t in [("Float32", C.c_float), ("Float64", C.c_double), ("Int8", C.c_int8), ("UInt8", C.c_uint8),
                ("Int16", C.c_int16), ("UInt16", C.c_uint16), ("Int32", C.c_int32), ("UInt32", C.c_uint32),
                ("Int64", C.c_int64), ("UInt64", C.c_uint64), ("Boolean", C.c_bool), ("String", C.c_char_p)]:
    SIGNATURES3["fmi3Get" + name] = ([P, PU, S, C.POINTER(t), S], I)
    SIGNATURES3["fmi3Set" + name] = ([P, PU, S, C.POINTER(t), S], I)
SIGNATURES3.update({
    "fmi3GetBinary": ([P, PU, S, PS, PP, S], I),
    "fmi3SetBinary": ([P, PU, S, PS, PP, S], I),
    "fmi3GetClock": ([P, PU, S, PB], I),
    "fmi3SetClock": ([P, PU, S, PB], I),
    "fmi3GetNumberOfVariableDependencies": ([P, U32, PS], I),
    "fmi3GetVariableDependencies": ([P, U32, PS, PU, PS, C.POINTER(C.c_int), S], I),
    "fmi3GetFMUState": ([P, PP], I),
    "fmi3SetFMUState": ([P, P], I),
    "fmi3FreeFMUState": ([P, PP], I),
    "fmi3SerializedFMUStateSize": ([P, P, PS], I),
    "fmi3SerializeFMUState": ([P, P, C.c_char_p, S], I),
    "fmi3DeserializeFMUState": ([P, C.c_char_p, S, PP], I),
    "fmi3GetDirectionalDerivative": ([P, PU, S, PU, S, PD, S, PD, S], I),
    "fmi3GetAdjointDerivative": ([P, PU, S, PU, S, PD, S, PD, S], I),
    "fmi3EnterConfigurationMode": ([P], I),
    "fmi3ExitConfigurationMode": ([P], I),
    "fmi3GetIntervalDecimal": ([P, PU, S, PD, C.POINTER(C.c_int)], I),
    "fmi3GetIntervalFraction": ([P, PU, S, C.POINTER(C.c_uint64), C.POINTER(C.c_uint64), C.POINTER(C.c_int)], I),
    "fmi3GetShiftDecimal": ([P, PU, S, PD], I),
    "fmi3GetShiftFraction": ([P, PU, S, C.POINTER(C.c_uint64), C.POINTER(C.c_uint64)], I),
    "fmi3SetIntervalDecimal": ([P, PU, S, PD], I),
    "fmi3SetIntervalFraction": ([P, PU, S, C.POINTER(C.c_uint64), C.POINTER(C.c_uint64)], I),
    "fmi3SetShiftDecimal": ([P, PU, S, PD], I),
    "fmi3SetShiftFraction": ([P, PU, S, C.POINTER(C.c_uint64), C.POINTER(C.c_uint64)], I),
    "fmi3EvaluateDiscreteStates": ([P], I),
    "fmi3UpdateDiscreteStates": ([P, PB, PB, PB, PB, PB, PD], I),
    "fmi3EnterContinuousTimeMode": ([P], I),
    "fmi3CompletedIntegratorStep": ([P, B, PB, PB], I),
    "fmi3SetTime": ([P, D], I),
    "fmi3SetContinuousStates": ([P, PD, S], I),
    "fmi3GetContinuousStateDerivatives": ([P, PD, S], I),
    "fmi3GetEventIndicators": ([P, PD, S], I),
    "fmi3GetContinuousStates": ([P, PD, S], I),
    "fmi3GetNominalsOfContinuousStates": ([P, PD, S], I),
    "fmi3GetNumberOfEventIndicators": ([P, PS], I),
    "fmi3GetNumberOfContinuousStates": ([P, PS], I),
    "fmi3EnterStepMode": ([P], I),
    "fmi3GetOutputDerivatives": ([P, PU, S, C.POINTER(C.c_int32), PD, S], I),
    "fmi3DoStep": ([P, D, D, B, PB, PB, PB, PD], I),
    "fmi3ActivateModelPartition": ([P, U32, D], I),
})

ME, CS = 0, 1


def token():
    import fmpy
    return fmpy.read_model_description(str(FMU3)).instantiationToken.encode()


def u32s(*v):
    return (C.c_uint32 * len(v))(*v)


def f64s(*v):
    return (C.c_double * len(v))(*v)


class Library3:
    """The FMI 3.0 FMU's shared library with every function typed, and a logger that keeps messages."""

    def __init__(self):
        d = pathlib.Path(tempfile.mkdtemp(prefix="relief_valve_fmu3_"))
        atexit.register(shutil.rmtree, d, ignore_errors=True)
        with zipfile.ZipFile(FMU3) as z:
            z.extractall(d)
        self.dir = d
        self.lib = C.CDLL(str(d / SO3))
        for name, (args, res) in SIGNATURES3.items():
            f = getattr(self.lib, name)
            f.argtypes, f.restype = args, res
        self.messages = []

        def log(env, status, category, message):
            self.messages.append((status, category.decode(), message.decode()))

        self.logger = LOG3(log)
        self.token = token()

    def __getattr__(self, name):
        return getattr(self.lib, name)

    def errors(self):
        return [m for s, _, m in self.messages if s >= ERROR]

    def instantiate(self, kind=CS, name=b"inst", event_mode=False, early_return=False, logging_on=False, token=None):
        tok = self.token if token is None else token
        res = str(self.dir / "resources").encode()
        if kind == ME:
            return self.lib.fmi3InstantiateModelExchange(name, tok, res, False, logging_on, None, self.logger)
        return self.lib.fmi3InstantiateCoSimulation(name, tok, res, False, logging_on, event_mode, early_return,
                                                    None, 0, None, self.logger, None)

    def start(self, kind=CS, stop=None, params=None, event_mode=False, early_return=False):
        c = self.instantiate(kind, event_mode=event_mode, early_return=early_return)
        assert c
        assert self.fmi3EnterInitializationMode(c, False, 0.0, 0.0, stop is not None, stop or 0.0) == OK
        for k, v in (params or {}).items():
            assert self.set_real(c, k, v) == OK, self.errors()
        assert self.fmi3ExitInitializationMode(c) == OK, self.errors()
        return c

    def set_real(self, c, name, value):
        return self.fmi3SetFloat64(c, u32s(VR[name]), 1, f64s(value), 1)

    def get_real(self, c, *names):
        n = len(names)
        out = (C.c_double * n)()
        assert self.fmi3GetFloat64(c, u32s(*[VR[x] for x in names]), n, out, n) == OK, self.errors()
        return list(out)

    def get_int(self, c, *names):
        out = []
        for x in names:
            # The mode is an enumeration: FMI 3.0 reads it as Int64, the counters as Int32.
            t, get = (C.c_int64, self.fmi3GetInt64) if x == "mode" else (C.c_int32, self.fmi3GetInt32)
            v = (t * 1)()
            assert get(c, u32s(VR_INT[x]), 1, v, 1) == OK, self.errors()
            out.append(v[0])
        return out

    def do_step(self, c, t, h):
        ev, term, early, last = C.c_bool(), C.c_bool(), C.c_bool(), C.c_double()
        st = self.fmi3DoStep(c, t, h, False, C.byref(ev), C.byref(term), C.byref(early), C.byref(last))
        return st, ev.value, early.value, last.value

    def state_bytes(self, c):
        """The full observable state, as exact bit patterns."""
        import struct
        reals = self.get_real(c, "lift", "velocity", "pressure", "der(lift)", "der(velocity)", "der(pressure)")
        return struct.pack("6d", *reals) + struct.pack("4i", *self.get_int(c, *VR_INT))
