add_executable(cslf_gpu_tests gpu_vs_cpu_test.cpp gpu_display_transform_test.cpp)
target_link_libraries(cslf_gpu_tests PRIVATE cslf_gl cslf_test_support GTest::gtest_main cslf_warnings)
# GPU tests share the one GL device: run them one at a time.
gtest_discover_tests(cslf_gpu_tests PROPERTIES LABELS gpu RUN_SERIAL TRUE DISCOVERY_TIMEOUT 60)

add_executable(cslf_player_unit_tests navigation_test.cpp key_presses_test.cpp shader_sources_test.cpp)
target_link_libraries(cslf_player_unit_tests PRIVATE cslf_gl GTest::gtest_main cslf_warnings)
gtest_discover_tests(cslf_player_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_test(NAME player.window_smoke_under_xvfb
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/play_smoke_test.sh $<TARGET_FILE:cslf-play>)
set_tests_properties(player.window_smoke_under_xvfb PROPERTIES LABELS gpu RUN_SERIAL TRUE)

# The programs end to end (they start their own GL contexts: run one at a time).
add_executable(cslf_player_cli_tests play_start_view_test.cpp render_cli_test.cpp)
target_link_libraries(cslf_player_cli_tests PRIVATE cslf GTest::gtest_main cslf_warnings)
target_compile_definitions(cslf_player_cli_tests PRIVATE
  CSLF_PLAY_EXE="$<TARGET_FILE:cslf-play>" CSLF_RENDER_EXE="$<TARGET_FILE:cslf-render>")
add_dependencies(cslf_player_cli_tests cslf-play cslf-render)
gtest_discover_tests(cslf_player_cli_tests PROPERTIES LABELS gpu RUN_SERIAL TRUE DISCOVERY_TIMEOUT 60)

# Every shader variant through glslangValidator, no GL context needed.
add_executable(cslf_shader_variants_dump shader_variants_dump.cpp)
target_link_libraries(cslf_shader_variants_dump PRIVATE cslf_gl cslf_warnings)
add_test(NAME player.shader_variants_compile
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compile_shaders.sh $<TARGET_FILE:cslf_shader_variants_dump>)
set_tests_properties(player.shader_variants_compile PROPERTIES LABELS unit)
