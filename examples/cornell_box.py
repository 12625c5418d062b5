"""Build the Cornell box scene for cslf.

  blender -b --factory-startup --python examples/cornell_box.py -- OUT.blend

A 2 m room centred on the origin (x, y, z in [-1, 1]): white floor, ceiling and back wall
(+Y), red left wall (-X), green right wall (+X), no front wall (-Y): the room is open toward
-Y, as in the classic Cornell box, so cameras on the -Y side outside the capture box look in.
A square area light just under the ceiling (with a thin emissive panel that camera rays see) and
two white boxes, a tall one and a short one. Cycles, 64 samples, no denoising.
Walls are single planes (both sides render the same colour).
"""
import math
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # blender_compat
from blender_compat import (add_scene_camera, build_and_save, cycles_settings,  # noqa: E402
                            new_node_tree, node_input, uniform_world)


def material(name, color, emission=0.0):
    m = bpy.data.materials.new(name)
    p = new_node_tree(m).nodes["Principled BSDF"]
    p.inputs["Base Color"].default_value = (*color, 1.0)
    p.inputs["Roughness"].default_value = 1.0
    node_input(p, "Specular IOR Level", "Specular").default_value = 0.0
    if emission:
        node_input(p, "Emission Color", "Emission").default_value = (1.0, 1.0, 1.0, 1.0)
        p.inputs["Emission Strength"].default_value = emission
    return m


def quad(name, verts, mat):
    me = bpy.data.meshes.new(name)
    me.from_pydata(verts, [], [(0, 1, 2, 3)])
    me.materials.append(mat)
    ob = bpy.data.objects.new(name, me)
    bpy.context.scene.collection.objects.link(ob)
    return ob


def box(name, center, size, rot_z_deg, mat):
    bpy.ops.mesh.primitive_cube_add(size=1.0, location=center,
                                    rotation=(0.0, 0.0, math.radians(rot_z_deg)))
    ob = bpy.context.active_object
    ob.name = name
    ob.scale = size
    ob.data.materials.append(mat)
    return ob


def build():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    sc = bpy.context.scene
    white = material("white", (0.73, 0.73, 0.73))
    red = material("red", (0.63, 0.065, 0.05))
    green = material("green", (0.14, 0.45, 0.091))
    a = 1.0
    quad("floor", [(-a, -a, -a), (a, -a, -a), (a, a, -a), (-a, a, -a)], white)
    quad("ceiling", [(-a, -a, a), (-a, a, a), (a, a, a), (a, -a, a)], white)
    quad("back", [(-a, a, -a), (a, a, -a), (a, a, a), (-a, a, a)], white)
    quad("left_red", [(-a, -a, -a), (-a, a, -a), (-a, a, a), (-a, -a, a)], red)
    quad("right_green", [(a, -a, -a), (a, -a, a), (a, a, a), (a, a, -a)], green)
    box("tall_box", (-0.33, 0.28, -0.4), (0.6, 0.6, 1.2), 18.0, white)
    box("short_box", (0.33, -0.3, -0.7), (0.6, 0.6, 0.6), -17.0, white)
    # the light: an area light does the lighting; a dim panel shows it to camera rays only
    ld = bpy.data.lights.new("ceiling_light", "AREA")
    ld.shape = "SQUARE"
    ld.size = 0.5
    ld.energy = 25.0
    lo = bpy.data.objects.new("ceiling_light", ld)
    lo.location = (0.0, 0.0, a - 0.002)
    sc.collection.objects.link(lo)
    panel = quad("light_panel", [(-0.25, -0.25, a - 0.001), (-0.25, 0.25, a - 0.001),
                                 (0.25, 0.25, a - 0.001), (0.25, -0.25, a - 0.001)],
                 material("light_panel", (1.0, 1.0, 1.0), emission=15.0))
    for k in ("visible_diffuse", "visible_glossy", "visible_transmission",
              "visible_volume_scatter", "visible_shadow"):
        setattr(panel, k, False)
    uniform_world(sc, (0.0, 0.0, 0.0), 0.0)  # black: the room is lit by its panel only
    add_scene_camera(sc, (0.0, -3.9, 0.0), 90.0)
    cycles_settings(sc)


if __name__ == "__main__":
    build_and_save(build, "cornell_box.py")
