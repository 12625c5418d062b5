"""Inside Blender: the environment-map render leaves the scene as it was.

  blender -b --factory-startup SCENE.blend --python blender_environment_check.py -- OUTDIR

Prepares a capture (which sets the capture's own render settings and camera), records the
scene, renders the environment map, and checks that the scene camera, the render settings
it changes and every object's camera visibility are back, including an object that was
already invisible to camera rays, and that its camera is gone; then that the finished
capture gives the artist's scene back as it was before it began (camera, render settings,
no capture cameras left).
Prints 'ENVIRONMENT CHECK OK' and exits 0, or exits 1.
"""
import os
import sys

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "blender_capture"))
from cslf_capture.capture_session import Capture  # noqa: E402
from cslf_capture.settings import CaptureSettings  # noqa: E402


def state(sc):
    r = sc.render
    return {
        "camera": sc.camera.name if sc.camera else None,
        "render": {k: getattr(r, k) for k in ("resolution_x", "resolution_y",
                                              "resolution_percentage", "pixel_aspect_x",
                                              "pixel_aspect_y", "film_transparent")},
        "visible_camera": {o.name: o.visible_camera for o in bpy.data.objects},
        "objects": sorted(o.name for o in bpy.data.objects),
        "cameras": sorted(c.name for c in bpy.data.cameras),
    }


def main():
    out = sys.argv[sys.argv.index("--") + 1]
    sc = bpy.context.scene
    # an object hidden from camera rays before the capture must stay hidden
    bpy.ops.mesh.primitive_cube_add(size=0.1, location=(0.5, 0.5, 0.5))
    bpy.context.active_object.name = "already_hidden"
    bpy.context.active_object.visible_camera = False
    original = state(sc)
    cap = Capture(sc, out, CaptureSettings(angular=1, spatial=4, samples=1, environment="always",
                                           environment_size=16, pairs=(0,)))
    cap.prepare()
    before = state(sc)
    assert before["visible_camera"]["marker"] and not before["visible_camera"]["already_hidden"]
    assert before["render"]["film_transparent"] is True
    cap.render_environment()
    after = state(sc)
    for k in before:
        assert before[k] == after[k], "%s: %r before, %r after" % (k, before[k], after[k])
    assert os.path.exists(os.path.join(out, "environment.exr"))
    man = cap.run()
    assert man["complete"], "capture not complete"
    # ... and the finished capture leaves the scene as it was before the capture began
    final = state(sc)
    for k in original:
        assert final[k] == original[k], "%s: %r before the capture, %r after it" % (
            k, original[k], final[k])
    print("ENVIRONMENT CHECK OK")


try:
    main()
except Exception:
    import traceback
    traceback.print_exc()
    sys.exit(1)
sys.exit(0)
