# The benchmark's CI smoke: ./cslf bench --quick end to end (Blender, packer, EGL renderer).
add_test(NAME bench.quick_report_is_sane
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_quick_bench.py ${CMAKE_BINARY_DIR})
set_tests_properties(bench.quick_report_is_sane PROPERTIES LABELS bench RUN_SERIAL TRUE TIMEOUT 900)
