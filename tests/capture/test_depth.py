"""Unit tests of the capture without Blender: planar depth to ray distance (depth.py).

python3 -m unittest -v test_depth   (from tests/capture)
"""
import math
import unittest

from unit_helpers import CUBE, RECT
from cslf_capture import depth
from cslf_capture import geometry as g


class RayFactorGrid(unittest.TestCase):
    def test_grid_is_the_per_pixel_factor_of_every_pixel(self):
        # the numpy grid and geometry.ray_distance_factor, the one-pixel definition
        for box, grids in ((CUBE, g.face_samples(CUBE["half_extents"], 3, "uniform")),
                           (RECT, g.face_samples(RECT["half_extents"], 4, "proportional"))):
            W = 5
            for m, i, j, n in ((0, 0, 0, 2), (3, 1, 0, 4), (5, 0, 0, 1)):
                i = min(i, grids[m][0] - 1)
                j = min(j, grids[m][1] - 1)
                grid = depth.ray_factor_grid(box, grids, m, i, j, n, W)
                self.assertEqual(grid.shape, (W, W))
                for y in range(W):
                    for x in range(W):
                        want = g.ray_distance_factor(box, grids, m, i, j, n, W, x, y)
                        self.assertAlmostEqual(grid[y, x], want, delta=1e-12 * want)

    def test_ray_depth_is_infinite_where_nothing_was_hit(self):
        import numpy as np
        planar = np.array([[1.0, 1e10], [float("nan"), -1.0]], dtype=np.float32)
        z = depth.to_ray_depth(planar, np.full((2, 2), 2.0))
        self.assertEqual(z[0, 0], 2.0)
        self.assertTrue(all(math.isinf(v) for v in (z[0, 1], z[1, 0], z[1, 1])))


if __name__ == "__main__":
    unittest.main()
