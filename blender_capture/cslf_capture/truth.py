"""Ground-truth renders (Blender side): ordinary Cycles renders of camera views.

What `./cslf truth` and `capture_cli.py truth` run: per view an EXR (RGBA, ray depth from the
eye) and the PNG Blender shows, for cslf-compare and the bench.
"""

import json
import os
import sys
import time

import bpy

from . import blender_cameras, blender_scene, exr, exr_writer, manifest, render
from .depth import to_ray_depth, truth_factor_grid
from .errors import CaptureError
from .timing import parse_blender_time


def write_display_png(scene, path):
    """The render as Blender shows it, through the scene's view transform, look, exposure and
    gamma: an 8-bit RGB PNG written by Blender itself (docs/conventions.md, "View transforms")."""
    s = scene.render.image_settings
    # 5.0 lists formats under a media type: the multilayer EXR of the renders is not an IMAGE
    keys = (["media_type"] if hasattr(s, "media_type") else []) + ["file_format", "color_mode",
                                                                   "color_depth"]
    saved = [getattr(s, k) for k in keys]
    tmp = path[:-4] + ".tmp%d.png" % os.getpid()
    try:
        for k, v in zip(keys, (["IMAGE"] if keys[0] == "media_type" else []) + ["PNG", "RGB", "8"]):
            setattr(s, k, v)
        bpy.data.images["Render Result"].save_render(tmp, scene=scene)
    finally:
        for k, v in zip(keys, saved):
            setattr(s, k, v)
    os.replace(tmp, path)


def render_truth(scene, views_path, outdir, samples=None, denoise="off", seed=None, quiet=True,
                 log=None, aperture=0.0, focus_distance=None):
    """Ordinary Cycles renders of the camera views in views_path (docs/conventions.md); with
    aperture > 0, through Cycles' own depth of field: a lens of that radius (metres) focused
    at focus_distance along the view, as `cslf-render --aperture R --focus-distance D`."""
    if aperture > 0.0 and not (focus_distance and focus_distance > 0.0):
        raise CaptureError("--aperture needs --focus-distance")
    exr.need_oiio()
    log = log or (lambda s: (print(s), sys.stdout.flush()))
    with open(views_path) as f:
        views = json.load(f)["views"]
    if not views:
        raise CaptureError("%s has no views" % views_path)
    os.makedirs(outdir, exist_ok=True)
    w0, h0 = int(views[0]["width"]), int(views[0]["height"])
    denoising = blender_scene.apply_render_settings(scene, w0, h0, samples, denoise, seed)
    cam = blender_cameras.make_camera(scene, "cslf_truth_camera")
    tmp = os.path.join(outdir, ".blender_%d.exr" % os.getpid())
    out = []
    t_all = time.time()
    for k, view in enumerate(views):
        w, h = blender_cameras.set_truth_camera(scene, cam, view, aperture=aperture,
                                                focus_distance=focus_distance)
        if (w, h) != (scene.render.resolution_x, scene.render.resolution_y):
            scene.render.resolution_x, scene.render.resolution_y = w, h
        t0 = time.time()
        render.render_to_exr(scene, tmp, quiet)
        t1 = time.time()
        rgba, planar, meta = exr.read_render(tmp)
        depth = to_ray_depth(planar, truth_factor_grid(view))
        name = "view_%03d" % k
        attrs = dict(meta)
        attrs["cslf.depth"] = "ray distance from the eye"
        exr_writer.write_view(os.path.join(outdir, name + ".exr"), rgba, depth, "float", attrs)
        write_display_png(scene, os.path.join(outdir, name + ".png"))
        t2 = time.time()
        rec = {"index": k, "name": name, "exr": name + ".exr", "png": name + ".png",
               "view": view, "render_s": round(t1 - t0, 4), "total_s": round(t2 - t0, 4),
               "cycles_render_s": parse_blender_time(meta.get("cycles.ViewLayer.render_time")),
               "samples": meta.get("cycles.ViewLayer.samples")}
        out.append(rec)
        log("cslf truth: %d/%d %s  %.2f s" % (k + 1, len(views), name, t2 - t0))
    if os.path.exists(tmp):
        os.remove(tmp)
    path = bpy.data.filepath
    info = {"format": "cslf-truth", "version": 1,
            "views_file": os.path.abspath(views_path),
            "scene": {"file": os.path.basename(path) if path else None,
                      "sha256": manifest.sha256_file(path) if path else "unsaved"},
            "blender_version": bpy.app.version_string,
            "blender_build": render.blender_build(),
            "cycles": blender_scene.cycles_settings(scene),
            "denoising": denoising,
            "depth_of_field": ({"aperture_radius": aperture, "focus_distance": focus_distance}
                               if aperture > 0.0 else None),
            "channels": ["R", "G", "B", "A", "Z"],
            "png": "8-bit RGB through the scene's view transform, written by Blender",
            "colour_management": blender_scene.colour_settings(scene),
            "total_s": round(time.time() - t_all, 3), "views": out}
    manifest.write_atomic(os.path.join(outdir, "truth.json"), info)
    log("cslf truth: %d views in %.1f s -> %s" % (len(views), time.time() - t_all, outdir))
    return info
