"""Headless Blender tests of the capture (label 'blender'): ./cslf capture and ./cslf truth.

Run one group:  /usr/bin/python3 -m unittest -v test_driver.Driver   (from tests/capture)
Needs Blender 3.4+ on PATH (or $BLENDER) and OpenImageIO + numpy in this Python.
"""
import glob
import json
import os
import shutil
import tempfile
import unittest


from blender_helpers import BLENDER, ROOT, blender_version_string, run
from cslf_capture import manifest as mf


class Driver(unittest.TestCase):
    """./cslf capture / truth / capture --merge with an example builder script as the scene."""

    def test_driver(self):
        tmp = tempfile.mkdtemp(prefix="cslf_drv_")
        try:
            env = {"CSLF_SCENE_CACHE": os.path.join(tmp, "cache")}
            if os.environ.get("BLENDER"):
                env["BLENDER"] = os.environ["BLENDER"]
            cslf = os.path.join(ROOT, "cslf")
            scene = os.path.join(ROOT, "examples", "cornell_box.py")
            for k in (1, 2):
                p = run([cslf, "capture", scene, "-o", os.path.join(tmp, "s%d" % k),
                         "--angular", "1", "--spatial", "8", "--samples", "1",
                         "--shard", "%d/2" % k], env=env)
                self.assertIn("views/s", p.stdout)
            self.assertEqual(len(glob.glob(os.path.join(tmp, "cache", "cornell_box-*.blend"))), 1)
            run([cslf, "capture", "--merge", os.path.join(tmp, "s1"), os.path.join(tmp, "s2"),
                 "-o", os.path.join(tmp, "all")], env=env)
            man = mf.read(os.path.join(tmp, "all", "manifest.json"))
            self.assertTrue(man["complete"])
            self.assertEqual(len(man["views"]), 30)
            views = os.path.join(tmp, "v.json")
            with open(views, "w") as f:
                json.dump({"views": [{"eye": [0, -3.9, 0], "target": [0, 0, 0], "up": [0, 0, 1],
                                      "fov_deg": 40, "width": 16, "height": 16}]}, f)
            run([cslf, "truth", scene, "--views", views, "-o", os.path.join(tmp, "truth"),
                 "--samples", "1"], env=env)
            for f in ("view_000.exr", "view_000.png", "truth.json"):
                self.assertTrue(os.path.exists(os.path.join(tmp, "truth", f)), f)
            p = run([cslf, "capture", os.path.join(tmp, "missing.blend"), "-o", tmp], env=env,
                    check=False)
            self.assertNotEqual(p.returncode, 0)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

    def test_blender_spec(self):
        """--blender takes this test's Blender by its path (an artist's own build), and says
        what it takes when the spec is none of a version, 'debian' or an executable."""
        tmp = tempfile.mkdtemp(prefix="cslf_spec_")
        try:
            cslf = os.path.join(ROOT, "cslf")
            scene = os.path.join(ROOT, "examples", "cornell_box.py")
            env = {"CSLF_SCENE_CACHE": os.path.join(tmp, "cache"), "BLENDER": ""}
            out = os.path.join(tmp, "cap")
            run([cslf, "capture", scene, "--blender", os.path.abspath(BLENDER), "-o", out,
                 "--angular", "1", "--spatial", "8", "--samples", "1", "--pairs", "+Z:-Z"],
                env=env)
            man = mf.read(os.path.join(out, "manifest.json"))
            self.assertTrue(man["complete"])
            self.assertEqual(man["render"]["blender_version"], blender_version_string())
            for spec in ("4.x", os.path.join(tmp, "no-such-blender")):
                p = run([cslf, "capture", scene, "--blender", spec, "-o", out], env=env,
                        check=False)
                self.assertEqual(p.returncode, 1)
                self.assertIn("--blender '%s' is neither a version (4.5, 5.0), 'debian', nor a "
                              "Blender executable" % spec, p.stderr)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    unittest.main()
