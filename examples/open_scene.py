"""Build an open scene for cslf: objects against open background.

  blender -b --factory-startup --python examples/open_scene.py -- OUT.blend

The bundled Cornell box is a closed room and the glossy scene stands before a backdrop, so
neither has objects seen against nothing. Here a checkered table top (3 m x 1.6 m, 4 cm thick,
its top at z = 0) floats with nothing around it: a mirror sphere, a glass cube and a red
cylinder on it, lit by an area light, the world a plain dark colour (camera rays that miss
everything give alpha 0). The capture box, fitted to the objects, is mostly empty: what the
light field draws there is a phantom (bench: `--plan budget`). Cycles, 64 samples, no
denoising, few bounces (quick to capture).

Works on Blender 3.4, 4.x and 5.0 (examples/blender_compat.py).
"""
import math
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # blender_compat
from blender_compat import (add_scene_camera, build_and_save, cycles_settings,  # noqa: E402
                            new_node_tree, node_input, uniform_world)


def principled(name, color, metallic=0.0, roughness=0.5, transmission=0.0, ior=1.45, specular=0.5):
    m = bpy.data.materials.new(name)
    p = new_node_tree(m).nodes["Principled BSDF"]
    node_input(p, "Base Color").default_value = (*color, 1.0)
    node_input(p, "Metallic").default_value = metallic
    node_input(p, "Roughness").default_value = roughness
    node_input(p, "Transmission Weight", "Transmission").default_value = transmission
    node_input(p, "IOR").default_value = ior
    node_input(p, "Specular IOR Level", "Specular").default_value = specular
    return m


def checker_material():
    m = bpy.data.materials.new("table_checker")
    nt = new_node_tree(m)
    p = nt.nodes["Principled BSDF"]
    node_input(p, "Roughness").default_value = 0.5
    node_input(p, "Specular IOR Level", "Specular").default_value = 0.3
    tc = nt.nodes.new("ShaderNodeTexCoord")
    ch = nt.nodes.new("ShaderNodeTexChecker")
    ch.inputs["Scale"].default_value = 1.0
    ch.inputs["Color1"].default_value = (0.75, 0.72, 0.65, 1.0)
    ch.inputs["Color2"].default_value = (0.12, 0.12, 0.14, 1.0)
    # Object coordinates: 0.4 m squares whatever the mesh's UVs (a checker of scale 1 has
    # squares of 1 unit; the mapping scales the coordinates by 2.5).
    mp = nt.nodes.new("ShaderNodeMapping")
    mp.inputs["Scale"].default_value = (2.5, 2.5, 2.5)
    nt.links.new(tc.outputs["Object"], mp.inputs["Vector"])
    nt.links.new(mp.outputs["Vector"], ch.inputs["Vector"])
    nt.links.new(ch.outputs["Color"], node_input(p, "Base Color"))
    return m


def build():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    sc = bpy.context.scene

    bpy.ops.mesh.primitive_cube_add(size=1.0, location=(0.0, 0.0, -0.02))
    table = bpy.context.active_object
    table.name = "table_top"
    table.scale = (3.0, 1.6, 0.04)
    bpy.ops.object.transform_apply(location=False, rotation=False, scale=True)
    table.data.materials.append(checker_material())

    bpy.ops.mesh.primitive_uv_sphere_add(radius=0.3, location=(-0.75, 0.15, 0.3), segments=48,
                                         ring_count=24)
    o = bpy.context.active_object
    o.name = "mirror_sphere"
    bpy.ops.object.shade_smooth()
    o.data.materials.append(principled("mirror", (0.9, 0.9, 0.92), metallic=1.0, roughness=0.03))

    bpy.ops.mesh.primitive_cube_add(size=0.4, location=(0.1, -0.25, 0.2),
                                    rotation=(0.0, 0.0, math.radians(25.0)))
    o = bpy.context.active_object
    o.name = "glass_cube"
    o.data.materials.append(principled("glass", (1.0, 1.0, 1.0), roughness=0.0, transmission=1.0,
                                       ior=1.45))

    bpy.ops.mesh.primitive_cylinder_add(radius=0.18, depth=0.6, location=(0.85, 0.3, 0.3),
                                        vertices=48)
    o = bpy.context.active_object
    o.name = "red_cylinder"
    o.data.materials.append(principled("red", (0.7, 0.06, 0.04), roughness=0.35))

    area = bpy.data.objects.new("area", bpy.data.lights.new("area", "AREA"))
    area.data.size = 1.5
    area.data.energy = 80.0
    area.location = (-0.6, -1.0, 2.4)
    area.rotation_euler = (math.radians(25.0), 0.0, math.radians(-30.0))
    sc.collection.objects.link(area)

    uniform_world(sc, (0.05, 0.05, 0.06), 1.0)

    add_scene_camera(sc, (0.0, -4.6, 1.6), 74.0)

    cycles_settings(sc, max_bounces=6, diffuse_bounces=2, glossy_bounces=4,
                    transmission_bounces=6, transparent_max_bounces=4)


if __name__ == "__main__":
    build_and_save(build, "open_scene.py")
