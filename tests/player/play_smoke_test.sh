#!/usr/bin/env bash
# The windowed player under Xvfb: opens, renders frames, takes a screenshot, closes cleanly.
# The screenshot must show the light field: its centre differs from the background; through the
# Standard view transform 2 stops brighter, the floor below the overlay is brighter.
set -euo pipefail
play=$1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
xvfb-run -a -s "-screen 0 1024x768x24" "$play" --analytic matte --frames 4 --no-overlay \
  --screenshot "$out/shot.png" --width 640 --height 400 >"$out/log" 2>&1 || {
  cat "$out/log"; echo "FAIL: cslf-play exited non-zero"; exit 1; }
grep -q "screenshot: $out/shot.png" "$out/log" || { cat "$out/log"; echo "FAIL: no screenshot line"; exit 1; }
# Mean of a 64x64 patch at the centre (the sphere) against a corner patch (the background).
centre=$(oiiotool "$out/shot.png" --cut 64x64+288+168 --printstats 2>&1 | awk '/Stats Avg/ {print $3 + $4 + $5; exit}')
corner=$(oiiotool "$out/shot.png" --cut 32x32+600+360 --printstats 2>&1 | awk '/Stats Avg/ {print $3 + $4 + $5; exit}')
echo "centre patch $centre, background patch $corner (sums of R, G, B means)"
awk -v c="$centre" -v b="$corner" 'BEGIN { exit !(c > b + 0.3) }' || { echo "FAIL: the centre shows no light field"; exit 1; }
xvfb-run -a -s "-screen 0 1024x768x24" "$play" --analytic matte --frames 4 --no-overlay \
  --view-transform Standard --exposure 2 \
  --screenshot "$out/bright.png" --width 640 --height 400 >"$out/log" 2>&1 || {
  cat "$out/log"; echo "FAIL: cslf-play --view-transform Standard exited non-zero"; exit 1; }
floor() {
  oiiotool "$1" --cut 32x16+304+256 --printstats 2>&1 | awk '/Stats Avg/ {print $3 + $4 + $5; exit}'
}
plain=$(floor "$out/shot.png") bright=$(floor "$out/bright.png")
echo "floor patch $plain, at +2 EV through Standard $bright"
awk -v p="$plain" -v b="$bright" 'BEGIN { exit !(b > p + 0.3) }' ||
  { echo "FAIL: +2 EV is not brighter"; exit 1; }
# The overlay (on by default) draws over the top-left corner.
xvfb-run -a -s "-screen 0 1024x768x24" "$play" --analytic matte --frames 4 \
  --screenshot "$out/overlay.png" --width 640 --height 400 >"$out/log" 2>&1 || {
  cat "$out/log"; echo "FAIL: cslf-play with its overlay exited non-zero"; exit 1; }
# the overlay's window (top left, semi-transparent): how much it changes there, on average
# (oiiotool --diff exits non-zero when they differ, which is the point here)
changed=$({ oiiotool "$out/shot.png" --cut 400x180+12+12 "$out/overlay.png" --cut 400x180+12+12 --diff 2>&1 || true; } |
  awk '/Mean error/ {print $4; exit}')
echo "the overlay's region changes by $changed on average"
awk -v d="$changed" 'BEGIN { exit !(d > 0.02) }' || { echo "FAIL: the overlay draws nothing"; exit 1; }
echo "PASS"
