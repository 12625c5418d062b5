"""Unit tests of the config identity the manifest records (blender_capture/cslf_capture/
ocio_identity.py; no Blender): python3 -m unittest -v test_ocio_identity"""
import hashlib
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "blender_capture"))

from cslf_capture import manifest as mf  # noqa: E402
from cslf_capture import ocio_identity as oi  # noqa: E402

CONFIG = b"""# a comment
ocio_profile_version: 2.4
name: "studio-config"
description: RRT version ut33
roles:
  name: not-top-level
"""


class ConfigIdentity(unittest.TestCase):
    def test_top_level_keys_and_the_hash_of_the_bytes(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "config.ocio")
            with open(path, "wb") as f:
                f.write(CONFIG)
            ident = oi.config_identity(path)
        self.assertEqual(ident["name"], "studio-config")
        self.assertEqual(ident["description"], "RRT version ut33")
        self.assertEqual(ident["profile_version"], "2.4")
        self.assertEqual(ident["sha256"], hashlib.sha256(CONFIG).hexdigest())

    def test_a_config_without_name_or_description(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "config.ocio")
            with open(path, "wb") as f:
                f.write(b"ocio_profile_version: 2\ndescription: |\n  two\n  lines\n")
            ident = oi.config_identity(path)
        self.assertEqual((ident["name"], ident["description"]), ("", ""))

    def test_the_identity_is_not_a_setting(self):
        # a resume on a machine whose build keeps its config elsewhere is not refused
        cm = {"view_transform": "AgX", "ocio_config": "/a/config.ocio", "ocio_config_sha256": "x",
              "ocio_config_name": "", "ocio_config_description": "d",
              "ocio_profile_version": "2", "blender_build": "4.5.17 (build y)"}
        man = {"render": {"colour_management": cm}}
        self.assertEqual(mf.settings_of(man)["render"]["colour_management"],
                         {"view_transform": "AgX"})


if __name__ == "__main__":
    unittest.main()
