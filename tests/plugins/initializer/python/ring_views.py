"""Initializers in Python for the python initializer's tests: views(world) -> an (N, 5) array."""
import numpy as np

N, RADIUS = 8, 1.0


def views(world):
    """N views on a level circle of RADIUS around the target centre, at its height, facing it."""
    c = np.asarray(world["target_center"])
    a = 2 * np.pi * np.arange(N) / N
    yaw = np.arctan2(-np.sin(a), -np.cos(a))
    return np.column_stack([c[0] + RADIUS * np.cos(a), c[1] + RADIUS * np.sin(a), np.full(N, c[2]), yaw, np.zeros(N)])


def echo(world):
    """One view that carries what the plugin handed over: the start's x, y, z, the UAV radius and
    the seed modulo 1000 (a view is five numbers)."""
    s = world["start"]
    return np.array([[s[0], s[1], s[2], world["uav_radius_m"], world["seed"] % 1000]])


def random_ring(world):
    """The seed drives the draw: N views at random azimuths."""
    rng = np.random.default_rng(world["seed"])
    c = np.asarray(world["target_center"])
    a = rng.uniform(-np.pi, np.pi, N)
    return np.column_stack([c[0] + np.cos(a), c[1] + np.sin(a), np.full(N, c[2]), a + np.pi, np.zeros(N)])


def wrong_shape(world):
    return np.zeros((3, 4))


def not_finite(world):
    return np.array([[0.0, 0.0, np.nan, 0.0, 0.0]])


def raises(world):
    raise RuntimeError("no views for a target at %s" % (world["target_center"],))
