"""Lab 1 in Python: your first scorer as two numpy functions, run by Vantage's `python` scorer.

Vantage casts the rays of every view (the thesis' rule: a ray stops at the first cell whose P is
above the occupied threshold T = 0.8, that cell included) and calls your function once per batch
of views with
    p        float32 (N,)  the occupancy probability of every target cell the rays reached;
                           exactly 0.5 where the map never observed the cell
    view     int32 (N,)    the view of the batch each cell was reached by (0 .. n_views - 1)
    ray      int32 (N,)    the ray of that view
    n_views  int           how many views the batch holds
and expects one score per view back: an array of n_views numbers >= 0. Loop over nothing: numpy
does it (np.bincount(view, weights=w, minlength=n_views) sums w per view).

Grade it, in this folder:      vantage lab check 1 --dir .
Fly it:                        vantage run lab1.yaml --out results/lab1
"""
import numpy as np


def unknown_count(p, view, ray, n_views):
    """Step 1: how many never-observed target cells (P exactly 0.5) the view's rays reach."""
    # TODO: a weight of 1 for each unknown cell and 0 for the others, summed per view.
    return np.zeros(n_views)


def entropy(p, view, ray, n_views):
    """Step 3: the summed Shannon entropy of the reached cells, in bits:
    H(p) = -p log2 p - (1 - p) log2 (1 - p)   (1 bit for an unknown cell)."""
    # TODO: compute in float64 (p comes as float32).
    return np.zeros(n_views)
