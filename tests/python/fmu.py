"""Shared helpers of the fmpy tests: paths, the native reference, a raw ctypes binding of all
44 FMI 2.0 functions (independent of fmpy's wrappers, so every status can be checked), and
isolated subprocess runs for tests that could crash."""

import atexit
import ctypes as C
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import zipfile

ROOT = pathlib.Path(__file__).resolve().parents[2]
TARGET = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
FMU = pathlib.Path(os.environ.get("RELIEF_VALVE_FMU", TARGET / "fmu" / "ReliefValve.fmu"))
REFERENCE = TARGET / "release" / "valve-reference"

VR = {"time": 0, "kappa": 1, "beta": 2, "delta": 3, "r": 4, "bypass_tolerance": 5, "rtol": 6, "atol": 7, "q": 8,
      "lift": 9, "velocity": 10, "pressure": 11, "der(lift)": 12, "der(velocity)": 13,
      "der(pressure)": 14, "valve_flow": 15, "impact_indicator": 20, "release_indicator": 21,
      # A real valve (hydraulics.md §6): the lift stop, the effective-area and discharge factors.
      "y1_max": 31, "r_s": 32, "a1": 33, "a2": 34, "a3": 35, "f_max": 37, "c1": 38, "c2": 39}
VR_INT = {"mode": 16, "impact_count": 17, "bypass_count": 18, "release_count": 19}
# The real valve's switches (Enumerations) and stop counters, kept apart: state_bytes packs VR_INT.
VR_STOP_INT = {"lift_stop": 30, "area_capped": 36,
               "stop_impact_count": 40, "stop_bypass_count": 41, "stop_release_count": 42}

OK, WARNING, DISCARD, ERROR, FATAL = 0, 1, 2, 3, 4
ME, CS = 0, 1


def model_description():
    import fmpy
    return fmpy.read_model_description(str(FMU))


def value_references():
    """The value references as the FMU's modelDescription.xml declares them."""
    md = model_description()
    return {v.name: v.valueReference for v in md.modelVariables}


def reference(*args):
    """A native reference run (the valve-reference helper of fmu-build) as a dict."""
    out = subprocess.run([str(REFERENCE), *map(str, args)], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def extract():
    d = pathlib.Path(tempfile.mkdtemp(prefix="relief_valve_fmu_"))
    atexit.register(shutil.rmtree, d, ignore_errors=True)
    with zipfile.ZipFile(FMU) as z:
        z.extractall(d)
    return d


LOGGER = C.CFUNCTYPE(None, C.c_void_p, C.c_char_p, C.c_int, C.c_char_p, C.c_char_p)


class Callbacks(C.Structure):
    _fields_ = [("logger", LOGGER), ("allocateMemory", C.c_void_p), ("freeMemory", C.c_void_p),
                ("stepFinished", C.c_void_p), ("componentEnvironment", C.c_void_p)]


class EventInfo(C.Structure):
    _fields_ = [("newDiscreteStatesNeeded", C.c_int), ("terminateSimulation", C.c_int),
                ("nominalsOfContinuousStatesChanged", C.c_int), ("valuesOfContinuousStatesChanged", C.c_int),
                ("nextEventTimeDefined", C.c_int), ("nextEventTime", C.c_double)]


P, D, I, U, S = C.c_void_p, C.c_double, C.c_int, C.c_uint, C.c_size_t
PD, PI, PU, PP = C.POINTER(C.c_double), C.POINTER(C.c_int), C.POINTER(C.c_uint), C.POINTER(C.c_void_p)

SIGNATURES = {
    "fmi2GetTypesPlatform": ([], C.c_char_p),
    "fmi2GetVersion": ([], C.c_char_p),
    "fmi2SetDebugLogging": ([P, I, S, C.POINTER(C.c_char_p)], I),
    "fmi2Instantiate": ([C.c_char_p, I, C.c_char_p, C.c_char_p, C.POINTER(Callbacks), I, I], P),
    "fmi2FreeInstance": ([P], None),
    "fmi2SetupExperiment": ([P, I, D, D, I, D], I),
    "fmi2EnterInitializationMode": ([P], I),
    "fmi2ExitInitializationMode": ([P], I),
    "fmi2Terminate": ([P], I),
    "fmi2Reset": ([P], I),
    "fmi2GetReal": ([P, PU, S, PD], I),
    "fmi2GetInteger": ([P, PU, S, PI], I),
    "fmi2GetBoolean": ([P, PU, S, PI], I),
    "fmi2GetString": ([P, PU, S, C.POINTER(C.c_char_p)], I),
    "fmi2SetReal": ([P, PU, S, PD], I),
    "fmi2SetInteger": ([P, PU, S, PI], I),
    "fmi2SetBoolean": ([P, PU, S, PI], I),
    "fmi2SetString": ([P, PU, S, C.POINTER(C.c_char_p)], I),
    "fmi2GetFMUstate": ([P, PP], I),
    "fmi2SetFMUstate": ([P, P], I),
    "fmi2FreeFMUstate": ([P, PP], I),
    "fmi2SerializedFMUstateSize": ([P, P, C.POINTER(S)], I),
    "fmi2SerializeFMUstate": ([P, P, C.c_char_p, S], I),
    "fmi2DeSerializeFMUstate": ([P, C.c_char_p, S, PP], I),
    "fmi2GetDirectionalDerivative": ([P, PU, S, PU, S, PD, PD], I),
    "fmi2EnterEventMode": ([P], I),
    "fmi2NewDiscreteStates": ([P, C.POINTER(EventInfo)], I),
    "fmi2EnterContinuousTimeMode": ([P], I),
    "fmi2CompletedIntegratorStep": ([P, I, PI, PI], I),
    "fmi2SetTime": ([P, D], I),
    "fmi2SetContinuousStates": ([P, PD, S], I),
    "fmi2GetDerivatives": ([P, PD, S], I),
    "fmi2GetEventIndicators": ([P, PD, S], I),
    "fmi2GetContinuousStates": ([P, PD, S], I),
    "fmi2GetNominalsOfContinuousStates": ([P, PD, S], I),
    "fmi2SetRealInputDerivatives": ([P, PU, S, PI, PD], I),
    "fmi2GetRealOutputDerivatives": ([P, PU, S, PI, PD], I),
    "fmi2DoStep": ([P, D, D, I], I),
    "fmi2CancelStep": ([P], I),
    "fmi2GetStatus": ([P, I, PI], I),
    "fmi2GetRealStatus": ([P, I, PD], I),
    "fmi2GetIntegerStatus": ([P, I, PI], I),
    "fmi2GetBooleanStatus": ([P, I, PI], I),
    "fmi2GetStringStatus": ([P, I, C.POINTER(C.c_char_p)], I),
}


class Library:
    """The FMU's shared library with every function typed, and a logger that keeps messages."""

    def __init__(self, directory=None):
        self.dir = pathlib.Path(directory) if directory else extract()
        self.lib = C.CDLL(str(self.dir / "binaries" / "linux64" / "ReliefValve.so"))
        for name, (args, res) in SIGNATURES.items():
            f = getattr(self.lib, name)
            f.argtypes, f.restype = args, res
        self.messages = []

        def log(env, name, status, category, message):
            self.messages.append((status, category.decode(), message.decode()))

        self.callbacks = Callbacks()
        self.callbacks.logger = LOGGER(log)
        self._keep = self.callbacks.logger
        from fmpy.logging import addLoggerProxy  # formats the C varargs before Python sees them
        addLoggerProxy(C.byref(self.callbacks))
        self.guid = model_description().guid.encode()

    def __getattr__(self, name):
        return getattr(self.lib, name)

    def instantiate(self, kind=CS, name=b"inst", logging_on=0, guid=None):
        return self.lib.fmi2Instantiate(name, kind, self.guid if guid is None else guid,
                                        self.dir.as_uri().encode(), C.byref(self.callbacks), 0, logging_on)

    def errors(self):
        return [m for s, _, m in self.messages if s >= ERROR]

    def start(self, kind=CS, stop=None, params=None, name=b"inst"):
        c = self.instantiate(kind, name)
        assert c
        assert self.fmi2SetupExperiment(c, 0, 0.0, 0.0, 1 if stop is not None else 0, stop or 0.0) == OK
        assert self.fmi2EnterInitializationMode(c) == OK
        for k, v in (params or {}).items():
            assert self.set_real(c, k, v) == OK, self.errors()
        assert self.fmi2ExitInitializationMode(c) == OK, self.errors()
        return c

    def set_real(self, c, name, value):
        return self.fmi2SetReal(c, (C.c_uint * 1)(VR[name]), 1, (C.c_double * 1)(value))

    def get_real(self, c, *names):
        n = len(names)
        out = (C.c_double * n)()
        assert self.fmi2GetReal(c, (C.c_uint * n)(*[VR[x] for x in names]), n, out) == OK, self.errors()
        return list(out)

    def get_int(self, c, *names):
        n = len(names)
        out = (C.c_int * n)()
        assert self.fmi2GetInteger(c, (C.c_uint * n)(*[VR_INT[x] for x in names]), n, out) == OK
        return list(out)

    def state_bytes(self, c):
        """The full observable state, as exact bit patterns."""
        import struct
        reals = self.get_real(c, "lift", "velocity", "pressure", "der(lift)", "der(velocity)", "der(pressure)")
        return struct.pack("6d", *reals) + struct.pack("4i", *self.get_int(c, *VR_INT))


def rss_kib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise RuntimeError("no VmRSS")


def run_isolated(body, timeout=300):
    """Runs `body` (Python, with `from fmu import *` done) in a fresh interpreter; returns
    (returncode, stdout, stderr). A crash is a non-zero return code, never a dead test run."""
    code = "import sys\nsys.path.insert(0, %r)\nfrom fmu import *\n" % str(pathlib.Path(__file__).parent) + body
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr
