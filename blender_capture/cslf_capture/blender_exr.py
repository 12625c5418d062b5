"""Reading the multilayer EXR Blender writes for one render (no bpy): its passes by name.

Blender names a pass's channels LAYER.PASS.CHANNEL ("ViewLayer.Depth.Z"); 5.0 may write one
EXR part per pass, earlier builds one part. Rows come top to bottom, values as float32.
"""

import numpy as np

try:
    import OpenImageIO as oiio
except ImportError:  # pragma: no cover - the capture checks for it first (render.need_oiio)
    oiio = None


class ExrError(Exception):
    pass


def _read_all_parts(path):
    """(channel names, H x W x C pixels, the first part's spec) of every part of the EXR."""
    inp = oiio.ImageInput.open(path)
    if inp is None:
        raise ExrError("cannot read %s: %s" % (path, oiio.geterror()))
    first = inp.spec()
    names, planes, part = [], [], 0
    while inp.seek_subimage(part, 0):
        spec = inp.spec()
        if (spec.width, spec.height) != (first.width, first.height):
            break  # not a pass of this image
        px = inp.read_image(oiio.FLOAT)
        if px is None:
            raise ExrError("cannot read %s: %s" % (path, inp.geterror()))
        names += list(spec.channelnames)
        planes.append(px.reshape(spec.height, spec.width, spec.nchannels))
        part += 1
    inp.close()
    return names, np.concatenate(planes, axis=2), first


def _channel(names, pass_name, chan):
    for k, n in enumerate(names):
        parts = n.split(".")
        if len(parts) >= 2 and parts[-1] == chan and parts[-2] == pass_name:
            return k
    raise ExrError("Blender's EXR lacks a %s.%s channel (has %s)" % (pass_name, chan, names))


def read_passes(path, passes):
    """({pass: H x W x len(channels) array, or H x W for one channel}, metadata) for passes,
    {name: channels}, e.g. {"Combined": "RGBA", "Depth": "Z"}; metadata: Cycles' render
    statistics (cycles.*) and RenderTime."""
    names, px, spec = _read_all_parts(path)
    out = {}
    for name, channels in passes.items():
        idx = [_channel(names, name, c) for c in channels]
        out[name] = px[:, :, idx[0]] if len(idx) == 1 else px[:, :, idx]
    meta = {a.name: a.value for a in spec.extra_attribs
            if a.name.startswith("cycles.") or a.name == "RenderTime"}
    return out, meta
