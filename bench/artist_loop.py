"""The artist's loop, timed: Blender with a window (under a virtual display), the add-on's
*Capture and Play* pressed once on a scene, and how long each step takes until the player
shows its first frame from the scene camera. Prints one line per step and a JSON summary.

  xvfb-run -a -s "-screen 0 1280x800x24" blender --factory-startup SCENE.blend \\
      --python bench/artist_loop.py -- OUTDIR [N W SAMPLES]

The player is started with `--frames 3 --screenshot OUTDIR/first_frame.png` (through
$CSLF_PLAY_ARGS) so that it exits after its first frames; the add-on finds the cslf programs
in this checkout's build/bin.
"""
import json
import os
import sys
import time

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "blender_capture"))
import cslf_capture  # noqa: E402

ARGS = sys.argv[sys.argv.index("--") + 1:]
OUT = os.path.abspath(ARGS[0])
N, W, SAMPLES = (int(a) for a in (ARGS[1:4] if len(ARGS) >= 4 else (4, 64, 16)))
SHOT = os.path.join(OUT, "first_frame.png")
os.environ["CSLF_PLAY_ARGS"] = "--frames 3 --no-overlay --screenshot " + SHOT
T0 = time.time()
STEPS = {}  # step -> seconds since the button was pressed, when it was first seen


def finish(code, msg):
    print(msg)
    print("ARTIST LOOP " + json.dumps({"N": N, "W": W, "samples": SAMPLES,
                                       "blender": bpy.app.version_string,
                                       "seconds": STEPS}))
    sys.stdout.flush()
    os._exit(code)


def press():
    win = bpy.context.window_manager.windows[0]
    area = next(a for a in win.screen.areas)
    with bpy.context.temp_override(window=win, area=area, screen=win.screen):
        r = bpy.ops.cslf.capture("INVOKE_DEFAULT", then_play=True)
    if r != {"RUNNING_MODAL"}:
        finish(1, "artist loop: Capture and Play returned %s" % r)
    global T0
    T0 = time.time()
    return None


def poll():
    status = bpy.context.scene.cslf_capture.status
    now = time.time() - T0
    # a step's own status may be replaced by the next one's within one timer tick
    for step, prefixes in (("capture", ("cslf capture: finished", "cslf: packing")),
                           ("pack", ("cslf: packed", "cslf: playing"))):
        if step not in STEPS and status.startswith(prefixes):
            STEPS[step] = round(now, 2)
            print("artist loop: %-8s done at %7.2f s: %s" % (step, now, status))
    if os.path.exists(SHOT) and "first_frame" not in STEPS:
        STEPS["first_frame"] = round(now, 2)
        finish(0, "artist loop: the player's first frame at %.2f s: %s" % (now, SHOT))
    if "error" in status or "failed" in status:
        finish(1, "artist loop: %s" % status)
    if now > 1800:
        finish(1, "artist loop: timeout, status %r" % status)
    return 0.1


cslf_capture.register()
st = bpy.context.scene.cslf_capture
st.output_dir = OUT
st.angular, st.spatial, st.samples = N, W, SAMPLES
bpy.app.timers.register(press, first_interval=1.0)
bpy.app.timers.register(poll, first_interval=1.2)
