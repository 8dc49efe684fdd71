"""Plots of a sweep report (called by `vantage report`): recall at 5 mm and unknown cells against the
views and against the path length, one line per group, mean with a +-1 sd band."""
import csv
import json
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

out = sys.argv[1]
rows = defaultdict(list)
with open(f"{out}/curves.csv") as f:
    for r in csv.DictReader(f):
        # An empty recall: none measured or recorded (a gap in the line, not a recall of 0).
        rows[r["group"]].append({k: float(v) if v else float("nan") for k, v in r.items() if k != "group"})
legend = json.load(open(f"{out}/groups.json"))


def label(g):
    p = legend.get(g, {})
    return ", ".join(f"{k}={v}" for k, v in p.items()) or g


for y, name in (("recall_5mm", "surface recall at 5 mm (main clouds)"), ("unknown", "unknown target cells")):
    for x, xname, fname in (("view", "views", "vs_views"), ("path_mean", "path length (m)", "vs_path")):
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for g, pts in sorted(rows.items()):
            xs = [p[x] for p in pts]
            m = [p[f"{y}_mean"] for p in pts]
            s = [p[f"{y}_sd"] for p in pts]
            ax.plot(xs, m, marker="o", label=label(g))
            ax.fill_between(xs, [a - b for a, b in zip(m, s)], [a + b for a, b in zip(m, s)], alpha=0.15)
        ax.set_xlabel(xname)
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(f"{out}/{y}_{fname}.png", dpi=110)
        plt.close(fig)
print(f"plots written to {out}")
