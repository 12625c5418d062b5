"""The error budget (issue 12): where a light field's error comes from.

./cslf bench --scene SCENE --plan budget. From a base light field (the plan's "base": N, W,
capture samples, codec, depth resolution) one factor is changed at a time (the plan's
"factors": capture noise, W, N, codec, depth, each a dict of what it changes), and every
variant is rendered with the plan's modes at the same novel views; the base is also rendered
with every mode (the reconstruction itself). Each render is measured by cslf-compare against
Cycles with depth: PSNR/SSIM over the whole frame, PSNR over the objects' pixels (truth alpha
> 0), over the edge band (2 px around the truth's depth discontinuities), and the share of the
truth's background where the light field draws something (phantoms); lib/include/cslf/metrics.h
defines them. Error pictures (truth | light field | 4 x |difference|) go to errors/.

The bound: views placed at one of the base grid's sample points, just outside the box and
looking in along a novel view's direction, where the angular interpolation has nothing to do
(every mode reproduces the stored view there, spatially resampled), beside the same view
moved half a sample spacing diagonally (the farthest point from every sample). The gap is what
interpolating between sample points costs on the same content.

New factors (another depth codec, a new mode) are entries of the plan: a factor may set any of
N, W, samples, codec, depth (any cslf-pack --depth), denoise, aa (cslf-render --aa passes of
Cycles' pixel filter), and modes are names cslf-render accepts.
"""
import json
import math
import os
import shutil
import sys
import time

from bench_common import DEPTH_MODES

METRICS = ("psnr_db", "ssim", "object_psnr_db", "edge_psnr_db", "phantom_share", "hole_share")


def _geometry(rb):
    sys.path.insert(0, os.path.join(rb.ROOT, "blender_capture"))
    from cslf_capture import geometry
    return geometry


def _entry(box, eye, d):
    """Entry face and box-local entry point of the ray eye + t d (slab method), or None."""
    c, h = box["center"], box["half_extents"]
    o = [eye[k] - c[k] for k in range(3)]
    t0, t1, face = -math.inf, math.inf, None
    for k in range(3):
        if d[k] == 0.0:
            if abs(o[k]) > h[k]:
                return None
            continue
        a, b = (-h[k] - o[k]) / d[k], (h[k] - o[k]) / d[k]
        near, near_face = (a, 2 * k + 1) if a < b else (b, 2 * k)  # -axis face if entering at -h
        if near > t0:
            t0, face = near, near_face
        t1 = min(t1, max(a, b))
    if not t0 < t1 or t0 <= 0.0:
        return None
    return face, [o[k] + t0 * d[k] for k in range(3)]


def bound_views(rb, box, n, views, indices):
    """For each of the views of these indices: the same direction from the base grid's sample point
    nearest to where its central ray enters the box, and from half a sample spacing off it
    diagonally; both eyes 1e-3 box sizes outside the face (an eye on the box is inside)."""
    g = _geometry(rb)
    half = box["half_extents"]
    eps = 1e-3 * max(half)
    at, off = [], []
    for v in (views[k] for k in indices):
        eye, target = v["eye"], v["target"]
        d = g.normalize(g.sub(target, eye))
        hit = _entry(box, eye, d)
        if hit is None:
            raise SystemExit("cslf bench: novel view %s does not look into the box" % v)
        m, q = hit
        u, w = g.face_uv_local(half, m, q)
        i, j = (min(n - 1, max(0, int(math.floor(x * n)))) for x in (u, w))
        shifted = [(k + 1.0) / n if k + 1 < n else k / n for k in (i,
                                                                   j)]  # a corner between 4 samples
        normal = g.face_normal(m)
        for uv, out in (((i + 0.5) / n, (j + 0.5) / n), at), (tuple(shifted), off):
            p = g.add(box["center"], g.add(g.face_point_local(half, m, uv[0], uv[1]),
                                           g.scale(normal, eps)))
            out.append(dict(v, eye=list(p), target=list(g.add(p, d)),
                            note="%s at (u, v) = (%.4f, %.4f) of face %s, N = %d" % (
                                "sample point" if out is at else "half a sample spacing off",
                                uv[0], uv[1], g.face_name(m), n)))
    return at, off


def truth_for(rb, scene_file, views, out, samples):
    """A cached truth whose views are exactly these (a stale cache is rendered again)."""
    info = os.path.join(out, "truth.json")
    if os.path.exists(info):
        old = [x["view"] for x in json.load(open(info))["views"]]
        if [(x["eye"], x["target"]) for x in old] != [(x["eye"], x["target"]) for x in views] or \
                any(x["width"] != y["width"] for x, y in zip(old, views)):
            rb.log("truth %s has other views: rendering it again" % out)
            shutil.rmtree(out)
    path = os.path.join(out + ".views.json")
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        json.dump({"views": views}, f, indent=1)
    return rb.truth(scene_file, path, out, samples), path


def measure(rb, ref_dir, render_dir, view_count, modes, errors_dir):
    """cslf-compare's numbers of every (view, mode) of a render folder."""
    rows = []
    for k in range(view_count):
        images = [os.path.join(render_dir, "view_%03d_%s.exr" % (k, m)) for m in modes]
        lines = rb.compare(os.path.join(ref_dir, "view_%03d.exr" % k), images,
                           error_pictures=errors_dir)
        for m, x in zip(modes, lines):
            x.update(view=k, mode=m)
            rows.append(x)
    return rows


def summary(rows, views):
    """Means over the given view indices, per mode (dB averaged as the bench does)."""
    out = {}
    for m in sorted({x["mode"] for x in rows}):
        xs = [x for x in rows if x["mode"] == m and x["view"] in views]
        out[m] = {k: _mean([x.get(k) for x in xs]) for k in METRICS}
    return out


def _mean(xs):
    xs = [x for x in xs if x is not None]
    return sum(xs) / len(xs) if xs else None


def budget_main(rb, a, plan, plan_name):
    start = time.time()
    scene_file, views_file, name, cache, outdir = rb.plan_folders(a, plan_name)
    base = dict(plan["base"])
    modes = list(plan["modes"])
    all_modes = rb.MODES  # the reconstruction itself: every mode on the base light field

    # The base capture first: its box places the bound's views.
    captures = {}

    def capture_of(cfg):
        key = (cfg["N"], cfg["W"], cfg["samples"], bool(cfg.get("denoise")))
        if key not in captures:
            captures[key] = rb.capture(scene_file, cache, cfg["N"], cfg["W"], cfg["samples"],
                                       denoise=bool(cfg.get("denoise")))
        return captures[key]

    base_dir, base_cap = capture_of(base)
    with open(views_file) as f:
        novel = json.load(f)["views"][:plan["views"]]
    for v in novel:
        v["width"] = v["height"] = plan["view_size"]
    at, off = bound_views(rb, base_cap["box"], base["N"], novel, plan["bound_from"])
    views = novel + at + off
    novel_idx = set(range(len(novel)))
    at_idx = set(range(len(novel), len(novel) + len(at)))
    off_idx = set(range(len(novel) + len(at), len(views)))
    ref_dir = os.path.join(cache, "truth_budget_v%d_b%s_%d_s%d" % (
        len(novel), "".join(str(k) for k in plan["bound_from"]), plan["view_size"],
        plan["truth_samples"]))
    truth_info, views_path = truth_for(rb, scene_file, views, ref_dir, plan["truth_samples"])
    shutil.copy(views_path, os.path.join(outdir, "views.json"))

    variants = [("base", {})] + [(label, change) for label, change in plan["factors"]]
    rows, renderer = [], ""
    for label, change in variants:
        cfg = dict(base, **change)
        cap_dir, cap = capture_of(cfg)
        packed, info = rb.pack(cap_dir, cfg["codec"], cfg["depth"])
        tag = "N%d_W%d_s%d%s_%s_depth_%s%s" % (cfg["N"], cfg["W"], cfg["samples"], "_denoised"
                                               if cfg.get("denoise")
                                               else "", cfg["codec"], cfg["depth"],
                                               "_aa%d" % cfg["aa"] if cfg.get("aa", 1) > 1 else "")
        render_dir = os.path.join(outdir, "renders", tag)
        vm = all_modes if label == "base" else modes
        # the paper's modes do not read depth: their rows are the base's
        if set(change) == {"depth"}:
            vm = [m for m in vm if m in DEPTH_MODES]
            if not vm:
                continue
        rj = rb.render(packed, views_path, render_dir, "atlas", plan["frames"], modes=vm,
                       aa=cfg.get("aa", 1))
        renderer = rj.get("renderer", "")
        per_view = measure(rb, ref_dir, render_dir, len(views), vm,
                           os.path.join(outdir, "errors", tag))
        novel_mean, at_mean, off_mean = (summary(per_view, idx) for idx in (novel_idx, at_idx,
                                                                            off_idx))
        for m in vm:
            rows.append({"factor": label, "change": change, "config": cfg, "mode": m,
                         "gpu_bytes": rb.gpu_bytes_for(rj, m), "file_bytes": info["file_bytes"],
                         "capture_s": cap["render_wall_s"], "views_captured": cap["views"],
                         "novel": novel_mean[m], "at_sample": at_mean[m], "off_sample": off_mean[m],
                         "per_view": [x for x in per_view if x["mode"] == m]})
    results = {"scene": name, "plan": plan_name, "machine": rb.machine(), "renderer": renderer,
               "base": base,
               "modes": modes,
               "command": "./cslf bench --scene %s --plan %s" % (a.scene, plan_name),
               "views": len(novel), "bound_views": len(at), "view_size": plan["view_size"],
               "truth_samples": plan["truth_samples"], "truth_s": truth_info.get("total_s"),
               "bound": {"at": at, "off": off}, "rows": rows, "elapsed_s": time.time() - start,
               "definitions": {"object": "truth alpha > 0",
                               "edge_band": "within 2 px (Chebyshev) of a 4-neighbour pair of the "
                                            "truth's Z where "
                                            "one side hits nothing or |dz| > 5 % of the nearer "
                                            "depth",
                               "phantom": "truth alpha == 0 and the light field's alpha > 0.05 or "
                                          "any sRGB channel off by > 0.05",
                               "hole": "truth alpha >= 0.99 and the light field's alpha < 0.5",
                               "error_picture": "truth | light field | 4 x |difference| (sRGB)"}}
    with open(os.path.join(outdir, "results.json"), "w") as f:
        json.dump(results, f, indent=1)
    plot(rb, results, outdir)
    report(results, outdir)
    rb.log("report: %s" % os.path.join(outdir, "report.md"))
    return results


def _db(v):
    return "-" if v is None else "%.2f" % v


def _pct(v):  # None: the views have no pixel of that kind (background, covered)
    return "-" if v is None else "%.2f%%" % (100 * v)


def _gain(v, b):
    return "-" if v is None or b is None else "%+.2f" % (v - b)


def _base_row(results, mode):
    return next(r for r in results["rows"] if r["factor"] == "base" and r["mode"] == mode)


def report(results, outdir):
    r = results
    b = r["base"]
    lines = ["# cslf error budget: %s" % r["scene"], "",
             "Machine: %s, %d cores; renderer: %s. Command: `%s`. Run took %.0f s (with the "
             "captures and the truth it found cached; the captures' own times are below)." % (
                 r["machine"]["cpu"], r["machine"]["cores"], r.get("renderer") or "?", r["command"],
                 r["elapsed_s"]),
             "",
             "Base light field: N=%d, W=%d, %d samples per pixel in the capture, %s, depth %s. "
             "Each factor below "
             "changes that alone. Error against Cycles at %d samples per pixel, %d novel views of "
             "%dx%d outside the "
             "box (means over the views; dB averaged), sRGB values, over black." % (
                 b["N"], b["W"], b["samples"], b["codec"], b["depth"], r["truth_samples"],
                 r["views"],
                 r["view_size"], r["view_size"]), "",
             "- whole: PSNR and SSIM over the frame; object: PSNR over the truth's object pixels "
             "(alpha > 0); "
             "edge: PSNR over the pixels within 2 px of a depth discontinuity of the truth (one "
             "side hits "
             "nothing, or a step over 5 % of the nearer depth); phantoms: share of the truth's "
             "background "
             "pixels (alpha 0) where the light field's alpha or any sRGB channel is over 0.05; "
             "holes: share of the truth's fully covered pixels (alpha >= 0.99) that the light "
             "field leaves open (alpha under 0.5) (lib/include/cslf/metrics.h).",
             "- GPU MiB is what the mode reads: colour, plus depth for the depth-corrected modes.",
             "",
             "## One factor at a time", "",
             "| factor | mode | GPU MiB | whole dB | SSIM | object dB | edge dB | phantoms | holes "
             "| gain whole | gain object | gain edge |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for m in r["modes"]:
        base = _base_row(r, m)["novel"]
        for x in (x for x in r["rows"] if x["mode"] == m):
            n = x["novel"]
            lines.append("| %s | %s | %.2f | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
                x["factor"], m, x["gpu_bytes"] / 2 ** 20, _db(n["psnr_db"]),
                "-" if n["ssim"] is None else "%.4f" % n["ssim"], _db(n["object_psnr_db"]),
                _db(n["edge_psnr_db"]),
                _pct(n["phantom_share"]), _pct(n.get("hole_share")),
                _gain(n["psnr_db"], base["psnr_db"]), _gain(n["object_psnr_db"],
                                                            base["object_psnr_db"]),
                _gain(n["edge_psnr_db"], base["edge_psnr_db"])))
    lines += ["",
              "Depth rows are given for the depth-corrected modes only (the paper's modes do not "
              "read depth)."]
    for m in r["modes"]:
        base = _base_row(r, m)["novel"]
        others = [x for x in r["rows"] if x["mode"] == m and x["factor"] != "base"]
        parts = []
        for key, what in (("psnr_db", "whole frame"), ("object_psnr_db", "objects"),
                          ("edge_psnr_db", "edge band")):
            ok = [x for x in others if x["novel"][key] is not None and base[key] is not None]
            if ok:
                best = max(ok, key=lambda x: x["novel"][key])
                parts.append("%s %s (%+.2f dB)" % (what, best["factor"],
                                                   best["novel"][key] - base[key]))
        for key, what in (("phantom_share", "phantoms"), ("hole_share", "holes")):
            ok = [x for x in others if x["novel"].get(key) is not None
                  and base.get(key) is not None]
            if ok:
                best = min(ok, key=lambda x: x["novel"][key])
                parts.append("%s %s (%.2f%% to %.2f%%)" % (what, best["factor"], 100 * base[key],
                                                           100 * best["novel"][key]))
        lines.append("Largest gain for %s: %s." % (m, "; ".join(parts)))
    lines += ["", "![gain of each factor](error_budget.png)", "",
              "## The reconstruction: every mode on the base light field", "",
              "| mode | GPU MiB | whole dB | SSIM | object dB | edge dB | phantoms | holes |",
              "|---|---|---|---|---|---|---|---|"]
    for x in (x for x in r["rows"] if x["factor"] == "base"):
        n = x["novel"]
        lines.append("| %s | %.2f | %s | %.4f | %s | %s | %s | %s |" % (
            x["mode"], x["gpu_bytes"] / 2 ** 20, _db(n["psnr_db"]), n["ssim"],
            _db(n["object_psnr_db"]),
            _db(n["edge_psnr_db"]), _pct(n["phantom_share"]), _pct(n.get("hole_share"))))
    lines += ["", "## The bound: a camera at a sample point", "",
              "%d views from the base grid's sample point nearest to where a novel view's central "
              "ray enters the "
              "box, looking the same way (eye 1e-3 box sizes outside the face), and the same views "
              "half a sample "
              "spacing off diagonally. At the sample point only what is stored limits the light "
              "field (W, codec, "
              "capture noise); the difference to the off-sample view is what interpolating between "
              "sample points "
              "costs, plus what the two cameras see differently: with N x2 both stand midway "
              "between samples, so "
              "its row's difference is the content's share alone. The views:" % r["bound_views"],
              ""]
    for v in r["bound"]["at"] + r["bound"]["off"]:
        lines.append("- eye (%.3f, %.3f, %.3f): %s" % (v["eye"][0], v["eye"][1], v["eye"][2],
                                                       v["note"]))
    lines += ["",
              "| factor | mode | at sample: whole / object / edge dB, phantoms | half off: whole / "
              "object / edge dB, "
              "phantoms | cost of being off (object dB) |", "|---|---|---|---|---|"]
    for m in r["modes"]:
        for x in (x for x in r["rows"] if x["mode"] == m):
            a_, o_ = x["at_sample"], x["off_sample"]
            lines.append("| %s | %s | %s / %s / %s, %s | %s / %s / %s, %s | %s |" % (
                x["factor"], m, _db(a_["psnr_db"]), _db(a_["object_psnr_db"]),
                _db(a_["edge_psnr_db"]),
                _pct(a_["phantom_share"]), _db(o_["psnr_db"]), _db(o_["object_psnr_db"]),
                _db(o_["edge_psnr_db"]), _pct(o_["phantom_share"]),
                _gain(o_["object_psnr_db"], a_["object_psnr_db"])))
    lines += ["", "## Per view (base)", "",
              "| view | mode | whole dB | object dB | edge dB | phantoms | holes | object / edge / "
              "background px | error picture |",
              "|---|---|---|---|---|---|---|---|---|"]
    for m in r["modes"]:
        for v in _base_row(r, m)["per_view"]:
            pic = os.path.relpath(v["error_picture"], outdir) if v.get("error_picture") else ""
            lines.append("| %d | %s | %s | %s | %s | %s | %s | %d / %d / %d | [png](%s) |" % (
                v["view"], m, _db(v["psnr_db"]), _db(v["object_psnr_db"]), _db(v["edge_psnr_db"]),
                _pct(v["phantom_share"]), _pct(v.get("hole_share")), v.get("object_pixels", 0),
                v.get("edge_pixels", 0),
                v.get("background_pixels", 0), pic))
    lines += ["",
              "Views %d..%d are the bound's: %d at sample points, then as many half a spacing off."
              % (r["views"], r["views"] + 2 * r["bound_views"] - 1, r["bound_views"]), "",
              "Error pictures of every render: `errors/<light field>/view_NNN_MODE_error.png` "
              "(truth | light field | 4 x |difference| of the sRGB values).", "",
              "## Captures", "", "| N | W | samples | views | captured s |",
              "|---|---|---|---|---|"]
    seen = set()
    for x in r["rows"]:
        c = x["config"]
        key = (c["N"], c["W"], c["samples"])
        if key not in seen:
            seen.add(key)
            lines.append("| %d | %d | %d | %d | %.0f |"
                         % (c["N"], c["W"], c["samples"], x["views_captured"], x["capture_s"]))
    lines.append("")
    with open(os.path.join(outdir, "report.md"), "w") as f:
        f.write("\n".join(lines))


def plot(rb, results, outdir):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        rb.log("matplotlib missing (python3-matplotlib): no plots")
        return
    modes = results["modes"]
    factors = [f for f in dict.fromkeys(x["factor"] for x in results["rows"]) if f != "base"]
    fig, axes = plt.subplots(1, len(modes), figsize=(5.2 * len(modes), 4.4), squeeze=False)
    for ax, m in zip(axes[0], modes):
        base = _base_row(results, m)["novel"]
        rows = {x["factor"]: x["novel"] for x in results["rows"] if x["mode"] == m}
        width = 0.27
        for k, (key, label) in enumerate((("psnr_db", "whole"), ("object_psnr_db", "object"),
                                          ("edge_psnr_db", "edge band"))):
            gains = [(rows[f][key] - base[key]) if rows.get(f) and rows[f][key] is not None
                     and base[key] is not None
                     else 0.0 for f in factors]
            ax.bar([i + (k - 1) * width for i in range(len(factors))], gains, width, label=label)
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_xticks(range(len(factors)))
        ax.set_xticklabels(factors, rotation=35, ha="right", fontsize=8)
        ax.set_ylabel("PSNR gain over the base, dB")
        ax.set_title("%s, %s: base %.2f dB whole, %.2f object, %.2f edge, %.1f%% phantoms" % (
            results["scene"], m, base["psnr_db"], base["object_psnr_db"], base["edge_psnr_db"],
            100 * (base["phantom_share"] or 0.0)), fontsize=8)
        ax.grid(True, axis="y", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "error_budget.png"), dpi=110)
