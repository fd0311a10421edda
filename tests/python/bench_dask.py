"""Benchmark (not a test): the Dask backend's overhead over the local rayon map on the same
cores. Runs a map with the rayon pool and with a LocalCluster of as many single-threaded
worker processes as there are cores, alternating, and prints wall times, the CPU time every
process involved spent (this process with its scheduler, the workers and their nannies) and
the ratios. On a machine shared with other work the wall times follow the other load; the
CPU times do not, so their ratio is the overhead Dask adds.

    target/venv/bin/python tests/python/bench_dask.py [--n 40] [--repeat 2]
"""

import argparse
import json
import logging
import os
import time

import dask
import distributed
import psutil

import relief_valve as rv


def cpu_seconds(pids):
    total = 0.0
    for pid in pids:
        t = psutil.Process(pid).cpu_times()
        total += t.user + t.system
    return total


def cluster_pids(client):
    workers = list(client.run(os.getpid).values())
    nannies = [psutil.Process(p).ppid() for p in workers]
    return [os.getpid(), *workers, *nannies]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=40, help="points per axis")
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--workers", type=int, default=os.cpu_count())
    ap.add_argument(
        "--no-profile",
        action="store_true",
        help="switch off the workers' statistical profiler (10 ms sampling)",
    )
    args = ap.parse_args()
    x, y = ("q", 0.005, 0.035, args.n), ("delta", 8.0, 12.0, args.n)
    logging.getLogger("distributed").setLevel(logging.ERROR)
    if args.no_profile:
        # The nannies hand the configuration to the worker processes they start.
        dask.config.set({"distributed.worker.profile.enabled": False})
    started = time.perf_counter()
    with distributed.LocalCluster(
        n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        startup = time.perf_counter() - started
        local, remote, local_cpu, remote_cpu = [], [], [], []
        for _ in range(args.repeat):
            before = cpu_seconds([os.getpid()])
            a = rv.regime_map(x, y)
            local_cpu.append(cpu_seconds([os.getpid()]) - before)
            local.append(a.wall_time_s)
            pids = cluster_pids(client)
            before = cpu_seconds(pids)
            b = rv.regime_map(x, y, backend="dask", client=client)
            remote_cpu.append(cpu_seconds(pids) - before)
            remote.append(b.wall_time_s)
            assert b.identical(a), "the Dask map differs from the rayon map"
    best_local, best_remote = min(local), min(remote)
    print(json.dumps({
        "points": args.n * args.n,
        "worker_profiler": not args.no_profile,
        "workers": args.workers,
        "cluster_startup_s": round(startup, 2),
        "rayon_s": [round(t, 2) for t in local],
        "dask_s": [round(t, 2) for t in remote],
        "rayon_points_per_s": round(args.n * args.n / best_local, 1),
        "dask_points_per_s": round(args.n * args.n / best_remote, 1),
        "dask_over_rayon_wall": round(best_remote / best_local, 3),
        "rayon_cpu_s": [round(t, 2) for t in local_cpu],
        "dask_cpu_s": [round(t, 2) for t in remote_cpu],
        "dask_over_rayon_cpu": round(min(remote_cpu) / min(local_cpu), 3),
        "load_average": os.getloadavg(),
        "identical": True,
    }))


if __name__ == "__main__":
    main()
