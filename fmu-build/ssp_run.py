"""Run an SSP 1.0 system file (.ssp) in a co-simulation engine and write the result as CSV.

    python fmu-build/ssp_run.py SYSTEM.ssp --engine libcosim|fmpy --out result.csv
        [--step H] [--stop T] [--set component.variable=value ...] [--max-steps N]
        [--clock exact|nanoseconds]

Both engines run the same fixed-step (Jacobi) exchange: every FMU steps from t to t + H with its
inputs held, then every connected output is copied to its inputs. Initialisation propagates the
start values through the connections as libcosim does (as many passes as there are FMUs, in
initialisation mode, and one more after it). Rows are written from start + H on (libcosim
initialises inside its first step), the last at the stop time. The columns are `time` and
`component.connector` for every connector of the system file, sampled at each communication
point: Real connectors as Reals, Integer and Enumeration connectors (a valve's counters and
mode) as integers.

- `libcosim`: the Open Simulation Platform's engine (libcosimpy), through its own SSP loader, on
  a copy of the system whose FMUs declare their Enumeration variables as Integers (libcosim
  0.0.6 ignores FMI 2.0 Enumerations; FMI 2.0 accesses both through fmi2Get/SetInteger, so the
  FMUs see the same calls: see `libcosim_system`);
- `fmpy`: a plain master loop over fmpy's FMI 2.0 Co-Simulation wrapper.

Parameter bindings: each component's first parameter set is applied, as libcosim does (the
system files of fmu-build give every component one set, all named `default`, so an engine that
applies one named set gets every binding when started with `default`). `--set` values come on
top; an Enumeration takes an item's name or value.

Before either engine starts, the system is checked against its FMUs' descriptions: every
connector is a variable of its FMU with the same kind, type and unit; every connection runs
from an output to an input of the same type and unit; no input is connected twice or left
unconnected; every bound or `--set` name is a parameter or input of its FMU; the stop time is a
whole number of steps after the start, and at most --max-steps of them.

Exit status 2 with one line on stderr for a bad system, a bad argument or a failed step (with
the FMU's own message). libcosim's FMI Library may log "Start attribute is required for this
causality, variability and initial combination" when it loads an FMI 2.0 FMU: that is about
`time` (causality independent), which FMI 2.0 forbids to have a start; FMI Library's check was
wrong and is fixed in its 3.0 release (3.0a4). It is harmless and the runner hides it.
"""

import argparse
import csv
import math
import re
import pathlib
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}

# A run longer than this many communication steps is refused (raise it with --max-steps).
MAX_STEPS = 10_000_000
# Relative slack in deciding that (stop - start)/step is a whole number.
STEP_SLACK = 1e-9


class SystemError_(Exception):
    """A system the runner refuses, with the reason."""


# The connector types (SSP 1.0 ssc:GTypeChoice) the runner exchanges, and how: "real" through
# fmi2GetReal/SetReal, "integer" (Integer and Enumeration, as FMI 2.0 accesses both) through
# fmi2GetInteger/SetInteger.
TYPES = {"Real": "real", "Integer": "integer", "Enumeration": "integer"}
# The FMU variable types (FMI 2.0 and 3.0 names) of each SSP type.
FMU_TYPES = {"Real": ("Real", "Float64"), "Integer": ("Integer", "Int32"), "Enumeration": ("Enumeration",)}


def readable(x):
    """A number as a message shows it (no 300-digit decimals)."""
    return f"{x:.6g}"


def connector_type(connector, where):
    """(SSP type name, unit) of a connector; one without a type (SSP allows it: the FMU
    variable's then applies) is taken as Real."""
    for child in connector:
        tag = child.tag.rpartition("}")[2]
        if child.tag.startswith("{" + NS["ssc"] + "}") and tag in TYPES:
            return tag, child.get("unit")
        if child.tag.startswith("{" + NS["ssc"] + "}"):
            raise SystemError_(f"{where}: connector type ssc:{tag} is not supported (Real, Integer, Enumeration)")
    return "Real", None


def parameter_value(p, where):
    """(SSP type name, value) of an ssv:Parameter: a float, an int or an item name."""
    for tag, convert in (("Real", float), ("Integer", int), ("Enumeration", str)):
        node = p.find(f"ssv:{tag}", NS)
        if node is not None:
            try:
                return tag, convert(node.get("value"))
            except (TypeError, ValueError) as e:
                raise SystemError_(f"{where}: value {node.get('value')!r} is not an ssv:{tag} ({e})") from e
    raise SystemError_(f"{where}: only Real, Integer and Enumeration parameters are supported")


def read_system(ssp: pathlib.Path):
    """The components (name, FMU entry, connectors, parameter sets), connections and experiment."""
    try:
        with zipfile.ZipFile(ssp) as z:
            root = ET.fromstring(z.read("SystemStructure.ssd"))
    except (OSError, KeyError, zipfile.BadZipFile, ET.ParseError) as e:
        raise SystemError_(f"{ssp}: not a readable SSP archive ({e})") from e
    system = root.find("ssd:System", NS)
    if system is None:
        raise SystemError_(f"{ssp}: no ssd:System")
    components = {}
    for c in system.iterfind("ssd:Elements/ssd:Component", NS):
        name = c.get("name")
        connectors = []
        for k in c.iterfind("ssd:Connectors/ssd:Connector", NS):
            ty, unit = connector_type(k, f"{ssp}: {name}.{k.get('name')}")
            connectors.append((k.get("name"), k.get("kind"), ty, unit))
        sets = []
        for s in c.iterfind("ssd:ParameterBindings/ssd:ParameterBinding/ssd:ParameterValues/ssv:ParameterSet", NS):
            values = {}
            for p in s.iterfind("ssv:Parameters/ssv:Parameter", NS):
                where = f"{ssp}: {name}.{p.get('name')}"
                if p.get("name") in values:
                    raise SystemError_(f"{where} is bound twice in parameter set {s.get('name')}")
                values[p.get("name")] = parameter_value(p, where)
            sets.append((s.get("name"), values))
        components[name] = {"source": c.get("source"), "connectors": connectors, "sets": sets}
    connections = []
    for link in system.iterfind("ssd:Connections/ssd:Connection", NS):
        ends = [link.get(a) for a in ("startElement", "startConnector", "endElement", "endConnector")]
        for comp, conn in (ends[:2], ends[2:]):
            if comp not in components or conn not in [k[0] for k in components[comp]["connectors"]]:
                raise SystemError_(f"{ssp}: connection names an unknown connector {comp}.{conn}")
        lt = link.find("ssc:LinearTransformation", NS)
        factor = float(lt.get("factor", "1")) if lt is not None else 1.0
        offset = float(lt.get("offset", "0")) if lt is not None else 0.0
        connections.append(((ends[0], ends[1]), (ends[2], ends[3]), factor, offset))
    experiment = root.find("ssd:DefaultExperiment", NS)
    start = float(experiment.get("startTime", "0")) if experiment is not None else 0.0
    stop = float(experiment.get("stopTime")) if experiment is not None and experiment.get("stopTime") else None
    step_node = root.find(".//osp:FixedStepAlgorithm", NS)
    step = float(step_node.get("baseStepSize")) if step_node is not None else None
    return components, connections, start, stop, step


def connector(components, end):
    """(name, kind, type, unit) of a connector (component, name)."""
    return next(k for k in components[end[0]]["connectors"] if k[0] == end[1])


def columns(components):
    """(component, connector, exchange type) of every connector, in the system file's order."""
    return [(name, k[0], TYPES[k[2]]) for name, c in components.items() for k in c["connectors"]]


def types(components):
    return {(name, k): ty for name, k, ty in columns(components)}


def bindings(component):
    """What the runner applies of a component's bindings: its first parameter set, as libcosim
    does ({} without one)."""
    return dict(component["sets"][0][1]) if component["sets"] else {}


def count_steps(start, stop, step, max_steps):
    """The number of communication steps from start to stop, or a refusal: the stop must be a
    whole number of steps after the start, at least one, at most max_steps."""
    for name, value in (("start", start), ("stop", stop), ("step", step)):
        if value is None or not math.isfinite(value):
            raise SystemError_(f"{name} time {value} s is not a finite number: give --{name}" if name != "start"
                               else f"start time {value} s is not a finite number")
    if not step > 0:
        raise SystemError_(f"step {readable(step)} s is not positive")
    if not stop > start:
        raise SystemError_(f"stop time {readable(stop)} s is not after the start time {readable(start)} s")
    n = (stop - start) / step
    if n < 1 - STEP_SLACK:
        raise SystemError_(f"step {readable(step)} s is longer than the run from {readable(start)} s to "
                           f"{readable(stop)} s: give a step of at most {readable(stop - start)} s")
    if not n <= max_steps:
        raise SystemError_(f"the run from {readable(start)} s to {readable(stop)} s in steps of {readable(step)} s "
                           f"takes {readable(n)} steps, more than --max-steps {max_steps}")
    if abs(n - round(n)) > STEP_SLACK * n:
        k = math.floor(n)
        raise SystemError_(f"stop time {readable(stop)} s is not a whole number of steps of {readable(step)} s after "
                           f"{readable(start)} s ({readable(n)} steps): give --stop {start + k * step:.12g} "
                           f"or {start + (k + 1) * step:.12g}")
    return round(n)


class Descriptions:
    """The model descriptions of a system's FMUs (read once per FMU file)."""

    def __init__(self, ssp, components, workdir):
        from fmpy import read_model_description
        with zipfile.ZipFile(ssp) as z:
            z.extractall(workdir)
        self.variables, self.enumerations = {}, {}
        for name, c in components.items():
            path = pathlib.Path(workdir) / c["source"]
            try:
                md = read_model_description(str(path))
            except Exception as e:
                raise SystemError_(f"{name}: {c['source']} is not a readable FMU ({e})") from e
            self.variables[name] = {v.name: v for v in md.modelVariables}

    def variable(self, comp, var, where):
        v = self.variables[comp].get(var)
        if v is None:
            raise SystemError_(f"{where}: the FMU of {comp} has no variable {var}")
        return v

    def encode(self, comp, var, ty, value, where):
        """The value an engine sets for a binding or --set: a float for a Real, an int for an
        Integer or Enumeration (an item's name or value)."""
        v = self.variable(comp, var, where)
        if v.causality not in ("parameter", "input"):
            raise SystemError_(f"{where}: {comp}.{var} is an {v.causality} of its FMU, not a parameter or input")
        if v.type == "Enumeration":
            items = {i.name: int(i.value) for i in v.declaredType.items}
            if ty not in (None, "Enumeration"):
                raise SystemError_(f"{where}: {comp}.{var} is an Enumeration of its FMU, bound as ssv:{ty}: "
                                   f"bind an ssv:Enumeration item ({', '.join(items)})")
            if value in items:
                return "integer", items[value]
            if isinstance(value, str) and value.lstrip("-").isdigit() and int(value) in items.values():
                return "integer", int(value)
            if isinstance(value, (int, float)) and float(value).is_integer() and int(value) in items.values():
                return "integer", int(value)
            listed = ", ".join(f"{k} = {n}" for k, n in items.items())
            raise SystemError_(f"{where}: {comp}.{var} = {value} is not an item of {v.declaredType.name} ({listed})")
        if ty == "Enumeration":
            raise SystemError_(f"{where}: {comp}.{var} is a {v.type} of its FMU, not an Enumeration")
        try:
            if v.type in FMU_TYPES["Integer"]:
                if isinstance(value, float) and not value.is_integer():
                    raise ValueError("not a whole number")
                return "integer", int(value)
            return "real", float(value)
        except (TypeError, ValueError) as e:
            raise SystemError_(f"{where}: {comp}.{var} = {value} is not a {v.type} ({e})") from e

    def check(self, components, connections):
        """Every connector against its FMU variable, every connection's ends against each other."""
        for name, c in components.items():
            for k, kind, ty, unit in c["connectors"]:
                where = f"connector {name}.{k}"
                v = self.variable(name, k, where)
                if kind != v.causality:
                    raise SystemError_(f"{where} is declared an {kind}, but its FMU variable is an {v.causality}")
                if v.type not in FMU_TYPES[ty]:
                    raise SystemError_(f"{where} is declared {ty}, but its FMU variable is {v.type}")
                if unit is not None and unit != (v.unit or None):
                    raise SystemError_(f"{where} is declared in {unit}, but its FMU variable is in {v.unit or 'no unit'}")
        fed = set()
        for src, dst, _, _ in connections:
            (_, skind, sty, _), (_, dkind, dty, _) = connector(components, src), connector(components, dst)
            text = f"connection {src[0]}.{src[1]} → {dst[0]}.{dst[1]}"
            if skind != "output" or dkind != "input":
                raise SystemError_(f"{text} runs from an {skind} to an {dkind}: it must run from an output to an input")
            if TYPES[sty] != TYPES[dty] or (sty == "Enumeration") != (dty == "Enumeration"):
                raise SystemError_(f"{text} joins different types ({sty} to {dty})")
            su, du = (self.variables[e[0]][e[1]].unit for e in (src, dst))
            if (su or None) != (du or None):
                raise SystemError_(f"{text} joins different units ({su or 'none'} to {du or 'none'})")
            if dst in fed:
                raise SystemError_(f"input {dst[0]}.{dst[1]} is connected twice")
            fed.add(dst)
        for name, c in components.items():
            for k, kind, _, _ in c["connectors"]:
                if kind == "input" and (name, k) not in fed:
                    raise SystemError_(f"input {name}.{k} is not connected")

    def values(self, components, overrides):
        """What each component is given, encoded as {component: {variable: (type, value)}}: its
        bindings (every set is checked; the first is applied), and the --set values."""
        bound, given = {}, {}
        for name, c in components.items():
            for set_name, values in c["sets"]:
                for var, (ty, value) in values.items():
                    self.encode(name, var, ty, value, f"parameter set {set_name} of {name}")
            bound[name] = {var: self.encode(name, var, ty, value, f"{name}.{var}")
                           for var, (ty, value) in bindings(c).items()}
            given[name] = {var: self.encode(name, var, None, value, f"--set {name}.{var}")
                           for var, value in overrides.get(name, {}).items()}
        return bound, given


class Log:
    """The FMUs' log messages by instance, so that a failed call reports the FMU's reason."""

    def __init__(self):
        self.messages = {}

    def callbacks(self):
        from ctypes import byref
        from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2CallbackAllocateMemoryTYPE, \
            fmi2CallbackFreeMemoryTYPE, calloc, free
        from fmpy.logging import addLoggerProxy

        def logger(component, instance, status, category, message):
            if status >= 2:  # discard, error, fatal
                self.messages.setdefault(instance.decode(errors="replace"), []).append(
                    message.decode(errors="replace"))

        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(logger)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(byref(cb))
        return cb

    def reason(self, instance, exception):
        """The FMU's last message for `instance`, or the engine's exception."""
        said = self.messages.get(instance)
        return said[-1] if said else str(exception)


def communication_point(start, step, k, clock):
    """The k-th communication point and the step from it, as the fmpy master passes them to
    fmi2DoStep: `start + k·step` (clock "exact"), or as libcosim computes them from its clock in
    whole nanoseconds (clock "nanoseconds": t = (s + k·n)/1e9 with s the start and n the step
    in ns, and the step the difference of two such times), so that the fmpy master can reproduce libcosim's
    rounding of time bit for bit."""
    if clock == "exact":
        return start + k * step, step
    ns, origin = round(step * 1e9), round(start * 1e9)
    t0, t1 = (origin + k * ns) / 1e9, (origin + (k + 1) * ns) / 1e9
    return t0, t1 - t0


def run_fmpy(ssp, components, connections, start, stop, n, step, values, workdir, write, descriptions,
             clock="exact"):
    """The fmpy master: `values` = (bindings, --set values), both applied before initialisation."""
    from fmpy import extract, read_model_description
    from fmpy.fmi1 import FMICallException
    from fmpy.fmi2 import FMU2Slave

    log = Log()
    callbacks = log.callbacks()
    slaves, refs = {}, {}

    def call(name, what, f, *args, **kwargs):
        try:
            return f(*args, **kwargs)
        except FMICallException as e:
            raise SystemError_(f"{name}: {what}: {log.reason(name, e)}") from e

    for name, c in components.items():
        fmu = pathlib.Path(workdir) / c["source"]
        md = read_model_description(str(fmu))
        unzipped = extract(str(fmu), unzipdir=str(pathlib.Path(workdir) / f"unzipped-{name}"))
        refs[name] = {v.name: v.valueReference for v in md.modelVariables}
        slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                          modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        call(name, "fmi2Instantiate", slave.instantiate, callbacks=callbacks)
        slaves[name] = slave
        for var, (ty, value) in {**values[0][name], **values[1][name]}.items():
            setter = slave.setInteger if ty == "integer" else slave.setReal
            call(name, f"setting {var} = {value}", setter, [refs[name][var]], [value])
        call(name, "fmi2SetupExperiment", slave.setupExperiment, startTime=start)

    typed = types(components)

    def get(c, k):
        if typed[(c, k)] == "integer":
            return call(c, f"reading {k}", slaves[c].getInteger, [refs[c][k]])[0]
        return call(c, f"reading {k}", slaves[c].getReal, [refs[c][k]])[0]

    def transfer():
        # Read every output first, then set the inputs (Jacobi, as libcosim does).
        got = {src: get(*src) for src, _, _, _ in connections}
        for src, (comp, conn), factor, offset in connections:
            if typed[(comp, conn)] == "integer":
                call(comp, f"setting {conn}", slaves[comp].setInteger, [refs[comp][conn]], [got[src]])
            else:
                call(comp, f"setting {conn}", slaves[comp].setReal, [refs[comp][conn]], [factor * got[src] + offset])

    cols = columns(components)
    for name, s in slaves.items():
        call(name, "fmi2EnterInitializationMode", s.enterInitializationMode)
    for _ in range(len(slaves)):
        transfer()
    for name, s in slaves.items():
        call(name, "fmi2ExitInitializationMode", s.exitInitializationMode)
    transfer()
    for k in range(n):
        t, h = communication_point(start, step, k, clock)
        for name, s in slaves.items():
            call(name, f"fmi2DoStep at t = {t!r} s", s.doStep, currentCommunicationPoint=t, communicationStepSize=h)
        # Sampled as libcosim's observer does: the outputs of the step, before the exchange.
        write([start + (k + 1) * step if k + 1 < n else stop] + [get(c, key) for c, key, _ in cols])
        transfer()
    for s in slaves.values():
        s.terminate()
        s.freeInstance()


def integer_enumerations(fmu_bytes):
    """An FMU whose modelDescription.xml declares its FMI 2.0 Enumeration variables as Integers
    (the same archive otherwise: binary, guid and value references unchanged)."""
    import io
    out = io.BytesIO()
    with zipfile.ZipFile(io.BytesIO(fmu_bytes)) as zin, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            data = zin.read(item)
            if item.filename == "modelDescription.xml":
                # A variable's element; the type definitions (no declaredType) stay as they are.
                data = re.sub(rb'<Enumeration declaredType="[^"]*"', b"<Integer", data)
            zout.writestr(item, data)
    return out.getvalue()


def libcosim_system(ssp, descriptions, workdir):
    """The system as libcosim 0.0.6 can run it. Its FMI 2.0 importer ignores Enumeration
    variables ("FMI 2.0 Enumeration variable type not supported, variable ... will be ignored")
    and its SSP loader aborts on ssv:Enumeration bindings and ssc:Enumeration connectors. FMI 2.0
    reads and sets an Enumeration through fmi2GetInteger/fmi2SetInteger, so a copy in which the
    FMUs declare those variables Integer, the bindings give the item's value as ssv:Integer and
    the connectors are ssc:Integer makes the very same calls into the same binaries as the fmpy
    master does. The copy lives in the run's temporary directory."""
    for prefix, uri in NS.items():
        ET.register_namespace(prefix, uri)
    with zipfile.ZipFile(ssp) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))

    def tag(prefix, name):
        return f"{{{NS[prefix]}}}{name}"

    for c in root.iterfind(".//ssd:Component", NS):
        name = c.get("name")
        for p in c.iterfind(".//ssv:Parameter", NS):
            node = p.find("ssv:Enumeration", NS)
            if node is not None:
                v = descriptions.variable(name, p.get("name"), f"{name}.{p.get('name')}")
                items = {i.name: int(i.value) for i in v.declaredType.items}
                node.tag, value = tag("ssv", "Integer"), node.get("value")
                node.set("value", str(items[value] if value in items else int(value)))
        for k in c.iterfind("ssd:Connectors/ssd:Connector", NS):
            for t in k.findall("ssc:Enumeration", NS):
                t.tag = tag("ssc", "Integer")
                t.attrib.pop("name", None)
    for parent in list(root.iter()):
        for child in parent.findall("ssd:Enumerations", NS):
            parent.remove(child)
    copy = pathlib.Path(workdir) / "libcosim.ssp"
    with zipfile.ZipFile(ssp) as zin, zipfile.ZipFile(copy, "w") as zout:
        for item in zin.infolist():
            data = zin.read(item)
            if item.filename == "SystemStructure.ssd":
                data = ET.tostring(root, encoding="UTF-8", xml_declaration=True)
            elif item.filename.endswith(".fmu"):
                data = integer_enumerations(data)
            zout.writestr(item, data)
    return copy


def run_libcosim(ssp, components, connections, start, stop, n, step, values, workdir, write, descriptions):
    from libcosimpy._internal import get_last_error_message
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    ssp = libcosim_system(ssp, descriptions, workdir)
    log_output_level(CosimLogLevel.ERROR)
    nanoseconds = round(step * 1e9)
    if abs(nanoseconds - step * 1e9) > 1e-6 * step * 1e9:
        raise SystemError_(f"libcosim counts time in nanoseconds: step {step!r} s is not a whole number of them")
    try:
        execution = CosimExecution.from_ssp_file(str(ssp), step_size=nanoseconds)
    except AssertionError as e:
        raise SystemError_(f"libcosim could not load the system: {get_last_error_message() or e}") from e
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    index, refs = {}, {}
    for info in execution.slave_infos():
        name = info.name.decode()
        index[name] = info.index
        refs[name] = {v.name.decode(): v.reference for v in execution.slave_variables(info.index)}
    # libcosim applies the first parameter set of each component itself; --set comes on top.
    for name, given in values[1].items():
        for var, (ty, value) in given.items():
            if var not in refs[name]:
                raise SystemError_(f"--set {name}.{var}: libcosim does not expose this variable of the FMU; "
                                   f"run it with --engine fmpy")
            setter = execution.integer_initial_value if ty == "integer" else execution.real_initial_value
            if not setter(index[name], refs[name][var], value):
                raise SystemError_(f"{name}.{var} = {value}: {get_last_error_message()}")
    cols = columns(components)

    def sample(t):
        row = [t]
        for c, k, ty in cols:
            last = observer.last_integer_values if ty == "integer" else observer.last_real_values
            row.append(last(index[c], [refs[c][k]])[0])
        return row

    # libcosim initialises inside its first step, so the first sample is at start + step.
    for k in range(n):
        if not execution.step():
            raise SystemError_(f"libcosim: the step from t = {start + k * step!r} s failed: {get_last_error_message()}")
        write(sample(start + execution.status().current_time * 1e-9))


# libcosim's own lines that are not errors of the run (see the module's description).
HARMLESS = ("Start attribute is required for this causality, variability and initial combination",)


def run_isolated(argv) -> int:
    """libcosimpy 0.0.6 aborts the whole process (SIGABRT) when an FMU refuses initialisation,
    and libcosim logs to stdout: run it in a child process, keep its log out of the way, and
    report a failure as one line with the FMU's own message."""
    import os
    import subprocess
    env = dict(os.environ, SSP_RUN_CHILD="1")
    child = subprocess.run([sys.executable, __file__, *argv], env=env, capture_output=True, text=True)
    log = [line for line in (child.stdout + child.stderr).splitlines()
           if line.strip() and not any(h in line for h in HARMLESS)]
    ours = [line for line in log if line.startswith("ssp_run:")]
    # The FMUs' own messages, as libcosim logs them: "[FMI status=error, category=...] text".
    said = [line.partition("] ")[2].rpartition("] ")[2] if "] " in line else line
            for line in log if "FMI status=error" in line or "FMI status=fatal" in line]
    if child.returncode == 0:
        for line in log:
            print(line, file=sys.stderr)
        return 0
    if child.returncode > 0:
        line = ours[-1] if ours else f"ssp_run: libcosim failed: {log[-1] if log else 'no message'}"
        if said and said[0] not in line:
            line = f"{line} (the FMU: {said[0]})"
        print(line, file=sys.stderr)
        return child.returncode
    # Killed, the child could not remove its partial output.
    if "--out" in argv[:-1]:
        out = pathlib.Path(argv[argv.index("--out") + 1])
        out.with_name(out.name + ".part").unlink(missing_ok=True)
    reason = said[0] if said else (log[-1].strip() if log else "no message")
    print(f"ssp_run: libcosim aborted (signal {-child.returncode}): {reason}", file=sys.stderr)
    return 2


def main() -> int:
    import os
    if "--engine" in sys.argv and "libcosim" in sys.argv and not os.environ.get("SSP_RUN_CHILD"):
        return run_isolated(sys.argv[1:])
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("ssp", type=pathlib.Path)
    parser.add_argument("--engine", choices=["libcosim", "fmpy"], required=True)
    parser.add_argument("--out", type=pathlib.Path, required=True)
    parser.add_argument("--step", type=float, help="communication step (default: the system file's)")
    parser.add_argument("--stop", type=float, help="stop time (default: the system file's)")
    parser.add_argument("--set", action="append", default=[], metavar="COMPONENT.VARIABLE=VALUE")
    parser.add_argument("--clock", choices=["exact", "nanoseconds"], default="exact",
                        help="the fmpy master's communication points: start + k*step (exact), or libcosim's "
                             "whole nanoseconds (to reproduce its rounding of time)")
    parser.add_argument("--max-steps", type=int, default=MAX_STEPS,
                        help=f"refuse a run of more communication steps (default {MAX_STEPS})")
    args = parser.parse_args()
    tmp = args.out.with_name(args.out.name + ".part")
    workdir = tempfile.TemporaryDirectory(prefix="ssp-run-")
    try:
        components, connections, start, stop, step = read_system(args.ssp)
        step = args.step if args.step is not None else step
        stop = args.stop if args.stop is not None else stop
        n = count_steps(start, stop, step, args.max_steps)
        overrides = {}
        for item in args.set:
            target, _, value = item.partition("=")
            comp, _, var = target.partition(".")
            if comp not in components or not var or not value:
                raise SystemError_(f"--set {item}: expected COMPONENT.VARIABLE=VALUE with a component of the system")
            try:
                value = float(value)
            except ValueError:
                pass  # an enumeration item's name, checked against the FMU
            overrides.setdefault(comp, {})[var] = value
        descriptions = Descriptions(args.ssp, components, workdir.name)
        descriptions.check(components, connections)
        values = descriptions.values(components, overrides)
        if args.engine == "libcosim":
            if args.clock != "exact":
                raise SystemError_("--clock applies to the fmpy master only (libcosim keeps its own clock)")
            run = run_libcosim
        else:
            def run(*a):
                return run_fmpy(*a, clock=args.clock)
        cols = columns(components)
        with open(tmp, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["time"] + [f"{c}.{k}" for c, k, _ in cols])

            def write(row):
                w.writerow([repr(float(row[0]))] + [int(v) if ty == "integer" else repr(float(v))
                                                    for v, (_, _, ty) in zip(row[1:], cols)])
            try:
                run(args.ssp, components, connections, start, stop, n, step, values, workdir.name, write, descriptions)
            except SystemError_:
                raise
            except Exception as e:  # an engine's refusal as it reports it
                raise SystemError_(f"{args.engine}: {type(e).__name__}: {e}") from e
    except (SystemError_, ValueError, OSError) as e:
        tmp.unlink(missing_ok=True)
        print(f"ssp_run: {e}", file=sys.stderr)
        return 2
    finally:
        workdir.cleanup()
    tmp.replace(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
