"""The limits the capture shares with the C++ (no bpy): N, W and the environment map's width.

Their one definition is lib/limits.json, from which CMake generates cslf/limits.h. The add-on
package carries a copy beside this file (blender_capture/extension_source.py puts it there);
in a checkout it is read from lib/. One check per limit, used by the command line, the add-on
and the manifest reader.
"""

import json
import os

from .errors import CaptureError

_HERE = os.path.dirname(os.path.realpath(__file__))  # a linked add-on: the checkout
_CANDIDATES = (os.path.join(_HERE, "limits.json"),
               os.path.join(_HERE, os.pardir, os.pardir, "lib", "limits.json"))


def _load():
    for path in _CANDIDATES:
        if os.path.exists(path):
            with open(path) as f:
                return json.load(f)
    raise CaptureError("limits.json is missing: neither %s nor %s exists"
                       % tuple(os.path.normpath(p) for p in _CANDIDATES))


_LIMITS = _load()

MIN_ANGULAR = int(_LIMITS["angular"]["min"])
MAX_ANGULAR = int(_LIMITS["angular"]["max"])
MIN_SPATIAL = int(_LIMITS["spatial"]["min"])
MAX_SPATIAL = int(_LIMITS["spatial"]["max"])
MIN_ENVIRONMENT_WIDTH = int(_LIMITS["environment_width"]["min"])
MAX_ENVIRONMENT_WIDTH = int(_LIMITS["environment_width"]["max"])
ENVIRONMENT_WIDTH_STEP = int(_LIMITS["environment_width"]["multiple_of"])


def check_angular(n, name="--angular"):
    """N as an int, or a CaptureError naming the option (name) and the range."""
    n = int(n)
    if not MIN_ANGULAR <= n <= MAX_ANGULAR:
        raise CaptureError("%s must be %d..%d (the packer's limit), not %d"
                           % (name, MIN_ANGULAR, MAX_ANGULAR, n))
    return n


def check_spatial(w, name="--spatial"):
    """W as an int, or a CaptureError naming the option (name) and the range."""
    w = int(w)
    if not MIN_SPATIAL <= w <= MAX_SPATIAL:
        raise CaptureError("%s must be %d..%d (a view must fit one texture layer), not %d"
                           % (name, MIN_SPATIAL, MAX_SPATIAL, w))
    return w


def check_environment_width(w, name="--environment-size"):
    """The environment map's width as an int, or a CaptureError naming the option (name)."""
    w = int(w)
    if (w < MIN_ENVIRONMENT_WIDTH or w > MAX_ENVIRONMENT_WIDTH
            or w % ENVIRONMENT_WIDTH_STEP):
        raise CaptureError("%s must be even, %d..%d (the height is half the width; %d is the "
                           "packer's limit), not %d"
                           % (name, MIN_ENVIRONMENT_WIDTH, MAX_ENVIRONMENT_WIDTH,
                              MAX_ENVIRONMENT_WIDTH, w))
    return w
