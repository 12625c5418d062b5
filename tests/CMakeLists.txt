# One folder of tests per component; each registers its own tests with labels:
# `unit` (fast, no GPU or Blender: also run under sanitizers), `gpu` (EGL/llvmpipe), `blender`.
find_package(GTest CONFIG REQUIRED)
include(GoogleTest)
foreach(dir support core pack player capture bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# The C++ sources as .clang-format formats them; skipped where clang-format is not installed.
add_test(NAME unit.format_check COMMAND ${PROJECT_SOURCE_DIR}/cslf format --check)
set_tests_properties(unit.format_check PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
