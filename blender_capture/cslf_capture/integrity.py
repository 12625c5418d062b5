"""Each view file's size and checksum, reading a view back, and a full disk.

The manifest records per view `bytes` (the EXR file's size) and `crc32` (CRC-32, IEEE, of
all its bytes; zlib.crc32, as cslf::crc32 in the packer) when the view is written. Resume
compares every finished view's size with its record (cheap: one stat); `capture --verify`,
`--merge` and views without a record (finished after the manifest's last write, e.g. before
a SIGKILL) are read back: checksum, size, channels and finite values. Docs: docs/capture.md,
"Damaged views".

Plain Python (no bpy); the read-back of the pixels needs OpenImageIO and numpy (Blender's
Python has them; without them only the size and checksum are checked).
"""

import errno
import os
import shutil
import zlib

from . import exr
from .errors import CaptureError
from .exr import np


def file_record(path, bufsize=1 << 20):
    """(size in bytes, CRC-32) of a file's bytes."""
    crc, n = 0, 0
    with open(path, "rb") as f:
        while True:
            b = f.read(bufsize)
            if not b:
                break
            crc = zlib.crc32(b, crc)
            n += len(b)
    return n, crc & 0xFFFFFFFF


def has_record(v):
    return isinstance(v.get("bytes"), int) and isinstance(v.get("crc32"), int)


def set_record(v, rec):
    v["bytes"], v["crc32"] = int(rec[0]), int(rec[1])


def drop_record(v):
    v.pop("bytes", None)
    v.pop("crc32", None)


def stat_key(path):
    """What changes when a file is replaced (inode, size, mtime), or None when it is missing."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        return None
    return st.st_ino, st.st_size, st.st_mtime_ns


def size_problem(v, path):
    """None when the view file exists with the size its record says (or it has no record),
    else what is wrong."""
    try:
        size = os.path.getsize(path)
    except FileNotFoundError:
        return "the file is missing"
    if has_record(v) and size != v["bytes"]:
        return "the file is %d bytes, the manifest records %d" % (size, v["bytes"])
    return None


def expected_channels(man):
    img = man.get("image") or {}
    return list(img.get("channels") or ["R", "G", "B", "A"])


def content_problem(path, width, channels, height=None):
    """None when the EXR reads back whole with these channels, width x height pixels (height
    None: width), finite colour and depth that is not NaN or negative (+inf: nothing hit),
    else what is wrong. Without OpenImageIO: None (not checked)."""
    if exr.oiio is None:
        return None
    height = width if height is None else height
    try:
        names, px, _ = exr.read_image(path)
    except CaptureError as e:
        return str(e)
    if px.shape[:2] != (height, width):
        return "it is %d x %d pixels, the manifest says %d x %d" % (
            px.shape[1], px.shape[0], width, height)
    lacking = [c for c in channels if c not in names]
    if lacking:
        return "it lacks the channel(s) %s (it has %s)" % (",".join(lacking), ",".join(names))
    for c in channels:
        x = px[:, :, names.index(c)]
        bad = np.isnan(x) | (x < 0) if c == "Z" else ~np.isfinite(x)
        if bad.any():
            y, xx = np.argwhere(bad)[0]
            return "%d %s value(s) in channel %s (first at x=%d y=%d)" % (
                int(bad.sum()), "NaN or negative" if c == "Z" else "NaN/Inf", c, xx, y)
    return None


def read_back(v, path, width, channels):
    """Read a view file back in full: (problem or None, (bytes, crc32) of the file). The
    checksum is compared with the view's record when it has one."""
    try:
        rec = file_record(path)
    except FileNotFoundError:
        return "the file is missing", None
    if has_record(v):
        if rec[0] != v["bytes"]:
            return "the file is %d bytes, the manifest records %d" % (rec[0], v["bytes"]), rec
        if rec[1] != v["crc32"]:
            return ("its CRC-32 is %08x, the manifest records %08x (same size: corrupted)"
                    % (rec[1], v["crc32"])), rec
    return content_problem(path, width, channels), rec


def check_views(man, outdir, old, verify=False, log=print):
    """Set each view's done flag and record for a resume: a view is done when its file
    exists, has the size its record (from `old`: name -> the old manifest's view) says, and,
    with verify or when it has no record, reads back whole (read_back). A damaged view file
    is removed (it will be rendered again; a file that exists stays a complete one). Returns
    (done, damaged: [(name, problem)], read back: number of views without a record that were
    read back and recorded)."""
    width = int(man["spatial_resolution"])
    channels = expected_channels(man)
    done, damaged, unrecorded = 0, [], 0
    for v in man["views"]:
        path = os.path.join(outdir, v["file"])
        ov = old.get(v["name"]) or {}
        orec = (ov["bytes"], ov["crc32"]) if has_record(ov) and ov.get("done", True) else None
        drop_record(v)
        if orec is not None:
            set_record(v, orec)
        if not os.path.exists(path):
            v["done"] = False
            drop_record(v)
            continue
        if has_record(v) and not verify:
            problem = size_problem(v, path)
        else:
            unrecorded += not has_record(v)
            problem, rec = read_back(v, path, width, channels)
            if problem is None:
                set_record(v, rec)
        if problem is None:
            v["done"] = True
            done += 1
            continue
        damaged.append((v["name"], problem))
        log("cslf capture: %s: damaged view: %s: rendering it again" % (v["file"], problem))
        try:
            os.remove(path)
        except FileNotFoundError:
            pass
        v["done"] = False
        drop_record(v)
    return done, damaged, unrecorded


# -- a full disk -------------------------------------------------------------------------

def free_bytes(path):
    d = path if os.path.isdir(path) else os.path.dirname(path) or "."
    try:
        return shutil.disk_usage(d).free
    except OSError:
        return None


def is_disk_full(exc, path, low=1 << 20):
    """Whether exc (raised while writing under path) comes from a full file system: ENOSPC or
    EDQUOT, or any failure while less than `low` bytes are free there."""
    for e in (exc, getattr(exc, "__cause__", None), getattr(exc, "__context__", None)):
        if isinstance(e, OSError) and e.errno in (errno.ENOSPC, errno.EDQUOT):
            return True
    free = free_bytes(path)
    return free is not None and free < low


def fmt_bytes(n):
    if n is None:
        return "unknown"
    for unit, k in (("GiB", 1 << 30), ("MiB", 1 << 20), ("KiB", 1 << 10)):
        if n >= k:
            return "%d bytes (%.1f %s)" % (n, n / k, unit)
    return "%d bytes" % n


def disk_full_message(folder, what):
    return ("no space left on the device: the file system of %s has %s free; %s was not written "
            "(no half-written file is left, and the manifest is the last complete one). Free "
            "some space and run the same command again: it resumes"
            % (folder, fmt_bytes(free_bytes(folder)), what))


def remove_quietly(path):
    try:
        os.remove(path)
    except OSError:
        pass
