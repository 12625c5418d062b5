"""Writing the capture's EXR files atomically with OpenImageIO (no bpy).

A view (R, G, B, A half, Z half or float) and the environment map (R, G, B float),
ZIP-compressed, go to a temporary name that is read back whole and then renamed, so an
existing file is always complete.
"""

import json
import os

import numpy as np

from . import integrity
from .errors import CaptureError, DiskFullError
from .exr import oiio

HALF_MAX = 65504.0
FLOAT_MAX = float(np.finfo(np.float32).max)


def _set_attributes(spec, attrs):
    for k, v in attrs.items():
        if isinstance(v, bool):
            v = int(v)
        if isinstance(v, (list, tuple)):
            v = json.dumps(list(v))
        spec.attribute(k, v)


def write_view(path, rgba, depth, depth_type, attrs):
    """Write R, G, B, A (half) and Z (half or float) with ZIP compression, atomically.
    Returns the file's (size in bytes, CRC-32), for the manifest."""
    h, w = depth.shape
    spec = oiio.ImageSpec(w, h, 5, oiio.HALF)
    spec.channelnames = ("R", "G", "B", "A", "Z")
    zt = oiio.FLOAT if depth_type == "float" else oiio.HALF
    spec.channelformats = (oiio.TypeDesc(oiio.HALF),) * 4 + (oiio.TypeDesc(zt),)
    spec.attribute("compression", "zip")
    _set_attributes(spec, attrs)
    data = np.empty((h, w, 5), dtype=np.float32)
    # HALF holds at most 65504: clamp rather than write inf; Cycles' rare NaN become 0
    data[:, :, :4] = np.clip(np.nan_to_num(rgba, nan=0.0, posinf=HALF_MAX, neginf=-HALF_MAX),
                             -HALF_MAX, HALF_MAX)
    data[:, :, 4] = depth
    return _write_atomically(path, spec, data)


def write_environment(path, rgb, attrs):
    """Write R, G, B (float) with ZIP compression, row 0 the top row, atomically."""
    h, w = rgb.shape[:2]
    spec = oiio.ImageSpec(w, h, 3, oiio.FLOAT)
    spec.channelnames = ("R", "G", "B")
    spec.attribute("compression", "zip")
    _set_attributes(spec, attrs)
    data = np.ascontiguousarray(
        np.nan_to_num(rgb[:, :, :3].astype(np.float32), nan=0.0, posinf=FLOAT_MAX,
                      neginf=-FLOAT_MAX))
    _write_atomically(path, spec, data)


def _write_atomically(path, spec, data):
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
