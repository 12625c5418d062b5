# What tests share: image comparison with stated tolerances (artifacts written on failure).
add_library(cslf_test_support STATIC image_compare.cpp)
target_include_directories(cslf_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cslf_test_support PUBLIC cslf::cslf GTest::gtest PRIVATE cslf_warnings)
target_compile_definitions(cslf_test_support PRIVATE
  CSLF_TEST_ARTIFACTS_DIR="${CMAKE_BINARY_DIR}/test_artifacts")

add_executable(cslf_test_support_tests image_compare_test.cpp)
target_link_libraries(cslf_test_support_tests PRIVATE cslf_test_support GTest::gtest_main
                                                      cslf_warnings)
gtest_discover_tests(cslf_test_support_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
