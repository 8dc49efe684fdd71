#!/usr/bin/env python3
"""Lab 2, the instructors' solution: reads the student's sweep (results/lab2) the way a teaching
assistant would, independently of the checker's C++, and writes answers.yaml.
    answer.py LAB_FOLDER"""
import csv
import json
import pathlib
import sys

lab = pathlib.Path(sys.argv[1])
runs = {}
for summary in (lab / "results" / "lab2" / "runs").glob("*/summary.json"):
    s = json.loads(summary.read_text())
    with open(summary.parent / "iterations.csv") as f:
        views = [(float(r["x"]), float(r["y"]), float(r["z"])) for r in csv.DictReader(f)]
    runs[(s["plugins"]["scorer"], s["seed"])] = (s["unknown_cells_final"], views)

mean = {k: sum(runs[(k, seed)][0] for seed in (1, 2, 3)) / 3 for k in ("gaussian", "entropy")}
g, e = runs[("gaussian", 1)][1], runs[("entropy", 1)][1]
differ = next((i for i, (a, b) in enumerate(zip(g, e)) if max(abs(p - q) for p, q in zip(a, b)) > 1e-3), "none")
(lab / "answers.yaml").write_text(f"""gaussian:
  unknown_cells_final: {mean['gaussian']}
entropy:
  unknown_cells_final: {mean['entropy']}
fewer_unknown: {'gaussian' if mean['gaussian'] < mean['entropy'] else 'entropy'}
first_differing_view: {differ}
why_same_first_view: >-
  Before the first view every target cell is unknown (P = 0.5), so both gains count the same cells
  with the same weight (g(0.5) for the Gaussian, 1 bit of entropy) and rank every view alike.
why_different_later: >-
  After a view, cells seen free once hold P = 0.4 and surface cells 0.7 or more: the Gaussian gives
  them 61 % and at most 14 % of an unknown cell's weight, entropy 97 % and 88 %, so the two rank
  the same candidate views differently once the map holds observed cells.
""")
print(f"answers written: gaussian {mean['gaussian']:.1f}, entropy {mean['entropy']:.1f}, first differing view {differ}")
