"""The capture's camera objects in Blender: the view camera, the truth camera, the artist's
camera as a view, and the environment map's panoramic camera (Blender side)."""

import contextlib
import math

import bpy
import mathutils

from . import geometry


def camera_object(scene, name, kind):
    """The capture's own camera object `name` (made, or reused from an interrupted run),
    linked into the scene and rendered, its camera data of type kind, without depth of field."""
    cam = bpy.data.cameras.get(name) or bpy.data.cameras.new(name)
    obj = bpy.data.objects.get(name)
    if obj is None:
        obj = bpy.data.objects.new(name, cam)
    if obj.name not in scene.collection.objects:
        scene.collection.objects.link(obj)
    obj.hide_render = False
    cam.type = kind
    cam.dof.use_dof = False
    return obj


def make_camera(scene, name="cslf_capture_camera"):
    obj = camera_object(scene, name, "PERSP")
    scene.camera = obj
    return obj


def _matrix(axes, loc):
    X, Y, Z = axes
    return mathutils.Matrix((
        (X[0], Y[0], Z[0], loc[0]),
        (X[1], Y[1], Z[1], loc[1]),
        (X[2], Y[2], Z[2], loc[2]),
        (0.0, 0.0, 0.0, 1.0)))


def set_view_camera(scene, cam_obj, params, clip_start, clip_end):
    """Place the capture camera for one view (params from geometry.view_camera)."""
    cam = cam_obj.data
    cam.type = "PERSP"
    cam.sensor_fit = params["sensor_fit"]
    cam.sensor_width = params["sensor"]
    cam.sensor_height = params["sensor"]
    cam.lens = params["lens"]
    cam.shift_x = params["shift_x"]
    cam.shift_y = params["shift_y"]
    cam.clip_start = clip_start
    cam.clip_end = clip_end
    ax, ay = params["pixel_aspect"]
    if scene.render.pixel_aspect_x != ax:
        scene.render.pixel_aspect_x = ax
    if scene.render.pixel_aspect_y != ay:
        scene.render.pixel_aspect_y = ay
    cam_obj.matrix_world = _matrix(params["axes"], params["location"])


def set_truth_camera(scene, cam_obj, view, clip_start=1e-3, clip_end=1e5, aperture=0.0,
                     focus_distance=None):
    """The truth camera of a cslf view: a vertical-fit sensor, the view's lens shift (Blender's
    shift is in units of the fitted side: the height), and with aperture > 0 Cycles' depth of
    field with a lens of that radius (its f-stop is the focal length over twice the radius)."""
    eye, axes, th, w, h = geometry.truth_camera(view)
    cam = cam_obj.data
    cam.type = "PERSP"
    cam.sensor_fit = "VERTICAL"
    cam.sensor_height = 24.0
    cam.sensor_width = 24.0
    cam.lens = 12.0 / th
    sx, sy = geometry.view_shift(view)
    cam.shift_x = sx * 0.5 * w / h
    cam.shift_y = sy * 0.5
    cam.dof.use_dof = aperture > 0.0
    if aperture > 0.0:
        cam.dof.focus_object = None
        cam.dof.focus_distance = float(focus_distance)
        cam.dof.aperture_fstop = cam.lens * 1e-3 / (2.0 * aperture)
        cam.dof.aperture_blades = 0
        cam.dof.aperture_ratio = 1.0
    cam.clip_start = clip_start
    cam.clip_end = clip_end
    cam_obj.matrix_world = _matrix(axes, eye)
    return w, h


def scene_camera_view(scene):
    """The scene's active camera as a cslf view (docs/conventions.md, Cameras: eye, target,
    up, vertical fov, size and lens shift), for the player to start from; None without a
    perspective camera."""
    obj = scene.camera
    if obj is None or obj.type != "CAMERA" or obj.data.type != "PERSP":
        return None
    mw = obj.matrix_world
    eye = mw.translation
    forward = -(mw.to_3x3() @ mathutils.Vector((0.0, 0.0, 1.0))).normalized()
    up = (mw.to_3x3() @ mathutils.Vector((0.0, 1.0, 0.0))).normalized()
    # Blender's own frame (sensor fit and aspect applied), in camera space at z = -d
    frame = obj.data.view_frame(scene=scene)
    d = -frame[0].z
    # the frame is off-centre by the lens shift: its centre, in half-sizes, is the shift
    xs, ys = [c.x for c in frame], [c.y for c in frame]
    half_w, half_h = (max(xs) - min(xs)) / 2.0, (max(ys) - min(ys)) / 2.0
    shift = [(max(xs) + min(xs)) / 2.0 / half_w, (max(ys) + min(ys)) / 2.0 / half_h]
    r = scene.render
    w = max(1, int(r.resolution_x * r.resolution_percentage / 100))
    h = max(1, int(r.resolution_y * r.resolution_percentage / 100))
    view = {"eye": list(eye), "target": list(eye + forward), "up": list(up),
            "fov_deg": math.degrees(2.0 * math.atan2(half_h, d)), "width": w, "height": h}
    if any(abs(s) > 1e-9 for s in shift):
        view["shift"] = shift
    return view


def camera_frame_world(scene, cam_obj):
    """Blender's own view frame (4 corners at the lens' frame distance) in world space."""
    dg = bpy.context.evaluated_depsgraph_get()
    dg.update()
    corners = cam_obj.data.view_frame(scene=scene)
    mw = cam_obj.matrix_world
    return [tuple(mw @ c) for c in corners]


# Rotation (Euler XYZ) of the equirectangular camera: the image then follows Blender's own
# environment-texture convention (docs/capture.md, "Environment map"): the centre column looks
# along +X, u = 0.25 along +Y, the top row is +Z, so an HDRI looks as it does in Blender.
ENVIRONMENT_ROTATION = (math.pi / 2, 0.0, -math.pi / 2)


def _set_equirectangular(cam):
    """Make camera data cam a full-sphere equirectangular panorama (Blender 3.x keeps the
    panorama settings under cam.cycles, 4.x on the camera itself)."""
    cam.type = "PANO"
    c = cam if hasattr(cam, "panorama_type") else cam.cycles
    c.panorama_type = "EQUIRECTANGULAR"
    for k, v in (("latitude_min", -math.pi / 2), ("latitude_max", math.pi / 2),
                 ("longitude_min", -math.pi), ("longitude_max", math.pi)):
        if hasattr(c, k):
            setattr(c, k, v)


@contextlib.contextmanager
def environment_render(scene, center, width, name="cslf_environment_camera"):
    """Set the scene up for one render of the world alone as a width x width/2
    equirectangular image seen from center; everything is put back afterwards.

    A dedicated panoramic camera (removed afterwards) becomes the scene camera; every object
    is made invisible to camera rays (each gets its own previous visible_camera back); the
    film is opaque (the world is what the image shows); 100 %, square pixels. Samples,
    denoising and seed stay the capture's (apply_render_settings)."""
    r = scene.render
    saved = [(r, k, getattr(r, k)) for k in ("resolution_x", "resolution_y",
                                             "resolution_percentage", "pixel_aspect_x",
                                             "pixel_aspect_y", "film_transparent")]
    saved_camera = scene.camera
    hidden = []
    cam = obj = None
    try:
        cam = bpy.data.cameras.new(name)
        _set_equirectangular(cam)
        cam.clip_start = 1e-3
        cam.clip_end = 1e6
        obj = bpy.data.objects.new(name, cam)
        scene.collection.objects.link(obj)
        obj.matrix_world = mathutils.Matrix.LocRotScale(
            mathutils.Vector(center), mathutils.Euler(ENVIRONMENT_ROTATION, "XYZ"), None)
        scene.camera = obj
        # bpy.data.objects, not only scene.objects: the objects of instanced collections
        # that are not linked into the scene are drawn by their instancer too
        for o in bpy.data.objects:
            if o is obj or not getattr(o, "visible_camera", False):
                continue
            try:
                o.visible_camera = False
            except (AttributeError, RuntimeError, TypeError):
                continue  # a linked (library) object that cannot be edited
            hidden.append(o)
        r.resolution_x = int(width)
        r.resolution_y = int(width) // 2
        r.resolution_percentage = 100
        r.pixel_aspect_x = 1.0
        r.pixel_aspect_y = 1.0
        r.film_transparent = False
        yield obj
    finally:
        for o in hidden:
            o.visible_camera = True
        for thing, k, v in saved:
            if getattr(thing, k) != v:
                setattr(thing, k, v)
        scene.camera = saved_camera
        if obj is not None:
            bpy.data.objects.remove(obj)
        if cam is not None:
            bpy.data.cameras.remove(cam)


def remove_camera_object(obj):
    """Removes a capture camera object and its camera data."""
    data = obj.data
    bpy.data.objects.remove(obj)
    if data is not None and data.users == 0:
        bpy.data.cameras.remove(data)
