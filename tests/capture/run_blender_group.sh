#!/bin/sh
# run_blender_group.sh BLENDER PYTHON MODULE.GROUP: one group of the Blender tests with
# $BLENDER; exits 77 (ctest: skipped) when that Blender is not installed.
blender=$1 python=$2 group=$3
if [ -z "$blender" ] || [ ! -x "$blender" ] || ! "$blender" --version >/dev/null 2>&1; then
  echo "skipped: Blender '${blender:-(none found)}' is not installed (Debian's: apt-get install" \
       "blender; an official build X.Y: ./cslf setup --blender X.Y)"
  exit 77
fi
BLENDER=$blender exec "$python" -m unittest -v "$group"
