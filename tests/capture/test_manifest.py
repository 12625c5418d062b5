"""Unit tests of the capture without Blender: the manifest: planned views, shards, pairs, resume
checks, merge (manifest.py).

python3 -m unittest -v test_manifest   (from tests/capture)
"""
import json
import os
import tempfile
import unittest
from unittest import mock

import unit_helpers  # noqa: F401 - puts cslf_capture on sys.path
from cslf_capture import exr, limits
from cslf_capture.errors import CaptureError
from cslf_capture import geometry as g
from cslf_capture import manifest as mf


class Manifest(unittest.TestCase):
    def setUp(self):
        # the view files of these merges are placeholders: no pixels to read back (the class
        # Integrity below reads real EXRs)
        p = mock.patch.object(exr, "oiio", None)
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
        for bad in (2, 63, 0, -4, limits.MAX_ENVIRONMENT_WIDTH + 2):
            with self.assertRaises(CaptureError) as cm:
                mf.environment_info(bad)
            self.assertIn("the environment map's width must be even", str(cm.exception))
        self.assertEqual(mf.environment_info(limits.MAX_ENVIRONMENT_WIDTH)["height"],
                         limits.MAX_ENVIRONMENT_WIDTH // 2)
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
                self.assertEqual([sorted(os.listdir(os.path.join(d, "views")))
                                 for d in dirs], before)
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

    def test_merge_baked_view(self):
        # every shard bakes the same table (baked_view.py); the merge copies the first part's
        box = g.fit_box((-1, -1, -1), (1, 1, 1))
        baked = {"file": "baked_view.f32", "edge": 65, "sha256": "00"}
        with tempfile.TemporaryDirectory() as t:
            dirs = []
            for k in (1, 2):
                d = os.path.join(t, "s%d" % k)
                os.makedirs(os.path.join(d, "views"))
                render = {"colour_management": {"view_transform": "ACES 2.0",
                                                "baked_view": dict(baked, sha256=str(k))}}
                man = mf.new_manifest(box, 1, 8, "float", render, {"sha256": "00"},
                                      {"k": k, "m": 2}, [3])
                for v in man["views"]:
                    with open(os.path.join(d, v["file"]), "w") as f:
                        f.write(v["name"])
                mf.write_atomic(os.path.join(d, mf.manifest_name(man["shard"])), man)
                dirs.append(d)
            with self.assertRaises(mf.ManifestError) as cm:
                mf.merge(dirs, os.path.join(t, "bad"), log=lambda s: None)
            self.assertIn(os.path.join(dirs[0], "baked_view.f32"), str(cm.exception))
            self.assertIn("the baked view table is missing", str(cm.exception))
            self.assertFalse(os.path.exists(os.path.join(t, "bad")))  # refused before copying
            with open(os.path.join(dirs[0], "baked_view.f32"), "w") as f:
                f.write("table")
            out = os.path.join(t, "all")
            res = mf.merge(dirs, out, log=lambda s: None)
            self.assertEqual(res["render"]["colour_management"]["baked_view"]["sha256"], "1")
            with open(os.path.join(out, "baked_view.f32")) as f:
                self.assertEqual(f.read(), "table")

    def test_json_is_plain(self):
        man = self._man()
        s = json.dumps(man)
        self.assertIn('"format": "cslf-capture"', s)
        self.assertEqual(man["image"]["channels"], ["R", "G", "B", "A", "Z"])


if __name__ == "__main__":
    unittest.main()
