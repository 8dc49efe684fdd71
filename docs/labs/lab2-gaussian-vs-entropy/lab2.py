#!/usr/bin/env python3
"""Lab 2 in Python: the same experiment, measured with `import vantage` instead of by hand.

Runs the sweep (lab2_sweep.yaml: gaussian and entropy, 3 seeds), writes its report and viewer
pages, reads the runs as numpy arrays, and writes answers.yaml. Fill in the TODOs, then
    python3 lab2.py                  (PYTHONPATH as in Vantage's docs/python.md)
    vantage lab check 2 --dir .
The sweep is resumable: running the script again skips the runs it already made.
"""
import json

import numpy as np
import vantage

vantage.set_log_level("warn")
print(vantage.sweep("lab2_sweep.yaml", "results/lab2"))
vantage.report("results/lab2", html=True)  # results/lab2/report/report.html: open it
runs = vantage.read_sweep("results/lab2")["runs"]  # one row per run: ax_scorer_type, seed, summary fields


def mean_unknown(scorer):
    """The mean over the seeds of the unknown target cells after the last view."""
    rows = runs.where(runs["ax_scorer_type"] == scorer)
    # TODO: the mean of rows["unknown_cells_final"] (a numpy array, one number per seed).
    return None


def chosen_views(scorer, seed):
    """The (x, y, z) the run chose at each iteration, an (iterations, 3) array."""
    rid = runs.where((runs["ax_scorer_type"] == scorer) & (runs["seed"] == seed))["run_id"][0]
    it = vantage.read_run(f"results/lab2/runs/{rid}").iterations
    return it.array(("x", "y", "z"))


gaussian, entropy = mean_unknown("gaussian"), mean_unknown("entropy")
g, e = chosen_views("gaussian", 1), chosen_views("entropy", 1)
# TODO: the first iteration (counting from 0) at which the chosen views g and e lie more than
# 1 mm apart ("none" if they never do). np.linalg.norm(g - e, axis=1): one distance per iteration.
first_differing_view = None
# TODO: your explanations, a few sentences each (Eq. 1 and 2 of the page).
why_same_first_view = None
why_different_later = None


def yaml_value(v):
    if v is None:
        return "~"
    if isinstance(v, str) and v != "none":
        return json.dumps(v)  # a JSON string is YAML, whatever it holds
    return repr(float(v)) if isinstance(v, (float, np.floating)) else str(v)


fewer = None if gaussian is None or entropy is None else ("gaussian" if gaussian < entropy else "entropy")
with open("answers.yaml", "w") as f:
    f.write(f"gaussian:\n  unknown_cells_final: {yaml_value(gaussian)}\n"
            f"entropy:\n  unknown_cells_final: {yaml_value(entropy)}\n"
            f"fewer_unknown: {yaml_value(fewer)}\n"
            f"first_differing_view: {yaml_value(first_differing_view)}\n"
            f"why_same_first_view: {yaml_value(why_same_first_view)}\n"
            f"why_different_later: {yaml_value(why_different_later)}\n")
print("answers.yaml written; now: vantage lab check 2 --dir .")
