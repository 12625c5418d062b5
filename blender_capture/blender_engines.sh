# Which Blender runs the capture: sourced by ./cslf and blender_capture/cslf_blender.sh.
#
# A Blender SPEC is one of
#   4.5, 5.0, ...   an official build from the Python package index (the `bpy` module), kept
#                   in a project virtual environment, $CSLF_BPY_HOME/X.Y (default .venv/bpy-X.Y
#                   in the checkout), with a `blender` wrapper (bpy_blender.py) in its bin/
#   debian          Debian's blender package (/usr/bin/blender, 3.4 on Debian 12)
#   PATH            any Blender executable (an artist's own build)
#   default         $CSLF_BLENDER if set, else the newest official LTS (4.5) where it is or
#                   can be installed, else Debian's (docs/capture.md, "Which Blender")
#
# Each official build runs on one Python version: 4.5 LTS and 5.0 on Python 3.11, Debian 12's.
# OpenImageIO's wheel is pinned to what bpy's numpy (1.x) takes.

BLENDER_ENGINES_DIR=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
CSLF_CHECKOUT=$(dirname "$BLENDER_ENGINES_DIR")
CSLF_BPY_HOME=${CSLF_BPY_HOME:-$CSLF_CHECKOUT/.venv}
DEFAULT_OFFICIAL_BLENDER=4.5
BPY_PYTHON=/usr/bin/python3

bpy_dir() { echo "$CSLF_BPY_HOME/bpy-$1"; }

is_official_version() { [[ "$1" =~ ^[0-9]+\.[0-9]+$ ]]; }

# A build whose OpenColorIO config is newer than the players' OpenColorIO (2.1, Debian's) has
# its view transform baked at capture (cslf_capture/baked_view.py, PLAYER_OCIO), which needs
# OpenColorIO's Python binding: the bpy module bundles the library but not the binding, so the
# `opencolorio` wheel of the build's own library version (bpy/lib/libOpenColorIO.so.X.Y) goes
# into its environment. Returns 1 when it should be there and cannot be installed.
install_ocio_binding() {
  local dir=$1 config profile lib
  config=$(ls "$dir"/lib/python3*/site-packages/bpy/*/datafiles/colormanagement/config.ocio \
           2>/dev/null | head -n 1)
  [ -n "$config" ] || return 0
  profile=$(sed -n 's/^ocio_profile_version:[ \t]*\([0-9.]*\).*/\1/p' "$config" | head -n 1)
  awk -v p="${profile:-0}" 'BEGIN { split(p, v, "."); exit !(v[1] > 2 || (v[1] == 2 && v[2] > 1)) }' \
    || return 0
  "$dir/bin/python" -c "import PyOpenColorIO" 2>/dev/null && return 0
  lib=$(ls "$dir"/lib/python3*/site-packages/bpy/lib/libOpenColorIO.so.* 2>/dev/null | head -n 1)
  lib=${lib##*.so.}
  echo "cslf setup: installing OpenColorIO's Python binding (opencolorio==${lib:-2.4}.*) into $dir" >&2
  "$dir/bin/pip" install -q --disable-pip-version-check "opencolorio==${lib:-2.4}.*" >&2
}

# Installs Blender X.Y from the package index into its virtual environment. The wrapper is
# written last, so an interrupted install is redone from scratch.
install_bpy() {
  local version=$1 dir; dir=$(bpy_dir "$1")
  [ -x "$dir/bin/blender" ] && { install_ocio_binding "$dir"; return; }
  command -v "$BPY_PYTHON" >/dev/null || { echo "cslf: Blender $version needs $BPY_PYTHON" >&2; return 1; }
  echo "cslf setup: installing Blender $version (the official bpy module, about 1 GB) into $dir" >&2
  rm -rf "$dir"
  if ! "$BPY_PYTHON" -m venv "$dir" || ! "$dir/bin/pip" install -q --disable-pip-version-check \
      "bpy==$version.*" "numpy<2" "OpenImageIO<3.1" >&2; then
    rm -rf "$dir"
    echo "cslf: could not install bpy $version from the Python package index" >&2
    return 1
  fi
  install_ocio_binding "$dir" || { rm -rf "$dir"; echo "cslf: could not install opencolorio" >&2; return 1; }
  # the wrapper that makes the module answer Blender's command line
  printf '#!/bin/sh\nexec "%s/bin/python" "%s/bpy_blender.py" "$@"\n' "$dir" "$BLENDER_ENGINES_DIR" \
    >"$dir/bin/blender.tmp"
  chmod +x "$dir/bin/blender.tmp"
  mv "$dir/bin/blender.tmp" "$dir/bin/blender"
}

# Prints the Blender executable for SPEC, installing an official build when it is missing.
resolve_blender() {
  local spec=${1:-default}
  if [ "$spec" = default ]; then
    if [ -n "${CSLF_BLENDER:-}" ]; then spec=$CSLF_BLENDER
    elif install_bpy "$DEFAULT_OFFICIAL_BLENDER"; then spec=$DEFAULT_OFFICIAL_BLENDER
    else
      echo "cslf: using Debian's Blender instead of the official $DEFAULT_OFFICIAL_BLENDER" >&2
      spec=debian
    fi
  fi
  if [ "$spec" = debian ]; then
    [ -x /usr/bin/blender ] || { echo "cslf: Debian's blender package is not installed" >&2; return 1; }
    echo /usr/bin/blender
  elif is_official_version "$spec"; then
    install_bpy "$spec" || return 1
    echo "$(bpy_dir "$spec")/bin/blender"
  elif [ -x "$spec" ] && [ ! -d "$spec" ]; then
    echo "$spec"
  elif command -v "$spec" >/dev/null && [[ "$spec" != */* ]]; then
    command -v "$spec"
  else
    echo "cslf: --blender '$spec' is neither a version (4.5, 5.0), 'debian', nor a Blender" \
         "executable" >&2
    return 1
  fi
}
