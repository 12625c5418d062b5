"""Blender's own display of a scene-linear EXR: run inside a Blender build with a scene
(blender -b --factory-startup SCENE.blend --python tests/capture/blender_view_of_exr.py --
IN.exr OUT.png), it takes IN's RGB through the scene's colour management the way a render is
saved (Image.save_render to a 16-bit PNG, no dither; as blender_display_check.py does), so
that a test can hold cslf's display of a light field to what Blender shows of the same light."""
import sys

import bpy
import OpenImageIO as oiio


def main():
    src, out = sys.argv[sys.argv.index("--") + 1:][:2]
    inp = oiio.ImageInput.open(src)
    assert inp is not None, oiio.geterror()
    w, h = inp.spec().width, inp.spec().height
    px = inp.read_image(oiio.FLOAT)
    inp.close()
    scene = bpy.context.scene
    scene.render.dither_intensity = 0.0
    s = scene.render.image_settings
    s.file_format, s.color_depth, s.color_mode = "PNG", "16", "RGB"
    image = bpy.data.images.new("linear", w, h, float_buffer=True)
    # Blender's rows go bottom up, the EXR's top down
    rows = [[float(px[y][x][c]) if c < 3 else 1.0 for x in range(w) for c in range(4)]
            for y in range(h - 1, -1, -1)]
    image.pixels.foreach_set([v for row in rows for v in row])
    image.save_render(out, scene=scene)


main()
