"""Unit tests of the capture without Blender: CaptureSettings and the limits' checks
(settings.py, limits.py), against lib/limits.json.

python3 -m unittest -v test_settings   (from tests/capture)
"""
import json
import os
import unittest

from unit_helpers import HERE
from cslf_capture import limits, manifest
from cslf_capture.errors import CaptureError
from cslf_capture.settings import CaptureSettings

LIMITS_JSON = os.path.join(HERE, "..", "..", "lib", "limits.json")


class Limits(unittest.TestCase):
    def test_the_constants_are_the_jsons(self):
        with open(LIMITS_JSON) as f:
            data = json.load(f)
        self.assertEqual((limits.MIN_ANGULAR, limits.MAX_ANGULAR),
                         (data["angular"]["min"], data["angular"]["max"]))
        self.assertEqual((limits.MIN_SPATIAL, limits.MAX_SPATIAL),
                         (data["spatial"]["min"], data["spatial"]["max"]))
        self.assertEqual((limits.MIN_ENVIRONMENT_WIDTH, limits.MAX_ENVIRONMENT_WIDTH),
                         (data["environment_width"]["min"], data["environment_width"]["max"]))

    def test_each_check_names_its_option_and_range(self):
        for check, bad, text in (
                (limits.check_angular, limits.MAX_ANGULAR + 1, "--angular must be 1..1024"),
                (limits.check_spatial, 0, "--spatial must be 1..8192"),
                (limits.check_environment_width, 5, "--environment-size must be even, 4..8192")):
            with self.assertRaises(CaptureError) as cm:
                check(bad)
            self.assertIn(text, str(cm.exception))
        self.assertEqual(limits.check_angular(limits.MAX_ANGULAR), limits.MAX_ANGULAR)

    def test_the_manifest_reader_checks_them(self):
        import tempfile
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "manifest.json")
            with open(path, "w") as f:
                json.dump({"format": manifest.FORMAT, "version": manifest.VERSION,
                           "angular_resolution": 8, "spatial_resolution": 99999}, f)
            with self.assertRaises(CaptureError) as cm:
                manifest.read(path)
            self.assertIn("spatial_resolution must be 1..8192", str(cm.exception))


class Settings(unittest.TestCase):
    def test_defaults(self):
        s = CaptureSettings()
        self.assertEqual((s.angular, s.spatial, s.box_mode, s.face_samples_mode), (8, 64, "tight",
                                                                                   "proportional"))
        self.assertEqual(CaptureSettings(box_mode="cube").face_samples_mode, "uniform")
        self.assertIsNone(s.shard_record)
        self.assertEqual(CaptureSettings(shard=(2, 4)).shard_record, {"k": 2, "m": 4})

    def test_frozen(self):
        with self.assertRaises(AttributeError):
            CaptureSettings().angular = 3

    def test_replace_checks_again(self):
        s = CaptureSettings().replace(angular=4)
        self.assertEqual(s.angular, 4)
        with self.assertRaises(CaptureError):
            s.replace(environment_size=7)

    def test_messages_name_the_option(self):
        for kwargs, text in (
                ({"angular": 0}, "--angular must be 1..1024"),
                ({"environment_size": 8194}, "--environment-size must be even, 4..8192"),
                ({"face_samples": "dense"}, "--face-samples must be one of uniform, proportional"),
                ({"environment": "sometimes"}, "--environment must be one of auto, always, never"),
                ({"camera_path": "x"}, "--camera-path must be one of auto, tiled, per-view"),
                ({"shard": (3, 2)}, "shard 3 of 2 does not exist"),
                ({"grids": ((1, 1),) * 6}, "do not have N = 8 as their largest count"),
                ({"budget_bytes": 10 ** 6, "pilot_samples": 0}, "--pilot-samples must be >= 1"),
                ({"pilot_only": True}, "--pilot-only needs --budget"),
                ({"box_object": " "}, "--box-object needs an object's name")):
            with self.assertRaises(CaptureError, msg=kwargs) as cm:
                CaptureSettings(**kwargs)
            self.assertIn(text, str(cm.exception))


if __name__ == "__main__":
    unittest.main()
