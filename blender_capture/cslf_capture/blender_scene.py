"""The scene in Blender: the capture box's bounds from the evaluated scene, the world, the render
and colour settings the capture sets and gives back (cameras: blender_cameras.py)."""

import os

import bpy
import numpy as np

from . import manifest
from . import ocio_identity
from .errors import CaptureError
from .manifest import DENOISE_MODES

GEOMETRY_TYPES = {"MESH", "CURVE", "SURFACE", "META", "FONT", "CURVES", "POINTCLOUD", "VOLUME"}


def _camera_visible(obj):
    o = obj.original if obj.original is not None else obj
    if o.hide_render:
        return False
    if hasattr(o, "visible_camera") and not o.visible_camera:
        return False
    return True


def _render_evaluation(scene, restore):
    """Switches on what renders but the viewport hides (objects hidden only in the viewport,
    modifiers enabled only for render, subdivision at its render levels), each change added
    to restore as it is made (the caller undoes them, also after an error), and returns the
    evaluated depsgraph."""
    for o in scene.objects:
        if not o.hide_render and o.hide_viewport:
            restore.append((o, "hide_viewport", True))
            o.hide_viewport = False
        for md in getattr(o, "modifiers", []):
            if md.show_render != md.show_viewport:
                restore.append((md, "show_viewport", md.show_viewport))
                md.show_viewport = md.show_render
            if md.type == "SUBSURF" and md.levels != md.render_levels:
                restore.append((md, "levels", md.levels))
                md.levels = md.render_levels
    depsgraph = bpy.context.evaluated_depsgraph_get()
    depsgraph.update()
    return depsgraph


def _local_points(obj):
    """The evaluated object's points in its own space: mesh vertices, else (volumes, point
    clouds, hair) its bounding box; None for empty geometry."""
    pts = None
    try:
        if obj.type == "MESH":
            mesh = obj.data
            nv = len(mesh.vertices)
            if nv:
                co = np.empty(nv * 3, dtype=np.float64)
                mesh.vertices.foreach_get("co", co)
                pts = co.reshape(-1, 3)
        elif obj.type in {"CURVE", "SURFACE", "META", "FONT"}:
            m2 = obj.to_mesh()
            if m2 is not None and len(m2.vertices):
                co = np.empty(len(m2.vertices) * 3, dtype=np.float64)
                m2.vertices.foreach_get("co", co)
                pts = co.reshape(-1, 3)
            obj.to_mesh_clear()
    except RuntimeError:
        pts = None
    if pts is None:
        bb = np.array([tuple(c) for c in obj.bound_box], dtype=np.float64)
        if obj.type == "MESH" or not np.any(bb):
            return None  # empty geometry
        pts = bb
    return pts


def _world_bounds(pts, matrix_world):
    mw = np.array(matrix_world, dtype=np.float64)
    w = pts @ mw[:3, :3].T + mw[:3, 3]
    return w.min(axis=0), w.max(axis=0)


def scene_bounds(scene):
    """World-space bounds of everything camera rays can hit.

    Uses the evaluated depsgraph (modifiers applied, instances expanded), objects that are
    rendered (not hide_render) and visible to camera rays (visible_camera); lights, cameras,
    empties and other non-geometry are left out. Objects hidden only in the viewport and
    modifiers enabled only for render are switched on (subdivision at its render levels) for
    the evaluation and restored.
    Returns (bmin, bmax, per_object) with per_object {name: (min, max)} (instances of one
    object joined), or raises CaptureError when nothing is visible.
    """
    restore = []
    per_object = {}
    try:
        depsgraph = _render_evaluation(scene, restore)
        for inst in depsgraph.object_instances:
            obj = inst.object
            if obj.type not in GEOMETRY_TYPES or not _camera_visible(obj):
                continue
            pts = _local_points(obj)
            if pts is None:
                continue
            lo, hi = _world_bounds(pts, inst.matrix_world)
            name = obj.original.name if obj.original else obj.name
            if name in per_object:
                lo = np.minimum(lo, per_object[name][0])
                hi = np.maximum(hi, per_object[name][1])
            per_object[name] = (lo, hi)
    finally:
        for thing, attr, val in reversed(restore):
            setattr(thing, attr, val)
    if not per_object:
        raise CaptureError(
            "nothing in scene '%s' is visible to camera rays (no rendered mesh, curve, text, "
            "metaball, hair, point cloud or volume object with camera visibility): "
            "there is nothing to capture" % scene.name)
    lo = np.min([b[0] for b in per_object.values()], axis=0)
    hi = np.max([b[1] for b in per_object.values()], axis=0)
    per_object = {k: (tuple(float(v) for v in a), tuple(float(v) for v in b))
                  for k, (a, b) in per_object.items()}
    return tuple(float(v) for v in lo), tuple(float(v) for v in hi), per_object


def object_bounds(scene, name):
    """World-space bounds of the object called name (--box-object): its evaluated geometry
    (modifiers with their render settings; rendered or not), or for an empty the cube of its
    display size (-size..size on each axis, through its transform), whatever its display
    type. A CaptureError names the object when the scene has none of that name or it has no
    extent (a light, a camera, empty geometry)."""
    obj = scene.objects.get(name)
    if obj is None:
        names = sorted(o.name for o in scene.objects)
        shown = ", ".join("'%s'" % n for n in names[:12]) + (", ..." if len(names) > 12 else "")
        raise CaptureError("--box-object '%s': scene '%s' has no object of that name (its "
                           "objects: %s)" % (name, scene.name, shown or "none"))
    if obj.type == "EMPTY":
        r = float(obj.empty_display_size)
        pts = np.array([(x, y, z) for x in (-r, r) for y in (-r, r) for z in (-r, r)])
        lo, hi = _world_bounds(pts, obj.matrix_world)
    else:
        restore = []
        try:
            depsgraph = _render_evaluation(scene, restore)
            ev = obj.evaluated_get(depsgraph)
            pts = _local_points(ev) if obj.type in GEOMETRY_TYPES else None
            if pts is None:
                raise CaptureError("--box-object '%s': a %s has no extent to fit the box to "
                                   "(use a mesh or an empty)" % (name, obj.type.lower()))
            lo, hi = _world_bounds(pts, ev.matrix_world)
        finally:
            for thing, attr, val in reversed(restore):
                setattr(thing, attr, val)
    return tuple(float(v) for v in lo), tuple(float(v) for v in hi)


def cycles_settings(scene):
    c = scene.cycles
    keys = ["samples", "use_adaptive_sampling", "adaptive_threshold", "adaptive_min_samples",
            "time_limit", "seed", "use_animated_seed", "sampling_pattern",
            "use_denoising", "denoiser", "denoising_input_passes", "denoising_prefilter",
            "max_bounces", "diffuse_bounces", "glossy_bounces", "transmission_bounces",
            "volume_bounces", "transparent_max_bounces", "caustics_reflective",
            "caustics_refractive", "blur_glossy", "sample_clamp_direct", "sample_clamp_indirect",
            "light_sampling_threshold", "pixel_filter_type", "filter_width", "film_exposure",
            "use_light_tree", "device", "feature_set"]
    out = {}
    if not c.use_denoising:
        keys = [k for k in keys if not k.startswith("denois")] + ["use_denoising"]
    for k in keys:
        if hasattr(c, k):
            v = getattr(c, k)
            out[k] = v if isinstance(v, (bool, int, float, str)) else str(v)
    return out


def world_colour(scene):
    """Linear RGB of the rays that hit nothing, when the world is one uniform colour: the
    Background node feeding the active World Output (colour x strength, neither linked), or
    world.color for a world without nodes; black without a world or without a surface; None
    for anything else (a texture, an HDRI, a shader mix)."""
    w = scene.world
    if w is None:
        return (0.0, 0.0, 0.0)
    if not uses_nodes(w) or w.node_tree is None:
        return tuple(float(c) for c in w.color[:3])
    outputs = [n for n in w.node_tree.nodes if n.type == "OUTPUT_WORLD"]
    active = [n for n in outputs if getattr(n, "is_active_output", False)] or outputs
    if not active or not active[0].inputs["Surface"].is_linked:
        return (0.0, 0.0, 0.0)
    node = active[0].inputs["Surface"].links[0].from_node
    if node.type != "BACKGROUND":
        return None
    colour, strength = node.inputs["Color"], node.inputs["Strength"]
    if colour.is_linked or strength.is_linked:
        return None
    return tuple(float(c) * float(strength.default_value) for c in colour.default_value[:3])


def ocio_config_path():
    """The OpenColorIO config this Blender manages colour with: $OCIO when set (Blender reads
    it first), else the build's own datafiles/colormanagement/config.ocio."""
    env = os.environ.get("OCIO")
    if env and os.path.isfile(env):
        return os.path.abspath(env)
    datafiles = bpy.utils.system_resource("DATAFILES")
    return os.path.abspath(os.path.join(datafiles, "colormanagement", "config.ocio"))


def _build_hash():
    h = bpy.app.build_hash
    return h.decode() if isinstance(h, bytes) else str(h)


def _config_identity(config):
    """The config's name, description and profile version as the manifest keeps them."""
    if not os.path.isfile(config):
        return {}
    ident = ocio_identity.config_identity(config)
    return {"ocio_config_name": ident["name"], "ocio_config_description": ident["description"],
            "ocio_profile_version": ident["profile_version"]}


def colour_settings(scene):
    """The scene's colour management as Blender shows the render, and which config defines
    its names: the player applies the same view transform (docs/capture.md)."""
    vs, ds = scene.view_settings, scene.display_settings
    config = ocio_config_path()
    return {"display_device": ds.display_device, "view_transform": vs.view_transform,
            "look": vs.look, "exposure": vs.exposure, "gamma": vs.gamma,
            "sequencer": scene.sequencer_colorspace_settings.name,
            "working_space": working_space(),
            "ocio_config": config,
            "ocio_config_sha256": manifest.sha256_file(config) if os.path.isfile(config) else None,
            **_config_identity(config),
            "blender_version": bpy.app.version_string,
            "blender_build": manifest.blender_build(bpy.app.version_string, _build_hash()),
            "note": "EXR views are scene-linear; the view transform is not applied"}


def uses_nodes(idblock):
    """Whether a material or world is shaded by its node tree: always since Blender 5.0, where
    use_nodes is deprecated (always True, setting it only warns)."""
    return bpy.app.version >= (5, 0, 0) or bool(idblock.use_nodes)


def denoiser_available():
    """Whether this Cycles has OpenImageDenoise (Debian's Blender 3.4 has not)."""
    try:
        import _cycles
        return bool(getattr(_cycles, "with_openimagedenoise", True))
    except ImportError:
        return True


# What --denoise oidn sets: OpenImageDenoise on the CPU (the same result on every machine,
# with or without a GPU), guided by albedo and normal passes, prefiltered.
OIDN_SETTINGS = (("denoiser", "OPENIMAGEDENOISE"), ("denoising_input_passes", "RGB_ALBEDO_NORMAL"),
                 ("denoising_prefilter", "ACCURATE"), ("denoising_use_gpu", False))


def apply_denoising(scene, mode):
    """Sets the scene's denoising for --denoise mode (off, oidn, auto, scene) and returns what
    the views get, for the manifest: {"mode", "denoised", and with denoising the denoiser, its
    input passes, prefilter and whether it runs on a GPU}."""
    if mode not in DENOISE_MODES:
        raise CaptureError("--denoise must be one of %s, not %r" % (", ".join(DENOISE_MODES), mode))
    c = scene.cycles
    if mode == "auto":  # oidn where this build has it, else off, saying so
        if not denoiser_available():
            print("cslf capture: --denoise auto: this Blender (%s) has no OpenImageDenoise: "
                  "the views are not denoised" % bpy.app.version_string)
            c.use_denoising = False
            return {"mode": mode, "denoised": False}
        mode_used = "oidn"
    else:
        mode_used = mode
    if mode_used == "oidn":
        if not denoiser_available():
            raise CaptureError("--denoise oidn: this Blender (%s) was built without "
                               "OpenImageDenoise; use an official build (--blender 4.5) or "
                               "--denoise off" % bpy.app.version_string)
        c.use_denoising = True
        for k, v in OIDN_SETTINGS:
            if hasattr(c, k):
                setattr(c, k, v)
    elif mode == "off":
        c.use_denoising = False
    elif c.use_denoising and not denoiser_available():
        print("cslf capture: warning: the scene asks for denoising but this Blender (%s) has no "
              "denoiser (built without OpenImageDenoise): rendering without denoising"
              % bpy.app.version_string)
        c.use_denoising = False
    record = {"mode": mode, "denoised": bool(c.use_denoising)}
    if c.use_denoising:
        for k, _ in OIDN_SETTINGS:
            if hasattr(c, k):
                record[k] = getattr(c, k)
    return record


def working_space():
    """The blend file's scene-linear working space: Blender 5.0 lets a file choose it
    (bpy.data.colorspace.working_space); before 5.0 it is always Linear Rec.709."""
    cs = getattr(bpy.data, "colorspace", None)
    return getattr(cs, "working_space", None) or "Linear Rec.709"


# The working spaces whose values are scene-linear Rec.709 (3.x calls it "Linear")
REC709_SPACES = ("Linear Rec.709", "Linear")


def check_working_space():
    space = working_space()
    if space not in REC709_SPACES:
        raise CaptureError("the blend file's colour working space is %s: cslf stores and shows "
                           "scene-linear Rec.709, so its views would come out in the wrong "
                           "colours; set File > Color Management > Working Space to Linear "
                           "Rec.709 (or convert the file) and capture again" % space)
    return space


# Every setting apply_render_settings and apply_denoising may change, by where it lives: what
# snapshot_render_settings saves so that a capture run from the artist's open file gives the
# scene back as it was (render size, samples, film, output format, denoiser, camera).
CHANGED_SETTINGS = (
    ("render", ("engine", "resolution_x", "resolution_y", "resolution_percentage",
                "pixel_aspect_x", "pixel_aspect_y", "use_border", "use_crop_to_border",
                "film_transparent", "use_persistent_data", "use_compositing", "use_sequencer",
                "use_multiview", "use_single_layer", "use_stamp")),
    ("cycles", ("device", "samples", "seed", "use_animated_seed", "use_denoising")
     + tuple(k for k, _ in OIDN_SETTINGS)),
    ("image_settings", ("media_type", "file_format", "color_depth", "exr_codec",
                        "use_exr_interleave", "color_management")),
    ("view_layer", ("use", "use_pass_combined", "use_pass_z")),
)


def _settings_owner(scene, where):
    return {"render": lambda: scene.render, "cycles": lambda: scene.cycles,
            "image_settings": lambda: scene.render.image_settings,
            "view_layer": lambda: bpy.context.view_layer}[where]()


def snapshot_render_settings(scene):
    """What restore_render_settings gives back: CHANGED_SETTINGS' values and the scene camera.
    (The order matters on the way back: the media type before the file format, in 5.0.)"""
    # without OpenImageDenoise Blender 3.4 holds a denoiser value its enum lacks (reading it
    # warns), and the capture leaves the denoiser choice alone
    skip = () if denoiser_available() else tuple(k for k, _ in OIDN_SETTINGS)
    values = [(where, k, getattr(_settings_owner(scene, where), k))
              for where, keys in CHANGED_SETTINGS for k in keys
              if k not in skip and hasattr(_settings_owner(scene, where), k)]
    return {"values": values, "camera": scene.camera}


def restore_render_settings(scene, snapshot):
    for where, k, v in snapshot["values"]:
        owner = _settings_owner(scene, where)
        if getattr(owner, k) != v:
            try:
                setattr(owner, k, v)
            except (AttributeError, TypeError, ValueError):
                pass  # read-only in this state (e.g. a format the media type hides)
    scene.camera = snapshot["camera"]


def apply_render_settings(scene, width, height, samples=None, denoise="off", seed=None):
    """Set every render setting the capture needs, before the first render of the session;
    returns the denoising record (apply_denoising).

    (Blender 3.4 with persistent data ignores some changes between renders, e.g. of
    cycles.samples, so nothing that matters is changed after the first render except the
    camera and the pixel aspect.)"""
    check_working_space()
    r = scene.render
    r.engine = "CYCLES"
    scene.cycles.device = "CPU"
    if samples is not None:
        scene.cycles.samples = int(samples)
    denoising = apply_denoising(scene, denoise)
    if seed is not None:
        scene.cycles.seed = int(seed)
        scene.cycles.use_animated_seed = False
    r.resolution_x = width
    r.resolution_y = height
    r.resolution_percentage = 100
    r.pixel_aspect_x = 1.0
    r.pixel_aspect_y = 1.0
    r.use_border = False
    r.use_crop_to_border = False
    r.film_transparent = True
    r.use_persistent_data = True
    r.use_compositing = False
    r.use_sequencer = False
    r.use_multiview = False
    r.use_single_layer = True
    r.use_stamp = False  # no burnt-in text; metadata is still written
    vl = bpy.context.view_layer
    vl.use = True
    vl.use_pass_combined = True
    vl.use_pass_z = True
    im = r.image_settings
    if hasattr(im, "media_type"):  # 5.0: file_format offers only the media type's formats
        im.media_type = "MULTI_LAYER_IMAGE"
    im.file_format = "OPEN_EXR_MULTILAYER"
    im.color_depth = "32"
    im.exr_codec = "ZIP"
    if hasattr(im, "use_exr_interleave"):
        # 5.0 writes one EXR part per pass by default, and then fails on non-square pixels
        # ("Conflicting attributes ... pixelAspectRatio"): one interleaved part, as before 5.0
        im.use_exr_interleave = True
    if hasattr(im, "color_management"):  # scene-linear EXRs, whatever the output overrides
        im.color_management = "FOLLOW_SCENE"
    return denoising
