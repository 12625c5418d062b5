"""Headless entry point of the cslf capture.

  blender -b --factory-startup SCENE.blend --python blender_capture/capture_cli.py -- \
      capture -o DIR [--angular N] [--spatial W] [--samples S] [--shard K/M] \
      [--box cube|tight] [--box-object NAME] [--face-samples uniform|proportional] [--margin F] \
      [--depth half|float] [--denoise off|oidn|auto|scene] [--seed S] [--max-views K] \
      [--pairs M:N,...] [--environment auto|always|never] [--environment-size W] [--verbose]
      [--camera-path auto|tiled|per-view] [--verify]
      [--budget SIZE [--spatial W] [--pilot-samples S] [--pilot-only]]   (instead of
                                                  --angular, --face-samples; W: else planned)
  blender -b --factory-startup SCENE.blend --python blender_capture/capture_cli.py -- \
      truth --views VIEWS.json -o DIR [--samples S]
  python3 blender_capture/capture_cli.py merge DIR1 DIR2 ... -o DIR [--move]   (no Blender needed)

The first word may be left out (capture), and `--merge DIR...` is accepted for `merge DIR...`.
Any error: a message starting with 'cslf capture: error:' on stderr and exit status 1.
"""

import argparse
import os
import sys
import traceback

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

# bpy-free, so --help works anywhere
from cslf_capture import budget, limits  # noqa: E402
from cslf_capture.manifest import DENOISE_MODES  # noqa: E402

DENOISE_HELP = ("off (default): no denoising, whatever the scene says; oidn: OpenImageDenoise "
                "with albedo and normal passes (official builds; an error where the Blender "
                "has none); auto: oidn where the Blender has it, else off (said in the log); "
                "scene: the scene's own setting (recorded in the manifest)")


def parse(argv):
    if "--" in argv:
        argv = argv[argv.index("--") + 1:]
    elif "bpy" in sys.modules:
        argv = []
    else:
        argv = argv[1:]
    if argv and argv[0] == "--merge":
        argv = ["merge"] + argv[1:]
    if not argv or argv[0] not in ("capture", "truth", "merge"):
        argv = ["capture"] + argv
    p = argparse.ArgumentParser(prog="capture_cli.py")
    sub = p.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("capture")
    c.add_argument("-o", "--output", required=True)
    c.add_argument("--angular", type=int, default=None,
                   help="N: N x N samples per face (uniform), N along the box's longest side "
                        "(proportional); default 8")
    c.add_argument("--spatial", type=int, default=None,
                   help="W: W x W pixels per view; default 64 (with --budget: the plan's W, a "
                        "multiple of 8, its grids still planned; default: planned)")
    c.add_argument("--samples", type=int, default=None, help="Cycles samples (default: scene)")
    c.add_argument("--shard", default=None, help="K/M: render views with index %% M == K-1")
    c.add_argument("--box", choices=("cube", "tight"), default="tight",
                   help="tight (default): the scene's bounds on each axis, so a wide, flat or "
                        "tall scene does not pay for empty space; cube: the paper's cube around "
                        "them")
    c.add_argument("--face-samples", choices=("uniform", "proportional"), default=None,
                   help="each face's sample grid: uniform (N x N) or proportional to the "
                        "face's sides (N along the box's longest side, at least 1); default: "
                        "proportional with --box tight, uniform with --box cube")
    c.add_argument("--box-object", default=None, metavar="NAME",
                   help="fit the box to this object (an empty: the cube of its display size; "
                        "a mesh: its bounds) instead of everything camera rays can hit, e.g. "
                        "a subject on a large ground plane; --box and --margin still apply")
    c.add_argument("--margin", type=float, default=0.01,
                   help="margin on every side, fraction of the largest extent (default 0.01)")
    c.add_argument("--depth", choices=("half", "float"), default="float")
    c.add_argument("--denoise", choices=DENOISE_MODES, default="off", help=DENOISE_HELP)
    c.add_argument("--seed", type=int, default=None)
    c.add_argument("--max-views", type=int, default=None,
                   help="stop after rendering this many views (resume later)")
    c.add_argument("--pairs", default=None,
                   help="render only these ordered face pairs, e.g. -Y:+Y,3:2 (faces +X -X +Y "
                        "-Y +Z -Z or 0..5); the packer marks the others missing")
    c.add_argument("--environment", choices=("auto", "always", "never"), default="auto",
                   help="also render the world as an equirectangular environment map "
                        "(environment.exr): auto (default) only when the world is not one "
                        "uniform colour (an HDRI, a sky, a texture), always, never")
    c.add_argument("--environment-size", type=int, default=1024, metavar="W",
                   help="the environment map's width in pixels (even, %d..%d; height W/2; "
                        "default 1024)" % (limits.MIN_ENVIRONMENT_WIDTH,
                                           limits.MAX_ENVIRONMENT_WIDTH))
    c.add_argument("--budget", default=None, metavar="SIZE",
                   help="choose the faces' sample grids and W from a quick pilot capture "
                        "(DIR/pilot/) so that the packed light field (bc1, half-resolution "
                        "depth) fits SIZE: 400MB, 1.5GiB, 800KiB, or bytes (MB, GB = 10^6, "
                        "10^9; MiB, GiB = 2^20, 2^30); excludes --angular and "
                        "--face-samples; with --spatial W the grids only are planned")
    c.add_argument("--pilot-samples", type=int, default=None, metavar="S",
                   help="--budget: Cycles samples of the pilot's views (default %d; never "
                        "denoised)" % budget.PILOT_SAMPLES)
    c.add_argument("--pilot-only", action="store_true",
                   help="--budget: render (or reuse) the pilot, make the plan and stop (a "
                        "farm runs this once before the shards)")
    c.add_argument("--camera-path", choices=("auto", "tiled", "per-view"), default="auto",
                   help="tiled: many views per render through an OSL custom camera (Blender "
                        "4.5+); per-view: one render per view; auto "
                        "(default): tiled where this Blender can")
    c.add_argument("--verify", action="store_true",
                   help="read every finished view back (its checksum, channels and finite "
                        "values) and render again those that fail; without it a resume "
                        "compares each view's size with the manifest's record")
    c.add_argument("--verbose", action="store_true", help="show Blender's render output")
    t = sub.add_parser("truth")
    t.add_argument("--views", required=True)
    t.add_argument("-o", "--output", required=True)
    t.add_argument("--samples", type=int, default=None)
    t.add_argument("--denoise", choices=DENOISE_MODES, default="off", help=DENOISE_HELP)
    t.add_argument("--seed", type=int, default=None)
    t.add_argument("--aperture", type=float, default=0.0,
                   help="depth of field: a lens of this radius in metres (Cycles' own), as "
                        "cslf-render --aperture; needs --focus-distance")
    t.add_argument("--focus-distance", type=float, default=None,
                   help="depth of field: distance along the view to the plane in focus")
    t.add_argument("--verbose", action="store_true")
    m = sub.add_parser("merge")
    m.add_argument("dirs", nargs="+")
    m.add_argument("-o", "--output", required=True)
    m.add_argument("--move", action="store_true", help="move view files instead of copying")
    return p.parse_args(argv)


class Output:
    """The capture's lines on stdout. In a terminal (without --verbose) the per-view progress
    lines overwrite each other on one line, with the rate and ETA; any other line, and the
    end, move on to a new line. Elsewhere (a pipe, a log file, a farm) one line per view."""

    def __init__(self, verbose):
        self.inline = sys.stdout.isatty() and not verbose
        self.open = False  # a progress line is on screen, not yet ended

    def log(self, text):
        if self.open:
            sys.stdout.write("\n")
            self.open = False
        print(text)
        sys.stdout.flush()

    def progress(self, text):
        if not self.inline:
            return self.log(text)
        sys.stdout.write("\r" + text + "\x1b[K")  # erase what a longer line left
        sys.stdout.flush()
        self.open = True


OUTPUT = [None]  # the capture's Output, so that an error starts on a line of its own


def check_budget_options(a):
    """--budget's exclusions; returns the budget in bytes (None without --budget)."""
    from cslf_capture import budget
    from cslf_capture.errors import CaptureError
    if a.budget is None:
        for given, name in ((a.pilot_samples is not None, "--pilot-samples"),
                            (a.pilot_only, "--pilot-only")):
            if given:
                raise CaptureError("%s needs --budget" % name)
        return None
    clash = [name for given, name in ((a.angular is not None, "--angular"),
                                      (a.face_samples is not None, "--face-samples"),
                                      (a.pairs is not None, "--pairs")) if given]
    if clash:
        raise CaptureError("--budget chooses the sample grids (and W, unless --spatial gives "
                           "it) itself: it cannot be given with %s" % " or ".join(clash))
    return budget.check_budget(budget.parse_size(a.budget))


# Options that are not the capture's own (where, which part, how long, how loud): left out of
# the command the manifest records for the packer's repair hint.
_NOT_RECORDED = {"-o": 1, "--output": 1, "--shard": 1, "--max-views": 1, "--verify": 0,
                 "--verbose": 0, "--pilot-only": 0}


def recorded_command(argv):
    """The manifest's "command": the scene (as given to ./cslf capture: $CSLF_SCENE, else the
    .blend), the --blender spec ($CSLF_BLENDER_SPEC) and the capture options of argv."""
    import bpy
    if "--" in argv:
        argv = argv[argv.index("--") + 1:]
    if argv and argv[0] == "capture":
        argv = argv[1:]
    opts, k = [], 0
    while k < len(argv):
        name = argv[k].split("=", 1)[0]
        if name in _NOT_RECORDED:
            k += 1 + (_NOT_RECORDED[name] if "=" not in argv[k] else 0)
            continue
        opts.append(argv[k])
        k += 1
    return {"scene": os.environ.get("CSLF_SCENE") or bpy.data.filepath or None,
            "blender": os.environ.get("CSLF_BLENDER_SPEC") or None, "options": opts}


def capture_settings(a):
    """The CaptureSettings of `capture`'s options (checked: a CaptureError names the option)."""
    from cslf_capture import manifest
    from cslf_capture.settings import CaptureSettings
    budget_bytes = check_budget_options(a)
    return CaptureSettings(
        angular=8 if a.angular is None else a.angular,
        spatial=64 if a.spatial is None else a.spatial,
        samples=a.samples, box_mode=a.box, box_object=a.box_object,
        face_samples=a.face_samples, margin=a.margin,
        depth_type=a.depth, denoise=a.denoise, seed=a.seed,
        shard=manifest.parse_shard(a.shard) if a.shard else None, max_views=a.max_views,
        pairs=tuple(manifest.parse_pairs(a.pairs)) if a.pairs else None,
        environment=a.environment, environment_size=a.environment_size,
        camera_path=a.camera_path, verify=a.verify, quiet=not a.verbose,
        budget_bytes=budget_bytes, pilot_only=a.pilot_only,
        budget_spatial=a.spatial if budget_bytes is not None else None,
        pilot_samples=budget.PILOT_SAMPLES if a.pilot_samples is None else a.pilot_samples)


def main(argv):
    a = parse(argv)
    if a.cmd == "merge":
        from cslf_capture import manifest
        manifest.merge(a.dirs, a.output, move=a.move)
        return 0
    settings = capture_settings(a) if a.cmd == "capture" else None
    try:
        import bpy
    except ImportError:
        raise RuntimeError("'%s' must run inside Blender: blender -b SCENE.blend --python "
                           "capture_cli.py -- %s ..." % (a.cmd, a.cmd))
    scene = bpy.context.scene
    if a.cmd == "truth":
        from cslf_capture import truth
        truth.render_truth(scene, a.views, a.output, a.samples, a.denoise, a.seed,
                           quiet=not a.verbose, aperture=a.aperture,
                           focus_distance=a.focus_distance)
        return 0
    from cslf_capture.budget_session import BudgetCapture
    from cslf_capture.capture_session import Capture
    out = OUTPUT[0] = Output(a.verbose)
    session = BudgetCapture if settings.budget_bytes is not None else Capture
    cap = session(scene, a.output, settings, log=out.log, progress=out.progress,
                  command=recorded_command(argv))
    cap.prepare()
    cap.run()
    return 0


if __name__ == "__main__":
    try:
        rc = main(sys.argv)
    except SystemExit:
        raise
    except BaseException as e:  # noqa: BLE001 - any failure must give a non-zero exit
        if OUTPUT[0] is not None and OUTPUT[0].open:
            OUTPUT[0].log("")
        if os.environ.get("CSLF_DEBUG"):
            traceback.print_exc()
        sys.stdout.flush()
        print("cslf capture: error: %s" % e, file=sys.stderr)
        sys.stderr.flush()
        sys.exit(1)
    sys.stdout.flush()
    sys.exit(rc)
