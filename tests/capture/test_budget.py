"""Unit tests of capture --budget's planner (blender_capture/cslf_capture/budget.py; no
Blender): python3 -m unittest -v test_budget"""
import json
import math
import os
import random
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "blender_capture"))

from cslf_capture import budget as b  # noqa: E402
from cslf_capture import geometry as g  # noqa: E402
from cslf_capture import manifest as mf  # noqa: E402

CUBE = (1.0, 1.0, 1.0)
LONG = (1.02, 0.27, 0.52)  # the marker_long scene's tight box


def meas(g_u, g_v=None, d=None):
    g_u = list(g_u)
    return {"g_u": g_u, "g_v": list(g_u if g_v is None else g_v),
            "d": [1.0] * 6 if d is None else list(d)}


def total_error(half, m, p):
    return b.angular_error(half, m, p["choice"]["face_samples"]) + \
        b.spatial_error(half, m, p["choice"]["W"])


def random_case(rng):
    half = tuple(rng.uniform(0.05, 3.0) for _ in range(3))
    scale = 10 ** rng.uniform(-3, 2)
    m = {"g_u": [scale * rng.random() for _ in range(6)],
         "g_v": [scale * rng.random() for _ in range(6)],
         "d": [scale * 10 ** rng.uniform(-1, 2) * rng.random() for _ in range(6)]}
    if rng.random() < 0.2:  # some faces whose views do not change at all
        for f in rng.sample(range(6), 2):
            m["g_u"][f] = m["g_v"][f] = 0.0
    return half, m


class Sizes(unittest.TestCase):
    def test_parse(self):
        for text, want in (("400MB", 400 * 10 ** 6), ("1.5GiB", 1610612736),
                           ("800KiB", 819200), ("5000", 5000), ("5000B", 5000),
                           ("2 GB", 2 * 10 ** 9), ("12kb", 12000), ("0.5KiB", 512),
                           ("1e6", 10 ** 6), ("1.1MB", 1100000), ("3MiB", 3 * 2 ** 20),
                           ("1TB", 10 ** 12), ("1TiB", 2 ** 40), (".5MB", 500000),
                           (" 64 MiB ", 64 * 2 ** 20), ("1.9999B", 1)):
            self.assertEqual(b.parse_size(text), want, text)

    def test_parse_errors(self):
        for text in ("", "MB", "400MX", "-5MB", "400 M B", "1.5.3GB", "inf", "nan", "0x100",
                     "10 bytes", "1,000", "5M", "5G"):
            with self.assertRaises(b.BudgetError, msg=text) as cm:
                b.parse_size(text)
            self.assertIn("bad --budget %r: expected a size such as 400MB" % text,
                          str(cm.exception))
        for text in ("0", "0.4", "0KiB"):
            with self.assertRaises(b.BudgetError) as cm:
                b.parse_size(text)
            self.assertIn("at least 1 byte", str(cm.exception))

    def test_format(self):
        self.assertEqual(b.format_size(51200), "51,200 bytes (50.0 KiB)")
        self.assertEqual(b.format_size(1000), "1,000 bytes")
        self.assertEqual(b.format_size(1610612736), "1,610,612,736 bytes (1.5 GiB)")

    def test_size_model(self):
        # a view: bc1 (8 bytes per 4 x 4 block) + BC4 depth at W/2 (8 bytes per 4 x 4 block
        # of depth texels) = 5 W^2 / 8
        for W in b.W_CHOICES:
            self.assertEqual(b.view_bytes(W), (W // 4) ** 2 * 8 + (W // 8) ** 2 * 8)
            self.assertEqual(8 * b.view_bytes(W), 5 * W * W)
        self.assertEqual(b.light_field_bytes([[1, 1]] * 6, 8), 1200)
        self.assertEqual(b.SMALLEST_BYTES, 1200)
        self.assertEqual(b.light_field_bytes(8, 64), 30 * 64 * 5 * 64 * 64 // 8)
        grids = g.face_samples((2.0, 1.0, 0.5), 8, "proportional")
        self.assertEqual(b.view_count(grids), 560)
        self.assertEqual(b.light_field_bytes(grids, 32), 560 * 640)
        # V is the manifest's view count of all 30 pairs
        for grids in ([[1, 2], [3, 4], [5, 6], [7, 8], [2, 2], [1, 1]], grids):
            man = mf.new_manifest({"center": (0, 0, 0), "half_extents": (1, 1, 1),
                                   "mode": "tight", "margin": 0.01},
                                  max(max(x) for x in grids), 16, "half", {}, {}, None,
                                  face_samples=grids)
            self.assertEqual(man["total_views"], b.view_count(grids))
            self.assertIsNone(man["budget"])


class Planner(unittest.TestCase):
    def test_never_exceeds_the_budget(self):
        rng = random.Random(1)
        for k in range(150):
            half, m = random_case(rng)
            budget = int(10 ** rng.uniform(math.log10(1200), 10))
            p = b.plan(half, m, budget)
            ch = p["choice"]
            self.assertIn(ch["W"], b.W_CHOICES)
            self.assertEqual(p["predicted_bytes"], b.light_field_bytes(ch["face_samples"], ch["W"]))
            self.assertLessEqual(p["predicted_bytes"], budget)
            self.assertEqual(ch["views"], b.view_count(ch["face_samples"]))
            self.assertEqual(ch["angular_resolution"], max(max(x) for x in ch["face_samples"]))
            for c in p["candidates"]:
                self.assertLessEqual(c["bytes"], budget)
                self.assertLessEqual(30 * b.view_bytes(c["W"]), budget)
                for nu, nv in c["face_samples"]:
                    self.assertTrue(1 <= nu <= b.MAX_COUNT and 1 <= nv <= b.MAX_COUNT)
            # every W where 30 views fit was tried, the lowest E kept
            self.assertEqual([c["W"] for c in p["candidates"]],
                             [W for W in b.W_CHOICES if 30 * b.view_bytes(W) <= budget])
            self.assertEqual(p["predicted_error"]["total"],
                             min(c["total"] for c in p["candidates"]))
            self.assertAlmostEqual(p["predicted_error"]["total"], total_error(half, m, p),
                                   delta=1e-12 * p["predicted_error"]["total"])

    def test_budget_spent(self):
        # what is left is less than the cheapest sample that could still be added
        rng = random.Random(2)
        for k in range(40):
            half, m = random_case(rng)
            m["g_u"] = [x + 0.01 for x in m["g_u"]]
            m["g_v"] = [x + 0.01 for x in m["g_v"]]
            budget = int(10 ** rng.uniform(4, 8))
            p = b.plan(half, m, budget)
            W, grids = p["choice"]["W"], p["choice"]["face_samples"]
            cheapest = min(5 * grids[f][1 - a] * b.view_bytes(W) for f in range(6) for a in (0, 1)
                           if grids[f][a] < b.MAX_COUNT)
            # equal gains are added together: allow for a group of faces
            self.assertLess(budget - p["predicted_bytes"],
                            12 * (cheapest + 5 * b.view_bytes(W)) + 1)

    def test_largest_gradient_gets_the_most_samples(self):
        for half in (CUBE, (1.0, 0.9, 1.1)):
            for f in range(6):
                for axis in ("g_u", "g_v", "both"):
                    m = meas([1.0] * 6)
                    for key in (("g_u", "g_v") if axis == "both" else (axis,)):
                        m[key][f] = 10.0
                    for budget in (50 * 1024, 10 ** 6, 400 * 10 ** 6):
                        grids = b.plan(half, m, budget)["choice"]["face_samples"]
                        n = [nu * nv for nu, nv in grids]
                        self.assertEqual(max(n), n[f], (half, f, axis, budget, grids))
                        self.assertEqual(n.count(n[f]), 1, (half, f, axis, budget, grids))
                        if axis != "both":
                            a = 0 if axis == "g_u" else 1
                            # ... along that axis
                            self.assertGreater(grids[f][a], grids[f][1 - a], grids)

    def test_doubling_the_budget_never_increases_the_error(self):
        rng = random.Random(3)
        cases = [random_case(rng) for _ in range(25)]
        cases += [(CUBE, meas([1.0] * 6)), (LONG, meas([1, 1, 5, 5, 2, 2], [1, 1, 3, 3, 2, 2]))]
        for half, m in cases:
            budget = 1200
            last = None
            while budget < 2 * 10 ** 9:
                e = total_error(half, m, b.plan(half, m, budget))
                if last is not None:
                    self.assertLessEqual(e, last * (1 + 1e-12), (half, m, budget))
                last = e
                budget *= 2
            # and any budget between, against the one twice as large
            for k in range(10):
                budget = int(10 ** rng.uniform(math.log10(1200), 8))
                e1 = total_error(half, m, b.plan(half, m, budget))
                e2 = total_error(half, m, b.plan(half, m, 2 * budget))
                self.assertLessEqual(e2, e1 * (1 + 1e-12), (half, m, budget))

    def test_too_small(self):
        for budget in (1, 1000, 1199):
            with self.assertRaises(b.BudgetError) as cm:
                b.plan(CUBE, meas([1.0] * 6), budget)
            self.assertIn("too small", str(cm.exception))
            self.assertIn("needs 1,200 bytes", str(cm.exception))
            self.assertIn("30 views of 8 x 8", str(cm.exception))
            with self.assertRaises(b.BudgetError):
                b.check_budget(budget)
        p = b.plan(CUBE, meas([1.0] * 6), 1200)
        self.assertEqual(p["choice"]["W"], 8)
        self.assertEqual(p["choice"]["face_samples"], [[1, 1]] * 6)
        self.assertEqual(p["predicted_bytes"], 1200)
        self.assertIn("the only size", p["why"])

    def test_equal_faces_of_a_cube_get_equal_grids(self):
        for m in (meas([1.0] * 6), meas([0.3] * 6, [2.0] * 6, [5.0] * 6),
                  meas([1.0] * 6, d=[0.0] * 6)):
            budget = 1200
            while budget < 10 ** 10:
                for bb in (budget, int(budget * 1.37)):
                    p = b.plan(CUBE, m, bb)
                    for c in p["candidates"]:
                        self.assertEqual(len({tuple(x) for x in c["face_samples"]}), 1,
                                         (bb, c))
                    if m["g_u"] == m["g_v"]:
                        nu, nv = p["choice"]["face_samples"][0]
                        self.assertEqual(nu, nv, (bb, p["choice"]))
                budget *= 3

    def test_ties_and_no_change(self):
        # views that never change: 1 x 1 everywhere, and no detail: E = 0 at every W, the
        # largest W that fits
        zero = meas([0.0] * 6, d=[0.0] * 6)
        p = b.plan(CUBE, zero, 10 ** 6)
        self.assertEqual(p["choice"]["face_samples"], [[1, 1]] * 6)
        self.assertEqual(p["choice"]["W"], 128)  # 30 * 128^2 = 491520 <= 10^6 < 30 * 256^2
        # no change between sample points but detail: the largest W
        p = b.plan(CUBE, meas([0.0] * 6, d=[1.0] * 6), 10 ** 7)
        self.assertEqual(p["choice"]["W"], 512)
        # the counts stop at 1024
        p = b.plan((1.0, 0.001, 0.001), meas([1.0, 1.0, 0, 0, 0, 0], [0] * 6, [0] * 6),
                   10 ** 10)
        self.assertTrue(all(max(x) <= 1024 for c in p["candidates"] for x in c["face_samples"]))

    def test_more_detail_larger_w(self):
        m = meas([1.0] * 6, d=[1.0] * 6)
        w1 = b.plan(CUBE, m, 10 ** 7)["choice"]["W"]
        m = meas([1.0] * 6, d=[1000.0] * 6)
        w2 = b.plan(CUBE, m, 10 ** 7)["choice"]["W"]
        self.assertGreater(w2, w1)

    def test_given_w(self):
        # --budget SIZE --spatial W: the grids planned at that W alone, within the budget, at
        # least as good as any other grid of that W the planner considered; W a multiple of 8
        m = meas([0.8, 0.8, 0.3, 1.5, 0.2, 0.2], d=[2.0] * 6)
        free = b.plan(CUBE, m, 7440384)
        for W in (24, 96, 128):
            p = b.plan(CUBE, m, 7440384, spatial=W)
            self.assertEqual(p["spatial"], W)
            self.assertEqual(p["choice"]["W"], W)
            self.assertEqual([c["W"] for c in p["candidates"]], [W])
            self.assertLessEqual(p["predicted_bytes"], 7440384)
            self.assertIn("W = %d as --spatial gives it" % W, p["why"])
            same = [c for c in free["candidates"] if c["W"] == W]
            if same:  # a power of two: the planner's own grids for it
                self.assertEqual(p["choice"]["face_samples"], same[0]["face_samples"])
        self.assertIsNone(free["spatial"])
        for W in (20, 4, 100):
            with self.assertRaises(b.BudgetError) as cm:
                b.plan(CUBE, m, 7440384, spatial=W)
            self.assertIn("--spatial %d with --budget: W must be a multiple of 8" % W,
                          str(cm.exception))
        with self.assertRaises(b.BudgetError) as cm:
            b.plan(CUBE, m, 100000, spatial=128)  # 30 views of 128 x 128: 307,200 bytes
        self.assertIn("30 views of 128 x 128, 307,200 bytes (300.0 KiB), do not fit it",
                      str(cm.exception))

    def test_errors(self):
        m = meas([1.0] * 6)
        for g_u in ([1.0] * 5, [1.0] * 5 + [-1.0], [1.0] * 5 + [float("nan")]):
            with self.assertRaises(b.BudgetError):
                b.plan(CUBE, dict(m, g_u=g_u), 10 ** 6)
        with self.assertRaises(b.BudgetError):
            b.plan(CUBE, {"g_u": [1.0] * 6}, 10 ** 6)

    def test_formulas(self):
        half = (2.0, 1.0, 0.5)
        m = {"g_u": [1, 2, 3, 4, 5, 6], "g_v": [6, 5, 4, 3, 2, 1], "d": [1, 1, 2, 2, 3, 3]}
        grids = [[1, 2], [2, 1], [3, 3], [1, 1], [4, 2], [2, 4]]
        want_a = want_s = 0.0
        for f in range(6):
            hu, hv = g.face_extent_uv(half, f)
            lu, lv = 2 * hu, 2 * hv
            want_a += lu * lv * (m["g_u"][f] * lu / grids[f][0]
                                 + m["g_v"][f] * lv / grids[f][1]) / 2
            want_s += lu * lv * m["d"][f] * (lu + lv) / (2 * 32) / 2
        self.assertAlmostEqual(b.angular_error(half, m, grids), want_a, places=12)
        self.assertAlmostEqual(b.spatial_error(half, m, 32), want_s, places=12)
        self.assertEqual(b.face_sides(half, 0), (2.0, 1.0))   # +X: u along Y, v along Z
        self.assertEqual(b.face_sides(half, 4), (4.0, 2.0))   # +Z: u along X, v along Y

    def test_why_and_record(self):
        half = LONG
        m = meas([1, 1, 30, 30, 2, 2], [1, 1, 30, 30, 2, 2], [50.0] * 6)
        p = b.plan(half, m, 400 * 1024)
        W = p["choice"]["W"]
        self.assertTrue(p["why"].startswith("W = %d: " % W), p["why"])
        if 2 * W in [c["W"] for c in p["candidates"]]:
            self.assertIn("W = %d would leave too few samples on " % (2 * W), p["why"])
        if W // 2 in [c["W"] for c in p["candidates"]]:
            self.assertIn("W = %d would lose more detail" % (W // 2), p["why"])
        settings = {"angular": 4, "spatial": 16, "samples": 4,
                    "face_samples": g.face_samples(half, 4, "proportional"),
                    "box_half_extents": list(half)}
        rec = b.budget_record(p, dict(m, g_u_from=["measured"] * 6, g_v_from=["measured"] * 6),
                              settings)
        for key in ("bytes", "predicted_bytes", "pilot", "measurements", "choice",
                    "predicted_error", "why"):
            self.assertIn(key, rec)
        self.assertEqual(rec["pilot"], "pilot")
        self.assertEqual(rec["measurements"]["faces"], ["+X", "-X", "+Y", "-Y", "+Z", "-Z"])
        # through JSON and back the plan is the same (the capture's test relies on it)
        back = json.loads(json.dumps(rec))
        self.assertEqual(b.plan(half, back["measurements"], back["bytes"])["choice"],
                         rec["choice"])
        lines = b.table(rec)
        self.assertEqual(len(lines), 2 + 6 + 3)
        self.assertIn("+Y", lines[4])
        self.assertIn("W = %d" % W, lines[8])
        self.assertIn("why: W = ", lines[9])
        self.assertIn("environment map", lines[10])
        # a manifest with it: the budget is a setting
        man = mf.new_manifest({"center": (0, 0, 0), "half_extents": half, "mode": "tight",
                               "margin": 0.02}, p["choice"]["angular_resolution"], W, "half",
                              {}, {}, None, face_samples=p["choice"]["face_samples"],
                              budget=rec)
        self.assertEqual(man["budget"], rec)
        other = json.loads(json.dumps(man))
        self.assertEqual(mf.settings_diff(man, other), [])
        other["budget"]["bytes"] += 1
        other["budget"]["why"] = "another"
        self.assertEqual(mf.settings_diff(man, other),
                         ["budget.bytes: %d != %d" % (rec["bytes"], rec["bytes"] + 1)])
        other["budget"] = None
        self.assertEqual(len(mf.settings_diff(man, other)), 1)


class Measure(unittest.TestCase):
    """measure() on synthetic pilot views whose change and detail are known."""

    W = 8

    def grids(self):
        return g.face_samples(LONG, 4, "proportional")  # 1x2, 1x2, 4x2, 4x2, 4x1, 4x1

    def test_angular_change(self):
        import numpy as np
        grids = self.grids()
        self.assertEqual(grids, [(1, 2), (1, 2), (4, 2), (4, 2), (4, 1), (4, 1)])
        W = self.W

        def load(m, i, j, n):
            # RGB = 0.1 (m + 1) i + 0.3 j, the same at every pixel: no spatial detail
            return np.full((W, W, 4), 0.1 * (m + 1) * i + 0.3 * j, np.float32)
        r = b.measure(LONG, grids, W, load)
        for f in range(6):
            lu, lv = b.face_sides(LONG, f)
            nu, nv = grids[f]
            if nu > 1:
                self.assertAlmostEqual(r["g_u"][f], 0.1 * (f + 1) / (lu / nu), places=5)
                self.assertEqual(r["g_u_from"][f], "measured")
            if nv > 1:
                self.assertAlmostEqual(r["g_v"][f], 0.3 / (lv / nv), places=5)
            self.assertEqual(r["d"][f], 0.0)
        # one sample along an axis: the other axis's value
        self.assertEqual(r["g_u"][0], r["g_v"][0])
        self.assertEqual(r["g_u_from"][0], "v")
        self.assertEqual(r["g_v"][4], r["g_u"][4])
        self.assertEqual(r["g_v_from"][4], "u")

    def test_one_sample_on_both_axes(self):
        import numpy as np
        grids = [(1, 1), (2, 1), (1, 2), (2, 2), (1, 1), (1, 1)]
        W = self.W

        def load(m, i, j, n):
            return np.full((W, W, 3), 1.0 * i + 2.0 * j, np.float32)
        r = b.measure(CUBE, grids, W, load)
        side = 2.0
        gu1, gv2 = 1.0 / (side / 2), 2.0 / (side / 2)
        self.assertAlmostEqual(r["g_u"][1], gu1, places=6)
        self.assertAlmostEqual(r["g_v"][2], gv2, places=6)
        self.assertAlmostEqual(r["g_u"][3], gu1, places=6)
        self.assertAlmostEqual(r["g_v"][3], gv2, places=6)
        # +X: the mean of what the other faces measured (-X u, +Y v, -Y u and v)
        want = (gu1 + gv2 + gu1 + gv2) / 4
        for f in (0, 4, 5):
            self.assertAlmostEqual(r["g_u"][f], want, places=6)
            self.assertAlmostEqual(r["g_v"][f], want, places=6)
            self.assertEqual((r["g_u_from"][f], r["g_v_from"][f]), ("other faces",) * 2)

    def test_spatial_detail(self):
        import numpy as np
        grids = self.grids()
        W = self.W
        ys, xs = np.mgrid[0:W, 0:W]

        def load(m, i, j, n):
            # toward face n: a ramp of 0.05 (n + 1) per pixel along x and 0.02 along y,
            # the same from every sample point: no angular change
            v = 0.05 * (n + 1) * xs + 0.02 * ys
            return np.repeat(v[:, :, None], 3, axis=2)
        r = b.measure(LONG, grids, W, load)
        for f in range(6):
            lu, lv = b.face_sides(LONG, f)
            want = 0.5 * (0.05 * (f + 1) / (lu / W) + 0.02 / (lv / W))
            self.assertAlmostEqual(r["d"][f], want, places=6)
            self.assertEqual(r["g_u"][f], 0.0)
            self.assertEqual(r["g_v"][f], 0.0)

    def test_bad_view(self):
        import numpy as np
        with self.assertRaises(b.BudgetError):
            b.measure(LONG, self.grids(), 8, lambda m, i, j, n: np.zeros((4, 4, 3)))


class MeasureThroughDepth(unittest.TestCase):
    """g through the pilot's depth: views ray-traced here of one plane inside a cube box."""
    W = 16
    PLANE_Z = -0.3

    def views(self, colour):
        """load, load_depth of the plane z = PLANE_Z: colour(X, ray direction) -> RGB where a
        view's ray meets it before its exit face, 0 (and depth +inf) where it does not."""
        import numpy as np
        grids = g.face_samples(CUBE, 4)
        W = self.W
        s = (np.arange(W) + 0.5) / W

        def trace(m, i, j, n):
            e = np.array(g.sample_point_local(CUBE, m, grids, i, j))
            hu, hv = g.face_extent_uv(CUBE, n)
            P = (np.array(g.face_point_local(CUBE, n, 0.5, 0.5)) +
                 np.array(g.face_u(n)) * ((2 * s - 1) * hu)[None, :, None] +
                 np.array(g.face_v(n)) * ((2 * s - 1) * hv)[:, None, None])  # rows: t
            length = np.linalg.norm(P - e, axis=2)
            d = (P - e) / length[:, :, None]
            with np.errstate(divide="ignore", invalid="ignore"):
                t = (self.PLANE_Z - e[2]) / d[:, :, 2]
            hit = np.isfinite(t) & (t > 0) & (t < length)
            X = e + np.where(hit, t, 0.0)[:, :, None] * d
            rgb = np.where(hit[:, :, None], colour(X, d), 0.0)
            return rgb, np.where(hit, t, np.inf)
        return grids, (lambda *v: trace(*v)[0]), (lambda *v: trace(*v)[1])

    def both(self, colour):
        grids, load, load_depth = self.views(colour)
        raw = b.measure(CUBE, grids, self.W, load)
        aligned = b.measure(CUBE, grids, self.W, load, load_depth)
        self.assertFalse(raw["aligned"])
        self.assertTrue(aligned["aligned"])
        return raw, aligned

    def test_texture_is_no_angular_change_through_the_depth(self):
        # a texture fixed on the plane: between sample points the views shift (parallax), and
        # the depth-corrected modes follow the shift; what is left is resampling the 16 x 16
        # views (a texture period of about 4 texels)
        import numpy as np

        def texture(X, d):
            v = 0.5 + 0.4 * np.sin(2.1 * X[:, :, 0]) * np.cos(1.7 * X[:, :, 1])
            return np.repeat(v[:, :, None], 3, axis=2)
        raw, aligned = self.both(texture)
        for f in range(6):
            for key in ("g_u", "g_v"):
                self.assertGreater(raw[key][f], 0.02, (key, f))
                self.assertLess(aligned[key][f], 0.2 * raw[key][f], (key, f, raw, aligned))
        self.assertEqual(aligned["d"], raw["d"])  # detail is measured as before

    def test_view_dependent_change_stays(self):
        # colour by direction only (a mirror-like surface): no alignment removes it (the
        # same surface point from two sample points differs by the change of direction)
        def by_direction(X, d):
            return 0.5 + 0.4 * d
        raw, aligned = self.both(by_direction)
        for f in range(6):
            for key in ("g_u", "g_v"):
                self.assertGreater(aligned[key][f], 0.25 * raw[key][f], (key, f, raw, aligned))
                self.assertGreater(aligned[key][f], 0.03, (key, f))

    def test_aligned_difference_of_one_view_with_itself_is_zero(self):
        import numpy as np

        def texture(X, d):
            return np.repeat((0.5 + 0.4 * np.sin(3.0 * X[:, :, 0]))[:, :, None], 3, axis=2)
        grids, load, load_depth = self.views(texture)
        view = (5, 1, 2, 4)  # from below (-Z) toward the top (+Z): through the plane
        a = (load(*view), load_depth(*view))
        diff = b.aligned_difference(CUBE, grids, self.W, view, view[:3], a,
                                    lambda n: (load(5, 1, 2, n), load_depth(5, 1, 2, n)))
        self.assertTrue(np.isfinite(a[1]).any())
        self.assertLess(float(diff.max()), 1e-9)


if __name__ == "__main__":
    unittest.main()
