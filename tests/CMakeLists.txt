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

# The Python's style (.flake8: pyflakes and pycodestyle, 100 columns) over the capture, its
# tests, the bench and the examples.
find_program(CSLF_FLAKE8 flake8)
if(CSLF_FLAKE8)
  add_test(NAME unit.python_lint
           COMMAND ${CSLF_FLAKE8} --config ${CMAKE_SOURCE_DIR}/.flake8
                   blender_capture tests/capture bench examples
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
else()
  add_test(NAME unit.python_lint
           COMMAND sh -c "echo 'skipped: flake8 is not installed (apt-get install flake8)'; exit 77")
endif()
set_tests_properties(unit.python_lint PROPERTIES LABELS unit TIMEOUT 120 SKIP_RETURN_CODE 77)
