#!/usr/bin/env python3
"""Runs ./cslf bench --quick into a temporary folder and checks the report is produced and
its numbers are sane (not how fast: speed is the benchmark's to report, not a test's)."""
import json
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def main():
    build = sys.argv[1]
    with tempfile.TemporaryDirectory() as tmp:
        out, cache = os.path.join(tmp, "results"), os.path.join(tmp, "cache")
        env = dict(os.environ, CSLF_BUILD=build)
        subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "bench", "run_bench.py"), "--quick",
                        "--out", out, "--cache", cache], check=True, env=env)
        r = json.load(open(os.path.join(out, "results.json")))
        report = open(os.path.join(out, "report.md")).read()
        failures = []

        def check(ok, what):
            if not ok:
                failures.append(what)

        check("## Error against speed" in report and "## Against path tracing" in report, "report sections")
        check(os.path.exists(os.path.join(out, "error_vs_speed.png")), "error_vs_speed.png")
        configs = r["configurations"]
        check(len(configs) == 33, "33 configurations (bc1 atlas, rgba8 atlas and volume, 11 modes)")
        for p in configs:
            name = "%s %s %s" % (p["codec"], p["layout"], p["mode"])
            check(p["frame_ms"] > 0 and math.isfinite(p["frame_ms"]), name + ": frame time")
            check(10.0 < p["psnr_db"] < 60.0, name + ": PSNR %.2f dB outside 10..60" % p["psnr_db"])
            check(0.0 < p["ssim"] <= 1.0, name + ": SSIM %.4f" % p["ssim"])
        # The volume layout computes the same weights as the atlas: same error.
        for a in configs:
            for v in configs:
                if a["layout"] == "atlas" and v["layout"] == "volume" and a["codec"] == v["codec"] and a["mode"] == v["mode"]:
                    check(abs(a["psnr_db"] - v["psnr_db"]) < 0.05, "%s: atlas and volume PSNR differ" % a["mode"])
        # Smoother modes beat nearest neighbour on the same light field.
        by = {(p["codec"], p["layout"], p["mode"]): p["psnr_db"] for p in configs}
        check(by[("bc1", "atlas", "BLI")] > by[("bc1", "atlas", "NNI")], "BLI beats NNI")
        # Depth correction beats the paper's blend on the same light field.
        check(by[("bc1", "atlas", "DBLI")] > by[("bc1", "atlas", "BLI")], "DBLI beats BLI")
        check(by[("bc1", "atlas", "EBLI")] > by[("bc1", "atlas", "BLI")], "EBLI beats BLI")
        check("## Depth-corrected interpolation against the paper's CBSI" in report, "depth-correction section")
        # The light slab fails where rays miss one of its two planes, and answers elsewhere.
        two = r["two_plane"]["rows"]
        check("## Against 2PP" in report, "2PP section")
        check(any(x["uncovered_share"] > 0.01 for x in two), "2PP leaves some rays uncovered")
        check(all(x["uncovered_share"] < 0.99 for x in two), "2PP covers part of every view")
        check(all(10.0 < x["covered_psnr_db"] < 60.0 and 10.0 < x["cube_psnr_same_pixels_db"] < 60.0 for x in two),
              "2PP and cube PSNR where covered within 10..60 dB")
        cyc = [c["psnr_db"] for c in r["cycles_curve"]]
        check(all(b > a for a, b in zip(cyc, cyc[1:])), "Cycles' PSNR rises with samples: %s" % cyc)
        check(bool(r["pareto"]), "a Pareto front")
        for f in failures:
            print("FAIL: " + f)
        print("%d passed, %d failed" % (1 if not failures else 0, 1 if failures else 0))
        return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
