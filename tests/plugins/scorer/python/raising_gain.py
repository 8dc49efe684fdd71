"""A gain that fails once the map holds an observed cell: the first view is planned, the second
one's scoring raises (the python scorer's test of a mission that must stop cleanly)."""
import numpy as np


def check_map(p):
    if (p != 0.5).any():
        raise ValueError("this gain only knows unknown cells, got %d observed ones" % int((p != 0.5).sum()))


def score(p, view, ray, n_views):
    check_map(p)
    return np.bincount(view, minlength=n_views).astype(np.float64)
