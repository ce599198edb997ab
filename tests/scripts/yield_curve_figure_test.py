#!/usr/bin/python3
"""Tests of scripts/yield_curve_figure.py on a small curve of the form turnlab intent eval
--curve --json prints. CTest runs this file from the source root (test scripts_yield_curve_figure).
"""

import importlib.util
import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "scripts", "yield_curve_figure.py")


def load_module():
    spec = importlib.util.spec_from_file_location("yield_curve_figure", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class YieldCurveFigureTest(unittest.TestCase):
    def test_model_share_is_the_normal_cdf(self):
        m = load_module()
        self.assertAlmostEqual(m.model_share(-0.15, -0.15, 0.05), 0.5)
        # DrawDriverTraits does not clamp H_i: 2.6 sd below the mean still yields sometimes
        self.assertAlmostEqual(m.model_share(-0.28, -0.15, 0.05), 0.0046612, places=6)
        self.assertAlmostEqual(m.model_share(-0.10, -0.15, 0.05), 0.8413447, places=6)
        self.assertEqual(m.model_share(0.1, 0.2, 0.0), 0.0)
        self.assertEqual(m.model_share(0.3, 0.2, 0.0), 1.0)

    def test_writes_a_png_and_rejects_a_result_without_curve(self):
        curve = {"records": 5, "control": "permissive", "curve": [
            {"lo": None, "hi": -1, "records": 3, "yields": 0},
            {"lo": -1, "hi": 2, "records": 0, "yields": 0},
            {"lo": 2, "hi": None, "records": 2, "yields": 2}]}
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "curve.json")
            with open(path, "w") as f:
                json.dump(curve, f)
            out = os.path.join(d, "curve.png")
            r = subprocess.run([sys.executable, SCRIPT, path, out], capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(out, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
            # a simulated curve and a fitted model beside it
            os.remove(out)
            r = subprocess.run([sys.executable, SCRIPT, path, out, "--sim", "sim=" + path,
                                "--model", "fit=1.2,0.6"], capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertTrue(os.path.exists(out))
            r = subprocess.run([sys.executable, SCRIPT, path, out, "--model", "fit=1.2"],
                               capture_output=True, text=True)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("expected LABEL=MEAN,SD", r.stderr)
            with open(path, "w") as f:
                json.dump({"records": 5}, f)
            r = subprocess.run([sys.executable, SCRIPT, path, out], capture_output=True, text=True)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("no \"curve\"", r.stderr)


if __name__ == "__main__":
    unittest.main()
