"""The Python module turnlab on the built tree (run by /usr/bin/python3 with PYTHONPATH set to
<build>/python, tests/CMakeLists.txt): parity with the command line, a Python planner through
a left turn, scenario errors, the step API, a C++ plug-in and a video from Python.

Usage: turnlab_test.py TURNLAB_BINARY PLUGIN_DIR
"""
import contextlib
import io
import json
import os
import re
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import turnlab

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from window import WindowPlanner  # noqa: E402

CLI, PLUGINS = os.path.abspath(sys.argv.pop(1)), os.path.abspath(sys.argv.pop(1))


def cli(*args):
    return subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)


def read(path):
    with open(path, "rb") as f:
        return f.read()


class TurnlabModule(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="turnlab_python_")
        self.dir = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()

    def test_gap_planner_run_matches_the_cli_byte_for_byte(self):
        a, b = os.path.join(self.dir, "cli"), os.path.join(self.dir, "py")
        p = cli("run", "embedded:default", "--planner", "gap", "--out", a)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        run = turnlab.run("embedded:default", planner="gap", out=b)
        for name in ("tracks.csv", "ego.csv", "drivers.csv", "scenario.yaml", "scene.json"):
            self.assertEqual(read(os.path.join(a, name)), read(os.path.join(b, name)), name)
        self.assertEqual(run.texts["tracks.csv"].encode(), read(os.path.join(a, "tracks.csv")))
        self.assertEqual(run.summary["planner"]["name"], "gap")
        self.assertEqual(len(run.tracks), run.texts["tracks.csv"].count("\n") - 1)
        self.assertIn("t", run.ego.dtype.names)

    def test_python_planner_drives_the_bullet_car_through_the_turn_and_scores_as_the_cli(self):
        out = os.path.join(self.dir, "window")
        run = turnlab.run("embedded:default", planner=WindowPlanner(), out=out)
        self.assertEqual(run.status, "completed", run.summary.get("message"))
        self.assertEqual(run.summary["planner"]["name"], "py-window")
        self.assertGreater(run.metrics["travel_time_s"], 0)
        self.assertTrue(np.all(np.diff(run.ego["t"]) > 0))
        self.assertIn("go", {p["decision"] for p in run.plans})
        table = run.plan_table
        self.assertEqual(len(table), len(run.plans))
        self.assertEqual(list(table["t"]), [p["t"] for p in run.plans])
        self.assertEqual(set(table["decision"]), {"go", "yield"})
        p = cli("score", out, "--json")
        self.assertEqual(p.returncode, 0, p.stderr)
        rescored = json.loads(p.stdout)
        self.assertEqual(turnlab.score(out), rescored)
        # as tests/app/score_cli_test.cpp: the files' precision bounds PET and jerk
        live = run.metrics
        for k in ("pet_vehicles", "severe_conflicts", "no_conflict", "crossed", "collision",
                  "pred_records", "pred_tp", "pred_fp", "pred_tn", "pred_fn", "travel_time_s"):
            self.assertEqual(rescored[k], live[k], k)
        self.assertAlmostEqual(rescored["pet_s"], live["pet_s"], delta=0.02)
        self.assertAlmostEqual(rescored["jerk_rms"], live["jerk_rms"], delta=2e-3)

    def test_study_plan_runs_sumo_as_the_peer_not_the_scenarios_planner(self):
        import json
        from turnlab import _turnlab
        text = "scenario: default\nplanners: [icmp, sumo]\nscenarios: 1\nset: {duration_s: 20}\n"
        plan = _turnlab.StudyPlan(text, "s.yaml", ".", False)
        icmp, sumo = (json.loads(plan.run(i, False)[0])["row"] for i in range(2))
        self.assertEqual(sumo["planner"], "sumo")
        self.assertNotEqual(icmp["planner_cycles"], "0")
        self.assertEqual(sumo["planner_cycles"], "0")  # SUMO's driver, no planning cycle

    def test_scenario_fields_are_set_by_dotted_path_with_the_file_checks(self):
        s = turnlab.Scenario("embedded:low_flow").set({"seed": 7, "traffic.flow_rate_vph": 500})
        self.assertEqual((s.name, s.seed), ("low_flow", 7))
        self.assertIn("flow_rate_vph: 500", s.yaml())
        self.assertEqual((s.get("traffic.flow_rate_vph"), s.get("planner.name")), (500, "icmp"))
        self.assertEqual(s.get("traffic")["idm"]["desired_speed_mps"], 13.9)
        with self.assertRaisesRegex(turnlab.InputError, r"get\(traffic.rate\): traffic.rate: no such"):
            s.get("traffic.rate")
        with self.assertRaises(turnlab.InputError) as bad:
            s.set("intersection.lane_width_m", -3.5)
        yaml = os.path.join(self.dir, "bad.yaml")
        with open(yaml, "w") as f:
            f.write("intersection:\n  lane_width_m: -3.5\n")
        p = cli("validate", yaml)
        self.assertEqual(p.returncode, 2)
        what = "intersection.lane_width_m = -3.5: expected a number in [2.5, 5]"
        self.assertIn(what, str(bad.exception))
        self.assertIn(what, p.stderr)
        with self.assertRaisesRegex(turnlab.InputError, "traffic.flow_rate: unknown key"):
            s.set("traffic.flow_rate", 1)
        with self.assertRaisesRegex(turnlab.InputError, "no such file"):
            turnlab.Scenario(os.path.join(self.dir, "missing.yaml"))
        self.assertIsInstance(turnlab.InputError("x"), ValueError)

    def test_step_api_gives_the_run_the_planner_gives_inside_the_loop(self):
        inside = turnlab.run("embedded:default", planner=WindowPlanner())
        env, planner = turnlab.Env("embedded:default"), WindowPlanner()
        snapshot = snapshot_0 = env.reset(1)
        planner.setup(env.context)
        done, steps = False, 0
        while not done:
            snapshot, done = env.step(planner.plan(snapshot))
            steps += 1
        stepped = env.result()
        self.assertEqual(stepped.status, "completed")
        self.assertEqual(steps, len(stepped.plans))
        self.assertEqual(stepped.texts["tracks.csv"], inside.texts["tracks.csv"])
        self.assertEqual(stepped.texts["ego.csv"], inside.texts["ego.csv"])
        again = env.reset(1)  # a new run, abandoned half-way when env goes
        self.assertEqual((again.t, again.ego.x), (snapshot_0.t, snapshot_0.ego.x))

    def test_exceptions_in_a_python_planner_end_the_run_as_an_error(self):
        class Broken(turnlab.Planner):
            def plan(self, snapshot):
                raise RuntimeError("no idea where to go")

        class Malformed(turnlab.Planner):
            def plan(self, snapshot):
                return turnlab.Plan("left", [snapshot.t], [0.0], [0.0])

        run = turnlab.run("embedded:default", planner=Broken())
        self.assertEqual(run.status, "error")
        self.assertIn("no idea where to go", run.summary["message"])
        run = turnlab.run("embedded:default", planner=Malformed())
        self.assertEqual(run.status, "error")
        self.assertIn("decision = left: expected go or yield", run.summary["message"])

    def test_cpp_plugin_and_video_from_python(self):
        self.assertEqual(turnlab.load_planner_lib(os.path.join(PLUGINS, "window_planner.so")),
                         "window")
        out = os.path.join(self.dir, "plugin")
        run = turnlab.run(turnlab.Scenario().set("duration_s", 8), planner="plugin", out=out)
        self.assertEqual(run.summary["planner"]["name"], "window")
        video = turnlab.render(out, os.path.join(self.dir, "v.mp4"), size="320x180", fps=5)
        self.assertGreater(os.path.getsize(video), 0)
        with self.assertRaisesRegex(turnlab.InputError, "--size"):
            turnlab.render(out, os.path.join(self.dir, "w.mp4"), size="huge")


    def test_docs_python_md_examples_run_as_written(self):
        doc = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "docs",
                           "python.md")
        with open(doc) as f:
            blocks = re.findall(r"<!-- test -->\n```python\n(.*?)\n```", f.read(), re.S)
        self.assertEqual(len(blocks), 4)
        cwd = os.getcwd()
        os.chdir(self.dir)
        try:
            for block in blocks:
                out = io.StringIO()
                with contextlib.redirect_stdout(out):
                    exec(compile(block, doc, "exec"), {"__name__": "docs"})
                # a print's trailing comment is what it prints
                for said in re.findall(r"^\s*print\(.*\)  # (.*)$", block, re.M):
                    self.assertIn(said, out.getvalue())
        finally:
            os.chdir(cwd)


if __name__ == "__main__":
    unittest.main(verbosity=2)
