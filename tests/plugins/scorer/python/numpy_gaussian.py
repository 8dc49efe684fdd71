"""The thesis' Gaussian gain (METHOD.md Eq. 4.4) in numpy, for the python scorer's test.

score(p, view, ray, n_views): p holds the occupancy of every target cell the rays reach (float32),
view and ray say whose; the result is one score per view.
"""
import numpy as np

MU, SIGMA, K = 0.5, 0.1, 1.0


def score(p, view, ray, n_views):
    d = p.astype(np.float64) - MU
    g = K / np.sqrt(2 * np.pi * SIGMA**2) * np.exp(-d * d / (2 * SIGMA**2))
    return np.bincount(view, weights=g, minlength=n_views)


def count_unknown(p, view, ray, n_views):
    return np.bincount(view, weights=(p == 0.5).astype(np.float64), minlength=n_views)


def wrong_length(p, view, ray, n_views):
    return np.zeros(n_views + 1)


def negative(p, view, ray, n_views):
    return -np.ones(n_views)
