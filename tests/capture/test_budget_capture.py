"""Headless Blender tests of the capture (label 'blender'): capture --budget: the pilot, the plan
and the capture.

Run one group:  /usr/bin/python3 -m unittest -v test_budget_capture.Budget   (from tests/capture)
Needs Blender 3.4+ on PATH (or $BLENDER) and OpenImageIO + numpy in this Python.
"""
import json
import math
import os
import re
import shutil
import sys
import tempfile
import unittest


from blender_helpers import CLI, build_scene, capture, read_exr, run
from cslf_capture import budget as bg
from cslf_capture import geometry as g
from cslf_capture import manifest as mf


class Budget(unittest.TestCase):
    """--budget on the elongated marker_long scene: the pilot (OUT/pilot/), its
    measurements, the planner's choice in the manifest, the printed table, a rerun that
    renders nothing, the refusals, --pilot-only and shards that agree."""

    BUDGET = "150KB"
    # denoised where the build can (4.5, 5.0): the pilot must not be, whatever the capture is
    ARGS = ["--box", "tight", "--samples", "2", "--seed", "5", "--denoise", "auto"]

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="cslf_budget_")
        cls.blend = os.path.join(cls.tmp, "long.blend")
        build_scene("marker_long", cls.blend)
        cls.out = os.path.join(cls.tmp, "cap")
        cls.proc = capture(cls.blend, cls.out, "--budget", cls.BUDGET, *cls.ARGS)
        print("\n" + "\n".join(line for line in cls.proc.stdout.splitlines()
                               if line.startswith("cslf capture:  ") or "budget" in line))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_choice_is_the_planners(self):
        man = mf.read(os.path.join(self.out, "manifest.json"))
        self.assertTrue(man["complete"])
        rec = man["budget"]
        self.assertEqual(rec["bytes"], 150000)
        self.assertEqual(rec["pilot"], "pilot")
        half = man["box"]["half_extents"]
        for h, want in zip(half, (1.02, 0.27, 0.52)):
            self.assertAlmostEqual(h, want, places=5)
        # the planner, run here on the recorded measurements, chooses what was captured
        p = bg.plan(half, rec["measurements"], rec["bytes"])
        self.assertEqual(p["choice"], rec["choice"])
        self.assertEqual(man["face_samples"], p["choice"]["face_samples"])
        self.assertEqual(man["spatial_resolution"], p["choice"]["W"])
        self.assertEqual(man["angular_resolution"], p["choice"]["angular_resolution"])
        self.assertEqual(man["angular_resolution"], max(max(x) for x in man["face_samples"]))
        self.assertEqual(rec["predicted_error"], p["predicted_error"])
        self.assertEqual(rec["why"], p["why"])
        size = bg.light_field_bytes(man["face_samples"], man["spatial_resolution"])
        self.assertEqual(size, rec["predicted_bytes"])
        self.assertLessEqual(size, rec["bytes"])
        self.assertEqual(man["total_views"], bg.view_count(man["face_samples"]))
        self.assertEqual(len(man["views"]), man["total_views"])
        # the views: the chosen size, the capture's own samples and denoising (not the pilot's)
        v = man["views"][-1]
        px, spec = read_exr(os.path.join(self.out, v["file"]))
        self.assertEqual((spec.width, spec.height), (man["spatial_resolution"],) * 2)
        self.assertEqual(spec.get_string_attribute("cycles.ViewLayer.samples"), "2")
        self.assertEqual(man["render"]["cycles"]["samples"], 2)
        self.assertEqual(man["render"]["denoising"]["mode"], "auto")
        self.assertIn("sample grids: %s (chosen by --budget, N = %d, W = %d); %d views"
                      % (g.grids_text(man["face_samples"]), man["angular_resolution"],
                         man["spatial_resolution"], man["total_views"]), self.proc.stdout)

    def test_pilot(self):
        pilot = os.path.join(self.out, "pilot")
        pm = mf.read(os.path.join(pilot, "manifest.json"))
        self.assertTrue(pm["complete"])
        man = mf.read(os.path.join(self.out, "manifest.json"))
        self.assertEqual(pm["box"], man["box"])  # the box the capture uses
        self.assertEqual(pm["face_samples"], [[1, 2], [1, 2], [4, 2], [4, 2], [4, 1], [4, 1]])
        self.assertEqual(pm["spatial_resolution"], 16)
        self.assertEqual(pm["render"]["cycles"]["samples"], bg.PILOT_SAMPLES)
        # raw: a denoiser smooths a 16 x 16 view's texture away before the planner sees it
        self.assertEqual(pm["render"]["denoising"], {"mode": "off", "denoised": False})
        self.assertFalse(pm["render"]["cycles"]["use_denoising"])
        self.assertIsNone(pm["budget"])
        self.assertEqual(len(os.listdir(os.path.join(pilot, "views"))), 140)
        _, spec = read_exr(os.path.join(pilot, pm["views"][0]["file"]))
        self.assertEqual(spec.get_string_attribute("cycles.ViewLayer.samples"),
                         str(bg.PILOT_SAMPLES))
        # the recorded measurements are those of the pilot's EXRs (measured again here)

        def channels(m, i, j, n):
            px, spec = read_exr(os.path.join(pilot, "views", mf.view_name(m, i, j, n) + ".exr"))
            return px, list(spec.channelnames)

        def load(*view):
            return channels(*view)[0][:, :, :3]

        def load_depth(*view):  # measured through the depth, as the capture does
            px, names = channels(*view)
            return px[:, :, names.index("Z")]
        again = bg.measure(pm["box"]["half_extents"], pm["face_samples"], 16, load, load_depth)
        rec = man["budget"]["measurements"]
        self.assertTrue(rec["aligned"])
        for key in ("g_u", "g_v", "d"):
            for a, b in zip(again[key], rec[key]):
                self.assertAlmostEqual(a, b, delta=1e-9 * max(1.0, abs(b)), msg=key)
            self.assertTrue(all(math.isfinite(x) and x >= 0 for x in rec[key]), rec[key])
        self.assertEqual(rec["g_u_from"][:2], ["v", "v"])  # +X/-X: one sample along u
        self.assertEqual(rec["g_v_from"][4:], ["u", "u"])  # +Z/-Z: one sample along v
        self.assertGreater(max(rec["g_u"] + rec["g_v"]), 0.0)
        self.assertGreater(max(rec["d"]), 0.0)
        with open(os.path.join(pilot, "plan.json")) as f:
            self.assertEqual(json.load(f)["budget"], man["budget"])

    def test_table_printed(self):
        man = mf.read(os.path.join(self.out, "manifest.json"))
        out = self.proc.stdout
        for line in bg.table(man["budget"]):
            self.assertIn("cslf capture: " + line + "\n", out)
        for f in range(6):
            nu, nv = man["face_samples"][f]
            self.assertRegex(out, r"cslf capture:   %s .* %3d x %-3d" %
                             (re.escape(g.face_name(f)), nu, nv))
        self.assertIn("W = %d, N = %d" % (man["spatial_resolution"], man["angular_resolution"]),
                      out)
        self.assertIn("of the budget 150,000 bytes", out)
        self.assertIn("why: W = %d: " % man["spatial_resolution"], out)
        self.assertIn("not in the budget: the environment map", out)
        self.assertIn("pilot: rendered 140 views", out)

    def test_rerun_reuses_the_pilot_and_the_plan(self):
        man = mf.read(os.path.join(self.out, "manifest.json"))
        pilot_view = os.path.join(self.out, "pilot", "views", "m2_i3_j1_n0.exr")
        main_view = os.path.join(self.out, man["views"][0]["file"])
        t = [os.stat(pilot_view).st_mtime_ns, os.stat(main_view).st_mtime_ns,
             os.stat(os.path.join(self.out, "pilot", "plan.json")).st_mtime_ns]
        p = capture(self.blend, self.out, "--budget", self.BUDGET, *self.ARGS)
        self.assertNotIn("rendered", p.stdout)
        self.assertIn("pilot: resuming: 140 of 140 views already done", p.stdout)
        self.assertIn("budget: reusing the plan in %s" % os.path.join(self.out, "manifest.json"),
                      p.stdout)
        self.assertNotIn("measured the pilot", p.stdout)
        self.assertIn("resuming: %d of %d views already done" % ((man["total_views"],) * 2),
                      p.stdout)
        self.assertIn("why: ", p.stdout)  # the table again
        self.assertEqual([os.stat(pilot_view).st_mtime_ns, os.stat(main_view).st_mtime_ns,
                          os.stat(os.path.join(self.out, "pilot", "plan.json")).st_mtime_ns], t)
        again = mf.read(os.path.join(self.out, "manifest.json"))
        self.assertEqual(again["budget"], man["budget"])
        self.assertTrue(again["complete"])

    def test_refusals(self):
        for extra, want in ((["--angular", "4"], "cannot be given with --angular"),
                            (["--spatial", "16", "--face-samples", "uniform"],
                             "cannot be given with --face-samples"),
                            (["--pairs=0:1"], "cannot be given with --pairs")):
            p = capture(self.blend, os.path.join(self.tmp, "refused"), "--budget", "1MB",
                        *extra, check=False)
            self.assertEqual(p.returncode, 1, extra)
            self.assertIn("cslf capture: error: --budget chooses the sample grids (and W, "
                          "unless --spatial gives it) itself: it " + want, p.stderr)
        p = capture(self.blend, os.path.join(self.tmp, "refused"), "--budget", "1MB",
                    "--spatial", "20", check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("--spatial 20 with --budget: W must be a multiple of 8", p.stderr)
        p = capture(self.blend, os.path.join(self.tmp, "refused"), "--pilot-only", check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("--pilot-only needs --budget", p.stderr)
        p = capture(self.blend, os.path.join(self.tmp, "refused"), "--budget", "12 parsecs",
                    check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("bad --budget '12 parsecs': expected a size such as 400MB", p.stderr)
        p = capture(self.blend, os.path.join(self.tmp, "refused"), "--budget", "1KB",
                    check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("too small", p.stderr)
        self.assertIn("needs 1,200 bytes", p.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "refused")))  # nothing ran
        # another budget into the capture: refused before the pilot or the plan changes
        plan = os.path.join(self.out, "pilot", "plan.json")
        t = os.stat(plan).st_mtime_ns
        p = capture(self.blend, self.out, "--budget", "300KB", *self.ARGS, check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("other settings (budget.bytes: 150000 != 300000)", p.stderr)
        self.assertEqual(os.stat(plan).st_mtime_ns, t)
        # a capture without --budget into it, and --budget into a capture without one
        p = capture(self.blend, self.out, "--box", "tight", "--samples", "2", "--seed", "5",
                    "--denoise", "auto", check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("other settings", p.stderr)
        self.assertIn("budget: {'bytes': 150000, 'spatial': None} != None", p.stderr)
        plain = os.path.join(self.tmp, "plain")
        capture(self.blend, plain, "--angular", "1", "--spatial", "8", "--samples", "1")
        p = capture(self.blend, plain, "--budget", self.BUDGET, check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("other settings (budget: None != {'bytes': 150000})", p.stderr)
        self.assertFalse(os.path.exists(os.path.join(plain, "pilot")))

    def test_given_w(self):
        # --budget with --spatial W: the capture at that W on the grids planned for it, the
        # W in the plan; the same budget at another W into it is refused
        out = os.path.join(self.tmp, "w24")
        capture(self.blend, out, "--budget", self.BUDGET, "--spatial", "24", *self.ARGS)
        man = mf.read(os.path.join(out, "manifest.json"))
        self.assertTrue(man["complete"])
        rec = man["budget"]
        self.assertEqual((rec["spatial"], rec["choice"]["W"], man["spatial_resolution"]),
                         (24, 24, 24))
        p = bg.plan(man["box"]["half_extents"], rec["measurements"], rec["bytes"], 24)
        self.assertEqual(man["face_samples"], p["choice"]["face_samples"])
        self.assertLessEqual(rec["predicted_bytes"], 150000)
        self.assertIn("W = 24 as --spatial gives it", rec["why"])
        p = capture(self.blend, out, "--budget", self.BUDGET, "--spatial", "32", *self.ARGS,
                    check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("other settings (budget.spatial: 24 != 32)", p.stderr)

    def test_pilot_only_then_shards(self):
        out = os.path.join(self.tmp, "farm")
        # a pilot killed half way resumes like any capture
        p = capture(self.blend, out, "--budget", self.BUDGET, *self.ARGS, "--pilot-only",
                    env={"CSLF_CAPTURE_KILL_AFTER": "30"}, check=False)
        self.assertIn(p.returncode, (-9, 137), p.stderr)
        p = capture(self.blend, out, "--budget", self.BUDGET, *self.ARGS, "--pilot-only")
        self.assertIn("pilot: resuming: 30 of 140 views already done", p.stdout)
        self.assertIn("pilot: rendered 110 views", p.stdout)
        self.assertIn("--pilot-only: stopping after the plan", p.stdout)
        self.assertEqual(sorted(os.listdir(out)), ["pilot"])  # no capture yet
        with open(os.path.join(out, "pilot", "plan.json")) as f:
            plan = json.load(f)["budget"]
        whole = mf.read(os.path.join(self.out, "manifest.json"))
        # the same scene and seed: the same pilot, the same plan as the whole capture's
        self.assertEqual(plan["choice"], whole["budget"]["choice"])
        for k in (1, 2):
            p = capture(self.blend, out, "--budget", self.BUDGET, *self.ARGS, "--shard",
                        "%d/2" % k)
            self.assertIn("budget: reusing the plan in %s"
                          % os.path.join(out, "pilot", "plan.json"), p.stdout)
            self.assertNotIn("pilot: rendered", p.stdout)
        m1 = mf.read(os.path.join(out, "manifest_shard1of2.json"))
        m2 = mf.read(os.path.join(out, "manifest_shard2of2.json"))
        self.assertEqual(m1["budget"], m2["budget"])
        self.assertEqual(mf.settings_diff(m1, m2), [])
        merged = os.path.join(self.tmp, "merged")
        run([sys.executable, CLI, "merge", out, "-o", merged])
        mm = mf.read(os.path.join(merged, "manifest.json"))
        self.assertTrue(mm["complete"])
        self.assertEqual(mf.settings_diff(mm, whole), [])
        self.assertEqual(mm["budget"]["choice"], whole["budget"]["choice"])
        pack = os.environ.get("CSLF_PACK")
        if pack:
            f = os.path.join(self.tmp, "budget.cslf")
            p = run([pack, merged, "-o", f])
            print("\n" + p.stdout.strip())
            self.assertIn("sample grids: %s" % g.grids_text(mm["face_samples"]), p.stdout)
            info = run([pack, "info", f]).stdout
            payload = int(re.search(r"payload bytes: (\d+)", info).group(1))
            depth = int(re.search(r"^depth: .*, (\d+) bytes$", info, re.M).group(1))  # any codec
            print("packed: payload %d + depth %d bytes, budget %d" % (payload, depth,
                                                                      mm["budget"]["bytes"]))
            self.assertLessEqual(payload + depth, mm["budget"]["bytes"])


if __name__ == "__main__":
    unittest.main()
