#!/usr/bin/env python3
"""What the view transform costs per frame (issue 14): cslf-render's frame time with the
transform against without it, per interpolation mode, at one size, in the same run.

    python3 bench/display_cost.py [--light-field FILE] [--view-transform AgX] [--ocio-config C]
        [--render BIN ...] [--repeats 3] [--size 1024] [--frames 5]

Without --light-field it renders the analytic glossy scene stored as bc1 (N = 8, W = 64).
Each repeat runs every binary given (--render, e.g. an older build beside this one) without
and with the transform, interleaved so that a change of load hits both; a run's frame time is
cslf-render's median of --frames; the table shows each binary's fastest run per mode of each,
and their ratio, with the machine's load average before and after.
"""
import argparse
import json
import os
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MODES = ["NNI", "LI", "BLI", "BCI", "CBSI", "DBLI", "DCBSI", "EBLI"]


def frame_times(render, source, modes, size, frames, colour):
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "report.json")
        cmd = [render] + source + ["--orbit", "1", "--size", str(size), "--frames", str(frames),
                                   "--interp"] + modes + ["-o", d, "--json", out] + colour
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        with open(out) as f:
            return {r["mode"]: r["wall_ms"] for r in json.load(f)["results"]}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--light-field", help=".cslf file (default: the analytic glossy scene, bc1)")
    p.add_argument("--view-transform", default="AgX")
    p.add_argument("--ocio-config", help="OpenColorIO config (default: Blender's found)")
    p.add_argument("--render", action="append", metavar="[LABEL=]BIN",
                   help="cslf-render binaries, each optionally labelled (default: build's)")
    p.add_argument("--modes", nargs="+", default=MODES)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--size", type=int, default=1024)
    p.add_argument("--frames", type=int, default=5)
    a = p.parse_args()
    renders = a.render or [os.path.join(ROOT, "build", "bin", "cslf-render")]
    labels = {r: (r.split("=", 1)[0] if "=" in r else os.path.relpath(r)) for r in renders}
    paths = {r: r.split("=", 1)[-1] for r in renders}
    source = ([a.light_field] if a.light_field else
              ["--analytic", "glossy", "--codec", "bc1", "--angular", "8", "--spatial", "64"])
    with_colour = ["--view-transform", a.view_transform]
    if a.ocio_config:
        with_colour += ["--ocio-config", a.ocio_config]
    without = ["--view-transform", "none"]
    load_before = os.getloadavg()
    best = {}  # (binary, transform?) -> mode -> fastest median
    for _ in range(a.repeats):
        for r in renders:
            for key, colour in ((False, without), (True, with_colour)):
                times = frame_times(paths[r], source, a.modes, a.size, a.frames, colour)
                for m, t in times.items():
                    slot = best.setdefault((r, key), {})
                    slot[m] = min(t, slot.get(m, float("inf")))
    load_after = os.getloadavg()
    print("load average %.2f %.2f %.2f before, %.2f %.2f %.2f after; %d x %d, %s, fastest of %d "
          "runs of the median of %d frames" % (*load_before, *load_after, a.size, a.size,
                                               a.view_transform, a.repeats, a.frames))
    header = "| mode |" + "".join(" %s ms without | with | ratio |" % labels[r] for r in renders)
    print(header)
    print("|---|" + "---:|---:|---:|" * len(renders))
    for m in a.modes:
        row = "| %s |" % m
        for r in renders:
            off, on = best[(r, False)][m], best[(r, True)][m]
            row += " %.1f | %.1f | %.2f |" % (off, on, on / off)
        print(row)


if __name__ == "__main__":
    main()
