"""Run an SSP 1.0 system file (.ssp) in a co-simulation engine and write the result as CSV.

    python fmu-build/ssp_run.py SYSTEM.ssp --engine libcosim|fmpy --out result.csv
        [--step H] [--stop T] [--set component.variable=value ...]

Both engines run the same fixed-step (Jacobi) exchange: every FMU steps from t to t + H with its
inputs held, then every connected output is copied to its inputs. Initialisation propagates the
start values through the connections as libcosim does (as many passes as there are FMUs, in
initialisation mode, and one more after it). Rows are written from start + H on (libcosim
initialises inside its first step). The columns are `time` and `component.connector`
for every connector of the system file, sampled at each communication point: Real connectors as
Reals, Integer and Enumeration connectors (a valve's counters and mode) as integers.

- `libcosim`: the Open Simulation Platform's engine (libcosimpy), through its own SSP loader;
- `fmpy`: a plain master loop over fmpy's FMI 2.0 Co-Simulation wrapper.

Exit status 2 with one line on stderr for a bad system, a bad argument or a failed step.
"""

import argparse
import csv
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


class SystemError_(Exception):
    """A system the runner refuses, with the reason."""


# The connector types (SSP 1.0 ssc:GTypeChoice) the runner exchanges, and how: "real" through
# fmi2GetReal/SetReal, "integer" (Integer and Enumeration, as FMI 2.0 accesses both) through
# fmi2GetInteger/SetInteger.
TYPES = {"Real": "real", "Integer": "integer", "Enumeration": "integer"}


def connector_type(connector, where):
    """The exchange type of a connector; one without a type (SSP allows it: the FMU variable's
    then applies) is taken as Real, as this runner did before it knew of other types."""
    for child in connector:
        tag = child.tag.rpartition("}")[2]
        if child.tag.startswith("{" + NS["ssc"] + "}") and tag in TYPES:
            return TYPES[tag]
        if child.tag.startswith("{" + NS["ssc"] + "}"):
            raise SystemError_(f"{where}: connector type ssc:{tag} is not supported (Real, Integer, Enumeration)")
    return "real"


def read_system(ssp: pathlib.Path):
    """The components (name, FMU entry, connectors, parameters), connections and experiment."""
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
        connectors = [(k.get("name"), k.get("kind"), connector_type(k, f"{ssp}: {c.get('name')}.{k.get('name')}"))
                      for k in c.iterfind("ssd:Connectors/ssd:Connector", NS)]
        parameters = {
            p.get("name"): float(p.find("ssv:Real", NS).get("value"))
            for p in c.iterfind(".//ssv:Parameter", NS)
            if p.find("ssv:Real", NS) is not None
        }
        components[c.get("name")] = {"source": c.get("source"), "connectors": connectors, "parameters": parameters}
    connections = []
    for link in system.iterfind("ssd:Connections/ssd:Connection", NS):
        ends = [link.get(a) for a in ("startElement", "startConnector", "endElement", "endConnector")]
        for comp, conn in (ends[:2], ends[2:]):
            if comp not in components or conn not in [k for k, _, _ in components[comp]["connectors"]]:
                raise SystemError_(f"{ssp}: connection names an unknown connector {comp}.{conn}")
        link_types = {ty for comp, conn in (ends[:2], ends[2:])
                      for k, _, ty in components[comp]["connectors"] if k == conn}
        if len(link_types) != 1:
            raise SystemError_(f"{ssp}: connection {ends[0]}.{ends[1]} → {ends[2]}.{ends[3]} joins different types")
        lt = link.find("ssc:LinearTransformation", NS)
        factor = float(lt.get("factor", "1")) if lt is not None else 1.0
        offset = float(lt.get("offset", "0")) if lt is not None else 0.0
        connections.append(((ends[0], ends[1]), (ends[2], ends[3]), factor, offset))
    fed = {link[1] for link in connections}
    for name, c in components.items():
        for k, kind, _ in c["connectors"]:
            if kind == "input" and (name, k) not in fed:
                raise SystemError_(f"{ssp}: input {name}.{k} is not connected")
    experiment = root.find("ssd:DefaultExperiment", NS)
    start = float(experiment.get("startTime", "0")) if experiment is not None else 0.0
    stop = float(experiment.get("stopTime")) if experiment is not None and experiment.get("stopTime") else None
    step_node = root.find(".//osp:FixedStepAlgorithm", NS)
    step = float(step_node.get("baseStepSize")) if step_node is not None else None
    return components, connections, start, stop, step


def columns(components):
    """(component, connector, type) of every connector, in the system file's order."""
    return [(name, k, ty) for name, c in components.items() for k, _, ty in c["connectors"]]


def types(components):
    return {(name, k): ty for name, k, ty in columns(components)}


def run_fmpy(ssp, components, connections, start, stop, step, overrides):
    from fmpy import extract, read_model_description
    from fmpy.fmi1 import FMICallException
    from fmpy.fmi2 import FMU2Slave

    workdir = tempfile.TemporaryDirectory(prefix="ssp-fmpy-")
    with zipfile.ZipFile(ssp) as z:
        z.extractall(workdir.name)
    slaves, refs = {}, {}
    for name, c in components.items():
        fmu = pathlib.Path(workdir.name) / c["source"]
        md = read_model_description(str(fmu))
        unzipped = extract(str(fmu), unzipdir=str(pathlib.Path(workdir.name) / f"unzipped-{name}"))
        refs[name] = {v.name: v.valueReference for v in md.modelVariables}
        slave = FMU2Slave(
            guid=md.guid,
            unzipDirectory=unzipped,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        slave.instantiate()
        values = dict(c["parameters"])
        values.update(overrides.get(name, {}))
        for var, value in values.items():
            if var not in refs[name]:
                raise SystemError_(f"{name} has no variable {var}")
            slave.setReal([refs[name][var]], [value])
        slave.setupExperiment(startTime=start)
        slaves[name] = slave

    typed = types(components)

    def get(c, k):
        if typed[(c, k)] == "integer":
            return slaves[c].getInteger([refs[c][k]])[0]
        return slaves[c].getReal([refs[c][k]])[0]

    def transfer():
        # Read every output first, then set the inputs (Jacobi, as libcosim does).
        values = {src: get(*src) for src, _, _, _ in connections}
        for src, (comp, conn), factor, offset in connections:
            if typed[(comp, conn)] == "integer":
                slaves[comp].setInteger([refs[comp][conn]], [values[src]])
            else:
                slaves[comp].setReal([refs[comp][conn]], [factor * values[src] + offset])

    def sample(t):
        return [t] + [get(c, k) for c, k, _ in columns(components)]

    for s in slaves.values():
        s.enterInitializationMode()
    for _ in range(len(slaves)):
        transfer()
    for s in slaves.values():
        s.exitInitializationMode()
    transfer()
    rows = []
    for k in range(round((stop - start) / step)):
        t = start + k * step
        for name, s in slaves.items():
            try:
                s.doStep(currentCommunicationPoint=t, communicationStepSize=step)
            except FMICallException as e:
                raise SystemError_(f"{name}: fmi2DoStep at t = {t}: {e}") from e
        # Sampled as libcosim's observer does: the outputs of the step, before the exchange.
        rows.append(sample(start + (k + 1) * step))
        transfer()
    for s in slaves.values():
        s.terminate()
        s.freeInstance()
    workdir.cleanup()
    return rows


def run_libcosim(ssp, components, connections, start, stop, step, overrides):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    nanoseconds = round(step * 1e9)
    if abs(nanoseconds - step * 1e9) > 1e-6 * step * 1e9:
        raise SystemError_(f"libcosim counts time in nanoseconds: step {step} s is not a whole number of them")
    execution = CosimExecution.from_ssp_file(str(ssp), step_size=nanoseconds)
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    index, refs = {}, {}
    for info in execution.slave_infos():
        name = info.name.decode()
        index[name] = info.index
        refs[name] = {v.name.decode(): v.reference for v in execution.slave_variables(info.index)}
    for name, values in overrides.items():
        for var, value in values.items():
            if var not in refs.get(name, {}):
                raise SystemError_(f"{name} has no variable {var}")
            execution.real_initial_value(index[name], refs[name][var], value)
    cols = columns(components)

    def sample(t):
        row = [t]
        for c, k, ty in cols:
            last = observer.last_integer_values if ty == "integer" else observer.last_real_values
            row.append(last(index[c], [refs[c][k]])[0])
        return row

    # libcosim initialises inside its first step, so the first sample is at start + step.
    rows = []
    for k in range(round((stop - start) / step)):
        if not execution.step():
            raise SystemError_(f"libcosim: the step from t = {start + k * step} failed")
        rows.append(sample(start + execution.status().current_time * 1e-9))
    return rows


def run_isolated(argv) -> int:
    """libcosimpy 0.0.6 aborts the whole process (SIGABRT) when an FMU refuses initialisation:
    run it in a child process and report that as a clear error."""
    import os
    import subprocess
    env = dict(os.environ, SSP_RUN_CHILD="1")
    child = subprocess.run([sys.executable, __file__, *argv], env=env, capture_output=True, text=True)
    sys.stdout.write(child.stdout)
    if child.returncode >= 0:
        sys.stderr.write(child.stderr)
        return child.returncode
    reasons = [line for line in child.stderr.splitlines() if "rror" in line and "FMI2XML" not in line]
    reason = reasons[-1].strip() if reasons else "no message"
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
    args = parser.parse_args()
    try:
        components, connections, start, stop, step = read_system(args.ssp)
        step = args.step if args.step is not None else step
        stop = args.stop if args.stop is not None else stop
        if step is None or not step > 0 or stop is None or not stop > start:
            raise SystemError_("give a positive --step and a --stop after the start time")
        overrides = {}
        for item in args.set:
            target, _, value = item.partition("=")
            comp, _, var = target.partition(".")
            if comp not in components or not var or not value:
                raise SystemError_(f"--set {item}: expected COMPONENT.VARIABLE=VALUE with a component of the system")
            overrides.setdefault(comp, {})[var] = float(value)
        run = run_libcosim if args.engine == "libcosim" else run_fmpy
        try:
            rows = run(args.ssp, components, connections, start, stop, step, overrides)
        except SystemError_:
            raise
        except Exception as e:  # an FMU's refusal as the engine reports it (FMICallException, ...)
            raise SystemError_(f"{args.engine}: {type(e).__name__}: {e}") from e
    except (SystemError_, ValueError) as e:
        print(f"ssp_run: {e}", file=sys.stderr)
        return 2
    tmp = args.out.with_name(args.out.name + ".part")
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        cols = columns(components)
        w.writerow(["time"] + [f"{c}.{k}" for c, k, _ in cols])
        for row in rows:
            w.writerow([repr(float(row[0]))] + [int(v) if ty == "integer" else repr(float(v))
                                                for v, (_, _, ty) in zip(row[1:], cols)])
    tmp.replace(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
