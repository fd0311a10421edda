"""A PNG (matplotlib, Agg) and a Parquet table (pyarrow) of a `valve chart` run, from its CSVs.

    target/venv/bin/python docs/figures/chart-png.py PREFIX

reads PREFIX.csv (the grid, `--output`) and PREFIX-curves.csv (`--curves`) and writes
PREFIX.png and PREFIX.parquet. The colours and curves are those of the SVG (`--plot`).
"""

import csv
import sys

REGIONS = [
    ("stable", "stable from both starts", (178, 223, 138)),
    ("bistable", "bistable: stable from rest, oscillates from chatter", (253, 191, 111)),
    ("flutter", "flutter from rest (no impacts)", (166, 206, 227)),
    ("chatter", "chatter from rest (impacts)", (31, 120, 180)),
    ("on_stop", "resting on the stop", (202, 178, 214)),
    ("unresolved", "unresolved", (200, 200, 200)),
]


def read(path):
    with open(path, encoding="utf-8") as f:
        return list(csv.DictReader(f))


def edges(v):
    if len(v) < 2:
        return [v[0] * 0.999, v[0] * 1.001]
    mid = [0.5 * (a + b) for a, b in zip(v, v[1:])]
    return [v[0] - (mid[0] - v[0])] + mid + [v[-1] + (v[-1] - mid[-1])]


def main():
    prefix = sys.argv[1]
    points = read(f"{prefix}.csv")
    curves = read(f"{prefix}-curves.csv")
    flows = sorted({float(p["flow_m3_s"]) for p in points})
    lengths = sorted({float(p["length_m"]) for p in points})
    code = {name: i for i, (name, _, _) in enumerate(REGIONS)}
    grid = [[0] * len(flows) for _ in lengths]
    for p in points:
        grid[int(p["i_length"])][int(p["i_flow"])] = code[p["region"]]

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.patches import Patch

    colours = [tuple(c / 255 for c in r[2]) for r in REGIONS]
    cmap = ListedColormap(colours)
    norm = BoundaryNorm([i - 0.5 for i in range(len(colours) + 1)], len(colours))
    fig, ax = plt.subplots(figsize=(10, 6.5))
    ax.pcolormesh(edges([q * 1e3 for q in flows]), edges(lengths), grid, cmap=cmap, norm=norm)
    used = sorted({c for row in grid for c in row})
    handles = [Patch(facecolor=colours[c], label=REGIONS[c][1]) for c in used]

    def curve(key):
        pts = [(float(c["flow_m3_s"]) * 1e3, float(c[key])) for c in curves if c[key]]
        return [p for p in pts if lengths[0] <= p[1] <= lengths[-1]]

    def middle(below, above):
        return [
            (float(c["flow_m3_s"]) * 1e3, 0.5 * (float(c[below]) + float(c[above])))
            for c in curves
            if c[below] and c[above]
        ]

    for pts, style, label in [
        (curve("critical_length_m"), "o-k", "linear critical length L_c(Q)"),
        (middle("chatter_boundary_below_m", "chatter_boundary_m"), "s--", "nonlinear boundary (from chatter)"),
    ]:
        if pts:
            (line,) = ax.plot(*zip(*pts), style, lw=2, mfc="white", label=label)
            handles.append(line)
    api = float(curves[0]["api_length_m"])
    if lengths[0] <= api <= lengths[-1]:
        line = ax.axhline(api, color="tab:red", lw=2, label="API 520 3 % length at rated flow")
        handles.append(line)
    ax.set_xlabel("flow Q [l/s]")
    ax.set_ylabel("pipe length L [m]")
    ax.set_title(f"Stability chart, {len(flows)} × {len(lengths)} points")
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9)
    fig.tight_layout()
    fig.savefig(f"{prefix}.png", dpi=110)
    plt.close(fig)

    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return
    columns = {k: [p[k] for p in points] for k in points[0]}
    for k, v in columns.items():
        try:
            columns[k] = pa.array([float(x) if x != "" else None for x in v])
        except ValueError:
            columns[k] = pa.array(v)
    pq.write_table(pa.table(columns), f"{prefix}.parquet")


if __name__ == "__main__":
    main()
