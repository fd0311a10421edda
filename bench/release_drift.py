#!/usr/bin/env python3
"""Where the release times' error floor comes from (issue 12): every double-precision engine
against heyoka in extended precision (x86 long double, tol 1e-19), release by release, on the
run of `valve bench`. Not a test and not in CI; needs the peers' venv (bench/requirements.txt)
and a release build:

    target/bench-venv/bin/python bench/release_drift.py [--t-end 100]

The native methods run at rtol 1e-14, atol 1e-16 (the tolerance sweep's reference), heyoka in
float64 at tol 1e-16. If the differences grow with the release index, what limits the release
times is the phase their rounding accumulates along the run, not the tolerance.
"""

import argparse
import json
import os
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import peers  # noqa: E402  (the same model and bypass rule, written out once)


def heyoka_long_double(t_end):
    """The releases of the run in heyoka with x86 long double state, time and tolerance."""
    import heyoka as hy

    ld = np.longdouble
    x, v, p = hy.make_vars("x", "v", "p")
    eqs = [
        (x, v),
        (v, -peers.KAPPA * v - (x + peers.DELTA) + p),
        (p, peers.BETA * (peers.Q - x * hy.sqrt(p))),
    ]
    # A cooldown far below the shortest flight, as in peers.heyoka_engine.
    impact = hy.t_event(x, direction=hy.event_direction.negative, cooldown=ld(1e-15), fp_type=ld)
    release_state = np.array([0.0, 0.0, peers.DELTA], dtype=ld)
    ta = hy.taylor_adaptive(
        eqs, release_state.copy(), tol=ld(1e-19), t_events=[impact], fp_type=ld
    )
    impacts, releases = 0, []
    while True:
        outcome = ta.propagate_until(ld(t_end))[0]
        if outcome == hy.taylor_outcome.time_limit:
            return impacts, releases
        if outcome in (hy.taylor_outcome.err_nf_state, hy.taylor_outcome.step_limit):
            raise RuntimeError(f"heyoka stopped with {outcome}")
        y = np.array(ta.state, dtype=ld)
        y[0], y[1] = ld(0), min(y[1], ld(0))
        if peers.bypass_applies(np.array(y, dtype=float)):
            # Stick until the pressure reaches delta, as in peers.Run.
            t_release = ta.time + max(ld(peers.DELTA) - y[2], ld(0)) / (ld(peers.BETA) * ld(peers.Q))
            if t_release > t_end:
                return impacts, releases
            releases.append(t_release)
            ta.time, ta.state[:] = t_release, release_state
        else:
            impacts += 1
            ta.state[:] = np.array([0.0, -peers.R * y[1], y[2]], dtype=ld)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--t-end", type=float, default=100.0)
    args = parser.parse_args()
    if not os.path.exists(peers.VALVE):
        sys.exit(f"{peers.VALVE} not found: run `cargo build --release` first")
    impacts, reference = heyoka_long_double(args.t_end)
    reference = np.array(reference, dtype=np.longdouble)
    rows = []
    for method in ("taylor", "dop853"):
        cmd = [
            peers.VALVE, "bench", "--json", "--method", method, "--t-end", str(args.t_end),
            "--rtol", "1e-14", "--atol", "1e-16", "--repeat", "1",
        ]
        run = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
        rows.append((f"native {method}", run["impacts"], run["release_times"]))
    out = peers.heyoka_engine(1e-16)(args.t_end)
    rows.append(("heyoka float64", out.impacts, out.releases))
    n = len(reference)
    picks = sorted({0, 1, 3, 7, n // 2, n - 1} & set(range(n)))
    print(
        f"t in [0, {args.t_end:g}]: release time minus heyoka's in long double (tol 1e-19, "
        f"{impacts} impacts, {n} releases), at releases {[i + 1 for i in picks]}"
    )
    for name, count, releases in rows:
        if len(releases) != n or count != impacts:
            print(f"{name:<16} {count} impacts, {len(releases)} releases: not comparable")
            continue
        diff = np.array(releases, dtype=np.longdouble) - reference
        cells = " ".join(f"{float(diff[i]):+.1e}" for i in picks)
        print(f"{name:<16} {cells}   largest {float(np.abs(diff).max()):.1e}")


if __name__ == "__main__":
    main()
