"""Build small test scenes: blender -b --factory-startup --python scenes.py -- KIND OUT.blend

KIND:
  marker        corners (-1,-1,-1), (1,1,1) (tiny black cubes) + emissive sphere at MARKER
  marker_tight  corners (-1,-.5,-.25), (1,.5,.25) + emissive sphere at MARKER_TIGHT
  marker_long   corners (-1,-.25,-.5), (1,.25,.5) + emissive sphere at MARKER_LONG (its tight
                box's proportional grids at N = 4: +X/-X 1 x 2, +Y/-Y 4 x 2, +Z/-Z 4 x 1)
  marker_ground marker on a ground plane GROUND_SIZE m wide at z = GROUND_Z (below the
                marker's box), with the empty BOX_EMPTY around the marker's corners (cube
                display, size 1): a box fitted to everything is the ground's
  marker_edge   corners (-1,-1,-1), (1,1,1) + emissive square at MARKER_EDGE facing -Z
  marker_dirworld  marker, lit by a world whose colour is its ray direction d: 0.5 d + 0.5
                (direction_world; not one uniform colour, so capture renders environment.exr)
  marker_hdri   marker, the world an Environment Texture of the HDRI_W x HDRI_H image
                hdri_pixels() (packed, Closest), pixel filter width 0.01 px
  lit           corners (-1,-1,-1), (1,1,1) + a grey floor at z = -0.9 lit only through a grey
                ceiling at z = 0.95 (invisible to camera rays) by an area light facing it:
                noise that a denoiser removes
  gradient      corners (-1,-1,-1), (1,1,1) + a sphere of radius GRADIENT_RADIUS at GRADIENT
                whose emission is its Generated texture coordinate (colour = position in its
                bounds): every pixel's colour says where its ray hit (no lights, no noise
                but the pixel filter's)
  empty         only a camera, a light and an object hidden from camera rays
"""
import os
import sys

try:
    import bpy
except ImportError:  # imported by the tests for the constants only
    bpy = None
else:
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                    "examples"))
    from blender_compat import linear_colorspace_name, new_node_tree  # noqa: E402

MARKER = (0.3, -0.2, 0.1)
MARKER_TIGHT = (0.4, 0.15, -0.05)
MARKER_EDGE = (0.3, -0.2, 0.995)
MARKER_LONG = (-0.85, -0.1, -0.15)  # crosses no sample point's axis planes (N = 4)
HDRI_W, HDRI_H = 64, 32  # the marker_hdri scene's world image
RADIUS = 0.08        # marker: big enough for 4 samples to find it from the opposite face
RADIUS_TIGHT = 0.04
RADIUS_LONG = 0.05
GRADIENT = (0.1, -0.05, 0.05)
GRADIENT_RADIUS = 0.75
GROUND_SIZE, GROUND_Z = 100.0, -1.5
BOX_EMPTY = "Subject box"
# the side of a square marker parallel to the +Z face, 0.025 below it: seen without
# perspective distortion by the near-edge views toward +Z
QUAD_EDGE = 0.2


def clear():
    for o in list(bpy.data.objects):
        bpy.data.objects.remove(o)
    w = bpy.data.worlds.get("World") or bpy.data.worlds.new("World")
    bpy.context.scene.world = w
    bg = new_node_tree(w).nodes.get("Background")
    bg.inputs[0].default_value = (0, 0, 0, 1)
    bg.inputs[1].default_value = 0.0


def direction_world():
    """The world's colour is a known function of the ray direction d (unit, world
    coordinates): RGB = 0.5 d + 0.5 at strength 1. In a world shader the Texture Coordinate
    node's Generated output is the ray direction."""
    w = bpy.context.scene.world
    nt = w.node_tree
    bg = nt.nodes.get("Background")
    tc = nt.nodes.new("ShaderNodeTexCoord")
    vm = nt.nodes.new("ShaderNodeVectorMath")
    vm.operation = "MULTIPLY_ADD"
    vm.inputs[1].default_value = (0.5, 0.5, 0.5)
    vm.inputs[2].default_value = (0.5, 0.5, 0.5)
    nt.links.new(tc.outputs["Generated"], vm.inputs[0])
    nt.links.new(vm.outputs["Vector"], bg.inputs["Color"])
    bg.inputs["Strength"].default_value = 1.0


def hdri_pixels(w=HDRI_W, h=HDRI_H):
    """An h x w x 3 float image (row 0 the top row) in which neighbouring pixels differ: a
    flip, shift or transposition of it shows."""
    import numpy as np
    r, x = np.mgrid[0:h, 0:w]
    return np.stack([((7 * x + 3 * r) % 11) / 10.0, ((5 * x + 11 * r) % 13) / 12.0,
                     ((x * x + 2 * r + 1) % 7) / 6.0], axis=-1).astype(np.float32)


def hdri_world(path):
    """The world: an Environment Texture of hdri_pixels(), written to path (OpenImageIO) and
    packed into the .blend."""
    import OpenImageIO as oiio
    img = hdri_pixels()
    out = oiio.ImageOutput.create(path)
    out.open(path, oiio.ImageSpec(HDRI_W, HDRI_H, 3, oiio.FLOAT))
    out.write_image(img)
    out.close()
    ima = bpy.data.images.load(path)
    ima.colorspace_settings.name = linear_colorspace_name(ima.colorspace_settings)
    ima.pack()
    nt = bpy.context.scene.world.node_tree
    tex = nt.nodes.new("ShaderNodeTexEnvironment")
    tex.image = ima
    tex.interpolation = "Closest"
    nt.links.new(tex.outputs["Color"], nt.nodes["Background"].inputs["Color"])
    nt.nodes["Background"].inputs["Strength"].default_value = 1.0


def material(name, emission=None, color=(0, 0, 0, 1)):
    m = bpy.data.materials.new(name)
    nt = new_node_tree(m)
    for n in list(nt.nodes):
        nt.nodes.remove(n)
    out = nt.nodes.new("ShaderNodeOutputMaterial")
    if emission is not None:
        sh = nt.nodes.new("ShaderNodeEmission")
        sh.inputs[0].default_value = (1, 1, 1, 1)
        sh.inputs[1].default_value = emission
    else:
        sh = nt.nodes.new("ShaderNodeBsdfDiffuse")
        sh.inputs[0].default_value = color
    nt.links.new(sh.outputs[0], out.inputs[0])
    return m


def gradient_scene():
    """Corners at +-1 and a sphere lit by nothing, emitting its own position as colour."""
    clear()
    black = material("black")
    corner((-1, -1, -1), black)
    corner((1, 1, 1), black)
    bpy.ops.mesh.primitive_uv_sphere_add(radius=GRADIENT_RADIUS, location=GRADIENT,
                                         segments=48, ring_count=24)
    s = bpy.context.active_object
    s.name = "gradient"
    m = bpy.data.materials.new("gradient")
    m.use_nodes = True
    nt = m.node_tree
    for n in list(nt.nodes):
        nt.nodes.remove(n)
    out = nt.nodes.new("ShaderNodeOutputMaterial")
    tc = nt.nodes.new("ShaderNodeTexCoord")
    em = nt.nodes.new("ShaderNodeEmission")
    em.inputs[1].default_value = 1.0
    nt.links.new(tc.outputs["Generated"], em.inputs[0])
    nt.links.new(em.outputs[0], out.inputs[0])
    s.data.materials.append(m)


def corner(p, mat):
    bpy.ops.mesh.primitive_cube_add(size=0.02, location=p)
    o = bpy.context.active_object
    # move the cube so that its outer corner is exactly p
    o.location = tuple(c - 0.01 if c > 0 else c + 0.01 for c in p)
    o.data.materials.append(mat)


def marker_scene(lo, hi, pos, radius):
    clear()
    black = material("black")
    corner(lo, black)
    corner(hi, black)
    bpy.ops.mesh.primitive_uv_sphere_add(radius=radius, location=pos, segments=16, ring_count=8)
    s = bpy.context.active_object
    s.name = "marker"
    s.data.materials.append(material("emit", emission=20.0))


def quad_marker_scene(lo, hi, pos, side):
    clear()
    black = material("black")
    corner(lo, black)
    corner(hi, black)
    bpy.ops.mesh.primitive_plane_add(size=side, location=pos, rotation=(3.141592653589793, 0, 0))
    q = bpy.context.active_object
    q.name = "marker"
    q.data.materials.append(material("emit", emission=20.0))


def lit_scene():
    """Lit only by what a white ceiling reflects of an area light facing it: all indirect,
    so a few samples leave the floor noisy."""
    clear()
    black = material("black")
    corner((-1, -1, -1), black)
    corner((1, 1, 1), black)
    grey = material("grey", color=(0.5, 0.5, 0.5, 1))
    for z in (-0.9, 0.95):
        bpy.ops.mesh.primitive_plane_add(size=1.8, location=(0, 0, z))
        bpy.context.active_object.data.materials.append(grey)
    bpy.context.active_object.visible_camera = False  # the views from +Z see the floor
    bpy.ops.object.light_add(type="AREA", location=(0.3, 0.2, 0.0),
                             rotation=(3.141592653589793, 0, 0))
    light = bpy.context.active_object.data
    light.size = 0.2
    light.energy = 200.0


def main():
    argv = sys.argv[sys.argv.index("--") + 1:]
    kind, out = argv[0], argv[1]
    if kind == "marker":
        marker_scene((-1, -1, -1), (1, 1, 1), MARKER, RADIUS)
    elif kind == "marker_tight":
        marker_scene((-1, -0.5, -0.25), (1, 0.5, 0.25), MARKER_TIGHT, RADIUS_TIGHT)
    elif kind == "marker_long":
        marker_scene((-1, -0.25, -0.5), (1, 0.25, 0.5), MARKER_LONG, RADIUS_LONG)
    elif kind == "marker_ground":
        marker_scene((-1, -1, -1), (1, 1, 1), MARKER, RADIUS)
        bpy.ops.mesh.primitive_plane_add(size=GROUND_SIZE, location=(0, 0, GROUND_Z))
        ground = bpy.context.active_object
        ground.name = "ground"
        ground.data.materials.append(material("black"))  # dark: the marker stays the light
        bpy.ops.object.empty_add(type="CUBE", location=(0, 0, 0))
        bpy.context.active_object.name = BOX_EMPTY
        bpy.context.active_object.empty_display_size = 1.0
        bpy.ops.object.light_add(type="POINT", location=(0, 0, 3))  # a light: no extent
        bpy.context.active_object.name = "Light"
        bpy.context.active_object.data.energy = 0.0
    elif kind == "marker_dirworld":
        marker_scene((-1, -1, -1), (1, 1, 1), MARKER, RADIUS)
        direction_world()
    elif kind == "marker_hdri":
        marker_scene((-1, -1, -1), (1, 1, 1), MARKER, RADIUS)
        hdri_world(out[:-len(".blend")] + "_hdri.exr")
        bpy.context.scene.cycles.filter_width = 0.01
    elif kind == "marker_edge":
        quad_marker_scene((-1, -1, -1), (1, 1, 1), MARKER_EDGE, QUAD_EDGE)
    elif kind == "lit":
        lit_scene()
    elif kind == "gradient":
        gradient_scene()
    elif kind == "empty":
        clear()
        bpy.ops.object.light_add(type="AREA", location=(0, 0, 2))
        bpy.ops.object.camera_add(location=(0, -3, 0))
        bpy.ops.mesh.primitive_cube_add(size=1)
        bpy.context.active_object.visible_camera = False
        bpy.ops.mesh.primitive_cube_add(size=1, location=(3, 0, 0))
        bpy.context.active_object.hide_render = True
    else:
        raise SystemExit("unknown kind " + kind)
    sc = bpy.context.scene
    sc.render.engine = "CYCLES"
    sc.cycles.samples = 128  # the tests override this with --samples
    sc.cycles.use_denoising = False
    bpy.ops.wm.save_as_mainfile(filepath=out)


if __name__ == "__main__":
    try:
        main()
    except Exception as e:
        print("scenes.py error:", e, file=sys.stderr)
        sys.exit(1)
