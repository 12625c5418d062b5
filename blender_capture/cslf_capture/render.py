"""The capture loop and the ground-truth renderer (Blender side).

One Blender process renders all its views: one camera is moved between renders, with
persistent data on. Every view goes to a temporary multilayer EXR written by Blender, is
converted (planar depth -> ray distance, channel names, pixel types) with OpenImageIO and
lands under its final name by os.replace, so an existing view file is always complete.
"""

import contextlib
import ctypes
import json
import math
import os
import re
import signal
import sys
import time

import bpy
import numpy as np

from . import blender_exr, blender_scene, budget, geometry, integrity, manifest, tiled_camera

try:
    import OpenImageIO as oiio
except ImportError:  # pragma: no cover
    oiio = None

HALF_MAX = 65504.0
NO_HIT = 1e9  # Cycles writes 1e10 as depth where no sample of a pixel hit anything


class CaptureError(blender_scene.CaptureError):
    pass


class DiskFullError(CaptureError):
    """A write failed on a full file system (the message names the folder and its free space)."""


CAMERA_PATHS = ("auto", "tiled", "per-view")  # --camera-path (tiled_camera.py)


def need_oiio():
    if oiio is None:
        raise CaptureError("the OpenImageIO Python module is missing in Blender's Python "
                           "(Debian: apt-get install python3-openimageio)")


_libc = None


@contextlib.contextmanager
def quiet_stdout(enabled=True):
    """Send what Blender/Cycles print to fd 1 during a render to /dev/null."""
    global _libc
    if not enabled:
        yield
        return
    sys.stdout.flush()
    if _libc is None:
        try:
            _libc = ctypes.CDLL(None)
        except (OSError, TypeError):  # TypeError: Windows has no process-wide C library
            _libc = False
    saved = os.dup(1)
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    os.close(devnull)
    try:
        yield
    finally:
        if _libc:
            _libc.fflush(None)
        os.dup2(saved, 1)
        os.close(saved)


def _parse_time(s):
    """Blender's 'MM:SS.cc' / 'HH:MM:SS.cc' time strings -> seconds (None if unknown)."""
    try:
        parts = [float(p) for p in str(s).split(":")]
    except ValueError:
        return None
    t = 0.0
    for p in parts:
        t = t * 60.0 + p
    return t


def read_blender_exr(path, depth=True):
    """(rgba HxWx4 float32, planar depth HxW float32, metadata dict) of Blender's EXR
    (depth None with depth=False)."""
    passes, meta = blender_exr.read_passes(path, {"Combined": "RGBA", "Depth": "Z"} if depth
                                           else {"Combined": "RGBA"})
    return passes["Combined"], passes.get("Depth"), meta


def write_view_exr(path, rgba, depth, depth_type, attrs):
    """Write R, G, B, A (half) and Z (half or float) with ZIP compression, atomically.
    Returns the file's (size in bytes, CRC-32), for the manifest."""
    h, w = depth.shape
    spec = oiio.ImageSpec(w, h, 5, oiio.HALF)
    spec.channelnames = ("R", "G", "B", "A", "Z")
    zt = oiio.FLOAT if depth_type == "float" else oiio.HALF
    spec.channelformats = (oiio.TypeDesc(oiio.HALF),) * 4 + (oiio.TypeDesc(zt),)
    spec.attribute("compression", "zip")
    for k, v in attrs.items():
        if isinstance(v, bool):
            v = int(v)
        if isinstance(v, (list, tuple)):
            v = json.dumps(list(v))
        spec.attribute(k, v)
    data = np.empty((h, w, 5), dtype=np.float32)
    # HALF holds at most 65504: clamp rather than write inf; Cycles' rare NaN become 0
    data[:, :, :4] = np.clip(np.nan_to_num(rgba, nan=0.0, posinf=HALF_MAX, neginf=-HALF_MAX),
                             -HALF_MAX, HALF_MAX)
    data[:, :, 4] = depth
    return _write_exr_atomically(path, spec, data)


def _write_exr_atomically(path, spec, data):
    """Write data under spec to a temporary name beside path, read it back whole, then rename
    it to path; returns the file's (size, CRC-32), taken from the bytes renamed. A failure
    leaves no temporary (and says so when the disk is full). The read-back matters: on a full
    disk the EXR writer can report success for a file cut short."""
    d, b = os.path.split(path)
    tmp = os.path.join(d, ".%s.tmp%d.exr" % (b[:-4], os.getpid()))
    try:
        out = oiio.ImageOutput.create(tmp)
        if out is None or not out.open(tmp, spec):
            raise CaptureError("cannot write %s: %s" % (tmp, oiio.geterror()))
        ok = out.write_image(data)
        err = out.geterror()
        ok = out.close() is not False and ok
        if not ok:
            raise CaptureError("cannot write %s: %s" % (tmp, err or out.geterror()))
        problem = integrity.content_problem(tmp, spec.width, list(spec.channelnames),
                                            spec.height)
        if problem is not None:
            raise CaptureError("%s was written but does not read back: %s" % (path, problem))
        rec = integrity.file_record(tmp)
        os.replace(tmp, path)
        return rec
    except BaseException as e:
        integrity.remove_quietly(tmp)
        if isinstance(e, Exception) and integrity.is_disk_full(e, d):
            raise DiskFullError(integrity.disk_full_message(d, path)) from e
        raise


FLOAT_MAX = float(np.finfo(np.float32).max)


def write_environment_exr(path, rgb, attrs):
    """Write R, G, B (float) with ZIP compression, row 0 the top row, atomically."""
    h, w = rgb.shape[:2]
    spec = oiio.ImageSpec(w, h, 3, oiio.FLOAT)
    spec.channelnames = ("R", "G", "B")
    spec.attribute("compression", "zip")
    for k, v in attrs.items():
        if isinstance(v, bool):
            v = int(v)
        spec.attribute(k, v)
    data = np.ascontiguousarray(
        np.nan_to_num(rgb[:, :, :3].astype(np.float32), nan=0.0, posinf=FLOAT_MAX,
                      neginf=-FLOAT_MAX))
    _write_exr_atomically(path, spec, data)


def exr_size(path):
    """(width, height) of an image file, or None when it is missing or unreadable."""
    if not os.path.exists(path):
        return None
    inp = oiio.ImageInput.open(path)
    if inp is None:
        oiio.geterror()
        return None
    spec = inp.spec()
    inp.close()
    return spec.width, spec.height


def ray_factor_grid(box, samples, m, i, j, n, W):
    """Per pixel (rows top to bottom) ratio ray distance / planar depth for view (m,i,j,n);
    samples: the face sample grids (geometry.face_grid)."""
    half = box["half_extents"]
    e = np.array(geometry.sample_point_local(half, m, samples, i, j))
    U = np.array(geometry.face_u(n))
    V = np.array(geometry.face_v(n))
    hu, hv = geometry.face_extent_uv(half, n)
    c = np.array(geometry.face_point_local(half, n, 0.5, 0.5))
    d = geometry.plane_distance_local(half, e, n)
    s = (np.arange(W) + 0.5) / W
    t = (np.arange(W) + 0.5) / W
    P = (c[None, None, :] + U[None, None, :] * ((2 * s - 1) * hu)[None, :, None]
         + V[None, None, :] * ((2 * t - 1) * hv)[:, None, None])
    return np.linalg.norm(P - e, axis=2) / d


def truth_factor_grid(view):
    eye, axes, th, w, h = geometry.truth_camera(view)
    sx, sy = geometry.view_shift(view)
    x = (2 * (np.arange(w) + 0.5) / w - 1 + sx) * th * w / h
    y = (1 - 2 * (np.arange(h) + 0.5) / h + sy) * th
    return np.sqrt(1.0 + x[None, :] ** 2 + y[:, None] ** 2)


def to_ray_depth(planar, factor):
    z = planar.astype(np.float64) * factor
    z[(planar >= NO_HIT) | ~np.isfinite(planar) | (planar < 0)] = np.inf
    return z.astype(np.float32)


def write_display_png(scene, path):
    """The render as Blender shows it, through the scene's view transform, look, exposure and
    gamma: an 8-bit RGB PNG written by Blender itself (docs/conventions.md, "View transforms")."""
    s = scene.render.image_settings
    # 5.0 lists formats under a media type: the multilayer EXR of the renders is not an IMAGE
    keys = (["media_type"] if hasattr(s, "media_type") else []) + ["file_format", "color_mode",
                                                                     "color_depth"]
    saved = [getattr(s, k) for k in keys]
    tmp = path[:-4] + ".tmp%d.png" % os.getpid()
    try:
        for k, v in zip(keys, (["IMAGE"] if keys[0] == "media_type" else []) + ["PNG", "RGB", "8"]):
            setattr(s, k, v)
        bpy.data.images["Render Result"].save_render(tmp, scene=scene)
    finally:
        for k, v in zip(keys, saved):
            setattr(s, k, v)
    os.replace(tmp, path)


def fmt_eta(s):
    if s is None or not math.isfinite(s):
        return "?"
    s = int(round(s))
    if s >= 3600:
        return "%dh%02dm" % (s // 3600, (s % 3600) // 60)
    if s >= 60:
        return "%dm%02ds" % (s // 60, s % 60)
    return "%ds" % s


class Capture:
    """A capture of one scene into one directory. prepare(), then iterate steps(), then finish().

    The CLI loops over steps(); the add-on's modal operator calls next() once per timer event.
    """

    def __init__(self, scene, outdir, angular=8, spatial=64, samples=None, box_mode="tight",
                 margin=0.01, depth_type="float", shard=None, denoise="off", seed=None,
                 max_views=None, quiet=True, log=None, pairs=None, environment="auto",
                 environment_size=1024, face_samples=None, grids=None, budget=None,
                 camera_path="auto", progress=None, verify=False):
        self.scene = scene
        self.outdir = os.path.abspath(outdir)
        # --verify: read every finished view back (checksum, channels, finite values), not
        # only compare its size with the manifest's record
        self.verify = bool(verify)
        # how the capture was started ({"scene", "options", "blender"}; capture_cli.py), for
        # the repair command the packer prints on a damaged view
        self.command = None
        self.N = int(angular)
        self.W = int(spatial)
        if self.N < 1 or self.W < 1:
            raise CaptureError("--angular and --spatial must be >= 1")
        self.samples = samples
        self.box_mode = box_mode
        self.margin = margin
        self.depth_type = depth_type
        self.shard = shard
        self.denoise = denoise
        self.seed = seed
        self.max_views = max_views
        self.pairs = pairs  # ordered face pairs to render (None: all 30)
        # the faces' sample grids: uniform (N x N) or proportional to the box's sides; None:
        # proportional with a tight box, uniform with a cube
        if face_samples is None:
            face_samples = geometry.default_face_samples_mode(box_mode)
        if face_samples not in geometry.FACE_SAMPLES_MODES:
            raise CaptureError("--face-samples must be one of %s, not %r"
                               % (", ".join(geometry.FACE_SAMPLES_MODES), face_samples))
        self.face_samples_mode = face_samples
        # explicit grids (capture --budget's choice: the six faces' (Nu, Nv), N the largest)
        # replace the rule; budget: the plan that chose them, for the manifest
        self.fixed_grids = None if grids is None else [list(map(int, x)) for x in grids]
        if self.fixed_grids is not None and (
                len(self.fixed_grids) != geometry.NUM_FACES
                or max(max(x) for x in self.fixed_grids) != self.N):
            raise CaptureError("the sample grids %r do not have N = %d as their largest count"
                               % (self.fixed_grids, self.N))
        self.budget = budget
        if environment not in manifest.ENVIRONMENT_MODES:
            raise CaptureError("--environment must be one of %s, not %r"
                               % (", ".join(manifest.ENVIRONMENT_MODES), environment))
        self.environment = environment
        self.environment_size = int(environment_size)
        if (self.environment_size < 4 or self.environment_size % 2 or
                self.environment_size > manifest.MAX_ENVIRONMENT_WIDTH):
            raise CaptureError("--environment-size must be even, 4..%d (the height is half the "
                               "width; %d is the packer's limit), not %d"
                               % (manifest.MAX_ENVIRONMENT_WIDTH, manifest.MAX_ENVIRONMENT_WIDTH,
                                  self.environment_size))
        if camera_path not in CAMERA_PATHS:
            raise CaptureError("--camera-path must be one of %s, not %r"
                               % (", ".join(CAMERA_PATHS), camera_path))
        self.camera_path = camera_path
        self.quiet = quiet
        self.log = log or (lambda s: (print(s), sys.stdout.flush()))
        # the per-view progress lines (in a terminal the CLI keeps them on one line)
        self.progress = progress or self.log
        self.cancelled = False
        self.kill_after = int(os.environ.get("CSLF_CAPTURE_KILL_AFTER", "0") or 0)
        self.cam = None  # the capture's camera (prepare); finish() removes it

    # -- setup ---------------------------------------------------------------------------
    def prepare(self):
        need_oiio()
        t0 = time.time()
        sc = self.scene
        bmin, bmax, names = blender_scene.scene_bounds(sc)
        self.box = geometry.fit_box(bmin, bmax, self.box_mode, self.margin)
        self.log("cslf capture: %d camera-visible objects, bounds %s .. %s; %s box centre %s "
                 "half-extents %s (margin %.4g)"
                 % (len(names), _v(bmin), _v(bmax), self.box_mode, _v(self.box["center"]),
                    _v(self.box["half_extents"]), self.box["margin"]))
        if self.fixed_grids is not None:
            self.grids = [tuple(x) for x in self.fixed_grids]
        else:
            self.grids = geometry.face_samples(self.box["half_extents"], self.N,
                                               self.face_samples_mode)
        # the artist's camera and frame, for the player to start from (before the capture's
        # own camera and resolution replace them)
        scene_camera = blender_scene.scene_camera_view(sc)
        # given back by finish(): a capture from the artist's open file leaves it as it was
        self.saved_settings = blender_scene.snapshot_render_settings(sc)
        denoising = blender_scene.apply_render_settings(sc, self.W, self.W, self.samples,
                                                        self.denoise, self.seed)
        self.cam = blender_scene.make_camera(sc)
        size = 2.0 * max(self.box["half_extents"])
        self.clip_start = max(1e-6, 1e-4 * self.box["margin"])
        self.clip_end = 1e3 * size
        render_info = {
            "engine": "CYCLES",
            "device": "CPU",
            "blender_version": bpy.app.version_string,
            "blender_build": manifest.blender_build(bpy.app.version_string, _build_hash()),
            "cycles": blender_scene.cycles_settings(sc),
            "denoising": denoising,
            "colour_management": blender_scene.colour_settings(sc),
            "film_transparent": True,
            "persistent_data": True,
            "clip_start": self.clip_start,
            "clip_end": self.clip_end,
            "camera": "off-axis perspective, lens 50 mm, sensor scaled, shift in units of the "
                      "fitted dimension",
        }
        self.tiled = self._tiled_camera()
        render_info["camera_path"] = "per-view" if self.tiled is None else "tiled"
        path = bpy.data.filepath
        scene_info = {"file": os.path.basename(path) if path else None,
                      "sha256": manifest.sha256_file(path) if path else "unsaved",
                      "scene": sc.name, "visible_objects": names, "camera": scene_camera,
                      "bounds": {"min": list(bmin), "max": list(bmax)}}
        world = blender_scene.world_colour(sc)
        env_w = (self.environment_size if manifest.wants_environment(self.environment, world)
                 else None)
        self.man = manifest.new_manifest(self.box, self.N, self.W, self.depth_type, render_info,
                                         scene_info, self.shard, self.pairs, world, env_w,
                                         self.grids, self.budget)
        if self.command is not None:
            self.man["command"] = self.command  # for the packer's repair hint (not a setting)
        self.log("cslf capture: sample grids: %s (%s); %d views%s"
                 % (geometry.grids_text(self.grids),
                    "chosen by --budget, N = %d, W = %d" % (self.N, self.W)
                    if self.fixed_grids is not None else
                    "proportional to the box's sides, N = %d along the longest" % self.N
                    if self.face_samples_mode == "proportional"
                    else "uniform, N = %d" % self.N,
                    self.man["total_views"],
                    "" if self.shard is None else ", %d in shard %d of %d"
                    % (len(self.man["views"]), self.shard["k"], self.shard["m"])))
        if self.pairs is not None:
            self.log("cslf capture: %d of %d face pairs (%s); the others will be missing"
                     % (len(self.pairs), geometry.NUM_PAIRS,
                        ", ".join("%s:%s" % tuple(geometry.face_name(f) for f in geometry.pair_faces(p))
                                  for p in self.pairs)))
        os.makedirs(os.path.join(self.outdir, "views"), exist_ok=True)
        self.man_path = os.path.join(self.outdir, manifest.manifest_name(self.shard))
        oldv = {}
        if os.path.exists(self.man_path):
            old = manifest.read(self.man_path)
            diff = manifest.settings_diff(old, self.man)
            if (not diff and self.shard is not None
                    and old.get("view_order") != self.man["view_order"]):
                # the shard's views are chosen by their index: another numbering, other views
                diff = ["view_order: %r != %r (a shard of a capture started with an older "
                        "cslf: finish it with that version, or start afresh)"
                        % (old.get("view_order"), self.man["view_order"])]
            if diff:
                raise CaptureError(
                    "%s holds a capture with other settings (%s); use another -o directory or "
                    "the same settings to resume" % (self.man_path, "; ".join(diff[:6])))
            oldv.update({v["name"]: v for v in old.get("views", [])})
            for v in self.man["views"]:
                for k in ("render_s", "cycles_render_s"):
                    if k in oldv.get(v["name"], {}):
                        v[k] = oldv[v["name"]][k]
            self.man["timing"] = old.get("timing", {})
        self.env_path = os.path.join(self.outdir, manifest.ENVIRONMENT)
        self.env_todo = manifest.renders_environment(self.man) and not self._environment_done()
        # a finished view has a file of the size the manifest records (all read back with
        # --verify, and those without a record); a damaged one is removed and rendered again
        ndone, damaged, unrecorded = integrity.check_views(self.man, self.outdir, oldv,
                                                           self.verify, self.log)
        self.man["complete"] = ndone == len(self.man["views"]) and not self.env_todo
        self.total = len(self.man["views"])
        self.todo = [v for v in self.man["views"] if not v["done"]]
        if self.verify:
            self.log("cslf capture: --verify: read back %d view file(s): %d good, %d damaged"
                     % (ndone + len(damaged), ndone, len(damaged)))
        elif unrecorded:
            self.log("cslf capture: resuming: %d view(s) without a checksum in the manifest "
                     "(finished after its last write) read back and recorded" % unrecorded)
        if ndone or damaged:
            self.log("cslf capture: resuming: %d of %d views already done%s"
                     % (ndone, self.total, "; %d damaged view(s) to render again (%s)"
                        % (len(damaged), ", ".join(n for n, _ in damaged[:5])
                           + (", ..." if len(damaged) > 5 else "")) if damaged else ""))
        # what each view file was when recorded: a file replaced since (another process
        # writing the same views) is recorded again at the end
        self.seen = {v["name"]: integrity.stat_key(os.path.join(self.outdir, v["file"]))
                     for v in self.man["views"] if v["done"]}
        if manifest.renders_environment(self.man) and not self.env_todo:
            self.log("cslf capture: resuming: %s already done" % manifest.ENVIRONMENT)
        manifest.write_atomic(self.man_path, self.man)
        self.tmp_blender = os.path.join(self.outdir, "views", ".blender_%d.exr" % os.getpid())
        self.done_start = ndone
        self.rendered = 0
        self.stats = {"render_call_s": 0.0, "post_s": 0.0, "cycles_render_s": 0.0,
                      "cycles_sync_s": 0.0, "cycles_total_s": 0.0}
        self.env_s = None
        self.t_start = time.time()
        self.t_views = self.t_start  # the views' rate leaves the environment map out
        self.t_prepare = self.t_start - t0
        self.last_manifest = time.time()
        return self

    # -- the environment map ---------------------------------------------------------------
    def _environment_done(self):
        """environment.exr exists (written atomically, so complete) with the planned size."""
        env = self.man["environment"]
        size = exr_size(self.env_path)
        if size is not None and size != (env["width"], env["height"]):
            self.log("cslf capture: %s is %d x %d, not %d x %d: rendering it again"
                     % (manifest.ENVIRONMENT, size[0], size[1], env["width"], env["height"]))
            return False
        return size is not None

    def render_environment(self):
        """One Cycles render of the world alone, equirectangular, from the box centre."""
        sc = self.scene
        env = self.man["environment"]
        w, h = env["width"], env["height"]
        self.log("cslf capture: environment map %d x %d (equirectangular, the world only): "
                 "rendering" % (w, h))
        t0 = time.time()
        tmp = os.path.join(self.outdir, ".blender_env_%d.exr" % os.getpid())
        try:
            with blender_scene.environment_render(sc, self.box["center"], w):
                with quiet_stdout(self.quiet):
                    bpy.ops.render.render(write_still=False)
                    bpy.data.images["Render Result"].save_render(tmp, scene=sc)
            rgba, _, meta = read_blender_exr(tmp, depth=False)
        finally:
            if os.path.exists(tmp):
                os.remove(tmp)
        if rgba.shape[:2] != (h, w):
            raise CaptureError("the environment render is %d x %d, not %d x %d"
                               % (rgba.shape[1], rgba.shape[0], w, h))
        attrs = dict(meta)
        attrs.update({
            "cslf.environment": "equirectangular, the world only, seen from the box centre",
            "cslf.convention": "column x, row r from the top: u = (x + 0.5) / W, "
                               "v = 1 - (r + 0.5) / H; direction d (world, Z up): "
                               "u = 0.5 - atan2(d.y, d.x) / (2 pi), v = 0.5 + asin(d.z) / pi",
        })
        write_environment_exr(self.env_path, rgba, attrs)
        self.env_s = time.time() - t0
        self.env_todo = False
        self.log("cslf capture: environment map done in %.2f s: %s" % (self.env_s, self.env_path))

    # -- one view --------------------------------------------------------------------------
    def render_view(self, v):
        sc = self.scene
        p = geometry.view_camera(self.box, self.grids, v["m"], v["i"], v["j"], v["n"])
        blender_scene.set_view_camera(sc, self.cam, p, self.clip_start, self.clip_end)
        t0 = time.time()
        with quiet_stdout(self.quiet):
            bpy.ops.render.render(write_still=False)
            bpy.data.images["Render Result"].save_render(self.tmp_blender, scene=sc)
        t1 = time.time()
        rgba, planar, meta = read_blender_exr(self.tmp_blender)
        f = ray_factor_grid(self.box, self.grids, v["m"], v["i"], v["j"], v["n"], self.W)
        depth = to_ray_depth(planar, f)
        attrs = dict(meta)
        attrs.update({"cslf.view": v["name"], "cslf.m": v["m"], "cslf.i": v["i"],
                      "cslf.j": v["j"], "cslf.n": v["n"],
                      "cslf.depth": "ray distance from the sample point"})
        self._wrote(v, write_view_exr(os.path.join(self.outdir, v["file"]), rgba, depth,
                                      self.depth_type, attrs))
        t2 = time.time()
        cr = _parse_time(meta.get("cycles.ViewLayer.render_time"))
        cs = _parse_time(meta.get("cycles.ViewLayer.synchronization_time"))
        ct = _parse_time(meta.get("cycles.ViewLayer.total_time"))
        v["done"] = True
        v["render_s"] = round(t2 - t0, 4)
        if cr is not None:
            v["cycles_render_s"] = cr
        self.stats["render_call_s"] += t1 - t0
        self.stats["post_s"] += t2 - t1
        self.stats["cycles_render_s"] += cr or 0.0
        self.stats["cycles_sync_s"] += cs or 0.0
        self.stats["cycles_total_s"] += ct or 0.0

    def _wrote(self, v, rec):
        """View v's file is written: its size and checksum go to the manifest."""
        integrity.set_record(v, rec)
        self.seen[v["name"]] = integrity.stat_key(os.path.join(self.outdir, v["file"]))

    def _stop(self):
        if self.cancelled:
            return True
        if self.max_views is not None and self.rendered >= self.max_views:
            self.log("cslf capture: stopping after %d views (--max-views)" % self.rendered)
            return True
        return False

    def _render_todo(self):
        """Render the missing views; yields each once its file is written (per-view: one
        render each; tiled: one render per batch, then its views one by one)."""
        if self.tiled is None:
            for v in self.todo:
                if self._stop():
                    return
                self.render_view(v)
                yield v
            return
        for batch in tiled_camera.views_in_batches(self.todo, self.grids, self.W,
                                                   self.tiled.gap):
            if self._stop():
                return
            if self.max_views is not None:
                batch = batch[:self.max_views - self.rendered]
            for v in self.render_batch(batch):
                yield v

    # -- the tiled path (tiled_camera.py) --------------------------------------------------
    def _tiled_camera(self):
        """The tiled path's camera (--camera-path tiled, or auto where this Blender has
        custom cameras and the views are not denoised), else None (the per-view loop)."""
        if self.camera_path == "per-view":
            return None
        ok, why = tiled_camera.available()
        if ok and self.scene.cycles.use_denoising:
            ok, why = False, ("denoising is on, and the denoiser would mix neighbouring "
                              "views of one render")
        if not ok:
            if self.camera_path == "tiled":
                raise CaptureError("--camera-path tiled: %s; use --camera-path per-view" % why)
            self.log("cslf capture: camera path: per-view (one render per view: %s)" % why)
            return None
        t = tiled_camera.TiledCamera(self.scene, self.box, self.grids, self.W,
                                     self.clip_start, self.clip_end)
        self.log("cslf capture: camera path: tiled (an OSL custom camera renders up to %d "
                 "views of a face pair side by side, %d px apart, in one render)"
                 % (max(1, (tiled_camera.MAX_IMAGE_WIDTH + t.gap) // (self.W + t.gap)), t.gap))
        return t

    def render_batch(self, views):
        """One render of views (tiled_camera.views_in_batches), then each view's EXR; yields
        each view once its file is written."""
        sc = self.scene
        self.tiled.set_batch(views)
        t0 = time.time()
        with quiet_stdout(self.quiet):
            bpy.ops.render.render(write_still=False)
            bpy.data.images["Render Result"].save_render(self.tmp_blender, scene=sc)
        t1 = time.time()
        rgba, hit, position, meta = tiled_camera.read_blender_exr(self.tmp_blender)
        tiles = self.tiled.split(rgba, hit, position, views)
        k = len(views)
        cr = _parse_time(meta.get("cycles.ViewLayer.render_time"))
        cs = _parse_time(meta.get("cycles.ViewLayer.synchronization_time"))
        ct = _parse_time(meta.get("cycles.ViewLayer.total_time"))
        self.stats["render_call_s"] += t1 - t0
        self.stats["cycles_render_s"] += cr or 0.0
        self.stats["cycles_sync_s"] += cs or 0.0
        self.stats["cycles_total_s"] += ct or 0.0
        share = (time.time() - t0) / k  # the render, reading and splitting, per view
        self.stats["post_s"] += time.time() - t1
        for v, (px, depth) in zip(views, tiles):
            t2 = time.time()
            attrs = dict(meta)  # Cycles' times are those of the whole render
            attrs.update({"cslf.view": v["name"], "cslf.m": v["m"], "cslf.i": v["i"],
                          "cslf.j": v["j"], "cslf.n": v["n"],
                          "cslf.depth": "ray distance from the sample point"})
            self._wrote(v, write_view_exr(os.path.join(self.outdir, v["file"]), px, depth,
                                          self.depth_type, attrs))
            v["done"] = True
            v["render_s"] = round(share + time.time() - t2, 4)
            if cr is not None:
                v["cycles_render_s"] = round(cr / k, 4)
            self.stats["post_s"] += time.time() - t2
            yield v

    def steps(self):
        """Render the environment map (when planned and missing), then the missing views one by
        one; yields (done, total, view, text) after each (view None after the environment)."""
        if self.env_todo and not self.cancelled:
            self.render_environment()
            manifest.write_atomic(self.man_path, self.man)
            self.t_views = time.time()
            yield (self.done_start, self.total, None,
                   "cslf capture: environment map done in %.2f s" % self.env_s)
        for v in self._guard_disk(self._render_todo()):
            self.rendered += 1
            done = self.done_start + self.rendered
            el = time.time() - self.t_views
            rate = self.rendered / el if el > 0 else float("inf")
            eta = (self.total - done) / rate if rate > 0 else None
            text = ("cslf capture: %d/%d views  %s  %.2f views/s  ETA %s"
                    % (done, self.total, v["name"], rate, fmt_eta(eta)))
            self.progress(text)
            if self.kill_after and self.rendered >= self.kill_after:
                self.log("cslf capture: CSLF_CAPTURE_KILL_AFTER=%d reached: killing myself"
                         % self.kill_after)
                os.kill(os.getpid(), signal.SIGKILL)
            if time.time() - self.last_manifest > 15.0:
                manifest.write_atomic(self.man_path, self.man)
                self.last_manifest = time.time()
            yield done, self.total, v, text

    def _guard_disk(self, views):
        """The views of views (a generator); any failure first removes this process's
        temporaries, and one on a full file system becomes a DiskFullError naming the folder
        and its free space (what is done stays done: resume after freeing space)."""
        while True:
            try:
                v = next(views)
            except StopIteration:
                return
            except BaseException as e:
                integrity.remove_quietly(self.tmp_blender)
                if isinstance(e, DiskFullError) or not isinstance(e, Exception):
                    raise
                low = max(1 << 20, 64 * self.W * self.W * 16)
                if integrity.is_disk_full(e, self.outdir, low):
                    raise DiskFullError(integrity.disk_full_message(
                        os.path.join(self.outdir, "views"), "the next view (%s)" % e)) from e
                raise
            yield v

    def run(self):
        for _ in self.steps():
            pass
        return self.finish()

    def finish(self):
        if os.path.exists(self.tmp_blender):
            os.remove(self.tmp_blender)
        if self.tiled is not None:
            self.tiled.restore()
            self.tiled = None
        if self.cam is not None:
            blender_scene.restore_render_settings(self.scene, self.saved_settings)
            blender_scene.remove_camera_object(self.cam)
            self.cam = None
        # a view file replaced since it was recorded (another process on the same folder
        # rendered it too) is recorded again from the file there, read back whole
        for v in self.man["views"]:
            path = os.path.join(self.outdir, v["file"])
            key = integrity.stat_key(path)
            if key is not None and key != self.seen.get(v["name"]):
                integrity.drop_record(v)
                problem, rec = integrity.read_back(v, path, self.W,
                                                   integrity.expected_channels(self.man))
                if problem is None:
                    integrity.set_record(v, rec)
                    self.seen[v["name"]] = key
                else:
                    self.log("cslf capture: %s: damaged view: %s (run the same command "
                             "again to render it)" % (v["file"], problem))
                    integrity.remove_quietly(path)
        wall = time.time() - self.t_start
        vwall = wall - (self.env_s or 0.0)  # the views' share
        n = self.rendered
        ndone = manifest.mark_done_from_files(self.man, self.outdir)
        for v in self.man["views"]:
            if not v["done"]:
                integrity.drop_record(v)
        self.man["complete"] = ndone == self.total and not self.env_todo
        t = dict(self.man.get("timing") or {})
        if self.env_s is not None:
            t["environment_s"] = round(self.env_s, 3)
        t["render_wall_s"] = round(t.get("render_wall_s", 0.0) + wall, 3)
        t["cycles_render_s"] = round(t.get("cycles_render_s", 0.0) + self.stats["cycles_render_s"], 3)
        t["views_rendered"] = t.get("views_rendered", 0) + n
        t["last_session"] = {
            "views": n, "wall_s": round(wall, 3), "prepare_s": round(self.t_prepare, 3),
            "render_call_s": round(self.stats["render_call_s"], 3),
            "postprocess_s": round(self.stats["post_s"], 3),
            "cycles_render_s": round(self.stats["cycles_render_s"], 3),
            "cycles_sync_s": round(self.stats["cycles_sync_s"], 3),
            "cycles_total_s": round(self.stats["cycles_total_s"], 3),
        }
        if self.env_s is not None:
            t["last_session"]["environment_s"] = round(self.env_s, 3)
        if n:
            per = vwall / n
            cyc = self.stats["cycles_render_s"] / n
            t["last_session"].update({
                "views_per_s": round(n / vwall, 3), "wall_per_view_s": round(per, 4),
                "cycles_render_per_view_s": round(cyc, 4),
                "overhead_per_view_s": round(per - cyc, 4)})
        self.man["timing"] = t
        manifest.write_atomic(self.man_path, self.man)
        if n:
            ls = t["last_session"]
            self.log("cslf capture: rendered %d views in %.1f s (%.2f views/s); per view: %.4f s "
                     "wall, %.4f s Cycles render time (sync %.4f s, total %.4f s), %.4f s "
                     "post-processing; overhead over pure render time %.4f s/view"
                     % (n, vwall, n / vwall, ls["wall_per_view_s"], ls["cycles_render_per_view_s"],
                        self.stats["cycles_sync_s"] / n, self.stats["cycles_total_s"] / n,
                        self.stats["post_s"] / n, ls["overhead_per_view_s"]))
        self.log("cslf capture: %s: %d of %d views done%s%s"
                 % (self.man_path, ndone, self.total,
                    "" if not manifest.renders_environment(self.man) else
                    ", %s %s" % (manifest.ENVIRONMENT, "missing" if self.env_todo else "done"),
                    " (complete)" if self.man["complete"] else ""))
        return self.man


def read_view_rgb(path):
    """Linear premultiplied RGB of a view EXR (rows top to bottom), its channels by name."""
    inp = oiio.ImageInput.open(path)
    if inp is None:
        raise CaptureError("cannot read %s: %s" % (path, oiio.geterror()))
    spec = inp.spec()
    px = inp.read_image(oiio.FLOAT)
    inp.close()
    names = list(spec.channelnames)
    if not all(c in names for c in "RGB"):
        raise CaptureError("%s lacks R, G and B channels (it has %s)" % (path, names))
    return px[:, :, [names.index(c) for c in "RGB"]]


def _write_first(path, obj):
    """Write JSON obj to path unless path exists (atomically: the first writer wins, also
    between processes on shared storage). Returns whether this call wrote it."""
    tmp = "%s.tmp.%d" % (path, os.getpid())
    with open(tmp, "w") as f:
        json.dump(obj, f, indent=1)
        f.write("\n")
        f.flush()
        os.fsync(f.fileno())
    try:
        os.link(tmp, path)
        return True
    except FileExistsError:
        return False
    except OSError:  # a file system without hard links
        if os.path.exists(path):
            return False
        os.replace(tmp, path)
        return True
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


class BudgetCapture:
    """capture --budget SIZE (docs/capture.md, "Budget"): a quick pilot capture into
    OUT/pilot/, its measurements, the plan (budget.plan: the faces' sample grids and W with
    the lowest predicted error that fit SIZE), then the capture itself into OUT with the
    plan's grids and W, the plan in its manifest ("budget").

    The interface of Capture: prepare(), steps(), finish(), run(); total and todo are the
    pilot's until the plan is made, then the capture's. pilot_only: stop after the plan.
    A rerun reuses the pilot (a capture directory, resumed like any other) and the plan: the
    one in OUT's manifest, else the one in OUT/pilot/plan.json when it is for this budget,
    else a new one from the measurements stored there (they do not depend on the budget),
    else from measuring the pilot. plan.json is written by the first process only, so shards
    that share OUT all take the same plan."""

    def __init__(self, scene, outdir, budget_bytes, pilot_samples=budget.PILOT_SAMPLES,
                 pilot_only=False, samples=None, box_mode="tight", margin=0.01,
                 depth_type="float", shard=None, denoise="off", seed=None, max_views=None,
                 quiet=True, log=None, environment="auto", environment_size=1024,
                 camera_path="auto", progress=None, verify=False):
        self.scene = scene
        self.outdir = os.path.abspath(outdir)
        self.verify = bool(verify)
        self.command = None
        self.camera_path = camera_path
        self.budget_bytes = int(budget_bytes)
        self.pilot_samples = int(pilot_samples)
        if self.pilot_samples < 1:
            raise CaptureError("--pilot-samples must be >= 1, not %d" % self.pilot_samples)
        self.pilot_only = bool(pilot_only)
        self.samples = samples
        self.box_mode = box_mode
        self.margin = margin
        self.depth_type = depth_type
        self.shard = shard
        self.denoise = denoise
        self.seed = seed
        self.max_views = max_views
        self.quiet = quiet
        self.log = log or (lambda s: (print(s), sys.stdout.flush()))
        self.progress = progress or self.log
        self.environment = environment
        self.environment_size = environment_size
        self.pilot_dir = os.path.join(self.outdir, budget.PILOT_DIR)
        self.plan_path = os.path.join(self.pilot_dir, budget.PLAN_FILE)
        self.man_path = os.path.join(self.outdir, manifest.manifest_name(shard))
        self.pilot = None
        self.main = None
        self.record = None  # the plan (budget.budget_record), once made
        self._pilot_man = None
        self._samples_before = None
        self._cancelled = False
        self.total = 0
        self.todo = []

    @property
    def cancelled(self):
        return self._cancelled

    @cancelled.setter
    def cancelled(self, value):
        self._cancelled = bool(value)
        for c in (self.pilot, self.main):
            if c is not None:
                c.cancelled = self._cancelled

    def _pilot_log(self, text):
        self.log(text.replace("cslf capture: ", "cslf capture: pilot: ", 1))

    def _pilot_progress(self, text):
        self.progress(text.replace("cslf capture: ", "cslf capture: pilot: ", 1))

    def prepare(self):
        budget.check_budget(self.budget_bytes)
        # a capture already in OUT: it must be of this budget (checked before the pilot runs)
        self.stored = None
        if os.path.exists(self.man_path):
            old = manifest.read(self.man_path)
            ob = old.get("budget")
            if not isinstance(ob, dict) or ob.get("bytes") != self.budget_bytes:
                diff = ("budget.bytes: %r != %r" % (ob.get("bytes"), self.budget_bytes)
                        if isinstance(ob, dict) else
                        "budget: %r != %r" % (ob, {"bytes": self.budget_bytes}))
                raise CaptureError(
                    "%s holds a capture with other settings (%s); use another -o directory or "
                    "the same settings to resume" % (self.man_path, diff))
            self.stored = ob
        self.log("cslf capture: --budget %s: first a pilot capture into %s (proportional "
                 "grids, N = %d along the box's longest side, W = %d, %d samples)"
                 % (budget.format_size(self.budget_bytes), self.pilot_dir, budget.PILOT_N,
                    budget.PILOT_W, self.pilot_samples))
        self._samples_before = self.scene.cycles.samples
        self.pilot = Capture(self.scene, self.pilot_dir, budget.PILOT_N, budget.PILOT_W,
                             self.pilot_samples, self.box_mode, self.margin, self.depth_type,
                             None, self.denoise, self.seed, None, self.quiet, self._pilot_log,
                             None, "never", 1024, "proportional",
                             # the per-view loop: a view's pixels do not depend on which views
                             # share its render, so a resumed pilot measures what a whole one
                             # does, and every farm node's plan is the same
                             camera_path="per-view", progress=self._pilot_progress,
                             verify=self.verify)
        self.pilot.cancelled = self._cancelled
        self.pilot.prepare()
        if not self.pilot.todo:
            self.log("cslf capture: pilot: complete, reused (%s)" % self.pilot_dir)
        self.total = self.pilot.total
        self.todo = self.pilot.todo
        return self

    def _finish_pilot(self):
        if self._pilot_man is None:
            self._pilot_man = self.pilot.finish()
            # the capture renders with its own samples (or the scene's), not the pilot's
            self.scene.cycles.samples = self._samples_before
        return self._pilot_man

    def steps(self):
        for done, total, v, text in self.pilot.steps():
            yield done, total, v, text.replace("cslf capture: ", "cslf capture: pilot: ", 1)
        pman = self._finish_pilot()
        if not pman["complete"]:
            if self.cancelled:
                return
            raise CaptureError("the pilot capture %s is not complete" % self.pilot_dir)
        self.record = self._plan(pman)
        for line in budget.table(self.record):
            self.log("cslf capture: " + line)
        if self.pilot_only:
            self.log("cslf capture: --pilot-only: stopping after the plan (%s); the same "
                     "command without --pilot-only (or its shards) captures it"
                     % self.plan_path)
            return
        if self.cancelled:
            return
        ch = self.record["choice"]
        # a fresh Cycles session for the capture: the pilot's had other samples and size
        self.scene.render.use_persistent_data = False
        self.main = Capture(self.scene, self.outdir, ch["angular_resolution"], ch["W"],
                            self.samples, self.box_mode, self.margin, self.depth_type,
                            self.shard, self.denoise, self.seed, self.max_views, self.quiet,
                            self.log, None, self.environment, self.environment_size,
                            grids=ch["face_samples"], budget=self.record,
                            camera_path=self.camera_path, progress=self.progress,
                            verify=self.verify)
        self.main.command = self.command
        self.main.prepare()
        self.total = self.main.total
        self.todo = self.main.todo
        for step in self.main.steps():
            yield step

    def _read_plan(self, pman, settings):
        """plan.json's record when it belongs to this pilot, else None."""
        try:
            with open(self.plan_path) as f:
                data = json.load(f)
            rec = data["budget"]
            ok = (data.get("format") == budget.PLAN_FORMAT
                  and rec["pilot_settings"] == settings)
        except (OSError, ValueError, KeyError, TypeError):
            ok = False
        if not ok:
            if os.path.exists(self.plan_path):
                self.log("cslf capture: budget: %s is not this pilot's plan: measuring the "
                         "pilot again" % self.plan_path)
            return None
        return rec

    def _plan(self, pman):
        half = tuple(pman["box"]["half_extents"])
        settings = {"angular": budget.PILOT_N, "spatial": budget.PILOT_W,
                    "samples": self.pilot_samples, "face_samples": pman["face_samples"],
                    "box_half_extents": list(half)}
        if self.stored is not None:
            self.log("cslf capture: budget: reusing the plan in %s" % self.man_path)
            return self.stored
        for attempt in (0, 1):
            old = self._read_plan(pman, settings)
            if old is not None and old["bytes"] == self.budget_bytes:
                self.log("cslf capture: budget: reusing the plan in %s" % self.plan_path)
                return old
            t0 = time.time()
            if old is not None:
                meas = {k: old["measurements"][k] for k in old["measurements"] if k != "faces"}
                self.log("cslf capture: budget: planning for this budget from the "
                         "measurements in %s (its plan was for %s)"
                         % (self.plan_path, budget.format_size(old["bytes"])))
            else:
                def load(m, i, j, n):
                    return read_view_rgb(os.path.join(
                        self.pilot_dir, manifest.view_file(manifest.view_name(m, i, j, n))))
                meas = budget.measure(half, pman["face_samples"], budget.PILOT_W, load)
            p = budget.plan(half, meas, self.budget_bytes)
            rec = budget.budget_record(p, meas, settings)
            data = {"format": budget.PLAN_FORMAT, "version": 1, "budget": rec}
            if old is not None:
                manifest.write_atomic(self.plan_path, data)
            elif not _write_first(self.plan_path, data):
                continue  # another process (a shard) wrote its plan first: take that one
            self.log("cslf capture: budget: %s in %.2f s: %s"
                     % ("planned" if old is not None else "measured the pilot and planned",
                        time.time() - t0, self.plan_path))
            return rec
        raise CaptureError("cannot read the plan %s" % self.plan_path)

    def run(self):
        for _ in self.steps():
            pass
        return self.finish()

    def finish(self):
        if self.main is not None:
            return self.main.finish()
        if self.pilot is None:
            return None
        return self._finish_pilot()


def _v(x):
    return "(%s)" % ", ".join("%.4g" % c for c in x)


def _build_hash():
    h = bpy.app.build_hash
    return h.decode() if isinstance(h, bytes) else str(h)


def render_truth(scene, views_path, outdir, samples=None, denoise="off", seed=None, quiet=True,
                 log=None, aperture=0.0, focus_distance=None):
    """Ordinary Cycles renders of the camera views in views_path (docs/conventions.md); with
    aperture > 0, through Cycles' own depth of field: a lens of that radius (metres) focused
    at focus_distance along the view, as `cslf-render --aperture R --focus-distance D`."""
    if aperture > 0.0 and not (focus_distance and focus_distance > 0.0):
        raise CaptureError("--aperture needs --focus-distance")
    need_oiio()
    log = log or (lambda s: (print(s), sys.stdout.flush()))
    with open(views_path) as f:
        views = json.load(f)["views"]
    if not views:
        raise CaptureError("%s has no views" % views_path)
    os.makedirs(outdir, exist_ok=True)
    w0, h0 = int(views[0]["width"]), int(views[0]["height"])
    denoising = blender_scene.apply_render_settings(scene, w0, h0, samples, denoise, seed)
    cam = blender_scene.make_camera(scene, "cslf_truth_camera")
    tmp = os.path.join(outdir, ".blender_%d.exr" % os.getpid())
    out = []
    t_all = time.time()
    for k, view in enumerate(views):
        w, h = blender_scene.set_truth_camera(scene, cam, view, aperture=aperture,
                                              focus_distance=focus_distance)
        if (w, h) != (scene.render.resolution_x, scene.render.resolution_y):
            scene.render.resolution_x, scene.render.resolution_y = w, h
        t0 = time.time()
        with quiet_stdout(quiet):
            bpy.ops.render.render(write_still=False)
            bpy.data.images["Render Result"].save_render(tmp, scene=scene)
        t1 = time.time()
        rgba, planar, meta = read_blender_exr(tmp)
        depth = to_ray_depth(planar, truth_factor_grid(view))
        name = "view_%03d" % k
        attrs = dict(meta)
        attrs["cslf.depth"] = "ray distance from the eye"
        write_view_exr(os.path.join(outdir, name + ".exr"), rgba, depth, "float", attrs)
        write_display_png(scene, os.path.join(outdir, name + ".png"))
        t2 = time.time()
        rec = {"index": k, "name": name, "exr": name + ".exr", "png": name + ".png",
               "view": view, "render_s": round(t1 - t0, 4), "total_s": round(t2 - t0, 4),
               "cycles_render_s": _parse_time(meta.get("cycles.ViewLayer.render_time")),
               "samples": meta.get("cycles.ViewLayer.samples")}
        out.append(rec)
        log("cslf truth: %d/%d %s  %.2f s" % (k + 1, len(views), name, t2 - t0))
    if os.path.exists(tmp):
        os.remove(tmp)
    path = bpy.data.filepath
    info = {"format": "cslf-truth", "version": 1,
            "views_file": os.path.abspath(views_path),
            "scene": {"file": os.path.basename(path) if path else None,
                      "sha256": manifest.sha256_file(path) if path else "unsaved"},
            "blender_version": bpy.app.version_string,
            "blender_build": manifest.blender_build(bpy.app.version_string, _build_hash()),
            "cycles": blender_scene.cycles_settings(scene),
            "denoising": denoising,
            "depth_of_field": ({"aperture_radius": aperture, "focus_distance": focus_distance}
                               if aperture > 0.0 else None),
            "channels": ["R", "G", "B", "A", "Z"],
            "png": "8-bit RGB through the scene's view transform, written by Blender",
            "colour_management": blender_scene.colour_settings(scene),
            "total_s": round(time.time() - t_all, 3), "views": out}
    manifest.write_atomic(os.path.join(outdir, "truth.json"), info)
    log("cslf truth: %d views in %.1f s -> %s" % (len(views), time.time() - t_all, outdir))
    return info
