"""Plain-Python tests of the tiled camera path's layout (blender_capture/cslf_capture/
tiled_camera.py): the guard gap, the batches, and the shader's map from raster position to
ray, mirrored in Python, against geometry.py's per-view cameras."""
import math
import os
import sys
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "blender_capture"))

from cslf_capture import geometry as g  # noqa: E402
from cslf_capture import manifest as mf  # noqa: E402
from cslf_capture import tiled_views as tc  # noqa: E402


def shader_ray(p, rx, ry):
    """tiled_views.SHADER in Python: (origin, unit direction), box-local, of the raster
    position (rx, ry) in [0, 1] (y up)."""
    pitch = p["tile"] + p["gap"]
    x = rx * (p["count"] * pitch - p["gap"])
    k = min(max(int(math.floor((x + 0.5 * p["gap"]) / pitch)), 0), p["count"] - 1)
    s = (x - k * pitch) / p["tile"]
    t = 1.0 - ry
    lin = p["first"] + k * p["stride"]
    i, j = lin % p["grid_u"], lin // p["grid_u"]
    e = np.add(np.add(p["e00"], np.multiply(i, p["step_i"])), np.multiply(j, p["step_j"]))
    q = np.add(np.add(p["corner"], np.multiply(s, p["axis_s"])), np.multiply(t, p["axis_t"]))
    d = q - e
    return e, d / np.linalg.norm(d)


class Guard(unittest.TestCase):
    def test_reach_and_gap(self):
        # Blackman-Harris's table spans +-width, Gaussian's +-1.5 width, a box +-width/2
        self.assertEqual(tc.filter_reach("BLACKMAN_HARRIS", 1.5), 1.5)
        self.assertEqual(tc.filter_reach("GAUSSIAN", 1.5), 2.25)
        self.assertEqual(tc.filter_reach("BOX", 1.0), 0.5)
        self.assertEqual(tc.guard_pixels("BLACKMAN_HARRIS", 1.5), 2)   # Blender's default
        self.assertEqual(tc.guard_pixels("GAUSSIAN", 1.5), 4)
        self.assertEqual(tc.guard_pixels("BOX", 1.0), 0)
        self.assertEqual(tc.guard_pixels("BOX", 0.01), 0)
        self.assertEqual(tc.guard_pixels("BLACKMAN_HARRIS", 0.01), 0)
        # a denoised strip: the denoiser's neighbourhood, whatever the filter
        self.assertEqual(tc.guard_pixels("BLACKMAN_HARRIS", 1.5, denoised=True), tc.DENOISE_GAP)
        self.assertEqual(tc.guard_pixels("GAUSSIAN", 40.0, denoised=True),
                         tc.guard_pixels("GAUSSIAN", 40.0))

    def test_no_sample_reaches_the_neighbour(self):
        """The last pixel's farthest sample and the next tile's first pixel's farthest sample
        fall on their own sides of the gap's middle, for the default filter."""
        W, J = 16, tc.filter_reach("BLACKMAN_HARRIS", 1.5)
        G = tc.guard_pixels("BLACKMAN_HARRIS", 1.5)
        p = {"tile": W, "gap": G, "count": 3}
        pitch = W + G
        width = p["count"] * pitch - G
        # (the table's right end, + J, is never reached: Cycles interpolates it at u < 1;
        # its left end, - J, is, and lands on the split, which belongs to the right tile)
        for x in (W - 0.5 + J - 1e-6, W - 0.5 + J - 1e-3):
            self.assertEqual(int(math.floor((x + 0.5 * G) / pitch)), 0, x)
        for x in (pitch + 0.5 - J, pitch + 0.5 - J + 1e-3):
            self.assertEqual(int(math.floor((x + 0.5 * G) / pitch)), 1, x)
        self.assertEqual(width, 3 * 16 + 2 * 2)


class Batches(unittest.TestCase):
    def test_whole_pairs(self):
        grids = g.face_samples((1, 1, 1), 4)
        views = mf.all_views(grids)
        batches = list(tc.views_in_batches(views, grids, 32, 2))
        self.assertEqual(len(batches), 30)
        self.assertTrue(all(len(b) == 16 for b in batches))
        self.assertEqual([x for b in batches for x in b], views)

    def test_shards_resume_and_width(self):
        grids = [[1, 2], [1, 2], [4, 2], [4, 2], [4, 1], [4, 1]]
        views = mf.shard_views(mf.all_views(grids), 2, 3)  # every 3rd view
        batches = list(tc.views_in_batches(views, grids, 16, 2))
        self.assertEqual([x for b in batches for x in b], views)
        for b in batches:
            p, (w, h) = tc.batch_params({"half_extents": (1, 0.25, 0.5), "center": (0, 0, 0)},
                                        grids, 16, 2, b)
            self.assertEqual((w, h), (len(b) * 18 - 2, 16))
            self.assertTrue(p["stride"] == 3 or len(b) == 1, p)
        # a hole: two runs
        v = mf.all_views(4)[:16]
        b = list(tc.views_in_batches(v[:5] + v[9:], 4, 16, 2))
        self.assertEqual([len(x) for x in b], [5, 7])
        # at most max_width pixels a render
        b = list(tc.views_in_batches(mf.all_views(8)[:64], 8, 64, 2, max_width=1000))
        self.assertEqual([len(x) for x in b], [15, 15, 15, 15, 4])
        with self.assertRaises(ValueError):
            tc.batch_params({"half_extents": (1, 1, 1), "center": (0, 0, 0)}, 4, 16, 2,
                            [v[0], v[2], v[3]])


class ShaderRays(unittest.TestCase):
    """Every pixel centre of every tile is the per-view camera's ray: from the view's
    sample point through face n's point (s, t) = ((x + 0.5) / W, (y + 0.5) / W), y from the
    top (geometry.view_pixel_target), on a cube and a tight box with proportional grids;
    positions just outside a tile continue its own frustum."""

    def check(self, box, grids, W, G, pairs):
        for pair in pairs:
            views = [v for v in mf.all_views(grids) if v["pair"] == pair]
            for batch in tc.views_in_batches(views, grids, W, G):
                p, (w, h) = tc.batch_params(box, grids, W, G, batch)
                for k, v in enumerate(batch):
                    e_want = np.array(g.sample_point_local(box["half_extents"], v["m"], grids,
                                                           v["i"], v["j"]))
                    for x, y in ((0, 0), (W - 1, 0), (3, W - 2), (W - 1, W - 1), (W // 2, 1)):
                        rx = (k * (W + G) + x + 0.5) / w
                        ry = 1.0 - (y + 0.5) / h  # raster y counts from the bottom
                        e, d = shader_ray(p, rx, ry)
                        q = np.subtract(g.view_pixel_target(box, v["n"], W, x, y), box["center"])
                        want = (q - e_want) / np.linalg.norm(q - e_want)
                        self.assertLess(np.abs(e - e_want).max(), 1e-12, v["name"])
                        self.assertLess(np.abs(d - want).max(), 1e-12, (v["name"], x, y))
                    # half a gap beyond the tile's right edge: still this view, s > 1
                    rx = (k * (W + G) + W + 0.49 * G) / w
                    e, d = shader_ray(p, rx, 0.5)
                    self.assertLess(np.abs(e - e_want).max(), 1e-12)

    def test_cube(self):
        box = {"center": (0.5, -1.0, 2.0), "half_extents": (1.5, 1.5, 1.5)}
        self.check(box, g.face_samples(box["half_extents"], 3), 8, 2, range(30))

    def test_tight_box_proportional(self):
        box = {"center": (0.0, 0.0, 0.0), "half_extents": (1.02, 0.27, 0.52)}
        grids = g.face_samples(box["half_extents"], 4, "proportional")
        self.assertEqual(grids, [(1, 2), (1, 2), (4, 2), (4, 2), (4, 1), (4, 1)])
        self.check(box, grids, 8, 4, range(30))


class Settings(unittest.TestCase):
    def test_camera_path_is_not_a_setting(self):
        box = {"center": (0, 0, 0), "half_extents": (1, 1, 1), "mode": "cube", "margin": 0.01}
        a = mf.new_manifest(box, 2, 16, "float", {"engine": "CYCLES", "camera_path": "tiled"},
                            {"sha256": "x"}, None)
        b = mf.new_manifest(box, 2, 16, "float", {"engine": "CYCLES", "camera_path": "per-view"},
                            {"sha256": "x"}, None)
        self.assertEqual(mf.settings_diff(a, b), [])
        b["render"]["engine"] = "EEVEE"
        self.assertEqual(mf.settings_diff(a, b), ["render.engine: 'CYCLES' != 'EEVEE'"])


if __name__ == "__main__":
    unittest.main()
