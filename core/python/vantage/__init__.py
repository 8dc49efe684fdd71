"""Vantage from Python: configs, missions, sweeps, maps and plugins (docs/python.md).

    import vantage
    cfg = vantage.load_config("configs/thesis.yaml", set={"scorer.sigma": 0.2}, seed=3)
    run = vantage.run(cfg, out="results/py")          # a mission, as `vantage run`
    run.views["score"], run.iterations["unknown_after"]  # numpy arrays, one per column
    prob, origin = run.map()                           # the final map over the target box
    scores = vantage.Scorer(cfg, scorer="entropy").score(run.views.array())

Errors are vantage.ConfigError (a bad config or value: file:line:col, the key, what was
expected), vantage.PluginError, vantage.IoError, all vantage.Error.
"""
import csv
import json
import os
import sqlite3
import tempfile

import numpy as np

from ._core import (  # noqa: F401  (the public API)
    CollisionChecker,
    Config,
    ConfigError,
    Error,
    IoError,
    Map,
    Optimizer,
    PathPlanner,
    PluginError,
    Scorer,
    __version__,
    check,
    geometry,
    git_describe,
    set_log_level,
    initial_views,
    load_config,
    parse_config,
    plugins,
    report,
    view,
)
from . import _core

__all__ = [
    "CollisionChecker", "Config", "ConfigError", "Error", "IoError", "Map", "Optimizer", "PathPlanner",
    "PluginError", "Run", "Scorer", "Table",
    "check", "geometry", "initial_views", "load_config", "parse_config", "plugins", "read_run",
    "read_sweep", "report", "run", "set_log_level", "sweep", "view",
]

# The columns of views.csv a view is made of, in the order Scorer.score takes them.
VIEW_COLUMNS = ("x", "y", "z", "yaw", "tilt")


class Table(dict):
    """A CSV file or SQL table as {column: numpy array}: numbers as float64 (NaN where empty),
    text as str arrays. `table.array(cols)` stacks numeric columns into an (N, k) array."""

    def __init__(self, columns, rows):
        super().__init__()
        self.columns = list(columns)
        for i, name in enumerate(self.columns):
            cells = [r[i] for r in rows]
            self[name] = _column(cells)

    @property
    def rows(self):
        """The number of rows (len(table) is the number of columns, as for any dict)."""
        return len(next(iter(self.values()))) if dict.__len__(self) else 0

    def __repr__(self):
        return f"<vantage.Table {self.rows} rows: {', '.join(self.columns)}>"

    def array(self, columns=VIEW_COLUMNS):
        """The named numeric columns side by side, shape (rows, len(columns)); by default the
        views (x, y, z, yaw, tilt) that Scorer.score takes."""
        missing = [c for c in columns if c not in self]
        if missing:
            raise KeyError(f"no column {missing[0]!r}; the table has {', '.join(self.columns)}")
        return np.column_stack([np.asarray(self[c], dtype=float) for c in columns]) if self.rows else \
            np.zeros((0, len(columns)))

    def where(self, mask):
        """The rows where `mask` (a boolean array) holds, as a new Table."""
        t = Table([], [])
        t.columns = list(self.columns)
        for c in self.columns:
            t[c] = self[c][mask]
        return t


def _column(cells):
    try:
        return np.array([float(c) if c not in ("", None) else np.nan for c in cells], dtype=float)
    except (TypeError, ValueError):
        return np.array(["" if c is None else str(c) for c in cells], dtype=str)


def _read_json(path):
    with open(path) as f:
        return json.load(f)


def _read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise IoError(f"{path}: empty file, expected a header line")
    header = rows[0]
    while header and header[-1] == "":  # a trailing comma in the header
        header = header[:-1]
    return Table(header, [r[: len(header)] for r in rows[1:]])


class Run:
    """The files of one run folder (`vantage run --out`), read when first asked for."""

    def __init__(self, path):
        self.path = os.fspath(path)
        if not os.path.isfile(os.path.join(self.path, "summary.json")):
            raise IoError(f"'{self.path}' is not a run folder: it has no summary.json "
                          "(vantage run --out writes one)")
        self._cache = {}

    def _file(self, name):
        return os.path.join(self.path, name)

    def _once(self, key, make):
        if key not in self._cache:
            self._cache[key] = make()
        return self._cache[key]

    @property
    def summary(self):
        """summary.json as a dict (status, metrics, per-iteration records, stage times)."""
        return self._once("summary", lambda: _read_json(self._file("summary.json")))

    @property
    def status(self):
        return self.summary["status"]

    @property
    def views(self):
        """views.csv: every evaluated view (iteration, x, y, z, yaw, tilt, score, kind, seed_index)."""
        return self._once("views", lambda: _read_csv(self._file("views.csv")))

    @property
    def iterations(self):
        """iterations.csv: one row per next-best-view step."""
        return self._once("iterations", lambda: _read_csv(self._file("iterations.csv")))

    @property
    def config(self):
        """The resolved config this run was made with (config.resolved.yaml), as a vantage.Config."""
        return self._once("config", lambda: load_config(self._file("config.resolved.yaml")))

    def map(self, region="target"):
        """The final map (map_final.bt) as a dense float32 array a[ix, iy, iz] (NaN = never
        observed) and its origin: over the target box (region="target"), the workspace
        ("workspace") or a box ((lo, hi) corners)."""
        if isinstance(region, str):
            boxes = geometry(self.config)
            key = {"target": "target_box", "workspace": "workspace"}.get(region)
            if key is None:
                raise ValueError(f"region={region!r}: expected 'target', 'workspace' or two corners")
            region = boxes[key]
        return Map.read(self._file("map_final.bt")).dense(*region)

    def __repr__(self):
        return f"<vantage.Run {self.path!r} {self.status}>"


def read_run(path):
    """The run folder at `path` (what `vantage run --out path` wrote)."""
    return Run(path)


def run(config, out=None, overwrite=False, set=None, seed=None):
    """Runs one mission, as `vantage run`: `config` is a vantage.Config or a path (then `set` and
    `seed` apply as --set and --seed). Writes into `out` (new or empty; a previous run there is
    refused unless overwrite=True), or a new temporary folder. Returns the vantage.Run. Ctrl-C
    stops the mission at its next safe point, with what it collected written. A configuration or
    plugin error raises (summary.json in `out` records it)."""
    if not isinstance(config, Config):
        config = load_config(os.fspath(config), set=set, seed=seed)
    elif set is not None or seed is not None:
        raise ValueError("set= and seed= apply when the config is a path; "
                         "pass them to load_config for a loaded Config")
    out = tempfile.mkdtemp(prefix=f"vantage-{config.name}-") if out is None else os.fspath(out)
    _core._run_mission(config, out, overwrite)
    return Run(out)


def sweep(file, out, jobs=0, retry_failed=False, rerun_changed=False, quiet=True):
    """Runs a sweep file, as `vantage sweep FILE --out OUT` (resumable: runs already in OUT's
    database are skipped). Returns {total, skipped, succeeded, failed, interrupted, database};
    read the results with read_sweep(out). Raises KeyboardInterrupt when stopped by Ctrl-C (runs
    in flight are lost, finished ones kept)."""
    r = _core._sweep(os.fspath(file), os.fspath(out), jobs, retry_failed, rerun_changed, quiet)
    if r["interrupted"]:
        raise KeyboardInterrupt(f"sweep interrupted: {r['succeeded'] + r['failed']} run(s) recorded in "
                                f"{r['database']}")
    return r


def read_sweep(out):
    """A sweep folder's database as {"runs": Table, "iterations": Table}: one row per run (its id,
    variant, seed, swept values and summary fields) and per run and step."""
    db = os.path.join(os.fspath(out), "results.sqlite")
    if not os.path.isfile(db):
        raise IoError(f"'{out}' holds no results.sqlite: is it a sweep folder (vantage sweep --out)?")
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    try:
        tables = {}
        for name in ("runs", "iterations"):
            cur = con.execute(f"SELECT * FROM {name}")
            tables[name] = Table([d[0] for d in cur.description], cur.fetchall())
        return tables
    finally:
        con.close()
