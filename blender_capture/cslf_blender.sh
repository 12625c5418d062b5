#!/usr/bin/env bash
# Runs the Blender side of `./cslf capture` and `./cslf truth` (called by the cslf driver).
#
#   cslf_blender.sh capture SCENE.(blend|py) -o DIR [capture options]   (see capture_cli.py)
#   cslf_blender.sh capture --merge DIR1 DIR2 ... -o DIR [--move]
#   cslf_blender.sh truth   SCENE.(blend|py) --views VIEWS.json -o DIR [--samples S]
#
# A SCENE ending in .py is an example builder (examples/*.py): it is built once into
# $CSLF_SCENE_CACHE (default ~/.cache/cslf/scenes) under a name holding its sha256.
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
CLI=$HERE/capture_cli.py
BLENDER=${BLENDER:-blender}
die() { echo "cslf: $*" >&2; exit 1; }

# The system python3 (the one Blender's Debian build uses) for the merge step.
PY3=python3
[ -x /usr/bin/python3 ] && PY3=/usr/bin/python3

need_oiio() {
  "$BLENDER" -b --factory-startup --python-exit-code 1 \
    --python-expr "import OpenImageIO, numpy" >/dev/null 2>&1 && return 0
  if [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null; then
    echo "cslf setup: installing python3-openimageio python3-numpy"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      python3-openimageio python3-numpy >/dev/null
  else
    die "Blender's Python lacks OpenImageIO/numpy: install python3-openimageio python3-numpy"
  fi
}

scene_blend() {  # prints the .blend to use for $1
  local s=$1
  [ -f "$s" ] || die "no scene file '$s'"
  case "$s" in
    *.blend) echo "$s" ;;
    *.py)
      local cache=${CSLF_SCENE_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/cslf/scenes}
      local hash; hash=$(cat "$s" | sha256sum | cut -c1-16)
      local out; out=$cache/$(basename "$s" .py)-$hash.blend
      if [ ! -f "$out" ]; then
        mkdir -p "$cache"
        local tmp=$cache/.build-$$.blend
        echo "cslf: building $s -> $out" >&2
        "$BLENDER" -b --factory-startup --python-exit-code 1 --python "$s" -- "$tmp" \
          >"$cache/.build-$$.log" 2>&1 || { cat "$cache/.build-$$.log" >&2; rm -f "$tmp"; die "building $s failed"; }
        mv "$tmp" "$out"; rm -f "$cache/.build-$$.log"
      fi
      echo "$out" ;;
    *) die "scene must be a .blend or an example builder .py: '$s'" ;;
  esac
}

cmd=${1:-}; shift || true
case "$cmd" in
  capture|truth) ;;
  *) die "usage: cslf_blender.sh capture|truth SCENE ..." ;;
esac
if [ "$cmd" = capture ] && [ "${1:-}" = --merge ]; then
  shift
  exec "$PY3" "$CLI" merge "$@"
fi
case "${1:-}" in
  ""|-h|--help)
    "$PY3" "$CLI" "$cmd" --help | sed "s/capture_cli.py $cmd/cslf $cmd SCENE.blend/"; exit 0 ;;
  -*) die "$cmd: the scene comes first: cslf $cmd SCENE.blend ..." ;;
esac
blend=$(scene_blend "$1"); shift
need_oiio
exec "$BLENDER" -b --factory-startup "$blend" --python-exit-code 1 --python "$CLI" -- "$cmd" "$@"
