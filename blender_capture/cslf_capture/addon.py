"""The Blender add-on: settings, operators and a panel in Render properties.

Capture runs modally: a timer renders one view per event, Blender's progress bar and
the status bar show how far it is, Esc cancels (the views done so far stay; running it again
with the same settings resumes). Pack runs cslf-pack in the background with the panel's codec
and depth into the capture folder; Play opens cslf-play on it from the scene camera's view;
Capture and Play does the three in a row. In background mode (no window) each runs to the end
at once. Where the cslf programs are: the add-on's preference, found by itself when the add-on
runs from a cslf checkout (programs.py).
"""

import json
import os
import time

import bpy
from bpy.props import (BoolProperty, EnumProperty, FloatProperty, IntProperty, PointerProperty,
                       StringProperty)

from . import blender_cameras, blender_scene, budget, geometry, limits, programs
from .budget_session import BudgetCapture
from .capture_session import Capture
from .errors import CaptureError
from .settings import CaptureSettings

UI_BUDGET_S = 0.25  # rendering time between two UI updates of the modal operator


class CSLFCaptureSettings(bpy.types.PropertyGroup):
    output_dir: StringProperty(name="Output", subtype="DIR_PATH", default="//cslf_capture/",
                               description="Capture directory (manifest.json and views/)")
    angular: IntProperty(name="Angular N", default=8,
                         min=limits.MIN_ANGULAR, max=limits.MAX_ANGULAR,
                         description="N x N sample points per face (uniform); N along the "
                                     "box's longest side (proportional)")
    spatial: IntProperty(name="Spatial W", default=64,
                         min=limits.MIN_SPATIAL, max=limits.MAX_SPATIAL,
                         description="W x W pixels per view")
    samples: IntProperty(name="Samples", default=0, min=0,
                         description="Cycles samples per pixel (0: the scene's setting)")
    box_mode: EnumProperty(name="Box", items=(("cube", "Cube", "Cube around the bounds"),
                                              ("tight", "Tight", "Tight rectangular box")),
                           default="tight")
    box_object: PointerProperty(
        name="Box Object", type=bpy.types.Object,
        description="Fit the box to this object (an empty: the cube of its display size; a "
                    "mesh: its bounds) instead of everything camera rays can hit, e.g. a "
                    "subject on a large ground plane")
    face_samples: EnumProperty(
        name="Face Samples",
        items=(("auto", "Auto", "Proportional with a tight box, uniform with a cube"),
               ("uniform", "Uniform", "N x N sample points on every face"),
               ("proportional", "Proportional", "Sample counts proportional to each face's "
                                                "sides: N along the box's longest side, at "
                                                "least 1")),
        default="auto", description="Each face's grid of sample points")
    margin: FloatProperty(name="Margin", default=0.01, min=0.0, max=1.0,
                          description="Margin on every side, fraction of the largest extent")
    depth_type: EnumProperty(name="Depth", items=(("float", "Float", "32-bit float Z"),
                                                  ("half", "Half", "16-bit half Z")),
                             default="float")
    denoise: EnumProperty(name="Denoise", items=(
        ("off", "Off", "No denoising, whatever the scene says"),
        ("oidn", "OpenImageDenoise", "OpenImageDenoise with albedo and normal passes "
                                     "(official builds)"),
        ("auto", "Auto", "OpenImageDenoise where this Blender has it, else none"),
        ("scene", "Scene", "The scene's own denoising setting")), default="off")
    environment: EnumProperty(
        name="Environment",
        items=(("auto", "Auto", "Render the world as an environment map when it is not one "
                                "uniform colour (an HDRI, a sky, a texture)"),
               ("always", "Always", "Always render the environment map"),
               ("never", "Never", "No environment map")),
        default="auto",
        description="Also render the world alone as an equirectangular environment map "
                    "(environment.exr) for the player to show behind the light field")
    environment_size: IntProperty(name="Environment Width", default=1024,
                                  min=limits.MIN_ENVIRONMENT_WIDTH,
                                  max=limits.MAX_ENVIRONMENT_WIDTH,
                                  step=2, description="Width of the environment map in pixels "
                                  "(even; the height is half of it)")
    budget: StringProperty(
        name="Budget", default="",
        description="Memory budget of the packed light field (bc1, BC4 depth at W/2), "
                    "e.g. 400MB, 1.5GiB, 800KiB: a quick pilot capture (OUTPUT/pilot/) "
                    "chooses each face's sample grid and W to fit it. Empty: off (N, W and "
                    "the face samples as set)")
    shard_k: IntProperty(name="Shard", default=1, min=1, description="This shard (1-based)")
    shard_m: IntProperty(name="of", default=1, min=1, description="Number of shards (1: all)")
    codec: EnumProperty(name="Codec", items=(
        ("bc1", "BC1", "Block-compressed, 0.5 byte per texel (the paper's)"),
        ("rgba8", "RGBA8", "8 bits per channel"),
        ("rgba16f", "RGBA16F", "Half floats: values above 1.0 kept")), default="bc1",
        description="How Pack stores the views")
    pack_depth: EnumProperty(name="Packed Depth", items=[
        (d, d.capitalize(), "") for d in programs.DEPTHS], default="auto",
        description="Depth stored by Pack for the depth-corrected modes (auto: half "
                    "resolution)")
    status: StringProperty(name="Status", default="")


class CSLFPreferences(bpy.types.AddonPreferences):
    bl_idname = __package__  # cslf_capture, or bl_ext.REPO.cslf_capture as an extension

    programs_dir: StringProperty(
        name="cslf programs", subtype="DIR_PATH", default="",
        description="Folder holding cslf-pack and cslf-play (a cslf checkout's build/bin). "
                    "Empty: found by itself when the add-on runs from a cslf checkout, else PATH")

    def draw(self, context):
        self.layout.prop(self, "programs_dir")


def _program(context, name):
    prefs = context.preferences.addons.get(__package__)
    return programs.find(name, prefs.preferences.programs_dir if prefs else "")


def _start_player(op, context, packed):
    """Opens the player on packed, from the scene camera's view when there is one."""
    view = blender_cameras.scene_camera_view(context.scene)
    views_json = None
    if view is not None:
        views_json = os.path.join(os.path.dirname(packed), "scene_camera.json")
        with open(views_json, "w") as f:
            json.dump({"views": [view]}, f, indent=1)
    proc = programs.play(_program(context, programs.PLAY), packed, views_json)
    context.scene.cslf_capture.status = "cslf: playing %s" % packed
    op.report({"INFO"}, "cslf: opened the player on %s" % packed)
    return proc


def capture_settings(st):
    """The CaptureSettings of the panel's settings st (checked: a CaptureError says what is
    wrong, named as on the command line)."""
    if st.shard_m > 1 and st.shard_k > st.shard_m:
        raise CaptureError("shard %d of %d does not exist" % (st.shard_k, st.shard_m))
    budget_bytes = budget.check_budget(budget.parse_size(st.budget)) if st.budget.strip() else None
    return CaptureSettings(
        angular=st.angular, spatial=st.spatial, samples=st.samples or None,
        box_mode=st.box_mode, box_object=st.box_object.name if st.box_object else None,
        face_samples=None if st.face_samples == "auto" else st.face_samples,
        margin=st.margin, depth_type=st.depth_type, denoise=st.denoise,
        shard=(st.shard_k, st.shard_m) if st.shard_m > 1 else None,
        environment=st.environment, environment_size=st.environment_size, quiet=False,
        budget_bytes=budget_bytes)


def _make_capture(context):
    st = context.scene.cslf_capture
    out = bpy.path.abspath(st.output_dir)
    if not out:
        raise CaptureError("set an output directory")
    settings = capture_settings(st)
    session = BudgetCapture if settings.budget_bytes is not None else Capture
    cap = session(context.scene, out, settings)
    cap.prepare()
    return cap


class CSLF_OT_capture(bpy.types.Operator):
    """Render the cube-surface light-field views of this scene with Cycles (Esc cancels)"""
    bl_idname = "cslf.capture"
    bl_label = "Capture Light Field"
    bl_options = {"REGISTER"}

    then_play: BoolProperty(name="Then Pack and Play", default=False,
                            description="When the capture is complete, pack it and play it")

    _timer = None

    def _continue(self, context, man):
        """After a complete capture with then_play: Pack (which then plays)."""
        if self.then_play and man["complete"]:
            bpy.ops.cslf.pack("EXEC_DEFAULT" if bpy.app.background or context.window is None
                              else "INVOKE_DEFAULT", then_play=True)

    def execute(self, context):  # blocking (background mode, scripts)
        try:
            cap = _make_capture(context)
            wm = context.window_manager
            wm.progress_begin(0, max(1, cap.total))
            shown = cap.total
            try:
                for done, total, v, text in cap.steps():
                    if total != shown:  # --budget: the pilot, then the capture
                        wm.progress_end()
                        wm.progress_begin(0, max(1, total))
                        shown = total
                    wm.progress_update(done)
                    context.scene.cslf_capture.status = text
            finally:
                wm.progress_end()
            man = cap.finish()
        except Exception as e:  # noqa: BLE001
            self.report({"ERROR"}, "cslf capture: %s" % e)
            return {"CANCELLED"}
        self.report({"INFO"}, "cslf capture: %d views done%s" % (
            sum(v["done"] for v in man["views"]), " (complete)" if man["complete"] else ""))
        self._continue(context, man)
        return {"FINISHED"}

    def invoke(self, context, event):
        if bpy.app.background or context.window is None:
            return self.execute(context)
        try:
            self._cap = _make_capture(context)
        except Exception as e:  # noqa: BLE001
            self.report({"ERROR"}, "cslf capture: %s" % e)
            return {"CANCELLED"}
        self._steps = self._cap.steps()
        wm = context.window_manager
        wm.progress_begin(0, max(1, self._cap.total))
        self._shown_total = self._cap.total
        self._timer = wm.event_timer_add(0.001, window=context.window)
        wm.modal_handler_add(self)
        self._set_status(context, "cslf capture: starting (%d views to render, Esc cancels)"
                         % len(self._cap.todo))
        return {"RUNNING_MODAL"}

    def _set_status(self, context, text):
        context.scene.cslf_capture.status = text or ""
        if context.workspace is not None:
            context.workspace.status_text_set(text)
        for area in context.screen.areas if context.screen else []:
            if area.type == "PROPERTIES":
                area.tag_redraw()

    def _end(self, context, cancelled):
        wm = context.window_manager
        if self._timer is not None:
            wm.event_timer_remove(self._timer)
            self._timer = None
        wm.progress_end()
        if cancelled:
            self._cap.cancelled = True
        man = self._cap.finish()
        n = sum(v["done"] for v in man["views"])
        text = "cslf capture: %s, %d of %d views done" % (
            "cancelled" if cancelled else "finished", n, len(man["views"]))
        self._set_status(context, None)
        context.scene.cslf_capture.status = text
        self.report({"WARNING"} if cancelled else {"INFO"}, text)
        if not cancelled:
            self._continue(context, man)
        return {"CANCELLED"} if cancelled else {"FINISHED"}

    def modal(self, context, event):
        if event.type == "ESC":
            return self._end(context, True)
        if event.type == "TIMER":
            # several views per event when they are fast: a UI redraw per view would cost
            # more than the views themselves (UI_BUDGET_S bounds how late Esc is seen)
            t0 = time.time()
            text = None
            while True:
                try:
                    done, total, v, text = next(self._steps)
                except StopIteration:
                    return self._end(context, False)
                except Exception as e:  # noqa: BLE001
                    self.report({"ERROR"}, "cslf capture: %s" % e)
                    self._end(context, True)
                    return {"CANCELLED"}
                if total != self._shown_total:  # --budget: the pilot, then the capture
                    context.window_manager.progress_end()
                    context.window_manager.progress_begin(0, max(1, total))
                    self._shown_total = total
                context.window_manager.progress_update(done)
                if time.time() - t0 > UI_BUDGET_S:
                    break
            self._set_status(context, text + "   (Esc cancels)")
        return {"RUNNING_MODAL"}


class CSLF_OT_pack(bpy.types.Operator):
    """Pack the capture into one light-field file (OUTPUT/light_field.cslf) with the codec and
    depth set here (Esc cancels)"""
    bl_idname = "cslf.pack"
    bl_label = "Pack"
    bl_options = {"REGISTER"}

    then_play: BoolProperty(name="Then Play", default=False)

    _timer = None

    def _start(self, context):
        st = context.scene.cslf_capture
        capture_dir = bpy.path.abspath(st.output_dir).rstrip(os.sep)
        if not os.path.isfile(os.path.join(capture_dir, "manifest.json")):
            raise programs.ProgramError("no capture in %s: capture first" % capture_dir)
        cmd, out = programs.pack_command(_program(context, programs.PACK), capture_dir,
                                         st.codec, st.pack_depth)
        st.status = "cslf: packing %s (%s)" % (out, st.codec)
        return programs.Packing(cmd, out)

    def _done(self, context, packed, seconds):
        text = "cslf: packed %s (%.1f MiB) in %.1f s" % (
            packed, os.path.getsize(packed) / 2 ** 20, seconds)
        context.scene.cslf_capture.status = text
        self.report({"INFO"}, text)
        if self.then_play:
            _start_player(self, context, packed)
        return {"FINISHED"}

    def execute(self, context):  # blocking
        t0 = time.time()
        try:
            packed = self._start(context).wait()
            return self._done(context, packed, time.time() - t0)
        except programs.ProgramError as e:
            self.report({"ERROR"}, "cslf pack: %s" % e)
            context.scene.cslf_capture.status = "cslf pack: %s" % e
            return {"CANCELLED"}

    def invoke(self, context, event):
        if bpy.app.background or context.window is None:
            return self.execute(context)
        try:
            self._packing = self._start(context)
        except programs.ProgramError as e:
            self.report({"ERROR"}, "cslf pack: %s" % e)
            return {"CANCELLED"}
        self._t0 = time.time()
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.1, window=context.window)
        wm.modal_handler_add(self)
        return {"RUNNING_MODAL"}

    def _stop_timer(self, context):
        if self._timer is not None:
            context.window_manager.event_timer_remove(self._timer)
            self._timer = None

    def modal(self, context, event):
        if event.type == "ESC":
            self._packing.cancel()
            self._stop_timer(context)
            context.scene.cslf_capture.status = "cslf pack: cancelled"
            return {"CANCELLED"}
        if event.type == "TIMER":
            try:
                packed = self._packing.poll()
            except programs.ProgramError as e:
                self._stop_timer(context)
                self.report({"ERROR"}, "cslf pack: %s" % e)
                context.scene.cslf_capture.status = "cslf pack: %s" % e
                return {"CANCELLED"}
            if packed is not None:
                self._stop_timer(context)
                try:
                    return self._done(context, packed, time.time() - self._t0)
                except programs.ProgramError as e:
                    self.report({"ERROR"}, "cslf play: %s" % e)
                    return {"CANCELLED"}
            context.workspace.status_text_set("cslf: packing, %.0f s (Esc cancels)"
                                              % (time.time() - self._t0))
        return {"RUNNING_MODAL"}


class CSLF_OT_play(bpy.types.Operator):
    """Open the player on the packed light field, from the scene camera's view"""
    bl_idname = "cslf.play"
    bl_label = "Play"
    bl_options = {"REGISTER"}

    def execute(self, context):
        packed = os.path.join(bpy.path.abspath(context.scene.cslf_capture.output_dir),
                              programs.PACKED_NAME)
        try:
            _start_player(self, context, packed)
        except programs.ProgramError as e:
            self.report({"ERROR"}, "cslf play: %s" % e)
            return {"CANCELLED"}
        return {"FINISHED"}


class CSLF_PT_capture(bpy.types.Panel):
    bl_label = "cslf Light Field Capture"
    bl_idname = "CSLF_PT_capture"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "render"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        st = context.scene.cslf_capture
        lay = self.layout
        lay.use_property_split = True
        lay.prop(st, "output_dir")
        lay.prop(st, "budget")
        use_budget = bool(st.budget.strip())
        col = lay.column(align=True)
        sub = col.column(align=True)
        sub.enabled = not use_budget  # the budget chooses N, W and the grids
        sub.prop(st, "angular")
        sub.prop(st, "spatial")
        col.prop(st, "samples")
        lay.prop(st, "box_mode")
        lay.prop(st, "box_object")
        sub = lay.column()
        sub.enabled = not use_budget
        sub.prop(st, "face_samples")
        lay.prop(st, "margin")
        lay.prop(st, "depth_type")
        lay.prop(st, "denoise")
        col = lay.column(align=True)
        col.prop(st, "environment")
        sub = col.column(align=True)
        sub.enabled = st.environment != "never"
        sub.prop(st, "environment_size")
        row = lay.row(align=True)
        row.prop(st, "shard_k")
        row.prop(st, "shard_m")
        n = 30 * st.angular * st.angular
        budget_text = None
        if use_budget:
            try:
                b = budget.check_budget(budget.parse_size(st.budget))
                budget_text = ("budget %s: a pilot capture chooses W and the grids"
                               % budget.format_size(b))
            except budget.BudgetError as e:
                budget_text = str(e)
        mode = st.face_samples if st.face_samples != "auto" else \
            geometry.default_face_samples_mode(st.box_mode)
        if budget_text is not None:
            lay.label(text=budget_text)
        elif mode == "uniform" or st.box_mode == "cube":
            lay.label(text="%d views of %d x %d pixels" % (n, st.spatial, st.spatial))
        else:  # the box is fitted when the capture starts
            lay.label(text="at most %d views of %d x %d pixels (fewer on the short faces)"
                      % (n, st.spatial, st.spatial))
        if st.environment != "never":
            uniform = blender_scene.world_colour(context.scene) is not None
            if st.environment == "always" or not uniform:
                lay.label(text="environment map %d x %d" % (st.environment_size,
                                                            st.environment_size // 2))
            else:
                lay.label(text="uniform world colour: no environment map")
        lay.operator(CSLF_OT_capture.bl_idname, icon="RENDER_STILL")
        col = lay.column(align=True)
        col.prop(st, "codec")
        col.prop(st, "pack_depth")
        row = lay.row(align=True)
        row.operator(CSLF_OT_pack.bl_idname, icon="PACKAGE")
        row.operator(CSLF_OT_play.bl_idname, icon="PLAY")
        lay.operator(CSLF_OT_capture.bl_idname, text="Capture and Play",
                     icon="RENDER_ANIMATION").then_play = True
        if st.status:
            lay.label(text=st.status)


CLASSES = (CSLFCaptureSettings, CSLFPreferences, CSLF_OT_capture, CSLF_OT_pack, CSLF_OT_play,
           CSLF_PT_capture)


def register():
    for c in CLASSES:
        bpy.utils.register_class(c)
    bpy.types.Scene.cslf_capture = PointerProperty(type=CSLFCaptureSettings)


def unregister():
    del bpy.types.Scene.cslf_capture
    for c in reversed(CLASSES):
        bpy.utils.unregister_class(c)
