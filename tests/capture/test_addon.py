"""Headless Blender tests of the capture (label 'blender'): the add-on: headless, as an Extension
and in the user interface.

Run one group:  /usr/bin/python3 -m unittest -v test_addon.Addon   (from tests/capture)
Needs Blender 3.4+ on PATH (or $BLENDER) and OpenImageIO + numpy in this Python.
"""
import os
import re
import shutil
import sys
import tempfile
import unittest


from blender_helpers import BLENDER, HERE, ROOT, blender_features, build_scene, run


def with_display(cmd):
    """cmd under a virtual display when xvfb-run is installed (the add-on's Play opens a
    window)."""
    return ["xvfb-run", "-a", "-s", "-screen 0 640x480x24"] + \
        cmd if shutil.which("xvfb-run") else cmd


def play_env(screenshot):
    """The player started by the add-on renders two frames, writes screenshot and exits."""
    return {"CSLF_PLAY_ARGS": "--frames 2 --width 160 --height 120 --screenshot " + screenshot,
            "CSLF_TEST_SCREENSHOT": screenshot}


class Addon(unittest.TestCase):
    def test_addon_enable_and_run(self):
        tmp = tempfile.mkdtemp(prefix="cslf_addon_")
        try:
            scripts = os.path.join(tmp, "scripts")
            os.makedirs(os.path.join(scripts, "addons"))
            os.symlink(os.path.join(ROOT, "blender_capture", "cslf_capture"),
                       os.path.join(scripts, "addons", "cslf_capture"))
            blend = os.path.join(tmp, "marker.blend")
            build_scene("marker", blend)
            shot = os.path.join(tmp, "play.png")
            p = run(with_display([BLENDER, "-b", "--factory-startup", blend, "--python-exit-code",
                                  "1", "--python", os.path.join(HERE, "blender_addon_check.py"),
                                  "--", os.path.join(tmp, "cap")]),
                    env=dict(play_env(shot), BLENDER_USER_SCRIPTS=scripts))
            self.assertIn("ADDON CHECK OK", p.stdout)
            if shutil.which("xvfb-run"):
                self.assertIn("PLAY CHECK OK", p.stdout)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


class Extension(unittest.TestCase):
    """The Blender 4.2+ Extension package: validated and built by Blender's own extension
    command, installed into a repository, enabled as bl_ext.user_default.cslf_capture, its
    operator run headless like the legacy add-on's."""

    def test_extension_builds_installs_and_runs(self):
        if blender_features()["version"] < [4, 2]:
            self.skipTest("extensions are Blender 4.2+ (this Blender installs the legacy add-on)")
        tmp = tempfile.mkdtemp(prefix="cslf_extension_")
        try:
            src = run([sys.executable, os.path.join(ROOT, "blender_capture", "extension_source.py"),
                       os.path.join(tmp, "source")]).stdout.strip()
            p = run([BLENDER, "-b", "--command", "extension", "validate", src])
            self.assertIn("Success parsing TOML", p.stdout)
            run([BLENDER, "-b", "--command", "extension", "build", "--source-dir", src,
                 "--output-dir", tmp])
            with open(os.path.join(src, "blender_manifest.toml")) as f:
                version = re.search(r'^version = "([0-9.]+)"', f.read(), re.M).group(1)
            with open(os.path.join(src, "__init__.py")) as f:  # the legacy version agrees
                legacy = re.search(r'"version": \(([0-9, ]+)\)', f.read()).group(1)
            self.assertEqual(version, ".".join(x.strip() for x in legacy.split(",")))
            package = os.path.join(tmp, "cslf_capture-%s.zip" % version)
            self.assertTrue(os.path.isfile(package))
            env = {"BLENDER_USER_EXTENSIONS": os.path.join(tmp, "extensions"),
                   "BLENDER_USER_CONFIG": os.path.join(tmp, "config")}
            p = run([BLENDER, "-b", "--command", "extension", "install-file", "--repo",
                     "user_default", package], env=env)
            self.assertIn('Installed "cslf_capture"', p.stdout)
            self.assertTrue(os.path.isfile(os.path.join(
                tmp, "extensions", "user_default", "cslf_capture", "limits.json")))
            blend = os.path.join(tmp, "marker.blend")
            build_scene("marker", blend)
            p = run([BLENDER, "-b", "--factory-startup", blend, "--python-exit-code", "1",
                     "--python", os.path.join(HERE, "blender_addon_check.py"), "--",
                     os.path.join(tmp, "cap"), "bl_ext.user_default.cslf_capture"],
                    env=dict(env, CSLF_BUILD=os.path.join(ROOT, "build")))
            self.assertIn("ADDON CHECK OK", p.stdout)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


class AddonGui(unittest.TestCase):
    """The modal operator with a window (Xvfb + Mesa): timer-driven views, progress, status."""

    @unittest.skipUnless(shutil.which("xvfb-run"), "xvfb-run is not installed")
    def test_addon_modal_with_window(self):
        tmp = tempfile.mkdtemp(prefix="cslf_addon_gui_")
        try:
            blend = os.path.join(tmp, "long.blend")
            build_scene("marker_long", blend)  # elongated: a small pilot for the Budget run
            p = run(["xvfb-run", "-a", BLENDER, "--factory-startup", blend, "--python",
                     os.path.join(HERE, "blender_addon_gui_check.py"), "--",
                     os.path.join(tmp, "cap")], check=False)
            if "ADDON GUI CHECK OK" not in p.stdout and (
                    "GPU" in p.stderr or "OpenGL" in p.stderr or "GLX" in p.stderr):
                self.skipTest("no usable OpenGL under xvfb: " + p.stderr[-300:])
            self.assertIn("ADDON GUI CHECK OK", p.stdout, p.stdout[-2000:] + p.stderr[-2000:])
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    unittest.main()
