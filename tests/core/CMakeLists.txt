add_executable(cslf_core_tests
  ray_box_test.cpp
  ray_coords_test.cpp
  interpolation_test.cpp
  reference_renderer_test.cpp
  metrics_test.cpp
  camera_test.cpp
  check_test.cpp
  colour_choice_test.cpp
  stereo_test.cpp
  thin_lens_test.cpp
  pixel_filter_test.cpp
  depth_correction_test.cpp
  display_lut_test.cpp
  display_transform_test.cpp
  edge_aware_test.cpp
  edge_aware_hard_cases_test.cpp
  view_filter_test.cpp
  environment_map_test.cpp
  sample_grid_test.cpp
)
target_link_libraries(cslf_core_tests PRIVATE cslf::cslf cslf_test_support GTest::gtest_main cslf_warnings)
target_compile_definitions(cslf_core_tests PRIVATE
                           CSLF_CORE_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
gtest_discover_tests(cslf_core_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
