#!/usr/bin/env bash
# Builds the .cslf reader fuzzer with clang (libFuzzer + ASan + UBSan) and runs it for a
# bounded time. The main build never uses clang; this script compiles only what the reader
# needs (the .cslf format's files, LIGHT_FIELD_FILE below, with block_codec.cpp, atomic_file.cpp,
# light_field.cpp and the depth_correction.cpp and edge_aware.cpp it calls, interpolation.cpp,
# parallel.cpp, sample_grid.cpp, header_extension.cpp, camera.cpp, colour_encoding.cpp,
# utf8_field.cpp and colour_origin.cpp) and links libsquish (the seed writer encodes BC1).
#   tests/pack/run_fuzz.sh [SECONDS (default 60)] [BUILD_DIR (default build-fuzz)]
# Seeds: small valid files of each codec with and without depth, an environment map and
# per-face sample grids, with stored, empty and missing views (fuzz_seeds.cpp), and the version-1 fixtures (tests/pack/fixtures). The fuzz
# build defines FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION, which turns the CRC checks off so
# mutations get past them to the size checks and decoders; with MODE=crc the checks stay on.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
SECONDS_TO_RUN=${1:-60}
OUT=${2:-$ROOT/build-fuzz}
command -v clang++ >/dev/null || { echo "run_fuzz.sh: clang++ not found (apt-get install clang)" >&2; exit 2; }
mkdir -p "$OUT/corpus" "$OUT/seeds" "$OUT/crashes"
# the library's headers, the generated cslf/limits.h and the math shared with the shaders
cmake -DJSON="$ROOT/lib/limits.json" -DOUT_DIR="$OUT/include" -P "$ROOT/lib/limits.cmake"
INCLUDES=(-I"$ROOT/lib/include" -I"$OUT/include" -I"$ROOT/shaders")
FLAGS=(-std=c++20 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
       "${INCLUDES[@]}")
[ "${MODE:-nocrc}" = crc ] || FLAGS+=(-DFUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
LIGHT_FIELD_FILE=("$ROOT"/lib/src/{atlas_layout,depth_codecs,file_header,file_io,file_sections}.cpp
                  "$ROOT"/lib/src/{file_validation,light_field_decoder,light_field_encoder}.cpp
                  "$ROOT"/lib/src/{memory_policy,texel_codecs}.cpp)
SRC=("$ROOT/lib/src/block_codec.cpp" "${LIGHT_FIELD_FILE[@]}"
     "$ROOT/lib/src/atomic_file.cpp" "$ROOT/lib/src/light_field.cpp"
     "$ROOT/lib/src/depth_correction.cpp" "$ROOT/lib/src/edge_aware.cpp" "$ROOT/lib/src/interpolation.cpp"
     "$ROOT/lib/src/parallel.cpp" "$ROOT/lib/src/sample_grid.cpp"
     "$ROOT/lib/src/header_extension.cpp" "$ROOT/lib/src/camera.cpp" "$ROOT/lib/src/colour_encoding.cpp"
     "$ROOT/lib/src/utf8_field.cpp" "$ROOT/lib/src/colour_origin.cpp"
     "$ROOT/lib/src/baked_view.cpp" "$ROOT/lib/src/baked_view_section.cpp")
clang++ "${FLAGS[@]}" "${SRC[@]}" "$ROOT/tests/pack/fuzz_reader.cpp" -lsquish -pthread -o "$OUT/fuzz_reader"
# Seed writer: same sources without the fuzzer main.
clang++ -std=c++20 -O1 "${INCLUDES[@]}" "${SRC[@]}" "$ROOT/tests/pack/fuzz_seeds.cpp" \
    -lsquish -pthread -o "$OUT/fuzz_seeds"
"$OUT/fuzz_seeds" "$OUT/seeds"
cp "$ROOT"/tests/pack/fixtures/*.cslf "$OUT/seeds/"
cd "$OUT"
set +e
./fuzz_reader -max_total_time="$SECONDS_TO_RUN" -max_len=65536 -rss_limit_mb=2048 \
    -artifact_prefix="$OUT/crashes/" -print_final_stats=1 corpus seeds 2>&1 | tee fuzz.log | \
    grep -E "^#[0-9]+ +(DONE|INITED)|stat::|ERROR|SUMMARY|crash-|leak-|timeout-|oom-"
rc=${PIPESTATUS[0]}
set -e
echo "run_fuzz.sh: exit $rc; crashes: $(ls "$OUT/crashes" | wc -l) (in $OUT/crashes); log $OUT/fuzz.log"
exit $rc
