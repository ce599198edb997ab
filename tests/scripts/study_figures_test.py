#!/usr/bin/python3
"""Tests of scripts/study_figures.py on a small generated study folder.

CTest runs this file from the source root (tests/CMakeLists.txt, test scripts_study_figures).
Each test writes its own temporary folder, so the suite can run in parallel with others.
"""

import csv
import importlib.util
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "scripts", "study_figures.py")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
FIGURE_FILES = (
    "fig12_case_cooperation.png",
    "fig13_pet.png",
    "fig14_travel_time.png",
    "fig15_jerk.png",
    "fig16_cycle_time.png",
)


def load_module():
    spec = importlib.util.spec_from_file_location("study_figures", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def write_csv(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(header)
        w.writerows(rows)


def make_study(folder, threshold_h=-0.2, with_cycles_in_samples=True, a_c_spike=None):
    """A study of 2 planners x 3 flow groups x 4 seeds, with closed-form values.

    results.csv: PET = 1 + seed/2 (+1 for pf), travel time = 10 + seed (+3 for pf); one run
    without a conflict (empty PET) and one failed run (status error, empty values).
    samples.csv: 20 jerk samples per run, jerk = 1.5 sin(k) (share |jerk| > 1 is 9/20 per run),
    one cycle sample per (run, oncoming count 0..3), ms = 2 + n (icmp) or 0.1 (pf).
    case/: three tracks; 4 and 7 interact at some time, 5 never does; a_c is -999 before
    track 4 interacts. With a_c_spike, track 7's a_c is that value at t = 3.0-3.2 s (as eq. 3
    gives when T_l -> 0) and its negative at t = 5.0 s.
    """
    os.makedirs(os.path.join(folder, "case"), exist_ok=True)
    header = ["run_id", "scenario", "cell", "seed", "flow_rate_vph", "flow_group", "planner",
              "status", "collision", "pet_s", "travel_time_s", "jerk_mean", "jerk_sd"]
    results, samples = [], []
    flows = {"low": 600, "medium": 1000, "high": 1400}
    for planner in ("icmp", "pf"):
        extra = 0.0 if planner == "icmp" else 1.0
        for group, flow in flows.items():
            for seed in range(4):
                rid = "%s-%s-%d" % (planner, group, seed)
                pet = "" if (planner, group, seed) == ("pf", "high", 3) else "%g" % (
                    1.0 + seed / 2.0 + extra)
                status = "completed"
                tt = "%g" % (10.0 + seed + 3.0 * extra)
                if (planner, group, seed) == ("icmp", "medium", 2):
                    status, pet, tt = "error", "", ""
                results.append([rid, "default", group, seed, flow, group, planner, status, 0,
                                pet, tt, "0.1", "0.9"])
                for k in range(20):
                    samples.append([rid, planner, group, "jerk", "%g" % (0.1 * k),
                                    "%.6f" % (1.5 * math.sin(k))])
                if with_cycles_in_samples:
                    for n in range(4):
                        ms = 2.0 + n if planner == "icmp" else 0.1
                        samples.append([rid, planner, group, "cycle", n, "%g" % (ms + 0.01 * seed)])
    write_csv(os.path.join(folder, "results.csv"), header, results)
    write_csv(os.path.join(folder, "samples.csv"),
              ["run_id", "planner", "flow_group", "kind", "x", "y"], samples)

    drivers = []
    for step in range(60):
        t = 0.1 * step
        # track 4: interacting from t = 1 s on, a_c undefined before
        inter4 = 1 if t >= 1.0 else 0
        drivers.append(["%.2f" % t, 4, 0, 10 + 12 * t, 12 - 0.5 * t, -0.5, "yield", inter4, 0,
                        "%.4f" % (-0.3 + 0.05 * t) if inter4 else "-999.0000", 3.0, 0, 0])
        drivers.append(["%.2f" % t, 5, 1, 30 + 13 * t, 13, 0.0, "none", 0, 0, "-999.0000", -1,
                        0, 0])
        inter7 = 1 if 2.0 <= t <= 4.0 else 0
        a_c7 = 0.2 - 0.1 * t
        if a_c_spike is not None and 30 <= step <= 32:
            a_c7 = a_c_spike
        if a_c_spike is not None and step == 50:
            a_c7 = -a_c_spike
        drivers.append(["%.2f" % t, 7, 2, 50 + 11 * t, 11, 0.0, "preempt", inter7, 1,
                        "%.4f" % a_c7, 4.0, 0, 0])
    write_csv(os.path.join(folder, "case", "drivers.csv"),
              ["t", "track_id", "lane", "s", "speed", "accel", "decision", "interacting",
               "committed", "a_c", "t_l", "released", "braking_for_ego"], drivers)
    if threshold_h is not None:
        with open(os.path.join(folder, "case", "scene.json"), "w") as f:
            json.dump({"scenario": "default", "planner": "icmp", "threshold_h_mps2": threshold_h},
                      f)
    write_csv(os.path.join(folder, "case", "ego.csv"), ["t", "x", "y", "speed"],
              [["%.2f" % (0.01 * i), 0, 0, "%.3f" % (8.0 - 0.002 * i)] for i in range(600)])


def run(folder, *extra):
    return subprocess.run([sys.executable, SCRIPT, folder, *extra], capture_output=True,
                          text=True, cwd=ROOT, timeout=300)


class StudyFiguresTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="study_figures_test_")
        self.study = os.path.join(self.dir, "study")
        make_study(self.study)

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def figures(self):
        return os.path.join(self.study, "figures")

    def test_writes_every_figure_as_a_non_empty_png(self):
        r = run(self.study)
        self.assertEqual(r.returncode, 0, r.stderr)
        for name in FIGURE_FILES:
            path = os.path.join(self.figures(), name)
            self.assertTrue(os.path.isfile(path), name)
            with open(path, "rb") as f:
                data = f.read()
            self.assertEqual(data[:8], PNG_SIGNATURE, name)
            self.assertGreater(len(data), 5000, name)  # a drawn figure, not an empty canvas
            self.assertNotIn(b"Software", data, name)  # no matplotlib version in the metadata

    def test_second_run_writes_byte_identical_pngs(self):
        self.assertEqual(run(self.study).returncode, 0)
        first = {}
        for name in FIGURE_FILES:
            with open(os.path.join(self.figures(), name), "rb") as f:
                first[name] = f.read()
        shutil.rmtree(self.figures())
        self.assertEqual(run(self.study).returncode, 0)
        for name in FIGURE_FILES:
            with open(os.path.join(self.figures(), name), "rb") as f:
                self.assertEqual(f.read(), first[name], name)

    def test_only_draws_the_chosen_figures(self):
        r = run(self.study, "--only", "fig13,fig16")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(sorted(os.listdir(self.figures())),
                         ["fig13_pet.png", "fig16_cycle_time.png"])

    def test_missing_column_exits_2_naming_file_and_column(self):
        path = os.path.join(self.study, "results.csv")
        with open(path) as f:
            rows = list(csv.reader(f))
        col = rows[0].index("pet_s")
        write_csv(path, [c for i, c in enumerate(rows[0]) if i != col],
                  [[c for i, c in enumerate(r) if i != col] for r in rows[1:]])
        r = run(self.study, "--only", "fig13")
        self.assertEqual(r.returncode, 2)
        self.assertIn("results.csv", r.stderr)
        self.assertIn("pet_s", r.stderr)

    def test_missing_case_exits_2_naming_drivers_csv(self):
        shutil.rmtree(os.path.join(self.study, "case"))
        r = run(self.study)
        self.assertEqual(r.returncode, 2)
        self.assertIn(os.path.join("case", "drivers.csv"), r.stderr)
        self.assertIn("file not found", r.stderr)
        # the other figures do not need the case
        self.assertEqual(run(self.study, "--only", "fig13,fig14,fig15,fig16").returncode, 0)

    def test_non_numeric_value_exits_2_naming_line_and_column(self):
        path = os.path.join(self.study, "results.csv")
        with open(path) as f:
            rows = list(csv.reader(f))
        rows[3][rows[0].index("travel_time_s")] = "fast"
        write_csv(path, rows[0], rows[1:])
        r = run(self.study, "--only", "fig14")
        self.assertEqual(r.returncode, 2)
        self.assertIn("results.csv:4", r.stderr)  # header is line 1, rows[3] is line 4
        self.assertIn("travel_time_s", r.stderr)

    def test_missing_study_folder_exits_2(self):
        r = run(os.path.join(self.dir, "nowhere"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("nowhere", r.stderr)

    def test_cycle_times_fall_back_to_cycles_csv(self):
        make_study(self.study, with_cycles_in_samples=False)
        r = run(self.study, "--only", "fig16")
        self.assertEqual(r.returncode, 2)
        self.assertIn("cycle", r.stderr)
        write_csv(os.path.join(self.study, "cycles.csv"),
                  ["run_id", "planner", "flow_group", "vehicles", "ms"],
                  [["a", "icmp", "low", 1, 3.0], ["a", "icmp", "low", 2, 5.0]])
        r = run(self.study, "--only", "fig16")
        self.assertEqual(r.returncode, 0, r.stderr)


class StudyFiguresReadingTest(unittest.TestCase):
    """The values the figures are drawn from."""

    @classmethod
    def setUpClass(cls):
        cls.sf = load_module()

    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="study_figures_read_")
        make_study(self.dir)

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def test_case_keeps_only_vehicles_that_interacted(self):
        tracks, threshold_h, ego = self.sf.read_case(self.dir)
        self.assertEqual(list(tracks), ["4", "7"])  # 5 never interacted
        self.assertEqual(threshold_h, -0.2)  # from scene.json
        self.assertEqual(len(ego[0]), 600)

    def test_undefined_a_c_becomes_nan(self):
        tracks, _, _ = self.sf.read_case(self.dir)
        t, a_c, speed = tracks["4"]
        self.assertEqual(len(t), 60)
        self.assertTrue(all(math.isnan(a) for a in a_c[:10]))  # t < 1 s: -999 in the file
        self.assertAlmostEqual(a_c[10], -0.3 + 0.05 * 1.0, places=4)
        self.assertAlmostEqual(speed[0], 12.0)

    def test_threshold_h_defaults_without_scene_json(self):
        os.remove(os.path.join(self.dir, "case", "scene.json"))
        _, threshold_h, _ = self.sf.read_case(self.dir)
        self.assertEqual(threshold_h, -0.15)

    def test_share_above_threshold_counts_strictly_greater_magnitudes(self):
        self.assertAlmostEqual(self.sf.share_above([0.5, -1.5, 1.0, 2.0], 1.0), 0.5)
        self.assertTrue(math.isnan(self.sf.share_above([], 1.0)))
        # the generated jerk 1.5 sin(k), k = 0..19: |sin k| > 2/3 for k = 1, 2, 4, 5, 8, 11, 14,
        # 17, 18 (|sin 7| = 0.657 just misses): 9 of 20
        jerk = [1.5 * math.sin(k) for k in range(20)]
        self.assertAlmostEqual(self.sf.share_above(jerk, 1.0), 9 / 20)

    def test_medians_by_oncoming_count(self):
        xs, med = self.sf.medians_by_x([2, 1, 2, 2, 1], [5.0, 1.0, 3.0, 10.0, 2.0])
        self.assertEqual(xs, [1, 2])
        self.assertEqual(med, [1.5, 5.0])

    def test_failed_runs_are_left_out_of_results(self):
        _, kept = self.sf.results_rows(self.dir, "pet_s")
        self.assertEqual(len(kept), 23)  # 24 runs, one with status error
        self.assertTrue(all(r["status"] != "error" for _, r in kept))

    def test_flow_groups_and_planners_in_the_papers_order(self):
        self.assertEqual(self.sf.ordered(["high", "low", "x", "medium"], ("low", "medium", "high")),
                         ["low", "medium", "high", "x"])


class Fig12AxisAndLegendTest(unittest.TestCase):
    """Fig. 12: a spike of a_c (T_l -> 0 in eq. 3) must not set the a_c axis, the samples beyond
    it are marked, and the legend covers no data."""

    @classmethod
    def setUpClass(cls):
        cls.sf = load_module()

    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="study_figures_fig12_")
        make_study(self.dir, a_c_spike=1.2e7)

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)
        self.sf.plt.close("all")

    def test_axis_limits_ignore_a_spike_and_stay_within_the_bound(self):
        bound = self.sf.AC_AXIS_BOUND
        values = [-0.5 + 0.01 * k for k in range(100)] + [1.2e7, -1.7e3]
        lo, hi = self.sf.ac_axis_limits(values, -0.15)
        self.assertLess(hi, 1.0)  # the robust range of the 100 values (-0.5 .. 0.49), padded
        self.assertGreater(lo, -1.0)
        self.assertLessEqual(lo, -0.5)
        self.assertGreaterEqual(hi, 0.49)
        # most samples huge: the bound holds
        lo, hi = self.sf.ac_axis_limits([1e7] * 50 + [-2e3] * 50 + [0.1], -0.15)
        self.assertEqual((lo, hi), (-bound, bound))
        # H and 0 are always on the axis; no samples is not an error
        lo, hi = self.sf.ac_axis_limits([], -0.15)
        self.assertLess(lo, -0.15)
        self.assertGreater(hi, 0.0)
        lo, hi = self.sf.ac_axis_limits([2.0, 3.0, float("nan")], -0.15)
        self.assertLess(lo, -0.15)

    def test_figure_clips_the_a_c_axis_and_marks_the_clipped_samples(self):
        tracks, threshold_h, ego = self.sf.read_case(self.dir)
        fig, ax_ac, _ = self.sf.draw_fig12(tracks, threshold_h, ego)
        lo, hi = ax_ac.get_ylim()
        bound = self.sf.AC_AXIS_BOUND
        self.assertGreaterEqual(lo, -bound)
        self.assertLessEqual(hi, bound)
        self.assertLessEqual(lo, threshold_h)  # H stays visible
        # the 4 samples of +-1.2e7 are drawn on the edges, not silently off the axis
        edge = [tuple(p) for c in ax_ac.collections for p in c.get_offsets()]
        self.assertEqual(sorted(round(y, 9) for _, y in edge),
                         [round(lo, 9)] + [round(hi, 9)] * 3)
        labels = [t.get_text() for t in ax_ac.get_legend().get_texts()]
        self.assertTrue(any("4 of" in t and "beyond" in t for t in labels), labels)

    def test_legend_covers_neither_panel(self):
        tracks, threshold_h, ego = self.sf.read_case(self.dir)
        fig, ax_ac, ax_v = self.sf.draw_fig12(tracks, threshold_h, ego)
        fig.tight_layout()  # as save() does
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        fig_box = fig.bbox
        legends = [ax.get_legend() for ax in (ax_ac, ax_v) if ax.get_legend() is not None]
        self.assertEqual(len(legends), 1)  # one legend for both panels (the colours are shared)
        box = legends[0].get_window_extent(renderer)
        self.assertTrue(any("turning AV" == t.get_text() for t in legends[0].get_texts()))
        for ax in (ax_ac, ax_v):
            self.assertFalse(box.overlaps(ax.get_window_extent(renderer)),
                             "legend %s overlaps the axes %s" % (box, ax.get_window_extent()))
        # and it is not cut off by the figure's edge
        self.assertGreaterEqual(box.x0, fig_box.x0)
        self.assertLessEqual(box.x1, fig_box.x1)
        self.assertGreaterEqual(box.y0, fig_box.y0)
        self.assertLessEqual(box.y1, fig_box.y1)

    def test_script_draws_fig12_of_a_study_with_a_spike(self):
        r = run(self.dir, "--only", "fig12")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(os.path.isfile(os.path.join(self.dir, "figures",
                                                    "fig12_case_cooperation.png")))


if __name__ == "__main__":
    unittest.main(verbosity=2)
