# libcslf: the light-field math, the sample grids, the file format and the CPU reference
# renderer. Every program links it; nothing here knows about windows or GL.
add_library(cslf
  src/analytic_hard_cases.cpp
  src/analytic_scene.cpp
  src/atlas_layout.cpp
  src/atomic_file.cpp
  src/baked_view.cpp
  src/baked_view_section.cpp
  src/block_codec.cpp
  src/capture_exr.cpp
  src/capture_manifest.cpp
  src/capture_views.cpp
  src/capture_writer.cpp
  src/colour_choice.cpp
  src/colour_encoding.cpp
  src/depth_codecs.cpp
  src/depth_correction.cpp
  src/display_lut.cpp
  src/display_transform.cpp
  src/edge_aware.cpp
  src/environment_map.cpp
  src/file_header.cpp
  src/file_io.cpp
  src/file_sections.cpp
  src/file_validation.cpp
  src/focus_pick.cpp
  src/header_extension.cpp
  src/utf8_field.cpp
  src/colour_origin.cpp
  src/camera.cpp
  src/image.cpp
  src/interpolation.cpp
  src/light_field.cpp
  src/light_field_decoder.cpp
  src/light_field_encoder.cpp
  src/memory_policy.cpp
  src/metrics.cpp
  src/ocio_config.cpp
  src/ocio_newer_config.cpp
  src/parallel.cpp
  src/pixel_filter.cpp
  src/progress_line.cpp
  src/reference_renderer.cpp
  src/sample_grid.cpp
  src/stereo.cpp
  src/texel_codecs.cpp
  src/thin_lens.cpp
  src/view_filter.cpp
  src/camera_path.cpp
)
add_library(cslf::cslf ALIAS cslf)
# libsquish (BC1 encoder) is private to the codec; stb_dxt is header-only. Debian's
# libsquish.pc names a nonexistent -I/include, so only its link libraries are used (squish.h
# is in /usr/include).
pkg_check_modules(libsquish REQUIRED libsquish)
# OpenColorIO (Blender's colour management) builds the view transforms; Debian ships no CMake
# config for it, only a pkg-config file.
pkg_check_modules(OpenColorIO REQUIRED IMPORTED_TARGET OpenColorIO)
# shaders/shared/ holds the math written once for the CPU and the GPU (its README).
target_include_directories(cslf PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/shaders)
# cslf/limits.h, generated from limits.json (the limits the capture's Python reads too)
include(${CMAKE_CURRENT_SOURCE_DIR}/limits.cmake)
cslf_generate_limits_header(${CMAKE_CURRENT_SOURCE_DIR}/limits.json ${CMAKE_CURRENT_BINARY_DIR}/include)
target_include_directories(cslf PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(cslf
  PUBLIC glm::glm nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::OpenImageIO PkgConfig::OpenColorIO ${libsquish_LINK_LIBRARIES}
          Threads::Threads cslf_warnings)
# Where the checkout's official Blender builds (.venv/bpy-X.Y) keep their colour configs.
set_source_files_properties(src/ocio_config.cpp PROPERTIES
                            COMPILE_DEFINITIONS "CSLF_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
