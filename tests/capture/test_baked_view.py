"""Headless Blender test of a view transform the players' OpenColorIO cannot build (label
'blender'): Blender 5.0's ACES 2.0 needs OpenColorIO 2.4, the players link Debian's 2.1. The
capture bakes it (blender_capture/cslf_capture/baked_view.py), the packer stores the table
(format version 8), and cslf-render's display of the light field is held to Blender's own
display of the same scene-linear render (tests/capture/blender_view_of_exr.py); without
PyOpenColorIO the capture warns and bakes nothing. On builds whose config 2.1 reads (Debian's
3.4, 4.5: profile 2) nothing is baked.

Run one group:  /usr/bin/python3 -m unittest -v test_baked_view.BakedView   (from tests/capture)
Needs Blender 3.4+ on PATH (or $BLENDER), OpenImageIO + numpy in this Python, and $CSLF_PACK,
$CSLF_RENDER (cslf-pack, cslf-render; ctest gives them).
"""
import os
import shutil
import tempfile
import unittest

import numpy as np
import OpenImageIO as oiio

from blender_helpers import BLENDER, HERE, blender_features, build_scene, capture, read_exr, run
from cslf_capture import manifest as mf

# cslf's display of the rgba16f light field's own render against Blender's display of that
# render, in 8-bit codes over the covered pixels: the table's own error (its probe error, a few
# codes at the 99.9th percentile, is printed by cslf-pack) and the PNG's rounding. Measured on
# Blender 5.0.1 with llvmpipe: see the test's printed line.
MEDIAN_CODES = 1.0
P99_CODES = 4.0
MAX_CODES = 10.0


def codes(png_a, png_b, mask):
    a = oiio.ImageBuf(png_a).get_pixels(oiio.FLOAT)[:, :, :3]
    b = oiio.ImageBuf(png_b).get_pixels(oiio.FLOAT)[:, :, :3]
    d = 255.0 * np.abs(a - b).max(axis=2)[mask]
    return np.median(d), np.percentile(d, 99), d.max()


class BakedView(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="cslf_baked_")
        cls.features = blender_features()
        cls.blend = os.path.join(cls.tmp, "lit.blend")
        build_scene("lit", cls.blend)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def _graded(self, view, exposure):
        blend = os.path.join(self.tmp, "graded.blend")
        run([BLENDER, "-b", "--factory-startup", self.blend, "--python-exit-code", "1",
             "--python-expr", "import bpy; s = bpy.context.scene; "
             "s.display_settings.display_device = 'sRGB'; s.view_settings.view_transform = %r; "
             "s.view_settings.look = 'None'; s.view_settings.exposure = %r; "
             "bpy.ops.wm.save_as_mainfile(filepath=%r)" % (view, exposure, blend)])
        return blend

    def test_aces_2_is_baked_packed_and_shown_as_blender_shows_it(self):
        version = tuple(self.features["version"])
        out = os.path.join(self.tmp, "capture")
        if version < (5, 0):  # a profile-2 config: the players build every view themselves
            capture(self.blend, out, "--angular", "1", "--spatial", "8", "--samples", "1",
                    "--pairs", "+Z:-Z")
            cm = mf.read(os.path.join(out, "manifest.json"))["render"]["colour_management"]
            self.assertIsNone(cm["baked_view"])
            self.assertFalse(os.path.exists(os.path.join(out, "baked_view.f32")))
            return
        # without PyOpenColorIO (an artist's own build): captured, nothing baked, said so
        shadow = os.path.join(self.tmp, "no_ocio")
        os.makedirs(shadow)
        with open(os.path.join(shadow, "PyOpenColorIO.py"), "w") as f:
            f.write("raise ImportError('not in this Python')\n")
        p = capture(self.blend, os.path.join(self.tmp, "unbaked"), "--angular", "1",
                    "--spatial", "8", "--samples", "1", "--pairs", "+Z:-Z",
                    env={"PYTHONPATH": shadow})
        self.assertIn("this Blender's Python has no PyOpenColorIO (not in this Python) to bake",
                      p.stdout + p.stderr)
        cm = mf.read(os.path.join(self.tmp, "unbaked", "manifest.json"))["render"]
        self.assertIsNone(cm["colour_management"]["baked_view"])
        pack, render = os.environ.get("CSLF_PACK"), os.environ.get("CSLF_RENDER")
        if not (pack and render):
            self.skipTest("CSLF_PACK and CSLF_RENDER (cslf-pack, cslf-render) not given")
        blend = self._graded("ACES 2.0", 0.5)
        p = capture(blend, out, "--angular", "2", "--spatial", "16", "--samples", "4")
        self.assertIn("the view transform 'ACES 2.0' (config profile 2.4) is baked into "
                      "baked_view.f32", p.stdout + p.stderr)
        cm = mf.read(os.path.join(out, "manifest.json"))["render"]["colour_management"]
        baked = cm["baked_view"]
        self.assertEqual((baked["file"], baked["edge"], baked["low_stops"]),
                         ("baked_view.f32", 65, -12.5))
        self.assertTrue(baked["baked_with"].startswith("PyOpenColorIO 2.4"), baked)
        self.assertEqual(os.path.getsize(os.path.join(out, "baked_view.f32")), 65 ** 3 * 12)
        self.assertEqual(mf.sha256_file(os.path.join(out, "baked_view.f32")), baked["sha256"])

        packed = os.path.join(self.tmp, "aces.cslf")
        run([pack, out, "-o", packed, "--codec", "rgba16f"])
        info = run([pack, "info", packed]).stdout
        self.assertIn("format: cslf version 8", info)
        self.assertIn("baked view: ACES 2.0 (display sRGB, look None, gamma 1), 65^3 table on "
                      "log2 stops [-12.5, ", info)
        frames = {}
        for backend in ("gpu", "cpu"):
            frames[backend] = os.path.join(self.tmp, backend)
            r = run([render, packed, "--orbit", "2", "--size", "64", "--interp", "BLI",
                     "--backend", backend, "-o", frames[backend]])
            self.assertIn("view transform: ACES 2.0, look None, exposure +0.50 EV, gamma 1.00, "
                          "display sRGB (the table baked at capture", r.stdout)
            self.assertIn("showing 'ACES 2.0' through the 65^3 table PyOpenColorIO 2.4", r.stderr)
            self.assertNotIn("warning", r.stderr)
        for k in range(2):
            name = "view_%03d_BLI" % k
            for backend in ("gpu", "cpu"):
                exr = os.path.join(frames[backend], name + ".exr")
                linear, _ = read_exr(exr)
                mask = linear[:, :, 3] > 0.999  # covered: no outline, whose coverage varies
                self.assertGreater(int(mask.sum()), 100)
                blender = os.path.join(self.tmp, "%s_%s_blender.png" % (name, backend))
                run([BLENDER, "-b", "--factory-startup", blend, "--python-exit-code", "1",
                     "--python", os.path.join(HERE, "blender_view_of_exr.py"), "--", exr,
                     blender])
                median, p99, worst = codes(os.path.join(frames[backend], name + ".png"),
                                           blender, mask)
                print("%s %s: cslf-render against Blender 5.0's own ACES 2.0 of its EXR: "
                      "median %.2f, 99th percentile %.2f, max %.2f codes"
                      % (name, backend, median, p99, worst))
                self.assertLess(median, MEDIAN_CODES, backend)
                self.assertLess(p99, P99_CODES, backend)
                self.assertLess(worst, MAX_CODES, backend)


if __name__ == "__main__":
    unittest.main()
