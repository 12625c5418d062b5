"""A capture of one scene into one directory (Blender side): the session that renders it.

One Blender process renders all its views: one camera is moved between renders, with
persistent data on (or the tiled custom camera renders many per render, tiled_camera.py).
Every view goes to a temporary multilayer EXR written by Blender, is converted (planar depth
-> ray distance, channel names, pixel types) and lands under its final name by os.replace
(exr_writer.py), so an existing view file is always complete.
"""

import os
import signal
import sys
import time

import bpy

from . import (baked_view, blender_cameras, blender_scene, exr, exr_writer, geometry, integrity,
               manifest, render, tiled_camera, tiled_views)
from .depth import ray_factor_grid, to_ray_depth
from .errors import CaptureError, DiskFullError
from .timing import format_eta, parse_blender_time


class Capture:
    """A capture of one scene into one directory. prepare(), then iterate steps(), then finish().

    The CLI loops over steps(); the add-on's modal operator calls next() once per timer event.
    """

    def __init__(self, scene, outdir, settings, log=None, progress=None, command=None):
        """settings: a CaptureSettings (settings.py). log: where the capture's lines go;
        progress: the per-view progress lines (in a terminal the CLI keeps them on one line).
        command: how the capture was started ({"scene", "options", "blender"};
        capture_cli.py), for the repair command the packer prints on a damaged view."""
        self.scene = scene
        self.outdir = os.path.abspath(outdir)
        self.settings = settings
        self.command = command
        self.N = settings.angular
        self.W = settings.spatial
        self.shard = settings.shard_record
        self.log = log or (lambda s: (print(s), sys.stdout.flush()))
        self.progress = progress or self.log
        self.cancelled = False
        self.kill_after = int(os.environ.get("CSLF_CAPTURE_KILL_AFTER", "0") or 0)
        self.cam = None  # the capture's camera (prepare); finish() removes it

    # -- setup ---------------------------------------------------------------------------
    def prepare(self):
        exr.need_oiio()
        t0 = time.time()
        sc = self.scene
        st = self.settings
        bmin, bmax, per_object = blender_scene.scene_bounds(sc)
        names = sorted(per_object)
        if st.box_object is not None:
            fit_min, fit_max = blender_scene.object_bounds(sc, st.box_object)
            fitted = "; fitted to object '%s', %s .. %s" % (
                st.box_object, _v(fit_min), _v(fit_max))
        else:
            fit_min, fit_max, fitted = bmin, bmax, ""
        self.box = geometry.fit_box(fit_min, fit_max, st.box_mode, st.margin)
        self.box["object"] = st.box_object
        self.log("cslf capture: %d camera-visible objects, bounds %s .. %s%s; %s box centre %s "
                 "half-extents %s (margin %.4g)"
                 % (len(names), _v(bmin), _v(bmax), fitted, st.box_mode,
                    _v(self.box["center"]), _v(self.box["half_extents"]), self.box["margin"]))
        big = geometry.dominating_object(per_object) if st.box_object is None else None
        if big is not None:
            name, olo, ohi = big
            self.log("cslf capture: warning: '%s' alone makes the box %s m; the other %d "
                     "objects fit in %s m, and the light field spreads its samples over the "
                     "whole box. To capture only them, fit the box to an empty or a mesh "
                     "around them: --box-object NAME (the add-on's Box Object)"
                     % (name, _size(bmin, bmax), len(names) - 1, _size(olo, ohi)))
        if st.grids is not None:
            self.grids = [tuple(x) for x in st.grids]
        else:
            self.grids = geometry.face_samples(self.box["half_extents"], self.N,
                                               st.face_samples_mode)
        # the artist's camera and frame, for the player to start from (before the capture's
        # own camera and resolution replace them)
        scene_camera = blender_cameras.scene_camera_view(sc)
        # given back by finish(): a capture from the artist's open file leaves it as it was
        self.saved_settings = blender_scene.snapshot_render_settings(sc)
        denoising = blender_scene.apply_render_settings(sc, self.W, self.W, st.samples,
                                                        st.denoise, st.seed)
        self.cam = blender_cameras.make_camera(sc)
        size = 2.0 * max(self.box["half_extents"])
        self.clip_start = max(1e-6, 1e-4 * self.box["margin"])
        self.clip_end = 1e3 * size
        render_info = {
            "engine": "CYCLES",
            "device": "CPU",
            "blender_version": bpy.app.version_string,
            "blender_build": render.blender_build(),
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
        env_w = (st.environment_size if manifest.wants_environment(st.environment, world)
                 else None)
        self.man = manifest.new_manifest(self.box, self.N, self.W, st.depth_type, render_info,
                                         scene_info, self.shard, st.pairs, world, env_w,
                                         self.grids, st.plan)
        if self.command is not None:
            self.man["command"] = self.command  # for the packer's repair hint (not a setting)
        self.log("cslf capture: sample grids: %s (%s); %d views%s"
                 % (geometry.grids_text(self.grids),
                    "chosen by --budget, N = %d, W = %d" % (self.N, self.W)
                    if st.grids is not None else
                    "proportional to the box's sides, N = %d along the longest" % self.N
                    if st.face_samples_mode == "proportional"
                    else "uniform, N = %d" % self.N,
                    self.man["total_views"],
                    "" if self.shard is None else ", %d in shard %d of %d"
                    % (len(self.man["views"]), self.shard["k"], self.shard["m"])))
        if st.pairs is not None:
            self.log("cslf capture: %d of %d face pairs (%s); the others will be missing"
                     % (len(st.pairs), geometry.NUM_PAIRS,
                        ", ".join("%s:%s" % tuple(geometry.face_name(f)
                                                  for f in geometry.pair_faces(p))
                                  for p in st.pairs)))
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
                                                           st.verify, self.log)
        self.man["complete"] = ndone == len(self.man["views"]) and not self.env_todo
        self.total = len(self.man["views"])
        self.todo = [v for v in self.man["views"] if not v["done"]]
        if st.verify:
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
        size = exr.image_size(self.env_path)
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
            with blender_cameras.environment_render(sc, self.box["center"], w):
                render.render_to_exr(sc, tmp, self.settings.quiet)
            rgba, _, meta = exr.read_render(tmp, depth=False)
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
        exr_writer.write_environment(self.env_path, rgba, attrs)
        self.env_s = time.time() - t0
        self.env_todo = False
        self.log("cslf capture: environment map done in %.2f s: %s" % (self.env_s, self.env_path))

    # -- one view --------------------------------------------------------------------------
    def render_view(self, v):
        sc = self.scene
        p = geometry.view_camera(self.box, self.grids, v["m"], v["i"], v["j"], v["n"])
        blender_cameras.set_view_camera(sc, self.cam, p, self.clip_start, self.clip_end)
        t0 = time.time()
        render.render_to_exr(sc, self.tmp_blender, self.settings.quiet)
        t1 = time.time()
        rgba, planar, meta = exr.read_render(self.tmp_blender)
        f = ray_factor_grid(self.box, self.grids, v["m"], v["i"], v["j"], v["n"], self.W)
        depth = to_ray_depth(planar, f)
        attrs = dict(meta)
        attrs.update({"cslf.view": v["name"], "cslf.m": v["m"], "cslf.i": v["i"],
                      "cslf.j": v["j"], "cslf.n": v["n"],
                      "cslf.depth": "ray distance from the sample point"})
        self._wrote(v, exr_writer.write_view(os.path.join(self.outdir, v["file"]), rgba, depth,
                                             self.settings.depth_type, attrs))
        t2 = time.time()
        cr = parse_blender_time(meta.get("cycles.ViewLayer.render_time"))
        cs = parse_blender_time(meta.get("cycles.ViewLayer.synchronization_time"))
        ct = parse_blender_time(meta.get("cycles.ViewLayer.total_time"))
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
        if self.settings.max_views is not None and self.rendered >= self.settings.max_views:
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
        for batch in tiled_views.views_in_batches(self.todo, self.grids, self.W,
                                                  self.tiled.gap):
            if self._stop():
                return
            if self.settings.max_views is not None:
                batch = batch[:self.settings.max_views - self.rendered]
            for v in self.render_batch(batch):
                yield v

    # -- the tiled path (tiled_camera.py) --------------------------------------------------
    def _tiled_camera(self):
        """The tiled path's camera (--camera-path tiled, or auto where this Blender has
        custom cameras), else None (the per-view loop)."""
        if self.settings.camera_path == "per-view":
            return None
        ok, why = tiled_camera.available()
        if not ok:
            if self.settings.camera_path == "tiled":
                raise CaptureError("--camera-path tiled: %s; use --camera-path per-view" % why)
            self.log("cslf capture: camera path: per-view (one render per view: %s)" % why)
            return None
        t = tiled_camera.TiledCamera(self.scene, self.box, self.grids, self.W,
                                     self.clip_start, self.clip_end)
        self.log("cslf capture: camera path: tiled (an OSL custom camera renders up to %d "
                 "views of a face pair side by side, %d px apart, in one render)"
                 % (max(1, (tiled_views.MAX_IMAGE_WIDTH + t.gap) // (self.W + t.gap)), t.gap))
        return t

    def render_batch(self, views):
        """One render of views (tiled_views.views_in_batches), then each view's EXR; yields
        each view once its file is written."""
        sc = self.scene
        self.tiled.set_batch(views)
        t0 = time.time()
        render.render_to_exr(sc, self.tmp_blender, self.settings.quiet)
        t1 = time.time()
        rgba, hit, position, meta = tiled_views.read_blender_exr(self.tmp_blender)
        tiles = self.tiled.split(rgba, hit, position, views)
        k = len(views)
        cr = parse_blender_time(meta.get("cycles.ViewLayer.render_time"))
        cs = parse_blender_time(meta.get("cycles.ViewLayer.synchronization_time"))
        ct = parse_blender_time(meta.get("cycles.ViewLayer.total_time"))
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
            self._wrote(v, exr_writer.write_view(os.path.join(self.outdir, v["file"]), px, depth,
                                                 self.settings.depth_type, attrs))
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
                    % (done, self.total, v["name"], rate, format_eta(eta)))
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

    def _bake_view(self):
        """The view transform as a table, where the players' OpenColorIO cannot build it
        (baked_view.py): with the complete capture, so that a full disk stops the views first."""
        cm = self.man["render"]["colour_management"]
        cm["baked_view"] = baked_view.write(self.outdir, cm, self.log)
        if cm["baked_view"] is not None:
            self.log("cslf capture: the view transform '%s' (config profile %s) is baked into "
                     "%s for players with OpenColorIO %d.%d (%s, %.2g codes from it)"
                     % (cm["view_transform"], cm.get("ocio_profile_version"), baked_view.FILE,
                        baked_view.PLAYER_OCIO[0], baked_view.PLAYER_OCIO[1],
                        cm["baked_view"]["baked_with"], cm["baked_view"]["probe_error_codes"]))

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
            blender_cameras.remove_camera_object(self.cam)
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
        complete = ndone == self.total and not self.env_todo
        if complete:
            self._bake_view()
        self.man["complete"] = complete
        t = dict(self.man.get("timing") or {})
        if self.env_s is not None:
            t["environment_s"] = round(self.env_s, 3)
        t["render_wall_s"] = round(t.get("render_wall_s", 0.0) + wall, 3)
        t["cycles_render_s"] = round(t.get("cycles_render_s", 0.0)
                                     + self.stats["cycles_render_s"], 3)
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


def _v(x):
    return "(%s)" % ", ".join("%.4g" % c for c in x)


def _size(lo, hi):
    return " x ".join("%.3g" % (hi[k] - lo[k]) for k in range(3))
