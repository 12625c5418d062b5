"""Headless Blender tests of the capture (label 'blender'): the example builder scripts.

Run one group:  /usr/bin/python3 -m unittest -v test_examples.Examples   (from tests/capture)
Needs Blender 3.4+ on PATH (or $BLENDER) and OpenImageIO + numpy in this Python.
"""
import json
import os
import shutil
import tempfile
import unittest


from blender_helpers import BLENDER, ROOT, capture, run
from cslf_capture import manifest as mf


class Examples(unittest.TestCase):
    """The example builders build; the box fit encloses what camera rays see; the novel views
    lie outside the box."""

    def test_examples(self):
        tmp = tempfile.mkdtemp(prefix="cslf_ex_")
        try:
            # the default tight box: the room is a cube, the glossy scene a flat 3 m floor, the
            # open scene a table top 3 x 1.6 m
            for name, want_c, want_h in (("cornell_box", (0, 0, 0), (1.02, 1.02, 1.02)),
                                         ("glossy_scene", (0, 0, 0.8), (1.53, 1.53, 0.83)),
                                         ("open_scene", (0, 0, 0.28), (1.53, 0.83, 0.35))):
                blend = os.path.join(tmp, name + ".blend")
                run([BLENDER, "-b", "--factory-startup", "--python-exit-code", "1", "--python",
                     os.path.join(ROOT, "examples", name + ".py"), "--", blend])
                out = os.path.join(tmp, name)
                capture(blend, out, "--angular", "1", "--spatial", "8", "--samples", "1")
                man = mf.read(os.path.join(out, "manifest.json"))
                self.assertTrue(man["complete"])
                c, h = man["box"]["center"], man["box"]["half_extents"]
                for k in range(3):
                    self.assertAlmostEqual(c[k], want_c[k], places=4, msg=name)
                    self.assertAlmostEqual(h[k], want_h[k], places=4, msg=name)
                self.assertNotIn("ceiling_light", man["scene"]["visible_objects"])
                with open(os.path.join(ROOT, "examples", name + "_views.json")) as f:
                    views = json.load(f)["views"]
                self.assertGreaterEqual(len(views), 6)
                for v in views:
                    inside = all(abs(v["eye"][k] - c[k]) <= h[k] for k in range(3))
                    self.assertFalse(inside, "%s: eye %s inside the capture box" % (name, v["eye"]))
                    self.assertEqual(sorted(v), sorted(["eye", "target", "up", "fov_deg",
                                                        "width", "height"]))
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    unittest.main()
