"""The capture's bpy-free modules import without Blender, and the Blender part needs it.

python3 -m unittest -v test_bpy_free   (from tests/capture)
"""
import os
import subprocess
import sys
import unittest

from unit_helpers import HERE

PACKAGE = os.path.join(HERE, "..", "..", "blender_capture", "cslf_capture")
# the pure-Python part: unit-tested without Blender, shared with the merge and the tests
BPY_FREE = ("baked_view", "budget", "depth", "errors", "exr", "exr_writer", "geometry",
            "integrity", "limits", "manifest", "ocio_identity", "programs", "settings",
            "tiled_views", "timing")
# the Blender part: scene, capture session, budget session, truth renders, the add-on
BLENDER_PART = ("addon", "blender_cameras", "blender_scene", "budget_session", "capture_session",
                "render", "tiled_camera", "truth")


def import_without_bpy(module):
    """(exit status, stderr) of importing cslf_capture.MODULE where bpy cannot be imported."""
    code = ("import sys; sys.modules.update(bpy=None, mathutils=None, _cycles=None); "
            "sys.path.insert(0, %r); import cslf_capture.%s" % (os.path.dirname(PACKAGE), module))
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    return p.returncode, p.stderr


class BpyFree(unittest.TestCase):
    def test_every_module_is_in_one_part(self):
        modules = {f[:-3] for f in os.listdir(PACKAGE) if f.endswith(".py") and f != "__init__.py"}
        self.assertEqual(modules, set(BPY_FREE) | set(BLENDER_PART))

    def test_the_pure_part_imports_without_bpy(self):
        for module in BPY_FREE:
            rc, err = import_without_bpy(module)
            self.assertEqual(rc, 0, "%s: %s" % (module, err))

    def test_the_blender_part_needs_bpy(self):
        for module in BLENDER_PART:
            rc, err = import_without_bpy(module)
            self.assertNotEqual(rc, 0, module)
            self.assertIn("bpy", err, module)


if __name__ == "__main__":
    unittest.main()
