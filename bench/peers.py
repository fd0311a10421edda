#!/usr/bin/env python3
"""Peer benchmark (issue 12): the valve of `valve bench` in heyoka (Taylor, LLVM-compiled,
driven from Python) and scipy (DOP853, Python right-hand side), timed in the same run as the
native methods, with the same chatter bypass rule. Not a test and not in CI.

    python3 -m venv target/bench-venv
    target/bench-venv/bin/pip install -r bench/requirements.txt
    cargo build --release
    target/bench-venv/bin/python bench/peers.py [--repeat 20] [--t-end 100] [--rtol 1e-10]

Each engine runs t in [0, t_end] from release at the defaults (q = 0.01, delta = 10, r = 0.8,
kappa = 1.25, beta = 20, bypass tolerance 1e-6); the table gives the best wall time of the
runs, the event counts, and the largest release-time difference from native DOP853 at rtol
1e-12. The model (flight field, impact, bypass tests, stick and release) is written out here
once more, by necessity, from `../shared/docs/model.md`: the peers cannot call the Rust code.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import time

import numpy as np

Q, DELTA, R, KAPPA, BETA, EPS = 0.01, 10.0, 0.8, 1.25, 20.0, 1e-6
SETTLE_SPEED = 1e-12
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VALVE = os.path.join(ROOT, "target", "release", "valve")


def field(y):
    return np.array([y[1], accel(y), BETA * (Q - y[0] * math.sqrt(max(y[2], 0.0)))])


def accel(y):
    return -KAPPA * y[1] - (y[0] + DELTA) + y[2]


def bypass_applies(y):
    """Spec section 4: both tests at the pre-impact state y (lift 0, velocity v < 0)."""
    v = y[1]
    f = field(y)
    a_y = f[1]
    if not (v < 0.0 and a_y < 0.0):
        return False
    w = np.array([0.0, -(1.0 + R), 0.0])

    def q_raw(a):
        return y + (f * (2.0 * R / a) + w) * (v / (1.0 - R))

    end = q_raw(a_y)
    end[0] = end[1] = 0.0
    a_q = accel(end)
    if not a_q < 0.0:
        return False
    return np.max(np.abs(q_raw(a_y) - q_raw(a_q))) < EPS


class Run:
    """The hybrid bookkeeping shared by both peers: what happens at an impact."""

    def __init__(self):
        self.impacts = self.bypasses = self.settles = 0
        self.releases = []

    def at_impact(self, t, y, t_end):
        """Returns (time, state) to continue the flight from, or None at the end."""
        y = np.array(y, dtype=float)
        y[0] = 0.0
        y[1] = min(y[1], 0.0)
        if bypass_applies(y):
            self.bypasses += 1
        elif abs(y[1]) < SETTLE_SPEED and accel(y) < 0.0:
            self.settles += 1
        else:
            self.impacts += 1
            return t, np.array([0.0, -R * y[1], y[2]])
        # Stick: the pressure rises at beta*q until it reaches delta, then release at (0, 0, delta).
        t_release = t + max(DELTA - y[2], 0.0) / (BETA * Q)
        if t_release > t_end:
            return None
        self.releases.append(t_release)
        return t_release, np.array([0.0, 0.0, DELTA])


def heyoka_engine(rtol):
    import heyoka as hy

    x, v, p = hy.make_vars("x", "v", "p")
    eqs = [(x, v), (v, -KAPPA * v - (x + DELTA) + p), (p, BETA * (Q - x * hy.sqrt(p)))]
    # After an impact the lift starts at its root: heyoka must not see that root again. Its
    # automatic cooldown is longer than the late chatter flights (it misses them: 33 impacts
    # and no bypass on [0, 4] instead of 39 and one), and none at all loses impacts too, so
    # the cooldown is set far below the shortest flight before a bypass (~1e-6).
    impact = hy.t_event(x, direction=hy.event_direction.negative, cooldown=1e-12)
    # heyoka has one tolerance for both error kinds; the compilation is not timed.
    ta = hy.taylor_adaptive(eqs, [0.0, 0.0, DELTA], tol=rtol, t_events=[impact])
    time_limit = hy.taylor_outcome.time_limit

    def run(t_end):
        out = Run()
        # Where this run's time goes, clocked inside it: heyoka's calls and the Python impacts.
        out.in_heyoka = out.in_python = 0.0
        clock = time.perf_counter
        ta.time = 0.0
        ta.state[:] = [0.0, 0.0, DELTA]
        while True:
            start = clock()
            outcome = ta.propagate_until(t_end)[0]
            out.in_heyoka += clock() - start
            if outcome == time_limit:
                return out
            if outcome in (hy.taylor_outcome.err_nf_state, hy.taylor_outcome.step_limit):
                raise RuntimeError(f"heyoka stopped with {outcome}")
            # Any other outcome is the terminal event: an impact.
            start = clock()
            nxt = out.at_impact(ta.time, ta.state, t_end)
            out.in_python += clock() - start
            if nxt is None:
                return out
            ta.time = nxt[0]
            ta.state[:] = nxt[1]

    return run


def scipy_engine(rtol):
    from scipy.integrate import solve_ivp

    def run(t_end):
        out = Run()
        t, y = 0.0, np.array([0.0, 0.0, DELTA])
        while t < t_end:
            t_start = t

            # The lift is zero at the start of a flight from the seat: counted as positive
            # there, so the root finder brackets the end of the flight, not its start.
            def lift(s, z, t_start=t_start):
                return 1.0 if s == t_start else z[0]

            lift.terminal = True
            lift.direction = -1
            sol = solve_ivp(
                lambda s, z: field(z),
                (t, t_end),
                y,
                method="DOP853",
                rtol=rtol,
                atol=1e-12,
                events=[lift],
            )
            if sol.status != 1:
                return out
            t_hit, y_hit = sol.t_events[0][0], sol.y_events[0][0]
            nxt = out.at_impact(t_hit, y_hit, t_end)
            if nxt is None:
                return out
            t, y = nxt
        return out

    return run


def overheads(rtol, calls, repeat):
    """The binding's own cost in the heyoka row: `calls` empty round trips to propagate_until
    (best of `repeat`)."""
    import heyoka as hy

    x, v, p = hy.make_vars("x", "v", "p")
    eqs = [(x, v), (v, -KAPPA * v - (x + DELTA) + p), (p, BETA * (Q - x * hy.sqrt(p)))]
    ta = hy.taylor_adaptive(eqs, [0.0, 0.0, DELTA], tol=rtol)

    def empty_calls(_):
        for _ in range(calls):
            ta.propagate_until(ta.time)

    return best_of(empty_calls, 0, repeat)[0]


def best_of(run, t_end, repeat):
    """The best wall time of `repeat` runs, and that run's result."""
    best, result = math.inf, None
    for _ in range(repeat):
        start = time.perf_counter()
        out = run(t_end)
        elapsed = time.perf_counter() - start
        if elapsed < best:
            best, result = elapsed, out
    return best, result


def native(args, method=None, rtol=None, repeat=None):
    cmd = [
        VALVE, "bench", "--json",
        "--t-end", str(args.t_end),
        "--rtol", str(rtol or args.rtol),
        "--repeat", str(repeat or args.repeat),
    ]
    if method:
        cmd += ["--method", method]
    lines = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.split("\n")
    return [json.loads(line) for line in lines if line.strip()]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--t-end", type=float, default=100.0)
    parser.add_argument("--rtol", type=float, default=1e-10)
    parser.add_argument("--repeat", type=int, default=20)
    parser.add_argument("--scipy-repeat", type=int, default=3)
    args = parser.parse_args()
    if not os.path.exists(VALVE):
        sys.exit(f"{VALVE} missing: run cargo build --release first")

    reference = native(args, "dop853", 1e-12, 1)[0]["release_times"]
    rows = []
    for r in native(args):
        rows.append((r["engine"], r["wall_s"], r["impacts"], r["bypasses"], r["release_times"]))
    for name, engine, repeat in [
        ("heyoka (Python loop)", heyoka_engine(args.rtol), args.repeat),
        ("scipy DOP853", scipy_engine(args.rtol), args.scipy_repeat),
    ]:
        wall, out = best_of(engine, args.t_end, repeat)
        rows.append((name, wall, out.impacts, out.bypasses, out.releases))
        if name.startswith("heyoka"):
            split = (out.in_heyoka, out.in_python)

    load = os.getloadavg()[0]
    print(
        f"t in [0, {args.t_end:g}], q = {Q:g}, rtol = {args.rtol:.0e}; best of {args.repeat} "
        f"runs (scipy {args.scipy_repeat}); load average {load:.2f} on {os.cpu_count()} cores"
    )
    print(f"{'engine':<22} {'wall [s]':>10} {'impacts':>8} {'bypasses':>9} "
          f"{'impacts/s':>10} {'vs native taylor':>17} {'release err*':>13}")
    taylor = next((w for n, w, *_ in rows if n == "native taylor"), math.nan)
    for name, wall, impacts, bypasses, releases in rows:
        if len(releases) == len(reference):
            err = max((abs(a - b) for a, b in zip(releases, reference)), default=0.0)
            err = f"{err:.1e}"
        else:
            err = f"{len(releases)} vs {len(reference)} releases"
        print(f"{name:<22} {wall:>10.3e} {impacts:>8} {bypasses:>9} {impacts / wall:>10.3e} "
              f"{wall / taylor:>16.2f}x {err:>13}")
    print("* largest release-time difference from native DOP853 at rtol 1e-12")
    heyoka_row = next(r for r in rows if r[0].startswith("heyoka"))
    calls = heyoka_row[2] + heyoka_row[3] + 1
    empty = overheads(args.rtol, calls, 5)
    print(
        f"heyoka row, clocked inside its best run: {calls} propagate_until calls take "
        f"{split[0]:.3e} s (of which {calls} empty calls take {empty:.3e} s, best of 5) and the "
        f"impacts in Python {split[1]:.3e} s"
    )

if __name__ == "__main__":
    main()
