"""Headless Blender tests of the capture (label 'blender'): which Blender rendered: its build in
the manifest, resume and merge across builds.

Run one group:  /usr/bin/python3 -m unittest -v test_builds.Builds   (from tests/capture)
Needs Blender 3.4+ on PATH (or $BLENDER) and OpenImageIO + numpy in this Python.
"""
import math
import os
import re
import shutil
import subprocess
import tempfile
import unittest

import numpy as np

from blender_helpers import BLENDER, CLI, blender_features, build_scene, capture, read_exr, run
from cslf_capture import manifest as mf


class Builds(unittest.TestCase):
    """What differs between Blender builds: denoising where the build has OpenImageDenoise and
    a clear error where it has not, the working colour space (5.0), the build recorded and
    resuming across builds refused."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="cslf_builds_")
        cls.features = blender_features()
        cls.blend = os.path.join(cls.tmp, "lit.blend")
        build_scene("lit", cls.blend)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def _capture(self, name, *args, check=True):
        out = os.path.join(self.tmp, name)
        p = capture(self.blend, out, "--angular", "1", "--spatial", "32", "--samples", "1",
                    "--seed", "3", "--pairs", "+Z:-Z", *args, check=check)
        return out, p

    def _floor_view(self, out):
        """The view from the top face's sample point down to the floor, and the manifest."""
        man = mf.read(os.path.join(out, "manifest.json"))
        v = [v for v in man["views"] if (v["m"], v["n"]) == (4, 5)][0]
        px, _ = read_exr(os.path.join(out, v["file"]))
        return px, man

    def test_the_build_is_recorded_and_resuming_on_another_is_refused(self):
        out, _ = self._capture("build")
        man = mf.read(os.path.join(out, "manifest.json"))
        version = "%d.%d" % tuple(self.features["version"])
        self.assertTrue(man["render"]["blender_version"].startswith(version))
        self.assertRegex(man["render"]["blender_build"], r"^%s.* \(build \S+\)$"
                         % re.escape(version))
        # as if another build had started it: the rerun refuses, naming both builds
        man["render"]["blender_build"] = "2.93.0 (build 0123456789ab)"
        mf.write_atomic(os.path.join(out, "manifest.json"), man)
        p = self._capture("build", check=False)[1]
        self.assertEqual(p.returncode, 1)
        self.assertIn("it was made with Blender 2.93.0 (build 0123456789ab), this is Blender %s"
                      % version, p.stderr)
        self.assertIn("resuming or merging across Blender builds is refused", p.stderr)

    def test_denoising_off_by_default_and_oidn_where_the_build_has_it(self):
        out, _ = self._capture("noisy")
        noisy, man = self._floor_view(out)
        self.assertEqual(man["render"]["denoising"], {"mode": "off", "denoised": False})
        # auto: OpenImageDenoise where the build has it, else none, said in the log
        out, p = self._capture("auto", "--denoise", "auto")
        d = mf.read(os.path.join(out, "manifest.json"))["render"]["denoising"]
        self.assertEqual((d["mode"], d["denoised"]), ("auto", self.features["oidn"]))
        if not self.features["oidn"]:
            self.assertIn("--denoise auto: this Blender (%d.%d" % tuple(self.features["version"]),
                          p.stdout)
            p = self._capture("oidn", "--denoise", "oidn", check=False)[1]
            self.assertEqual(p.returncode, 1)
            self.assertIn("--denoise oidn: this Blender (%d.%d" % tuple(self.features["version"]),
                          p.stderr)
            self.assertIn("was built without OpenImageDenoise", p.stderr)
            return
        self.assertEqual(d["denoiser"], "OPENIMAGEDENOISE")
        out, _ = self._capture("oidn", "--denoise", "oidn")
        clean, man = self._floor_view(out)
        d = man["render"]["denoising"]
        self.assertEqual((d["mode"], d["denoised"], d["denoiser"], d["denoising_input_passes"]),
                         ("oidn", True, "OPENIMAGEDENOISE", "RGB_ALBEDO_NORMAL"))
        # the floor's pixel-to-pixel noise: the denoised view's is at most a third of the
        # noisy one's (1 sample: the noisy floor's neighbours differ by tens of per cent)

        def roughness(px):
            lum = px[4:-4, 4:-4, :3].mean(axis=2)
            return float(np.abs(np.diff(lum, axis=1)).mean() / max(lum.mean(), 1e-6))
        self.assertGreater(roughness(noisy), 0.1)
        self.assertLess(roughness(clean), roughness(noisy) / 3.0)
        # and it keeps the picture: mean brightness within 10 %
        self.assertAlmostEqual(float(clean[..., :3].mean()) / float(noisy[..., :3].mean()), 1.0,
                               delta=0.1)

    def test_the_colour_management_and_its_config_are_recorded(self):
        # the factory default view transform (Filmic before 4.0, AgX since), and a look,
        # exposure and gamma the artist set
        version = tuple(self.features["version"])
        view = "Filmic" if version < (4, 0) else "AgX"
        look = "Medium High Contrast" if version < (4, 0) else "AgX - Punchy"
        blend = os.path.join(self.tmp, "graded.blend")
        run([BLENDER, "-b", "--factory-startup", self.blend, "--python-exit-code", "1",
             "--python-expr", "import bpy; s = bpy.context.scene; "
             "assert s.view_settings.view_transform == %r, s.view_settings.view_transform; "
             "s.view_settings.look = %r; s.view_settings.exposure = 0.75; "
             "s.view_settings.gamma = 1.25; bpy.ops.wm.save_as_mainfile(filepath=%r)"
             % (view, look, blend)])
        out = os.path.join(self.tmp, "graded")
        capture(blend, out, "--angular", "1", "--spatial", "32", "--samples", "1",
                "--pairs", "+Z:-Z")
        cm = mf.read(os.path.join(out, "manifest.json"))["render"]["colour_management"]
        self.assertEqual((cm["display_device"], cm["view_transform"], cm["look"]),
                         ("sRGB", view, look))
        self.assertAlmostEqual(cm["exposure"], 0.75, places=6)
        self.assertAlmostEqual(cm["gamma"], 1.25, places=6)
        self.assertTrue(cm["blender_version"].startswith("%d.%d" % version))
        # Blender's own config of this build: it exists, is the file hashed, and defines the
        # view and the look by these names
        config = cm["ocio_config"]
        self.assertTrue(config.endswith(os.path.join("datafiles", "colormanagement",
                                                     "config.ocio")), config)
        self.assertEqual(cm["ocio_config_sha256"], mf.sha256_file(config))
        text = open(config, encoding="utf-8").read()
        self.assertRegex(text, r"- !<View> \{name: %s," % re.escape(view))
        self.assertRegex(text, r"- !<Look>\n\s+name: %s\n" % re.escape(look))
        # its identity: Blender's configs have a description and no name; 5.0's is profile 2.4
        self.assertEqual((cm["ocio_config_name"], cm["ocio_config_description"]),
                         ("", "RRT version ut33"))
        self.assertEqual(cm["ocio_profile_version"], "2.4" if version >= (5, 0) else "2")
        self.assertTrue(cm["blender_build"].startswith(cm["blender_version"] + " (build "))
        # packed, the file records it, and cslf-render shows the view with this very config
        # (5.0's read down-converted by Debian's OpenColorIO 2.1), without a warning
        pack, render = os.environ.get("CSLF_PACK"), os.environ.get("CSLF_RENDER")
        if not (pack and render):
            self.skipTest("CSLF_PACK and CSLF_RENDER (cslf-pack, cslf-render) not given")
        packed = os.path.join(self.tmp, "graded.cslf")
        p = run([pack, out, "-o", packed])
        self.assertIn("sha256 %s of Blender %s" % (cm["ocio_config_sha256"], cm["blender_build"]),
                      p.stdout)
        # an official build's config is found under the bpy home the tests run with (ctest
        # gives it; BLENDER is a wrapper outside it)
        r = run([render, packed, "--orbit", "1", "--size", "16", "--interp", "BLI", "-o",
                 os.path.join(self.tmp, "graded_frames")])
        self.assertIn("view transform: %s, look %s, exposure +0.75 EV, gamma 1.25, display sRGB (%s"
                      % (view, look, config), r.stdout)
        self.assertNotIn("warning", r.stderr)

    def test_the_scene_camera_is_recorded(self):
        blend = os.path.join(self.tmp, "camera.blend")
        run([BLENDER, "-b", "--factory-startup", self.blend, "--python-exit-code", "1",
             "--python-expr", "import bpy, math; d = bpy.data.cameras.new('c'); "
             "d.sensor_fit = 'VERTICAL'; d.angle_y = math.radians(30.0); "
             "o = bpy.data.objects.new('c', d); bpy.context.scene.collection.objects.link(o); "
             "o.location = (0.5, -4.0, 0.25); o.rotation_euler = (math.pi / 2, 0, 0); "
             "bpy.context.scene.camera = o; bpy.context.scene.render.resolution_x = 320; "
             "bpy.context.scene.render.resolution_y = 200; "
             "bpy.context.scene.render.resolution_percentage = 50; "
             "bpy.ops.wm.save_as_mainfile(filepath=%r)" % blend])
        out = os.path.join(self.tmp, "camera")
        capture(blend, out, "--angular", "1", "--spatial", "8", "--samples", "1", "--pairs",
                "+Z:-Z")
        cam = mf.read(os.path.join(out, "manifest.json"))["scene"]["camera"]
        for got, want in zip(cam["eye"], (0.5, -4.0, 0.25)):
            self.assertAlmostEqual(got, want, places=5)
        d = [t - e for t, e in zip(cam["target"], cam["eye"])]  # looking along +Y
        self.assertAlmostEqual(d[1] / math.sqrt(sum(x * x for x in d)), 1.0, places=5)
        self.assertAlmostEqual(cam["up"][2], 1.0, places=5)
        self.assertAlmostEqual(cam["fov_deg"], 30.0, places=3)
        self.assertEqual((cam["width"], cam["height"]), (160, 100))
        # no camera: null
        out = os.path.join(self.tmp, "no_camera")
        capture(self.blend, out, "--angular", "1", "--spatial", "8", "--samples", "1",
                "--pairs", "+Z:-Z")
        self.assertIsNone(mf.read(os.path.join(out, "manifest.json"))["scene"]["camera"])

    def test_in_a_terminal_the_progress_is_one_updating_line(self):
        """Under a pseudo-terminal the per-view lines overwrite each other ("\\r"); through a
        pipe (every other test) each view has its own line."""
        import pty
        out = os.path.join(self.tmp, "tty")
        master, slave = pty.openpty()
        p = subprocess.Popen([BLENDER, "-b", "--factory-startup", self.blend,
                              "--python-exit-code", "1", "--python", CLI, "--", "capture", "-o",
                              out, "--angular", "1", "--spatial", "8", "--samples", "1"],
                             stdout=slave, stderr=slave)
        os.close(slave)
        data = b""
        while True:
            try:
                chunk = os.read(master, 65536)
            except OSError:  # the terminal closed: the capture ended
                break
            if not chunk:
                break
            data += chunk
        os.close(master)
        self.assertEqual(p.wait(), 0)
        text = data.decode(errors="replace")
        progress = [line for line in re.split(r"[\r\n]+", text)
                    if re.match(r"cslf capture: \d+/30 views ", line)]
        self.assertEqual(len(progress), 30)  # each view reported ...
        self.assertEqual(text.count("\r" + "cslf capture: "), 30)  # ... over the same line
        self.assertLess(text.count("\n"), 12)
        self.assertIn("30/30 views", text)
        self.assertIn("(complete)", text.splitlines()[-1])

    def test_a_working_space_other_than_rec709_is_refused(self):
        if not self.features["working_space"]:
            self.skipTest("this Blender has no per-file working space (5.0 adds it)")
        blend = os.path.join(self.tmp, "acescg.blend")
        run([BLENDER, "-b", "--factory-startup", self.blend, "--python-exit-code", "1",
             "--python-expr", "import bpy; bpy.ops.wm.set_working_color_space("
             "working_space='ACEScg', convert_colors=False); "
             "bpy.ops.wm.save_as_mainfile(filepath=%r)" % blend])
        p = capture(blend, os.path.join(self.tmp, "acescg"), "--angular", "1", "--spatial",
                    "8", "--samples", "1", check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("the blend file's colour working space is ACEScg", p.stderr)
        self.assertIn("Working Space to Linear Rec.709", p.stderr)


if __name__ == "__main__":
    unittest.main()
