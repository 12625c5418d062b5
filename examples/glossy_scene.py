"""Build a view-dependent scene for cslf: glossy and glass objects.

  blender -b --factory-startup --python examples/glossy_scene.py -- OUT.blend

A 3 m x 3 m checkered floor at z = 0, a mirror-like metal sphere, a rough gold sphere, a glass
sphere, a glossy red Suzanne (subdivided, so the capture box comes from the evaluated mesh) and
a two-tone backdrop quad. Lit by a sun, an area light and a grey world (the world is seen in
reflections; camera rays that miss everything give alpha 0). Cycles, 64 samples, no denoising.
"""
import math
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # blender_compat
from blender_compat import (add_scene_camera, build_and_save, cycles_settings,  # noqa: E402
                            new_node_tree, node_input, uniform_world)


def principled(name, color, metallic=0.0, roughness=0.5, transmission=0.0, ior=1.45,
               specular=0.5):
    m = bpy.data.materials.new(name)
    p = new_node_tree(m).nodes["Principled BSDF"]
    p.inputs["Base Color"].default_value = (*color, 1.0)
    p.inputs["Metallic"].default_value = metallic
    p.inputs["Roughness"].default_value = roughness
    node_input(p, "Transmission Weight", "Transmission").default_value = transmission
    p.inputs["IOR"].default_value = ior
    node_input(p, "Specular IOR Level", "Specular").default_value = specular
    return m


def checker_material():
    m = bpy.data.materials.new("checker")
    nt = new_node_tree(m)
    p = nt.nodes["Principled BSDF"]
    p.inputs["Roughness"].default_value = 0.35
    ch = nt.nodes.new("ShaderNodeTexChecker")
    ch.inputs["Scale"].default_value = 6.0
    ch.inputs["Color1"].default_value = (0.8, 0.8, 0.8, 1.0)
    ch.inputs["Color2"].default_value = (0.1, 0.1, 0.12, 1.0)
    nt.links.new(ch.outputs["Color"], p.inputs["Base Color"])
    return m


def build():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    sc = bpy.context.scene
    bpy.ops.mesh.primitive_plane_add(size=3.0, location=(0.0, 0.0, 0.0))
    floor = bpy.context.active_object
    floor.name = "floor"
    floor.data.materials.append(checker_material())

    bpy.ops.mesh.primitive_uv_sphere_add(radius=0.4, location=(-0.6, 0.2, 0.4),
                                         segments=48, ring_count=24)
    o = bpy.context.active_object
    o.name = "mirror_sphere"
    bpy.ops.object.shade_smooth()
    o.data.materials.append(principled("mirror", (0.9, 0.9, 0.92), metallic=1.0, roughness=0.03))

    bpy.ops.mesh.primitive_uv_sphere_add(radius=0.3, location=(0.65, 0.45, 0.3),
                                         segments=48, ring_count=24)
    o = bpy.context.active_object
    o.name = "gold_sphere"
    bpy.ops.object.shade_smooth()
    o.data.materials.append(principled("gold", (1.0, 0.71, 0.29), metallic=1.0, roughness=0.25))

    bpy.ops.mesh.primitive_uv_sphere_add(radius=0.32, location=(0.25, -0.55, 0.32),
                                         segments=48, ring_count=24)
    o = bpy.context.active_object
    o.name = "glass_sphere"
    bpy.ops.object.shade_smooth()
    o.data.materials.append(principled("glass", (1.0, 1.0, 1.0), roughness=0.0,
                                       transmission=1.0, ior=1.45))

    bpy.ops.mesh.primitive_monkey_add(size=0.6, location=(-0.45, -0.6, 0.3),
                                      rotation=(0.0, 0.0, math.radians(-30.0)))
    o = bpy.context.active_object
    o.name = "suzanne"
    md = o.modifiers.new("subsurf", "SUBSURF")
    md.levels = 1
    md.render_levels = 2
    bpy.ops.object.shade_smooth()
    o.data.materials.append(principled("red_glossy", (0.6, 0.05, 0.04), roughness=0.15,
                                       specular=0.8))

    me = bpy.data.meshes.new("backdrop")
    me.from_pydata([(-1.5, 1.5, 0.0), (1.5, 1.5, 0.0), (1.5, 1.5, 1.6), (-1.5, 1.5, 1.6)], [],
                   [(0, 1, 2, 3)])
    me.materials.append(principled("backdrop", (0.2, 0.35, 0.6), roughness=0.6))
    bd = bpy.data.objects.new("backdrop", me)
    sc.collection.objects.link(bd)

    sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", "SUN"))
    sun.data.energy = 3.0
    sun.data.angle = math.radians(3.0)
    sun.rotation_euler = (math.radians(40.0), math.radians(10.0), math.radians(30.0))
    sc.collection.objects.link(sun)
    area = bpy.data.objects.new("softbox", bpy.data.lights.new("softbox", "AREA"))
    area.data.size = 1.0
    area.data.energy = 150.0
    area.location = (-1.2, -1.6, 2.2)
    area.rotation_euler = (math.radians(45.0), 0.0, math.radians(-35.0))
    sc.collection.objects.link(area)

    uniform_world(sc, (0.5, 0.55, 0.6), 0.6)

    add_scene_camera(sc, (0.0, -4.0, 1.2), 77.0)

    cycles_settings(sc, max_bounces=12, transmission_bounces=12, glossy_bounces=8)


if __name__ == "__main__":
    build_and_save(build, "glossy_scene.py")
