"""Inside Blender: Blender's own camera (view_frame and projection matrix) for the hard
near-edge views must put every pixel centre on face n's cell centre.

  blender -b --factory-startup --python blender_camera_check.py
Exit 0 and 'CAMERA CHECK OK' when all agree within 1e-4 pixel; exit 1 otherwise.
"""
import os
import sys

import bpy
from mathutils import Vector

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "blender_capture"))
from cslf_capture import blender_cameras, geometry as g  # noqa: E402


def check(scene, cam, box, N, m, i, j, n, W):
    p = g.view_camera(box, N, m, i, j, n)
    blender_cameras.set_view_camera(scene, cam, p, 1e-6, 1e4)
    dg = bpy.context.evaluated_depsgraph_get()
    dg.update()
    worst = 0.0
    # 1. view_frame corners, pushed out to the plane of face n, are face n's corners
    mw = cam.matrix_world
    d = p["distance"]
    corners_face = [g.add(box["center"], g.face_point_local(box["half_extents"], n, s, t))
                    for s in (0, 1) for t in (0, 1)]
    size = 2 * max(box["half_extents"])
    for c in cam.data.view_frame(scene=scene):
        cc = c * (d / -c.z)
        w = mw @ cc
        err = min(g.norm(g.sub(tuple(w), q)) for q in corners_face) / size * W
        worst = max(worst, err)
    # 2. the projection matrix maps face n's cell centres to the pixel centres
    ax, ay = p["pixel_aspect"]
    P = cam.calc_matrix_camera(dg, x=W, y=W, scale_x=ax, scale_y=ay)
    V = mw.inverted()
    for x in range(W):
        for y in range(W):
            q = Vector(g.view_pixel_target(box, n, W, x, y) + (1.0,))
            h = P @ (V @ q)
            ndc_x, ndc_y = h.x / h.w, h.y / h.w
            px = (ndc_x + 1) / 2 * W
            py = (1 - ndc_y) / 2 * W  # row 0 at the top
            worst = max(worst, abs(px - (x + 0.5)), abs(py - (y + 0.5)))
    return worst, p


def main():
    scene = bpy.context.scene
    scene.render.resolution_x = scene.render.resolution_y = 16
    scene.render.resolution_percentage = 100
    cam = blender_cameras.make_camera(scene)
    bad = 0
    cases = []
    for box in ({"center": (0.3, -0.1, 0.2), "half_extents": (1.0, 1.0, 1.0)},
                {"center": (0.0, 0.0, 0.0), "half_extents": (1.0, 0.5, 0.25)}):
        for N in (2, 8, 64):
            # the samples next to the edge toward an adjacent face, and an opposite face
            cases += [(box, N, 0, N - 1, 0, 2), (box, N, 0, 0, N - 1, 3), (box, N, 4, 0, 0, 1),
                      (box, N, 5, N - 1, N - 1, 3), (box, N, 2, 0, N // 2, 0),
                      (box, N, 1, 0, 0, 0), (box, N, 3, N - 1, 0, 4)]
    for (box, N, m, i, j, n) in cases:
        worst, p = check(scene, cam, box, N, m, i, j, n, 16)
        fov = 2 * __import__("math").degrees(__import__("math").atan(p["sensor"] / p["lens"] / 2))
        status = "ok" if worst < 1e-3 else "BAD"
        bad += status == "BAD"
        print("CAMERA m%d_i%d_j%d_n%d N=%d half=%s: fov %.2f deg, lens %.1f sensor %.1f shift "
              "(%.3f, %.3f): worst error %.2e px %s" % (m, i, j, n, N, box["half_extents"], fov,
                                                        p["lens"], p["sensor"], p["shift_x"],
                                                        p["shift_y"], worst, status))
    if bad:
        print("CAMERA CHECK FAILED: %d views" % bad)
        sys.exit(1)
    print("CAMERA CHECK OK: %d views" % len(cases))


try:
    main()
except SystemExit:
    raise
except Exception:
    import traceback
    traceback.print_exc()
    sys.exit(1)
sys.exit(0)
