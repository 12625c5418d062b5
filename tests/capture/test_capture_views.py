"""Headless Blender tests of the capture (label 'blender'): where the marker lands in the views:
the cube box, near a face's edge, the tight box, face pairs.

Run one group:  /usr/bin/python3 -m unittest -v test_capture_views.Marker   (from tests/capture)
Needs Blender 3.4+ on PATH (or $BLENDER) and OpenImageIO + numpy in this Python.
"""
import glob
import math
import os
import shutil
import sys
import tempfile
import unittest

import numpy as np

from blender_helpers import (BLENDER, CLI, HERE, build_scene, capture, check_marker, load_box,
                             quad_points, read_exr, run)
from cslf_capture import geometry as g
from cslf_capture import manifest as mf
from scenes import (BOX_EMPTY, GROUND_SIZE, MARKER, MARKER_EDGE, MARKER_LONG, MARKER_TIGHT,
                    QUAD_EDGE, RADIUS, RADIUS_LONG, RADIUS_TIGHT)


class Marker(unittest.TestCase):
    """N=2, W=16, 4 samples: names, manifest, EXR layout, samples metadata, marker pixels."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="cslf_cap_")
        cls.blend = os.path.join(cls.tmp, "marker.blend")
        build_scene("marker", cls.blend)
        cls.out = os.path.join(cls.tmp, "cap")
        cls.proc = capture(cls.blend, cls.out, "--angular", "2", "--spatial", "16",
                           "--samples", "4", "--depth", "half")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_views_and_manifest(self):
        man = mf.read(os.path.join(self.out, "manifest.json"))
        self.assertTrue(man["complete"])
        self.assertEqual(man["angular_resolution"], 2)
        self.assertEqual(man["spatial_resolution"], 16)
        # the default box is tight; this scene's bounds are a cube, so its grids are N x N
        self.assertEqual(man["box"]["mode"], "tight")
        self.assertEqual(man["face_samples"], [[2, 2]] * 6)
        self.assertEqual(man["total_views"], 120)
        self.assertIn("sample grids: +X 2x2, -X 2x2, +Y 2x2, -Y 2x2, +Z 2x2, -Z 2x2 (proportional "
                      "to the box's sides, N = 2 along the longest); 120 views", self.proc.stdout)
        names = sorted(v["name"] for v in man["views"])
        self.assertEqual(names, sorted(v["name"] for v in mf.all_views(2)))
        self.assertEqual(len(names), 120)
        self.assertTrue(all(v["done"] for v in man["views"]))
        files = sorted(os.path.basename(p) for p in glob.glob(os.path.join(self.out, "views", "*")))
        self.assertEqual(files, sorted(n + ".exr" for n in names))  # no temporaries left
        self.assertEqual(man["render"]["cycles"]["samples"], 4)
        version = man["render"]["blender_version"].split()[0]
        self.assertGreaterEqual(tuple(int(x) for x in version.split(".")[:2]), (3, 4))
        self.assertEqual(len(man["scene"]["sha256"]), 64)
        # the box: cube around the corners (-1,-1,-1)..(1,1,1) with a 1% margin
        self.assertTrue(all(abs(c) < 1e-6 for c in man["box"]["center"]))
        for h in man["box"]["half_extents"]:
            self.assertAlmostEqual(h, 1.02, places=5)
        self.assertIn("views/s", self.proc.stdout)
        self.assertIn("ETA", self.proc.stdout)
        self.assertIn("overhead", self.proc.stdout)

    def test_exr_layout_and_samples(self):
        for v in mf.all_views(2):
            px, spec = read_exr(os.path.join(self.out, v["file"]))
            self.assertEqual((spec.width, spec.height), (16, 16))
            self.assertEqual(list(spec.channelnames), ["R", "G", "B", "A", "Z"])
            self.assertEqual([str(t) for t in spec.channelformats] or ["half"] * 5,
                             ["half"] * 5)
            self.assertEqual(spec.get_string_attribute("compression"), "zip")
            self.assertEqual(spec.get_string_attribute("cycles.ViewLayer.samples"), "4")
            self.assertEqual(spec.get_string_attribute("cslf.view"), v["name"])
            a, z = px[:, :, 3], px[:, :, 4]
            self.assertTrue(np.all(a >= 0) and np.all(a <= 1.0001))
            self.assertTrue(np.all(np.isinf(z[a == 0])))  # nothing hit: +inf

    def test_marker_pixels(self):
        n = check_marker(self, self.out, MARKER, RADIUS, samples=4)
        self.assertGreater(n, 10)


class NearEdge(unittest.TestCase):
    """Pixel grid in the hard near-edge views (FOV close to 180 degrees)."""

    def test_blender_camera_matrix(self):
        p = run([BLENDER, "-b", "--factory-startup", "--python-exit-code", "1", "--python",
                 os.path.join(HERE, "blender_camera_check.py")])
        self.assertIn("CAMERA CHECK OK", p.stdout)

    def test_rendered_marker_near_edge(self):
        tmp = tempfile.mkdtemp(prefix="cslf_cap_")
        try:
            blend = os.path.join(tmp, "marker.blend")
            build_scene("marker_edge", blend)
            out = os.path.join(tmp, "cap")
            capture(blend, out, "--angular", "8", "--spatial", "16", "--samples", "4")

            def near_edge(v, N):
                # the sample row/column next to the edge shared with face n
                if v["m"] // 2 == v["n"] // 2:
                    return False
                e = g.sample_point_local((1, 1, 1), v["m"], N, v["i"], v["j"])
                return g.plane_distance_local((1, 1, 1), e, v["n"]) < 1.5 / N

            def near_edge_up(v, N):
                return v["n"] == 4 and near_edge(v, N)
            n = check_marker(self, out, MARKER_EDGE, QUAD_EDGE * 0.75, near_edge_up,
                             points=quad_points(MARKER_EDGE, QUAD_EDGE))
            self.assertGreaterEqual(n, 8)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


class TightBox(unittest.TestCase):
    def test_tight_box_marker(self):
        # a tight box with N x N samples on every face (--face-samples uniform)
        tmp = tempfile.mkdtemp(prefix="cslf_cap_")
        try:
            blend = os.path.join(tmp, "mt.blend")
            build_scene("marker_tight", blend)
            out = os.path.join(tmp, "cap")
            capture(blend, out, "--angular", "2", "--spatial", "16", "--samples", "4",
                    "--box", "tight", "--face-samples", "uniform")
            man = mf.read(os.path.join(out, "manifest.json"))
            for h, want in zip(man["box"]["half_extents"], (1.02, 0.52, 0.27)):
                self.assertAlmostEqual(h, want, places=5)
            self.assertEqual(man["face_samples"], [[2, 2]] * 6)
            self.assertEqual(len(man["views"]), 120)
            self.assertGreater(check_marker(self, out, MARKER_TIGHT, RADIUS_TIGHT), 10)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

    def test_box_object(self):
        """--box-object: the box fits an empty around the subject, not the ground plane under
        it; without it the capture warns, naming the ground; a missing object or one with no
        extent is an error naming it."""
        tmp = tempfile.mkdtemp(prefix="cslf_cap_")
        try:
            blend = os.path.join(tmp, "ground.blend")
            build_scene("marker_ground", blend)
            out = os.path.join(tmp, "cap")
            p = capture(blend, out, "--angular", "1", "--spatial", "16", "--samples", "4",
                        "--box-object", BOX_EMPTY)
            man = mf.read(os.path.join(out, "manifest.json"))
            self.assertEqual(man["box"]["object"], BOX_EMPTY)
            self.assertEqual(man["box"]["center"], [0.0, 0.0, 0.0])
            for h in man["box"]["half_extents"]:  # the empty's cube, 1, and the margin
                self.assertAlmostEqual(h, 1.02, places=5)
            self.assertIn("ground", man["scene"]["visible_objects"])  # rendered all the same
            self.assertIn("fitted to object '%s'" % BOX_EMPTY, p.stdout)
            self.assertNotIn("warning", p.stdout)
            self.assertGreater(check_marker(self, out, MARKER, RADIUS), 5)
            # the box fitted to everything: the ground's, with the warning
            p = capture(blend, os.path.join(tmp, "all"), "--angular", "1", "--spatial", "8",
                        "--samples", "1", "--max-views", "1")
            half = mf.read(os.path.join(tmp, "all", "manifest.json"))["box"]["half_extents"]
            self.assertAlmostEqual(half[0], 0.51 * GROUND_SIZE, places=3)  # margin: 1 %
            self.assertIn("warning: 'ground' alone makes the box 100 x 100 x 2.5 m; the other "
                          "3 objects fit in 2 x 2 x 2 m", p.stdout)
            self.assertIn("--box-object NAME", p.stdout)
            for name, text in (("nothing", "--box-object 'nothing': scene 'Scene' has no "
                                           "object of that name (its objects: "),
                               ("Light", "--box-object 'Light': a light has no extent")):
                bad = os.path.join(tmp, "bad")
                p = capture(blend, bad, "--angular", "1", "--spatial", "8", "--box-object",
                            name, check=False)
                self.assertEqual(p.returncode, 1, p.stderr)
                self.assertIn(text, p.stderr)
                self.assertFalse(os.path.exists(os.path.join(bad, "manifest.json")))
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

    def test_proportional_face_samples(self):
        """--box tight's default: each face's grid proportional to its sides (N = 4 along the
        longest); views, names, indices, cameras, depth, resume, settings, shards, merge."""
        tmp = tempfile.mkdtemp(prefix="cslf_cap_")
        try:
            blend = os.path.join(tmp, "long.blend")
            build_scene("marker_long", blend)
            out = os.path.join(tmp, "cap")
            # the per-view loop: the shards below must give the whole capture's pixels bit
            # for bit (the tiled path's agree statistically: TiledCamera.test_tight_box_shards)
            args = ["--box", "tight", "--angular", "4", "--spatial", "16", "--samples", "4",
                    "--seed", "5", "--camera-path", "per-view"]
            p = capture(blend, out, *args)
            man = mf.read(os.path.join(out, "manifest.json"))
            self.assertTrue(man["complete"])
            half = man["box"]["half_extents"]
            for h, want in zip(half, (1.02, 0.27, 0.52)):
                self.assertAlmostEqual(h, want, places=5)
            # the rule, from the fitted box: Nu = max(1, floor(N L_u / L_max + 0.5)), ...
            want = []
            for f in range(6):
                want.append([max(1, math.floor(4 * (2 * half[g.axis_of(a)]) / (2 * max(half))
                                               + 0.5)) for a in (g.face_u(f), g.face_v(f))])
            self.assertEqual(want, [[1, 2], [1, 2], [4, 2], [4, 2], [4, 1], [4, 1]])
            self.assertEqual(man["face_samples"], want)
            self.assertEqual(man["angular_resolution"], 4)
            total = 5 * sum(nu * nv for nu, nv in want)
            self.assertEqual(total, 140)
            self.assertEqual(man["total_views"], total)
            self.assertEqual(len(man["views"]), total)
            self.assertEqual([v["index"] for v in man["views"]], list(range(total)))
            self.assertEqual(sorted(v["name"] for v in man["views"]),
                             sorted(v["name"] for v in mf.all_views(want)))
            self.assertEqual(sorted(os.listdir(os.path.join(out, "views"))),
                             sorted(v["name"] + ".exr" for v in man["views"]))
            for v in man["views"]:
                nu, nv = want[v["m"]]
                self.assertTrue(v["i"] < nu and v["j"] < nv, v["name"])
            names = {v["name"] for v in man["views"]}
            # +X has one sample along u: m0_i0_j*_n*, no m0_i1_*
            self.assertIn("m0_i0_j0_n2", names)
            self.assertIn("m0_i0_j1_n4", names)
            self.assertNotIn("m0_i1_j0_n2", names)
            self.assertNotIn("m4_i0_j1_n5", names)  # +Z: one sample along v
            self.assertIn("sample grids: +X 1x2, -X 1x2, +Y 4x2, -Y 4x2, +Z 4x1, -Z 4x1 "
                          "(proportional to the box's sides, N = 4 along the longest); "
                          "140 views", p.stdout)
            # the marker is where the non-uniform faces' sample points see it, at its depth
            seen = []
            self.assertGreater(check_marker(self, out, MARKER_LONG, RADIUS_LONG, samples=4,
                                            checked_views=seen, silhouette=True), 15)
            print("\nmarker checked in %d of %d views" % (len(seen), total))
            # views from every pair of opposite faces; both samples of +X's 1 x 2 grid
            for faces in ((0, 1), (2, 3), (4, 5)):
                self.assertTrue(any(int(x[1]) in faces for x in seen), (faces, seen))
            self.assertIn("m0_i0_j0_n1", seen)
            self.assertIn("m0_i0_j1_n1", seen)
            box = load_box(man)
            e = g.sample_point(box, 0, want, 0, 1)  # +X's sample (0, 1): u = 0.5, v = 0.75
            self.assertTrue(all(abs(a - b) < 1e-9 for a, b in zip(
                e, (half[0], 0.0, -half[2] + 2 * half[2] * 0.75))), e)
            # resume: nothing to do; other face samples are other settings
            p = capture(blend, out, *args)
            self.assertNotIn("rendered", p.stdout)
            p = capture(blend, out, *args, "--face-samples", "uniform", check=False)
            self.assertEqual(p.returncode, 1)
            self.assertIn("other settings", p.stderr)
            self.assertIn("face_samples: [[1, 2]", p.stderr)
            # uniform on the same box: N x N
            uni = os.path.join(tmp, "uniform")
            p = capture(blend, uni, *args, "--face-samples", "uniform", "--max-views", "1")
            mu = mf.read(os.path.join(uni, "manifest.json"))
            self.assertEqual(mu["face_samples"], [[4, 4]] * 6)
            self.assertEqual(mu["total_views"], 480)
            self.assertIn("sample grids: +X 4x4, -X 4x4, +Y 4x4, -Y 4x4, +Z 4x4, -Z 4x4 "
                          "(uniform, N = 4); 480 views", p.stdout)
            # shards of some pairs, merged: the same views and pixels as the whole capture
            sh = os.path.join(tmp, "shards")
            pairs = "--pairs=+X:-X,+Z:-Z,-Y:+Z"
            for k in (1, 2):
                p = capture(blend, sh, *args, pairs, "--shard", "%d/2" % k)
                self.assertIn("; 14 views, 7 in shard %d of 2" % k, p.stdout)
                ms = mf.read(os.path.join(sh, "manifest_shard%dof2.json" % k))
                self.assertTrue(ms["complete"])
                self.assertTrue(all(x["index"] % 2 == k - 1 for x in ms["views"]))
            merged = os.path.join(tmp, "merged")
            run([sys.executable, CLI, "merge", sh, "-o", merged])
            mm = mf.read(os.path.join(merged, "manifest.json"))
            self.assertTrue(mm["complete"])
            self.assertEqual(mm["face_samples"], want)
            self.assertEqual(mm["captured_pairs"], [0, 18, 24])
            sub = [x for x in man["views"] if x["pair"] in (0, 18, 24)]
            self.assertEqual([x["name"] for x in mm["views"]], [x["name"] for x in sub])
            self.assertEqual([x["index"] for x in mm["views"]], [x["index"] for x in sub])
            for x in sub:
                a, _ = read_exr(os.path.join(out, x["file"]))
                b, _ = read_exr(os.path.join(merged, x["file"]))
                self.assertTrue(np.array_equal(a, b), x["name"])
            # a shard numbered by an older view order picks other views: not resumed
            path = os.path.join(sh, "manifest_shard2of2.json")
            ms = mf.read(path)
            ms["view_order"] = "index = ((m*N + i)*N + j)*5 + (n < m ? n : n - 1)"
            mf.write_atomic(path, ms)
            p = capture(blend, sh, *args, pairs, "--shard", "2/2", check=False)
            self.assertEqual(p.returncode, 1)
            self.assertIn("view_order: ", p.stderr)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


class Pairs(unittest.TestCase):
    """--pairs at N=1: only those pairs rendered, resume, shards and merge keep to them, the
    world colour is recorded, and cslf-pack marks the other pairs missing."""

    def test_pairs_capture_resume_shards_merge_and_pack(self):
        tmp = tempfile.mkdtemp(prefix="cslf_pairs_")
        try:
            blend = os.path.join(tmp, "marker.blend")
            build_scene("marker", blend)
            # A uniform world: Background colour (0.2, 0.3, 0.4) at strength 2.
            run([BLENDER, "-b", "--factory-startup", blend, "--python-exit-code", "1",
                 "--python-expr",
                 "import bpy; bg = bpy.context.scene.world.node_tree.nodes['Background']; "
                 "bg.inputs[0].default_value = (0.2, 0.3, 0.4, 1); "
                 "bg.inputs[1].default_value = 2.0; bpy.ops.wm.save_mainfile()"])
            args = ["--angular", "1", "--spatial", "8", "--samples", "1", "--seed", "3",
                    "--pairs=-Y:+Y,0:1"]
            out = os.path.join(tmp, "cap")
            p = capture(blend, out, *args)
            self.assertIn("2 of 30 face pairs (+X:-X, -Y:+Y)", p.stdout)
            man = mf.read(os.path.join(out, "manifest.json"))
            self.assertTrue(man["complete"])
            self.assertEqual(man["captured_pairs"], [0, 17])
            self.assertEqual(sorted(v["name"] for v in man["views"]),
                             ["m0_i0_j0_n1", "m3_i0_j0_n2"])
            for want, got in zip((0.4, 0.6, 0.8), man["world_colour"]):
                self.assertAlmostEqual(got, want, places=6)
            self.assertEqual(sorted(os.listdir(os.path.join(out, "views"))),
                             ["m0_i0_j0_n1.exr", "m3_i0_j0_n2.exr"])
            # resume renders nothing; other pairs into the same directory are other settings
            p = capture(blend, out, *args)
            self.assertNotIn("rendered", p.stdout)
            p = capture(blend, out, *args[:-1], "--pairs=3:2", check=False)
            self.assertEqual(p.returncode, 1)
            self.assertIn("captured_pairs", p.stderr)
            p = capture(blend, out, *args[:-1], "--pairs=3:3", check=False)
            self.assertEqual(p.returncode, 1)
            self.assertIn("pairs a face with itself", p.stderr)
            # shards of a pairs capture merge into the same capture
            sh = os.path.join(tmp, "shards")
            capture(blend, sh, *args, "--shard", "1/2")
            capture(blend, sh, *args, "--shard", "2/2")
            merged = os.path.join(tmp, "merged")
            run([sys.executable, CLI, "merge", sh, "-o", merged])
            mm = mf.read(os.path.join(merged, "manifest.json"))
            self.assertEqual(mf.settings_diff(mm, man), [])
            self.assertEqual(len(mm["views"]), 2)
            # the packer: 28 views missing, the world colour as the file's background
            pack = os.environ.get("CSLF_PACK")
            if pack:
                f = os.path.join(tmp, "pairs.cslf")
                p = run([pack, merged, "-o", f, "--codec", "rgba8"])
                self.assertRegex(p.stdout, r"views: \d stored, \d empty \(not stored\), "
                                           r"28 missing \(not captured\)")
                p = run([pack, "info", f])
                self.assertIn("missing views: 28\n", p.stdout)
                self.assertIn("background: 0.4", p.stdout)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    unittest.main()
