"""Unit tests of the capture without Blender: each view file's size and checksum, reading a view
back, a full disk (integrity.py).

python3 -m unittest -v test_integrity   (from tests/capture)
"""
import errno
import json
import os
import shutil
import subprocess
import tempfile
import unittest

import unit_helpers  # noqa: F401 - puts cslf_capture on sys.path
from cslf_capture import exr
from cslf_capture import geometry as g
from cslf_capture import integrity
from cslf_capture import manifest as mf


def write_view(path, W=4, value=0.5, z=2.0):
    """A real view EXR (R, G, B, A half, Z float), as the capture writes it."""
    import numpy as np
    import OpenImageIO as oiio
    spec = oiio.ImageSpec(W, W, 5, oiio.HALF)
    spec.channelnames = ("R", "G", "B", "A", "Z")
    spec.channelformats = (oiio.TypeDesc(oiio.HALF),) * 4 + (oiio.TypeDesc(oiio.FLOAT),)
    spec.attribute("compression", "zip")
    data = np.full((W, W, 5), value, dtype=np.float32)
    data[:, :, 3] = 1.0
    data[:, :, 4] = z
    out = oiio.ImageOutput.create(path)
    assert out.open(path, spec) and out.write_image(data), oiio.geterror()
    out.close()
    return integrity.file_record(path)


@unittest.skipIf(exr.oiio is None, "needs OpenImageIO and numpy in this Python "
                 "(Debian: python3-openimageio python3-numpy)")
class Integrity(unittest.TestCase):
    """Views' size and CRC-32 records, read-back, the merge's checks, a full disk."""

    def _capture(self, d, shard=None, W=4):
        box = g.fit_box((-1, -1, -1), (1, 1, 1))
        man = mf.new_manifest(box, 1, W, "float", {"cycles": {"samples": 1}},
                              {"file": "a.blend", "sha256": "00"}, shard)
        os.makedirs(os.path.join(d, "views"), exist_ok=True)
        for k, v in enumerate(man["views"]):
            integrity.set_record(v, write_view(os.path.join(d, v["file"]), W, 0.01 * k))
            v["done"] = True
        man["complete"] = True
        mf.write_atomic(os.path.join(d, mf.manifest_name(man["shard"])), man)
        return man

    def test_record_is_zlib_crc32_and_size(self):
        with tempfile.TemporaryDirectory() as t:
            p = os.path.join(t, "x")
            with open(p, "wb") as f:
                f.write(b"123456789")
            self.assertEqual(integrity.file_record(p), (9, 0xCBF43926))  # the CRC-32 check value

    def test_resume_checks_sizes_and_verify_reads_back(self):
        with tempfile.TemporaryDirectory() as t:
            man = self._capture(t)
            old = {v["name"]: v for v in man["views"]}
            views = {v["name"]: os.path.join(t, v["file"]) for v in man["views"]}
            names = sorted(views)
            with open(views[names[0]], "wb") as f:
                f.write(b"7 bytes")                       # overwritten
            with open(views[names[1]], "r+b") as f:
                f.truncate(40)                            # truncated
            os.remove(views[names[2]])                    # deleted
            with open(views[names[3]], "r+b") as f:       # same size, other bytes
                f.seek(-3, 2)
                f.write(b"\x5a\x5a\x5a")
            # a view with no record (finished after the manifest's last write)
            del old[names[4]]["bytes"], old[names[4]]["crc32"]
            fresh = json.loads(json.dumps(man))
            logs = []
            done, damaged, unrec = integrity.check_views(fresh, t, old, False, logs.append)
            self.assertEqual(sorted(n for n, _ in damaged), names[:2])
            self.assertIn("the file is 7 bytes, the manifest records", dict(damaged)[names[0]])
            self.assertEqual((done, unrec), (27, 1))
            self.assertFalse(os.path.exists(views[names[0]]))  # removed: rendered again
            rec = {v["name"]: v for v in fresh["views"]}
            self.assertEqual((rec[names[4]]["bytes"], rec[names[4]]["crc32"]),
                             integrity.file_record(views[names[4]]))
            self.assertTrue(rec[names[3]]["done"])  # the size matches: found by --verify only
            done, damaged, _ = integrity.check_views(fresh, t, rec, True, logs.append)
            self.assertEqual([n for n, _ in damaged], [names[3]])
            self.assertIn("CRC-32", damaged[0][1])
            self.assertEqual(done, 26)
            # a file that is whole but holds NaN colour: found on read-back
            write_view(views[names[5]], 4, float("nan"))
            del rec[names[5]]["bytes"], rec[names[5]]["crc32"]
            _, damaged, _ = integrity.check_views(fresh, t, rec, False, logs.append)
            self.assertEqual([n for n, _ in damaged], [names[5]])
            self.assertIn("NaN/Inf value(s) in channel R", damaged[0][1])

    def test_merge_reads_the_shards_views_back(self):
        with tempfile.TemporaryDirectory() as t:
            a, b = os.path.join(t, "a"), os.path.join(t, "b")
            m1 = self._capture(a, {"k": 1, "m": 2})
            self._capture(b, {"k": 2, "m": 2})
            bad = os.path.join(a, m1["views"][0]["file"])
            with open(bad, "r+b") as f:
                f.truncate(10)
            with self.assertRaises(mf.ManifestError) as cm:
                mf.merge([a, b], os.path.join(t, "out"), log=lambda s: None)
            e = str(cm.exception)
            self.assertIn("1 of them damaged", e)
            self.assertIn(bad, e)
            self.assertIn("shard(s) 1/2 again with --verify", e)
            self.assertFalse(os.path.exists(os.path.join(t, "out", "manifest.json")))
            # another good copy of the view (a re-queued task's) is taken instead
            c = os.path.join(t, "c")
            self._capture(c, {"k": 1, "m": 2})
            logs = []
            out = mf.merge([a, b, c], os.path.join(t, "out"), log=logs.append)
            self.assertTrue(out["complete"])
            self.assertTrue(any("damaged" in s and bad in s for s in logs), logs)
            for v in out["views"]:
                self.assertEqual((v["bytes"], v["crc32"]),
                                 integrity.file_record(os.path.join(t, "out", v["file"])))

    def test_full_disk_leaves_the_manifest_as_it_was(self):
        if os.geteuid() != 0 or not shutil.which("mount"):
            self.skipTest("needs root to mount a small tmpfs")
        with tempfile.TemporaryDirectory() as t:
            r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", t],
                               stderr=subprocess.PIPE, text=True)
            if r.returncode != 0:
                self.skipTest("cannot mount a tmpfs here: %s" % r.stderr.strip())
            try:
                path = os.path.join(t, "manifest.json")
                mf.write_atomic(path, {"format": "cslf-capture", "small": True})
                with open(path) as f:
                    before = f.read()
                with self.assertRaises(mf.ManifestError) as cm:
                    mf.write_atomic(path, {"format": "cslf-capture", "big": "x" * 200000})
                e = str(cm.exception)
                self.assertIn("no space left", e)
                self.assertIn(t, e)
                self.assertRegex(e, r"has \d+ bytes.* free")
                self.assertIsInstance(cm.exception.__cause__, OSError)
                self.assertEqual(cm.exception.__cause__.errno, errno.ENOSPC)
                with open(path) as f:
                    self.assertEqual(f.read(), before)
                self.assertEqual(os.listdir(t), ["manifest.json"])  # no temporary left
            finally:
                subprocess.run(["umount", t])


if __name__ == "__main__":
    unittest.main()


if __name__ == "__main__":
    unittest.main()
