#!/usr/bin/env bash
# Runs the Blender side of `./cslf capture` and `./cslf truth` (called by the cslf driver).
#
#   cslf_blender.sh capture SCENE.(blend|py) -o DIR [capture options]   (see capture_cli.py)
#   cslf_blender.sh capture --merge DIR1 DIR2 ... -o DIR [--move]
#   cslf_blender.sh truth   SCENE.(blend|py) --views VIEWS.json -o DIR [--samples S]
#
# --blender SPEC (anywhere among the options) chooses the Blender: a version of the official
# builds (4.5, 5.0), 'debian', or an executable (blender_engines.sh); $BLENDER, when set, is
# the executable to use without --blender.
#
# A SCENE ending in .py is an example builder (examples/*.py): it is built once per Blender
# version into $CSLF_SCENE_CACHE (default ~/.cache/cslf/scenes) under a name holding its sha256.
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
CLI=$HERE/capture_cli.py
die() { echo "cslf: $*" >&2; exit 1; }
# shellcheck source=blender_engines.sh
. "$HERE/blender_engines.sh"

# --blender SPEC is taken out of the arguments; the rest go to capture_cli.py
spec=default
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --blender) [ $# -ge 2 ] || die "--blender needs a version (4.5, 5.0), 'debian' or a path"
               spec=$2; shift 2 ;;
    --blender=*) spec=${1#--blender=}; shift ;;
    *) args+=("$1"); shift ;;
  esac
done
set -- "${args[@]+"${args[@]}"}"
blender_path() {  # the executable, resolved (and installed) only when a Blender is needed
  if [ "$spec" = default ] && [ -n "${BLENDER:-}" ]; then echo "$BLENDER"
  else resolve_blender "$spec" || exit 1
  fi
}

# The system python3 (the one Blender's Debian build uses) for the merge step.
PY3=python3
[ -x /usr/bin/python3 ] && PY3=/usr/bin/python3

# The capture reads and writes EXRs with OpenImageIO in Blender's own Python: Debian's Blender
# runs on the system Python (python3-openimageio), the official builds bundle the module, the
# bpy module's environment gets the OpenImageIO wheel.
need_oiio() {
  "$BLENDER" -b --factory-startup --python-exit-code 1 \
    --python-expr "import OpenImageIO, numpy" >/dev/null 2>&1 && return 0
  if [ "$BLENDER" = /usr/bin/blender ] && [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null; then
    echo "cslf setup: installing python3-openimageio python3-numpy"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      python3-openimageio python3-numpy >/dev/null
    return 0
  fi
  local py
  py=$("$BLENDER" -b --factory-startup --python-expr "import sys; print('PY=' + sys.executable)" \
       2>/dev/null | sed -n 's/^PY=//p' | head -n 1)
  die "the Python of $BLENDER (${py:-unknown}) lacks the OpenImageIO or numpy module: install them into that Python"
}

scene_blend() {  # prints the .blend to use for $1
  local s=$1
  [ -f "$s" ] || die "no scene file '$s'"
  case "$s" in
    *.blend) echo "$s" ;;
    *.py)
      local cache=${CSLF_SCENE_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/cslf/scenes}
      # the builder and the compatibility helpers its folder may hold
      local hash; hash=$(cat "$s" "$(dirname "$s")"/blender_compat.py 2>/dev/null | sha256sum | cut -c1-16)
      # one .blend per Blender version: an older Blender may not open a newer one's file
      local version; version=$("$BLENDER" --version 2>/dev/null | head -n 1 | sed 's/^Blender //; s/[^A-Za-z0-9.]\+/_/g')
      local out; out=$cache/$(basename "$s" .py)-$hash-${version:-unknown}.blend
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
BLENDER=$(blender_path)
# the scene and Blender as given, for the repair command the manifest records ("command")
CSLF_SCENE=$(realpath -- "$1" 2>/dev/null || echo "$1"); export CSLF_SCENE
if [ "$spec" != default ]; then export CSLF_BLENDER_SPEC=$spec; else unset CSLF_BLENDER_SPEC; fi
blend=$(scene_blend "$1"); shift
need_oiio
exec "$BLENDER" -b --factory-startup "$blend" --python-exit-code 1 --python "$CLI" -- "$cmd" "$@"
