"""Blender's own display values, to hold cslf's view transforms to: run inside a Blender build
(blender -b --factory-startup --python tests/capture/blender_display_check.py -- OUT.json), it
takes a fixed list of scene-linear colours through the scene's colour management the way a
render is saved (Image.save_render to a 16-bit PNG, no dither) for each view, look, exposure
and gamma below, reads the PNG back and writes the values with the build and its config's
SHA-256. tests/core/fixtures/blender_5.0_display.json is its output from Blender 5.0.1, whose
config Debian's OpenColorIO 2.1 reads only down-converted (lib/src/ocio_newer_config.h)."""
import hashlib
import json
import os
import sys

import bpy

COLOURS = [(v, v, v) for v in (0.0, 0.001, 0.01, 0.05, 0.18, 0.5, 1.0, 2.0, 4.0, 16.0, 40.0)] + [
    (4.0, 1.0, 0.2), (0.5, 0.05, 0.01), (0.02, 0.3, 2.0), (1.2, 1.2, 0.9), (30.0, 12.0, 3.0),
    (0.8, 0.0, 0.0), (0.0, 0.6, 0.0), (0.0, 0.0, 0.9), (0.003, 0.02, 0.004)]
SETTINGS = [("AgX", "None", 0.0, 1.0), ("AgX", "AgX - Punchy", 1.5, 1.2),
            ("Filmic", "None", 0.0, 1.0), ("Standard", "None", 0.0, 1.0),
            ("False Color", "None", 0.0, 1.0),
            ("Khronos PBR Neutral", "None", -1.0, 1.0)]


def shown(scene, path):
    image = bpy.data.images.new("colours", len(COLOURS), 1, float_buffer=True)
    image.pixels.foreach_set([x for c in COLOURS for x in (*c, 1.0)])
    image.save_render(path, scene=scene)
    back = bpy.data.images.load(path)
    back.colorspace_settings.name = "Non-Color"  # the PNG's values as they are
    px = list(back.pixels)
    return [[round(px[4 * k + c], 6) for c in range(3)] for k in range(len(COLOURS))]


def main():
    out = sys.argv[sys.argv.index("--") + 1]
    scene = bpy.context.scene
    scene.display_settings.display_device = "sRGB"
    scene.render.dither_intensity = 0.0
    s = scene.render.image_settings
    s.file_format, s.color_depth, s.color_mode = "PNG", "16", "RGB"
    config = os.path.join(bpy.utils.system_resource("DATAFILES"), "colormanagement", "config.ocio")
    with open(config, "rb") as f:
        sha = hashlib.sha256(f.read()).hexdigest()
    cases = []
    for view, look, exposure, gamma in SETTINGS:
        v = scene.view_settings
        v.view_transform, v.look, v.exposure, v.gamma = view, look, exposure, gamma
        cases.append({"view": view, "look": look, "exposure": exposure, "gamma": gamma,
                      "shown": shown(scene, out + ".png")})
    os.remove(out + ".png")
    doc = {"blender": bpy.app.version_string, "config_sha256": sha, "colours": COLOURS,
           "cases": cases}
    with open(out, "w") as f:  # one line per case
        f.write(json.dumps(doc).replace(', {"view"', ',\n {"view"') + "\n")


main()
