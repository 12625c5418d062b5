"""What the bench scripts share: where the programs are, the interpolation modes, how depth
is packed, and logging and running commands."""

import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(os.environ.get("CSLF_BUILD", os.path.join(ROOT, "build")), "bin")
PAPER_MODES = ["NNI", "LI", "BLI", "BCI", "CBSI"]
DEPTH_MODES = ["D" + m
               for m in PAPER_MODES]  # depth-corrected (lib/include/cslf/depth_correction.h)
EDGE_MODES = ["EBLI"]  # edge-aware (lib/include/cslf/edge_aware.h)
MODES = PAPER_MODES + DEPTH_MODES + EDGE_MODES
# Depth is packed as BC4 at W/2 (--depth bc4-half, cslf-pack's default): 1/8 byte per colour
# texel, a quarter of bc1's own size. The paper's modes do not read it, so their memory is the
# colour payload alone.
DEPTH = "bc4-half"
# The two-parallel-plane light field (Levoy and Hanrahan's light slab) the cube is compared
# with: one face pair of the same box, front (-Y, the side the camera paths look in from) to
# back, with all of the cube's memory: N' = ceil(sqrt(30) N) samples per side of the front face.
TWO_PLANE_PAIRS = "-Y:+Y"
TWO_PLANE_MODES = ["BLI", "DBLI"]
BACKGROUND = "0,0,0"  # the Cornell box's world is black; comparisons composite over it
TIGHT_MODES = ["BLI", "CBSI", "DBLI"]  # the tight box against the cube


def log(msg):
    print("cslf bench: " + msg, flush=True)


def run(cmd, live=False, **kw):
    """Runs a command, echoing it; raises with its output on failure. live: on a terminal the
    command writes to it (captures and truth renders show their own progress line) and
    returns no output."""
    log("$ " + " ".join(cmd))
    if live and sys.stdout.isatty():
        if subprocess.run(cmd, **kw).returncode != 0:
            raise SystemExit("cslf bench: command failed: %s" % " ".join(cmd))
        return ""
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **kw)
    if p.returncode != 0:
        sys.stderr.write(p.stdout)
        raise SystemExit("cslf bench: command failed (exit %d): %s" % (p.returncode, " ".join(cmd)))
    return p.stdout
