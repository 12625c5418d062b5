"""What the scene builders need to run on Blender 3.4 and on 4.x/5.x alike (feature tests,
not version strings, wherever Blender allows it). Imported by examples/*.py and
tests/capture/scenes.py, which put this folder on sys.path."""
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
