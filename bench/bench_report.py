"""The bench's report: results.json to report.md and its plots (matplotlib)."""

import os

from bench_common import DEPTH_MODES, EDGE_MODES, MODES, TWO_PLANE_MODES, log


def tight_box_section(t):
    if not t:
        return []
    h = t["box"]["half_extents"]
    lines = ["", "## Tight box against the cube", "",
             "N=%d, W=%d, bc1, the same views: the box fitted per axis (half extents %.2f x %.2f x "
             "%.2f m, captured in %.0f s) against the cube around the scene."
             % (t["N"], t["W"], h[0], h[1], h[2], t["render_wall_s"]), "",
             "Sample grids: N x N on every face (uniform), proportional to the box's sides with N "
             "along the longest (docs/conventions.md), or chosen with W by `capture --budget` from "
             "a pilot capture within the GPU bytes of the cube's DBLI row (docs/capture.md, "
             "\"Budget\"; "
             "N is then its largest count). GPU MiB is what each mode reads (depth only for DBLI).",
             "",
             "| grids | N | W | views | captured s | mode | cube dB | tight dB | gain | GPU MiB "
             "tight / cube |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for x in t["rows"]:
        lines.append("| %s | %d | %d | %d | %.0f | %s | %.2f | %.2f | %+.2f | %.2f / %.2f |" % (
            x.get("grids", "uniform"), x.get("N", t["N"]), x.get("W", t["W"]), x.get("views", 0),
            x.get("render_wall_s", 0.0),
            x["mode"], x["cube_psnr_db"], x["tight_psnr_db"],
            x["tight_psnr_db"] - x["cube_psnr_db"],
            x["tight_gpu_bytes"] / 2 ** 20, x["cube_gpu_bytes"] / 2 ** 20))
    return lines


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
    ax.plot([p["frame_ms"] for p in front], [p["psnr_db"] for p in front], "k--", lw=1,
            label="Pareto front")
    cyc = results["cycles_curve"]
    if cyc:
        ax.plot([1e3 * c["seconds_per_frame"] for c in cyc], [c["psnr_db"] for c in cyc], "r-o",
                label="Cycles (spp labelled)")
        for c in cyc:
            ax.annotate(str(c["samples"]), (1e3 * c["seconds_per_frame"], c["psnr_db"]), fontsize=8)
    ax.set_xscale("log")
    ax.set_xlabel("frame time, ms (log; %dx%d)" % (results["view_size"], results["view_size"]))
    ax.set_ylabel("PSNR vs Cycles %d spp, dB (sRGB)" % results["truth_samples"])
    ax.set_title("%s: error against speed\n%s; %s"
                 % (results["scene"], results["machine"]["cpu"], results["renderer"]), fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    save_figure(fig, outdir, "error_vs_speed.png")
    if results["scaling"]:
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for config, style in zip(sorted({r["config"] for r in results["scaling"]}), ("-o", "--s")):
            for mode in MODES:
                s = sorted((r for r in results["scaling"] if r["mode"] == mode
                            and r["config"] == config),
                           key=lambda r: r["size"])
                ax.plot([r["size"] for r in s], [r["frame_ms"] for r in s], style, label="%s %s"
                        % (config, mode))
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
             "Memory is what the mode reads on the GPU: the colour payload, plus for the "
             "depth-corrected modes the depth texture (W/4 per side, half floats).", "",
             "| N | W | codec | layout | CBSI MiB | CBSI dB | DBLI MiB | DBLI dB | DBLI - CBSI | "
             "DCBSI dB | DCBSI - CBSI |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]

    def find(p, mode):
        return next((q for q in cfg if q["mode"] == mode
                     and all(q[k] == p[k] for k in ("N", "W", "codec", "layout"))), None)
    for p in sorted((q for q in cfg if q["mode"] == "CBSI"),
                    key=lambda q: (q["N"], q["W"], q["codec"], q["layout"])):
        dbli, dcbsi = find(p, "DBLI"), find(p, "DCBSI")
        if not dbli or not dcbsi:
            continue
        lines.append("| %d | %d | %s | %s | %.1f | %.2f | %.1f | %.2f | %+.2f | %.2f | %+.2f |" % (
            p["N"], p["W"], p["codec"], p["layout"], p["gpu_bytes"] / 2 ** 20, p["psnr_db"],
            dbli["gpu_bytes"] / 2 ** 20, dbli["psnr_db"], dbli["psnr_db"] - p["psnr_db"],
            dcbsi["psnr_db"],
            dcbsi["psnr_db"] - p["psnr_db"]))
    cbsi = [q for q in cfg if q["mode"] == "CBSI"]
    depth = [q for q in cfg if q["mode"] in DEPTH_MODES]
    if cbsi and depth:
        best = max(cbsi, key=lambda q: q["psnr_db"])
        reach = [q for q in depth if q["psnr_db"] >= best["psnr_db"]]
        lines += ["", "Best uniform CBSI at any memory: %.2f dB (N=%d W=%d %s %s, %.1f MiB)." % (
            best["psnr_db"], best["N"], best["W"], best["codec"], best["layout"],
            best["gpu_bytes"] / 2 ** 20)]
        if reach:
            small = min(reach, key=lambda q: q["gpu_bytes"])
            lines.append("Smallest depth-corrected configuration at or above it: %s N=%d W=%d %s "
                         "%s, %.2f dB in "
                         "%.1f MiB (%.2fx the memory)." % (small["mode"], small["N"], small["W"],
                                                           small["codec"],
                                                           small["layout"], small["psnr_db"],
                                                           small["gpu_bytes"] / 2 ** 20,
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
             "A two-parallel-plane light field of the same box: only face pair %s, N'=%d, W=%d (%d "
             "views, "
             "captured in %.0f s), bc1, rendered by the same code: %s MiB on the GPU against the "
             "cube's "
             "(N=%d, W=%d, bc1) %s MiB. A ray is uncovered when it does not pass through both "
             "planes. "
             "PSNR where covered is over the 2PP's covered pixels only, for both light fields." % (
                 t["pairs"], t["N"], t["W"], t["views_captured"], t["render_wall_s"],
                 " / ".join("%.1f (%s)" % (t["gpu_bytes"][m] / 2 ** 20, m)
                            for m in TWO_PLANE_MODES),
                 c["N"], c["W"], " / ".join("%.1f" % (c["gpu_bytes"][m] / 2 ** 20)
                                            for m in TWO_PLANE_MODES)), "",
             "| view | mode | uncovered | 2PP PSNR where covered | cube PSNR, same pixels |",
             "|---|---|---|---|---|"]

    def db(v):  # None: no pixel to measure (a view the 2PP does not cover at all)
        return "-" if v is None else "%.2f" % v
    for x in t["rows"]:
        if x["uncovered_share"] >= 1.0:
            x["covered_psnr_db"] = x["cube_psnr_same_pixels_db"] = None
    for x in sorted(t["rows"], key=lambda x: (x["mode"], x["view"])):
        lines.append("| %d | %s | %.1f%% | %s | %s |"
                     % (x["view"], x["mode"], 100 * x["uncovered_share"],
                        db(x["covered_psnr_db"]), db(x["cube_psnr_same_pixels_db"])))
    for m in TWO_PLANE_MODES:
        xs = [x for x in t["rows"] if x["mode"] == m]
        lines.append("| mean | %s | %.1f%% | %s | %s |" % (
            m, 100 * mean([x["uncovered_share"] for x in xs]), db(mean([x["covered_psnr_db"]
                                                                        for x in xs])),
            db(mean([x["cube_psnr_same_pixels_db"] for x in xs]))))
    full = sum(1 for x in t["rows"] if x["mode"] == TWO_PLANE_MODES[0]
               and x["uncovered_share"] == 0.0)
    lines += ["", "%d of %d novel views are fully covered by the 2PP; the cube covers all of them."
              % (full, views)]
    return lines


def report(results, outdir):
    r = results
    lines = ["# cslf benchmark: %s (%s run)" % (r["scene"], r["plan"]), "",
             "Machine: %s, %d cores; renderer: %s. Command: `%s`. Run took %.0f s." %
             (r["machine"]["cpu"], r["machine"]["cores"], r["renderer"], r["command"],
              r["elapsed_s"]), "",
             "Error: PSNR and SSIM on sRGB display values (clamped, no tone mapping) against "
             "Cycles at %d samples per pixel, mean over %d novel views of %dx%d outside the box; "
             "display dB and SSIM: "
             "PSNR and SSIM through the scene's view transform (Filmic, AgX; the sRGB figures for "
             "Standard, docs/conventions.md). Frame time: "
             "wall clock around the draw and glFinish, median of %d frames (the GPU timer, where "
             "cslf-render trusts it, is gpu_timer_ms in results.json; llvmpipe's is not)." %
             (r["truth_samples"], r["views"], r["view_size"], r["view_size"], r["frames"]), "",
             "## Error against speed", "",
             "| N | W | codec | layout | mode | frame ms | PSNR dB | display dB | SSIM "
             "| display SSIM | GPU MiB | Pareto |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for i, p in sorted(enumerate(r["configurations"]),
                       key=lambda ip: (ip[1]["N"], ip[1]["W"], ip[1]["codec"], ip[1]["layout"],
                                       MODES.index(ip[1]["mode"]))):
        lines.append("| %d | %d | %s | %s | %s | %.2f | %.2f | %.2f | %.4f | %.4f | %.1f | %s |" %
                     (p["N"], p["W"], p["codec"], p["layout"], p["mode"], p["frame_ms"],
                      p["psnr_db"], p.get("display_psnr_db", p["psnr_db"]), p["ssim"],
                      p.get("display_ssim", p["ssim"]), p["gpu_bytes"] / 2 ** 20,
                      "yes" if i in r["pareto"] else ""))
    lines += ["", "![error against speed](error_vs_speed.png)", "", "## Against path tracing", "",
              "| Cycles spp | s per frame | PSNR dB | SSIM |", "|---|---|---|---|"]
    for c in r["cycles_curve"]:
        lines.append("| %d | %.2f | %.2f | %.4f |" % (c["samples"], c["seconds_per_frame"],
                                                      c["psnr_db"], c["ssim"]))
    for s in r["speedups"]:
        lines.append("")
        lines.append("Best light field at or above Cycles %d spp's PSNR (%.2f dB): %s, %.2f ms, "
                     "%.0fx faster than Cycles' %.2f s."
                     % (s["samples"], s["cycles_psnr_db"], s["config"], s["lf_ms"], s["speedup"],
                        s["cycles_s"]))
    if not r["speedups"]:
        lines.append("\nNo light-field configuration reached the PSNR of any Cycles point above.")
    lines += ["", "## Against the paper's way (atlas: every (u, v) tap its own fetch)", "",
              "| N | W | codec | mode | atlas ms | volume ms | speed-up | PSNR atlas | PSNR volume "
              "|",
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
            row = [next((x["frame_ms"] for x in r["scaling"] if x["config"] == config
                         and x["mode"] == mode and
                         x["size"] == s), None) for s in r["scaling_sizes"]]
            lines.append("| %s | %s | %s |" % (config, mode, " | ".join("%.1f" % v if v is not None
                                                                        else "-" for v in row)))
    lines += ["", "Configuration: %s." % r["scaling_config"], "",
              "![resolution scaling](resolution_scaling.png)", "",
              "## Memory, capture and pack cost", "",
              "| N | W | views | capture s | views/s | overhead ms/view | codec | file MiB | pack "
              "Mpixel/s |",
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
              "Analytic light fields (exact float texels), 96x96 views; the CPU reference works in "
              "double "
              "precision. Largest per-pixel error off the box's outline, pixels over the 4e-3 "
              "tolerance, "
              "non-finite pixels, and pixels off by 0.1 or more: for the paper's modes a crack; "
              "for the "
              "depth-corrected ones a per-tap choice (depth texel, tolerance, majority) that float "
              "and double make differently at an exact tie.", "",
              "| case | layout | modes | pixels per mode | max error | over tolerance | non-finite "
              "| off by >= 0.1 |",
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
