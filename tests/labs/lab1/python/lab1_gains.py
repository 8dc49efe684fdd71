"""Lab 1 in Python, the instructors' solution (graded in CI by labs.Lab1PythonStarterFailsSolutionPasses)."""
import numpy as np


def unknown_count(p, view, ray, n_views):
    return np.bincount(view, weights=(p == 0.5).astype(np.float64), minlength=n_views)


def entropy(p, view, ray, n_views):
    q = np.clip(p.astype(np.float64), 1e-12, 1 - 1e-12)
    h = -(q * np.log2(q) + (1 - q) * np.log2(1 - q))
    return np.bincount(view, weights=h, minlength=n_views)
