"""Unit tests of the pure capture modules (no Blender): python3 -m unittest."""
import errno
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest
from unittest import mock

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "blender_capture"))

from cslf_capture import geometry as g  # noqa: E402
from cslf_capture import integrity  # noqa: E402
from cslf_capture import manifest as mf  # noqa: E402

CUBE = {"center": (0.5, -2.0, 3.0), "half_extents": (1.5, 1.5, 1.5)}
RECT = {"center": (0.1, 0.2, -0.3), "half_extents": (2.0, 0.75, 0.4)}


def close(a, b, eps=1e-9):
    return all(abs(x - y) <= eps * max(1.0, abs(x), abs(y)) for x, y in zip(a, b))


class FaceTable(unittest.TestCase):
    def test_order_and_axes(self):
        self.assertEqual([g.face_name(f) for f in range(6)], ["+X", "-X", "+Y", "-Y", "+Z", "-Z"])
        self.assertEqual(g.face_u(0), (0, 1, 0))
        self.assertEqual(g.face_v(5), (0, -1, 0))
        for f in range(6):
            self.assertEqual(g.cross(g.face_u(f), g.face_v(f)), g.face_normal(f))

    def test_pairs(self):
        self.assertEqual(g.pair_index(0, 1), 0)
        self.assertEqual(g.pair_index(0, 2), 1)
        self.assertEqual(g.pair_index(5, 4), 29)
        seen = set()
        for m in range(6):
            for n in range(6):
                if m != n:
                    p = g.pair_index(m, n)
                    self.assertEqual(g.pair_faces(p), (m, n))
                    seen.add(p)
        self.assertEqual(seen, set(range(30)))
        with self.assertRaises(ValueError):
            g.pair_index(2, 2)

    def test_uv_roundtrip(self):
        for box in (CUBE, RECT):
            h = box["half_extents"]
            for f in range(6):
                for (u, v) in ((0.0, 0.0), (1.0, 0.25), (0.3, 0.9)):
                    q = g.face_point_local(h, f, u, v)
                    self.assertTrue(close(g.face_uv_local(h, f, q), (u, v)))
                    k = g.FACES[f][1]
                    self.assertEqual(q[k], g.FACES[f][2] * h[k])  # exactly on the plane

    def test_sample_points(self):
        p = g.sample_point(CUBE, 0, 4, 0, 3)
        # face +X: u along +Y, v along +Z
        self.assertTrue(close(p, (0.5 + 1.5, -2.0 + (-1.5 + 3.0 * 0.125), 3.0 + (-1.5 + 3.0 * 0.875))))


class ViewCamera(unittest.TestCase):
    def check_camera(self, box, N, m, i, j, n, W=16):
        """N: an int (N x N on every face) or the six faces' (Nu, Nv)."""
        c = g.view_camera(box, N, m, i, j, n)
        X, Y, Z = c["axes"]
        # proper rotation
        self.assertTrue(close(g.cross(X, Y), Z))
        e = c["location"]
        d = c["distance"]
        hu, hv = g.face_extent_uv(box["half_extents"], n)
        # frame spans face n exactly, and the Blender parameters reproduce it
        x0, x1, y0, y1 = c["frame"]
        big = hu if c["sensor_fit"] == "HORIZONTAL" else hv
        ext = d * c["sensor"] / c["lens"]
        self.assertAlmostEqual(ext, 2 * big, places=9)
        self.assertAlmostEqual(c["shift_x"] * ext, 0.5 * (x0 + x1), places=9)
        self.assertAlmostEqual(c["shift_y"] * ext, 0.5 * (y0 + y1), places=9)
        ax, ay = c["pixel_aspect"]
        self.assertGreaterEqual(min(ax, ay), 1.0)
        self.assertAlmostEqual((x1 - x0) / (y1 - y0), ax / ay, places=9)
        # each pixel centre, seen through the camera, lands on face n's cell centre
        for (x, y) in ((0, 0), (W - 1, 0), (3, W - 1), (W // 2, W // 3)):
            cam_x = x0 + (x + 0.5) / W * (x1 - x0)
            cam_y = y1 - (y + 0.5) / W * (y1 - y0)  # row 0 at the top
            p = g.add(e, g.add(g.scale(X, cam_x), g.add(g.scale(Y, cam_y), g.scale(Z, -d))))
            self.assertTrue(close(p, g.view_pixel_target(box, n, W, x, y), 1e-9),
                            (m, i, j, n, x, y))
            px, py, dist = g.project_to_view(box, N, m, i, j, n, W, p)
            self.assertAlmostEqual(px, x + 0.5, places=7)
            self.assertAlmostEqual(py, y + 0.5, places=7)
            self.assertAlmostEqual(dist, g.norm(g.sub(p, e)), places=9)
            f = g.ray_distance_factor(box, N, m, i, j, n, W, x, y)
            self.assertAlmostEqual(f, dist / d, places=9)

    def test_all_views_small(self):
        for box in (CUBE, RECT):
            for m in range(6):
                for n in range(6):
                    if m != n:
                        for (i, j) in ((0, 0), (1, 2), (2, 2)):
                            self.check_camera(box, 3, m, i, j, n)

    def test_near_edge(self):
        # N = 64: the sample next to the shared edge is 1/64 of a half-extent from face n
        for box in (CUBE, RECT):
            h = box["half_extents"]
            c = g.view_camera(box, 64, 0, 63, 10, 2)   # +X, u -> +Y edge, toward +Y
            self.assertAlmostEqual(c["distance"], h[1] / 64, places=12)
            self.assertGreater(c["sensor"] / c["lens"], 100)  # FOV close to 180 degrees
            self.assertGreaterEqual(c["lens"], 1.0)          # Blender's minimum lens
            self.check_camera(box, 64, 0, 63, 10, 2)
            self.check_camera(box, 64, 4, 0, 0, 1)
            self.check_camera(box, 64, 5, 63, 63, 3)

    def test_camera_up_is_minus_v(self):
        c = g.view_camera(CUBE, 2, 3, 0, 0, 2)
        self.assertEqual(c["axes"][0], g.face_u(2))
        self.assertEqual(c["axes"][1], g.scale(g.face_v(2), -1.0))
        self.assertEqual(c["axes"][2], g.scale(g.face_normal(2), -1.0))


class FitBox(unittest.TestCase):
    def test_cube(self):
        b = g.fit_box((-1, -2, 0), (1, 2, 1), "cube", 0.01)
        self.assertEqual(b["center"], (0.0, 0.0, 0.5))
        self.assertTrue(close(b["half_extents"], (2.04, 2.04, 2.04)))

    def test_tight(self):
        b = g.fit_box((-1, -2, 0), (1, 2, 1), "tight", 0.01)
        self.assertTrue(close(b["half_extents"], (1.04, 2.04, 0.54)))
        flat = g.fit_box((-1, -1, 0), (1, 1, 0), "tight", 0.01)
        self.assertGreater(flat["half_extents"][2], 0.0)

    def test_bad(self):
        with self.assertRaises(ValueError):
            g.fit_box((0, 0, 0), (1, 1, 1), "sphere")


class TruthCamera(unittest.TestCase):
    def test_centre_and_fov(self):
        v = {"eye": [0, -4, 0], "target": [0, 0, 0], "up": [0, 0, 1], "fov_deg": 90,
             "width": 4, "height": 2}
        d = g.truth_pixel_dir(v, 0, 0)
        # top-left pixel: left (-x), up (+z)
        self.assertLess(d[0], 0)
        self.assertGreater(d[2], 0)
        self.assertAlmostEqual(d[1], 1.0)
        self.assertAlmostEqual(d[2], 0.5)  # (1 - 2*0.5/2) * tan(45)
        self.assertAlmostEqual(d[0], -0.75 * 2)  # (2*0.5/4 - 1) * 1 * 4/2


class Manifest(unittest.TestCase):
    def setUp(self):
        # the view files of these merges are placeholders: no pixels to read back (the class
        # Integrity below reads real EXRs)
        p = mock.patch.object(integrity, "oiio", None)
        p.start()
        self.addCleanup(p.stop)

    def test_views(self):
        vs = mf.all_views(2)
        self.assertEqual(len(vs), 6 * 4 * 5)
        names = [v["name"] for v in vs]
        self.assertEqual(len(set(names)), len(names))
        self.assertEqual(names[0], "m0_i0_j0_n1")
        self.assertEqual(vs[7]["name"], "m0_i1_j1_n2")  # pair 1 (+X, +Y), j = 1, i = 1
        for k, v in enumerate(vs):
            self.assertEqual(v["index"], mf.view_index(2, v["m"], v["i"], v["j"], v["n"]))
            # the listing order is the global view index, pair N^2 + j N + i when uniform
            self.assertEqual(v["index"], k)
            self.assertEqual(v["index"], v["pair"] * 4 + v["j"] * 2 + v["i"])
            self.assertEqual(v["file"], "views/%s.exr" % v["name"])
            self.assertNotEqual(v["m"], v["n"])

    def test_shards(self):
        vs = mf.all_views(3)
        parts = [mf.shard_views(vs, k, 7) for k in range(1, 8)]
        allnames = [v["name"] for p in parts for v in p]
        self.assertEqual(sorted(allnames), sorted(v["name"] for v in vs))
        self.assertEqual(mf.parse_shard("2/8"), (2, 8))
        for bad in ("0/3", "4/3", "x", "1/0"):
            with self.assertRaises(mf.ManifestError):
                mf.parse_shard(bad)

    def _man(self, shard=None, samples=4):
        box = g.fit_box((-1, -1, -1), (1, 1, 1))
        return mf.new_manifest(box, 2, 8, "float", {"cycles": {"samples": samples}},
                               {"file": "a.blend", "sha256": "00"}, shard)

    def test_settings_diff(self):
        a, b = self._man(), self._man(samples=5)
        self.assertEqual(mf.settings_diff(a, self._man()), [])
        d = mf.settings_diff(a, b)
        self.assertEqual(len(d), 1)
        self.assertIn("render.cycles.samples", d[0])
        s1 = self._man({"k": 1, "m": 2})
        self.assertEqual(mf.settings_diff(a, s1), [])  # shards of the same capture agree

    def test_colour_config_location_is_not_a_setting(self):
        # farm nodes keep the same build's config.ocio in other folders; the view transform is
        # a setting
        def man(config, view="AgX"):
            cm = {"view_transform": view, "ocio_config": config,
                  "ocio_config_sha256": "ab", "blender_version": "4.5.3 LTS"}
            return mf.new_manifest(g.fit_box((-1, -1, -1), (1, 1, 1)), 2, 8, "float",
                                   {"colour_management": cm}, {"sha256": "00"}, None)
        a = man("/opt/blender/4.5/datafiles/colormanagement/config.ocio")
        self.assertEqual(mf.settings_diff(a, man("/home/n/bpy/4.5/datafiles/config.ocio")), [])
        d = mf.settings_diff(a, man("/opt/x/config.ocio", view="Filmic"))
        self.assertEqual(len(d), 1)
        self.assertIn("render.colour_management.view_transform", d[0])

    def test_write_read_merge(self):
        with tempfile.TemporaryDirectory() as t:
            dirs = []
            for k in (1, 2):
                d = os.path.join(t, "s%d" % k)
                os.makedirs(os.path.join(d, "views"))
                man = self._man({"k": k, "m": 2})
                for v in man["views"]:
                    with open(os.path.join(d, v["file"]), "w") as f:
                        f.write(v["name"])
                    v["done"] = True
                mf.write_atomic(os.path.join(d, mf.manifest_name(man["shard"])), man)
                dirs.append(d)
            out = os.path.join(t, "all")
            res = mf.merge(dirs, out, log=lambda s: None)
            self.assertTrue(res["complete"])
            self.assertEqual(len(res["views"]), 120)
            back = mf.read(os.path.join(out, "manifest.json"))
            self.assertEqual(back["views"][5]["name"], "m0_i1_j0_n2")
            with open(os.path.join(out, "views", "m3_i1_j0_n5.exr")) as f:
                self.assertEqual(f.read(), "m3_i1_j0_n5")
            # one shard only: missing views is an error
            with self.assertRaises(mf.ManifestError) as cm:
                mf.merge(dirs[:1], os.path.join(t, "bad"), log=lambda s: None)
            self.assertIn("missing", str(cm.exception))
            # inconsistent shard: an error naming the setting
            other = self._man({"k": 2, "m": 2}, samples=9)
            mf.write_atomic(os.path.join(dirs[1], mf.manifest_name(other["shard"])), other)
            with self.assertRaises(mf.ManifestError) as cm:
                mf.merge(dirs, os.path.join(t, "bad2"), log=lambda s: None)
            self.assertIn("samples", str(cm.exception))

    def test_pairs(self):
        self.assertEqual(mf.parse_pairs("-Y:+Y"), [g.pair_index(3, 2)])
        self.assertEqual(mf.parse_pairs("3:2, +x:-z,0:1"), [0, 4, 17])
        for bad, why in (("-Y", "not M:N"), ("-Y:-Y", "with itself"), ("+W:+X", "not a face"),
                         ("0:6", "not a face"), ("3:2,-Y:+Y", "listed twice")):
            with self.assertRaises(mf.ManifestError) as cm:
                mf.parse_pairs(bad)
            self.assertIn(why, str(cm.exception))
        vs = mf.all_views(2, [17, 4])
        self.assertEqual(len(vs), 8)
        self.assertEqual({v["pair"] for v in vs}, {4, 17})
        for v in vs:  # the index stays the whole capture's, so shards of a subset are disjoint
            self.assertEqual(v["index"], mf.view_index(2, v["m"], v["i"], v["j"], v["n"]))
        box = g.fit_box((-1, -1, -1), (1, 1, 1))
        man = mf.new_manifest(box, 2, 8, "float", {}, {"sha256": "00"}, None, [17, 4], (0.5, 0, 1))
        self.assertEqual(man["captured_pairs"], [4, 17])
        self.assertEqual(man["world_colour"], [0.5, 0.0, 1.0])
        self.assertEqual(man["total_views"], 8)
        self.assertEqual(len(man["views"]), 8)
        # Other pairs are another capture; a manifest from before captured_pairs is all 30.
        whole = self._man()
        self.assertEqual(whole["captured_pairs"], list(range(30)))
        self.assertIsNone(whole["world_colour"])
        self.assertTrue(any("captured_pairs" in d for d in mf.settings_diff(whole, man)))
        old = dict(whole)
        del old["captured_pairs"]
        self.assertEqual(mf.settings_diff(old, whole), [])

    def test_merge_of_a_pairs_capture(self):
        with tempfile.TemporaryDirectory() as t:
            box = g.fit_box((-1, -1, -1), (1, 1, 1))
            dirs = []
            for k in (1, 2):
                d = os.path.join(t, "s%d" % k)
                os.makedirs(os.path.join(d, "views"))
                man = mf.new_manifest(box, 2, 8, "float", {}, {"sha256": "00"},
                                      {"k": k, "m": 2}, [3, 17])
                for v in man["views"]:
                    with open(os.path.join(d, v["file"]), "w") as f:
                        f.write(v["name"])
                mf.write_atomic(os.path.join(d, mf.manifest_name(man["shard"])), man)
                dirs.append(d)
            res = mf.merge(dirs, os.path.join(t, "all"), log=lambda s: None)
            self.assertTrue(res["complete"])
            self.assertEqual(len(res["views"]), 8)
            self.assertEqual(res["captured_pairs"], [3, 17])

    def test_environment_settings(self):
        self.assertEqual(mf.environment_info(64), {"file": "environment.exr", "width": 64,
                                                   "height": 32})
        self.assertIsNone(mf.environment_info(None))
        for bad in (2, 63, 0, -4, 8194):
            with self.assertRaises(mf.ManifestError):
                mf.environment_info(bad)
        self.assertEqual(mf.environment_info(8192)["height"], 4096)
        uniform, hdri = (0.1, 0.2, 0.3), None
        self.assertFalse(mf.wants_environment("auto", uniform))
        self.assertTrue(mf.wants_environment("auto", hdri))
        self.assertTrue(mf.wants_environment("always", uniform))
        self.assertFalse(mf.wants_environment("never", hdri))
        with self.assertRaises(mf.ManifestError):
            mf.wants_environment("sometimes", hdri)
        box = g.fit_box((-1, -1, -1), (1, 1, 1))

        def man(env, shard=None):
            return mf.new_manifest(box, 2, 8, "float", {}, {"sha256": "00"}, shard, None,
                                   None, env)
        a = man(64)
        self.assertEqual(a["environment"]["width"], 64)
        self.assertIsNone(self._man()["environment"])
        self.assertEqual(mf.settings_diff(a, man(64)), [])
        self.assertEqual(mf.settings_diff(a, man(64, {"k": 2, "m": 3})), [])
        d = mf.settings_diff(a, man(32))
        self.assertIn("environment.width: 64 != 32", d)
        self.assertTrue(any(x.startswith("environment: ") for x in mf.settings_diff(a, man(None))))
        old = dict(man(None))
        del old["environment"]  # a manifest from before the environment map: none
        self.assertEqual(mf.settings_diff(old, man(None)), [])
        self.assertTrue(mf.renders_environment(a))
        self.assertTrue(mf.renders_environment(man(64, {"k": 1, "m": 3})))
        self.assertFalse(mf.renders_environment(man(64, {"k": 2, "m": 3})))
        self.assertFalse(mf.renders_environment(man(None)))

    def test_merge_environment(self):
        box = g.fit_box((-1, -1, -1), (1, 1, 1))
        with tempfile.TemporaryDirectory() as t:
            dirs = []
            for k in (1, 2):
                d = os.path.join(t, "s%d" % k)
                os.makedirs(os.path.join(d, "views"))
                man = mf.new_manifest(box, 1, 8, "float", {}, {"sha256": "00"},
                                      {"k": k, "m": 2}, [3], None, 16)
                for v in man["views"]:
                    with open(os.path.join(d, v["file"]), "w") as f:
                        f.write(v["name"])
                mf.write_atomic(os.path.join(d, mf.manifest_name(man["shard"])), man)
                dirs.append(d)
            # shard 1 has not rendered it (yet): the merge says so, and a moving merge has
            # moved nothing yet
            before = [sorted(os.listdir(os.path.join(d, "views"))) for d in dirs]
            self.assertEqual(sum(len(b) for b in before), 1)  # pair 3 at N = 1: one view
            for move in (False, True):
                with self.assertRaises(mf.ManifestError) as cm:
                    mf.merge(dirs, os.path.join(t, "bad"), move=move, log=lambda s: None)
                self.assertIn("environment.exr", str(cm.exception))
                self.assertIn("shard 1", str(cm.exception))
                self.assertEqual([sorted(os.listdir(os.path.join(d, "views"))) for d in dirs], before)
            with open(os.path.join(dirs[0], "environment.exr"), "w") as f:
                f.write("env")
            for move in (False, True):
                out = os.path.join(t, "all%d" % move)
                res = mf.merge(dirs[::-1], out, move=move, log=lambda s: None)
                self.assertTrue(res["complete"])
                self.assertEqual(res["environment"], {"file": "environment.exr", "width": 16,
                                                      "height": 8})
                with open(os.path.join(out, "environment.exr")) as f:
                    self.assertEqual(f.read(), "env")
                self.assertEqual(os.path.exists(os.path.join(dirs[0], "environment.exr")),
                                 not move)
                self.assertEqual(sorted(os.listdir(out)), ["environment.exr", "manifest.json",
                                                           "views"])
                if move:
                    break
                # the merged capture merges into itself as well
                mf.merge([out], out, log=lambda s: None)
                self.assertTrue(os.path.exists(os.path.join(out, "environment.exr")))

    def test_json_is_plain(self):
        man = self._man()
        s = json.dumps(man)
        self.assertIn('"format": "cslf-capture"', s)
        self.assertEqual(man["image"]["channels"], ["R", "G", "B", "A", "Z"])


BOX821 = {"center": (0.25, -1.0, 2.0), "half_extents": (2.0, 1.0, 0.5)}
GRID821 = [(4, 2), (4, 2), (8, 2), (8, 2), (8, 4), (8, 4)]  # N = 8, proportional


class FaceSamples(unittest.TestCase):
    def setUp(self):
        # the view files of these merges are placeholders: no pixels to read back (the class
        # Integrity below reads real EXRs)
        p = mock.patch.object(integrity, "oiio", None)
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
        vc = ViewCamera()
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


def write_view(path, W=4, value=0.5, z=2.0):
    """A real view EXR (R, G, B, A half, Z float), as the capture writes it."""
    import numpy as np
    import OpenImageIO as oiio
    spec = oiio.ImageSpec(W, W, 5, oiio.HALF)
    spec.channelnames = ("R", "G", "B", "A", "Z")
    spec.channelformats = (oiio.TypeDesc(oiio.HALF),) * 4 + (oiio.TypeDesc(oiio.FLOAT),)
    spec.attribute("compression", "zip")
    data = np.full((W, W, 5), value, dtype=np.float32)
    data[:, :, 3] = 1.0
    data[:, :, 4] = z
    out = oiio.ImageOutput.create(path)
    assert out.open(path, spec) and out.write_image(data), oiio.geterror()
    out.close()
    return integrity.file_record(path)


@unittest.skipIf(integrity.oiio is None, "needs OpenImageIO and numpy in this Python "
                 "(Debian: python3-openimageio python3-numpy)")
class Integrity(unittest.TestCase):
    """Views' size and CRC-32 records, read-back, the merge's checks, a full disk."""

    def _capture(self, d, shard=None, W=4):
        box = g.fit_box((-1, -1, -1), (1, 1, 1))
        man = mf.new_manifest(box, 1, W, "float", {"cycles": {"samples": 1}},
                              {"file": "a.blend", "sha256": "00"}, shard)
        os.makedirs(os.path.join(d, "views"), exist_ok=True)
        for k, v in enumerate(man["views"]):
            integrity.set_record(v, write_view(os.path.join(d, v["file"]), W, 0.01 * k))
            v["done"] = True
        man["complete"] = True
        mf.write_atomic(os.path.join(d, mf.manifest_name(man["shard"])), man)
        return man

    def test_record_is_zlib_crc32_and_size(self):
        with tempfile.TemporaryDirectory() as t:
            p = os.path.join(t, "x")
            with open(p, "wb") as f:
                f.write(b"123456789")
            self.assertEqual(integrity.file_record(p), (9, 0xCBF43926))  # the CRC-32 check value

    def test_resume_checks_sizes_and_verify_reads_back(self):
        with tempfile.TemporaryDirectory() as t:
            man = self._capture(t)
            old = {v["name"]: v for v in man["views"]}
            views = {v["name"]: os.path.join(t, v["file"]) for v in man["views"]}
            names = sorted(views)
            with open(views[names[0]], "wb") as f:
                f.write(b"7 bytes")                       # overwritten
            with open(views[names[1]], "r+b") as f:
                f.truncate(40)                            # truncated
            os.remove(views[names[2]])                    # deleted
            with open(views[names[3]], "r+b") as f:       # same size, other bytes
                f.seek(-3, 2)
                f.write(b"\x5a\x5a\x5a")
            # a view with no record (finished after the manifest's last write)
            del old[names[4]]["bytes"], old[names[4]]["crc32"]
            fresh = json.loads(json.dumps(man))
            logs = []
            done, damaged, unrec = integrity.check_views(fresh, t, old, False, logs.append)
            self.assertEqual(sorted(n for n, _ in damaged), names[:2])
            self.assertIn("the file is 7 bytes, the manifest records", dict(damaged)[names[0]])
            self.assertEqual((done, unrec), (27, 1))
            self.assertFalse(os.path.exists(views[names[0]]))  # removed: rendered again
            rec = {v["name"]: v for v in fresh["views"]}
            self.assertEqual((rec[names[4]]["bytes"], rec[names[4]]["crc32"]),
                             integrity.file_record(views[names[4]]))
            self.assertTrue(rec[names[3]]["done"])  # the size matches: found by --verify only
            done, damaged, _ = integrity.check_views(fresh, t, rec, True, logs.append)
            self.assertEqual([n for n, _ in damaged], [names[3]])
            self.assertIn("CRC-32", damaged[0][1])
            self.assertEqual(done, 26)
            # a file that is whole but holds NaN colour: found on read-back
            write_view(views[names[5]], 4, float("nan"))
            del rec[names[5]]["bytes"], rec[names[5]]["crc32"]
            _, damaged, _ = integrity.check_views(fresh, t, rec, False, logs.append)
            self.assertEqual([n for n, _ in damaged], [names[5]])
            self.assertIn("NaN/Inf value(s) in channel R", damaged[0][1])

    def test_merge_reads_the_shards_views_back(self):
        with tempfile.TemporaryDirectory() as t:
            a, b = os.path.join(t, "a"), os.path.join(t, "b")
            m1 = self._capture(a, {"k": 1, "m": 2})
            self._capture(b, {"k": 2, "m": 2})
            bad = os.path.join(a, m1["views"][0]["file"])
            with open(bad, "r+b") as f:
                f.truncate(10)
            with self.assertRaises(mf.ManifestError) as cm:
                mf.merge([a, b], os.path.join(t, "out"), log=lambda s: None)
            e = str(cm.exception)
            self.assertIn("1 of them damaged", e)
            self.assertIn(bad, e)
            self.assertIn("shard(s) 1/2 again with --verify", e)
            self.assertFalse(os.path.exists(os.path.join(t, "out", "manifest.json")))
            # another good copy of the view (a re-queued task's) is taken instead
            c = os.path.join(t, "c")
            self._capture(c, {"k": 1, "m": 2})
            logs = []
            out = mf.merge([a, b, c], os.path.join(t, "out"), log=logs.append)
            self.assertTrue(out["complete"])
            self.assertTrue(any("damaged" in s and bad in s for s in logs), logs)
            for v in out["views"]:
                self.assertEqual((v["bytes"], v["crc32"]),
                                 integrity.file_record(os.path.join(t, "out", v["file"])))

    def test_full_disk_leaves_the_manifest_as_it_was(self):
        if os.geteuid() != 0 or not shutil.which("mount"):
            self.skipTest("needs root to mount a small tmpfs")
        with tempfile.TemporaryDirectory() as t:
            r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", t],
                               stderr=subprocess.PIPE, text=True)
            if r.returncode != 0:
                self.skipTest("cannot mount a tmpfs here: %s" % r.stderr.strip())
            try:
                path = os.path.join(t, "manifest.json")
                mf.write_atomic(path, {"format": "cslf-capture", "small": True})
                with open(path) as f:
                    before = f.read()
                with self.assertRaises(mf.ManifestError) as cm:
                    mf.write_atomic(path, {"format": "cslf-capture", "big": "x" * 200000})
                e = str(cm.exception)
                self.assertIn("no space left", e)
                self.assertIn(t, e)
                self.assertRegex(e, r"has \d+ bytes.* free")
                self.assertIsInstance(cm.exception.__cause__, OSError)
                self.assertEqual(cm.exception.__cause__.errno, errno.ENOSPC)
                with open(path) as f:
                    self.assertEqual(f.read(), before)
                self.assertEqual(os.listdir(t), ["manifest.json"])  # no temporary left
            finally:
                subprocess.run(["umount", t])


if __name__ == "__main__":
    unittest.main()
