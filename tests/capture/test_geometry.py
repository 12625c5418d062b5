"""Unit tests of the capture without Blender: face frames, view cameras, the box fit and the truth
camera (geometry.py).

python3 -m unittest -v test_geometry   (from tests/capture)
"""
import unittest

from unit_helpers import CUBE, RECT, close
from cslf_capture import geometry as g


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
        self.assertTrue(
            close(p, (0.5 + 1.5, -2.0 + (-1.5 + 3.0 * 0.125), 3.0 + (-1.5 + 3.0 * 0.875))))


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


class DominatingObject(unittest.TestCase):
    """A box fitted to everything is spent on one object that needs it 4 times as large as
    the rest: the capture warns, naming it and what the others need."""

    SUBJECT = {"statue": ((-0.5, -0.5, 0.0), (0.5, 0.5, 2.0)),
               "plinth": ((-0.6, -0.6, -0.2), (0.6, 0.6, 0.0))}

    def test_ground_plane(self):
        objects = dict(self.SUBJECT, ground=((-50.0, -50.0, -0.2), (50.0, 50.0, -0.2)))
        name, lo, hi = g.dominating_object(objects)
        self.assertEqual(name, "ground")
        self.assertEqual((lo, hi), ((-0.6, -0.6, -0.2), (0.6, 0.6, 2.0)))

    def test_sky_dome_around_everything(self):
        objects = dict(self.SUBJECT, sky=((-500.0,) * 3, (500.0,) * 3))
        self.assertEqual(g.dominating_object(objects)[0], "sky")

    def test_no_warning(self):
        self.assertIsNone(g.dominating_object(self.SUBJECT))
        self.assertIsNone(g.dominating_object({"one": ((0, 0, 0), (9, 9, 9))}))
        # a floor 3.9 times the subject's size is the scene, not a stray object
        floor = dict(self.SUBJECT, floor=((-3.9, -3.9, -0.2), (3.9, 3.9, -0.2)))
        self.assertIsNone(g.dominating_object(floor))
        # two objects far apart: each alone is small, neither one makes the box
        apart = {"a": ((0, 0, 0), (1, 1, 1)), "b": ((40, 0, 0), (41, 1, 1))}
        self.assertIsNone(g.dominating_object(apart))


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


if __name__ == "__main__":
    unittest.main()
