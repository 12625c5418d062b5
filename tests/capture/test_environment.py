"""Headless Blender tests of the capture (label 'blender'): the environment map.

Run one group:  /usr/bin/python3 -m unittest -v test_environment.Environment   (from tests/capture)
Needs Blender 3.4+ on PATH (or $BLENDER) and OpenImageIO + numpy in this Python.
"""
import math
import os
import shutil
import sys
import tempfile
import unittest

import numpy as np
import OpenImageIO as oiio

from blender_helpers import BLENDER, CLI, HERE, build_scene, capture, read_exr, run
from cslf_capture import manifest as mf
from scenes import HDRI_H, HDRI_W, hdri_pixels


def direction_colours(W, H):
    """The colour 0.5 d + 0.5 of scenes.direction_world at every pixel of a W x H environment
    map, d the direction the convention gives the pixel (docs/capture.md): column x, row r
    from the top, u = (x + 0.5) / W, v = 1 - (r + 0.5) / H, u = 0.5 - atan2(d.y, d.x) / (2 pi),
    v = 0.5 + asin(d.z) / pi. Rows top to bottom (H x W x 3)."""
    u = (np.arange(W) + 0.5) / W
    v = 1.0 - (np.arange(H) + 0.5) / H
    lon = (0.5 - u) * 2.0 * math.pi
    lat = (v - 0.5) * math.pi
    d = np.stack(np.broadcast_arrays(np.cos(lat)[:, None] * np.cos(lon)[None, :],
                                     np.cos(lat)[:, None] * np.sin(lon)[None, :],
                                     np.sin(lat)[:, None]), axis=-1)
    return 0.5 * d + 0.5


class Environment(unittest.TestCase):
    """--environment: the world alone as an equirectangular environment.exr (its pixels
    against the convention, the manifest key, auto/never, resume, settings, shards, merge)."""

    ENV = ["--angular", "1", "--spatial", "8", "--samples", "4", "--seed", "1",
           "--environment-size", "64"]

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="cslf_env_")
        cls.blend = os.path.join(cls.tmp, "dirworld.blend")
        build_scene("marker_dirworld", cls.blend)
        cls.out = os.path.join(cls.tmp, "cap")
        cls.proc = capture(cls.blend, cls.out, *cls.ENV)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_environment_map_follows_the_convention(self):
        man = mf.read(os.path.join(self.out, "manifest.json"))
        self.assertTrue(man["complete"])
        self.assertIsNone(man["world_colour"])
        self.assertEqual(man["environment"], {"file": "environment.exr", "width": 64, "height": 32})
        self.assertIn("environment map 64 x 32 (equirectangular, the world only): rendering",
                      self.proc.stdout)
        self.assertRegex(self.proc.stdout, r"environment map done in \d+\.\d+ s")
        # and the view transform's table where the config needs one (Blender 5.0)
        baked = ["baked_view.f32"] if man["render"]["colour_management"]["baked_view"] else []
        self.assertEqual(sorted(os.listdir(self.out)), baked + [
                         "environment.exr", "manifest.json", "views"])
        px, spec = read_exr(os.path.join(self.out, "environment.exr"))
        self.assertEqual((spec.width, spec.height), (64, 32))
        self.assertEqual(list(spec.channelnames), ["R", "G", "B"])
        self.assertEqual(spec.get_string_attribute("cycles.ViewLayer.samples"), "4")
        err = np.abs(px[:, :, :3] - direction_colours(64, 32)).max(axis=2)
        print("\nenvironment map against 0.5 d + 0.5: mean %.4f, max %.4f (render %s)"
              % (err.mean(), err.max(), man["timing"].get("environment_s")))
        # Measured with Blender 3.4.1 (4 samples, seeds 1..5): mean 0.0052, max 0.016..0.018,
        # poles included: the residue is the pixel filter's spread of directions seen with 4
        # samples. Shifting the expected directions by half a pixel raises the mean to 0.015
        # (along u) or 0.021 (along v), a wrong orientation gives errors near 1; the marker
        # (emission 20) 0.37 from the camera would show if objects were not hidden.
        self.assertLess(err.mean(), 0.01)
        self.assertLess(err.max(), 0.035)
        # the convention's landmarks: the centre looks along +X, u = 0.25 along +Y, top is +Z
        self.assertGreater(px[15:17, 31:33, 0].min(), 0.97)
        self.assertGreater(px[15:17, 15:17, 1].min(), 0.97)
        self.assertGreater(px[0, :, 2].min(), 0.97)

    def test_packer_stores_the_map(self):
        pack = os.environ.get("CSLF_PACK")
        if not pack:
            self.skipTest("CSLF_PACK (cslf-pack) not given")
        f = os.path.join(self.tmp, "env.cslf")
        p = run([pack, self.out, "-o", f, "--codec", "rgba8"])
        self.assertIn("environment map 64x32, RGB half float", p.stdout)
        p = run([pack, "info", f])
        self.assertIn("environment: 64x32 equirectangular, RGB half float, 12288 bytes", p.stdout)
        un = os.path.join(self.tmp, "unpacked")
        run([pack, "unpack", f, "-o", un])
        a, _ = read_exr(os.path.join(self.out, "environment.exr"))
        b, _ = read_exr(os.path.join(un, "environment.exr"))
        # half precision: 11 significant bits
        self.assertLess(np.abs(a[:, :, :3] - b[:, :, :3]).max(), 1e-3)

    def test_hdri_comes_out_as_itself(self):
        # Blender's environment-texture convention is the map's: a world that is an
        # Environment Texture of an image (Closest, a pixel filter of 0.01 px so that every
        # sample stays at its pixel's centre) at the image's size gives back that image
        blend = os.path.join(self.tmp, "hdri.blend")
        build_scene("marker_hdri", blend)
        os.remove(os.path.join(self.tmp, "hdri_hdri.exr"))  # the .blend holds it packed
        out = os.path.join(self.tmp, "hdri")
        capture(blend, out, *self.ENV[:-1], str(HDRI_W), "--pairs", "0:1")
        px, spec = read_exr(os.path.join(out, "environment.exr"))
        self.assertEqual((spec.width, spec.height), (HDRI_W, HDRI_H))
        self.assertLess(float(np.abs(px - hdri_pixels()).max()), 1e-4)

    def test_views_unchanged_by_the_environment_render(self):
        # film transparent and camera visibility are back for the views rendered after it
        man = mf.read(os.path.join(self.out, "manifest.json"))
        marker = empty = 0
        for v in man["views"]:
            px, _ = read_exr(os.path.join(self.out, v["file"]))
            a = px[:, :, 3]
            self.assertTrue(np.all(px[a == 0][:, :3] == 0), v["name"])  # the world is not seen
            if np.all(np.isinf(px[:, :, 4])):
                self.assertEqual(float(np.abs(px[:, :, :4]).max()), 0.0, v["name"])
                empty += 1
            marker += bool(px[:, :, 0].max() > 0.5 and np.isfinite(px[:, :, 4]).any())
        self.assertGreater(empty, 0)
        self.assertGreater(marker, 0)

    def test_scene_left_as_it_was(self):
        p = run([BLENDER, "-b", "--factory-startup", self.blend, "--python-exit-code", "1",
                 "--python", os.path.join(HERE, "blender_environment_check.py"), "--",
                 os.path.join(self.tmp, "check")])
        self.assertIn("ENVIRONMENT CHECK OK", p.stdout)

    def test_never_auto_uniform_and_always(self):
        out = os.path.join(self.tmp, "never")
        capture(self.blend, out, *self.ENV, "--environment", "never")
        self.assertIsNone(mf.read(os.path.join(out, "manifest.json"))["environment"])
        self.assertFalse(os.path.exists(os.path.join(out, "environment.exr")))
        # a uniform world (black, the marker scene's): auto renders none
        blend = os.path.join(self.tmp, "marker.blend")
        build_scene("marker", blend)
        out = os.path.join(self.tmp, "uniform")
        p = capture(blend, out, *self.ENV)
        man = mf.read(os.path.join(out, "manifest.json"))
        self.assertEqual(man["world_colour"], [0.0, 0.0, 0.0])
        self.assertIsNone(man["environment"])
        self.assertFalse(os.path.exists(os.path.join(out, "environment.exr")))
        self.assertNotIn("environment", p.stdout)
        # always: rendered anyway
        out = os.path.join(self.tmp, "always")
        capture(blend, out, *self.ENV[:-1], "8", "--environment", "always")
        self.assertEqual(mf.read(os.path.join(out, "manifest.json"))["environment"],
                         {"file": "environment.exr", "width": 8, "height": 4})
        px, _ = read_exr(os.path.join(out, "environment.exr"))
        self.assertEqual(px.shape, (4, 8, 3))
        self.assertEqual(float(np.abs(px).max()), 0.0)
        # a bad size is refused (test_geometry tries more)
        p = capture(blend, os.path.join(self.tmp, "bad"), *self.ENV[:-1], "63", check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("--environment-size must be even, 4..8192", p.stderr)

    def test_resume_and_other_settings(self):
        out = os.path.join(self.tmp, "resume")
        p = capture(self.blend, out, *self.ENV, "--max-views", "3")
        env = os.path.join(out, "environment.exr")
        self.assertTrue(os.path.exists(env))
        self.assertFalse(mf.read(os.path.join(out, "manifest.json"))["complete"])
        t = os.stat(env).st_mtime_ns
        p = capture(self.blend, out, *self.ENV)
        self.assertIn("resuming: 3 of 30 views already done", p.stdout)
        self.assertIn("resuming: environment.exr already done", p.stdout)
        self.assertNotIn("environment map 64 x 32", p.stdout)
        self.assertEqual(os.stat(env).st_mtime_ns, t, "environment.exr was rendered again")
        self.assertTrue(mf.read(os.path.join(out, "manifest.json"))["complete"])
        # only the environment map missing, or of the wrong size: only it is rendered
        for damage in ("delete", "small"):
            os.remove(env)
            if damage == "small":
                o = oiio.ImageOutput.create(env)
                o.open(env, oiio.ImageSpec(8, 4, 3, oiio.FLOAT))
                o.write_image(np.zeros((4, 8, 3), np.float32))
                o.close()
            p = capture(self.blend, out, *self.ENV)
            if damage == "small":
                self.assertIn("environment.exr is 8 x 4, not 64 x 32: rendering it again", p.stdout)
            self.assertIn("environment map 64 x 32 (equirectangular, the world only): rendering",
                          p.stdout)
            self.assertNotIn("rendered", p.stdout)  # no view
            self.assertEqual(read_exr(env)[0].shape, (32, 64, 3))
            self.assertTrue(mf.read(os.path.join(out, "manifest.json"))["complete"])
        # other environment settings into the same directory: refused, naming the setting
        p = capture(self.blend, out, *self.ENV[:-1], "32", check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("other settings", p.stderr)
        self.assertIn("environment.width: 64 != 32", p.stderr)
        p = capture(self.blend, out, *self.ENV, "--environment", "never", check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("environment: {", p.stderr)

    def test_shards_and_merge(self):
        a, b = os.path.join(self.tmp, "s1"), os.path.join(self.tmp, "s2")
        p1 = capture(self.blend, a, *self.ENV, "--shard", "1/2")
        p2 = capture(self.blend, b, *self.ENV, "--shard", "2/2")
        self.assertIn("environment map 64 x 32", p1.stdout)
        self.assertNotIn("environment", p2.stdout)
        self.assertTrue(os.path.exists(os.path.join(a, "environment.exr")))
        self.assertFalse(os.path.exists(os.path.join(b, "environment.exr")))
        m1 = mf.read(os.path.join(a, "manifest_shard1of2.json"))
        m2 = mf.read(os.path.join(b, "manifest_shard2of2.json"))
        self.assertTrue(m1["complete"] and m2["complete"])
        self.assertEqual(m1["environment"], m2["environment"])
        merged = os.path.join(self.tmp, "merged")
        p = run([sys.executable, CLI, "merge", b, a, "-o", merged])
        self.assertIn("merged 30 views and environment.exr", p.stdout)
        mm = mf.read(os.path.join(merged, "manifest.json"))
        self.assertTrue(mm["complete"])
        self.assertEqual(mm["environment"], {"file": "environment.exr", "width": 64, "height": 32})
        self.assertEqual(mf.settings_diff(mm, mf.read(os.path.join(self.out, "manifest.json"))), [])
        e1, _ = read_exr(os.path.join(a, "environment.exr"))
        em, _ = read_exr(os.path.join(merged, "environment.exr"))
        self.assertTrue(np.array_equal(e1, em))
        # same seed, same pixels as the unsharded capture's
        ew, _ = read_exr(os.path.join(self.out, "environment.exr"))
        self.assertTrue(np.array_equal(ew, em))


if __name__ == "__main__":
    unittest.main()
