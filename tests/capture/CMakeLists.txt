# Tests of the Blender capture (blender_capture/). Labels: `unit` (plain Python, no Blender)
# and `blender` (headless Blender 3.4+ with Cycles; each test well under a minute on 2 cores).
# The system Python is preferred: Debian's Blender runs on it, and the Blender tests read EXRs
# with its OpenImageIO module (python3-openimageio, python3-numpy).
find_program(CSLF_CAPTURE_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT CSLF_CAPTURE_PYTHON)
  find_program(CSLF_CAPTURE_PYTHON python3)
endif()
find_program(CSLF_BLENDER blender PATHS /usr/bin NO_DEFAULT_PATH)

set(_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(_env "PYTHONDONTWRITEBYTECODE=1")

if(CSLF_CAPTURE_PYTHON)
  add_test(NAME capture.unit.geometry_manifest
           COMMAND ${CSLF_CAPTURE_PYTHON} -m unittest -v test_geometry test_face_samples
                   test_manifest test_integrity test_depth
           WORKING_DIRECTORY ${_dir})
  add_test(NAME capture.unit.budget
           COMMAND ${CSLF_CAPTURE_PYTHON} -m unittest -v test_budget
           WORKING_DIRECTORY ${_dir})
  add_test(NAME capture.unit.ocio_identity
           COMMAND ${CSLF_CAPTURE_PYTHON} -m unittest -v test_ocio_identity test_baked_view_rule
           WORKING_DIRECTORY ${_dir})
  add_test(NAME capture.unit.tiled
           COMMAND ${CSLF_CAPTURE_PYTHON} -m unittest -v test_tiled
           WORKING_DIRECTORY ${_dir})
  # the capture's bpy-free modules import without Blender; CaptureSettings' and the limits'
  # checks
  add_test(NAME capture.unit.bpy_free
           COMMAND ${CSLF_CAPTURE_PYTHON} -m unittest -v test_bpy_free test_settings
           WORKING_DIRECTORY ${_dir})
  file(GLOB _python_sources CONFIGURE_DEPENDS
       ${CMAKE_SOURCE_DIR}/blender_capture/*.py ${CMAKE_SOURCE_DIR}/blender_capture/cslf_capture/*.py
       ${CMAKE_SOURCE_DIR}/examples/*.py)
  add_test(NAME capture.unit.compile
           COMMAND ${CSLF_CAPTURE_PYTHON} -c
                   "import sys; [compile(open(f).read(), f, 'exec') for f in sys.argv[1:]]"
                   ${_python_sources})
  set_tests_properties(capture.unit.geometry_manifest capture.unit.budget capture.unit.tiled
                       capture.unit.bpy_free capture.unit.ocio_identity capture.unit.compile
                       PROPERTIES
                       LABELS unit ENVIRONMENT "${_env}" TIMEOUT 300)
  # the Python geometry against the C++'s (golden file written by cslf_geometry_golden)
  add_test(NAME capture.unit.geometry_golden_write
           COMMAND cslf_geometry_golden ${CMAKE_CURRENT_BINARY_DIR}/geometry_golden.json)
  set_tests_properties(capture.unit.geometry_golden_write PROPERTIES
                       LABELS unit TIMEOUT 60 FIXTURES_SETUP capture_geometry_golden)
  add_test(NAME capture.unit.geometry_golden
           COMMAND ${CSLF_CAPTURE_PYTHON} -m unittest -v test_geometry_golden
           WORKING_DIRECTORY ${_dir})
  set_tests_properties(capture.unit.geometry_golden PROPERTIES
                       LABELS unit TIMEOUT 60 FIXTURES_REQUIRED capture_geometry_golden
                       ENVIRONMENT "${_env};CSLF_GEOMETRY_GOLDEN=${CMAKE_CURRENT_BINARY_DIR}/geometry_golden.json")
endif()

add_executable(cslf_geometry_golden geometry_golden.cpp)
target_link_libraries(cslf_geometry_golden PRIVATE cslf::cslf cslf_warnings)

# The Flamenco job type's tasks and command lines, compiled with node in a stand-in for the
# Manager (Flamenco itself cannot be installed here: the Go module proxy refuses it).
find_program(CSLF_NODE node)
if(CSLF_NODE)
  add_test(NAME capture.unit.flamenco_job
           COMMAND ${CSLF_NODE} ${_dir}/flamenco_dry_run.js
                   ${CMAKE_SOURCE_DIR}/blender_capture/flamenco/cslf_capture.js)
  set_tests_properties(capture.unit.flamenco_job PROPERTIES LABELS unit TIMEOUT 60
                       PASS_REGULAR_EXPRESSION "FLAMENCO DRY RUN OK")
endif()

# The Blender tests run once per Blender: Debian's (the blender package) and the official
# builds of the bpy module in the project's virtual environments (blender_capture/
# blender_engines.sh; `./cslf setup --blender 4.5 --blender 5.0` installs them). A Blender that
# is not installed when the tests run skips its tests, saying how to install it.
set(_bpy_home "${CMAKE_SOURCE_DIR}/.venv")
if(DEFINED ENV{CSLF_BPY_HOME})
  set(_bpy_home "$ENV{CSLF_BPY_HOME}")
endif()
set(_engines debian)
set(_engine_debian "${CSLF_BLENDER}")
# The module's interpreter runs this checkout's bpy_blender.py (not the one the virtual
# environment's own `blender` wrapper names: several checkouts may share it, CSLF_BPY_HOME).
foreach(version 4.5 5.0)
  list(APPEND _engines bpy-${version})
  set(_engine_bpy-${version} "${CMAKE_CURRENT_BINARY_DIR}/blender-bpy-${version}")
  file(WRITE "${_engine_bpy-${version}}"
       "#!/bin/sh\n"
       "[ -x '${_bpy_home}/bpy-${version}/bin/python' ] || exit 77  # not installed\n"
       "exec '${_bpy_home}/bpy-${version}/bin/python' '${CMAKE_SOURCE_DIR}/blender_capture/bpy_blender.py' \"$@\"\n")
  file(CHMOD "${_engine_bpy-${version}}" PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE
       GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
endforeach()
# MODULE.Group: the test file (one per concept) and its group; ctest names the test after the
# group (capture.debian.marker, ...).
set(_groups test_capture_views.Marker test_capture_views.NearEdge test_capture_views.TightBox
            test_reliability.Reliability test_capture_views.Pairs test_environment.Environment
            test_budget_capture.Budget test_truth.Truth test_examples.Examples
            test_builds.Builds test_driver.Driver test_addon.Addon test_addon.Extension
            test_addon.AddonGui test_tiled_capture.TiledCamera test_tiled_capture.CameraPath
            test_baked_view.BakedView)
if(CSLF_CAPTURE_PYTHON)
  foreach(engine ${_engines})
    set(_exe "${_engine_${engine}}")
    foreach(module_group ${_groups})
      string(REGEX REPLACE "^.*\\." "" group ${module_group})
      # the add-on's panel needs Blender's user interface, which the bpy module has not
      if(group STREQUAL "AddonGui" AND NOT engine STREQUAL "debian")
        continue()
      endif()
      string(TOLOWER ${group} _name)
      add_test(NAME capture.${engine}.${_name}
               COMMAND sh ${_dir}/run_blender_group.sh "${_exe}" ${CSLF_CAPTURE_PYTHON}
                       ${module_group}
               WORKING_DIRECTORY ${_dir})
      set_tests_properties(capture.${engine}.${_name} PROPERTIES
                           LABELS "blender;blender-${engine}" TIMEOUT 480 SKIP_RETURN_CODE 77
                           ENVIRONMENT "${_env};CSLF_PACK=$<TARGET_FILE:cslf-pack>;\
CSLF_RENDER=$<TARGET_FILE:cslf-render>;CSLF_BPY_HOME=${_bpy_home}")
    endforeach()
  endforeach()
endif()
