"""When the capture bakes the view transform, and on which lattice (blender_capture/
cslf_capture/baked_view.py), without Blender or OpenColorIO.

python3 -m unittest -v test_baked_view_rule   (from tests/capture)
"""
import math
import unittest

import numpy as np

import unit_helpers  # noqa: F401  (puts blender_capture on the path)
from cslf_capture import baked_view as bv


class Rule(unittest.TestCase):
    def test_a_config_newer_than_the_players_is_baked(self):
        self.assertTrue(bv.needed("2.4"))
        self.assertTrue(bv.needed("3"))
        for older in ("2", "2.0", "2.1", "1", "", "two"):
            self.assertFalse(bv.needed(older), older)

    def test_the_lattice_is_lib_s(self):
        # lib's bakeDisplayLut: scene-linear 1 on a lattice point, the top near 16 times white
        for white in (1.0, 16.0, 82.3, 4096.0):
            high = bv.shaper(white)
            axis = bv.lattice_axis(bv.EDGE, bv.LOW_STOPS, high)
            self.assertEqual(axis[0], 0.0)
            ones = np.abs(axis - 1.0).min()
            self.assertLess(ones, 1e-5, white)
            self.assertLess(abs(high - min(math.log2(white) + 4.0, 16.0)), 0.5, white)

    def test_the_lookup_is_exact_at_lattice_points(self):
        edge, low, high = 5, -12.5, 4.0
        axis = bv.lattice_axis(edge, low, high)
        b, g, r = np.meshgrid(axis, axis, axis, indexing="ij")
        table = np.stack([r, 2.0 * g, b * b], axis=-1).reshape(-1, 3)
        points = np.array([[axis[1], axis[3], axis[4]], [axis[0], axis[2], axis[1]]])
        got = bv.lookup(table, edge, low, high, points.astype(np.float64))
        want = np.stack([points[:, 0], 2.0 * points[:, 1], points[:, 2] ** 2], axis=1)
        np.testing.assert_allclose(got, want, rtol=1e-5, atol=1e-7)


if __name__ == "__main__":
    unittest.main()
