"""Inside Blender: enable the add-on the way Blender does (addon_utils, from a user scripts
folder that holds cslf_capture), run its operator headless, check the capture, disable it.

  BLENDER_USER_SCRIPTS=DIR blender -b --factory-startup SCENE.blend --python blender_addon_check.py -- OUTDIR
"""
import json
import os
import sys

import addon_utils
import bpy


def main():
    out = sys.argv[sys.argv.index("--") + 1]
    mod = addon_utils.enable("cslf_capture", default_set=True, handle_error=None)
    assert mod is not None, "add-on did not enable"
    assert mod.bl_info["blender"] <= bpy.app.version
    assert hasattr(bpy.types, "CSLF_PT_capture"), "panel missing"
    assert bpy.types.CSLF_PT_capture.bl_context == "render"
    st = bpy.context.scene.cslf_capture
    st.output_dir = out
    st.angular = 1
    st.spatial = 8
    st.samples = 2
    r = bpy.ops.cslf.capture()
    assert r == {"FINISHED"}, r
    with open(os.path.join(out, "manifest.json")) as f:
        man = json.load(f)
    assert man["complete"] and len(man["views"]) == 30, man["complete"]
    assert st.status.startswith("cslf capture: 30/30"), st.status
    addon_utils.disable("cslf_capture", default_set=True)
    assert not hasattr(bpy.types.Scene, "cslf_capture")
    print("ADDON CHECK OK")


try:
    main()
except Exception:
    import traceback
    traceback.print_exc()
    sys.exit(1)
sys.exit(0)
