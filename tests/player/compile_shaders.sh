#!/usr/bin/env bash
# Every shader variant compiled by glslangValidator (Debian's glslang-tools), without a GL
# context: DUMP writes them (shader_variants_dump.cpp), each must compile, and a broken one
# must fail (a deliberately broken copy is checked to be refused, so the test can fail).
set -euo pipefail
dump=$1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
command -v glslangValidator >/dev/null || { echo "glslangValidator not found (apt-get install glslang-tools)"; exit 1; }
"$dump" "$out/shaders"
# one process for all of them (each is compiled on its own; no linking)
count=$(ls "$out"/shaders | wc -l)
if ! glslangValidator "$out"/shaders/* >"$out/log" 2>&1; then
  grep -B2 -A8 "ERROR" "$out/log" | head -80; echo "FAIL: some of the $count shaders do not compile"; exit 1
fi
printf '#version 450 core\nout vec4 c;\nvoid main() { c = undefinedThing; }\n' >"$out/broken.frag"
if glslangValidator "$out/broken.frag" >/dev/null 2>&1; then echo "FAIL: a broken shader compiled"; exit 1; fi
echo "$count shaders compiled"
