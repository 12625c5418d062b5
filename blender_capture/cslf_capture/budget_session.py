"""capture --budget SIZE (Blender side): the pilot capture, its plan, then the capture.

docs/capture.md, "Budget"; the measurements and the planner are budget.py's (no bpy).
"""

import functools
import json
import os
import sys
import time

from . import budget, exr, manifest
from .capture_session import Capture
from .errors import CaptureError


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

    def __init__(self, scene, outdir, settings, log=None, progress=None, command=None):
        """settings: a CaptureSettings with budget_bytes set; the rest as Capture's."""
        self.scene = scene
        self.outdir = os.path.abspath(outdir)
        self.settings = settings
        self.command = command
        self.budget_bytes = settings.budget_bytes
        self.budget_spatial = settings.budget_spatial
        self.log = log or (lambda s: (print(s), sys.stdout.flush()))
        self.progress = progress or self.log
        self.pilot_dir = os.path.join(self.outdir, budget.PILOT_DIR)
        self.plan_path = os.path.join(self.pilot_dir, budget.PLAN_FILE)
        self.man_path = os.path.join(self.outdir, manifest.manifest_name(settings.shard_record))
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
            if not isinstance(ob, dict) or ob.get("bytes") != self.budget_bytes or \
                    ob.get("spatial") != self.budget_spatial:
                diff = ("budget.bytes: %r != %r" % (ob.get("bytes"), self.budget_bytes)
                        if isinstance(ob, dict) and ob.get("bytes") != self.budget_bytes else
                        "budget.spatial: %r != %r" % (ob.get("spatial"), self.budget_spatial)
                        if isinstance(ob, dict) else
                        "budget: %r != %r" % (ob, {"bytes": self.budget_bytes}))
                raise CaptureError(
                    "%s holds a capture with other settings (%s); use another -o directory or "
                    "the same settings to resume" % (self.man_path, diff))
            self.stored = ob
        self.log("cslf capture: --budget %s: first a pilot capture into %s (proportional "
                 "grids, N = %d along the box's longest side, W = %d, %d samples, not "
                 "denoised)"
                 % (budget.format_size(self.budget_bytes), self.pilot_dir, budget.PILOT_N,
                    budget.PILOT_W, self.settings.pilot_samples))
        self._samples_before = self.scene.cycles.samples
        # the pilot: proportional grids of N = PILOT_N, W = PILOT_W, no environment map, and
        # the per-view loop: a view's pixels do not depend on which views share its render, so
        # a resumed pilot measures what a whole one does, and every farm node's plan is the same.
        # Never denoised: on 16 x 16 views the denoiser smooths away the texture the planner
        # measures (the glossy example's plan fell to W = 16) and costs 10 times the render.
        pilot_settings = self.settings.replace(
            angular=budget.PILOT_N, spatial=budget.PILOT_W, samples=self.settings.pilot_samples,
            face_samples="proportional", shard=None, max_views=None, pairs=None,
            environment="never", environment_size=1024, camera_path="per-view",
            denoise="off", budget_bytes=None, budget_spatial=None, pilot_only=False)
        self.pilot = Capture(self.scene, self.pilot_dir, pilot_settings, log=self._pilot_log,
                             progress=self._pilot_progress)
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
        if self.settings.pilot_only:
            self.log("cslf capture: --pilot-only: stopping after the plan (%s); the same "
                     "command without --pilot-only (or its shards) captures it"
                     % self.plan_path)
            return
        if self.cancelled:
            return
        ch = self.record["choice"]
        # a fresh Cycles session for the capture: the pilot's had other samples and size
        self.scene.render.use_persistent_data = False
        main_settings = self.settings.replace(
            angular=ch["angular_resolution"], spatial=ch["W"],
            grids=tuple(tuple(x) for x in ch["face_samples"]), plan=self.record,
            budget_bytes=None, budget_spatial=None, pilot_only=False)
        self.main = Capture(self.scene, self.outdir, main_settings, log=self.log,
                            progress=self.progress, command=self.command)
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
                    "samples": self.settings.pilot_samples, "face_samples": pman["face_samples"],
                    "box_half_extents": list(half)}
        if self.stored is not None:
            self.log("cslf capture: budget: reusing the plan in %s" % self.man_path)
            return self.stored
        for attempt in (0, 1):
            old = self._read_plan(pman, settings)
            if old is not None and old["bytes"] == self.budget_bytes and \
                    old.get("spatial") == self.budget_spatial:
                self.log("cslf capture: budget: reusing the plan in %s" % self.plan_path)
                return old
            t0 = time.time()
            if old is not None:
                meas = {k: old["measurements"][k] for k in old["measurements"] if k != "faces"}
                self.log("cslf capture: budget: planning for this budget from the "
                         "measurements in %s (its plan was for %s%s)"
                         % (self.plan_path, budget.format_size(old["bytes"]),
                            "" if old.get("spatial") is None else
                            " at W = %d" % old["spatial"]))
            else:
                @functools.lru_cache(maxsize=None)  # each view's file read once
                def channels(m, i, j, n):
                    name = manifest.view_file(manifest.view_name(m, i, j, n))
                    return exr.read_channels(os.path.join(self.pilot_dir, name), "RGBZ")

                def load(m, i, j, n):
                    return channels(m, i, j, n)[:, :, :3]

                def load_depth(m, i, j, n):  # the player's default with depth: DBLI
                    return channels(m, i, j, n)[:, :, 3]
                meas = budget.measure(half, pman["face_samples"], budget.PILOT_W, load,
                                      load_depth)
            p = budget.plan(half, meas, self.budget_bytes, self.budget_spatial)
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
