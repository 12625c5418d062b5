# libcslf: the light-field math, the sample grids, the file format and the CPU reference
# renderer. Every program links it; nothing here knows about windows or GL.
add_library(cslf
  src/analytic_scene.cpp
  src/atomic_file.cpp
  src/camera.cpp
  src/image.cpp
  src/interpolation.cpp
  src/light_field.cpp
  src/metrics.cpp
  src/parallel.cpp
  src/reference_renderer.cpp
)
add_library(cslf::cslf ALIAS cslf)
target_include_directories(cslf PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cslf
  PUBLIC glm::glm nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::OpenImageIO Threads::Threads cslf_warnings)
