"""Tables and plots of the thesis reproduction (called by experiments/reproduce_thesis).

Reads each experiment's sweep database and run directories under OUT and writes OUT/tables.md,
OUT/*.csv and the figures. Uses Debian's matplotlib (/usr/bin/python3)."""
import csv
import json
import math
import sqlite3
import statistics as st
import sys
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

out = Path(sys.argv[1])

THESIS_51 = [(1872, 65856, 20228, 38848, 5552, 1116, 112, 11844.6), (428, 65856, 25983, 37730, 1922, 200, 21, 5657),
             (157, 65856, 31068, 34090, 607, 80, 11, 4567.89), (33, 65856, 35004, 29857, 849, 120, 26, 2908.29),
             (11, 65856, 33477, 31557, 743, 62, 17, 2829.62)]
THESIS_52 = [(1872, 60, 0, 0, 33, 14, 13, 11880.5), (428, 78, 0, 31, 16, 22, 9, 5724.82),
             (129, 55, 0, 36, 10, 8, 1, 2166.26), (55, 35, 7, 17, 8, 1, 2, 597.533), (37, 36, 1, 14, 13, 5, 3, 269.639)]
THESIS_53 = {24: 37, 18: 43, 12: 39, 6: 57, 3: 205, 1: 148}
THESIS_54 = {"cereal": (13, 130), "extinguisher": (5, 155), "head": (14, 110), "dinos": (4, 50), "router": (9, 93)}


def runs(exp):
    """(run_id, params dict, seed) of the successful runs of an experiment."""
    db = sqlite3.connect(out / exp / "results.sqlite")
    rows = db.execute("SELECT run_id, params, seed FROM runs WHERE status = 'success' ORDER BY run_id").fetchall()
    db.close()
    return [(r[0], json.loads(r[1]), r[2]) for r in rows]


def iterations(exp, run_id):
    with open(out / exp / "runs" / run_id / "iterations.csv") as f:
        return list(csv.DictReader(f))


def summary(exp, run_id):
    return json.load(open(out / exp / "runs" / run_id / "summary.json"))


def millimetres(metres):
    """None stays None: results from before a field was added lack it (ms() prints a dash)."""
    return None if metres is None else 1000 * metres


def ms(values, digits=0):
    values = [v for v in values if v is not None and not (isinstance(v, float) and math.isnan(v))]
    if not values:
        return "–"
    m = st.mean(values)
    s = st.stdev(values) if len(values) > 1 else 0.0
    return f"{m:.{digits}f} ± {s:.{digits}f}"


def num(x):
    """A figure of summary.json or iterations.csv, or None where the run has none (an open target
    mesh, or a run recorded by a version without that figure)."""
    return None if x is None or x == "" else float(x)


def mean_sd(values):
    values = [v for v in values if v is not None]
    if not values:
        return "", ""
    return st.mean(values), st.stdev(values) if len(values) > 1 else 0


def per_step(exp):
    """step -> list over seeds of the step's row, with `inside_before`: the unknown cells inside
    the object before the step's view (the previous row's count after its view)."""
    steps = defaultdict(list)
    for run_id, _, _ in runs(exp):
        inside = num(summary(exp, run_id).get("object_interior_cells"))
        for row in iterations(exp, run_id):
            row["inside_before"] = inside
            inside = num(row.get("unknown_inside_object"))
            steps[int(row["iteration"])].append(row)
    return steps


md = ["# Reproduction of Welle (2017), chapter 5\n",
      "Mean ± standard deviation over seeds (the seed drives the simulated positioning and depth noise). "
      "`unknown` is the number of never-observed cells in the target box before the step's view; "
      "`inside` how many of them lie inside the solid object, where no ray ends.\n"]
cols = ["unknown_before", "inside_before", "views_evaluated", "A", "B", "C", "D", "E", "max_score"]

for exp, title, thesis in (("validation_exhaustive", "Table 5.1 — exhaustive validation set (24 x 14³ views per step)", THESIS_51),
                           ("validation_hill_climb", "Table 5.2 — hill climbing (n = 24)", THESIS_52)):
    steps = per_step(exp)
    md.append(f"\n## {title}\n\n| # | seeds | unknown | inside | views | A | B | C | D | E | max score | thesis: unknown, views, A–E, max |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|---|")
    with open(out / f"{exp}_table.csv", "w") as f:
        w = csv.writer(f)
        w.writerow(["step", "seeds"] + [f"{c}_{s}" for c in cols for s in ("mean", "sd")])
        for k in sorted(steps):
            rows = steps[k]
            vals = {c: [num(r[c]) for r in rows] for c in cols}
            cells = [ms(vals[c], 1 if c == "max_score" else 0) for c in cols]
            t = thesis[k] if k < len(thesis) else None
            md.append(f"| {k} | {len(rows)} | " + " | ".join(cells) + " | " +
                      (", ".join(str(x) for x in t) if t else "") + " |")
            w.writerow([k, len(rows)] + [x for c in cols for x in mean_sd(vals[c])])

# Fig. 6.1: exhaustive vs hill climbing per view.
fig, axes = plt.subplots(1, 2, figsize=(11, 4))
for exp, label in (("validation_exhaustive", "exhaustive (65,856 views/step)"), ("validation_hill_climb", "hill climbing")):
    steps = per_step(exp)
    ks = sorted(steps)
    for ax, c in zip(axes, ("unknown_before", "max_score")):
        m = [st.mean(float(r[c]) for r in steps[k]) for k in ks]
        s = [st.stdev(float(r[c]) for r in steps[k]) if len(steps[k]) > 1 else 0 for k in ks]
        ax.errorbar(ks, m, yerr=s, marker="o", capsize=3, label=label)
for ax, t in zip(axes, ("unknown cells in the target", "maximum score")):
    ax.set_xlabel("view #")
    ax.set_ylabel(t)
    ax.grid(alpha=0.3)
    ax.legend()
fig.suptitle("Exhaustive search vs hill climbing (cf. thesis Fig. 6.1)")
fig.tight_layout()
fig.savefig(out / "fig6_1_exhaustive_vs_hill_climb.png", dpi=110)
plt.close(fig)

# First-view comparison (the pattern that must reproduce).
ex0 = [float(r["max_score"]) for r in per_step("validation_exhaustive")[0]]
hc0 = [float(r["max_score"]) for r in per_step("validation_hill_climb")[0]]
exv = [float(r["views_evaluated"]) for r in per_step("validation_exhaustive")[0]]
hcv = [float(r["views_evaluated"]) for r in per_step("validation_hill_climb")[0]]
md.append(f"\nFirst view: hill climbing reaches {100 * st.mean(hc0) / st.mean(ex0):.1f} % of the exhaustive maximum "
          f"while evaluating {st.mean(exv) / st.mean(hcv):.0f}x fewer views (thesis: 100.3 %, 1098x).\n")

# Table 5.3 / Fig. 6.2: the number of initial views.
by_n = defaultdict(list)
inside_n = defaultdict(list)
curves = defaultdict(lambda: defaultdict(list))
for run_id, params, _ in runs("n_views"):
    n = int(params["initializer.n"])
    its = iterations("n_views", run_id)
    # The thesis' Table 5.3 is its row #4: the unknown cells before the 5th view.
    if len(its) >= 5:
        by_n[n].append(float(its[4]["unknown_before"]))
        inside_n[n].append(num(its[3].get("unknown_inside_object")))
    for r in its:
        curves[n][int(r["iteration"]) + 1].append(float(r["unknown_after"]))
md.append("\n## Table 5.3 — number of initial views n (hill climbing, unknown cells after 4 views, "
          "before the 5th: the thesis' row #4)\n\n"
          "| n | seeds | unknown after 4 views | of them inside the object | thesis |\n|---|---|---|---|---|")
for n in sorted(by_n, reverse=True):
    md.append(f"| {n} | {len(by_n[n])} | {ms(by_n[n])} | {ms(inside_n[n])} | {THESIS_53.get(n, '')} |")
fig, ax = plt.subplots(figsize=(7, 4.5))
for n in sorted(curves, reverse=True):
    ks = sorted(curves[n])
    ax.plot(ks, [st.mean(curves[n][k]) for k in ks], marker="o", label=f"n = {n}")
ax.set_xlabel("views flown")
ax.set_ylabel("unknown cells in the target")
ax.set_title("Number of initial views (cf. thesis Fig. 6.2)")
ax.grid(alpha=0.3)
ax.legend()
fig.tight_layout()
fig.savefig(out / "fig6_2_n_views.png", dpi=110)
plt.close(fig)

# Tables 5.4-5.5: the cage, under motion capture as the thesis flew it (appendix B), and under the
# GPS-like model as an extra condition; each with the clouds registered to the known cage (the
# modeller's default, environment_anchor) and to each other only.
cage = defaultdict(list)
for run_id, params, _ in runs("cage"):
    anchored = str(params.get("modeler.environment_anchor", True)).lower() != "false"
    key = (params.get("variant", "?"), params.get("executor.positioning", "gps"), anchored)
    cage[key].append(summary("cage", run_id))
for positioning, anchored, title in (
        ("mocap", True, "motion-capture positioning (1 mm, 0.1°), as the thesis flew; registered to the known cage"),
        ("gps", True, "GPS-like positioning (3 cm, 1°), beyond the thesis; registered to the known cage"),
        ("mocap", False, "motion-capture positioning; clouds registered to each other only"),
        ("gps", False, "GPS-like positioning; clouds registered to each other only")):
    if not any(k[1:] == (positioning, anchored) for k in cage):
        continue
    md.append(f"\n## Tables 5.4–5.5 — the cage (n = 12, 3 main clouds, {title})\n\n"
              "| object | seeds | help clouds | main clouds | flight time (s) | F-score 5 mm (main clouds) | "
              "lenient coverage | Chamfer (mm) | model F-score 5 mm | pose error prior → registered (mm) | "
              "(deg) | points' error prior → registered (mm) | Chamfer ≤ 15 mm | thesis: help clouds, flight time |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    goal_objects = 0
    for obj in ("cereal", "extinguisher", "head", "dinos", "router"):
        ss = cage.get((obj, positioning, anchored), [])
        if not ss:
            continue
        prior = [1000 * s["pose_error"]["prior_m"] for s in ss]
        refined = [1000 * s["pose_error"]["refined_m"] for s in ss]
        prior_deg = [s["pose_error"]["prior_deg"] for s in ss]
        refined_deg = [s["pose_error"]["refined_deg"] for s in ss]
        points = [millimetres(s["pose_error"].get("prior_points_m")) for s in ss]
        points_refined = [millimetres(s["pose_error"].get("refined_points_m")) for s in ss]
        ok = sum(1 for s in ss if s["model"]["chamfer_m"] <= 0.015)
        goal_objects += ok >= 4
        md.append(f"| {obj} | {len(ss)} | {ms([s['help_clouds'] for s in ss], 1)} | "
                  f"{ms([s['main_clouds'] for s in ss], 1)} | {ms([s['flight_time_s'] for s in ss])} | "
                  f"{ms([100 * s['views']['fscore_5mm'] for s in ss], 1)} % | "
                  f"{ms([100 * s['lenient_coverage'] for s in ss], 1)} % | "
                  f"{ms([1000 * s['model']['chamfer_m'] for s in ss], 1)} | "
                  f"{ms([100 * s['model']['fscore_5mm'] for s in ss], 1)} % | {ms(prior, 1)} → {ms(refined, 1)} | "
                  f"{ms(prior_deg, 2)} → {ms(refined_deg, 2)} | {ms(points, 1)} → {ms(points_refined, 1)} | "
                  f"{ok}/{len(ss)} | "
                  f"{THESIS_54[obj][0]}, {THESIS_54[obj][1]} s |")
    md.append(f"\nObjects with a model Chamfer ≤ 15 mm in at least 4 of 5 seeds: {goal_objects} of 5 "
              "(thesis: 3 of 5 objects registered with SIFT).\n")

# Ablation beyond the thesis.
abl = defaultdict(lambda: defaultdict(list))
final = defaultdict(list)
for run_id, params, _ in runs("ablation"):
    v = params.get("variant", "?")
    s = summary("ablation", run_id)
    final[v].append(s)
    for r in iterations("ablation", run_id):
        abl[v][int(r["iteration"]) + 1].append((float(r["unknown_after"]), float(r["recall_5mm"])))
md.append("\n## Ablation beyond the thesis (validation scene, 5 views)\n\n"
          "| variant | seeds | unknown after 5 views | F-score 5 mm (main clouds) | recall 5 mm | lenient coverage | "
          "Chamfer (mm) | views evaluated | path (m) |\n"
          "|---|---|---|---|---|---|---|---|---|")
for v in sorted(final):
    ss = final[v]
    md.append(f"| {v} | {len(ss)} | {ms([s['unknown_cells_final'] for s in ss])} | "
              f"{ms([100 * s['views']['fscore_5mm'] for s in ss], 1)} % | "
              f"{ms([100 * s['views']['recall_5mm'] for s in ss], 1)} % | "
              f"{ms([100 * s['lenient_coverage'] for s in ss], 1)} % | {ms([1000 * s['model']['chamfer_m'] for s in ss], 1)} | "
              f"{ms([s['views_evaluated'] for s in ss])} | {ms([s['path_length_m'] for s in ss], 2)} |")
fig, axes = plt.subplots(1, 2, figsize=(11, 4))
for v in sorted(abl):
    ks = sorted(abl[v])
    axes[0].plot(ks, [st.mean(x[0] for x in abl[v][k]) for k in ks], marker="o", label=v)
    axes[1].plot(ks, [st.mean(x[1] for x in abl[v][k]) for k in ks], marker="o", label=v)
axes[0].set_ylabel("unknown cells in the target")
axes[1].set_ylabel("surface recall at 5 mm (main clouds)")
for ax in axes:
    ax.set_xlabel("views flown")
    ax.grid(alpha=0.3)
axes[1].legend(fontsize=7)
fig.tight_layout()
fig.savefig(out / "ablation_curves.png", dpi=110)
plt.close(fig)

# Figs. 5.2-5.7: the evaluated views of one exhaustive step, coloured by bucket.
views = out / "views_exhaustive" / "views.csv"
if views.exists():
    pts = defaultdict(list)
    rows = list(csv.DictReader(open(views)))
    mx = max(float(r["score"]) for r in rows)
    for r in rows:
        if r["kind"] == "rejected":
            continue
        s = float(r["score"])
        b = "A" if s <= 0 else "B" if s <= 0.5 * mx else "C" if s <= 0.75 * mx else "D" if s <= 0.9 * mx else "E"
        pts[b].append((float(r["x"]), float(r["y"]), float(r["z"])))
    fig = plt.figure(figsize=(8, 7))
    ax = fig.add_subplot(projection="3d")
    colours = {"A": "#cccccc", "B": "#9ecae1", "C": "#fdae6b", "D": "#e6550d", "E": "#a50f15"}
    for b in "ABCDE":
        p = pts.get(b, [])[:: (20 if b in "AB" else 1)]
        if p:
            ax.scatter(*zip(*p), s=2 if b in "AB" else 6, c=colours[b], label=f"{b} ({len(pts[b])})", depthshade=False)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title("First step of the validation set, views by score bucket (cf. thesis Figs. 5.2-5.7)")
    ax.legend(markerscale=3, fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "fig5_views_by_bucket.png", dpi=110)
    plt.close(fig)

(out / "tables.md").write_text("\n".join(md) + "\n")
print(f"tables and figures written to {out}")
