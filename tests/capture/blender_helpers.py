"""What the headless Blender tests share (label 'blender'): running Blender and the
capture, building the test scenes, reading views, and where the marker sphere lands.

Needs Blender 3.4+ on PATH (or $BLENDER) and OpenImageIO + numpy in this Python.
"""
import math
import json
import os
import subprocess
import sys

import numpy as np
import OpenImageIO as oiio

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
CLI = os.path.join(ROOT, "blender_capture", "capture_cli.py")
SCENES = os.path.join(HERE, "scenes.py")
BLENDER = os.environ.get("BLENDER", "blender")
sys.path.insert(0, os.path.join(ROOT, "blender_capture"))
sys.path.insert(0, HERE)

from cslf_capture import geometry as g  # noqa: E402
from cslf_capture import manifest as mf  # noqa: E402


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
    return {"center": tuple(man["box"]["center"]),
            "half_extents": tuple(man["box"]["half_extents"])}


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


def blender_features():
    """{"version": (major, minor), "oidn": bool, "working_space": bool} of $BLENDER."""
    p = run([BLENDER, "-b", "--factory-startup", "--python-expr",
             "import bpy, _cycles, json; print('FEATURES=' + json.dumps({"
             "'version': bpy.app.version[:2], "
             "'oidn': bool(getattr(_cycles, 'with_openimagedenoise', False)), "
             "'working_space': hasattr(bpy.data, 'colorspace')}))"])
    line = [x for x in p.stdout.splitlines() if x.startswith("FEATURES=")][0]
    return json.loads(line[len("FEATURES="):])


def blender_version_string():
    p = run([BLENDER, "-b", "--factory-startup", "--python-expr",
             "import bpy; print('VERSION=' + bpy.app.version_string)"])
    return [x for x in p.stdout.splitlines() if x.startswith("VERSION=")][0][len("VERSION="):]
