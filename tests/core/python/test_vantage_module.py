"""`import vantage` (core/python): configs, missions, sweeps, maps and plugins from Python.

Run by ctest with Debian's python3 and PYTHONPATH=build/python (python.VantageModule); the values
compared are the CLI's own files and hand-built maps.
"""
import json
import os
import shutil
import signal
import tempfile
import threading
import unittest

import numpy as np

import vantage

SRC = os.environ["VANTAGE_SOURCE_DIR"]
THESIS = os.path.join(SRC, "configs", "thesis.yaml")
GAINS = os.path.join(SRC, "tests", "plugins", "scorer", "python")
QUICK = {"termination.max_views": 2, "output.save_clouds": False, "modeler.use_help_clouds": False}

vantage.set_log_level("warn")


class Workdir(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="vantage-py-")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)


class Configs(Workdir):
    def test_overrides_and_seed_are_applied_and_resolved(self):
        cfg = vantage.load_config(THESIS, set={"scorer.sigma": 0.2, "initializer.n": 12}, seed=3)
        self.assertEqual(cfg.seed, 3)
        self.assertEqual(cfg.name, "thesis")
        self.assertEqual(cfg.plugin("scorer"), "gaussian")
        self.assertIn("sigma: 0.2", cfg.resolved_yaml())
        self.assertEqual(vantage.initial_views(cfg).shape, (12, 5))
        self.assertEqual(cfg.where("scorer.sigma"), "--set scorer.sigma")

    def test_a_bad_value_names_the_key_the_value_and_the_range(self):
        with self.assertRaises(vantage.ConfigError) as e:
            vantage.load_config(THESIS, set={"scorer.sigma": -1})
        self.assertIn("scorer.sigma = -1", str(e.exception))
        self.assertIn("[0.0001, 10]", str(e.exception))
        self.assertIsInstance(e.exception, vantage.Error)

    def test_yaml_text_errors_carry_the_line(self):
        with self.assertRaises(vantage.ConfigError) as e:
            vantage.parse_config("name: x\nscorer:\n  type: gausian\n", source="inline.yaml")
        self.assertIn("inline.yaml:3", str(e.exception))
        self.assertIn("gausian", str(e.exception))

    def test_check_loads_the_scene_and_names_a_missing_mesh(self):
        cfg = vantage.load_config(THESIS, set={"scene.object_mesh": "/nonexistent/bunny.ply"})
        with self.assertRaises(vantage.Error) as e:
            vantage.check(cfg)
        self.assertIn("mesh file '/nonexistent/bunny.ply' does not exist", str(e.exception))

    def test_plugins_list_every_role_with_parameters(self):
        all_plugins = vantage.plugins()
        roles = {p["role"] for p in all_plugins}
        self.assertEqual(roles, {"initializer", "scorer", "optimizer", "path_planner", "collision_checker",
                                 "executor", "modeler"})
        gaussian = next(p for p in vantage.plugins("scorer") if p["name"] == "gaussian")
        sigma = next(p for p in gaussian["params"] if p["name"] == "sigma")
        self.assertEqual((sigma["default"], sigma["min"], sigma["max"]), ("0.1", 0.0001, 10.0))


class Maps(Workdir):
    def test_cells_set_by_hand_read_back_clamped_and_unknown_is_nan(self):
        m = vantage.Map(0.1)
        pts = np.array([[0.05, 0.05, 0.05], [0.15, 0.05, 0.05], [0.25, 0.05, 0.05]])
        m.set_cells(pts, np.array([0.9, 0.3, 0.99]))
        occ = m.occupancy(np.vstack([pts, [[0.35, 0.05, 0.05]]]))
        # OctoMap stores log-odds as float: 0.9 and 0.3 to 1e-6; 0.99 is clamped to 0.971.
        np.testing.assert_allclose(occ[:3], [0.9, 0.3, 0.971], atol=1e-6)
        self.assertTrue(np.isnan(occ[3]))
        dense, origin = m.dense([0.0, 0.0, 0.0], [0.4, 0.1, 0.1])
        self.assertEqual(dense.shape, (4, 1, 1))
        np.testing.assert_allclose(origin, [0, 0, 0], atol=1e-12)
        np.testing.assert_allclose(dense[:3, 0, 0], [0.9, 0.3, 0.971], atol=1e-6)
        self.assertTrue(np.isnan(dense[3, 0, 0]))
        path = os.path.join(self.dir, "m.bt")
        m.write(path)
        # .bt is OctoMap's maximum-likelihood format: occupied cells read back at the upper clamp,
        # free ones at the lower.
        np.testing.assert_allclose(vantage.Map.read(path).occupancy(pts), [0.971, 0.1192, 0.971], atol=1e-6)

    def test_a_missing_map_file_is_an_io_error_with_its_path(self):
        with self.assertRaises(vantage.IoError) as e:
            vantage.Map.read(os.path.join(self.dir, "none.bt"))
        self.assertIn("none.bt", str(e.exception))

    def test_a_cloud_clears_the_cells_its_rays_cross(self):
        m = vantage.Map(0.1)
        m.insert_cloud(np.array([[1.05, 0.05, 0.05]]), [0.05, 0.05, 0.05])
        occ = m.occupancy(np.array([[0.55, 0.05, 0.05], [1.05, 0.05, 0.05]]))
        # One miss and one hit from 0.5: OctoMap's default sensor model, P(miss) 0.4, P(hit) 0.7.
        np.testing.assert_allclose(occ, [0.4, 0.7], atol=1e-6)


class Scoring(Workdir):
    def test_the_config_scorer_gives_the_missions_first_scores(self):
        cfg = vantage.load_config(THESIS, set=QUICK)
        run = vantage.run(cfg, out=os.path.join(self.dir, "run"))
        first = run.views.where((run.views["iteration"] == 0) & (run.views["kind"] == "initial"))
        views = vantage.initial_views(cfg)
        np.testing.assert_allclose(views, first.array(), rtol=0, atol=1e-8)  # views.csv has 9 digits
        np.testing.assert_allclose(vantage.Scorer(cfg).score(views), first["score"], rtol=1e-8)

    def test_a_numpy_gain_equals_the_cxx_gaussian(self):
        cfg = vantage.load_config(THESIS)
        views = vantage.initial_views(cfg)
        cxx = vantage.Scorer(cfg, scorer="gaussian").score(views)
        py = vantage.Scorer(cfg, scorer={"type": "python", "module": "numpy_gaussian", "function": "score",
                                         "path": GAINS}).score(views)
        self.assertGreater(cxx.min(), 0)
        np.testing.assert_allclose(py, cxx, rtol=1e-9)

    def test_scores_on_a_run_map_fall_where_the_run_looked(self):
        cfg = vantage.load_config(THESIS, set=QUICK)
        run = vantage.run(cfg, out=os.path.join(self.dir, "run"))
        views = vantage.initial_views(cfg)
        before = vantage.Scorer(cfg).score(views)
        after = vantage.Scorer(cfg, map=vantage.Map.read(os.path.join(run.path, "map_final.bt"))).score(views)
        self.assertTrue(np.all(after < before))

    def test_views_of_the_wrong_shape_are_refused(self):
        cfg = vantage.load_config(THESIS)
        with self.assertRaises(vantage.ConfigError) as e:
            vantage.Scorer(cfg).score(np.zeros((3, 4)))
        self.assertIn("(N, 5)", str(e.exception))
        with self.assertRaises(vantage.PluginError) as e:
            vantage.Scorer(cfg, scorer="gausian")
        self.assertIn("unknown scorer 'gausian'; available: area_factor", str(e.exception))


class Roles(Workdir):
    def test_the_optimizer_reproduces_the_missions_first_step(self):
        cfg = vantage.load_config(THESIS, set=QUICK)
        it = vantage.run(cfg, out=os.path.join(self.dir, "run")).iterations
        views = vantage.initial_views(cfg)
        r = vantage.Optimizer(cfg).optimize(views, vantage.Scorer(cfg).score(views))
        self.assertEqual(r["status"], "success")
        np.testing.assert_allclose(r["best_score"], it["chosen_score"][0], rtol=1e-8)
        np.testing.assert_allclose(r["best"][:3], [it["x"][0], it["y"][0], it["z"][0]], atol=1e-8)
        self.assertEqual(r["seed_index"], it["seed_index"][0])
        self.assertEqual(len(views) + r["evaluations"], it["views_evaluated"][0])
        self.assertEqual(len(r["evaluated_scores"]), len(r["evaluated"]))

    def test_the_checker_refuses_an_occupied_cell_and_the_segments_through_it(self):
        cfg = vantage.load_config(THESIS)
        m = vantage.Map(0.025)
        m.set_cells(np.array([[0.5125, 0.5125, 1.0125]]), np.array([0.97]))
        cc = vantage.CollisionChecker(cfg, map=m)
        self.assertEqual(list(cc.is_free(np.array([[0.51, 0.51, 1.01], [2.0, 2.0, 1.0]]))), [False, True])
        a = np.array([[0.0, 0.51, 1.01], [0.0, 2.0, 1.0]])
        b = np.array([[1.0, 0.51, 1.01], [1.0, 2.0, 1.0]])
        self.assertEqual(list(cc.segment_free(a, b)), [False, True])

    def test_a_planned_path_ends_at_the_goal_on_free_legs(self):
        cfg = vantage.load_config(THESIS)
        start = vantage.geometry(cfg)["start"][0]
        goal = vantage.initial_views(cfg)[0]
        r = vantage.PathPlanner(cfg).plan(start, goal)
        self.assertEqual(r["status"], "success", r["message"])
        np.testing.assert_allclose(r["waypoints"][-1], goal, atol=1e-9)
        self.assertGreaterEqual(r["length_m"], np.linalg.norm(goal[:3] - start[:3]) - 1e-9)
        legs = np.vstack([start[:3], r["waypoints"][:, :3]])
        self.assertTrue(vantage.CollisionChecker(cfg).segment_free(legs[:-1], legs[1:]).all())


class Missions(Workdir):
    def test_a_run_reads_back_as_arrays_equal_to_its_files(self):
        run = vantage.run(THESIS, out=os.path.join(self.dir, "run"), set=QUICK, seed=2)
        self.assertEqual(run.status, "success")
        self.assertEqual(run.summary["seed"], 2)
        it = run.iterations
        self.assertEqual(it.rows, 2)
        self.assertEqual(it["unknown_after"][-1], run.summary["unknown_cells_final"])
        self.assertEqual(run.views.rows, int(it["views_evaluated"].sum()))
        self.assertEqual(run.config.seed, 2)
        # The final map over the target box: its never-observed cells whose centre lies in the box
        # are the summary's unknown cells.
        dense, origin = run.map()
        lo, hi = vantage.geometry(run.config)["target_box"]
        res = vantage.Map.read(os.path.join(run.path, "map_final.bt")).resolution
        centres = [origin[a] + res * (np.arange(dense.shape[a]) + 0.5) for a in range(3)]
        inside = [(c >= lo[a]) & (c <= hi[a]) for a, c in enumerate(centres)]
        box = dense[np.ix_(*inside)]
        self.assertEqual(int(np.isnan(box).sum()), run.summary["unknown_cells_final"])
        self.assertEqual(box.size, run.summary["target_cells"])

    def test_a_folder_holding_a_run_is_refused_unless_overwrite(self):
        out = os.path.join(self.dir, "run")
        vantage.run(THESIS, out=out, set=QUICK)
        with self.assertRaises(vantage.Error) as e:
            vantage.run(THESIS, out=out, set=QUICK)
        self.assertIn(out, str(e.exception))
        self.assertEqual(vantage.run(THESIS, out=out, set=QUICK, overwrite=True).status, "success")

    def test_a_python_gain_that_raises_fails_the_mission_with_its_traceback(self):
        out = os.path.join(self.dir, "run")
        scorer = json.dumps({"type": "python", "module": "raising_gain", "function": "score", "path": GAINS})
        with self.assertRaises(vantage.Error) as e:
            vantage.run(THESIS, out=out, set=dict(QUICK, scorer=scorer))
        self.assertIn("Traceback (most recent call last)", str(e.exception))
        self.assertIn("ValueError: this gain only knows unknown cells", str(e.exception))
        run = vantage.read_run(out)
        self.assertEqual(run.status, "failed")
        self.assertEqual(run.iterations.rows, 1)  # the first view, planned before the gain raised

    def test_ctrl_c_stops_the_mission_at_a_safe_point_and_keeps_what_it_collected(self):
        out = os.path.join(self.dir, "run")
        cfg = vantage.load_config(THESIS, set={"termination.max_views": 20})
        done = threading.Event()

        def flew_a_view():
            try:
                with open(os.path.join(out, "log.txt")) as f:
                    return "view 0:" in f.read()
            except OSError:
                return False

        def interrupt():
            # SIGINT once the mission logged its first view; never after it returned.
            while not done.wait(0.05):
                if flew_a_view():
                    signal.raise_signal(signal.SIGINT)
                    return

        t = threading.Thread(target=interrupt)
        t.start()
        try:
            with self.assertRaises(KeyboardInterrupt):
                vantage.run(cfg, out=out)
        finally:
            done.set()
            t.join()
        run = vantage.read_run(out)
        self.assertEqual(run.status, "interrupted")
        self.assertGreaterEqual(run.iterations.rows, 1)
        self.assertLess(run.iterations.rows, 20)


class Sweeps(Workdir):
    def test_a_sweep_runs_each_variant_and_seed_and_reads_back(self):
        sweep = os.path.join(self.dir, "s.yaml")
        with open(sweep, "w") as f:
            f.write(f"name: py\nbase: {THESIS}\nseeds: [1, 2]\n"
                    "set: {termination.max_views: 1, output.save_clouds: false, output.save_map: false,"
                    " modeler.use_help_clouds: false}\n"
                    "axes:\n  scorer.type: [gaussian, unobserved_voxel]\n")
        out = os.path.join(self.dir, "out")
        r = vantage.sweep(sweep, out, jobs=2)
        self.assertEqual((r["total"], r["succeeded"], r["failed"]), (4, 4, 0))
        self.assertEqual(vantage.sweep(sweep, out)["skipped"], 4)  # resumable: nothing runs twice
        runs = vantage.read_sweep(out)["runs"]
        self.assertEqual(runs.rows, 4)
        self.assertEqual(sorted(set(runs["ax_scorer_type"])), ["gaussian", "unobserved_voxel"])
        for rid, final in zip(runs["run_id"], runs["unknown_cells_final"]):
            self.assertEqual(vantage.read_run(os.path.join(out, "runs", rid)).summary["unknown_cells_final"], final)
        # The report and the viewer, found beside the library (not beside python3).
        table = vantage.report(out, html=True, plots=False)
        self.assertIn("unobserved_voxel", table)
        self.assertTrue(os.path.getsize(os.path.join(out, "report", "report.html")) > 10000)
        page = vantage.view(os.path.join(out, "runs", runs["run_id"][0]))
        self.assertTrue(page.endswith("view.html") and os.path.getsize(page) > 10000)


if __name__ == "__main__":
    unittest.main(verbosity=2)
