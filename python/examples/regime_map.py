"""A regime map in (q, δ) with the border orbit q_c(δ) drawn on it: CSV, Parquet, SVG, PNG.

    target/venv/bin/python python/examples/regime_map.py --n 200 --out docs/figures/regimes-q-delta
    ... --local-cluster 2             # on a LocalCluster of 2 worker processes
    ... --scheduler tcp://HOST:8786   # on a running Dask cluster

Prints a JSON summary: counts per regime, wall time, throughput, and for each border point
whether q_c lies where the map's complete chatter ends in that row.
"""

import argparse
import json
import sys

import relief_valve as rv


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=200, help="points per axis")
    ap.add_argument("--q", type=float, nargs=2, default=(0.005, 0.035), metavar=("FROM", "TO"))
    ap.add_argument("--delta", type=float, nargs=2, default=(8.0, 12.0), metavar=("FROM", "TO"))
    ap.add_argument("--border", type=int, default=9, help="border orbits, at rows spread over δ")
    defaults = rv.RegimeOptions()
    ap.add_argument("--transient", type=int, default=defaults.transient, help="returns discarded")
    ap.add_argument("--samples", type=int, default=defaults.samples, help="returns kept")
    ap.add_argument("--max-period", type=int, default=defaults.max_period)
    ap.add_argument("--out", default="regimes-q-delta", help="prefix of the files written")
    where = ap.add_mutually_exclusive_group()
    where.add_argument("--scheduler", help="address of a Dask scheduler")
    where.add_argument("--local-cluster", type=int, metavar="WORKERS", help="a LocalCluster")
    args = ap.parse_args()

    x, y = ("q", *args.q, args.n), ("delta", *args.delta, args.n)
    options = rv.RegimeOptions(
        transient=args.transient, samples=args.samples, max_period=args.max_period
    )
    progress = lambda done, total: print(f"\r{done}/{total} points", end="", file=sys.stderr)
    if args.scheduler or args.local_cluster:
        import distributed

        cluster = None
        if args.local_cluster:
            cluster = distributed.LocalCluster(
                n_workers=args.local_cluster, threads_per_worker=1, dashboard_address=None
            )
        with distributed.Client(args.scheduler or cluster) as client:
            m = rv.regime_map(x, y, options=options, backend="dask", client=client, progress=progress)
        if cluster is not None:
            cluster.close()
    else:
        m = rv.regime_map(x, y, options=options, progress=progress)
    print(file=sys.stderr)
    border = m.border_curve(args.border)
    curve = [(b["q_c"], b["delta"]) for b in border if b["q_c"] is not None]
    label = "border orbit q_c(δ) (valve border)"
    m.to_csv(f"{args.out}.csv")
    m.to_parquet(f"{args.out}.parquet")
    m.to_svg(f"{args.out}.svg", curve=curve, label=label)
    m.to_png(f"{args.out}.png", curve=curve, label=label)
    print(json.dumps({
        "points": int(m.code.size),
        "backend": m.backend,
        "wall_time_s": round(m.wall_time_s, 2),
        "points_per_s": round(m.code.size / m.wall_time_s, 1),
        "counts": m.counts(),
        "border": border,
    }, indent=1))


if __name__ == "__main__":
    main()
