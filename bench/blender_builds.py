#!/usr/bin/env python3
"""The capture on each Blender build: speed, error against that build's own truth, denoising.

  ./cslf bench-builds [--blenders debian,4.5,5.0] [--angular 8] [--spatial 32] [--views 6]
                      [--truth-samples 256] [--out bench/results/builds]

For each build, the Cornell box is captured at N x N samples per face and W x W pixels per view
with 16 samples (per view, and tiled where the build has custom cameras), 16 samples denoised
with OpenImageDenoise (where the build has it; per view and tiled) and 64 samples; each
capture is packed (bc1, quarter depth) and rendered headless with CBSI and DBLI at novel
views, against Cycles truth rendered by the same build. Writes report.md and results.json.
Every capture is cached in --cache, keyed by build and settings.
"""
import argparse
import json
import os
import platform
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(os.environ.get("CSLF_BUILD", os.path.join(ROOT, "build")), "bin")
CSLF = os.path.join(ROOT, "cslf")
SCENE = os.path.join(ROOT, "examples", "cornell_box.py")
VIEWS = os.path.join(ROOT, "examples", "cornell_box_views.json")
MODES = ["CBSI", "DBLI"]
# (samples, --denoise, --camera-path): the noise term of the error and what the denoiser buys
# back; the per-view loop against the tiled custom-camera path (where the build has one)
CAPTURES = [(16, "off", "per-view"), (16, "off", "tiled"), (16, "oidn", "per-view"),
            (16, "oidn", "tiled"), (64, "off", "per-view")]


def log(msg):
    print("cslf bench-builds: " + msg, flush=True)


def run(cmd):
    log("$ " + " ".join(cmd))
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if p.returncode != 0:
        sys.stderr.write(p.stdout[-4000:])
        raise SystemExit("cslf bench-builds: command failed (exit %d): %s" % (p.returncode,
                                                                              " ".join(cmd)))
    return p.stdout


def features(blender):
    """{"oidn": bool, "tiled": bool}: OpenImageDenoise and custom cameras, asked of the build."""
    exe = subprocess.run(["bash", "-c",
                          ". '%s/blender_capture/blender_engines.sh'; resolve_blender '%s'"
                          % (ROOT, blender)],
                         stdout=subprocess.PIPE, text=True, check=True).stdout.strip()
    p = subprocess.run([exe, "-b", "--factory-startup", "--python-expr",
                        "import sys, _cycles; sys.path.insert(0, %r); "
                        "from cslf_capture import tiled_camera; "
                        "print('OIDN=%%d TILED=%%d' %% (bool(getattr(_cycles, "
                        "'with_openimagedenoise', False)), tiled_camera.available()[0]))"
                        % os.path.join(ROOT, "blender_capture")], stdout=subprocess.PIPE, text=True)
    return {"oidn": "OIDN=1" in p.stdout, "tiled": "TILED=1" in p.stdout}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--blenders", default="debian,4.5,5.0")
    ap.add_argument("--angular", type=int, default=8)
    ap.add_argument("--spatial", type=int, default=32)
    ap.add_argument("--views", type=int, default=6)
    ap.add_argument("--view-size", type=int, default=256)
    ap.add_argument("--truth-samples", type=int, default=256)
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "results", "builds"))
    ap.add_argument("--cache", default=os.path.join(ROOT, "bench", "cache", "builds"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    with open(VIEWS) as f:
        views = json.load(f)
    views["views"] = views["views"][:a.views]
    for v in views["views"]:
        v["width"] = v["height"] = a.view_size
    views_path = os.path.join(a.out, "views.json")
    with open(views_path, "w") as f:
        json.dump(views, f, indent=1)
    rows = []
    for blender in a.blenders.split(","):
        tag = blender.replace("/", "_")
        truth = os.path.join(a.cache, tag, "truth_%d_s%d_v%d" % (a.view_size, a.truth_samples,
                                                                 a.views))
        if not os.path.exists(os.path.join(truth, "truth.json")):
            run([CSLF, "truth", SCENE, "--blender", blender, "--views", views_path, "-o", truth,
                 "--samples", str(a.truth_samples)])
        tj = json.load(open(os.path.join(truth, "truth.json")))
        has = features(blender)
        for samples, denoise, path in CAPTURES:
            missing = ("this build has no OpenImageDenoise" if denoise == "oidn"
                       and not has["oidn"] else
                       "this build has no custom cameras" if path == "tiled" and not has["tiled"]
                       else None)
            if missing:
                rows.append({"blender": tj["blender_version"], "samples": samples,
                             "denoise": denoise,
                             "camera_path": path, "skipped": missing})
                continue
            cap = os.path.join(a.cache, tag, "cap_N%d_W%d_s%d_%s%s" % (
                a.angular, a.spatial, samples, denoise, "_tiled" if path == "tiled" else ""))
            man_path = os.path.join(cap, "manifest.json")
            if not (os.path.exists(man_path) and json.load(open(man_path)).get("complete")):
                run([CSLF, "capture", SCENE, "--blender", blender, "-o", cap, "--angular",
                     str(a.angular),
                     "--spatial", str(a.spatial), "--samples", str(samples), "--denoise", denoise,
                     "--camera-path", path])
            man = json.load(open(man_path))
            packed = cap + ".cslf"
            run([os.path.join(BIN, "cslf-pack"), "pack", cap, "-o", packed, "--codec", "bc1",
                 "--depth", "quarter"])
            out = cap + "_render"
            os.makedirs(out, exist_ok=True)
            run([os.path.join(BIN, "cslf-render"), packed, "--views", views_path, "-o", out,
                 "--interp", ",".join(MODES), "--frames", "1", "--background", "0,0,0",
                 "--truth", truth, "--json", os.path.join(out, "render.json")])
            rj = json.load(open(os.path.join(out, "render.json")))
            ls = man["timing"].get("last_session") or {}
            row = {"blender": man["render"]["blender_version"], "samples": samples,
                   "denoise": denoise,
                   "camera_path": man["render"].get("camera_path", "per-view"),
                   "views": man["total_views"], "capture_wall_s": man["timing"]["render_wall_s"],
                   "views_per_s": ls.get("views_per_s"),
                   "cycles_render_per_view_s": ls.get("cycles_render_per_view_s"),
                   "wall_per_view_s": ls.get("wall_per_view_s")}
            for m in MODES:
                ps = [x["psnr_db"] for x in rj["results"] if x["mode"] == m]
                row["psnr_" + m] = sum(ps) / len(ps)
            rows.append(row)
            log(json.dumps(row))
    result = {"machine": "%s, %d cores (%s)" % (platform.processor() or platform.machine(),
                                                os.cpu_count(),
                                                platform.platform()),
              "settings": vars(a), "rows": rows}
    with open(os.path.join(a.out, "results.json"), "w") as f:
        json.dump(result, f, indent=1)
    lines = ["# The capture on each Blender build", "",
             "`./cslf bench-builds` (%s): the Cornell box, N = %d, W = %d, bc1 with quarter depth; "
             "%d novel views of %d x %d against Cycles truth at %d samples from the same build "
             "(PSNR on sRGB values, mean over the views)." % (
                 result["machine"], a.angular, a.spatial, a.views, a.view_size, a.view_size,
                 a.truth_samples), "",
             "| Blender | samples | denoise | camera path | views/s | capture s | Cycles s/view | "
             "wall s/view | CBSI dB | DBLI dB |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if "skipped" in r:
            lines.append("| %s | %d | %s | %s | %s | | | | | |" % (
                r["blender"], r["samples"], r["denoise"], r["camera_path"], r["skipped"]))
            continue
        lines.append("| %s | %d | %s | %s | %.1f | %.1f | %.4f | %.4f | %.2f | %.2f |" % (
            r["blender"], r["samples"], r["denoise"], r["camera_path"], r["views_per_s"] or 0,
            r["capture_wall_s"], r["cycles_render_per_view_s"] or 0, r["wall_per_view_s"] or 0,
            r["psnr_CBSI"], r["psnr_DBLI"]))
    with open(os.path.join(a.out, "report.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
