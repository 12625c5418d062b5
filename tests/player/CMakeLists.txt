add_executable(cslf_gpu_tests gpu_vs_cpu_test.cpp)
target_link_libraries(cslf_gpu_tests PRIVATE cslf_gl GTest::gtest_main cslf_warnings)
# GPU tests share the one GL device: run them one at a time.
gtest_discover_tests(cslf_gpu_tests PROPERTIES LABELS gpu RUN_SERIAL TRUE DISCOVERY_TIMEOUT 60)
