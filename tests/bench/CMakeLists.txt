# The benchmark's CI smoke: ./cslf bench --quick end to end (Blender, packer, EGL renderer).
add_test(NAME bench.quick_report_is_sane
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_quick_bench.py ${CMAKE_BINARY_DIR})
set_tests_properties(bench.quick_report_is_sane PROPERTIES LABELS bench RUN_SERIAL TRUE TIMEOUT 900)

# cslf-compare end to end on hand-made images (label unit: no GPU, no Blender).
add_executable(cslf_compare_tests compare_cli_test.cpp)
target_link_libraries(cslf_compare_tests PRIVATE cslf::cslf PkgConfig::OpenImageIO GTest::gtest_main cslf_warnings)
target_compile_definitions(cslf_compare_tests PRIVATE CSLF_COMPARE_EXE="$<TARGET_FILE:cslf-compare>")
add_dependencies(cslf_compare_tests cslf-compare)
gtest_discover_tests(cslf_compare_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The error budget's plain-Python parts: the bound's cameras, the report (label unit).
find_program(CSLF_BENCH_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME bench.unit.error_budget
         COMMAND ${CSLF_BENCH_PYTHON} -m unittest -v test_error_budget
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(bench.unit.error_budget PROPERTIES LABELS unit ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
