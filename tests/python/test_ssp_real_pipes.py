"""The systems with a real pipe (target/fmu/WaterHammer.ssp, QuarterWaveRealPipe.ssp, written by
fmu-build from the one description in `relief_valve::components::circuits`): libcosim, the fmpy
master of fmu-build/ssp_run.py and the native run (`valve circuit --system`) agree at the same
step within 1e-9, and the choices the files make (friction, reaches, cavitation, the closure:
Enumerations, which libcosim 0.0.6 cannot set on its own) are in effect in every engine."""

import subprocess

import numpy as np
import pytest

from test_ssp_circuits import SYSTEMS, VALVE, agree, both_engines, outputs, run, table

# ρ·a·Δu of WaterHammer.ssp: water, a = 1250 m/s, 0.3 m/s stopped; its reservoir at 3 bar.
JOUKOWSKY = 1000.0 * 1250.0 * 0.3
TANK = 3e5

# (system file, `valve circuit --system` name, stop, the time up to which libcosim and the exact
# clock agree within 1e-9): on the real pipe the valve chatters onto its seat and the line
# cavitates, which amplifies the engines' different rounding of time (measured: 1e-16 at the
# start, 1.8e-11 at 0.0405 s, 5.8e-7 at 0.0504 s); with libcosim's own clock the fmpy master
# reproduces libcosim bit for bit over the whole run.
CASES = [("WaterHammer", "water-hammer", "0.5", 0.5),
         ("QuarterWaveRealPipe", "quarter-wave-real-pipe", "0.0504", 0.0405)]


def native(flag, stop, tmp_path):
    out = tmp_path / "native.csv"
    r = subprocess.run([str(VALVE), "circuit", "--system", flag, "--t-end", stop, "--output", str(out)],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    return table(out)


@pytest.mark.parametrize("name,flag,stop,horizon", CASES)
def test_libcosim_the_fmpy_master_and_native_agree_within_1e_9(name, flag, stop, horizon, tmp_path):
    ssp = SYSTEMS / f"{name}.ssp"
    res = both_engines(ssp, tmp_path, "--stop", stop)
    res["native"] = native(flag, stop, tmp_path)
    out = tmp_path / "fmpy-ns.csv"
    r = run(ssp, "fmpy", out, "--stop", stop, "--clock", "nanoseconds")
    assert r.returncode == 0, r.stderr
    res["fmpy, libcosim's clock"] = table(out)
    cols = outputs(ssp)
    hl, l = res["libcosim"]
    idx = [hl.index(c) for c in cols]
    assert len(l) > 100
    for h, e in res.values():
        assert h == hl and e.shape == l.shape
        np.testing.assert_allclose(e[:, 0], l[:, 0], rtol=1e-12)
    # The native run is the fmpy master's exchange on the same clock: the same numbers.
    assert np.array_equal(res["native"][1][:, idx], res["fmpy"][1][:, idx])
    # And libcosim is the fmpy master on libcosim's clock.
    assert np.array_equal(res["fmpy, libcosim's clock"][1][:, idx], l[:, idx])
    rows = l[:, 0] <= horizon * (1 + 1e-12)
    for other in ("fmpy", "native"):
        e = res[other][1]
        early, whole = agree(e[rows][:, idx], l[rows][:, idx]), agree(e[:, idx], l[:, idx])
        print(name, f"{other}/libcosim: worst {early.max():.1e} to {horizon} s, {whole.max():.1e} to {stop} s")
        assert early.max() <= 1e-9, dict(zip(cols, early))


def test_the_water_hammer_rises_by_joukowsky_after_friction_s_steady_drop(tmp_path):
    # In each engine: before the closure (at 10 ms) the valve sits below the reservoir by the
    # pipe's steady friction drop (so friction_model = steady took); the closure (schedule =
    # closure took) raises it by about ρ·a·Δu, 4 ms being a rapid closure (< 2L/a = 32 ms).
    ssp = SYSTEMS / "WaterHammer.ssp"
    for engine, (h, e) in both_engines(ssp, tmp_path, "--stop", "0.5").items():
        t, p = e[:, 0], e[:, h.index("valve.p")]
        drop = TANK - p[t <= 0.01]
        rise = p.max() - TANK
        print(engine, f"steady drop {drop.min():.1f} .. {drop.max():.1f} Pa, rise {rise:.0f} Pa "
              f"= {rise / JOUKOWSKY:.4f} ρ·a·Δu")
        assert np.all(drop > 100.0) and np.ptp(drop) < 1e-6 * TANK
        assert abs(rise / JOUKOWSKY - 1.0) < 0.05


def test_the_real_pipe_damps_what_the_lossless_line_does_not(tmp_path):
    # The same circuit, from rest, on the lossless line and on the real pipe: their valve
    # pressures part (friction_model, reaches and cavitation took in both engines).
    lossless = both_engines(SYSTEMS / "QuarterWave.ssp", tmp_path, "--stop", "0.0504")
    real = both_engines(SYSTEMS / "QuarterWaveRealPipe.ssp", tmp_path, "--stop", "0.0504")
    for engine in ("libcosim", "fmpy"):
        (hl, l), (hr, r) = lossless[engine], real[engine]
        a, b = l[:, hl.index("valve.mean_pressure")], r[:, hr.index("valve.mean_pressure")]
        print(engine, "valve pressure lossless", a.min(), a.max(), "real pipe", b.min(), b.max(),
              "cavity", r[:, hr.index("line.cavity_volume")].max())
        assert agree(b[:, None], a[:, None])[0] > 1e-3
