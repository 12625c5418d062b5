# The GPU side: headless rendering through EGL (cslf-render) and the interactive player
# (cslf-play), both over one renderer and the shaders in shaders/.
pkg_check_modules(epoxy REQUIRED IMPORTED_TARGET epoxy)
find_package(glfw3 3.3 CONFIG REQUIRED)
pkg_check_modules(imgui REQUIRED IMPORTED_TARGET imgui)

# Every file of shaders/ is embedded; programs name theirs by #include (shader_sources.cpp).
file(GLOB shader_files CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/shaders/*.glsl ${PROJECT_SOURCE_DIR}/shaders/*.vert
  ${PROJECT_SOURCE_DIR}/shaders/*.frag ${PROJECT_SOURCE_DIR}/shaders/shared/*.glsl)
set(shader_cpp ${CMAKE_CURRENT_BINARY_DIR}/shader_files.cpp)
add_custom_command(
  OUTPUT ${shader_cpp}
  COMMAND ${CMAKE_COMMAND} "-DSOURCES=${shader_files}" -DBASE=${PROJECT_SOURCE_DIR}/shaders
          -DOUTPUT=${shader_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS ${shader_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  COMMENT "Embedding shaders"
  VERBATIM)

add_library(cslf_gl STATIC
  display_pass.cpp
  egl_context.cpp
  gl_program.cpp
  gpu_display_lut.cpp
  gpu_environment.cpp
  gpu_light_field.cpp
  light_field_renderer.cpp
  light_field_source.cpp
  navigation.cpp
  shader_sources.cpp
  ${shader_cpp})
target_include_directories(cslf_gl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cslf_gl PUBLIC cslf::cslf PkgConfig::epoxy PRIVATE cslf_warnings)

add_executable(cslf-render render_main.cpp video_writer.cpp)
target_link_libraries(cslf-render PRIVATE cslf_gl CLI11::CLI11 cslf_warnings)

add_executable(cslf-play play_main.cpp path_recorder.cpp stereo_draw.cpp pass_accumulator.cpp)
target_link_libraries(cslf-play PRIVATE cslf_gl glfw PkgConfig::imgui CLI11::CLI11 cslf_warnings)
