"""The stability chart in the package (issue 19): ``rv.chart`` of the worked-example valve on
the 20 mm steel pipe equals ``valve chart`` (its points and curves CSVs) bit for bit, locally
and on a Dask LocalCluster; a worker killed mid-chart costs only its chunks; bad input is
refused before any point is simulated."""

import logging
import os
import pathlib
import signal
import subprocess
import tomllib

import pytest

import relief_valve as rv

ROOT = pathlib.Path(__file__).resolve().parents[2]
TARGET = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
VALVE = TARGET / "release" / "valve"
VALVE_FILE = ROOT / "examples" / "valve-si.toml"
PIPE_FILE = ROOT / "examples" / "pipe-steel-20mm.toml"

# 3 flows × 3 lengths of docs/stability-chart.md's worked example, short runs, no Hopf runs.
FLOWS = (2e-4, 1e-3, 3)
LENGTHS = (1.0, 3.0, 3)
RUN = dict(cycles=8.0, hopf=False)


def cli(tmp_path, flows=FLOWS, lengths=LENGTHS, cycles=8.0, hopf=False):
    out, curves = tmp_path / "cli.csv", tmp_path / "cli-curves.csv"
    subprocess.run(
        [str(VALVE), "chart", "--params", str(VALVE_FILE), "--pipe", str(PIPE_FILE),
         "--flows", f"{flows[0]!r}..{flows[1]!r}", "--lengths", f"{lengths[0]!r}..{lengths[1]!r}",
         "--nflow", str(flows[2]), "--nlength", str(lengths[2]), "--cycles", repr(cycles),
         "--output", str(out), "--curves", str(curves)] + ([] if hopf else ["--no-hopf"]),
        check=True, capture_output=True, text=True,
    )
    return out.read_text(), curves.read_text()


def test_the_local_chart_is_the_command_s_chart_bit_for_bit(tmp_path):
    c = rv.chart(rv.si_valve(VALVE_FILE), PIPE_FILE, FLOWS, LENGTHS, **RUN)
    assert isinstance(c, rv.StabilityChart) and c.backend == "local"
    points, curves = cli(tmp_path)
    assert c.points_csv == points and c.curves_csv == curves
    assert len(c.points_csv.splitlines()) == 1 + 9 and len(c.curves_csv.splitlines()) == 1 + 3
    c.to_csv(tmp_path / "py.csv")
    assert (tmp_path / "py.csv").read_text() == points


def test_a_pipe_dict_is_the_pipe_file():
    with open(PIPE_FILE, "rb") as f:
        pipe = tomllib.load(f)
    valve = rv.si_valve(VALVE_FILE)
    small = ((2e-4, 1e-3, 2), (1.0, 3.0, 2))
    assert rv.chart(valve, pipe, *small, **RUN).identical(rv.chart(valve, PIPE_FILE, *small, **RUN))


def test_the_chart_refuses_bad_input_before_any_run():
    valve = rv.si_valve(VALVE_FILE)
    cases = [
        (FLOWS[:2] + (3,), (3.0, 1.0, 3), {}, r"^lengths: the range \[3, 1\] m is reversed"),
        ((1e-3, 2e-4, 3), LENGTHS, {}, r"^flows: the range \[0\.001, 0\.0002\] m3/s is reversed"),
        ((0.0, 1e-3, 3), LENGTHS, {}, r"cannot open at a flow <= 0"),
        (FLOWS, (0.01, 3.0, 3), {}, r"shorter than one reach of the pipe"),
        (FLOWS, (1.0, 3.0, 6401), {}, r"force it"),
    ]
    for flows, lengths, extra, pattern in cases:
        with pytest.raises(ValueError, match=pattern):
            rv.chart(valve, PIPE_FILE, flows, lengths, **RUN, **extra)
    with pytest.raises(ValueError, match=r"^pipe: .*unknown field"):
        rv.chart(valve, {"length": 1.0, "colour": "red"}, FLOWS, LENGTHS, **RUN)
    with pytest.raises(TypeError, match=r"must be a relief_valve\.SiValve"):
        rv.chart(str(VALVE_FILE), PIPE_FILE, FLOWS, LENGTHS)


distributed = pytest.importorskip("distributed")


@pytest.fixture()
def client(tmp_path):
    logging.getLogger("distributed").setLevel(logging.ERROR)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
        local_directory=str(tmp_path),
    ) as cluster, distributed.Client(cluster) as c:
        yield c


def test_a_local_cluster_gives_the_local_chart_and_the_command_s_bit_for_bit(client, tmp_path):
    valve = rv.si_valve(VALVE_FILE)
    local = rv.chart(valve, PIPE_FILE, FLOWS, LENGTHS, **RUN)
    seen = []
    remote = rv.chart(valve, PIPE_FILE, FLOWS, LENGTHS, **RUN, backend="dask", client=client,
                      progress=lambda d, t: seen.append((d, t)))
    assert remote.backend == "dask" and remote.identical(local)
    assert (remote.points_csv, remote.curves_csv) == cli(tmp_path)
    assert seen[-1] == (9, 9) and [d for d, _ in seen] == sorted(d for d, _ in seen)


def test_a_worker_killed_mid_chart_costs_only_its_chunks(client):
    valve = rv.si_valve(VALVE_FILE)
    local = rv.chart(valve, PIPE_FILE, FLOWS, LENGTHS, **RUN)
    total = 9
    state = {}

    def kill_one(done, _total):
        if state or done < 2:
            return
        victim, pid = sorted(client.run(os.getpid).items())[0]
        state["victim"] = victim
        state["done"] = done
        os.kill(pid, signal.SIGKILL)

    with distributed.get_task_stream(client=client) as ts:
        remote = rv.chart(valve, PIPE_FILE, FLOWS, LENGTHS, **RUN, backend="dask", client=client, progress=kill_one)
    assert state and state["done"] < total, "the worker must die while the chart runs"
    assert remote.identical(local)
    runs = {}
    for t in ts.data:
        if "relief-valve-chart" in str(t["key"]):
            runs.setdefault(str(t["key"]), []).append(t["worker"])
    assert len(runs) == len(rv._native.chunk_ranges(total))
    again = {k: w for k, w in runs.items() if len(w) > 1}
    print("kill:", state, "chunks run again:", len(again))
    for key, workers in again.items():
        assert all(w == state["victim"] for w in workers[:-1]), (key, workers, state)
        assert workers[-1] != state["victim"], (key, workers)
