#!/usr/bin/env python3
"""Speed against error, end to end: capture (cached), pack, ground truth, headless renders.

Run through the driver: ./cslf bench [--scene cornell|glossy|open|SCENE.blend|SCENE.py] [--quick]
                                    [--plan quick|lite|full|budget]
Writes bench/results/<scene>/report.md, results.json and plots. Every number in them is
measured by this run (or by a cached capture/truth render, whose own timing is reported).
"""
import argparse
import json
import os
import platform
import re
import shutil
import subprocess
import sys
import time


from bench_common import (BACKGROUND, BIN, DEPTH, MODES, ROOT, TIGHT_MODES, TWO_PLANE_MODES,
                          TWO_PLANE_PAIRS, log, run)
from bench_report import gpu_bytes_for, mean, pareto, plots, report

# What each run covers. quick: the CI smoke (under 5 minutes here). full: the report.
PLANS = {
    "quick": {"grid": [(4, 32)], "two_plane": (22, 32), "capture_samples": 16,
              "codecs": ["bc1", "rgba8"],
              "views": 2, "view_size": 128, "truth_samples": 256, "cycles_curve": [1, 4, 16],
              "frames": 5, "scaling_sizes": [256, 512]},
    # lite: for scenes that render slowly (glass, glossy): W = 32 only, 3 views, 512-spp truth.
    "lite": {"grid": [(4, 32), (8, 32)], "two_plane": (44, 32), "tight_box": True,
             "capture_samples": 64,
             "codecs": ["bc1", "rgba8"], "views": 3, "view_size": 256, "truth_samples": 512,
             "cycles_curve": [1, 4, 16, 64], "frames": 9, "scaling_sizes": [512, 1024]},
    "full": {"grid": [(4, 32), (8, 32), (8, 64)], "two_plane": (44, 64), "capture_samples": 64,
             "codecs": ["bc1", "rgba8", "rgba16f"], "views": 6, "view_size": 256,
             "truth_samples": 1024, "cycles_curve": [1, 4, 16, 64, 256], "frames": 15,
             "scaling_sizes": [512, 1024, 2048, 4096]},
    # budget: issue 12's error budget (budget_main): from a base light field, one factor changed
    # at a time; error over the whole frame, the objects, their edges, and phantoms.
    "budget": {"budget": True, "base": {"N": 8, "W": 32, "samples": 16, "codec": "bc1",
                                        "depth": "quarter"},
               "factors": [("samples x4", {"samples": 64}), ("W x2", {"W": 64}),
                           ("N x2", {"N": 16}),
                           # the same bytes as the base: fewer sample points, finer views
                           ("N/2 W x2", {"N": 4, "W": 64}),
                           ("codec rgba8", {"codec": "rgba8"}), ("codec rgba16f",
                                                                 {"codec": "rgba16f"}),
                           ("depth half", {"depth": "half"}), ("depth full", {"depth": "full"}),
                           # the base's renders through Cycles' pixel filter, as the truth's
                           ("antialiasing x16", {"aa": 16})],
               # A factor may set N, W, samples, codec, depth, aa (cslf-render --aa) or denoise
               # (True: OpenImageDenoise on the captured views, which Debian's Blender 3.4
               # lacks, so it is not in this list).
               "modes": ["CBSI", "DBLI", "EBLI"], "views": 4, "view_size": 192,
               # the bound's views start from these novel views (the first and the fourth: the
               # front and a high one, whose central rays enter faces away from the geometry)
               "bound_from": [0, 3],
               "truth_samples": 256, "frames": 1},
    # effects: issue 16's stereo, depth of field and video (bench/view_effects.py)
    "effects": {"effects": True, "N": 8, "W": 64, "samples": 64, "codec": "bc1",
                "modes": ["DBLI", "EBLI"],
                "stereo_size": 1024, "frames": 5, "view_size": 256, "truth_samples": 256,
                "aperture": 0.12, "focus_distance": 3.5, "focus_far": 4.9,
                "lens_samples": [1, 4, 8, 16, 32, 64],
                # a room: a 100-degree swing across its open front (its walls' backs are black)
                "video_frames": 120, "video_arc": 100},
}


def scene_paths(scene):
    """The scene file and its camera path of novel views."""
    if scene in ("cornell", "glossy", "open"):
        name = {"cornell": "cornell_box", "glossy": "glossy_scene", "open": "open_scene"}[scene]
        return os.path.join(ROOT, "examples", name + ".py"), os.path.join(ROOT, "examples", name
                                                                          + "_views.json")
    views = os.path.splitext(scene)[0] + "_views.json"
    if not os.path.exists(views):
        raise SystemExit("cslf bench: %s needs a camera path %s" % (scene, views))
    return scene, views


def sized_views(views_file, count, size, out):
    with open(views_file) as f:
        views = json.load(f)["views"][:count]
    for v in views:
        v["width"] = v["height"] = size
    with open(out, "w") as f:
        json.dump({"views": views}, f, indent=1)
    return out


def plan_folders(a, plan_name):
    """A plan's scene, its camera path, its name, its cache (made) and its results folder
    (made empty): what every plan's main starts from."""
    scene_file, views_file = scene_paths(a.scene)
    name = os.path.splitext(os.path.basename(a.scene))[0]
    cache = a.cache or os.path.join(ROOT, "bench", "cache", blender_build(), name)
    outdir = a.out or os.path.join(ROOT, "bench", "results", name + "-" + plan_name)
    os.makedirs(cache, exist_ok=True)
    if os.path.isdir(outdir):
        shutil.rmtree(outdir)
    os.makedirs(outdir)
    return scene_file, views_file, name, cache, outdir


def machine():
    cpu = "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            cpu = re.search(r"model name\s*:\s*(.*)", f.read()).group(1)
    except (OSError, AttributeError):
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "os": platform.platform()}


def blender_build():
    """The Blender build `./cslf capture` runs here (its --blender default: $CSLF_BLENDER,
    $BLENDER, else the official LTS), as a folder name: captures and truth are cached per build,
    since builds render differently."""
    exe = os.environ.get("BLENDER") or subprocess.run(
        ["bash", "-c", ". '%s/blender_capture/blender_engines.sh' && resolve_blender default"
         % ROOT],
        stdout=subprocess.PIPE, text=True, check=True).stdout.strip()
    first = subprocess.run([exe, "--version"], stdout=subprocess.PIPE,
                           text=True).stdout.splitlines()[0]
    return "blender-" + re.sub(r"[^A-Za-z0-9.]+", "_", first.replace("Blender ", "")).strip("_")


def capture(scene_file, cache, n, w, samples, pairs=None, box="cube", face_samples="uniform",
            budget=None,
            denoise=False):
    """A cached capture; with `budget` (bytes) the capture chooses its grids and W itself
    (capture --budget, docs/capture.md) and n, w are ignored; `denoise`: Cycles' denoiser on
    every view (a Blender built with OpenImageDenoise; Debian's is not)."""
    kind = ("2pp_" if pairs else "") + ("tight_" if box == "tight" else "") + \
        ("prop_" if face_samples == "proportional" else "") + ("denoised_" if denoise else "")
    name = "capture_%sbudget_%d_s%d" % (kind, budget, samples) if budget else \
        "capture_%sN%d_W%d_s%d" % (kind, n, w, samples)
    out = os.path.join(cache, name)
    manifest = os.path.join(out, "manifest.json")
    if os.path.exists(manifest) and json.load(open(manifest)).get("complete"):
        log("reusing capture %s" % out)
    elif budget:
        run([os.path.join(ROOT, "cslf"), "capture", scene_file, "-o", out, "--budget", str(budget),
             "--samples", str(samples), "--box", box], live=True)
    else:
        run([os.path.join(ROOT, "cslf"), "capture", scene_file, "-o", out, "--angular", str(n),
             "--spatial", str(w), "--samples", str(samples), "--box", box, "--face-samples",
             face_samples] +
            (["--pairs=" + pairs] if pairs else []) + ["--denoise", "oidn" if denoise else "off"],
            live=True)
    m = json.load(open(manifest))
    if budget:
        n, w = m["angular_resolution"], m["spatial_resolution"]
    t = m.get("timing", {})
    views = len(m.get("views", [])) or 30 * n * n
    wall = t.get("render_wall_s") or 0.0
    cycles = t.get("cycles_render_s") or 0.0
    return out, {"N": n, "W": w, "samples": samples, "views": views, "render_wall_s": wall,
                 "box": m.get("box"),
                 "cycles_render_s": cycles, "views_per_s": views / wall if wall else None,
                 "overhead_ms_per_view": 1e3 * (wall - cycles) / views if wall and cycles else None}


def pack(capture_dir, codec, depth=DEPTH):
    out = os.path.join(capture_dir, "packed_%s_depth_%s.cslf" % (codec, depth))
    text = run([os.path.join(BIN, "cslf-pack"), "pack", capture_dir, "-o", out, "--codec", codec,
                "--depth", depth])
    mpix = re.search(r"([0-9.]+) Mpixel/s", text)
    # log2 colour codes (a capture shown through Filmic or AgX, docs/format.md): atlas only
    return out, {"codec": codec, "file_bytes": os.path.getsize(out),
                 "mpixel_per_s": float(mpix.group(1)) if mpix else None,
                 "log2_codes": "colour encoding: log2" in text}


def truth(scene_file, views, out, samples):
    info = os.path.join(out, "truth.json")
    if not os.path.exists(info):
        run([os.path.join(ROOT, "cslf"), "truth", scene_file, "--views", views, "-o", out,
             "--samples", str(samples)], live=True)
    else:
        log("reusing ground truth %s" % out)
    return json.load(open(info))


def compare(reference, images, covered_in=None, error_pictures=None):
    """cslf-compare's lines; against a truth with depth they also hold the object, edge-band and
    phantom errors (bench/compare_main.cpp)."""
    text = run([os.path.join(BIN, "cslf-compare"), reference] + images + ["--background",
                                                                          BACKGROUND] +
               (["--covered-in", covered_in] if covered_in else []) +
               (["--error-pictures", error_pictures] if error_pictures else []))
    return [json.loads(line) for line in text.splitlines() if line.startswith("{")]


def render(packed, views, out, layout, frames, truth_dir=None, size=None, modes=MODES, aa=1):
    cmd = [os.path.join(BIN, "cslf-render"), packed, "--views", views, "-o", out,
           "--interp", ",".join(modes), "--layout", layout, "--frames", str(frames),
           "--background", BACKGROUND, "--json", os.path.join(out, "render.json")]
    if aa > 1:  # antialiasing passes (Cycles' pixel filter): the times are all of theirs
        cmd += ["--aa", str(aa)]
    if truth_dir:
        cmd += ["--truth", truth_dir]
    if size:
        cmd += ["--size", str(size)]
    os.makedirs(out, exist_ok=True)
    run(cmd)
    return json.load(open(os.path.join(out, "render.json")))


def two_plane(scene_file, cache, plan, views, ref_dir, outdir, cube_dir):
    """The same code on a light slab of one face pair with the cube's memory: where its rays
    are uncovered, and its error where they are not, beside the cube's on the same pixels."""
    n, w = plan["two_plane"]
    cap_dir, cap = capture(scene_file, cache, n, w, plan["capture_samples"], pairs=TWO_PLANE_PAIRS)
    packed, info = pack(cap_dir, "bc1")
    out = os.path.join(outdir, "renders", "2pp_N%d_W%d_bc1_atlas" % (n, w))
    rj = render(packed, views, out, "atlas", plan["frames"], truth_dir=ref_dir,
                modes=TWO_PLANE_MODES)
    rows = []
    for x in rj["results"]:
        name = "view_%03d_%s.exr" % (x["view"], x["mode"])
        truth_view = os.path.join(ref_dir, "view_%03d.exr" % x["view"])
        cube = compare(truth_view, [os.path.join(cube_dir, name)],
                       covered_in=os.path.join(out, name))[0]
        rows.append({"view": x["view"], "mode": x["mode"],
                     "uncovered_share": x.get("uncovered_share", 0.0),
                     "covered_psnr_db": x.get("covered_psnr_db", x.get("psnr_db")),
                     "cube_psnr_same_pixels_db": cube["psnr_db"], "frame_ms": x["wall_ms"]})
    return {"N": n, "W": w, "pairs": TWO_PLANE_PAIRS, "views_captured": cap["views"],
            "render_wall_s": cap["render_wall_s"], "file_bytes": info["file_bytes"],
            "gpu_bytes": {m: gpu_bytes_for(rj, m) for m in TWO_PLANE_MODES}, "rows": rows}


def mib_text(b):
    return "%.2f MiB" % (b / 2 ** 20)


def proportional_views(half, n):
    """Views of proportional per-face grids with N along the longest side (docs/conventions.md)."""
    sys.path.insert(0, os.path.join(ROOT, "blender_capture"))
    from cslf_capture import geometry
    return 5 * sum(nu * nv for nu, nv in geometry.face_samples(half, n, "proportional"))


def tight_box(scene_file, cache, plan, views, ref_dir, outdir, cube):
    """The largest configuration again in a box fitted to the scene on each axis (--box tight)
    instead of the cube around it, same W and codec: N x N on every face (the samples closer
    together), the grids proportional to the box's sides at the same N (fewer views on the
    short faces), and proportional at the largest N within the uniform grid's view count."""
    n, w = plan["grid"][-1]
    variants = []
    cap_dir, cap = capture(scene_file, cache, n, w, plan["capture_samples"], box="tight")
    variants.append(("uniform", n, cap_dir, cap))
    half = cap["box"]["half_extents"]
    same_n_dir, same_n = capture(scene_file, cache, n, w, plan["capture_samples"], box="tight",
                                 face_samples="proportional")
    variants.append(("proportional", n, same_n_dir, same_n))
    n_equal = max(k for k in range(n, 4 * n) if proportional_views(half, k) <= cap["views"])
    if n_equal > n:
        eq_dir, eq = capture(scene_file, cache, n_equal, w, plan["capture_samples"], box="tight",
                             face_samples="proportional")
        variants.append(("proportional", n_equal, eq_dir, eq))
    # The capture's own choice of grids and W within what the cube's light field with depth
    # takes on the GPU (its DBLI row).
    cube_bytes = next(p["gpu_bytes"] for p in cube if p["N"] == n and p["W"] == w
                      and p["codec"] == "bc1"
                      and p["mode"] == "DBLI")
    budget_dir, budget = capture(scene_file, cache, 0, 0, plan["capture_samples"], box="tight",
                                 budget=cube_bytes)
    variants.append(("budget %s" % mib_text(cube_bytes), budget["N"], budget_dir, budget))
    rows = []
    for grids, vn, vdir, vcap in variants:
        packed, info = pack(vdir, "bc1")
        vw = vcap["W"]
        out = os.path.join(outdir, "renders", "tight_%s_N%d_W%d_bc1_atlas" % (grids.split()[0], vn,
                                                                              vw))
        rj = render(packed, views, out, "atlas", plan["frames"], truth_dir=ref_dir,
                    modes=TIGHT_MODES)
        for m in TIGHT_MODES:
            rs = [x for x in rj["results"] if x["mode"] == m]
            c = next(p for p in cube if p["N"] == n and p["W"] == w and p["codec"] == "bc1"
                     and p["mode"] == m)
            rows.append({"grids": grids, "N": vn, "W": vw, "views": vcap["views"], "mode": m,
                         "tight_psnr_db": mean([x["psnr_db"] for x in rs]),
                         "cube_psnr_db": c["psnr_db"],
                         "tight_gpu_bytes": gpu_bytes_for(rj, m), "cube_gpu_bytes": c["gpu_bytes"],
                         "render_wall_s": vcap["render_wall_s"]})
    return {"N": n, "W": w, "box": cap["box"], "render_wall_s": cap["render_wall_s"], "rows": rows}


def stability():
    """The GPU-vs-CPU hard cases (tests/player/gpu_vs_cpu_test.cpp), as a table."""
    text = run([os.path.join(BIN, "cslf_gpu_tests"), "--gtest_filter=GpuVsCpu.*"])
    rows = []
    for m in re.finditer(r"^(\S+)/(atlas|volume)\s+(D?(?:NNI|LI|BLI|BCI|CBSI))\s+compared\s+(\d+) "
                         r"px, max error "
                         r"([0-9.e+-]+), (\d+) over [0-9.e+-]+, (\d+) non-finite, (\d+) at or over",
                         text, re.M):
        rows.append({"case": m.group(1), "layout": m.group(2), "mode": m.group(3),
                     "pixels": int(m.group(4)),
                     "max_error": float(m.group(5)), "over_tolerance": int(m.group(6)),
                     "non_finite": int(m.group(7)), "large": int(m.group(8))})
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", default="cornell")
    ap.add_argument("--quick", action="store_true",
                    help="the CI smoke run (small, under 5 minutes)")
    ap.add_argument("--plan", choices=sorted(PLANS),
                    help="quick, lite (slow scenes), full (default), or budget (the error budget: "
                         "one factor at a time)")
    ap.add_argument("--out", help="results folder (default bench/results/<scene>[-quick])")
    ap.add_argument("--cache",
                    help="captures and ground truth to reuse (default bench/cache/<scene>)")
    ap.add_argument("--light-field",
                    help="effects plan: measure this .cslf file instead of capturing one")
    a = ap.parse_args()
    plan_name = "quick" if a.quick else (a.plan or "full")
    plan = PLANS[plan_name]
    if plan.get("effects"):
        import view_effects
        view_effects.effects_main(sys.modules[__name__], a, plan, plan_name)
        return
    if plan.get("budget"):
        import error_budget
        error_budget.budget_main(sys.modules[__name__], a, plan, plan_name)
        return
    start = time.time()
    scene_file, views_file = scene_paths(a.scene)
    name = os.path.splitext(os.path.basename(a.scene))[0]
    cache = a.cache or os.path.join(ROOT, "bench", "cache", blender_build(), name)
    outdir = a.out or os.path.join(ROOT, "bench", "results", name + ("" if plan_name == "full"
                                                                     else "-" + plan_name))
    os.makedirs(cache, exist_ok=True)
    if os.path.isdir(outdir):
        shutil.rmtree(outdir)
    os.makedirs(outdir)
    views = sized_views(views_file, plan["views"], plan["view_size"],
                        os.path.join(outdir, "views.json"))

    # Ground truth and Cycles' own speed-error curve on the same views.
    tag = "v%d_%d" % (plan["views"], plan["view_size"])
    ref_dir = os.path.join(cache, "truth_%s_s%d" % (tag, plan["truth_samples"]))
    truth(scene_file, views, ref_dir, plan["truth_samples"])
    cycles_curve = []
    for spp in plan["cycles_curve"]:
        d = os.path.join(cache, "truth_%s_s%d" % (tag, spp))
        info = truth(scene_file, views, d, spp)
        per_view = [compare(os.path.join(ref_dir, "view_%03d.exr" % k),
                            [os.path.join(d, "view_%03d.exr" % k)])[0]
                    for k in range(plan["views"])]
        cycles_curve.append({"samples": spp, "seconds_per_frame": mean([v["render_s"]
                                                                        for v in info["views"]]),
                             "psnr_db": mean([p["psnr_db"] for p in per_view]),
                             "ssim": mean([p["ssim"] for p in per_view])})

    configurations, captures, baseline, renderer = [], [], [], ""
    for n, w in plan["grid"]:
        cap_dir, cap = capture(scene_file, cache, n, w, plan["capture_samples"])
        cap["packs"] = []
        for codec in plan["codecs"]:
            packed, info = pack(cap_dir, codec)
            cap["packs"].append(info)
            layouts = ["atlas"] if codec == "bc1" or info["log2_codes"] else ["atlas", "volume"]
            by_layout = {}
            for layout in layouts:
                out = os.path.join(outdir, "renders", "N%d_W%d_%s_%s" % (n, w, codec, layout))
                rj = render(packed, views, out, layout, plan["frames"], truth_dir=ref_dir)
                renderer = rj["renderer"]
                for mode in MODES:
                    rs = [x for x in rj["results"] if x["mode"] == mode]
                    p = {"N": n, "W": w, "codec": codec, "layout": rj.get("layout", layout),
                         "mode": mode,
                         "frame_ms": mean([x["wall_ms"] for x in rs]),
                         # cslf-render leaves out a timer it cannot trust (llvmpipe's)
                         "gpu_timer_ms": mean([x["gpu_timer_ms"] for x in rs])
                         if all("gpu_timer_ms" in x for x in rs) else None,
                         "psnr_db": mean([x["psnr_db"] for x in rs]),
                         "ssim": mean([x["ssim"] for x in rs]),
                         # through the file's view transform; without one it is the sRGB figure
                         "display_psnr_db":
                             mean([x.get("display_psnr_db", x["psnr_db"]) for x in rs]),
                         "display_ssim": mean([x.get("display_ssim", x["ssim"]) for x in rs]),
                         "gpu_bytes": gpu_bytes_for(rj, mode), "file_bytes": info["file_bytes"]}
                    configurations.append(p)
                    by_layout.setdefault(mode, {})[layout] = p
            for mode, d in by_layout.items():
                if "atlas" in d and "volume" in d:
                    baseline.append({"N": n, "W": w, "codec": codec, "mode": mode,
                                     "atlas_ms": d["atlas"]["frame_ms"],
                                     "volume_ms": d["volume"]["frame_ms"],
                                     "atlas_psnr": d["atlas"]["psnr_db"],
                                     "volume_psnr": d["volume"]["psnr_db"]})
        captures.append(cap)

    # Against 2PP, beside the largest cube's bc1 atlas renders.
    n, w = plan["grid"][-1]
    two = two_plane(scene_file, cache, plan, views, ref_dir, outdir,
                    os.path.join(outdir, "renders", "N%d_W%d_bc1_atlas" % (n, w)))
    cube_bytes = {m: next(p["gpu_bytes"] for p in configurations if p["N"] == n and p["W"] == w and
                          p["codec"] == "bc1" and p["mode"] == m) for m in TWO_PLANE_MODES}
    two["cube"] = {"N": n, "W": w, "gpu_bytes": cube_bytes,
                   "psnr_db": {m: next(p["psnr_db"] for p in configurations
                                       if p["N"] == n and p["W"] == w and p["codec"] == "bc1"
                                       and p["mode"] == m)
                               for m in TWO_PLANE_MODES}}

    tight = tight_box(scene_file, cache, plan, views, ref_dir, outdir,
                      configurations) if plan.get("tight_box") else None

    # Resolution scaling on the largest capture: bc1 in the atlas, rgba8 in the volume layout.
    cap_dir = os.path.join(cache, "capture_N%d_W%d_s%d" % (n, w, plan["capture_samples"]))
    scaling = []
    one_view = sized_views(views_file, 1, 256, os.path.join(outdir, "one_view.json"))
    for codec, layout in (("bc1", "atlas"), ("rgba8", "volume")):
        for size in plan["scaling_sizes"]:
            rj = render(os.path.join(cap_dir, "packed_%s_depth_%s.cslf" % (codec, DEPTH)), one_view,
                        os.path.join(outdir, "scaling", "%s_%s_%d" % (codec, layout, size)), layout,
                        max(3, plan["frames"] // 3), size=size)
            for x in rj["results"]:
                scaling.append({"size": size, "mode": x["mode"], "frame_ms": x["wall_ms"],
                                "config": "%s %s" % (codec, rj.get("layout", layout))})
    hard_cases = stability()
    front = pareto(configurations)
    speedups = []
    for c in cycles_curve:
        ok = [p for p in configurations if p["psnr_db"] is not None
              and p["psnr_db"] >= c["psnr_db"]]
        if ok:
            best = min(ok, key=lambda p: p["frame_ms"])
            speedups.append({"samples": c["samples"], "cycles_psnr_db": c["psnr_db"],
                             "cycles_s": c["seconds_per_frame"],
                             "config": "N=%d W=%d %s %s %s" % (best["N"], best["W"], best["codec"],
                                                               best["layout"], best["mode"]),
                             "lf_ms": best["frame_ms"],
                             "speedup": 1e3 * c["seconds_per_frame"] / best["frame_ms"]})
    results = {"scene": name, "plan": plan_name, "machine": machine(), "renderer": renderer,
               "command": "./cslf bench --scene %s%s" % (a.scene, "" if plan_name == "full"
                                                         else " --plan " + plan_name),
               "views": plan["views"], "view_size": plan["view_size"], "frames": plan["frames"],
               "truth_samples": plan["truth_samples"], "configurations": configurations,
               "pareto": front,
               "cycles_curve": cycles_curve, "speedups": speedups, "baseline": baseline,
               "captures": captures,
               "scaling": scaling, "scaling_sizes": plan["scaling_sizes"], "hard_cases": hard_cases,
               "two_plane": two, "tight_box": tight,
               "scaling_config": "N=%d W=%d, one novel view" % (n, w),
               "elapsed_s": time.time() - start}
    with open(os.path.join(outdir, "results.json"), "w") as f:
        json.dump(results, f, indent=1)
    plots(results, outdir)
    report(results, outdir)
    log("report: %s" % os.path.join(outdir, "report.md"))


if __name__ == "__main__":
    main()
