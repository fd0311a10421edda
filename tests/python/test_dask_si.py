"""The SI regime plane in the package (issue 19): ``si_regime_map`` of the §6 valve over pump
flow × set pressure equals ``valve regimes --params FILE --x flow --y set_pressure`` bit for
bit, locally and on a Dask LocalCluster; a worker killed mid-map costs only its chunks; bad
input is refused before any point is simulated, naming the axis, the quantity and its unit."""

import logging
import os
import pathlib
import signal
import subprocess

import numpy as np
import pytest

import relief_valve as rv

ROOT = pathlib.Path(__file__).resolve().parents[2]
TARGET = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
VALVE = TARGET / "release" / "valve"
# The reservoir + valve of hydraulics.md §6 with its lift stop, on 10 m³.
FILE = ROOT / "docs" / "figures" / "characteristic-s6.toml"

OPTIONS = rv.RegimeOptions(transient=40, samples=16, max_period=8)
# 10 % to 110 % of Q_nom ≈ 28.2 l/s at 3 bar and set pressures 2.5 to 3.5 bar: seat chatter,
# chatter against the stop and resting on the stop all occur (64 points, 64 chunks).
X = ("flow", 0.003, 0.031, 8)
Y = ("set_pressure", 2.5e5, 3.5e5, 8)


def cli_csv(tmp_path, x=X, y=Y, options=OPTIONS):
    out = tmp_path / "cli.csv"
    subprocess.run(
        [str(VALVE), "regimes", "--params", str(FILE), "--x", x[0], "--x-from", repr(x[1]), "--x-to", repr(x[2]),
         "--nx", str(x[3]), "--y", y[0], "--y-from", repr(y[1]), "--y-to", repr(y[2]), "--ny", str(y[3]),
         "--transient", str(options.transient), "--samples", str(options.samples),
         "--max-period", str(options.max_period), "--output", str(out)],
        check=True, capture_output=True, text=True,
    )
    return out.read_text()


def test_the_local_si_map_is_the_command_s_map_bit_for_bit(tmp_path):
    valve = rv.si_valve(FILE)
    m = rv.si_regime_map(valve, X, Y, options=OPTIONS)
    assert isinstance(m, rv.SiRegimeMap) and m.code.shape == (8, 8)
    assert m.to_csv() == cli_csv(tmp_path)
    counts = m.counts()
    assert {"resting_on_stop", "incomplete_chatter"} <= set(counts), counts
    # Seat and stop impacts are counted apart: some points strike the stop, none of those
    # resting on it does.
    resting = m.code == [k[0] for k in rv.REGIME_KINDS if k[1] == "resting_on_stop"][0]
    assert (m.stop_impacts > 0).any() and not (m.stop_impacts[resting] > 0).any()
    t = m.to_table()
    assert list(t.dtype.names[:4]) == ["ix", "iy", "flow", "set_pressure"] and "stop_impacts" in t.dtype.names
    svg = m.to_svg()
    assert "m³/s" in svg and "Pa" in svg and "resting on the stop" in svg


def test_the_si_map_refuses_bad_input_before_any_run():
    valve = rv.si_valve(FILE)
    cases = [
        (("flow", 0.0, 0.03, 3), Y, r"^x: flow = 0 m3/s is outside its domain"),
        (("flow", 0.03, 0.01, 3), Y, r"^x: the flow range \[0.03, 0.01\] is reversed"),
        (X, ("set_pressure", -1.0, 3e5, 3), r"^y: set_pressure = -1 Pa"),
        (("flow", 0.01, 0.02, 3), ("flow", 0.01, 0.02, 3), r"both axes are flow"),
        (("flow", 0.01, 0.02, 501), ("set_pressure", 2e5, 3e5, 500), r"force it"),
    ]
    for x, y, pattern in cases:
        with pytest.raises(ValueError, match=pattern):
            rv.si_regime_map(valve, x, y, options=OPTIONS)
    with pytest.raises(ValueError, match=r"is not one of"):
        rv.si_regime_map(valve, ("q", 0.01, 0.02, 3), Y)
    with pytest.raises(TypeError, match=r"must be a relief_valve\.SiValve"):
        rv.si_regime_map(str(FILE), X, Y)
    # An initial state has no place in a map that starts every point from release.
    started = rv.si_valve(dict(_file_dict(), lift=0.001))
    with pytest.raises(ValueError, match=r"lift: a regime map starts every point from release"):
        rv.si_regime_map(started, X, Y)
    with pytest.raises(ValueError, match=r"border curve|border_curve"):
        rv.si_regime_map(valve, ("flow", 0.01, 0.02, 2), ("set_pressure", 2e5, 3e5, 1 + 1), options=OPTIONS
                         ).border_curve(1)


def _file_dict():
    import tomllib

    with open(FILE, "rb") as f:
        return tomllib.load(f)


distributed = pytest.importorskip("distributed")


@pytest.fixture()
def client(tmp_path):
    logging.getLogger("distributed").setLevel(logging.ERROR)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
        local_directory=str(tmp_path),
    ) as cluster, distributed.Client(cluster) as c:
        yield c


def test_a_local_cluster_gives_the_local_si_map_and_the_command_s_bit_for_bit(client, tmp_path):
    valve = rv.si_valve(FILE)
    local = rv.si_regime_map(valve, X, Y, options=OPTIONS)
    seen = []
    remote = rv.si_regime_map(
        valve, X, Y, options=OPTIONS, backend="dask", client=client, progress=lambda d, t: seen.append((d, t))
    )
    assert remote.identical(local) and remote.backend == "dask"
    assert np.array_equal(remote.stop_impacts, local.stop_impacts)
    assert remote.to_csv() == local.to_csv() == cli_csv(tmp_path)
    assert seen[-1] == (64, 64) and [d for d, _ in seen] == sorted(d for d, _ in seen)


def test_a_worker_killed_mid_si_map_costs_only_its_chunks(client):
    valve = rv.si_valve(FILE)
    local = rv.si_regime_map(valve, X, Y, options=OPTIONS)
    total = 64
    state = {}

    def kill_one(done, _total):
        if state or done < 8:
            return
        victim, pid = sorted(client.run(os.getpid).items())[0]
        state["victim"] = victim
        state["done"] = done
        os.kill(pid, signal.SIGKILL)

    with distributed.get_task_stream(client=client) as ts:
        remote = rv.si_regime_map(valve, X, Y, options=OPTIONS, backend="dask", client=client, progress=kill_one)
    assert state and state["done"] < total, "the worker must die while the map runs"
    assert remote.identical(local)
    runs = {}
    for t in ts.data:
        if "relief-valve-si-regimes" in str(t["key"]):
            runs.setdefault(str(t["key"]), []).append(t["worker"])
    assert len(runs) == total
    # Only the victim's chunks run again: every run of a chunk but its last was on the victim.
    again = {k: w for k, w in runs.items() if len(w) > 1}
    print("kill:", state, "chunks run again:", len(again))
    for key, workers in again.items():
        assert all(w == state["victim"] for w in workers[:-1]), (key, workers, state)
        assert workers[-1] != state["victim"], (key, workers)
