"""The tiled capture path's camera in Blender: an OSL custom camera object (Blender side).

The shader, the batches of views and the splitting of a render into views are
tiled_views.py's (no bpy); docs/capture.md, "Tiled custom-camera path".
"""

import hashlib
import os
import tempfile

import bpy
import mathutils

from . import blender_cameras
from .tiled_views import (INT_PARAMS, NAME, SHADER, VECTOR_PARAMS, batch_params, guard_pixels,
                          split_tiles)


def available():
    """(True, "") when this Blender can render the tiled path: custom (OSL) cameras in the
    Camera API, Cycles built with OSL, a Position pass; else (False, why). A feature test,
    not a version test."""
    try:
        import _cycles
    except ImportError as e:
        return False, "no Cycles (%s)" % e
    props = bpy.types.Camera.bl_rna.properties
    if "CUSTOM" not in props["type"].enum_items.keys():
        return False, "this Blender has no custom cameras (Camera.type 'CUSTOM', Blender 4.5+)"
    for k in ("custom_mode", "custom_bytecode", "custom_bytecode_hash"):
        if k not in props:
            return False, "this Blender's Camera has no %s" % k
    if not getattr(_cycles, "with_osl", False) or not hasattr(_cycles, "osl_compile"):
        return False, "this Cycles is built without OSL"
    if "use_pass_position" not in bpy.types.ViewLayer.bl_rna.properties:
        return False, "this Blender has no Position pass"
    return True, ""


def compile_shader():
    """(bytecode, md5 hash) of SHADER, compiled with Cycles' own OSL compiler."""
    import _cycles  # Cycles' Python module: only in a Blender with Cycles
    d = tempfile.mkdtemp(prefix="cslf_osl_")
    src, oso = os.path.join(d, "cslf_tiles.osl"), os.path.join(d, "cslf_tiles.oso")
    try:
        with open(src, "w") as f:
            f.write(SHADER)
        if not _cycles.osl_compile(src, oso) or not os.path.exists(oso):
            raise RuntimeError("Cycles could not compile the tiled camera's OSL shader")
        with open(oso) as f:
            code = f.read()
    finally:
        for p in (src, oso):
            if os.path.exists(p):
                os.remove(p)
        os.rmdir(d)
    return code, hashlib.md5(code.encode()).hexdigest()


class TiledCamera:
    """The custom camera object of the tiled path (its own object; the scene camera while a
    batch renders). set_batch() parametrises it and sets the image size for one batch."""

    def __init__(self, scene, box, grids, W, clip_start, clip_end):
        self.scene, self.box, self.grids, self.W = scene, box, grids, int(W)
        c = scene.cycles
        self.gap = guard_pixels(c.pixel_filter_type, c.filter_width, c.use_denoising)
        obj = blender_cameras.camera_object(scene, NAME, "CUSTOM")
        cam = obj.data
        cam.clip_start = clip_start
        cam.clip_end = clip_end
        cam.shift_x = cam.shift_y = 0.0
        # the bytecode itself (not a text block: compiling one runs Cycles' Python helper,
        # which needs the oslquery module that the bpy module does not put on sys.path)
        code, digest = compile_shader()
        cam.custom_mode = "INTERNAL"
        cam.custom_bytecode = code
        cam.custom_bytecode_hash = digest
        obj.matrix_world = mathutils.Matrix.Translation(mathutils.Vector(box["center"]))
        self.cam, self.obj = cam, obj
        vl = bpy.context.view_layer
        # what set_batch changes, for restore()
        r = scene.render
        self._saved = (scene.camera, r.resolution_x, r.resolution_y, vl.use_pass_position)
        vl.use_pass_position = True

    def restore(self):
        """Leaves the scene as the per-view loop does: its camera, image size and passes as
        they were, the tiled camera removed."""
        camera, rx, ry, position = self._saved
        r = self.scene.render
        self.scene.camera = camera
        r.resolution_x, r.resolution_y = rx, ry
        bpy.context.view_layer.use_pass_position = position
        bpy.data.objects.remove(self.obj)
        bpy.data.cameras.remove(self.cam)
        self.obj = self.cam = None

    def set_batch(self, views):
        p, (w, h) = batch_params(self.box, self.grids, self.W, self.gap, views)
        cc = self.cam.cycles_custom
        for k in INT_PARAMS:
            cc[k] = int(p[k])
        for k in VECTOR_PARAMS:
            cc[k] = tuple(float(x) for x in p[k])
        r = self.scene.render
        if r.resolution_x != w:
            r.resolution_x = w
        if r.resolution_y != h:
            r.resolution_y = h
        for k in ("pixel_aspect_x", "pixel_aspect_y"):
            if getattr(r, k) != 1.0:
                setattr(r, k, 1.0)
        self.scene.camera = self.obj
        self.cam.update_tag()
        return w, h

    def split(self, rgba, hit_depth, position, views):
        return split_tiles(rgba, hit_depth, position, self.box, self.grids, self.W, self.gap,
                           views)
