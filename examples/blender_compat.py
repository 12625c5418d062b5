"""What the scene builders share: running on Blender 3.4 and on 4.x/5.x alike (feature tests,
not version strings, wherever Blender allows it), their world, camera and render settings, and
their command line. Imported by examples/*.py and tests/capture/scenes.py, which put this
folder on sys.path."""
import math
import sys

import bpy


def node_input(node, *names):
    """The first of a node's input sockets named in names: Blender 4.0 renamed several of the
    Principled BSDF's ("Specular" -> "Specular IOR Level", "Emission" -> "Emission Color",
    "Transmission" -> "Transmission Weight"), so give the new name first, then the old."""
    for name in names:
        if name in node.inputs:
            return node.inputs[name]
    raise KeyError("node %r has none of the inputs %s" % (node.name, ", ".join(names)))


def new_node_tree(idblock):
    """Gives a new material or world its default node tree. Blender 5.0 always shades by nodes
    and deprecates use_nodes (setting it only warns); before 5.0 it must be switched on."""
    if bpy.app.version < (5, 0, 0):
        idblock.use_nodes = True
    return idblock.node_tree


def linear_colorspace_name(colorspace_settings):
    """Scene-linear Rec.709 as this Blender's colour configuration names it: "Linear Rec.709"
    since 4.0, "Linear" before."""
    items = colorspace_settings.bl_rna.properties["name"].enum_items.keys()
    for name in ("Linear Rec.709", "Linear"):
        if name in items:
            return name
    raise KeyError("no scene-linear Rec.709 colour space among %s" % ", ".join(items))


def build_and_save(build, script):
    """The builders' command line, `blender -b --factory-startup --python SCRIPT -- OUT.blend`:
    build() the scene, save it as OUT.blend; any error is one line and exit status 1."""
    try:
        argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
        if len(argv) != 1:
            raise SystemExit("usage: blender -b --factory-startup --python %s -- OUT.blend"
                             % script)
        build()
        bpy.ops.wm.save_as_mainfile(filepath=argv[0])
    except SystemExit:
        raise
    except Exception as e:  # noqa: BLE001 - a builder's error is a message, not a traceback
        print("%s: error: %s" % (script, e), file=sys.stderr)
        sys.exit(1)


def uniform_world(scene, rgb, strength):
    """A world of one colour (the capture stores it as the file's background)."""
    world = bpy.data.worlds.new("World")
    bg = new_node_tree(world).nodes["Background"]
    bg.inputs[0].default_value = (*rgb, 1.0)
    bg.inputs[1].default_value = strength
    scene.world = world


def add_scene_camera(scene, location, pitch_deg, fov_deg=40.0):
    """The scene's camera at location, looking along +Y tilted pitch_deg from straight down
    (90: level), vertical field of view fov_deg: where the player starts."""
    data = bpy.data.cameras.new("Camera")
    cam = bpy.data.objects.new("Camera", data)
    cam.location = location
    cam.rotation_euler = (math.radians(pitch_deg), 0.0, 0.0)
    data.sensor_fit = "VERTICAL"
    data.angle_y = math.radians(fov_deg)
    scene.collection.objects.link(cam)
    scene.camera = cam


def cycles_settings(scene, samples=64, **bounces):
    """Cycles on the CPU, samples per pixel, no denoising, seed 0, 256 x 256, the Standard view
    transform; bounces: e.g. max_bounces=12 (cycles settings by name)."""
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.use_denoising = False
    scene.cycles.seed = 0
    for k, v in bounces.items():
        setattr(scene.cycles, k, v)
    scene.render.resolution_x = 256
    scene.render.resolution_y = 256
    scene.view_settings.view_transform = "Standard"
