"""Unit tests of the capture without Blender: the faces' sample grids, uniform and proportional.

python3 -m unittest -v test_face_samples   (from tests/capture)
"""
import json
import math
import os
import tempfile
import unittest
from unittest import mock

from unit_helpers import CUBE, RECT, close
import test_geometry  # its ViewCamera checks
from cslf_capture import exr
from cslf_capture import geometry as g
from cslf_capture import manifest as mf


BOX821 = {"center": (0.25, -1.0, 2.0), "half_extents": (2.0, 1.0, 0.5)}
GRID821 = [(4, 2), (4, 2), (8, 2), (8, 2), (8, 4), (8, 4)]  # N = 8, proportional


class FaceSamples(unittest.TestCase):
    def setUp(self):
        # the view files of these merges are placeholders: no pixels to read back (the class
        # Integrity below reads real EXRs)
        p = mock.patch.object(exr, "oiio", None)
        p.start()
        self.addCleanup(p.stop)

    """Per-face sample grids (docs/conventions.md, Sample grids)."""

    def test_proportional_rule_example(self):
        # half-extents (2, 1, 0.5), N = 8: +X/-X (u along Y, v along Z) 4 x 2, +Y/-Y (u along
        # X, v along Z) 8 x 2, +Z/-Z (u along X, v along Y) 8 x 4
        self.assertEqual(g.face_samples((2.0, 1.0, 0.5), 8, "proportional"), GRID821)
        self.assertEqual(g.grids_text(GRID821),
                         "+X 4x2, -X 4x2, +Y 8x2, -Y 8x2, +Z 8x4, -Z 8x4")

    def test_uniform_and_cube(self):
        for N in (1, 2, 5, 8):
            self.assertEqual(g.face_samples((2.0, 1.0, 0.5), N, "uniform"), [(N, N)] * 6)
            self.assertEqual(g.face_samples(RECT["half_extents"], N), [(N, N)] * 6)
            for mode in g.FACE_SAMPLES_MODES:  # a cube: N x N either way
                self.assertEqual(g.face_samples(CUBE["half_extents"], N, mode), [(N, N)] * 6)
        self.assertEqual(g.default_face_samples_mode("tight"), "proportional")
        self.assertEqual(g.default_face_samples_mode("cube"), "uniform")
        with self.assertRaises(ValueError):
            g.face_samples((1, 1, 1), 4, "square")
        with self.assertRaises(ValueError):
            g.face_samples((1, 1, 1), 0, "uniform")

    def test_rounding_and_minimum(self):
        # 5 * 1 / 2 = 2.5 rounds up (floor(x + 0.5); Python's round() would give 2);
        # 5 * 0.5 / 2 = 1.25 rounds to 1
        self.assertEqual(g.face_samples((2.0, 1.0, 0.5), 5, "proportional"),
                         [(3, 1), (3, 1), (5, 1), (5, 1), (5, 3), (5, 3)])
        # a very flat box: at least one sample along every side
        self.assertEqual(g.face_samples((1.0, 1e-3, 1.0), 4, "proportional"),
                         [(1, 4), (1, 4), (4, 4), (4, 4), (4, 1), (4, 1)])
        # the fitted tight box of the marker_long test scene, N = 4
        self.assertEqual(g.face_samples((1.02, 0.27, 0.52), 4, "proportional"),
                         [(1, 2), (1, 2), (4, 2), (4, 2), (4, 1), (4, 1)])
        # N is the count along the longest side, and the largest count
        for half in ((2.0, 1.0, 0.5), (0.3, 7.0, 7.0 - 1e-12), (1.0, 1.0, 0.999)):
            for N in range(1, 40):
                fs = g.face_samples(half, N, "proportional")
                self.assertEqual(max(max(x) for x in fs), N)
                for f in range(6):
                    for axis, count in zip((g.axis_of(g.face_u(f)), g.axis_of(g.face_v(f))),
                                           fs[f]):
                        want = max(1, math.floor(N * (2 * half[axis]) / (2 * max(half)) + 0.5))
                        self.assertEqual(count, want)

    def test_face_grid(self):
        self.assertEqual(g.face_grid(3, 4), (3, 3))
        self.assertEqual(g.face_grid((5, 2), 4), (5, 2))
        self.assertEqual(g.face_grid(GRID821, 2), (8, 2))
        self.assertEqual(g.face_grid([[8, 2]] * 6, 2), (8, 2))  # as a manifest holds them
        with self.assertRaises(ValueError):
            g.sample_uv((4, 2), 4, 0)
        with self.assertRaises(ValueError):
            g.sample_uv((4, 2), 0, 2)

    def test_view_indices_of_a_non_uniform_grid(self):
        vs = mf.all_views(GRID821)
        total = 5 * sum(nu * nv for nu, nv in GRID821)
        self.assertEqual(total, 5 * (8 + 8 + 16 + 16 + 32 + 32))
        self.assertEqual(len(vs), total)
        self.assertEqual(g.view_count(GRID821), total)
        self.assertEqual([v["index"] for v in vs], list(range(total)))  # 0..total-1, in order
        self.assertEqual(len({v["name"] for v in vs}), total)
        base, bases = 0, []
        for p in range(30):
            bases.append(base)
            base += GRID821[p // 5][0] * GRID821[p // 5][1]
        for v in vs:
            nu, nv = GRID821[v["m"]]
            self.assertTrue(0 <= v["i"] < nu and 0 <= v["j"] < nv, v["name"])
            self.assertEqual(v["pair"], g.pair_index(v["m"], v["n"]))
            self.assertEqual(v["index"], bases[v["pair"]] + v["j"] * nu + v["i"])
            self.assertEqual(v["index"], mf.view_index(GRID821, v["m"], v["i"], v["j"], v["n"]))
            self.assertEqual(v["name"], "m%d_i%d_j%d_n%d" % (v["m"], v["i"], v["j"], v["n"]))
        # pair 0 (+X, -X) is 4 x 2: i runs fastest; pair 5 (-X, +X) starts after the 5 pairs
        # of +X; pair 10 (+Y, +X) after 10 pairs of 8 views
        self.assertEqual([v["name"] for v in vs[:5]],
                         ["m0_i0_j0_n1", "m0_i1_j0_n1", "m0_i2_j0_n1", "m0_i3_j0_n1",
                          "m0_i0_j1_n1"])
        self.assertEqual(mf.view_index(GRID821, 1, 0, 0, 0), 40)
        self.assertEqual(mf.view_index(GRID821, 2, 0, 0, 0), 80)
        self.assertEqual(mf.view_index(GRID821, 5, 7, 3, 4), total - 1)
        with self.assertRaises(ValueError):  # i >= Nu_m
            mf.view_index(GRID821, 0, 4, 0, 1)
        # uniform: pair N^2 + j N + i
        for v in mf.all_views(3):
            self.assertEqual(v["index"], v["pair"] * 9 + v["j"] * 3 + v["i"])
        # a subset of pairs keeps the whole capture's indices; shards split by them
        sub = mf.all_views(GRID821, [3, 12, 29])
        self.assertEqual(len(sub), 8 + 16 + 32)
        self.assertEqual([v["index"] for v in sub],
                         [v["index"] for v in vs if v["pair"] in (3, 12, 29)])
        parts = [mf.shard_views(vs, k, 7) for k in range(1, 8)]
        self.assertEqual(sorted(v["index"] for p in parts for v in p), list(range(total)))
        self.assertTrue(all(v["index"] % 7 == k for k, p in enumerate(parts) for v in p))

    def test_view_camera_of_a_non_uniform_face(self):
        c, h = BOX821["center"], BOX821["half_extents"]
        # +X (4 x 2, u along +Y, v along +Z), sample (1, 0): u = 1.5 / 4, v = 0.5 / 2
        cam = g.view_camera(BOX821, GRID821, 0, 1, 0, 2)
        want = (c[0] + h[0], c[1] - h[1] + 2 * h[1] * 1.5 / 4, c[2] - h[2] + 2 * h[2] * 0.5 / 2)
        self.assertTrue(close(cam["location"], want), (cam["location"], want))
        # -Z (8 x 4, u along +X, v along -Y), sample (7, 3): u = 7.5 / 8, v = 3.5 / 4
        cam = g.view_camera(BOX821, GRID821, 5, 7, 3, 1)
        want = (c[0] - h[0] + 2 * h[0] * 7.5 / 8, c[1] + h[1] - 2 * h[1] * 3.5 / 4, c[2] - h[2])
        self.assertTrue(close(cam["location"], want), (cam["location"], want))
        self.assertEqual(g.sample_point(BOX821, 5, GRID821, 7, 3), cam["location"])
        # +Y (8 x 2): toward -X the distance is h_x (1 + u-coordinate) (u along -X)
        cam = g.view_camera(BOX821, GRID821, 2, 0, 1, 1)
        self.assertAlmostEqual(cam["distance"], 2 * h[0] * (1 - 0.5 / 8), places=12)
        with self.assertRaises(ValueError):  # i >= Nu of +X
            g.view_camera(BOX821, GRID821, 0, 4, 0, 2)
        # the pixel grid and projection of every pair's corner samples (ViewCamera's checks)
        vc = test_geometry.ViewCamera()
        for m in range(6):
            nu, nv = GRID821[m]
            for n in range(6):
                if m != n:
                    for (i, j) in ((0, 0), (nu - 1, nv - 1), (nu // 2, 0)):
                        vc.check_camera(BOX821, GRID821, m, i, j, n)

    def test_manifest(self):
        box = g.fit_box((-2, -1, -0.5), (2, 1, 0.5), "tight", 0.0)
        self.assertEqual(box["half_extents"], (2.0, 1.0, 0.5))
        fs = g.face_samples(box["half_extents"], 8, "proportional")

        def man(samples, shard=None, pairs=None):
            return mf.new_manifest(box, 8, 4, "float", {}, {"sha256": "00"}, shard, pairs,
                                   None, None, samples)
        a = man(fs)
        self.assertEqual(a["face_samples"], [[4, 2], [4, 2], [8, 2], [8, 2], [8, 4], [8, 4]])
        self.assertEqual(a["angular_resolution"], 8)
        self.assertEqual(a["total_views"], 560)  # 5 (8 + 8 + 16 + 16 + 32 + 32)
        self.assertEqual(len(a["views"]), 560)
        self.assertEqual(json.loads(json.dumps(a))["face_samples"], a["face_samples"])
        self.assertEqual(man(fs, pairs=[0, 29])["total_views"], 8 + 32)
        sh = man(fs, {"k": 2, "m": 3})
        self.assertEqual(sh["total_views"], 560)
        self.assertEqual(len(sh["views"]), 187)  # index % 3 == 1 of 0..559
        self.assertEqual(mf.settings_diff(a, sh), [])
        u = man(None)  # uniform: N x N, always written
        self.assertEqual(u["face_samples"], [[8, 8]] * 6)
        self.assertEqual(u["total_views"], 30 * 64)
        self.assertEqual(mf.settings_diff(u, man([(8, 8)] * 6)), [])
        d = mf.settings_diff(a, u)
        self.assertTrue(any(x.startswith("face_samples: ") for x in d), d)
        # a manifest from before face_samples: N x N
        old = dict(u)
        del old["face_samples"]
        self.assertEqual(mf.settings_diff(old, u), [])
        self.assertTrue(any(x.startswith("face_samples: ") for x in mf.settings_diff(old, a)))
        self.assertEqual(mf.face_samples_of(old), [[8, 8]] * 6)
        with self.assertRaises(mf.ManifestError):  # N is the largest count
            man([(4, 2)] * 6)
        with self.assertRaises(mf.ManifestError):
            man([(8, 0)] + [(8, 8)] * 5)

    def test_merge_of_a_non_uniform_capture(self):
        box = {"center": (0, 0, 0), "half_extents": (1.0, 0.3, 0.5), "mode": "tight",
               "margin": 0.0}
        fs = g.face_samples(box["half_extents"], 3, "proportional")
        self.assertEqual(fs, [(1, 2), (1, 2), (3, 2), (3, 2), (3, 1), (3, 1)])
        with tempfile.TemporaryDirectory() as t:
            dirs = []
            for k in (1, 2, 3):
                d = os.path.join(t, "s%d" % k)
                os.makedirs(os.path.join(d, "views"))
                man = mf.new_manifest(box, 3, 4, "float", {}, {"sha256": "00"},
                                      {"k": k, "m": 3}, None, None, None, fs)
                for v in man["views"]:
                    with open(os.path.join(d, v["file"]), "w") as f:
                        f.write(v["name"])
                mf.write_atomic(os.path.join(d, mf.manifest_name(man["shard"])), man)
                dirs.append(d)
            out = os.path.join(t, "all")
            res = mf.merge(dirs, out, log=lambda s: None)
            self.assertTrue(res["complete"])
            self.assertEqual(res["face_samples"], [list(x) for x in fs])
            self.assertEqual([v["index"] for v in res["views"]], list(range(5 * 22)))
            self.assertEqual(sorted(os.listdir(os.path.join(out, "views"))),
                             sorted(v["name"] + ".exr" for v in mf.all_views(fs)))
            self.assertFalse(any(v["m"] in (0, 1) and v["i"] > 0 for v in res["views"]))
            # a shard with other face samples does not merge
            other = mf.new_manifest(box, 3, 4, "float", {}, {"sha256": "00"},
                                    {"k": 3, "m": 3}, None, None, None, None)
            mf.write_atomic(os.path.join(dirs[2], mf.manifest_name(other["shard"])), other)
            with self.assertRaises(mf.ManifestError) as cm:
                mf.merge(dirs, os.path.join(t, "bad"), log=lambda s: None)
            self.assertIn("face_samples", str(cm.exception))


if __name__ == "__main__":
    unittest.main()
