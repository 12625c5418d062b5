"""The capture's bake of a view 2.1 can build too, for the C++ test that holds it to lib's own
bake (tests/core/display_lut_test.cpp, BakedViewOfTheCaptureIsLibsLattice): run with a Python
that has PyOpenColorIO (an official build's environment, .venv/bpy-5.0/bin/python
tests/capture/baked_view_fixture.py CONFIG.ocio OUT.json), it bakes AgX of Blender 5.0's config
on a 9-point lattice with blender_capture/cslf_capture/baked_view.py and writes the table.
tests/core/fixtures/baked_view_agx_5.0.json is its output with PyOpenColorIO 2.4.2."""
import hashlib
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "blender_capture"))
import PyOpenColorIO  # noqa: E402
from cslf_capture import baked_view as bv  # noqa: E402

EDGE = 9


def main():
    config, out = sys.argv[1:3]
    table, low, high, probe = bv.bake(config, "sRGB", "AgX", "None", 1.0, edge=EDGE)
    with open(config, "rb") as f:
        sha = hashlib.sha256(f.read()).hexdigest()
    doc = {"baked_with": "PyOpenColorIO " + PyOpenColorIO.__version__, "config_sha256": sha,
           "display": "sRGB", "view": "AgX", "look": "None", "gamma": 1.0, "edge": EDGE,
           "low_stops": low, "high_stops": high,
           "values": [[round(float(c), 7) for c in v] for v in table]}
    with open(out, "w") as f:
        f.write(json.dumps(doc).replace("], [", "],\n [") + "\n")


main()
