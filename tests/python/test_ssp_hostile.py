"""Bad input for the SSP runner (fmu-build/ssp_run.py), as a hostile user gives it: every case in
both engines, each asserting exit status 2, the one line on stderr that says why (with the FMU's
own message when an FMU refused), and that no CSV (nor a partial one) is left behind; and the
edge cases that must be honoured exactly (a single step; the last row at the stop, none past it)."""

import csv
import zipfile

import pytest

from test_ssp_circuits import RUNNER, SYSTEMS, run, spoiled_copy  # noqa: F401

ENGINES = ("libcosim", "fmpy")
QW = SYSTEMS / "QuarterWave.ssp"
TS = SYSTEMS / "ThesisSplit.ssp"


def refused(ssp, tmp_path, message, *extra):
    """Runs in both engines; each must exit 2 with one stderr line holding `message`, no CSV."""
    for engine in ENGINES:
        out = tmp_path / f"{engine}.csv"
        r = run(ssp, engine, out, *extra)
        lines = r.stderr.splitlines()
        assert r.returncode == 2, (engine, r.returncode, r.stderr)
        assert len(lines) == 1 and lines[0].startswith("ssp_run: "), (engine, r.stderr)
        assert message in lines[0], (engine, lines[0])
        assert not out.exists() and not out.with_name(out.name + ".part").exists(), engine
        assert r.stdout == "", (engine, r.stdout)


def rows(path):
    with open(path) as f:
        return [[float(v) for v in r] for r in list(csv.reader(f))[1:]]


# The experiment: the step against the run, the stop against the steps, absurd sizes.
@pytest.mark.parametrize("extra,message", [
    (["--step", "0.2"], "step 0.2 s is longer than the run from 0 s to 0.1 s"),
    (["--stop", "2.5e-5"], "stop time 2.5e-05 s is not a whole number of steps of 1e-05 s"),
    (["--stop", "0.0100001"], "give --stop 0.01 or 0.01001"),
    (["--stop", "1e308"], "more than --max-steps 10000000"),
    (["--step", "1e-300"], "more than --max-steps"),
    (["--stop", "nan"], "stop time nan s is not a finite number"),
    (["--stop", "inf"], "stop time inf s is not a finite number"),
    (["--step", "nan"], "step time nan s is not a finite number"),
    (["--step", "0"], "step 0 s is not positive"),
    (["--step=-1e-5"], "step -1e-05 s is not positive"),
    (["--stop=-1"], "stop time -1 s is not after the start time 0 s"),
    (["--stop", "0.001", "--max-steps", "10"], "takes 100 steps, more than --max-steps 10"),
], ids=lambda v: " ".join(v) if isinstance(v, list) else None)
def test_a_bad_experiment_is_refused(extra, message, tmp_path):
    refused(TS, tmp_path, message, *extra)


def test_a_step_as_long_as_the_run_is_honoured_with_one_row_at_the_stop(tmp_path):
    for engine in ENGINES:
        out = tmp_path / f"{engine}.csv"
        r = run(TS, engine, out, "--step", "1e-5", "--stop", "1e-5")
        assert r.returncode == 0, r.stderr
        assert [row[0] for row in rows(out)] == [1e-5]


@pytest.mark.parametrize("stop,count", [("0.001", 100), ("0.00123", 123)])
def test_the_last_row_is_at_the_stop_and_none_past_it(stop, count, tmp_path):
    for engine in ENGINES:
        out = tmp_path / f"{engine}.csv"
        r = run(TS, engine, out, "--stop", stop)
        assert r.returncode == 0, r.stderr
        times = [row[0] for row in rows(out)]
        assert len(times) == count and times[-1] == float(stop), (engine, len(times), times[-3:])
        assert all(b > a for a, b in zip(times, times[1:]))


# The system against its FMUs: connectors, connections, bindings (spoiled copies of QuarterWave).
def replace(old, new):
    def edit(text):
        assert old in text, old
        return text.replace(old, new, 1)
    return edit


SPOILED = [
    ("a connector's unit differs from its FMU variable's",
     replace('<ssd:Connector name="p1" kind="input"><ssc:Real unit="Pa"/>',
             '<ssd:Connector name="p1" kind="input"><ssc:Real unit="m3/s"/>'),
     "connector line.p1 is declared in m3/s, but its FMU variable is in Pa"),
    ("a connector's kind differs from its FMU variable's",
     replace('<ssd:Connector name="c1" kind="output">', '<ssd:Connector name="c1" kind="input">'),
     "connector line.c1 is declared an input, but its FMU variable is an output"),
    ("a connector's type differs from its FMU variable's",
     replace('<ssd:Connector name="impact_count" kind="output"><ssc:Integer/>',
             '<ssd:Connector name="impact_count" kind="output"><ssc:Real/>'),
     "connector valve.impact_count is declared Real, but its FMU variable is Integer"),
    ("a connector that is no variable of its FMU",
     replace('<ssd:Connector name="delivered" kind="output">', '<ssd:Connector name="deliverd" kind="output">'),
     "the FMU of tank has no variable deliverd"),
    ("a connection joins different units",
     replace('startElement="tank" startConnector="p" endElement="line" endConnector="p1"',
             'startElement="tank" startConnector="q" endElement="line" endConnector="p1"'),
     "connection tank.q → line.p1 joins different units (m3/s to Pa)"),
    ("an input connected twice",
     replace('<ssd:Connections>',
             '<ssd:Connections>\n      <ssd:Connection startElement="tank" startConnector="p" '
             'endElement="line" endConnector="p1"/>'),
     "input line.p1 is connected twice"),
    ("a connection from an input",
     replace('startElement="tank" startConnector="p" endElement="line" endConnector="p1"',
             'startElement="line" startConnector="q1" endElement="line" endConnector="p1"'),
     "connection line.q1 → line.p1 runs from an input to an input"),
    ("a binding of a name the FMU does not have",
     replace('<ssv:Parameter name="length">', '<ssv:Parameter name="lenght">'),
     "the FMU of line has no variable lenght"),
    ("a binding of an output",
     replace('<ssv:Parameter name="length">', '<ssv:Parameter name="stored_volume">'),
     "line.stored_volume is an output of its FMU, not a parameter or input"),
    ("a binding of an enumeration item that does not exist",
     replace('<ssv:Parameter name="length"><ssv:Real value="2.25"/>',
             '<ssv:Parameter name="port2_sampling"><ssv:Enumeration value="spline"/>'),
     "line.port2_sampling = spline is not an item of Sampling (mean = 0, point = 1)"),
    ("a Real binding of an enumeration",
     replace('<ssv:Parameter name="length"><ssv:Real value="2.25"/>',
             '<ssv:Parameter name="port2_sampling"><ssv:Real value="1.0"/>'),
     "line.port2_sampling is an Enumeration of its FMU, bound as ssv:Real: bind an ssv:Enumeration item "
     "(mean, point)"),
    ("a binding repeated in a set",
     replace('<ssv:Parameter name="length"><ssv:Real value="2.25"/></ssv:Parameter>',
             '<ssv:Parameter name="length"><ssv:Real value="2.25"/></ssv:Parameter>'
             '<ssv:Parameter name="length"><ssv:Real value="3.0"/></ssv:Parameter>'),
     "line.length is bound twice in parameter set default"),
]


@pytest.mark.parametrize("what,edit,message", SPOILED, ids=[s[0] for s in SPOILED])
def test_a_system_that_does_not_match_its_fmus_is_refused_before_running(what, edit, message, tmp_path):
    refused(spoiled_copy(tmp_path, edit), tmp_path, message, "--stop", "0.0108")


@pytest.mark.parametrize("extra,message", [
    (["--set", "line.lenght=2"], "--set line.lenght: the FMU of line has no variable lenght"),
    (["--set", "line.c1=2"], "line.c1 is an output of its FMU, not a parameter or input"),
    (["--set", "pump.length=2"], "expected COMPONENT.VARIABLE=VALUE with a component of the system"),
    (["--set", "line.length"], "expected COMPONENT.VARIABLE=VALUE"),
    (["--set", "line.length=long"], "line.length = long is not a Real"),
    (["--set", "line.port2_sampling=2"], "line.port2_sampling = 2.0 is not an item of Sampling (mean = 0, point = 1)"),
], ids=lambda v: " ".join(v) if isinstance(v, list) else None)
def test_a_bad_set_is_refused_before_running(extra, message, tmp_path):
    refused(QW, tmp_path, message, "--stop", "0.0108", *extra)


# An FMU's refusal: the one line carries the FMU's own message (in libcosim too).
@pytest.mark.parametrize("extra,message", [
    (["--set", "line.length=-1"], "length = -1 m is outside its domain: length > 0 m"),
    (["--set", "line.diameter=0"], "diameter = 0 m is outside its domain: diameter > 0 m"),
    (["--set", "tank.zc=-1"], "zc = -1 Pa.s/m3 is outside its domain: zc > 0 Pa.s/m3"),
    (["--set", "valve.mass=-1"], "mass = -1 kg is outside its domain"),
    (["--step", "0.0012"], "communication step 0.0012 s is too long for the line delay T = 0.0018 s"),
], ids=lambda v: " ".join(v) if isinstance(v, list) else None)
def test_an_fmu_refusal_reaches_the_error_line(extra, message, tmp_path):
    refused(QW, tmp_path, message, "--stop", "0.0108", *extra)


def test_an_enumeration_binding_runs_in_both_engines_and_takes_effect(tmp_path):
    # libcosim 0.0.6 ignores FMI 2.0 Enumeration variables and its SSP loader aborts on an
    # ssv:Enumeration: the runner gives it a copy that declares them Integer (the same
    # fmi2SetInteger call fmpy makes). The binding must change the run, alike in both.
    spoiled = spoiled_copy(tmp_path, replace(
        '<ssv:Parameter name="length"><ssv:Real value="2.25"/></ssv:Parameter>',
        '<ssv:Parameter name="length"><ssv:Real value="2.25"/></ssv:Parameter>'
        '<ssv:Parameter name="port2_sampling"><ssv:Enumeration value="point"/></ssv:Parameter>'))
    results = {}
    for engine in ENGINES:
        for name, ssp in (("point", spoiled), ("mean", QW)):
            out = tmp_path / f"{engine}-{name}.csv"
            r = run(ssp, engine, out, "--stop", "0.0108")
            assert r.returncode == 0, (engine, r.stderr)
            results[engine, name] = rows(out)
    for name in ("point", "mean"):
        a, b = results["libcosim", name], results["fmpy", name]
        assert len(a) == len(b) and all(abs(x - y) <= 1e-9 * max(1.0, abs(y))
                                        for ra, rb in zip(a, b) for x, y in zip(ra, rb)), name
    assert results["fmpy", "point"] != results["fmpy", "mean"]


def test_not_an_ssp_archive_is_refused(tmp_path):
    bad = tmp_path / "bad.ssp"
    bad.write_text("not a zip")
    refused(bad, tmp_path, "not a readable SSP archive")
    empty = tmp_path / "empty.ssp"
    with zipfile.ZipFile(empty, "w") as z:
        z.writestr("other.txt", "")
    refused(empty, tmp_path, "not a readable SSP archive")


def test_libcosim_s_fmi_library_message_about_time_is_kept_out_of_a_clean_run(tmp_path):
    # libcosim's FMI Library logs "Start attribute is required ..." for `time` (FMI 2.0 forbids
    # a start there; FMI Library fixed the check in 3.0): harmless, hidden, documented.
    out = tmp_path / "libcosim.csv"
    r = run(TS, "libcosim", out, "--stop", "0.001")
    assert r.returncode == 0, r.stderr
    assert "Start attribute" not in r.stdout + r.stderr
    assert "Start attribute is required" in RUNNER.read_text()
