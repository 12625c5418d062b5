"""Reading EXR files with OpenImageIO (no bpy): the one place that opens them.

Blender's multilayer render (its passes by name; 5.0 may write one EXR part per pass,
earlier builds one part), a view's channels, an image's size. Rows come top to bottom, values
as float32. Writing: exr_writer.py.
"""

import os

from .errors import CaptureError

try:
    import numpy as np
    import OpenImageIO as oiio
except ImportError:  # pragma: no cover - the merge on a Python without them
    np = oiio = None


def need_oiio():
    if oiio is None:
        raise CaptureError("the OpenImageIO Python module is missing in Blender's Python "
                           "(Debian: apt-get install python3-openimageio)")


def _open(path):
    """An oiio.ImageInput on path, or a CaptureError saying why it cannot be read."""
    need_oiio()
    inp = oiio.ImageInput.open(path)
    if inp is None:
        raise CaptureError("cannot read %s: %s"
                           % (path, oiio.geterror().replace("\n", " ").strip()))
    return inp


def image_size(path):
    """(width, height) of an image file, or None when it is missing or unreadable."""
    if not os.path.exists(path):
        return None
    try:
        inp = _open(path)
    except CaptureError:
        return None
    spec = inp.spec()
    inp.close()
    return spec.width, spec.height


def read_image(path):
    """(channel names, H x W x C float32 pixels, the first part's spec) of every part of an
    EXR of one size (a multilayer render's passes, or a view's one part)."""
    inp = _open(path)
    try:
        first = inp.spec()
        names, planes, part = [], [], 0
        while inp.seek_subimage(part, 0):
            spec = inp.spec()
            if (spec.width, spec.height) != (first.width, first.height):
                break  # not a pass of this image
            px = inp.read_image(oiio.FLOAT)
            if px is None:
                raise CaptureError("cannot read the pixels of %s: %s"
                                   % (path, inp.geterror().replace("\n", " ").strip()))
            names += list(spec.channelnames)
            planes.append(np.asarray(px).reshape(spec.height, spec.width, spec.nchannels))
            part += 1
    finally:
        inp.close()
    return names, np.concatenate(planes, axis=2), first


def read_channels(path, channels):
    """H x W x len(channels) float32 pixels of those channels (by name, e.g. "RGB")."""
    names, px, _ = read_image(path)
    lacking = [c for c in channels if c not in names]
    if lacking:
        raise CaptureError("%s lacks the channel(s) %s (it has %s)"
                           % (path, ", ".join(lacking), names))
    return px[:, :, [names.index(c) for c in channels]]


def _pass_channel(names, pass_name, chan):
    """Index of Blender's LAYER.PASS.CHANNEL ("ViewLayer.Depth.Z") in names."""
    for k, n in enumerate(names):
        parts = n.split(".")
        if len(parts) >= 2 and parts[-1] == chan and parts[-2] == pass_name:
            return k
    raise CaptureError("Blender's EXR lacks a %s.%s channel (has %s)" % (pass_name, chan, names))


def read_passes(path, passes):
    """({pass: H x W x len(channels) array, or H x W for one channel}, metadata) of Blender's
    multilayer EXR for passes, {name: channels}, e.g. {"Combined": "RGBA", "Depth": "Z"};
    metadata: Cycles' render statistics (cycles.*) and RenderTime."""
    names, px, spec = read_image(path)
    out = {}
    for name, channels in passes.items():
        idx = [_pass_channel(names, name, c) for c in channels]
        out[name] = px[:, :, idx[0]] if len(idx) == 1 else px[:, :, idx]
    meta = {a.name: a.value for a in spec.extra_attribs
            if a.name.startswith("cycles.") or a.name == "RenderTime"}
    return out, meta


def read_render(path, depth=True):
    """(rgba H x W x 4, planar depth H x W or None with depth=False, metadata) of one
    ordinary render."""
    passes, meta = read_passes(path, {"Combined": "RGBA", "Depth": "Z"} if depth
                               else {"Combined": "RGBA"})
    return passes["Combined"], passes.get("Depth"), meta
