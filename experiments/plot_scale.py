#!/usr/bin/env python3
"""Plots `vantage bench scale --json` (docs/performance.md, "Scale").

usage: vantage bench scale --json > scale.json && experiments/plot_scale.py scale.json out.png
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(src, out):
    points = json.load(open(src))["points"]
    panels = [("resolution", "map resolution (m)", lambda p: p["resolution_m"]),
              ("target", "target width (m)", lambda p: p["target_m"]),
              ("rays", "rays per image", lambda p: p["rays"][0] * p["rays"][1])]
    fig, axes = plt.subplots(2, 3, figsize=(13, 7))
    for col, (varies, label, x_of) in enumerate(panels):
        pts = [p for p in points if p["varies"] == varies]
        x = [x_of(p) for p in pts]
        top, bottom = axes[0][col], axes[1][col]
        top.loglog(x, [1e3 * p["view"]["vantage_s"] for p in pts], "o-", label="Vantage (dense snapshot)")
        top.loglog(x, [1e3 * p["view"]["octomap_s"] for p in pts], "s--", label="OctoMap's way")
        if all("openvdb_s" in p["view"] for p in pts):  # older reports have no second peer
            top.loglog(x, [1e3 * p["view"]["openvdb_s"] for p in pts], "^:", label="OpenVDB's DDA")
        if all("sparse_s" in p["view"] for p in pts):
            top.loglog(x, [1e3 * p["view"]["sparse_s"] for p in pts], "d-.", label="Vantage (sparse snapshot)")
        top.set_xlabel(label)
        top.set_ylabel("ms per view")
        top.grid(True, which="both", alpha=0.3)
        bottom.loglog(x, [p["memory_mib"]["snapshot"] for p in pts], "o-", label="dense snapshot")
        bottom.loglog(x, [p["memory_mib"]["octree"] for p in pts], "s--", label="OctoMap tree")
        if all("openvdb" in p["memory_mib"] for p in pts):
            bottom.loglog(x, [p["memory_mib"]["openvdb"] for p in pts], "^:", label="OpenVDB grid")
        if all("sparse_snapshot" in p["memory_mib"] for p in pts):
            bottom.loglog(x, [p["memory_mib"]["sparse_snapshot"] for p in pts], "d-.", label="sparse snapshot")
        bottom.set_xlabel(label)
        bottom.set_ylabel("MiB")
        bottom.grid(True, which="both", alpha=0.3)
    axes[0][0].legend()
    axes[1][0].legend()
    fig.suptitle("vantage bench scale: cost per view and memory against resolution, target size and rays")
    fig.tight_layout()
    fig.savefig(out, dpi=90)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
