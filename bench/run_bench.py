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

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(os.environ.get("CSLF_BUILD", os.path.join(ROOT, "build")), "bin")
PAPER_MODES = ["NNI", "LI", "BLI", "BCI", "CBSI"]
DEPTH_MODES = ["D" + m for m in PAPER_MODES]  # depth-corrected (lib/include/cslf/depth_correction.h)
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

# What each run covers. quick: the CI smoke (under 5 minutes here). full: the report.
PLANS = {
    "quick": {"grid": [(4, 32)], "two_plane": (22, 32), "capture_samples": 16, "codecs": ["bc1", "rgba8"],
              "views": 2, "view_size": 128, "truth_samples": 256, "cycles_curve": [1, 4, 16],
              "frames": 5, "scaling_sizes": [256, 512]},
    # lite: for scenes that render slowly (glass, glossy): W = 32 only, 3 views, 512-spp truth.
    "lite": {"grid": [(4, 32), (8, 32)], "two_plane": (44, 32), "tight_box": True, "capture_samples": 64,
             "codecs": ["bc1", "rgba8"], "views": 3, "view_size": 256, "truth_samples": 512,
             "cycles_curve": [1, 4, 16, 64], "frames": 9, "scaling_sizes": [512, 1024]},
    "full": {"grid": [(4, 32), (8, 32), (8, 64)], "two_plane": (44, 64), "capture_samples": 64,
             "codecs": ["bc1", "rgba8", "rgba16f"], "views": 6, "view_size": 256,
             "truth_samples": 1024, "cycles_curve": [1, 4, 16, 64, 256], "frames": 15,
             "scaling_sizes": [512, 1024, 2048, 4096]},
    # budget: issue 12's error budget (budget_main): from a base light field, one factor changed
    # at a time; error over the whole frame, the objects, their edges, and phantoms.
    "budget": {"budget": True, "base": {"N": 8, "W": 32, "samples": 16, "codec": "bc1", "depth": "quarter"},
               "factors": [("samples x4", {"samples": 64}), ("W x2", {"W": 64}), ("N x2", {"N": 16}),
                           ("codec rgba8", {"codec": "rgba8"}), ("codec rgba16f", {"codec": "rgba16f"}),
                           ("depth half", {"depth": "half"}), ("depth full", {"depth": "full"})],
               # A factor may set N, W, samples, codec, depth or denoise (True: OpenImageDenoise on
               # the captured views, which Debian's Blender 3.4 lacks, so it is not in this list).
               "modes": ["CBSI", "DBLI"], "views": 4, "view_size": 192,
               # the bound's views start from these novel views (the first and the fourth: the
               # front and a high one, whose central rays enter faces away from the geometry)
               "bound_from": [0, 3],
               "truth_samples": 256, "frames": 1},
    # effects: issue 16's stereo, depth of field and video (bench/view_effects.py)
    "effects": {"effects": True, "N": 8, "W": 64, "samples": 64, "codec": "bc1", "modes": ["DBLI", "EBLI"],
                "stereo_size": 1024, "frames": 5, "view_size": 256, "truth_samples": 256,
                "aperture": 0.12, "focus_distance": 3.5, "focus_far": 4.9, "lens_samples": [1, 4, 8, 16, 32, 64],
                # a room: a 100-degree swing across its open front (its walls' backs are black)
                "video_frames": 120, "video_arc": 100},
}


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


def scene_paths(scene):
    """The scene file and its camera path of novel views."""
    if scene in ("cornell", "glossy", "open"):
        name = {"cornell": "cornell_box", "glossy": "glossy_scene", "open": "open_scene"}[scene]
        return os.path.join(ROOT, "examples", name + ".py"), os.path.join(ROOT, "examples", name + "_views.json")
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
        ["bash", "-c", ". '%s/blender_capture/blender_engines.sh' && resolve_blender default" % ROOT],
        stdout=subprocess.PIPE, text=True, check=True).stdout.strip()
    first = subprocess.run([exe, "--version"], stdout=subprocess.PIPE, text=True).stdout.splitlines()[0]
    return "blender-" + re.sub(r"[^A-Za-z0-9.]+", "_", first.replace("Blender ", "")).strip("_")


def capture(scene_file, cache, n, w, samples, pairs=None, box="cube", face_samples="uniform", budget=None,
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
             "--spatial", str(w), "--samples", str(samples), "--box", box, "--face-samples", face_samples] +
            (["--pairs=" + pairs] if pairs else []) + ["--denoise", "oidn" if denoise else "off"], live=True)
    m = json.load(open(manifest))
    if budget:
        n, w = m["angular_resolution"], m["spatial_resolution"]
    t = m.get("timing", {})
    views = len(m.get("views", [])) or 30 * n * n
    wall = t.get("render_wall_s") or 0.0
    cycles = t.get("cycles_render_s") or 0.0
    return out, {"N": n, "W": w, "samples": samples, "views": views, "render_wall_s": wall, "box": m.get("box"),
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
    text = run([os.path.join(BIN, "cslf-compare"), reference] + images + ["--background", BACKGROUND] +
               (["--covered-in", covered_in] if covered_in else []) +
               (["--error-pictures", error_pictures] if error_pictures else []))
    return [json.loads(line) for line in text.splitlines() if line.startswith("{")]


def render(packed, views, out, layout, frames, truth_dir=None, size=None, modes=MODES):
    cmd = [os.path.join(BIN, "cslf-render"), packed, "--views", views, "-o", out,
           "--interp", ",".join(modes), "--layout", layout, "--frames", str(frames),
           "--background", BACKGROUND, "--json", os.path.join(out, "render.json")]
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
    rj = render(packed, views, out, "atlas", plan["frames"], truth_dir=ref_dir, modes=TWO_PLANE_MODES)
    rows = []
    for x in rj["results"]:
        name = "view_%03d_%s.exr" % (x["view"], x["mode"])
        truth_view = os.path.join(ref_dir, "view_%03d.exr" % x["view"])
        cube = compare(truth_view, [os.path.join(cube_dir, name)], covered_in=os.path.join(out, name))[0]
        rows.append({"view": x["view"], "mode": x["mode"], "uncovered_share": x.get("uncovered_share", 0.0),
                     "covered_psnr_db": x.get("covered_psnr_db", x.get("psnr_db")),
                     "cube_psnr_same_pixels_db": cube["psnr_db"], "frame_ms": x["wall_ms"]})
    return {"N": n, "W": w, "pairs": TWO_PLANE_PAIRS, "views_captured": cap["views"],
            "render_wall_s": cap["render_wall_s"], "file_bytes": info["file_bytes"],
            "gpu_bytes": {m: gpu_bytes_for(rj, m) for m in TWO_PLANE_MODES}, "rows": rows}


TIGHT_MODES = ["BLI", "CBSI", "DBLI"]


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
    cube_bytes = next(p["gpu_bytes"] for p in cube if p["N"] == n and p["W"] == w and p["codec"] == "bc1"
                      and p["mode"] == "DBLI")
    budget_dir, budget = capture(scene_file, cache, 0, 0, plan["capture_samples"], box="tight", budget=cube_bytes)
    variants.append(("budget %s" % mib_text(cube_bytes), budget["N"], budget_dir, budget))
    rows = []
    for grids, vn, vdir, vcap in variants:
        packed, info = pack(vdir, "bc1")
        vw = vcap["W"]
        out = os.path.join(outdir, "renders", "tight_%s_N%d_W%d_bc1_atlas" % (grids.split()[0], vn, vw))
        rj = render(packed, views, out, "atlas", plan["frames"], truth_dir=ref_dir, modes=TIGHT_MODES)
        for m in TIGHT_MODES:
            rs = [x for x in rj["results"] if x["mode"] == m]
            c = next(p for p in cube if p["N"] == n and p["W"] == w and p["codec"] == "bc1" and p["mode"] == m)
            rows.append({"grids": grids, "N": vn, "W": vw, "views": vcap["views"], "mode": m,
                         "tight_psnr_db": mean([x["psnr_db"] for x in rs]), "cube_psnr_db": c["psnr_db"],
                         "tight_gpu_bytes": gpu_bytes_for(rj, m), "cube_gpu_bytes": c["gpu_bytes"],
                         "render_wall_s": vcap["render_wall_s"]})
    return {"N": n, "W": w, "box": cap["box"], "render_wall_s": cap["render_wall_s"], "rows": rows}


def tight_box_section(t):
    if not t:
        return []
    h = t["box"]["half_extents"]
    lines = ["", "## Tight box against the cube", "",
             "N=%d, W=%d, bc1, the same views: the box fitted per axis (half extents %.2f x %.2f x %.2f m, "
             "captured in %.0f s) against the cube around the scene." % (t["N"], t["W"], h[0], h[1], h[2],
                                                                        t["render_wall_s"]), "",
             "Sample grids: N x N on every face (uniform), proportional to the box's sides with N "
             "along the longest (docs/conventions.md), or chosen with W by `capture --budget` from a "
             "pilot capture within the GPU bytes of the cube's DBLI row (docs/capture.md, \"Budget\"; "
             "N is then its largest count). GPU MiB is what each mode reads (depth only for DBLI).", "",
             "| grids | N | W | views | captured s | mode | cube dB | tight dB | gain | GPU MiB tight / cube |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for x in t["rows"]:
        lines.append("| %s | %d | %d | %d | %.0f | %s | %.2f | %.2f | %+.2f | %.2f / %.2f |" % (
            x.get("grids", "uniform"), x.get("N", t["N"]), x.get("W", t["W"]), x.get("views", 0),
            x.get("render_wall_s", 0.0),
            x["mode"], x["cube_psnr_db"], x["tight_psnr_db"], x["tight_psnr_db"] - x["cube_psnr_db"],
            x["tight_gpu_bytes"] / 2 ** 20, x["cube_gpu_bytes"] / 2 ** 20))
    return lines


def stability():
    """The GPU-vs-CPU hard cases (tests/player/gpu_vs_cpu_test.cpp), as a table."""
    text = run([os.path.join(BIN, "cslf_gpu_tests"), "--gtest_filter=GpuVsCpu.*"])
    rows = []
    for m in re.finditer(r"^(\S+)/(atlas|volume)\s+(D?(?:NNI|LI|BLI|BCI|CBSI))\s+compared\s+(\d+) px, max error "
                         r"([0-9.e+-]+), (\d+) over [0-9.e+-]+, (\d+) non-finite, (\d+) at or over", text, re.M):
        rows.append({"case": m.group(1), "layout": m.group(2), "mode": m.group(3), "pixels": int(m.group(4)),
                     "max_error": float(m.group(5)), "over_tolerance": int(m.group(6)),
                     "non_finite": int(m.group(7)), "large": int(m.group(8))})
    return rows


def gpu_bytes_for(render_json, mode):
    """GPU memory a mode needs: the colour payload, plus the depth texture if it reads it."""
    total, depth = render_json.get("gpu_bytes", 0), render_json.get("gpu_depth_bytes", 0)
    return total if mode in DEPTH_MODES + EDGE_MODES else total - depth  # they read the depth


def mean(xs):
    xs = [x for x in xs if x is not None]
    return sum(xs) / len(xs) if xs else None


def pareto(points):
    """Indices of points not beaten in both frame time (lower) and PSNR (higher)."""
    front = []
    for i, p in enumerate(points):
        if not any(q["frame_ms"] <= p["frame_ms"] and q["psnr_db"] >= p["psnr_db"] and
                   (q["frame_ms"] < p["frame_ms"] or q["psnr_db"] > p["psnr_db"]) for q in points):
            front.append(i)
    return front


def save_figure(fig, outdir, name):
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, name), dpi=110)


def plots(results, outdir):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        log("matplotlib missing (python3-matplotlib): no plots")
        return
    pts = results["configurations"]
    fig, ax = plt.subplots(figsize=(8, 5.5))
    for codec, marker in (("bc1", "o"), ("rgba8", "s"), ("rgba16f", "^")):
        sel = [p for p in pts if p["codec"] == codec]
        if sel:
            ax.scatter([p["frame_ms"] for p in sel], [p["psnr_db"] for p in sel], marker=marker,
                       label="light field, " + codec, alpha=0.8)
    front = sorted((pts[i] for i in results["pareto"]), key=lambda p: p["frame_ms"])
    ax.plot([p["frame_ms"] for p in front], [p["psnr_db"] for p in front], "k--", lw=1, label="Pareto front")
    cyc = results["cycles_curve"]
    if cyc:
        ax.plot([1e3 * c["seconds_per_frame"] for c in cyc], [c["psnr_db"] for c in cyc], "r-o",
                label="Cycles (spp labelled)")
        for c in cyc:
            ax.annotate(str(c["samples"]), (1e3 * c["seconds_per_frame"], c["psnr_db"]), fontsize=8)
    ax.set_xscale("log")
    ax.set_xlabel("frame time, ms (log; %dx%d)" % (results["view_size"], results["view_size"]))
    ax.set_ylabel("PSNR vs Cycles %d spp, dB (sRGB)" % results["truth_samples"])
    ax.set_title("%s: error against speed\n%s; %s" % (results["scene"], results["machine"]["cpu"],
                                                       results["renderer"]), fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    save_figure(fig, outdir, "error_vs_speed.png")
    if results["scaling"]:
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for config, style in zip(sorted({r["config"] for r in results["scaling"]}), ("-o", "--s")):
            for mode in MODES:
                s = sorted((r for r in results["scaling"] if r["mode"] == mode and r["config"] == config),
                           key=lambda r: r["size"])
                ax.plot([r["size"] for r in s], [r["frame_ms"] for r in s], style, label="%s %s" % (config, mode))
        ax.set_xscale("log", base=2)
        ax.set_yscale("log")
        ax.set_xlabel("render size (pixels square)")
        ax.set_ylabel("frame time, ms")
        ax.set_title("resolution scaling (%s)" % results["renderer"], fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        save_figure(fig, outdir, "resolution_scaling.png")


def depth_correction_section(r):
    """Issue 7's comparison: the depth-corrected modes against the paper's uniform CBSI, at the
    memory each needs (depth included), and their frame time at 1024 beside CBSI's."""
    cfg = r["configurations"]
    lines = ["## Depth-corrected interpolation against the paper's CBSI", "",
             "Memory is what the mode reads on the GPU: the colour payload, plus for the depth-corrected "
             "modes the depth texture (W/4 per side, half floats).", "",
             "| N | W | codec | layout | CBSI MiB | CBSI dB | DBLI MiB | DBLI dB | DBLI - CBSI | DCBSI dB | DCBSI - CBSI |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    def find(p, mode):
        return next((q for q in cfg if q["mode"] == mode and all(q[k] == p[k] for k in ("N", "W", "codec", "layout"))), None)
    for p in sorted((q for q in cfg if q["mode"] == "CBSI"), key=lambda q: (q["N"], q["W"], q["codec"], q["layout"])):
        dbli, dcbsi = find(p, "DBLI"), find(p, "DCBSI")
        if not dbli or not dcbsi:
            continue
        lines.append("| %d | %d | %s | %s | %.1f | %.2f | %.1f | %.2f | %+.2f | %.2f | %+.2f |" % (
            p["N"], p["W"], p["codec"], p["layout"], p["gpu_bytes"] / 2 ** 20, p["psnr_db"],
            dbli["gpu_bytes"] / 2 ** 20, dbli["psnr_db"], dbli["psnr_db"] - p["psnr_db"], dcbsi["psnr_db"],
            dcbsi["psnr_db"] - p["psnr_db"]))
    cbsi = [q for q in cfg if q["mode"] == "CBSI"]
    depth = [q for q in cfg if q["mode"] in DEPTH_MODES]
    if cbsi and depth:
        best = max(cbsi, key=lambda q: q["psnr_db"])
        reach = [q for q in depth if q["psnr_db"] >= best["psnr_db"]]
        lines += ["", "Best uniform CBSI at any memory: %.2f dB (N=%d W=%d %s %s, %.1f MiB)." % (
            best["psnr_db"], best["N"], best["W"], best["codec"], best["layout"], best["gpu_bytes"] / 2 ** 20)]
        if reach:
            small = min(reach, key=lambda q: q["gpu_bytes"])
            lines.append("Smallest depth-corrected configuration at or above it: %s N=%d W=%d %s %s, %.2f dB in "
                         "%.1f MiB (%.2fx the memory)." % (small["mode"], small["N"], small["W"], small["codec"],
                                                           small["layout"], small["psnr_db"], small["gpu_bytes"] / 2 ** 20,
                                                           small["gpu_bytes"] / best["gpu_bytes"]))
    at1024 = {(x["config"], x["mode"]): x["frame_ms"] for x in r["scaling"] if x["size"] == 1024}
    for config in sorted({c for c, _ in at1024}):
        base = at1024.get((config, "CBSI"))
        if base:
            lines.append("")
            lines.append("Frame time at 1024x1024, %s: CBSI %.1f ms; " % (config, base) + ", ".join(
                "%s %.1f ms (%.2fx)" % (m, at1024[(config, m)], at1024[(config, m)] / base)
                for m in DEPTH_MODES if (config, m) in at1024) + ".")
    return lines + [""]


def two_plane_section(t, views):
    """Paper, Table 1: the light slab's coverage failures and its error where it answers."""
    c = t["cube"]
    lines = ["", "## Against 2PP (the paper's Table 1)", "",
             "A two-parallel-plane light field of the same box: only face pair %s, N'=%d, W=%d (%d views, "
             "captured in %.0f s), bc1, rendered by the same code: %s MiB on the GPU against the cube's "
             "(N=%d, W=%d, bc1) %s MiB. A ray is uncovered when it does not pass through both planes. "
             "PSNR where covered is over the 2PP's covered pixels only, for both light fields." % (
                 t["pairs"], t["N"], t["W"], t["views_captured"], t["render_wall_s"],
                 " / ".join("%.1f (%s)" % (t["gpu_bytes"][m] / 2 ** 20, m) for m in TWO_PLANE_MODES),
                 c["N"], c["W"], " / ".join("%.1f" % (c["gpu_bytes"][m] / 2 ** 20) for m in TWO_PLANE_MODES)), "",
             "| view | mode | uncovered | 2PP PSNR where covered | cube PSNR, same pixels |",
             "|---|---|---|---|---|"]
    def db(v):  # None: no pixel to measure (a view the 2PP does not cover at all)
        return "-" if v is None else "%.2f" % v
    for x in t["rows"]:
        if x["uncovered_share"] >= 1.0:
            x["covered_psnr_db"] = x["cube_psnr_same_pixels_db"] = None
    for x in sorted(t["rows"], key=lambda x: (x["mode"], x["view"])):
        lines.append("| %d | %s | %.1f%% | %s | %s |" % (x["view"], x["mode"], 100 * x["uncovered_share"],
                                                         db(x["covered_psnr_db"]), db(x["cube_psnr_same_pixels_db"])))
    for m in TWO_PLANE_MODES:
        xs = [x for x in t["rows"] if x["mode"] == m]
        lines.append("| mean | %s | %.1f%% | %s | %s |" % (
            m, 100 * mean([x["uncovered_share"] for x in xs]), db(mean([x["covered_psnr_db"] for x in xs])),
            db(mean([x["cube_psnr_same_pixels_db"] for x in xs]))))
    full = sum(1 for x in t["rows"] if x["mode"] == TWO_PLANE_MODES[0] and x["uncovered_share"] == 0.0)
    lines += ["", "%d of %d novel views are fully covered by the 2PP; the cube covers all of them." % (full, views)]
    return lines


def report(results, outdir):
    r = results
    lines = ["# cslf benchmark: %s (%s run)" % (r["scene"], r["plan"]), "",
             "Machine: %s, %d cores; renderer: %s. Command: `%s`. Run took %.0f s." %
             (r["machine"]["cpu"], r["machine"]["cores"], r["renderer"], r["command"], r["elapsed_s"]), "",
             "Error: PSNR and SSIM on sRGB display values (clamped, no tone mapping) against Cycles "
             "at %d samples per pixel, mean over %d novel views of %dx%d outside the box; "
             "display dB and SSIM: "
             "PSNR and SSIM through the scene's view transform (Filmic, AgX; the sRGB figures for "
             "Standard, "
             "docs/conventions.md). Frame time: "
             "wall clock around the draw and glFinish, median of %d frames (the GPU timer, where cslf-render trusts it, is "
             "gpu_timer_ms in results.json; llvmpipe's is not)." %
             (r["truth_samples"], r["views"], r["view_size"], r["view_size"], r["frames"]), "",
             "## Error against speed", "",
             "| N | W | codec | layout | mode | frame ms | PSNR dB | display dB | SSIM "
             "| display SSIM | GPU MiB | Pareto |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for i, p in sorted(enumerate(r["configurations"]), key=lambda ip: (ip[1]["N"], ip[1]["W"], ip[1]["codec"], ip[1]["layout"], MODES.index(ip[1]["mode"]))):
        lines.append("| %d | %d | %s | %s | %s | %.2f | %.2f | %.2f | %.4f | %.4f | %.1f | %s |" %
                     (p["N"], p["W"], p["codec"], p["layout"], p["mode"], p["frame_ms"], p["psnr_db"],
                      p.get("display_psnr_db", p["psnr_db"]), p["ssim"],
                      p.get("display_ssim", p["ssim"]), p["gpu_bytes"] / 2 ** 20,
                      "yes" if i in r["pareto"] else ""))
    lines += ["", "![error against speed](error_vs_speed.png)", "", "## Against path tracing", "",
              "| Cycles spp | s per frame | PSNR dB | SSIM |", "|---|---|---|---|"]
    for c in r["cycles_curve"]:
        lines.append("| %d | %.2f | %.2f | %.4f |" % (c["samples"], c["seconds_per_frame"], c["psnr_db"], c["ssim"]))
    for s in r["speedups"]:
        lines.append("")
        lines.append("Best light field at or above Cycles %d spp's PSNR (%.2f dB): %s, %.2f ms, "
                     "%.0fx faster than Cycles' %.2f s." % (s["samples"], s["cycles_psnr_db"], s["config"],
                                                            s["lf_ms"], s["speedup"], s["cycles_s"]))
    if not r["speedups"]:
        lines.append("\nNo light-field configuration reached the PSNR of any Cycles point above.")
    lines += ["", "## Against the paper's way (atlas: every (u, v) tap its own fetch)", "",
              "| N | W | codec | mode | atlas ms | volume ms | speed-up | PSNR atlas | PSNR volume |",
              "|---|---|---|---|---|---|---|---|---|"]
    for b in r["baseline"]:
        lines.append("| %d | %d | %s | %s | %.2f | %.2f | %.2fx | %.2f | %.2f |" %
                     (b["N"], b["W"], b["codec"], b["mode"], b["atlas_ms"], b["volume_ms"],
                      b["atlas_ms"] / b["volume_ms"], b["atlas_psnr"], b["volume_psnr"]))
    lines += two_plane_section(r["two_plane"], r["views"])
    lines += tight_box_section(r.get("tight_box"))
    lines += ["", "## Resolution scaling (frame ms)", "",
              "| payload | mode | " + " | ".join(str(s) for s in r["scaling_sizes"]) + " |",
              "|---|---|" + "---|" * len(r["scaling_sizes"])]
    for config in sorted({x["config"] for x in r["scaling"]}):
        for mode in MODES:
            row = [next((x["frame_ms"] for x in r["scaling"] if x["config"] == config and x["mode"] == mode and
                         x["size"] == s), None) for s in r["scaling_sizes"]]
            lines.append("| %s | %s | %s |" % (config, mode, " | ".join("%.1f" % v if v is not None else "-" for v in row)))
    lines += ["", "Configuration: %s." % r["scaling_config"], "", "![resolution scaling](resolution_scaling.png)", "",
              "## Memory, capture and pack cost", "",
              "| N | W | views | capture s | views/s | overhead ms/view | codec | file MiB | pack Mpixel/s |",
              "|---|---|---|---|---|---|---|---|---|"]
    for c in r["captures"]:
        for p in c["packs"]:
            lines.append("| %d | %d | %d | %.0f | %s | %s | %s | %.2f | %s |" %
                         (c["N"], c["W"], c["views"], c["render_wall_s"],
                          "%.2f" % c["views_per_s"] if c["views_per_s"] else "-",
                          "%.1f" % c["overhead_ms_per_view"] if c["overhead_ms_per_view"] else "-",
                          p["codec"], p["file_bytes"] / 2 ** 20,
                          "%.1f" % p["mpixel_per_s"] if p["mpixel_per_s"] else "-"))
    lines += ["", "The paper's Cornell box: 64 x 64 x 256 x 256 in about 384 MB.", ""]
    lines += depth_correction_section(r)
    lines += ["## Numerical stability: the hard cases, GPU against the CPU reference", "",
              "Analytic light fields (exact float texels), 96x96 views; the CPU reference works in double "
              "precision. Largest per-pixel error off the box's outline, pixels over the 4e-3 tolerance, "
              "non-finite pixels, and pixels off by 0.1 or more: for the paper's modes a crack; for the "
              "depth-corrected ones a per-tap choice (depth texel, tolerance, majority) that float and "
              "double make differently at an exact tie.", "",
              "| case | layout | modes | pixels per mode | max error | over tolerance | non-finite | off by >= 0.1 |",
              "|---|---|---|---|---|---|---|---|"]
    cases = {}
    for h in r["hard_cases"]:
        family = "depth-corrected" if h["mode"] in DEPTH_MODES else "paper's"
        cases.setdefault((h["case"], h["layout"], family), []).append(h)
    for (case, layout, family), hs in cases.items():
        lines.append("| %s | %s | %s | %d | %.1e | %d | %d | %d |" % (
            case, layout, family, hs[0]["pixels"], max(x["max_error"] for x in hs),
            sum(x["over_tolerance"] for x in hs), sum(x["non_finite"] for x in hs),
            sum(x["large"] for x in hs)))
    lines.append("")
    with open(os.path.join(outdir, "report.md"), "w") as f:
        f.write("\n".join(lines))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", default="cornell")
    ap.add_argument("--quick", action="store_true", help="the CI smoke run (small, under 5 minutes)")
    ap.add_argument("--plan", choices=sorted(PLANS),
                    help="quick, lite (slow scenes), full (default), or budget (the error budget: one factor at a time)")
    ap.add_argument("--out", help="results folder (default bench/results/<scene>[-quick])")
    ap.add_argument("--cache", help="captures and ground truth to reuse (default bench/cache/<scene>)")
    ap.add_argument("--light-field", help="effects plan: measure this .cslf file instead of capturing one")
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
    outdir = a.out or os.path.join(ROOT, "bench", "results", name + ("" if plan_name == "full" else "-" + plan_name))
    os.makedirs(cache, exist_ok=True)
    if os.path.isdir(outdir):
        shutil.rmtree(outdir)
    os.makedirs(outdir)
    views = sized_views(views_file, plan["views"], plan["view_size"], os.path.join(outdir, "views.json"))

    # Ground truth and Cycles' own speed-error curve on the same views.
    tag = "v%d_%d" % (plan["views"], plan["view_size"])
    ref_dir = os.path.join(cache, "truth_%s_s%d" % (tag, plan["truth_samples"]))
    truth(scene_file, views, ref_dir, plan["truth_samples"])
    cycles_curve = []
    for spp in plan["cycles_curve"]:
        d = os.path.join(cache, "truth_%s_s%d" % (tag, spp))
        info = truth(scene_file, views, d, spp)
        per_view = [compare(os.path.join(ref_dir, "view_%03d.exr" % k), [os.path.join(d, "view_%03d.exr" % k)])[0]
                    for k in range(plan["views"])]
        cycles_curve.append({"samples": spp, "seconds_per_frame": mean([v["render_s"] for v in info["views"]]),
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
                    p = {"N": n, "W": w, "codec": codec, "layout": rj.get("layout", layout), "mode": mode,
                         "frame_ms": mean([x["wall_ms"] for x in rs]),
                         # cslf-render leaves out a timer it cannot trust (llvmpipe's)
                         "gpu_timer_ms": mean([x["gpu_timer_ms"] for x in rs])
                         if all("gpu_timer_ms" in x for x in rs) else None,
                         "psnr_db": mean([x["psnr_db"] for x in rs]), "ssim": mean([x["ssim"] for x in rs]),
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
                                     "atlas_ms": d["atlas"]["frame_ms"], "volume_ms": d["volume"]["frame_ms"],
                                     "atlas_psnr": d["atlas"]["psnr_db"], "volume_psnr": d["volume"]["psnr_db"]})
        captures.append(cap)

    # Against 2PP, beside the largest cube's bc1 atlas renders.
    n, w = plan["grid"][-1]
    two = two_plane(scene_file, cache, plan, views, ref_dir, outdir,
                    os.path.join(outdir, "renders", "N%d_W%d_bc1_atlas" % (n, w)))
    cube_bytes = {m: next(p["gpu_bytes"] for p in configurations if p["N"] == n and p["W"] == w and
                          p["codec"] == "bc1" and p["mode"] == m) for m in TWO_PLANE_MODES}
    two["cube"] = {"N": n, "W": w, "gpu_bytes": cube_bytes,
                   "psnr_db": {m: next(p["psnr_db"] for p in configurations if p["N"] == n and p["W"] == w and
                                       p["codec"] == "bc1" and p["mode"] == m) for m in TWO_PLANE_MODES}}

    tight = tight_box(scene_file, cache, plan, views, ref_dir, outdir, configurations) if plan.get("tight_box") else None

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
        ok = [p for p in configurations if p["psnr_db"] is not None and p["psnr_db"] >= c["psnr_db"]]
        if ok:
            best = min(ok, key=lambda p: p["frame_ms"])
            speedups.append({"samples": c["samples"], "cycles_psnr_db": c["psnr_db"], "cycles_s": c["seconds_per_frame"],
                             "config": "N=%d W=%d %s %s %s" % (best["N"], best["W"], best["codec"], best["layout"], best["mode"]),
                             "lf_ms": best["frame_ms"], "speedup": 1e3 * c["seconds_per_frame"] / best["frame_ms"]})
    results = {"scene": name, "plan": plan_name, "machine": machine(), "renderer": renderer,
               "command": "./cslf bench --scene %s%s" % (a.scene, "" if plan_name == "full" else " --plan " + plan_name),
               "views": plan["views"], "view_size": plan["view_size"], "frames": plan["frames"],
               "truth_samples": plan["truth_samples"], "configurations": configurations, "pareto": front,
               "cycles_curve": cycles_curve, "speedups": speedups, "baseline": baseline, "captures": captures,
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
