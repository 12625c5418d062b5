"""One Cycles render into a temporary multilayer EXR (Blender side).

The capture, the environment map and the truth renders all render this way: Blender writes
the render result (every pass) to an EXR that exr.read_passes reads back.
"""

import contextlib
import ctypes
import os
import sys

import bpy

from . import manifest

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


def render_to_exr(scene, path, quiet=True):
    """Render the scene's camera with Cycles and save the result, all passes, to path."""
    with quiet_stdout(quiet):
        bpy.ops.render.render(write_still=False)
        bpy.data.images["Render Result"].save_render(path, scene=scene)


def blender_build():
    """This Blender's version and build (manifest.blender_build), as the manifest records it."""
    h = bpy.app.build_hash
    return manifest.blender_build(bpy.app.version_string,
                                  h.decode() if isinstance(h, bytes) else str(h))
