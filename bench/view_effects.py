"""What a light field gives for free (issue 16), measured: stereo, depth of field, video.

./cslf bench --scene cornell --plan effects [--light-field FILE]. On one light field (the
plan's capture, or --light-field FILE):

- Stereo: the frame time of one side-by-side frame (both eyes) against the mono frame of the
  same view and size, per mode (the plan's stereo_size, llvmpipe or the GPU at hand).
- Depth of field: Cycles' own depth of field (a lens of the plan's aperture radius, focused on
  the plan's focus distance) as the truth at the first novel view, and cslf-render's thin lens
  with K lens samples for each K of the plan: PSNR against it beside the pinhole light field
  against the pinhole truth, the frame time per pass, and the passes to converge (the smallest
  K within 0.1 dB of the largest K's PSNR).
- Video: a turntable of the plan's frames encoded to H.264: seconds per frame, rendering and
  encoding together.

Pictures: a side-by-side pair, a refocused pair at two focus distances, a strip of video
frames (report.md, and pictures/).
"""
import json
import os
import re
import shutil
import subprocess
import time


def effects_main(rb, a, plan, plan_name):
    start = time.time()
    scene_file, views_file, name, cache, outdir = rb.plan_folders(a, plan_name)
    pictures = os.path.join(outdir, "pictures")
    os.makedirs(pictures)
    if a.light_field:
        packed, source = a.light_field, "the file %s" % a.light_field
    else:
        cap_dir, _ = rb.capture(scene_file, cache, plan["N"], plan["W"], plan["samples"])
        packed, _ = rb.pack(cap_dir, plan["codec"])
        source = "N=%d W=%d %d samples, %s, depth %s" % (plan["N"], plan["W"], plan["samples"],
                                                         plan["codec"], rb.DEPTH)
    render_exe = os.path.join(rb.BIN, "cslf-render")
    modes = plan["modes"]

    def render(args, out):
        os.makedirs(out, exist_ok=True)
        rb.run([render_exe, packed, "--background", rb.BACKGROUND, "--json",
                os.path.join(out, "render.json"),
                "-o", out] + args)
        return json.load(open(os.path.join(out, "render.json")))

    # -- stereo: both eyes against mono, the same view and size
    big = rb.sized_views(views_file, 1, plan["stereo_size"], os.path.join(outdir, "big_view.json"))
    stereo = []
    mono = render(["--views", big, "--interp", ",".join(modes), "--frames", str(plan["frames"])],
                  os.path.join(outdir, "mono"))
    pair = render(["--views", big, "--interp", ",".join(modes), "--frames", str(plan["frames"]),
                   "--stereo", "sbs"], os.path.join(outdir, "stereo"))
    for m in modes:
        a_ms = next(r["wall_ms"] for r in mono["results"] if r["mode"] == m)
        b_ms = next(r["wall_ms"] for r in pair["results"] if r["mode"] == m)
        stereo.append({"mode": m, "mono_ms": a_ms, "stereo_ms": b_ms, "ratio": b_ms / a_ms})
    small = rb.sized_views(views_file, 1, plan["view_size"], os.path.join(outdir, "view.json"))
    render(["--views", small, "--interp", modes[-1], "--stereo", "sbs"],
           os.path.join(outdir, "stereo_small"))
    shutil.copy(os.path.join(outdir, "stereo_small", "view_000_%s.png" % modes[-1]),
                os.path.join(pictures, "stereo_sbs.png"))

    # -- depth of field against Cycles' own
    view = json.load(open(small))["views"][0]
    ap, focus = plan["aperture"], plan["focus_distance"]
    tag = "v1_%d" % plan["view_size"]
    pin_truth = os.path.join(cache, "truth_%s_s%d" % (tag, plan["truth_samples"]))
    rb.truth(scene_file, small, pin_truth, plan["truth_samples"])
    dof_truth = os.path.join(cache, "truth_%s_s%d_dof_a%g_f%g" % (tag, plan["truth_samples"], ap,
                                                                  focus))
    if not os.path.exists(os.path.join(dof_truth, "truth.json")):
        rb.run([os.path.join(rb.ROOT, "cslf"), "truth", scene_file, "--views", small, "-o",
                dof_truth,
                "--samples", str(plan["truth_samples"]), "--aperture", str(ap), "--focus-distance",
                str(focus)],
               live=True)
    cycles_dof_s = json.load(open(os.path.join(dof_truth, "truth.json")))["views"][0]["render_s"]
    pinhole = render(["--views", small, "--interp", ",".join(modes), "--truth", pin_truth],
                     os.path.join(outdir, "pinhole"))
    dof = []
    for k in plan["lens_samples"]:
        r = render(["--views", small, "--interp", ",".join(modes), "--truth", dof_truth, "--frames",
                    "3",
                    "--aperture", str(ap), "--focus-distance", str(focus), "--lens-samples",
                    str(k)],
                   os.path.join(outdir, "dof_K%d" % k))
        for x in r["results"]:
            dof.append({"mode": x["mode"], "K": k, "psnr_db": x["psnr_db"], "ssim": x["ssim"],
                        "frame_ms": x["wall_ms"], "pass_ms": x["wall_ms"] / k})
    converge = {}
    for m in modes:
        rows = [d for d in dof if d["mode"] == m]
        best = max(rows, key=lambda d: d["K"])["psnr_db"]
        converge[m] = min(d["K"] for d in rows if d["psnr_db"] >= best - 0.1)
    # refocused pair: on the plan's focus distance and on the far wall
    kmax = max(plan["lens_samples"])
    near_dir = os.path.join(outdir, "dof_K%d" % kmax)
    far = plan["focus_far"]
    render(["--views", small, "--interp", modes[-1], "--aperture", str(ap), "--focus-distance",
            str(far),
            "--lens-samples", str(kmax)], os.path.join(outdir, "dof_far"))
    subprocess.run(["oiiotool", os.path.join(near_dir, "view_000_%s.png" % modes[-1]),
                    os.path.join(outdir, "dof_far", "view_000_%s.png" % modes[-1]),
                    os.path.join(dof_truth, "view_000.png"), "--mosaic", "3x1",
                    "-o", os.path.join(pictures, "refocus.png")], check=True)

    # -- video: a turntable, rendered and encoded
    t0 = time.time()
    video = os.path.join(outdir, "orbit.mp4")
    text = rb.run([render_exe, packed, "--background", rb.BACKGROUND, "--orbit",
                   str(plan["video_frames"]),
                   "--arc", str(plan["video_arc"]), "--width", "640", "--height", "480", "--interp",
                   modes[-1],
                   "--video", video])
    video_s = time.time() - t0
    strip = os.path.join(outdir, "strip")
    os.makedirs(strip)
    step = max(1, plan["video_frames"] // 6)
    subprocess.run(["ffmpeg", "-loglevel", "error", "-i", video, "-vf",
                    "select=not(mod(n\\,%d)),scale=160:-1,tile=6x1" % step, "-frames:v", "1",
                    os.path.join(pictures, "orbit_strip.png")], check=True)
    frames_line = re.search(r"rendered and encoded (\d+) frames in ([0-9.]+) s", text)

    results = {"scene": name, "plan": plan_name, "machine": rb.machine(),
               "renderer": mono["renderer"],
               "light_field": source, "command": "./cslf bench --scene %s --plan %s%s" % (
                   a.scene, plan_name, " --light-field " + a.light_field if a.light_field else ""),
               "view": view, "stereo_size": plan["stereo_size"], "stereo": stereo,
               "aperture": ap, "focus_distance": focus, "cycles_dof_s": cycles_dof_s,
               "truth_samples": plan["truth_samples"],
               "pinhole": [{"mode": x["mode"], "psnr_db": x["psnr_db"], "ssim": x["ssim"]}
                           for x in pinhole["results"]],
               "dof": dof, "passes_to_converge": converge,
               "video": {"frames": plan["video_frames"], "arc": plan["video_arc"],
                         "size": "640x480", "seconds": video_s,
                         "ms_per_frame": (1e3 * float(frames_line.group(2))
                                          / int(frames_line.group(1)) if frames_line else None)},
               "elapsed_s": time.time() - start}
    with open(os.path.join(outdir, "results.json"), "w") as f:
        json.dump(results, f, indent=1)
    report(results, outdir)
    rb.log("report: %s" % os.path.join(outdir, "report.md"))


def report(r, outdir):
    m = r["machine"]
    lines = ["# cslf: stereo, depth of field and video (%s)" % r["scene"], "",
             "Machine: %s, %d cores; renderer: %s. Light field: %s. Command: `%s`." % (
                 m["cpu"], m["cores"], r["renderer"], r["light_field"], r["command"]), "",
             "## Stereo: both eyes against one (%d x %d per eye)" % (r["stereo_size"],
                                                                     r["stereo_size"]), "",
             "| mode | mono ms | side-by-side ms (both eyes) | ratio |", "|---|---:|---:|---:|"]
    for s in r["stereo"]:
        lines.append("| %s | %.1f | %.1f | %.2f |" % (s["mode"], s["mono_ms"], s["stereo_ms"],
                                                      s["ratio"]))
    lines += ["", "![side by side](pictures/stereo_sbs.png)", "",
              "## Depth of field against Cycles' own", "",
              "Aperture radius %g m, focus distance %g m; truth: Cycles at %d samples with the "
              "same lens (%.1f s), the pinhole truth at the same samples." % (
                  r["aperture"], r["focus_distance"], r["truth_samples"], r["cycles_dof_s"]), "",
              "| mode | pinhole PSNR (against the pinhole truth) | "
              + " | ".join("K=%d PSNR" % k for k in sorted({d["K"] for d in r["dof"]}))
              + " | ms per pass | passes to converge |",
              "|---|---:|" + "---:|" * (len({d["K"] for d in r["dof"]}) + 2)]
    for p in r["pinhole"]:
        rows = sorted((d for d in r["dof"] if d["mode"] == p["mode"]), key=lambda d: d["K"])
        lines.append("| %s | %.2f | %s | %.1f | %d |" % (
            p["mode"], p["psnr_db"], " | ".join("%.2f" % d["psnr_db"] for d in rows),
            sum(d["pass_ms"] for d in rows) / len(rows), r["passes_to_converge"][p["mode"]]))
    lines += ["",
              "Left: focused at %g m; middle: focused on the far wall; right: Cycles' depth of "
              "field (focused at %g m)." % (r["focus_distance"], r["focus_distance"]), "",
              "![refocused](pictures/refocus.png)", "",
              "## Video", "",
              "A %g-degree orbit of %d frames at %s, rendered and encoded to H.264: %.1f ms per "
              "frame (%.1f s in "
              "all, with the program's start)." % (r["video"]["arc"], r["video"]["frames"],
                                                   r["video"]["size"],
                                                   r["video"]["ms_per_frame"] or 0.0,
                                                   r["video"]["seconds"]), "",
              "![video frames](pictures/orbit_strip.png)", ""]
    with open(os.path.join(outdir, "report.md"), "w") as f:
        f.write("\n".join(lines))
