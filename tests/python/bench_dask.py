"""Benchmark (not a test): the Dask backend's overhead over the local rayon map on the same
cores. Runs a map with the rayon pool and with a LocalCluster of as many single-threaded
worker processes as there are cores, alternating, and prints wall times and the ratio.

    target/venv/bin/python tests/python/bench_dask.py [--n 40] [--repeat 2]
"""

import argparse
import json
import logging
import os
import time

import distributed

import relief_valve as rv


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=40, help="points per axis")
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--workers", type=int, default=os.cpu_count())
    args = ap.parse_args()
    x, y = ("q", 0.005, 0.035, args.n), ("delta", 8.0, 12.0, args.n)
    logging.getLogger("distributed").setLevel(logging.ERROR)
    started = time.perf_counter()
    with distributed.LocalCluster(
        n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        startup = time.perf_counter() - started
        local, remote = [], []
        for _ in range(args.repeat):
            a = rv.regime_map(x, y)
            local.append(a.wall_time_s)
            b = rv.regime_map(x, y, backend="dask", client=client)
            remote.append(b.wall_time_s)
            assert b.identical(a), "the Dask map differs from the rayon map"
    best_local, best_remote = min(local), min(remote)
    print(json.dumps({
        "points": args.n * args.n,
        "workers": args.workers,
        "cluster_startup_s": round(startup, 2),
        "rayon_s": [round(t, 2) for t in local],
        "dask_s": [round(t, 2) for t in remote],
        "rayon_points_per_s": round(args.n * args.n / best_local, 1),
        "dask_points_per_s": round(args.n * args.n / best_remote, 1),
        "dask_over_rayon": round(best_remote / best_local, 3),
        "identical": True,
    }))


if __name__ == "__main__":
    main()
