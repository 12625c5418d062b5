"""Headless Blender tests of the capture (label 'blender'): the ground-truth renders (./cslf truth).

Run one group:  /usr/bin/python3 -m unittest -v test_truth.Truth   (from tests/capture)
Needs Blender 3.4+ on PATH (or $BLENDER) and OpenImageIO + numpy in this Python.
"""
import json
import math
import os
import shutil
import tempfile
import unittest

import numpy as np
import OpenImageIO as oiio

from blender_helpers import BLENDER, CLI, build_scene, read_exr, run
from cslf_capture import geometry as g
from scenes import MARKER, RADIUS


class Truth(unittest.TestCase):
    def test_truth_views(self):
        tmp = tempfile.mkdtemp(prefix="cslf_truth_")
        try:
            blend = os.path.join(tmp, "marker.blend")
            build_scene("marker", blend)
            eye = (0.3, -4.0, 0.1)
            # second view: the marker is right of and above the centre
            views = {"views": [
                {"eye": list(eye), "target": list(MARKER), "up": [0, 0, 1], "fov_deg": 30,
                 "width": 32, "height": 24},
                {"eye": list(eye), "target": [0.0, -0.2, -0.2], "up": [0, 0, 1], "fov_deg": 30,
                 "width": 32, "height": 24},
                # third: the first with a lens shift (the image moves by -shift half-sizes)
                {"eye": list(eye), "target": list(MARKER), "up": [0, 0, 1], "fov_deg": 30,
                 "width": 32, "height": 24, "shift": [0.5, -0.25]}]}
            vp = os.path.join(tmp, "views.json")
            with open(vp, "w") as f:
                json.dump(views, f)
            out = os.path.join(tmp, "truth")
            run([BLENDER, "-b", "--factory-startup", blend, "--python-exit-code", "1",
                 "--python", CLI, "--", "truth", "--views", vp, "-o", out, "--samples", "3"])
            with open(os.path.join(out, "truth.json")) as f:
                info = json.load(f)
            self.assertEqual(len(info["views"]), 3)
            self.assertIsNone(info["depth_of_field"])
            for k, view in enumerate(views["views"]):
                px, spec = read_exr(os.path.join(out, "view_%03d.exr" % k))
                self.assertEqual((spec.width, spec.height), (32, 24))
                self.assertEqual(spec.get_string_attribute("cycles.ViewLayer.samples"), "3")
                self.assertTrue(os.path.getsize(os.path.join(out, "view_%03d.png" % k)) > 50)
                self.assertIn("render_s", info["views"][k])
                # expected pixel of the marker from the conventions' camera model
                e, (r, u2, mfw), th, w, h = g.truth_camera(view)
                d = g.sub(MARKER, e)
                fwd = g.scale(mfw, -1.0)
                a = g.dot(d, r) / g.dot(d, fwd)
                b = g.dot(d, u2) / g.dot(d, fwd)
                sx, sy = g.view_shift(view)
                ex = (a / (th * w / h) - sx + 1) / 2 * w
                ey = (1 - (b / th - sy)) / 2 * h
                lum = px[:, :, 0]
                wgt = np.where(lum > 0.05 * lum.max(), lum, 0)
                ys, xs = np.mgrid[0:h, 0:w]
                cx = (wgt * (xs + 0.5)).sum() / wgt.sum()
                cy = (wgt * (ys + 0.5)).sum() / wgt.sum()
                self.assertLess(abs(cx - ex), 1.0, (k, cx, ex))
                self.assertLess(abs(cy - ey), 1.0, (k, cy, ey))
                y, x = np.unravel_index(np.argmax(lum), lum.shape)
                self.assertLess(abs(px[y, x, 4] - g.norm(d)), 1.2 * RADIUS)
                if k == 1:
                    self.assertGreater(ex, w / 2 + 2)  # view 1: right of centre
                    self.assertLess(ey, h / 2 - 1)     # and above it
                if k == 2:
                    self.assertLess(ex, w / 2 - 6)  # view 2: shifted right, so the marker left
                spread = math.sqrt(
                    (wgt * ((xs + 0.5 - cx) ** 2 + (ys + 0.5 - cy) ** 2)).sum() / wgt.sum())
                if k == 0:
                    sharp = spread
            # Cycles' depth of field, focused 1 m away: the marker 4 m away spreads out
            out = os.path.join(tmp, "dof")
            views["views"] = views["views"][:1]
            with open(vp, "w") as f:
                json.dump(views, f)
            run([BLENDER, "-b", "--factory-startup", blend, "--python-exit-code", "1",
                 "--python", CLI, "--", "truth", "--views", vp, "-o", out, "--samples", "16",
                 "--aperture", "0.1", "--focus-distance", "1.0"])
            with open(os.path.join(out, "truth.json")) as f:
                self.assertEqual(json.load(f)["depth_of_field"],
                                 {"aperture_radius": 0.1, "focus_distance": 1.0})
            lum = read_exr(os.path.join(out, "view_000.exr"))[0][:, :, 0]
            wgt = np.where(lum > 0.05 * lum.max(), lum, 0)
            cx = (wgt * (xs + 0.5)).sum() / wgt.sum()
            cy = (wgt * (ys + 0.5)).sum() / wgt.sum()
            blurred = math.sqrt(
                (wgt * ((xs + 0.5 - cx) ** 2 + (ys + 0.5 - cy) ** 2)).sum() / wgt.sum())
            self.assertGreater(blurred, 1.5 * sharp, (blurred, sharp))
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

    def test_truth_pngs_come_out_through_the_scenes_view_transform(self):
        # Standard at exposure 0 and +1: each PNG is Blender's sRGB view of its EXR, the second
        # of twice the light (the old writer ignored the scene's colour management)
        tmp = tempfile.mkdtemp(prefix="cslf_truth_cm_")
        try:
            blend = os.path.join(tmp, "marker.blend")
            build_scene("marker", blend)
            vp = os.path.join(tmp, "views.json")
            with open(vp, "w") as f:
                json.dump({"views": [{"eye": [0.3, -4.0, 0.1], "target": list(MARKER),
                                      "up": [0, 0, 1], "fov_deg": 4, "width": 32,
                                      "height": 24}]}, f)  # the marker fills the frame
            for stops in (0, 1):
                graded = os.path.join(tmp, "graded%d.blend" % stops)
                run([BLENDER, "-b", "--factory-startup", blend, "--python-exit-code", "1",
                     "--python-expr", "import bpy; s = bpy.context.scene; "
                     "s.view_settings.view_transform = 'Standard'; s.view_settings.look = 'None'; "
                     "s.view_settings.exposure = %d; bpy.ops.wm.save_as_mainfile(filepath=%r)"
                     % (stops, graded)])
                out = os.path.join(tmp, "truth%d" % stops)
                run([BLENDER, "-b", "--factory-startup", graded, "--python-exit-code", "1",
                     "--python", CLI, "--", "truth", "--views", vp, "-o", out, "--samples", "3"])
                px, _ = read_exr(os.path.join(out, "view_000.exr"))
                png = oiio.ImageBuf(os.path.join(out, "view_000.png")).get_pixels(oiio.FLOAT)
                lin = np.clip(px[:, :, :3] * 2.0 ** stops, 0.0, 1.0)
                want = np.where(lin <= 0.0031308, 12.92 * lin, 1.055 * lin ** (1 / 2.4) - 0.055)
                # where the marker is lit and covered: Blender's sRGB within 2 codes
                sel = (px[:, :, 3] > 0.999) & (px[:, :, :3].max(axis=2) > 0.02)
                self.assertGreater(int(sel.sum()), 10)
                err = np.abs(png[:, :, :3] - want)[sel].max()
                self.assertLess(err, 2.0 / 255, stops)
                with open(os.path.join(out, "truth.json")) as f:
                    cm = json.load(f)["colour_management"]
                self.assertEqual((cm["view_transform"], cm["exposure"]), ("Standard", stops))
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    unittest.main()
