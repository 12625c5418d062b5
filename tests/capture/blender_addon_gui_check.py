"""With a window (run under xvfb-run): the add-on's modal operator renders view after view
from timer events (the environment map first), with the progress bar and status text, and
finishes; then once more with a Budget: the pilot's views, then the capture's (on the
elongated marker_long scene with a tight box the pilot has 140 views; with a window a view
takes about 0.09 s, most of it redrawing and Cycles' sync).

  xvfb-run -a blender --factory-startup SCENE.blend --python blender_addon_gui_check.py -- OUTDIR
Prints 'ADDON GUI CHECK OK' and exits 0, or exits 1.
"""
import json
import os
import sys
import time

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "blender_capture"))
import cslf_capture  # noqa: E402

OUT = sys.argv[sys.argv.index("--") + 1]
T0 = time.time()
STATE = {"started": False, "seen_running": False, "budget": False, "seen_pilot": False}


def quit(code, msg):
    print(msg)
    sys.stdout.flush()
    os._exit(code)


def start():
    win = bpy.context.window_manager.windows[0]
    area = next(a for a in win.screen.areas)
    with bpy.context.temp_override(window=win, area=area, screen=win.screen):
        r = bpy.ops.cslf.capture("INVOKE_DEFAULT")
    if r != {"RUNNING_MODAL"}:
        quit(1, "ADDON GUI CHECK FAILED: invoke returned %s" % r)
    STATE["started"] = True
    return None


def poll():
    st = bpy.context.scene.cslf_capture
    if "views/s" in st.status:
        STATE["seen_running"] = True
    if st.status.startswith("cslf capture: pilot: ") and "views/s" in st.status:
        STATE["seen_pilot"] = True
    if STATE["budget"]:
        if st.status.startswith("cslf capture: finished"):
            with open(os.path.join(OUT + "_budget", "manifest.json")) as f:
                man = json.load(f)
            if not (man["complete"] and man["budget"]["bytes"] == 8192 and STATE["seen_pilot"]):
                quit(1, "ADDON GUI CHECK FAILED: budget capture: complete=%s budget=%r "
                     "seen_pilot=%s" % (man["complete"], man.get("budget"), STATE["seen_pilot"]))
            quit(0, "ADDON GUI CHECK OK: %s" % st.status)
        if time.time() - T0 > 150:
            quit(1, "ADDON GUI CHECK FAILED: timeout (budget), status %r" % st.status)
        return 0.05
    man_path = os.path.join(OUT, "manifest.json")
    if st.status.startswith("cslf capture: finished"):
        with open(man_path) as f:
            man = json.load(f)
        if not (man["complete"] and STATE["seen_running"]):
            quit(1, "ADDON GUI CHECK FAILED: complete=%s seen_running=%s"
                 % (man["complete"], STATE["seen_running"]))
        if not (man["environment"] and os.path.exists(os.path.join(OUT, "environment.exr"))):
            quit(1, "ADDON GUI CHECK FAILED: no environment map (%r)" % man["environment"])
        print("first capture: %s" % st.status)
        # again with a budget: a pilot, then the capture it plans
        STATE["budget"] = True
        st.status = ""
        st.output_dir = OUT + "_budget"
        st.environment = "never"
        st.budget = "8KiB"
        st.box_mode = "tight"  # the elongated scene's tight box: a pilot of 140 views
        bpy.app.timers.register(start, first_interval=0.2)
        return 0.05
    if time.time() - T0 > 90:
        quit(1, "ADDON GUI CHECK FAILED: timeout, status %r" % st.status)
    return 0.05


cslf_capture.register()
st = bpy.context.scene.cslf_capture
st.output_dir = OUT
st.angular = 1
st.spatial = 8
st.samples = 2
st.environment = "always"  # rendered by the first timer step, before the views
st.environment_size = 8
bpy.app.timers.register(start, first_interval=1.0)
bpy.app.timers.register(poll, first_interval=1.5)
