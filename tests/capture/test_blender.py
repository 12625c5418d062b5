"""Headless Blender tests of the capture (label 'blender').

Run one group:  /usr/bin/python3 -m unittest -v test_blender.Marker   (from tests/capture)
Needs Blender 3.4+ on PATH (or $BLENDER) and OpenImageIO + numpy in this Python.
"""
import glob
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np
import OpenImageIO as oiio

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
CLI = os.path.join(ROOT, "blender_capture", "capture_cli.py")
SCENES = os.path.join(HERE, "scenes.py")
BLENDER = os.environ.get("BLENDER", "blender")
sys.path.insert(0, os.path.join(ROOT, "blender_capture"))
sys.path.insert(0, HERE)

from cslf_capture import budget as bg  # noqa: E402
from cslf_capture import geometry as g  # noqa: E402
from cslf_capture import integrity  # noqa: E402
from cslf_capture import manifest as mf  # noqa: E402

from scenes import (HDRI_H, HDRI_W, MARKER, MARKER_EDGE, MARKER_LONG, MARKER_TIGHT,  # noqa: E402
                    QUAD_EDGE, RADIUS, RADIUS_LONG, RADIUS_TIGHT, hdri_pixels)


def run(args, env=None, check=True):
    e = dict(os.environ)
    e.update(env or {})
    p = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=e)
    if check and p.returncode != 0:
        raise AssertionError("command failed (%d): %s\nstdout:\n%s\nstderr:\n%s"
                             % (p.returncode, " ".join(args), p.stdout[-3000:], p.stderr[-3000:]))
    return p


def build_scene(kind, path):
    run([BLENDER, "-b", "--factory-startup", "--python-exit-code", "1", "--python", SCENES,
         "--", kind, path])


def capture(blend, out, *args, env=None, check=True):
    return run([BLENDER, "-b", "--factory-startup", blend, "--python-exit-code", "1",
                "--python", CLI, "--", "capture", "-o", out] + list(args), env=env, check=check)


def read_exr(path):
    inp = oiio.ImageInput.open(path)
    assert inp is not None, oiio.geterror()
    spec = inp.spec()
    px = inp.read_image(oiio.FLOAT)
    inp.close()
    return px, spec


def load_box(man):
    return {"center": tuple(man["box"]["center"]), "half_extents": tuple(man["box"]["half_extents"])}


def sphere_points(P, r):
    out = []
    for k in range(3):
        for s in (-1, 1):
            q = list(P)
            q[k] += s * r
            out.append(tuple(q))
    return out


def sphere_surface_points(P, r, rings=24, segments=48):
    """Points all over the sphere: their projections fill its image, an ellipse (at oblique
    views its centre lies outward of the centre's projection)."""
    out = []
    for a in range(rings + 1):
        th = math.pi * a / rings
        for b in range(segments):
            ph = 2 * math.pi * b / segments
            out.append((P[0] + r * math.sin(th) * math.cos(ph),
                        P[1] + r * math.sin(th) * math.sin(ph), P[2] + r * math.cos(th)))
    return out


def quad_points(P, side):
    a = side / 2
    return [(P[0] + x, P[1] + y, P[2]) for x in (-a, a) for y in (-a, a)]


def marker_extent(box, N, v, W, points):
    """Pixel bounding box of the marker's projection (from its boundary points), or None.
    N: the sample grids (an int N or the manifest's face_samples)."""
    pts = []
    for q in points:
        pr = g.project_to_view(box, N, v["m"], v["i"], v["j"], v["n"], W, q)
        if pr is None:
            return None
        pts.append(pr[:2])
    xs, ys = [p[0] for p in pts], [p[1] for p in pts]
    return min(xs), max(xs), min(ys), max(ys)


def check_marker(tc, outdir, P, radius, views_filter=None, samples=None, points=None,
                 checked_views=None, silhouette=False):
    """The marker's bright pixels are where geometry.py says (from the manifest's face sample
    grids), within 1 px; its depth is the ray distance. Returns the number of views in which
    the marker was checked (their names are appended to checked_views). silhouette: expect
    them around the centre of the sphere's image (its projected surface) instead of around
    the centre's projection, which differ by up to a pixel in the oblique views of a tight
    box's short sides."""
    man = mf.read(os.path.join(outdir, "manifest.json"))
    box = load_box(man)
    W = man["spatial_resolution"]
    S = mf.face_samples_of(man)
    checked = 0
    for v in man["views"]:
        if views_filter and not views_filter(v, man["angular_resolution"]):
            continue
        px, spec = read_exr(os.path.join(outdir, v["file"]))
        if samples is not None:
            tc.assertEqual(spec.get_string_attribute("cycles.ViewLayer.samples"), str(samples),
                           v["name"])
        lum = px[:, :, 0]
        pr = g.project_to_view(box, S, v["m"], v["i"], v["j"], v["n"], W, P)
        if silhouette:
            ext = marker_extent(box, S, v, W, sphere_surface_points(P, radius))
            want = None if ext is None else (0.5 * (ext[0] + ext[1]), 0.5 * (ext[2] + ext[3]))
        else:
            ext = marker_extent(box, S, v, W, points or sphere_points(P, radius))
            want = None if pr is None else pr[:2]
        if pr is not None and ext is not None and ext[0] > 0.5 and ext[1] < W - 0.5 \
                and ext[2] > 0.5 and ext[3] < W - 0.5 \
                and ext[1] - ext[0] < W / 2 and ext[3] - ext[2] < W / 2:
            mx = lum.max()
            tc.assertGreater(mx, 0.5, "%s: marker expected at %s, not found" % (v["name"], pr[:2]))
            wgt = np.where(lum > 0.05 * mx, lum, 0.0)
            ys, xs = np.mgrid[0:W, 0:W]
            cx = float((wgt * (xs + 0.5)).sum() / wgt.sum())
            cy = float((wgt * (ys + 0.5)).sum() / wgt.sum())
            tc.assertLess(abs(cx - want[0]), 1.0, "%s: x %.2f expected %.2f"
                          % (v["name"], cx, want[0]))
            tc.assertLess(abs(cy - want[1]), 1.0, "%s: y %.2f expected %.2f"
                          % (v["name"], cy, want[1]))
            y, x = np.unravel_index(np.argmax(lum), lum.shape)
            z = float(px[y, x, 4])
            tc.assertTrue(math.isfinite(z), v["name"])
            # ray distance, not planar depth: within the sphere's radius of the centre distance
            tc.assertLess(abs(z - pr[2]), 1.2 * radius, "%s: depth %.4f, distance %.4f"
                          % (v["name"], z, pr[2]))
            checked += 1
            if checked_views is not None:
                checked_views.append(v["name"])
        elif ext is None or ext[1] < -2 or ext[0] > W + 2 or ext[3] < -2 or ext[2] > W + 2:
            tc.assertLess(lum.max(), 0.05, "%s: unexpected bright pixel" % v["name"])
    return checked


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
        self.assertGreaterEqual(tuple(int(x) for x in man["render"]["blender_version"].split()[0].split(".")[:2]), (3, 4))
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


def assert_records_match(tc, outdir, man):
    """Every view of man is done, with the size and CRC-32 of its file on disk."""
    for v in man["views"]:
        tc.assertTrue(v["done"], v["name"])
        tc.assertEqual((v.get("bytes"), v.get("crc32")),
                       integrity.file_record(os.path.join(outdir, v["file"])), v["name"])


class Reliability(unittest.TestCase):
    """Resume after a killed run, settings mismatch, shards and merge, nothing visible."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="cslf_cap_")
        cls.blend = os.path.join(cls.tmp, "marker.blend")
        build_scene("marker", cls.blend)
        cls.args = ["--angular", "2", "--spatial", "16", "--samples", "2", "--seed", "7"]

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_resume_after_kill(self):
        out = os.path.join(self.tmp, "resume")
        p = capture(self.blend, out, *self.args, env={"CSLF_CAPTURE_KILL_AFTER": "25"},
                    check=False)
        self.assertIn(p.returncode, (-9, 137), p.stderr)  # SIGKILL
        man = mf.read(os.path.join(out, "manifest.json"))
        self.assertFalse(man["complete"])
        self.assertEqual(len(man["views"]), 120)
        first = sorted(glob.glob(os.path.join(out, "views", "*.exr")))
        self.assertEqual(len(first), 25)
        mtimes = {f: os.stat(f).st_mtime_ns for f in first}
        # the 25 views came after the manifest's last write (every 15 s): no record of them
        killed = {v["name"]: v for v in mf.read(os.path.join(out, "manifest.json"))["views"]}
        self.assertFalse(any(integrity.has_record(v) for v in killed.values()))
        p = capture(self.blend, out, *self.args)
        # read back whole once (checksum, channels, finite values), then recorded
        self.assertIn("resuming: 25 view(s) without a checksum in the manifest (finished after "
                      "its last write) read back and recorded", p.stdout)
        self.assertIn("resuming: 25 of 120 views already done", p.stdout)
        self.assertIn("rendered 95 views", p.stdout)
        for f, t in mtimes.items():
            self.assertEqual(os.stat(f).st_mtime_ns, t, "%s was rendered again" % f)
        man = mf.read(os.path.join(out, "manifest.json"))
        self.assertTrue(man["complete"])
        self.assertEqual(len(glob.glob(os.path.join(out, "views", "*"))), 120)
        assert_records_match(self, out, man)
        # nothing left: a third run renders nothing
        p = capture(self.blend, out, *self.args)
        self.assertNotIn("rendered", p.stdout)
        # other settings into the same directory: a clear error
        p = capture(self.blend, out, "--angular", "2", "--spatial", "16", "--samples", "3",
                    "--seed", "7", check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("cslf capture: error:", p.stderr)
        self.assertIn("other settings", p.stderr)
        self.assertIn("samples", p.stderr)

    def test_damaged_views_are_rendered_again(self):
        """Overwritten (7 bytes), truncated or deleted: the same command renders only those
        again; the same size with other bytes: --verify. The packer refuses each with the
        command that repairs it. The capture then packs."""
        out = os.path.join(self.tmp, "damaged")
        args = ["--angular", "1", "--spatial", "8", "--samples", "1", "--seed", "5"]
        capture(self.blend, out, *args)
        man = mf.read(os.path.join(out, "manifest.json"))
        assert_records_match(self, out, man)
        path = {v["name"]: os.path.join(out, v["file"]) for v in man["views"]}
        names = sorted(path)
        over, trunc, gone, flip = names[3], names[11], names[20], names[27]
        with open(path[over], "wb") as f:
            f.write(b"garbage")
        with open(path[trunc], "r+b") as f:
            f.truncate(os.path.getsize(path[trunc]) // 2)
        size = os.path.getsize(path[flip])
        with open(path[flip], "r+b") as f:
            f.seek(size // 2)
            b = f.read(1)
            f.seek(size // 2)
            f.write(bytes([b[0] ^ 0x20]))
        pack = os.environ.get("CSLF_PACK")
        if pack:
            p = run([pack, out, "-o", os.path.join(self.tmp, "damaged.cslf")], check=False)
            self.assertEqual(p.returncode, 1, p.stdout)
            self.assertIn("damaged view: the file is 7 bytes, the manifest records", p.stderr)
            self.assertIn(path[over], p.stderr)
            self.assertIn("to repair: ./cslf capture %s -o %s --angular 1 --spatial 8 --samples 1 "
                          "--seed 5 --verify" % (self.blend, out), p.stderr)
            self.assertFalse(os.path.exists(os.path.join(self.tmp, "damaged.cslf")))
        os.remove(path[gone])
        if pack:
            p = run([pack, out, "-o", os.path.join(self.tmp, "damaged.cslf")], check=False)
            self.assertEqual(p.returncode, 1, p.stdout)
            self.assertIn("%s: view image is missing; to repair: ./cslf capture" % path[gone],
                          p.stderr)
        before = {n: os.stat(f) for n, f in path.items() if os.path.exists(f)}
        p = capture(self.blend, out, *args)
        self.assertIn("%s: damaged view: the file is 7 bytes, the manifest records"
                      % man["views"][[v["name"] for v in man["views"]].index(over)]["file"], p.stdout)
        self.assertIn("damaged view: the file is %d bytes" % (before[trunc].st_size), p.stdout)
        self.assertIn("resuming: 27 of 30 views already done; 2 damaged view(s) to render again",
                      p.stdout)
        self.assertIn("rendered 3 views", p.stdout)
        self.assertIn("30 of 30 views done (complete)", p.stdout)
        for n, st in before.items():
            again = os.stat(path[n])
            if n in (over, trunc):  # written again (a freed inode number may come back)
                self.assertNotEqual((again.st_ino, again.st_mtime_ns, again.st_size),
                                    (st.st_ino, st.st_mtime_ns, st.st_size), n)
            else:  # not rendered again
                self.assertEqual((again.st_ino, again.st_mtime_ns), (st.st_ino, st.st_mtime_ns), n)
        # the flipped byte keeps the size: the packer finds it by its CRC-32, --verify repairs it
        if pack:
            p = run([pack, out, "-o", os.path.join(self.tmp, "damaged.cslf")], check=False)
            self.assertEqual(p.returncode, 1, p.stdout)
            self.assertIn("%s: damaged view: its CRC-32 is" % path[flip], p.stderr)
            self.assertIn("--verify", p.stderr)
        p = capture(self.blend, out, *args, "--verify")
        self.assertIn("damaged view: its CRC-32 is", p.stdout)
        self.assertIn("--verify: read back 30 view file(s): 29 good, 1 damaged", p.stdout)
        self.assertIn("rendered 1 views", p.stdout)
        man = mf.read(os.path.join(out, "manifest.json"))
        self.assertTrue(man["complete"])
        assert_records_match(self, out, man)
        again = os.stat(path[flip])  # written again: a freed inode number may come back
        self.assertNotEqual((again.st_ino, again.st_mtime_ns), (before[flip].st_ino,
                                                                before[flip].st_mtime_ns))
        # --verify on a sound capture renders nothing
        p = capture(self.blend, out, *args, "--verify")
        self.assertIn("30 good, 0 damaged", p.stdout)
        self.assertNotIn("rendered", p.stdout)
        if pack:
            run([pack, out, "-o", os.path.join(self.tmp, "damaged.cslf")])

    def test_two_writers_on_one_folder(self):
        """A farm re-queues a task while its first worker still runs: two identical captures
        into one folder at once. Today's behaviour, held: both finish, no view is lost, the
        manifest is complete, its records match the files (the last to finish records again
        the views the other replaced), no temporary is left, and it packs."""
        out = os.path.join(self.tmp, "two")
        args = ["--angular", "1", "--spatial", "8", "--samples", "1", "--seed", "4"]
        cmd = [BLENDER, "-b", "--factory-startup", self.blend, "--python-exit-code", "1",
               "--python", CLI, "--", "capture", "-o", out] + args
        procs = [subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                 for _ in range(2)]
        outs = [p.communicate() for p in procs]
        for p, (o, e) in zip(procs, outs):
            self.assertEqual(p.returncode, 0, e[-2000:])
            self.assertIn("30 of 30 views done (complete)", o)
        man = mf.read(os.path.join(out, "manifest.json"))
        self.assertTrue(man["complete"])
        self.assertEqual(len(man["views"]), 30)
        assert_records_match(self, out, man)
        self.assertEqual(sorted(os.listdir(os.path.join(out, "views"))),
                         sorted(os.path.basename(v["file"]) for v in man["views"]))
        self.assertEqual(sorted(os.listdir(out)), ["manifest.json", "views"])
        pack = os.environ.get("CSLF_PACK")
        if pack:
            run([pack, out, "-o", os.path.join(self.tmp, "two.cslf")])

    def test_full_disk(self):
        """A capture into a file system that fills up stops with an error naming the folder
        and its free space, leaves no half-written view or temporary and the manifest whole;
        once space is freed the same command resumes to a complete capture (only the missing
        views rendered) that packs. Root only: it mounts a small tmpfs."""
        if os.geteuid() != 0 or not shutil.which("mount"):
            self.skipTest("needs root to mount a small tmpfs")
        mnt = os.path.join(self.tmp, "small")
        os.makedirs(mnt)
        r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", mnt],
                           stderr=subprocess.PIPE, text=True)
        if r.returncode != 0:
            self.skipTest("cannot mount a tmpfs here: %s" % r.stderr.strip())
        try:
            filler = os.path.join(mnt, "filler")
            with open(filler, "wb") as f:  # leave 48 KiB: the manifest and a few views fit
                f.write(b"\0" * (shutil.disk_usage(mnt).free - 48 * 1024))
            out = os.path.join(mnt, "cap")
            args = ["--angular", "1", "--spatial", "8", "--samples", "1", "--seed", "6"]
            p = capture(self.blend, out, *args, check=False)
            self.assertEqual(p.returncode, 1, p.stdout[-2000:])
            self.assertIn("cslf capture: error: no space left on the device: the file system of "
                          "%s" % out, p.stderr)
            self.assertRegex(p.stderr, r"has \d+ bytes( \([\d.]+ KiB\))? free")
            self.assertIn("run the same command again: it resumes", p.stderr)
            self.assertNotIn("Traceback", p.stderr)
            # no temporary, no half-written view; the manifest is whole and not complete
            hidden = [f for d in (out, os.path.join(out, "views")) for f in os.listdir(d)
                      if f.startswith(".")]
            self.assertEqual(hidden, [])
            man = mf.read(os.path.join(out, "manifest.json"))
            self.assertFalse(man["complete"])
            written = sorted(os.listdir(os.path.join(out, "views")))
            self.assertGreater(len(written), 0)
            self.assertLess(len(written), 30)
            for f in written:
                self.assertIsNone(integrity.content_problem(os.path.join(out, "views", f), 8,
                                                            ["R", "G", "B", "A", "Z"]), f)
            stats = {f: os.stat(os.path.join(out, "views", f)).st_ino for f in written}
            os.remove(filler)
            p = capture(self.blend, out, *args)
            self.assertIn("rendered %d views" % (30 - len(written)), p.stdout)
            man = mf.read(os.path.join(out, "manifest.json"))
            self.assertTrue(man["complete"])
            assert_records_match(self, out, man)
            for f, ino in stats.items():
                self.assertEqual(os.stat(os.path.join(out, "views", f)).st_ino, ino, f)
            pack = os.environ.get("CSLF_PACK")
            if pack:
                run([pack, out, "-o", os.path.join(self.tmp, "full.cslf")])
        finally:
            subprocess.run(["umount", mnt])

    def test_shards_union_is_whole(self):
        whole = os.path.join(self.tmp, "whole")
        # the per-view loop: a view's pixels do not depend on which views share its render
        # (the tiled path's do: its shards agree statistically, test TiledCamera)
        args = list(self.args) + ["--camera-path", "per-view"]
        capture(self.blend, whole, *args)
        a, b = os.path.join(self.tmp, "sa"), os.path.join(self.tmp, "sb")
        capture(self.blend, a, *args, "--shard", "1/3")
        capture(self.blend, a, *args, "--shard", "2/3")
        capture(self.blend, b, *args, "--shard", "3/3")
        sets = []
        for d, k in ((a, 1), (a, 2), (b, 3)):
            m = mf.read(os.path.join(d, "manifest_shard%dof3.json" % k))
            self.assertTrue(m["complete"])
            sets.append({v["name"] for v in m["views"]})
        self.assertEqual(len(sets[0] & sets[1]) + len(sets[0] & sets[2]) + len(sets[1] & sets[2]), 0)
        # a missing shard: merge fails
        p = run([sys.executable, CLI, "merge", b, "-o", os.path.join(self.tmp, "bad")], check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("missing", p.stderr)
        merged = os.path.join(self.tmp, "merged")
        run([sys.executable, CLI, "merge", a, b, "-o", merged])
        mm = mf.read(os.path.join(merged, "manifest.json"))
        mw = mf.read(os.path.join(whole, "manifest.json"))
        self.assertTrue(mm["complete"])
        self.assertEqual(mf.settings_diff(mm, mw), [])
        self.assertEqual([v["name"] for v in mm["views"]], [v["name"] for v in mw["views"]])
        same = 0
        for v in mw["views"]:
            p1, _ = read_exr(os.path.join(whole, v["file"]))
            p2, _ = read_exr(os.path.join(merged, v["file"]))
            self.assertEqual(p1.shape, p2.shape)
            same += bool(np.array_equal(p1, p2))
        # Cycles with a fixed seed is deterministic on the CPU: the shards' pixels are the
        # whole capture's pixels
        self.assertEqual(same, len(mw["views"]))

    def test_nothing_visible(self):
        blend = os.path.join(self.tmp, "empty.blend")
        build_scene("empty", blend)
        p = capture(blend, os.path.join(self.tmp, "empty"), *self.args, check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("cslf capture: error: nothing in scene", p.stderr)
        self.assertIn("visible to camera rays", p.stderr)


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
            self.assertEqual(sorted(v["name"] for v in man["views"]), ["m0_i0_j0_n1", "m3_i0_j0_n2"])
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


class Truth(unittest.TestCase):
    def test_truth_views(self):
        tmp = tempfile.mkdtemp(prefix="cslf_truth_")
        try:
            blend = os.path.join(tmp, "marker.blend")
            build_scene("marker", blend)
            eye = (0.3, -4.0, 0.1)
            # second view: the marker is right of and above the centre
            views = {"views": [
                {"eye": list(eye), "target": list(MARKER), "up": [0, 0, 1], "fov_deg": 30,
                 "width": 32, "height": 24},
                {"eye": list(eye), "target": [0.0, -0.2, -0.2], "up": [0, 0, 1], "fov_deg": 30,
                 "width": 32, "height": 24},
                # third: the first with a lens shift (the image moves by -shift half-sizes)
                {"eye": list(eye), "target": list(MARKER), "up": [0, 0, 1], "fov_deg": 30,
                 "width": 32, "height": 24, "shift": [0.5, -0.25]}]}
            vp = os.path.join(tmp, "views.json")
            with open(vp, "w") as f:
                json.dump(views, f)
            out = os.path.join(tmp, "truth")
            run([BLENDER, "-b", "--factory-startup", blend, "--python-exit-code", "1",
                 "--python", CLI, "--", "truth", "--views", vp, "-o", out, "--samples", "3"])
            with open(os.path.join(out, "truth.json")) as f:
                info = json.load(f)
            self.assertEqual(len(info["views"]), 3)
            self.assertIsNone(info["depth_of_field"])
            for k, view in enumerate(views["views"]):
                px, spec = read_exr(os.path.join(out, "view_%03d.exr" % k))
                self.assertEqual((spec.width, spec.height), (32, 24))
                self.assertEqual(spec.get_string_attribute("cycles.ViewLayer.samples"), "3")
                self.assertTrue(os.path.getsize(os.path.join(out, "view_%03d.png" % k)) > 50)
                self.assertIn("render_s", info["views"][k])
                # expected pixel of the marker from the conventions' camera model
                e, (r, u2, mfw), th, w, h = g.truth_camera(view)
                d = g.sub(MARKER, e)
                fwd = g.scale(mfw, -1.0)
                a = g.dot(d, r) / g.dot(d, fwd)
                b = g.dot(d, u2) / g.dot(d, fwd)
                sx, sy = g.view_shift(view)
                ex = (a / (th * w / h) - sx + 1) / 2 * w
                ey = (1 - (b / th - sy)) / 2 * h
                lum = px[:, :, 0]
                wgt = np.where(lum > 0.05 * lum.max(), lum, 0)
                ys, xs = np.mgrid[0:h, 0:w]
                cx = (wgt * (xs + 0.5)).sum() / wgt.sum()
                cy = (wgt * (ys + 0.5)).sum() / wgt.sum()
                self.assertLess(abs(cx - ex), 1.0, (k, cx, ex))
                self.assertLess(abs(cy - ey), 1.0, (k, cy, ey))
                y, x = np.unravel_index(np.argmax(lum), lum.shape)
                self.assertLess(abs(px[y, x, 4] - g.norm(d)), 1.2 * RADIUS)
                if k == 1:
                    self.assertGreater(ex, w / 2 + 2)  # view 1: right of centre
                    self.assertLess(ey, h / 2 - 1)     # and above it
                if k == 2:
                    self.assertLess(ex, w / 2 - 6)  # view 2: shifted right, so the marker left
                spread = math.sqrt((wgt * ((xs + 0.5 - cx) ** 2 + (ys + 0.5 - cy) ** 2)).sum() / wgt.sum())
                if k == 0:
                    sharp = spread
            # Cycles' depth of field, focused 1 m away: the marker 4 m away spreads out
            out = os.path.join(tmp, "dof")
            views["views"] = views["views"][:1]
            with open(vp, "w") as f:
                json.dump(views, f)
            run([BLENDER, "-b", "--factory-startup", blend, "--python-exit-code", "1",
                 "--python", CLI, "--", "truth", "--views", vp, "-o", out, "--samples", "16",
                 "--aperture", "0.1", "--focus-distance", "1.0"])
            with open(os.path.join(out, "truth.json")) as f:
                self.assertEqual(json.load(f)["depth_of_field"],
                                 {"aperture_radius": 0.1, "focus_distance": 1.0})
            lum = read_exr(os.path.join(out, "view_000.exr"))[0][:, :, 0]
            wgt = np.where(lum > 0.05 * lum.max(), lum, 0)
            cx = (wgt * (xs + 0.5)).sum() / wgt.sum()
            cy = (wgt * (ys + 0.5)).sum() / wgt.sum()
            blurred = math.sqrt((wgt * ((xs + 0.5 - cx) ** 2 + (ys + 0.5 - cy) ** 2)).sum() / wgt.sum())
            self.assertGreater(blurred, 1.5 * sharp, (blurred, sharp))
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


    def test_truth_pngs_come_out_through_the_scenes_view_transform(self):
        # Standard at exposure 0 and +1: each PNG is Blender's sRGB view of its EXR, the second
        # of twice the light (the old writer ignored the scene's colour management)
        tmp = tempfile.mkdtemp(prefix="cslf_truth_cm_")
        try:
            blend = os.path.join(tmp, "marker.blend")
            build_scene("marker", blend)
            vp = os.path.join(tmp, "views.json")
            with open(vp, "w") as f:
                json.dump({"views": [{"eye": [0.3, -4.0, 0.1], "target": list(MARKER),
                                      "up": [0, 0, 1], "fov_deg": 4, "width": 32,
                                      "height": 24}]}, f)  # the marker fills the frame
            for stops in (0, 1):
                graded = os.path.join(tmp, "graded%d.blend" % stops)
                run([BLENDER, "-b", "--factory-startup", blend, "--python-exit-code", "1",
                     "--python-expr", "import bpy; s = bpy.context.scene; "
                     "s.view_settings.view_transform = 'Standard'; s.view_settings.look = 'None'; "
                     "s.view_settings.exposure = %d; bpy.ops.wm.save_as_mainfile(filepath=%r)"
                     % (stops, graded)])
                out = os.path.join(tmp, "truth%d" % stops)
                run([BLENDER, "-b", "--factory-startup", graded, "--python-exit-code", "1",
                     "--python", CLI, "--", "truth", "--views", vp, "-o", out, "--samples", "3"])
                px, _ = read_exr(os.path.join(out, "view_000.exr"))
                png = oiio.ImageBuf(os.path.join(out, "view_000.png")).get_pixels(oiio.FLOAT)
                lin = np.clip(px[:, :, :3] * 2.0 ** stops, 0.0, 1.0)
                want = np.where(lin <= 0.0031308, 12.92 * lin, 1.055 * lin ** (1 / 2.4) - 0.055)
                # where the marker is lit and covered: Blender's sRGB within 2 codes
                sel = (px[:, :, 3] > 0.999) & (px[:, :, :3].max(axis=2) > 0.02)
                self.assertGreater(int(sel.sum()), 10)
                err = np.abs(png[:, :, :3] - want)[sel].max()
                self.assertLess(err, 2.0 / 255, stops)
                with open(os.path.join(out, "truth.json")) as f:
                    cm = json.load(f)["colour_management"]
                self.assertEqual((cm["view_transform"], cm["exposure"]), ("Standard", stops))
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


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


def direction_colours(W, H):
    """The colour 0.5 d + 0.5 of scenes.direction_world at every pixel of a W x H environment
    map, d the direction the convention gives the pixel (docs/capture.md): column x, row r
    from the top, u = (x + 0.5) / W, v = 1 - (r + 0.5) / H, u = 0.5 - atan2(d.y, d.x) / (2 pi),
    v = 0.5 + asin(d.z) / pi. Rows top to bottom (H x W x 3)."""
    u = (np.arange(W) + 0.5) / W
    v = 1.0 - (np.arange(H) + 0.5) / H
    lon = (0.5 - u) * 2.0 * math.pi
    lat = (v - 0.5) * math.pi
    d = np.stack(np.broadcast_arrays(np.cos(lat)[:, None] * np.cos(lon)[None, :],
                                     np.cos(lat)[:, None] * np.sin(lon)[None, :],
                                     np.sin(lat)[:, None]), axis=-1)
    return 0.5 * d + 0.5


class Environment(unittest.TestCase):
    """--environment: the world alone as an equirectangular environment.exr (its pixels
    against the convention, the manifest key, auto/never, resume, settings, shards, merge)."""

    ENV = ["--angular", "1", "--spatial", "8", "--samples", "4", "--seed", "1",
           "--environment-size", "64"]

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="cslf_env_")
        cls.blend = os.path.join(cls.tmp, "dirworld.blend")
        build_scene("marker_dirworld", cls.blend)
        cls.out = os.path.join(cls.tmp, "cap")
        cls.proc = capture(cls.blend, cls.out, *cls.ENV)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_environment_map_follows_the_convention(self):
        man = mf.read(os.path.join(self.out, "manifest.json"))
        self.assertTrue(man["complete"])
        self.assertIsNone(man["world_colour"])
        self.assertEqual(man["environment"], {"file": "environment.exr", "width": 64, "height": 32})
        self.assertIn("environment map 64 x 32 (equirectangular, the world only): rendering",
                      self.proc.stdout)
        self.assertRegex(self.proc.stdout, r"environment map done in \d+\.\d+ s")
        self.assertEqual(sorted(os.listdir(self.out)), ["environment.exr", "manifest.json", "views"])
        px, spec = read_exr(os.path.join(self.out, "environment.exr"))
        self.assertEqual((spec.width, spec.height), (64, 32))
        self.assertEqual(list(spec.channelnames), ["R", "G", "B"])
        self.assertEqual(spec.get_string_attribute("cycles.ViewLayer.samples"), "4")
        err = np.abs(px[:, :, :3] - direction_colours(64, 32)).max(axis=2)
        print("\nenvironment map against 0.5 d + 0.5: mean %.4f, max %.4f (render %s)"
              % (err.mean(), err.max(), man["timing"].get("environment_s")))
        # Measured with Blender 3.4.1 (4 samples, seeds 1..5): mean 0.0052, max 0.016..0.018,
        # poles included: the residue is the pixel filter's spread of directions seen with 4
        # samples. Shifting the expected directions by half a pixel raises the mean to 0.015
        # (along u) or 0.021 (along v), a wrong orientation gives errors near 1; the marker
        # (emission 20) 0.37 from the camera would show if objects were not hidden.
        self.assertLess(err.mean(), 0.01)
        self.assertLess(err.max(), 0.035)
        # the convention's landmarks: the centre looks along +X, u = 0.25 along +Y, top is +Z
        self.assertGreater(px[15:17, 31:33, 0].min(), 0.97)
        self.assertGreater(px[15:17, 15:17, 1].min(), 0.97)
        self.assertGreater(px[0, :, 2].min(), 0.97)

    def test_packer_stores_the_map(self):
        pack = os.environ.get("CSLF_PACK")
        if not pack:
            self.skipTest("CSLF_PACK (cslf-pack) not given")
        f = os.path.join(self.tmp, "env.cslf")
        p = run([pack, self.out, "-o", f, "--codec", "rgba8"])
        self.assertIn("environment map 64x32, RGB half float", p.stdout)
        p = run([pack, "info", f])
        self.assertIn("environment: 64x32 equirectangular, RGB half float, 12288 bytes", p.stdout)
        un = os.path.join(self.tmp, "unpacked")
        run([pack, "unpack", f, "-o", un])
        a, _ = read_exr(os.path.join(self.out, "environment.exr"))
        b, _ = read_exr(os.path.join(un, "environment.exr"))
        # half precision: 11 significant bits
        self.assertLess(np.abs(a[:, :, :3] - b[:, :, :3]).max(), 1e-3)

    def test_hdri_comes_out_as_itself(self):
        # Blender's environment-texture convention is the map's: a world that is an
        # Environment Texture of an image (Closest, a pixel filter of 0.01 px so that every
        # sample stays at its pixel's centre) at the image's size gives back that image
        blend = os.path.join(self.tmp, "hdri.blend")
        build_scene("marker_hdri", blend)
        os.remove(os.path.join(self.tmp, "hdri_hdri.exr"))  # the .blend holds it packed
        out = os.path.join(self.tmp, "hdri")
        capture(blend, out, *self.ENV[:-1], str(HDRI_W), "--pairs", "0:1")
        px, spec = read_exr(os.path.join(out, "environment.exr"))
        self.assertEqual((spec.width, spec.height), (HDRI_W, HDRI_H))
        self.assertLess(float(np.abs(px - hdri_pixels()).max()), 1e-4)

    def test_views_unchanged_by_the_environment_render(self):
        # film transparent and camera visibility are back for the views rendered after it
        man = mf.read(os.path.join(self.out, "manifest.json"))
        marker = empty = 0
        for v in man["views"]:
            px, _ = read_exr(os.path.join(self.out, v["file"]))
            a = px[:, :, 3]
            self.assertTrue(np.all(px[a == 0][:, :3] == 0), v["name"])  # the world is not seen
            if np.all(np.isinf(px[:, :, 4])):
                self.assertEqual(float(np.abs(px[:, :, :4]).max()), 0.0, v["name"])
                empty += 1
            marker += bool(px[:, :, 0].max() > 0.5 and np.isfinite(px[:, :, 4]).any())
        self.assertGreater(empty, 0)
        self.assertGreater(marker, 0)

    def test_scene_left_as_it_was(self):
        p = run([BLENDER, "-b", "--factory-startup", self.blend, "--python-exit-code", "1",
                 "--python", os.path.join(HERE, "blender_environment_check.py"), "--",
                 os.path.join(self.tmp, "check")])
        self.assertIn("ENVIRONMENT CHECK OK", p.stdout)

    def test_never_auto_uniform_and_always(self):
        out = os.path.join(self.tmp, "never")
        capture(self.blend, out, *self.ENV, "--environment", "never")
        self.assertIsNone(mf.read(os.path.join(out, "manifest.json"))["environment"])
        self.assertFalse(os.path.exists(os.path.join(out, "environment.exr")))
        # a uniform world (black, the marker scene's): auto renders none
        blend = os.path.join(self.tmp, "marker.blend")
        build_scene("marker", blend)
        out = os.path.join(self.tmp, "uniform")
        p = capture(blend, out, *self.ENV)
        man = mf.read(os.path.join(out, "manifest.json"))
        self.assertEqual(man["world_colour"], [0.0, 0.0, 0.0])
        self.assertIsNone(man["environment"])
        self.assertFalse(os.path.exists(os.path.join(out, "environment.exr")))
        self.assertNotIn("environment", p.stdout)
        # always: rendered anyway
        out = os.path.join(self.tmp, "always")
        capture(blend, out, *self.ENV[:-1], "8", "--environment", "always")
        self.assertEqual(mf.read(os.path.join(out, "manifest.json"))["environment"],
                         {"file": "environment.exr", "width": 8, "height": 4})
        px, _ = read_exr(os.path.join(out, "environment.exr"))
        self.assertEqual(px.shape, (4, 8, 3))
        self.assertEqual(float(np.abs(px).max()), 0.0)
        # a bad size is refused (test_geometry tries more)
        p = capture(blend, os.path.join(self.tmp, "bad"), *self.ENV[:-1], "63", check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("--environment-size must be even, 4..8192", p.stderr)

    def test_resume_and_other_settings(self):
        out = os.path.join(self.tmp, "resume")
        p = capture(self.blend, out, *self.ENV, "--max-views", "3")
        env = os.path.join(out, "environment.exr")
        self.assertTrue(os.path.exists(env))
        self.assertFalse(mf.read(os.path.join(out, "manifest.json"))["complete"])
        t = os.stat(env).st_mtime_ns
        p = capture(self.blend, out, *self.ENV)
        self.assertIn("resuming: 3 of 30 views already done", p.stdout)
        self.assertIn("resuming: environment.exr already done", p.stdout)
        self.assertNotIn("environment map 64 x 32", p.stdout)
        self.assertEqual(os.stat(env).st_mtime_ns, t, "environment.exr was rendered again")
        self.assertTrue(mf.read(os.path.join(out, "manifest.json"))["complete"])
        # only the environment map missing, or of the wrong size: only it is rendered
        for damage in ("delete", "small"):
            os.remove(env)
            if damage == "small":
                o = oiio.ImageOutput.create(env)
                o.open(env, oiio.ImageSpec(8, 4, 3, oiio.FLOAT))
                o.write_image(np.zeros((4, 8, 3), np.float32))
                o.close()
            p = capture(self.blend, out, *self.ENV)
            if damage == "small":
                self.assertIn("environment.exr is 8 x 4, not 64 x 32: rendering it again", p.stdout)
            self.assertIn("environment map 64 x 32 (equirectangular, the world only): rendering",
                          p.stdout)
            self.assertNotIn("rendered", p.stdout)  # no view
            self.assertEqual(read_exr(env)[0].shape, (32, 64, 3))
            self.assertTrue(mf.read(os.path.join(out, "manifest.json"))["complete"])
        # other environment settings into the same directory: refused, naming the setting
        p = capture(self.blend, out, *self.ENV[:-1], "32", check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("other settings", p.stderr)
        self.assertIn("environment.width: 64 != 32", p.stderr)
        p = capture(self.blend, out, *self.ENV, "--environment", "never", check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("environment: {", p.stderr)

    def test_shards_and_merge(self):
        a, b = os.path.join(self.tmp, "s1"), os.path.join(self.tmp, "s2")
        p1 = capture(self.blend, a, *self.ENV, "--shard", "1/2")
        p2 = capture(self.blend, b, *self.ENV, "--shard", "2/2")
        self.assertIn("environment map 64 x 32", p1.stdout)
        self.assertNotIn("environment", p2.stdout)
        self.assertTrue(os.path.exists(os.path.join(a, "environment.exr")))
        self.assertFalse(os.path.exists(os.path.join(b, "environment.exr")))
        m1 = mf.read(os.path.join(a, "manifest_shard1of2.json"))
        m2 = mf.read(os.path.join(b, "manifest_shard2of2.json"))
        self.assertTrue(m1["complete"] and m2["complete"])
        self.assertEqual(m1["environment"], m2["environment"])
        merged = os.path.join(self.tmp, "merged")
        p = run([sys.executable, CLI, "merge", b, a, "-o", merged])
        self.assertIn("merged 30 views and environment.exr", p.stdout)
        mm = mf.read(os.path.join(merged, "manifest.json"))
        self.assertTrue(mm["complete"])
        self.assertEqual(mm["environment"], {"file": "environment.exr", "width": 64, "height": 32})
        self.assertEqual(mf.settings_diff(mm, mf.read(os.path.join(self.out, "manifest.json"))), [])
        e1, _ = read_exr(os.path.join(a, "environment.exr"))
        em, _ = read_exr(os.path.join(merged, "environment.exr"))
        self.assertTrue(np.array_equal(e1, em))
        # same seed, same pixels as the unsharded capture's
        ew, _ = read_exr(os.path.join(self.out, "environment.exr"))
        self.assertTrue(np.array_equal(ew, em))


class Budget(unittest.TestCase):
    """--budget on the elongated marker_long scene: the pilot (OUT/pilot/), its
    measurements, the planner's choice in the manifest, the printed table, a rerun that
    renders nothing, the refusals, --pilot-only and shards that agree."""

    BUDGET = "150KB"
    ARGS = ["--box", "tight", "--samples", "2", "--seed", "5"]

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="cslf_budget_")
        cls.blend = os.path.join(cls.tmp, "long.blend")
        build_scene("marker_long", cls.blend)
        cls.out = os.path.join(cls.tmp, "cap")
        cls.proc = capture(cls.blend, cls.out, "--budget", cls.BUDGET, *cls.ARGS)
        print("\n" + "\n".join(l for l in cls.proc.stdout.splitlines()
                               if l.startswith("cslf capture:  ") or "budget" in l))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_choice_is_the_planners(self):
        man = mf.read(os.path.join(self.out, "manifest.json"))
        self.assertTrue(man["complete"])
        rec = man["budget"]
        self.assertEqual(rec["bytes"], 150000)
        self.assertEqual(rec["pilot"], "pilot")
        half = man["box"]["half_extents"]
        for h, want in zip(half, (1.02, 0.27, 0.52)):
            self.assertAlmostEqual(h, want, places=5)
        # the planner, run here on the recorded measurements, chooses what was captured
        p = bg.plan(half, rec["measurements"], rec["bytes"])
        self.assertEqual(p["choice"], rec["choice"])
        self.assertEqual(man["face_samples"], p["choice"]["face_samples"])
        self.assertEqual(man["spatial_resolution"], p["choice"]["W"])
        self.assertEqual(man["angular_resolution"], p["choice"]["angular_resolution"])
        self.assertEqual(man["angular_resolution"], max(max(x) for x in man["face_samples"]))
        self.assertEqual(rec["predicted_error"], p["predicted_error"])
        self.assertEqual(rec["why"], p["why"])
        size = bg.light_field_bytes(man["face_samples"], man["spatial_resolution"])
        self.assertEqual(size, rec["predicted_bytes"])
        self.assertLessEqual(size, rec["bytes"])
        self.assertEqual(man["total_views"], bg.view_count(man["face_samples"]))
        self.assertEqual(len(man["views"]), man["total_views"])
        # the views: the chosen size, the capture's own samples (not the pilot's 4)
        v = man["views"][-1]
        px, spec = read_exr(os.path.join(self.out, v["file"]))
        self.assertEqual((spec.width, spec.height), (man["spatial_resolution"],) * 2)
        self.assertEqual(spec.get_string_attribute("cycles.ViewLayer.samples"), "2")
        self.assertEqual(man["render"]["cycles"]["samples"], 2)
        self.assertIn("sample grids: %s (chosen by --budget, N = %d, W = %d); %d views"
                      % (g.grids_text(man["face_samples"]), man["angular_resolution"],
                         man["spatial_resolution"], man["total_views"]), self.proc.stdout)

    def test_pilot(self):
        pilot = os.path.join(self.out, "pilot")
        pm = mf.read(os.path.join(pilot, "manifest.json"))
        self.assertTrue(pm["complete"])
        man = mf.read(os.path.join(self.out, "manifest.json"))
        self.assertEqual(pm["box"], man["box"])  # the box the capture uses
        self.assertEqual(pm["face_samples"], [[1, 2], [1, 2], [4, 2], [4, 2], [4, 1], [4, 1]])
        self.assertEqual(pm["spatial_resolution"], 16)
        self.assertEqual(pm["render"]["cycles"]["samples"], 4)
        self.assertIsNone(pm["budget"])
        self.assertEqual(len(os.listdir(os.path.join(pilot, "views"))), 140)
        _, spec = read_exr(os.path.join(pilot, pm["views"][0]["file"]))
        self.assertEqual(spec.get_string_attribute("cycles.ViewLayer.samples"), "4")
        # the recorded measurements are those of the pilot's EXRs (measured again here)
        def load(m, i, j, n):
            px, _ = read_exr(os.path.join(pilot, "views", mf.view_name(m, i, j, n) + ".exr"))
            return px[:, :, :3]
        again = bg.measure(pm["box"]["half_extents"], pm["face_samples"], 16, load)
        rec = man["budget"]["measurements"]
        for key in ("g_u", "g_v", "d"):
            for a, b in zip(again[key], rec[key]):
                self.assertAlmostEqual(a, b, delta=1e-9 * max(1.0, abs(b)), msg=key)
            self.assertTrue(all(math.isfinite(x) and x >= 0 for x in rec[key]), rec[key])
        self.assertEqual(rec["g_u_from"][:2], ["v", "v"])  # +X/-X: one sample along u
        self.assertEqual(rec["g_v_from"][4:], ["u", "u"])  # +Z/-Z: one sample along v
        self.assertGreater(max(rec["g_u"] + rec["g_v"]), 0.0)
        self.assertGreater(max(rec["d"]), 0.0)
        with open(os.path.join(pilot, "plan.json")) as f:
            self.assertEqual(json.load(f)["budget"], man["budget"])

    def test_table_printed(self):
        man = mf.read(os.path.join(self.out, "manifest.json"))
        out = self.proc.stdout
        for line in bg.table(man["budget"]):
            self.assertIn("cslf capture: " + line + "\n", out)
        rec = man["budget"]
        for f in range(6):
            nu, nv = man["face_samples"][f]
            self.assertRegex(out, r"cslf capture:   %s .* %3d x %-3d" % (re.escape(g.face_name(f)), nu, nv))
        self.assertIn("W = %d, N = %d" % (man["spatial_resolution"], man["angular_resolution"]), out)
        self.assertIn("of the budget 150,000 bytes", out)
        self.assertIn("why: W = %d: " % man["spatial_resolution"], out)
        self.assertIn("not in the budget: the environment map", out)
        self.assertIn("pilot: rendered 140 views", out)

    def test_rerun_reuses_the_pilot_and_the_plan(self):
        man = mf.read(os.path.join(self.out, "manifest.json"))
        pilot_view = os.path.join(self.out, "pilot", "views", "m2_i3_j1_n0.exr")
        main_view = os.path.join(self.out, man["views"][0]["file"])
        t = [os.stat(pilot_view).st_mtime_ns, os.stat(main_view).st_mtime_ns,
             os.stat(os.path.join(self.out, "pilot", "plan.json")).st_mtime_ns]
        p = capture(self.blend, self.out, "--budget", self.BUDGET, *self.ARGS)
        self.assertNotIn("rendered", p.stdout)
        self.assertIn("pilot: resuming: 140 of 140 views already done", p.stdout)
        self.assertIn("budget: reusing the plan in %s" % os.path.join(self.out, "manifest.json"),
                      p.stdout)
        self.assertNotIn("measured the pilot", p.stdout)
        self.assertIn("resuming: %d of %d views already done" % ((man["total_views"],) * 2),
                      p.stdout)
        self.assertIn("why: ", p.stdout)  # the table again
        self.assertEqual([os.stat(pilot_view).st_mtime_ns, os.stat(main_view).st_mtime_ns,
                          os.stat(os.path.join(self.out, "pilot", "plan.json")).st_mtime_ns], t)
        again = mf.read(os.path.join(self.out, "manifest.json"))
        self.assertEqual(again["budget"], man["budget"])
        self.assertTrue(again["complete"])

    def test_refusals(self):
        for extra, want in ((["--angular", "4"], "cannot be given with --angular"),
                            (["--spatial", "16", "--face-samples", "uniform"],
                             "cannot be given with --spatial or --face-samples"),
                            (["--pairs=0:1"], "cannot be given with --pairs")):
            p = capture(self.blend, os.path.join(self.tmp, "refused"), "--budget", "1MB",
                        *extra, check=False)
            self.assertEqual(p.returncode, 1, extra)
            self.assertIn("cslf capture: error: --budget chooses the sample grids and W "
                          "itself: it " + want, p.stderr)
        p = capture(self.blend, os.path.join(self.tmp, "refused"), "--pilot-only", check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("--pilot-only needs --budget", p.stderr)
        p = capture(self.blend, os.path.join(self.tmp, "refused"), "--budget", "12 parsecs",
                    check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("bad --budget '12 parsecs': expected a size such as 400MB", p.stderr)
        p = capture(self.blend, os.path.join(self.tmp, "refused"), "--budget", "1KB",
                    check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("too small", p.stderr)
        self.assertIn("needs 1,200 bytes", p.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "refused")))  # nothing ran
        # another budget into the capture: refused before the pilot or the plan changes
        plan = os.path.join(self.out, "pilot", "plan.json")
        t = os.stat(plan).st_mtime_ns
        p = capture(self.blend, self.out, "--budget", "300KB", *self.ARGS, check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("other settings (budget.bytes: 150000 != 300000)", p.stderr)
        self.assertEqual(os.stat(plan).st_mtime_ns, t)
        # a capture without --budget into it, and --budget into a capture without one
        p = capture(self.blend, self.out, "--box", "tight", "--samples", "2", "--seed", "5",
                    check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("other settings", p.stderr)
        self.assertIn("budget: {'bytes': 150000} != None", p.stderr)
        plain = os.path.join(self.tmp, "plain")
        capture(self.blend, plain, "--angular", "1", "--spatial", "8", "--samples", "1")
        p = capture(self.blend, plain, "--budget", self.BUDGET, check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("other settings (budget: None != {'bytes': 150000})", p.stderr)
        self.assertFalse(os.path.exists(os.path.join(plain, "pilot")))

    def test_pilot_only_then_shards(self):
        out = os.path.join(self.tmp, "farm")
        # a pilot killed half way resumes like any capture
        p = capture(self.blend, out, "--budget", self.BUDGET, *self.ARGS, "--pilot-only",
                    env={"CSLF_CAPTURE_KILL_AFTER": "30"}, check=False)
        self.assertIn(p.returncode, (-9, 137), p.stderr)
        p = capture(self.blend, out, "--budget", self.BUDGET, *self.ARGS, "--pilot-only")
        self.assertIn("pilot: resuming: 30 of 140 views already done", p.stdout)
        self.assertIn("pilot: rendered 110 views", p.stdout)
        self.assertIn("--pilot-only: stopping after the plan", p.stdout)
        self.assertEqual(sorted(os.listdir(out)), ["pilot"])  # no capture yet
        with open(os.path.join(out, "pilot", "plan.json")) as f:
            plan = json.load(f)["budget"]
        whole = mf.read(os.path.join(self.out, "manifest.json"))
        # the same scene and seed: the same pilot, the same plan as the whole capture's
        self.assertEqual(plan["choice"], whole["budget"]["choice"])
        for k in (1, 2):
            p = capture(self.blend, out, "--budget", self.BUDGET, *self.ARGS, "--shard",
                        "%d/2" % k)
            self.assertIn("budget: reusing the plan in %s"
                          % os.path.join(out, "pilot", "plan.json"), p.stdout)
            self.assertNotIn("pilot: rendered", p.stdout)
        m1 = mf.read(os.path.join(out, "manifest_shard1of2.json"))
        m2 = mf.read(os.path.join(out, "manifest_shard2of2.json"))
        self.assertEqual(m1["budget"], m2["budget"])
        self.assertEqual(mf.settings_diff(m1, m2), [])
        merged = os.path.join(self.tmp, "merged")
        run([sys.executable, CLI, "merge", out, "-o", merged])
        mm = mf.read(os.path.join(merged, "manifest.json"))
        self.assertTrue(mm["complete"])
        self.assertEqual(mf.settings_diff(mm, whole), [])
        self.assertEqual(mm["budget"]["choice"], whole["budget"]["choice"])
        pack = os.environ.get("CSLF_PACK")
        if pack:
            f = os.path.join(self.tmp, "budget.cslf")
            p = run([pack, merged, "-o", f])
            print("\n" + p.stdout.strip())
            self.assertIn("sample grids: %s" % g.grids_text(mm["face_samples"]), p.stdout)
            info = run([pack, "info", f]).stdout
            payload = int(re.search(r"payload bytes: (\d+)", info).group(1))
            depth = int(re.search(r"^depth: .*, (\d+) bytes$", info, re.M).group(1))  # any codec
            print("packed: payload %d + depth %d bytes, budget %d" % (payload, depth,
                                                                      mm["budget"]["bytes"]))
            self.assertLessEqual(payload + depth, mm["budget"]["bytes"])


def blender_features():
    """{"version": (major, minor), "oidn": bool, "working_space": bool} of $BLENDER."""
    p = run([BLENDER, "-b", "--factory-startup", "--python-expr",
             "import bpy, _cycles, json; print('FEATURES=' + json.dumps({"
             "'version': bpy.app.version[:2], "
             "'oidn': bool(getattr(_cycles, 'with_openimagedenoise', False)), "
             "'working_space': hasattr(bpy.data, 'colorspace')}))"])
    line = [x for x in p.stdout.splitlines() if x.startswith("FEATURES=")][0]
    return json.loads(line[len("FEATURES="):])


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
        if not self.features["oidn"]:
            p = self._capture("oidn", "--denoise", "oidn", check=False)[1]
            self.assertEqual(p.returncode, 1)
            self.assertIn("--denoise oidn: this Blender (%d.%d" % tuple(self.features["version"]),
                          p.stderr)
            self.assertIn("was built without OpenImageDenoise", p.stderr)
            return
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
        # an official build's config is found under its bpy home (.../bpy-X.Y/bin/blender)
        home = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(BLENDER))))
        r = run([render, packed, "--orbit", "1", "--size", "16", "--interp", "BLI", "-o",
                 os.path.join(self.tmp, "graded_frames")], env={"CSLF_BPY_HOME": home})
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
            (a, sa), (b, sb) = self.px["tiled"][n], self.px["per-view"][n]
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

    def test_denoising_takes_the_per_view_path(self):
        out = os.path.join(self.tmp, "denoise")
        p = capture(self.blend, out, "--angular", "1", "--spatial", "8", "--samples", "1",
                    "--denoise", "oidn", "--camera-path", "tiled", check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("--camera-path tiled: denoising is on", p.stderr)
        p = capture(self.blend, out, "--angular", "1", "--spatial", "8", "--samples", "1",
                    "--denoise", "oidn", "--max-views", "1")
        self.assertIn("camera path: per-view (one render per view: denoising is on", p.stdout)
        self.assertEqual(mf.read(os.path.join(out, "manifest.json"))["render"]["camera_path"],
                         "per-view")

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


def blender_version_string():
    p = run([BLENDER, "-b", "--factory-startup", "--python-expr",
             "import bpy; print('VERSION=' + bpy.app.version_string)"])
    return [x for x in p.stdout.splitlines() if x.startswith("VERSION=")][0][len("VERSION="):]


def with_display(cmd):
    """cmd under a virtual display when xvfb-run is installed (the add-on's Play opens a
    window)."""
    return ["xvfb-run", "-a", "-s", "-screen 0 640x480x24"] + cmd if shutil.which("xvfb-run") else cmd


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
            src = os.path.join(ROOT, "blender_capture", "cslf_capture")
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
                tmp, "extensions", "user_default", "cslf_capture", "render.py")))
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
