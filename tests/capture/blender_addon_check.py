"""Inside Blender: enable the add-on the way Blender does (addon_utils: from a user scripts
folder that holds cslf_capture, or as the installed extension), run its operator headless,
check the capture, disable it.

  BLENDER_USER_SCRIPTS=DIR blender -b --factory-startup SCENE.blend \
      --python blender_addon_check.py -- OUTDIR
  BLENDER_USER_EXTENSIONS=DIR blender ... -- OUTDIR bl_ext.user_default.cslf_capture
"""
import importlib
import json
import os
import sys
import time

import addon_utils
import bpy


class StubLayout:
    def __init__(self, root=None):
        self.root = root or self
        if root is None:
            self.props, self.labels = [], []

    def prop(self, data, name, **kw):
        self.root.props.append(name)

    def label(self, text="", **kw):
        self.root.labels.append(text)

    def column(self, **kw):
        return StubLayout(self.root)

    row = column

    def operator(self, *a, **kw):
        return type("OperatorProperties", (), {})()  # the panel may set its properties


def check_pack_and_play(st, out):
    """Pack with the panel's codec and depth, then Play from the scene camera (the player
    writes $CSLF_PLAY_ARGS' screenshot when the test gives a display), then Capture and Play."""
    st.output_dir = out
    st.codec, st.pack_depth = "rgba8", "full"
    r = bpy.ops.cslf.pack()
    assert r == {"FINISHED"}, r
    packed = os.path.join(out, "light_field.cslf")
    assert os.path.getsize(packed) > 0 and st.status.startswith("cslf: packed " + packed), st.status
    cam = bpy.data.objects.new("cam", bpy.data.cameras.new("cam"))
    bpy.context.scene.collection.objects.link(cam)
    cam.location = (0.3, -3.0, 0.1)  # looking along +Y at the marker
    cam.rotation_euler = (1.5707963, 0.0, 0.0)
    bpy.context.scene.camera = cam
    shot = os.environ.get("CSLF_TEST_SCREENSHOT")
    if shot and os.environ.get("DISPLAY"):
        r = bpy.ops.cslf.play()
        assert r == {"FINISHED"}, r
        with open(os.path.join(out, "scene_camera.json")) as f:
            view = json.load(f)["views"][0]
        assert max(abs(a - b) for a, b in zip(view["eye"], cam.location)) < 1e-5, view
        assert abs(view["target"][1] - view["eye"][1] - 1.0) < 1e-5, view  # looks along +Y
        t0 = time.time()
        while not os.path.exists(shot) and time.time() - t0 < 120:
            time.sleep(0.2)
        assert os.path.exists(shot), "the player wrote no screenshot"
        os.remove(shot)
        # Capture and Play: complete already (the first capture's settings), so it packs
        # and plays at once
        st.environment, st.environment_size = "always", 8
        r = bpy.ops.cslf.capture(then_play=True)
        assert r == {"FINISHED"}, r
        t0 = time.time()
        while not os.path.exists(shot) and time.time() - t0 < 120:
            time.sleep(0.2)
        assert os.path.exists(shot), "Capture and Play opened no player"
        print("PLAY CHECK OK")
    # a missing capture is refused with the folder named
    st.output_dir = out + "_none"
    try:
        bpy.ops.cslf.pack()
        raise AssertionError("packing a missing capture did not fail")
    except RuntimeError as e:  # an operator that reports an error raises it in scripts
        assert "no capture in " + out + "_none" in str(e), e


LIMITS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "lib",
                      "limits.json")


def check_limits(st):
    """The panel's N, W and environment width allow what lib/limits.json does, no more."""
    with open(LIMITS) as f:
        limits = json.load(f)
    props = st.bl_rna.properties
    for prop, key in (("angular", "angular"), ("spatial", "spatial"),
                      ("environment_size", "environment_width")):
        got = (props[prop].hard_min, props[prop].hard_max)
        want = (limits[key]["min"], limits[key]["max"])
        assert got == want, "%s: min/max %r, limits.json %r" % (prop, got, want)


def main():
    args = sys.argv[sys.argv.index("--") + 1:]
    out = args[0]
    name = args[1] if len(args) > 1 else "cslf_capture"  # the legacy add-on's module
    mod = addon_utils.enable(name, default_set=True, handle_error=None)
    assert mod is not None, "add-on %s did not enable" % name
    if name == "cslf_capture":  # Blender drops bl_info from an extension's module
        assert mod.bl_info["blender"] <= bpy.app.version
    assert hasattr(bpy.types, "CSLF_PT_capture"), "panel missing"
    assert bpy.types.CSLF_PT_capture.bl_context == "render"
    st = bpy.context.scene.cslf_capture
    check_limits(st)
    st.output_dir = out
    # the panel draws (with a stand-in layout that records what it is given)
    for env in ("auto", "always", "never"):
        st.environment = env
        lay = StubLayout()
        bpy.types.CSLF_PT_capture.draw(type("P", (), {"layout": lay})(), bpy.context)
        assert "environment" in lay.props and "environment_size" in lay.props, lay.props
        want = {"auto": "uniform world colour: no environment map",
                "always": "environment map 1024 x 512", "never": None}[env]
        assert want is None or want in lay.labels, lay.labels
        assert env != "never" or not any("environment" in t for t in lay.labels), lay.labels
    # the face samples: auto follows the box (proportional grids are known once it is fitted)
    assert st.face_samples == "auto", st.face_samples
    for box, fs, want in (("cube", "auto", "1920 views of 64 x 64 pixels"),
                          ("tight", "uniform", "1920 views of 64 x 64 pixels"),
                          ("tight", "auto", "at most 1920 views of 64 x 64 pixels (fewer on "
                                            "the short faces)")):
        st.box_mode, st.face_samples = box, fs
        lay = StubLayout()
        bpy.types.CSLF_PT_capture.draw(type("P", (), {"layout": lay})(), bpy.context)
        assert "face_samples" in lay.props, lay.props
        assert want in lay.labels, (box, fs, lay.labels)
    # Box Object: shown, and the capture's settings name the chosen object
    lay = StubLayout()
    bpy.types.CSLF_PT_capture.draw(type("P", (), {"layout": lay})(), bpy.context)
    assert "box_object" in lay.props, lay.props
    capture_settings = importlib.import_module(name + ".addon").capture_settings
    assert st.box_object is None and capture_settings(st).box_object is None
    around = bpy.data.objects.new("subject box", None)
    bpy.context.scene.collection.objects.link(around)
    st.box_object = around
    assert capture_settings(st).box_object == "subject box", capture_settings(st)
    st.box_object = None
    bpy.data.objects.remove(around)
    st.box_mode, st.face_samples = "tight", "proportional"  # the marker scene's box is a cube
    st.environment = "auto"
    st.angular = 1
    st.spatial = 8
    st.samples = 2
    assert st.environment == "auto" and st.environment_size == 1024
    st.environment = "always"  # the scene's world is uniform: auto would render none
    st.environment_size = 8
    # the artist's own camera and render settings, which the capture must give back
    sc = bpy.context.scene
    mine = bpy.data.objects.new("artist_camera", bpy.data.cameras.new("artist_camera"))
    sc.collection.objects.link(mine)
    sc.camera = mine
    sc.render.resolution_x, sc.render.resolution_y, sc.cycles.samples = 1280, 720, 77
    sc.render.film_transparent = False
    r = bpy.ops.cslf.capture()
    assert r == {"FINISHED"}, r
    assert sc.camera == mine, sc.camera
    assert (sc.render.resolution_x, sc.render.resolution_y, sc.cycles.samples) == (1280, 720, 77), \
        (sc.render.resolution_x, sc.render.resolution_y, sc.cycles.samples)
    assert not sc.render.film_transparent
    assert "cslf_capture_camera" not in bpy.data.objects, list(bpy.data.objects)
    with open(os.path.join(out, "manifest.json")) as f:
        man = json.load(f)
    assert man["complete"] and len(man["views"]) == 30, man["complete"]
    assert man["box"]["mode"] == "tight" and man["face_samples"] == [[1, 1]] * 6, \
        (man["box"], man["face_samples"])
    assert man["environment"] == {"file": "environment.exr", "width": 8, "height": 4}, \
        man["environment"]
    assert os.path.exists(os.path.join(out, "environment.exr"))
    assert st.status.startswith("cslf capture: 30/30"), st.status
    # the Budget field: empty is off; set, the panel says so and a pilot chooses N and W
    assert st.budget == "", st.budget
    for text, want in (("8KiB", "budget 8,192 bytes (8.0 KiB): a pilot capture chooses W and "
                                "the grids"),
                       ("8 parsecs", "bad --budget '8 parsecs': expected a size such as "),
                       ("1KB", "--budget 1,000 bytes is too small")):
        st.budget = text
        lay = StubLayout()
        bpy.types.CSLF_PT_capture.draw(type("P", (), {"layout": lay})(), bpy.context)
        assert "budget" in lay.props, lay.props
        assert any(t.startswith(want) for t in lay.labels), (text, lay.labels)
    st.budget = "8KiB"
    st.environment = "never"
    st.output_dir = out + "_budget"
    r = bpy.ops.cslf.capture()
    assert r == {"FINISHED"}, r
    with open(os.path.join(out + "_budget", "manifest.json")) as f:
        man = json.load(f)
    assert man["complete"] and man["budget"]["bytes"] == 8192, man.get("budget")
    assert man["face_samples"] == man["budget"]["choice"]["face_samples"]
    assert man["spatial_resolution"] == man["budget"]["choice"]["W"]
    assert man["total_views"] * 5 * man["spatial_resolution"] ** 2 // 8 <= 8192  # bc1, BC4 at W/2
    with open(os.path.join(out + "_budget", "pilot", "manifest.json")) as f:
        assert json.load(f)["complete"]
    assert st.status.startswith("cslf capture: %d/%d" % ((man["total_views"],) * 2)), st.status
    st.budget = ""
    check_pack_and_play(st, out)
    addon_utils.disable(name, default_set=True)
    assert not hasattr(bpy.types.Scene, "cslf_capture")
    print("ADDON CHECK OK")


try:
    main()
except Exception:
    import traceback
    traceback.print_exc()
    sys.exit(1)
sys.exit(0)
