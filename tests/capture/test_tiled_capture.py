"""Headless Blender tests of the capture (label 'blender'): the tiled camera path and --camera-path.

Run one group (from tests/capture):
  /usr/bin/python3 -m unittest -v test_tiled_capture.TiledCamera
Needs Blender 3.4+ on PATH (or $BLENDER) and OpenImageIO + numpy in this Python.
"""
import glob
import json
import math
import os
import re
import shutil
import sys
import tempfile
import unittest

import numpy as np

from blender_helpers import BLENDER, CLI, ROOT, build_scene, capture, check_marker, read_exr, run
from cslf_capture import manifest as mf
from scenes import MARKER_LONG, RADIUS_LONG


def tiled_camera_support():
    """(True, "") when $BLENDER can render the tiled path (custom OSL cameras), else (False,
    why), by running the capture's own feature test inside it."""
    p = run([BLENDER, "-b", "--factory-startup", "--python-exit-code", "1", "--python-expr",
             "import json, sys; sys.path.insert(0, %r); from cslf_capture import tiled_camera; "
             "print('TILED ' + json.dumps(tiled_camera.available()))"
             % os.path.join(ROOT, "blender_capture")], check=False)
    m = re.search(r"^TILED (.*)$", p.stdout, re.M)
    if not m:
        return False, "the feature test did not run: " + (p.stdout + p.stderr)[-300:]
    ok, why = json.loads(m.group(1))
    return ok, why


def read_views(outdir, man):
    """{name: (pixels H x W x 5, spec)} of a capture's views."""
    return {v["name"]: read_exr(os.path.join(outdir, v["file"])) for v in man["views"]}


class TiledCamera(unittest.TestCase):
    """--camera-path tiled (an OSL custom camera, many views per render) against the per-view
    loop: the same files, channels and header keys, the same pixels within the noise of
    another seed, the same depth to float precision, the same coverage; resume and shards.

    Scene 'gradient': a sphere emitting its own position as colour, so a pixel's colour says
    where its ray hit. The noise scale is that of the per-view capture with another seed
    (seed 4 against 3): with no light, only the pixel filter's jitter differs. The Depth and
    Position passes come from each pixel's first sample, which Cycles shoots through the
    pixel's centre, so depth agrees to float precision (1e-4 relative here)."""

    ARGS = ["--angular", "2", "--spatial", "16", "--samples", "16"]

    @classmethod
    def setUpClass(cls):
        ok, why = tiled_camera_support()
        if not ok:
            raise unittest.SkipTest("%s cannot render the tiled path: %s (set BLENDER to a "
                                    "Blender 4.5+ with Cycles and OSL)" % (BLENDER, why))
        cls.tmp = tempfile.mkdtemp(prefix="cslf_tiled_")
        cls.blend = os.path.join(cls.tmp, "gradient.blend")
        build_scene("gradient", cls.blend)
        cls.dirs, cls.procs, cls.mans, cls.px = {}, {}, {}, {}
        for key, path, seed in (("tiled", "tiled", "3"), ("per-view", "per-view", "3"),
                                ("other seed", "per-view", "4")):
            out = os.path.join(cls.tmp, key.replace(" ", "_"))
            cls.procs[key] = capture(cls.blend, out, *cls.ARGS, "--seed", seed,
                                     "--camera-path", path)
            cls.dirs[key] = out
            cls.mans[key] = mf.read(os.path.join(out, "manifest.json"))
            cls.px[key] = read_views(out, cls.mans[key])
        cls.names = [v["name"] for v in cls.mans["tiled"]["views"]]

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def stack(self, key):
        return np.array([self.px[key][n][0] for n in self.names])

    def test_same_files_layout_and_manifest(self):
        t, p = self.mans["tiled"], self.mans["per-view"]
        self.assertTrue(t["complete"])
        self.assertEqual(t["render"]["camera_path"], "tiled")
        self.assertEqual(p["render"]["camera_path"], "per-view")
        self.assertIn("camera path: tiled", self.procs["tiled"].stdout)
        self.assertEqual(mf.settings_diff(t, p), [])  # the path is not a setting
        self.assertEqual(self.names, [v["name"] for v in p["views"]])
        self.assertEqual(sorted(os.listdir(os.path.join(self.dirs["tiled"], "views"))),
                         sorted(n + ".exr" for n in self.names))  # no temporaries left
        for n in self.names:
            (a, sa), (_, sb) = self.px["tiled"][n], self.px["per-view"][n]
            self.assertEqual(a.shape, (16, 16, 5))
            self.assertEqual(list(sa.channelnames), list(sb.channelnames))
            self.assertEqual([str(x) for x in sa.channelformats],
                             [str(x) for x in sb.channelformats])
            self.assertEqual(sorted(x.name for x in sa.extra_attribs),
                             sorted(x.name for x in sb.extra_attribs))
            self.assertEqual(sa.get_string_attribute("cslf.view"), n)
            self.assertEqual(sa.get_string_attribute("cycles.ViewLayer.samples"), "16")
        # Blender records render times to 10 ms: these tiny renders may read 0
        self.assertGreaterEqual(t["timing"]["cycles_render_s"], 0.0)
        self.assertGreater(t["timing"]["render_wall_s"], 0.0)
        self.assertTrue(all(v["cycles_render_s"] >= 0 and v["render_s"] > 0
                            for v in t["views"]))

    def test_colour_within_the_noise_of_another_seed(self):
        t, p, q = self.stack("tiled"), self.stack("per-view"), self.stack("other seed")
        self.assertGreater(p[..., :3].max(), 0.9)  # the sphere is seen, bright
        noise = np.abs(q[..., :3] - p[..., :3])
        diff = np.abs(t[..., :3] - p[..., :3])
        self.assertGreater(noise.mean(), 0.0)
        print("\nmean |tiled - per-view| %.5f, |per-view seed 4 - seed 3| %.5f"
              % (diff.mean(), noise.mean()))
        self.assertLess(diff.mean(), 1.25 * noise.mean())
        # the views' border pixels, whose filter samples reach into the guard gap between
        # tiles: a sample of a neighbouring view would show there first
        edge = np.zeros((16, 16), bool)
        edge[:, [0, -1]] = edge[[0, -1], :] = True
        self.assertLess(diff[:, edge].mean(), 1.25 * noise[:, edge].mean())
        self.assertLess(diff.max(), 1.5 * noise.max())
        # per view: the mean colour (a view shifted or another view's would differ by much
        # more than the noise)
        dv = np.abs(t[..., :3].mean(axis=(1, 2)) - p[..., :3].mean(axis=(1, 2)))
        nv = np.abs(q[..., :3].mean(axis=(1, 2)) - p[..., :3].mean(axis=(1, 2)))
        self.assertLess(dv.max(), 1.5 * nv.max())
        # no bias: the signed mean difference is within a tenth of the noise
        self.assertLess(np.abs((t[..., :3] - p[..., :3]).mean()), 0.1 * noise.mean())

    def test_coverage(self):
        t, p, q = self.stack("tiled"), self.stack("per-view"), self.stack("other seed")
        self.assertTrue(np.any(p[..., 3] == 0) and np.any(p[..., 3] > 0.99))  # misses, hits
        self.assertLess(np.abs(t[..., 3] - p[..., 3]).mean(),
                        1.25 * np.abs(q[..., 3] - p[..., 3]).mean())
        cover_t, cover_p, cover_q = (x[..., 3] > 0 for x in (t, p, q))
        self.assertLessEqual((cover_t != cover_p).sum(), 1.5 * (cover_q != cover_p).sum() + 2)

    def test_depth_is_the_ray_distance(self):
        t, p = self.stack("tiled")[..., 4], self.stack("per-view")[..., 4]
        self.assertTrue(np.array_equal(np.isfinite(t), np.isfinite(p)))  # the same hits
        self.assertTrue(np.all(np.isinf(t[self.stack("tiled")[..., 3] == 0])))
        hit = np.isfinite(p)
        self.assertGreater(hit.sum(), 0.3 * hit.size)
        rel = np.abs(t[hit] - p[hit]) / p[hit]
        print("\ndepth: max relative difference %.2g over %d pixels" % (rel.max(), hit.sum()))
        self.assertLess(rel.max(), 1e-4)

    def test_resume_across_paths_and_after_a_kill(self):
        # the per-view path resumes a tiled capture (and the other way round)
        p = capture(self.blend, self.dirs["tiled"], *self.ARGS, "--seed", "3",
                    "--camera-path", "per-view")
        self.assertIn("resuming: 120 of 120 views already done", p.stdout)
        self.assertNotIn("rendered", p.stdout)
        out = os.path.join(self.tmp, "killed")
        p = capture(self.blend, out, *self.ARGS, "--seed", "3", "--camera-path", "tiled",
                    env={"CSLF_CAPTURE_KILL_AFTER": "25"}, check=False)
        self.assertIn(p.returncode, (-9, 137), p.stderr)
        self.assertEqual(len(glob.glob(os.path.join(out, "views", "*.exr"))), 25)
        p = capture(self.blend, out, *self.ARGS, "--seed", "3", "--camera-path", "auto")
        self.assertIn("resuming: 25 of 120 views already done", p.stdout)
        self.assertIn("rendered 95 views", p.stdout)
        man = mf.read(os.path.join(out, "manifest.json"))
        self.assertTrue(man["complete"])
        self.assertEqual(man["render"]["camera_path"], "tiled")
        for v in man["views"]:  # the resumed views are the same rays
            a = read_exr(os.path.join(out, v["file"]))[0][..., 4]
            self.assertTrue(np.array_equal(np.isfinite(a),
                                           np.isfinite(self.px["per-view"][v["name"]][0][..., 4])))
        # --max-views cuts a render's batch
        mv = os.path.join(self.tmp, "max")
        p = capture(self.blend, mv, *self.ARGS, "--camera-path", "tiled", "--max-views", "3")
        self.assertEqual(len(os.listdir(os.path.join(mv, "views"))), 3)
        self.assertIn("stopping after 3 views", p.stdout)

    def test_denoised_as_close_to_the_converged_views_as_the_per_view_loop(self):
        # One denoised render of many views against a render per view, both at 16 samples,
        # measured against the views at 256 samples without denoising. They differ by more
        # than another seed does (a 16 x 16 image is all border to the denoiser, a tile has
        # its frustum's continuation around it), so the test is which is nearer the converged
        # image, overall and on the views' border pixels, where a neighbouring view mixed in
        # by the denoiser would show first.
        px = {}
        for key, path, args in (("tiled", "tiled", ("--denoise", "oidn")),
                                ("per-view", "per-view", ("--denoise", "oidn")),
                                ("converged", "per-view", ("--samples", "256"))):
            out = os.path.join(self.tmp, "denoised_" + key.replace(" ", "_"))
            capture(self.blend, out, *self.ARGS, "--seed", "3", "--camera-path", path, *args)
            man = mf.read(os.path.join(out, "manifest.json"))
            self.assertEqual(man["render"]["camera_path"], path)
            self.assertEqual(man["render"]["denoising"]["denoised"], key != "converged")
            views = read_views(out, man)
            px[key] = np.array([views[n][0] for n in self.names])
        ref = px["converged"][..., :3]
        tiled = np.abs(px["tiled"][..., :3] - ref)
        per_view = np.abs(px["per-view"][..., :3] - ref)
        edge = np.zeros((16, 16), bool)
        edge[:, [0, -1]] = edge[[0, -1], :] = True
        print("\ndenoised, mean |view - 256 samples|: tiled %.5f (border %.5f), per view %.5f "
              "(border %.5f)" % (tiled.mean(), tiled[:, edge].mean(), per_view.mean(),
                                 per_view[:, edge].mean()))
        self.assertLess(tiled.mean(), 1.1 * per_view.mean())
        self.assertLess(tiled[:, edge].mean(), 1.1 * per_view[:, edge].mean())

    def test_tight_box_shards(self):
        """Non-square faces, grids of 1 x 2 .. 4 x 2, shards (every 2nd view of a pair: a
        stride of 2 in the shader): merged, the per-view capture's depth and coverage, and
        the marker where geometry.py puts it."""
        blend = os.path.join(self.tmp, "long.blend")
        build_scene("marker_long", blend)
        args = ["--box", "tight", "--angular", "4", "--spatial", "16", "--samples", "4",
                "--seed", "5"]
        sh = os.path.join(self.tmp, "long_shards")
        for k in (1, 2):
            capture(blend, sh, *args, "--shard", "%d/2" % k, "--camera-path", "tiled")
        merged = os.path.join(self.tmp, "long_merged")
        run([sys.executable, CLI, "merge", sh, "-o", merged])
        whole = os.path.join(self.tmp, "long_per_view")
        capture(blend, whole, *args, "--camera-path", "per-view")
        mm, mw = (mf.read(os.path.join(d, "manifest.json")) for d in (merged, whole))
        self.assertEqual(mf.settings_diff(mm, mw), [])
        self.assertEqual(mm["total_views"], 140)
        self.assertGreater(check_marker(self, merged, MARKER_LONG, RADIUS_LONG, samples=4,
                                        silhouette=True), 15)
        total_diff = total_var = 0.0
        for v in mw["views"]:
            a = read_exr(os.path.join(merged, v["file"]))[0]
            b = read_exr(os.path.join(whole, v["file"]))[0]
            self.assertTrue(np.array_equal(np.isfinite(a[..., 4]), np.isfinite(b[..., 4])),
                            v["name"])
            hit = np.isfinite(b[..., 4])
            if hit.any():
                rel = np.abs(a[..., 4][hit] - b[..., 4][hit]) / b[..., 4][hit]
                self.assertLess(rel.max(), 1e-4, v["name"])
            # coverage: a pixel's alpha from 4 samples has variance p (1 - p) / 4; the two
            # captures' sums may differ by 4 standard deviations of their difference
            p = np.clip(0.5 * (a[..., 3] + b[..., 3]), 0.0, 1.0)
            var = 2.0 * float((p * (1.0 - p) / 4.0).sum())
            diff = float(a[..., 3].sum() - b[..., 3].sum())
            self.assertLess(abs(diff), 4.0 * math.sqrt(var) + 0.5, v["name"])
            total_diff += diff
            total_var += var
        # and no bias over all 140 views
        self.assertLess(abs(total_diff), 4.0 * math.sqrt(total_var) + 0.5)


class CameraPath(unittest.TestCase):
    """--camera-path on any build: auto takes the tiled path exactly where the feature test
    finds custom cameras; tiled on a build without them is an error naming why."""

    def test_choice(self):
        ok, why = tiled_camera_support()
        tmp = tempfile.mkdtemp(prefix="cslf_path_")
        try:
            blend = os.path.join(tmp, "marker.blend")
            build_scene("marker", blend)
            args = ["--angular", "1", "--spatial", "8", "--samples", "1", "--denoise", "off",
                    "--max-views", "2"]
            p = capture(blend, os.path.join(tmp, "auto"), *args)
            man = mf.read(os.path.join(tmp, "auto", "manifest.json"))
            self.assertEqual(man["render"]["camera_path"], "tiled" if ok else "per-view")
            p = capture(blend, os.path.join(tmp, "tiled"), *args, "--camera-path", "tiled",
                        check=False)
            if ok:
                self.assertEqual(p.returncode, 0, p.stderr)
            else:
                self.assertEqual(p.returncode, 1)
                self.assertIn("cslf capture: error: --camera-path tiled: %s" % why, p.stderr)
            p = capture(blend, os.path.join(tmp, "bad"), *args, "--camera-path", "both",
                        check=False)
            self.assertEqual(p.returncode, 2)  # argparse
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    unittest.main()
