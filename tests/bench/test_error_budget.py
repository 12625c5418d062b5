"""The error budget's plain-Python parts (bench/error_budget.py; no Blender, no GPU): where the
bound's cameras stand, and the report's gains from a made-up run."""
import math
import os
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "bench"))
import error_budget  # noqa: E402
import run_bench  # noqa: E402

BOX = {"center": (0.0, 0.0, 0.28), "half_extents": (1.53, 1.53, 1.53)}
VIEW = {"eye": [0.0, -3.5, 1.4], "target": [0.0, 0.0, 0.1], "up": [0, 0, 1], "fov_deg": 40,
        "width": 64, "height": 64}


class BoundViews(unittest.TestCase):
    def test_eye_stands_just_outside_a_sample_point_looking_the_same_way(self):
        at, off = error_budget.bound_views(run_bench, BOX, 8, [VIEW], [0])
        self.assertEqual((len(at), len(off)), (1, 1))
        d = [t - e for t, e in zip(VIEW["target"], VIEW["eye"])]
        d = [x / math.sqrt(sum(y * y for y in d)) for x in d]
        for v, (du, dv) in ((at[0], (0.5, 0.5)), (off[0], (1.0, 1.0))):
            e = v["eye"]
            self.assertAlmostEqual(e[1], -1.53 - 1.53e-3, places=9)  # 1e-3 box sizes out of -Y
            # -Y: u along +X, v along +Z; N = 8 samples at (i + 0.5) / 8
            u = 0.5 + e[0] / 3.06
            w = 0.5 + (e[2] - 0.28) / 3.06
            self.assertAlmostEqual((u * 8 - du) % 1.0, 0.0, places=9)
            self.assertAlmostEqual((w * 8 - dv) % 1.0, 0.0, places=9)
            got = [t - x for t, x in zip(v["target"], e)]
            for a, b in zip(got, d):
                self.assertAlmostEqual(a, b, places=9)
            self.assertEqual(v["width"], 64)
        # The sample point nearest to where the novel view's central ray enters the box.
        face, q = error_budget._entry(BOX, VIEW["eye"], d)
        self.assertEqual(face, 3)
        u0 = 0.5 + q[0] / 3.06
        w0 = 0.5 + q[2] / 3.06
        ua = 0.5 + at[0]["eye"][0] / 3.06
        wa = 0.5 + (at[0]["eye"][2] - 0.28) / 3.06
        self.assertLess(abs(ua - u0), 0.5 / 8 + 1e-9)
        self.assertLess(abs(wa - w0), 0.5 / 8 + 1e-9)
        # Its own central ray enters the box at the sample point, through the same face.
        face2, q2 = error_budget._entry(BOX, at[0]["eye"], d)
        self.assertEqual(face2, 3)
        self.assertAlmostEqual(0.5 + q2[0] / 3.06, ua, places=3)

    def test_a_view_that_misses_the_box_is_refused(self):
        away = dict(VIEW, target=[0.0, -9.0, 1.4])
        with self.assertRaises(SystemExit):
            error_budget.bound_views(run_bench, BOX, 8, [away], [0])


def row(factor, mode, psnr, obj, edge, phantom, hole):
    m = {"psnr_db": psnr, "ssim": 0.5, "object_psnr_db": obj, "edge_psnr_db": edge, "phantom_share": phantom,
         "hole_share": hole}
    return {"factor": factor, "change": {}, "mode": mode, "gpu_bytes": 2 ** 20, "file_bytes": 1,
            "capture_s": 1.0, "views_captured": 1920,
            "config": {"N": 8, "W": 32, "samples": 16, "codec": "bc1", "depth": "quarter"},
            "novel": m, "at_sample": m, "off_sample": m,
            "per_view": [dict(m, view=0, mode=mode, object_pixels=1, edge_pixels=1, background_pixels=1)]}


class Report(unittest.TestCase):
    def test_gains_are_against_the_base_of_the_same_mode(self):
        results = {"scene": "made-up", "plan": "budget", "machine": {"cpu": "cpu", "cores": 2},
                   "command": "x", "elapsed_s": 1.0, "truth_samples": 256, "views": 1, "bound_views": 0,
                   "view_size": 64, "modes": ["DBLI"], "bound": {"at": [], "off": []},
                   "base": {"N": 8, "W": 32, "samples": 16, "codec": "bc1", "depth": "quarter"},
                   "rows": [row("base", "DBLI", 20.0, 18.0, 15.0, 0.1, 0.04),
                            row("W x2", "DBLI", 21.5, 18.25, 14.0, None, 0.01)]}
        with tempfile.TemporaryDirectory() as d:
            error_budget.report(results, d)
            with open(os.path.join(d, "report.md")) as f:
                text = f.read()
        line = next(x for x in text.splitlines() if x.startswith("| W x2 | DBLI |"))
        self.assertIn("| +1.50 | +0.25 | -1.00 |", line)
        self.assertIn("| 14.00 | - | 1.00% |", line)  # no background: no phantom share; holes
        self.assertIn("| base | DBLI | 1.00 | 20.00 | 0.5000 | 18.00 | 15.00 | 10.00% | 4.00% |", text)
        self.assertIn("| DBLI | 1.00 | 20.00 | 0.5000 | 18.00 | 15.00 | 10.00% | 4.00% |", text)  # every mode
        self.assertIn("| 0 | DBLI | 20.00 | 18.00 | 15.00 | 10.00% | 4.00% | 1 / 1 / 1 |", text)  # per view
        self.assertIn("holes W x2 (4.00% to 1.00%)", text)


if __name__ == "__main__":
    unittest.main()
