"""Benchmark (not a test): per-doStep cost through fmpy at h = 1e-3 against fmpy's own cost
(steps of a run where nothing happens: q = 0 from rest on the seat, pressure below delta), and
Model Exchange (CVode, rtol 1e-10) against Co-Simulation wall time. Run with the venv's python
after fmu-build."""

import time

from fmpy import simulate_fmu

from fmu import FMU


def wall(**kw):
    t = time.perf_counter()
    simulate_fmu(str(FMU), output=["lift"], **kw)
    return time.perf_counter() - t


if __name__ == "__main__":
    n = 20000
    cs = wall(fmi_type="CoSimulation", output_interval=1e-3)
    idle = wall(fmi_type="CoSimulation", output_interval=1e-3, start_values={"q": 0.0, "pressure": 5.0})
    me = wall(fmi_type="ModelExchange", relative_tolerance=1e-10, output_interval=1e-3)
    print(f"CS  0..20, h=1e-3: {cs:.3f} s, {cs / n * 1e6:.1f} us per doStep")
    print(f"idle CS (fmpy's own cost): {idle:.3f} s, {idle / n * 1e6:.1f} us per doStep")
    print(f"FMU's share per doStep: {(cs - idle) / n * 1e6:.1f} us")
    print(f"ME  CVode rtol=1e-10: {me:.3f} s ({me / cs:.1f}x CS)")
