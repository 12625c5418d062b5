"""Headless Blender tests of the capture (label 'blender'): resume, shards, merge, damaged views, a
full disk, a killed capture.

Run one group:  /usr/bin/python3 -m unittest -v test_reliability.Reliability   (from tests/capture)
Needs Blender 3.4+ on PATH (or $BLENDER) and OpenImageIO + numpy in this Python.
"""
import glob
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np

from blender_helpers import BLENDER, CLI, build_scene, capture, read_exr, run
from cslf_capture import integrity
from cslf_capture import manifest as mf


def assert_records_match(tc, outdir, man):
    """Every view of man is done, with the size and CRC-32 of its file on disk."""
    for v in man["views"]:
        tc.assertTrue(v["done"], v["name"])
        tc.assertEqual((v.get("bytes"), v.get("crc32")),
                       integrity.file_record(os.path.join(outdir, v["file"])), v["name"])


class Reliability(unittest.TestCase):
    """Resume after a killed run, settings mismatch, shards and merge, nothing visible."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="cslf_cap_")
        cls.blend = os.path.join(cls.tmp, "marker.blend")
        build_scene("marker", cls.blend)
        cls.args = ["--angular", "2", "--spatial", "16", "--samples", "2", "--seed", "7"]

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_resume_after_kill(self):
        out = os.path.join(self.tmp, "resume")
        p = capture(self.blend, out, *self.args, env={"CSLF_CAPTURE_KILL_AFTER": "25"},
                    check=False)
        self.assertIn(p.returncode, (-9, 137), p.stderr)  # SIGKILL
        man = mf.read(os.path.join(out, "manifest.json"))
        self.assertFalse(man["complete"])
        self.assertEqual(len(man["views"]), 120)
        first = sorted(glob.glob(os.path.join(out, "views", "*.exr")))
        self.assertEqual(len(first), 25)
        mtimes = {f: os.stat(f).st_mtime_ns for f in first}
        # the 25 views came after the manifest's last write (every 15 s): no record of them
        killed = {v["name"]: v for v in mf.read(os.path.join(out, "manifest.json"))["views"]}
        self.assertFalse(any(integrity.has_record(v) for v in killed.values()))
        p = capture(self.blend, out, *self.args)
        # read back whole once (checksum, channels, finite values), then recorded
        self.assertIn("resuming: 25 view(s) without a checksum in the manifest (finished after "
                      "its last write) read back and recorded", p.stdout)
        self.assertIn("resuming: 25 of 120 views already done", p.stdout)
        self.assertIn("rendered 95 views", p.stdout)
        for f, t in mtimes.items():
            self.assertEqual(os.stat(f).st_mtime_ns, t, "%s was rendered again" % f)
        man = mf.read(os.path.join(out, "manifest.json"))
        self.assertTrue(man["complete"])
        self.assertEqual(len(glob.glob(os.path.join(out, "views", "*"))), 120)
        assert_records_match(self, out, man)
        # nothing left: a third run renders nothing
        p = capture(self.blend, out, *self.args)
        self.assertNotIn("rendered", p.stdout)
        # other settings into the same directory: a clear error
        p = capture(self.blend, out, "--angular", "2", "--spatial", "16", "--samples", "3",
                    "--seed", "7", check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("cslf capture: error:", p.stderr)
        self.assertIn("other settings", p.stderr)
        self.assertIn("samples", p.stderr)

    def test_damaged_views_are_rendered_again(self):
        """Overwritten (7 bytes), truncated or deleted: the same command renders only those
        again; the same size with other bytes: --verify. The packer refuses each with the
        command that repairs it. The capture then packs."""
        out = os.path.join(self.tmp, "damaged")
        args = ["--angular", "1", "--spatial", "8", "--samples", "1", "--seed", "5"]
        capture(self.blend, out, *args)
        man = mf.read(os.path.join(out, "manifest.json"))
        assert_records_match(self, out, man)
        path = {v["name"]: os.path.join(out, v["file"]) for v in man["views"]}
        names = sorted(path)
        over, trunc, gone, flip = names[3], names[11], names[20], names[27]
        with open(path[over], "wb") as f:
            f.write(b"garbage")
        with open(path[trunc], "r+b") as f:
            f.truncate(os.path.getsize(path[trunc]) // 2)
        size = os.path.getsize(path[flip])
        with open(path[flip], "r+b") as f:
            f.seek(size // 2)
            b = f.read(1)
            f.seek(size // 2)
            f.write(bytes([b[0] ^ 0x20]))
        pack = os.environ.get("CSLF_PACK")
        if pack:
            p = run([pack, out, "-o", os.path.join(self.tmp, "damaged.cslf")], check=False)
            self.assertEqual(p.returncode, 1, p.stdout)
            self.assertIn("damaged view: the file is 7 bytes, the manifest records", p.stderr)
            self.assertIn(path[over], p.stderr)
            self.assertIn("to repair: ./cslf capture %s -o %s --angular 1 --spatial 8 --samples 1 "
                          "--seed 5 --verify" % (self.blend, out), p.stderr)
            self.assertFalse(os.path.exists(os.path.join(self.tmp, "damaged.cslf")))
        os.remove(path[gone])
        if pack:
            p = run([pack, out, "-o", os.path.join(self.tmp, "damaged.cslf")], check=False)
            self.assertEqual(p.returncode, 1, p.stdout)
            self.assertIn("%s: view image is missing; to repair: ./cslf capture" % path[gone],
                          p.stderr)
        before = {n: os.stat(f) for n, f in path.items() if os.path.exists(f)}
        p = capture(self.blend, out, *args)
        over_file = man["views"][[v["name"] for v in man["views"]].index(over)]["file"]
        self.assertIn("%s: damaged view: the file is 7 bytes, the manifest records" % over_file,
                      p.stdout)
        self.assertIn("damaged view: the file is %d bytes" % (before[trunc].st_size), p.stdout)
        self.assertIn("resuming: 27 of 30 views already done; 2 damaged view(s) to render again",
                      p.stdout)
        self.assertIn("rendered 3 views", p.stdout)
        self.assertIn("30 of 30 views done (complete)", p.stdout)
        for n, st in before.items():
            again = os.stat(path[n])
            if n in (over, trunc):  # written again (a freed inode number may come back)
                self.assertNotEqual((again.st_ino, again.st_mtime_ns, again.st_size),
                                    (st.st_ino, st.st_mtime_ns, st.st_size), n)
            else:  # not rendered again
                self.assertEqual((again.st_ino, again.st_mtime_ns), (st.st_ino, st.st_mtime_ns), n)
        # the flipped byte keeps the size: the packer finds it by its CRC-32, --verify repairs it
        if pack:
            p = run([pack, out, "-o", os.path.join(self.tmp, "damaged.cslf")], check=False)
            self.assertEqual(p.returncode, 1, p.stdout)
            self.assertIn("%s: damaged view: its CRC-32 is" % path[flip], p.stderr)
            self.assertIn("--verify", p.stderr)
        p = capture(self.blend, out, *args, "--verify")
        self.assertIn("damaged view: its CRC-32 is", p.stdout)
        self.assertIn("--verify: read back 30 view file(s): 29 good, 1 damaged", p.stdout)
        self.assertIn("rendered 1 views", p.stdout)
        man = mf.read(os.path.join(out, "manifest.json"))
        self.assertTrue(man["complete"])
        assert_records_match(self, out, man)
        again = os.stat(path[flip])  # written again: a freed inode number may come back
        self.assertNotEqual((again.st_ino, again.st_mtime_ns), (before[flip].st_ino,
                                                                before[flip].st_mtime_ns))
        # --verify on a sound capture renders nothing
        p = capture(self.blend, out, *args, "--verify")
        self.assertIn("30 good, 0 damaged", p.stdout)
        self.assertNotIn("rendered", p.stdout)
        if pack:
            run([pack, out, "-o", os.path.join(self.tmp, "damaged.cslf")])

    def test_two_writers_on_one_folder(self):
        """A farm re-queues a task while its first worker still runs: two identical captures
        into one folder at once. Today's behaviour, held: both finish, no view is lost, the
        manifest is complete, its records match the files (the last to finish records again
        the views the other replaced), no temporary is left, and it packs."""
        out = os.path.join(self.tmp, "two")
        args = ["--angular", "1", "--spatial", "8", "--samples", "1", "--seed", "4"]
        cmd = [BLENDER, "-b", "--factory-startup", self.blend, "--python-exit-code", "1",
               "--python", CLI, "--", "capture", "-o", out] + args
        procs = [subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                 for _ in range(2)]
        outs = [p.communicate() for p in procs]
        for p, (o, e) in zip(procs, outs):
            self.assertEqual(p.returncode, 0, e[-2000:])
            self.assertIn("30 of 30 views done (complete)", o)
        man = mf.read(os.path.join(out, "manifest.json"))
        self.assertTrue(man["complete"])
        self.assertEqual(len(man["views"]), 30)
        assert_records_match(self, out, man)
        self.assertEqual(sorted(os.listdir(os.path.join(out, "views"))),
                         sorted(os.path.basename(v["file"]) for v in man["views"]))
        # and the view transform's table where the config needs one (Blender 5.0: both bake
        # the same bytes, each renamed into place)
        baked = ["baked_view.f32"] if man["render"]["colour_management"]["baked_view"] else []
        self.assertEqual(sorted(os.listdir(out)), baked + ["manifest.json", "views"])
        pack = os.environ.get("CSLF_PACK")
        if pack:
            run([pack, out, "-o", os.path.join(self.tmp, "two.cslf")])

    def test_full_disk(self):
        """A capture into a file system that fills up stops with an error naming the folder
        and its free space, leaves no half-written view or temporary and the manifest whole;
        once space is freed the same command resumes to a complete capture (only the missing
        views rendered) that packs. Root only: it mounts a small tmpfs."""
        if os.geteuid() != 0 or not shutil.which("mount"):
            self.skipTest("needs root to mount a small tmpfs")
        mnt = os.path.join(self.tmp, "small")
        os.makedirs(mnt)
        # 8 MiB: once freed, room for Blender 5.0's baked view table too (3.3 MB)
        r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=8m", "tmpfs", mnt],
                           stderr=subprocess.PIPE, text=True)
        if r.returncode != 0:
            self.skipTest("cannot mount a tmpfs here: %s" % r.stderr.strip())
        try:
            filler = os.path.join(mnt, "filler")
            with open(filler, "wb") as f:  # leave 48 KiB: the manifest and a few views fit
                f.write(b"\0" * (shutil.disk_usage(mnt).free - 48 * 1024))
            out = os.path.join(mnt, "cap")
            args = ["--angular", "1", "--spatial", "8", "--samples", "1", "--seed", "6"]
            p = capture(self.blend, out, *args, check=False)
            self.assertEqual(p.returncode, 1, p.stdout[-2000:])
            self.assertIn("cslf capture: error: no space left on the device: the file system of "
                          "%s" % out, p.stderr)
            self.assertRegex(p.stderr, r"has \d+ bytes( \([\d.]+ KiB\))? free")
            self.assertIn("run the same command again: it resumes", p.stderr)
            self.assertNotIn("Traceback", p.stderr)
            # no temporary, no half-written view; the manifest is whole and not complete
            hidden = [f for d in (out, os.path.join(out, "views")) for f in os.listdir(d)
                      if f.startswith(".")]
            self.assertEqual(hidden, [])
            man = mf.read(os.path.join(out, "manifest.json"))
            self.assertFalse(man["complete"])
            written = sorted(os.listdir(os.path.join(out, "views")))
            self.assertGreater(len(written), 0)
            self.assertLess(len(written), 30)
            for f in written:
                self.assertIsNone(integrity.content_problem(os.path.join(out, "views", f), 8,
                                                            ["R", "G", "B", "A", "Z"]), f)
            stats = {f: os.stat(os.path.join(out, "views", f)).st_ino for f in written}
            os.remove(filler)
            p = capture(self.blend, out, *args)
            self.assertIn("rendered %d views" % (30 - len(written)), p.stdout)
            man = mf.read(os.path.join(out, "manifest.json"))
            self.assertTrue(man["complete"])
            assert_records_match(self, out, man)
            for f, ino in stats.items():
                self.assertEqual(os.stat(os.path.join(out, "views", f)).st_ino, ino, f)
            pack = os.environ.get("CSLF_PACK")
            if pack:
                run([pack, out, "-o", os.path.join(self.tmp, "full.cslf")])
        finally:
            subprocess.run(["umount", mnt])

    def test_shards_union_is_whole(self):
        whole = os.path.join(self.tmp, "whole")
        # the per-view loop: a view's pixels do not depend on which views share its render
        # (the tiled path's do: its shards agree statistically, test TiledCamera)
        args = list(self.args) + ["--camera-path", "per-view"]
        capture(self.blend, whole, *args)
        a, b = os.path.join(self.tmp, "sa"), os.path.join(self.tmp, "sb")
        capture(self.blend, a, *args, "--shard", "1/3")
        capture(self.blend, a, *args, "--shard", "2/3")
        capture(self.blend, b, *args, "--shard", "3/3")
        sets = []
        for d, k in ((a, 1), (a, 2), (b, 3)):
            m = mf.read(os.path.join(d, "manifest_shard%dof3.json" % k))
            self.assertTrue(m["complete"])
            sets.append({v["name"] for v in m["views"]})
        self.assertEqual(len(sets[0] & sets[1]) +
                         len(sets[0] & sets[2]) +
                         len(sets[1] & sets[2]), 0)
        # a missing shard: merge fails
        p = run([sys.executable, CLI, "merge", b, "-o", os.path.join(self.tmp, "bad")], check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("missing", p.stderr)
        merged = os.path.join(self.tmp, "merged")
        run([sys.executable, CLI, "merge", a, b, "-o", merged])
        mm = mf.read(os.path.join(merged, "manifest.json"))
        mw = mf.read(os.path.join(whole, "manifest.json"))
        self.assertTrue(mm["complete"])
        self.assertEqual(mf.settings_diff(mm, mw), [])
        self.assertEqual([v["name"] for v in mm["views"]], [v["name"] for v in mw["views"]])
        same = 0
        for v in mw["views"]:
            p1, _ = read_exr(os.path.join(whole, v["file"]))
            p2, _ = read_exr(os.path.join(merged, v["file"]))
            self.assertEqual(p1.shape, p2.shape)
            same += bool(np.array_equal(p1, p2))
        # Cycles with a fixed seed is deterministic on the CPU: the shards' pixels are the
        # whole capture's pixels
        self.assertEqual(same, len(mw["views"]))

    def test_nothing_visible(self):
        blend = os.path.join(self.tmp, "empty.blend")
        build_scene("empty", blend)
        p = capture(blend, os.path.join(self.tmp, "empty"), *self.args, check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("cslf capture: error: nothing in scene", p.stderr)
        self.assertIn("visible to camera rays", p.stderr)


if __name__ == "__main__":
    unittest.main()
