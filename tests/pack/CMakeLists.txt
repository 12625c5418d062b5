# Packer and .cslf format tests (label unit): codecs, the file format and its reader's
# rejections, the capture reader's rejections, and cslf-pack end to end (synthetic capture
# directories written from analytic light fields, so no Blender is needed).
add_executable(cslf_pack_tests
  baked_view_format_test.cpp
  codec_test.cpp
  colour_format_test.cpp
  format_corrupt_test.cpp
  format_layout_test.cpp
  format_round_trip_test.cpp
  format_versions_test.cpp
  capture_reader_test.cpp
  cli_test.cpp
  focus_pick_test.cpp
  view_table_test.cpp
)
# OpenImageIO: to write the odd EXRs (a cropped data window) that the capture reader refuses.
target_link_libraries(cslf_pack_tests PRIVATE cslf::cslf PkgConfig::OpenImageIO GTest::gtest_main cslf_warnings)
target_compile_definitions(cslf_pack_tests PRIVATE CSLF_PACK_EXE="$<TARGET_FILE:cslf-pack>"
                                                   CSLF_FIXTURES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
add_dependencies(cslf_pack_tests cslf-pack)
gtest_discover_tests(cslf_pack_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Measurements for the report and docs/format.md (not a test): PSNR, sizes and speed per codec.
add_executable(cslf_pack_bench bench.cpp)
target_link_libraries(cslf_pack_bench PRIVATE cslf::cslf cslf_warnings)

# The libFuzzer target needs clang: tests/pack/run_fuzz.sh builds and runs it outside CMake.
