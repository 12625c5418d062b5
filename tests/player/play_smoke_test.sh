#!/usr/bin/env bash
# The windowed player under Xvfb: opens, renders frames, takes a screenshot, closes cleanly.
# The screenshot must show the light field: its centre differs from the background.
set -euo pipefail
play=$1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
xvfb-run -a -s "-screen 0 1024x768x24" "$play" --analytic matte --frames 4 \
  --screenshot "$out/shot.png" --width 640 --height 400 >"$out/log" 2>&1 || {
  cat "$out/log"; echo "FAIL: cslf-play exited non-zero"; exit 1; }
grep -q "screenshot: $out/shot.png" "$out/log" || { cat "$out/log"; echo "FAIL: no screenshot line"; exit 1; }
# Mean of a 64x64 patch at the centre (the sphere) against a corner patch (the background).
centre=$(oiiotool "$out/shot.png" --cut 64x64+288+168 --printstats 2>&1 | awk '/Stats Avg/ {print $3 + $4 + $5; exit}')
corner=$(oiiotool "$out/shot.png" --cut 32x32+600+360 --printstats 2>&1 | awk '/Stats Avg/ {print $3 + $4 + $5; exit}')
echo "centre patch $centre, background patch $corner (sums of R, G, B means)"
awk -v c="$centre" -v b="$corner" 'BEGIN { exit !(c > b + 0.3) }' || { echo "FAIL: the centre shows no light field"; exit 1; }
echo "PASS"
