"""What the capture's unit tests (no Blender) share: the path to cslf_capture, two boxes and
a comparison of vectors."""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "blender_capture"))

CUBE = {"center": (0.5, -2.0, 3.0), "half_extents": (1.5, 1.5, 1.5)}
RECT = {"center": (0.1, 0.2, -0.3), "half_extents": (2.0, 0.75, 0.4)}


def close(a, b, eps=1e-9):
    return all(abs(x - y) <= eps * max(1.0, abs(x), abs(y)) for x, y in zip(a, b))
