"""cslf capture: render the views of a cube surface light field with Cycles.

A Blender add-on (Render properties > cslf Capture) and a library used by
blender_capture/capture_cli.py. Its bpy-free part (settings, limits, geometry, manifest, EXRs,
...) and its Blender part (scene, cameras, capture session, truth, add-on) are listed in
blender_capture/README.md.
"""

bl_info = {
    "name": "cslf Cube Surface Light Field Capture",
    "author": "cslf",
    "version": (1, 0, 0),
    "blender": (3, 4, 0),
    "location": "Properties > Render > cslf Capture",
    "description": "Render the cube-surface views of a light field with Cycles",
    "category": "Render",
}


def register():
    from . import addon
    addon.register()


def unregister():
    from . import addon
    addon.unregister()
