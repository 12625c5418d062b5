"""geometry.py against the C++ (lib/include/cslf/box.h, sample_grid.h, ray_coords.h): the
golden file cslf_geometry_golden writes at test time ($CSLF_GEOMETRY_GOLDEN; ctest runs it
first, capture.unit.geometry_golden_write).

Tolerances: integers (faces, pairs, grids, view indices) exactly; points and (u, v), (s, t)
within 1e-12 relative to the box's size (both sides compute in double precision).
"""
import json
import os
import unittest

import unit_helpers  # noqa: F401 - puts cslf_capture on sys.path
from cslf_capture import geometry as g

GOLDEN = os.environ.get("CSLF_GEOMETRY_GOLDEN")
EPS = 1e-12


def load():
    with open(GOLDEN) as f:
        return json.load(f)


@unittest.skipUnless(GOLDEN, "set CSLF_GEOMETRY_GOLDEN to the JSON that cslf_geometry_golden "
                             "writes (ctest does)")
class AgainstTheCpp(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.golden = load()

    def assertClose(self, a, b, scale=1.0, msg=None):
        self.assertEqual(len(a), len(b), msg)
        for x, y in zip(a, b):
            self.assertLessEqual(abs(x - y), EPS * scale, "%r != %r (%s)" % (a, b, msg))

    def test_face_frames(self):
        for fr in self.golden["face_frames"]:
            f = fr["face"]
            self.assertEqual(g.face_name(f), fr["name"])
            self.assertEqual(list(g.face_normal(f)), fr["normal"], fr["name"])
            self.assertEqual(list(g.face_u(f)), fr["u"], fr["name"])
            self.assertEqual(list(g.face_v(f)), fr["v"], fr["name"])

    def test_face_pair_numbering(self):
        self.assertEqual(len(self.golden["face_pairs"]), g.NUM_PAIRS)
        for p in self.golden["face_pairs"]:
            self.assertEqual(g.pair_index(p["m"], p["n"]), p["pair"])
            self.assertEqual(tuple(g.pair_faces(p["pair"])), (p["m"], p["n"]))

    def test_sample_grids_points_and_view_indices(self):
        for grid in self.golden["grids"]:
            half = grid["half_extents"]
            samples = g.face_samples(half, grid["angular"], "proportional")
            self.assertEqual([list(s) for s in samples], [f["samples"] for f in grid["faces"]])
            self.assertEqual(g.view_count(samples), grid["view_count"])
            for f, face in enumerate(grid["faces"]):
                for p in face["points"]:
                    self.assertClose(g.sample_point_local(half, f, samples, p["i"], p["j"]),
                                     p["point"], max(half), (f, p["i"], p["j"]))
            for v in grid["views"]:
                self.assertEqual(g.global_view_index(samples, v["m"], v["i"], v["j"], v["n"]),
                                 v["index"], v)

    def test_rays_enter_and_leave_where_the_cpp_says(self):
        half = self.golden["grids"][1]["half_extents"]
        self.assertGreater(len(self.golden["rays"]), 10)
        for r in self.golden["rays"]:
            o, d = r["origin"], r["direction"]
            entry = g.face_point_local(half, r["m"], r["u"], r["v"])
            exit_ = g.face_point_local(half, r["n"], r["s"], r["t"])
            # both on the ray's line o + k d (the C++ takes the line's entry and exit), the
            # entry before the exit
            k_entry = g.dot(g.sub(entry, o), d) / g.dot(d, d)
            k_exit = g.dot(g.sub(exit_, o), d) / g.dot(d, d)
            self.assertLess(k_entry, k_exit, r)
            self.assertClose(entry, g.add(o, g.scale(d, k_entry)), max(half), r)
            self.assertClose(exit_, g.add(o, g.scale(d, k_exit)), max(half), r)
            # and face_uv_local gives back the C++'s coordinates
            self.assertClose(g.face_uv_local(half, r["m"], entry), (r["u"], r["v"]), 1.0, r)
            self.assertClose(g.face_uv_local(half, r["n"], exit_), (r["s"], r["t"]), 1.0, r)


if __name__ == "__main__":
    unittest.main()
