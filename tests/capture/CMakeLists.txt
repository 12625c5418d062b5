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
           COMMAND ${CSLF_CAPTURE_PYTHON} -m unittest -v test_geometry
           WORKING_DIRECTORY ${_dir})
  add_test(NAME capture.unit.budget
           COMMAND ${CSLF_CAPTURE_PYTHON} -m unittest -v test_budget
           WORKING_DIRECTORY ${_dir})
  add_test(NAME capture.unit.ocio_identity
           COMMAND ${CSLF_CAPTURE_PYTHON} -m unittest -v test_ocio_identity
           WORKING_DIRECTORY ${_dir})
  add_test(NAME capture.unit.tiled
           COMMAND ${CSLF_CAPTURE_PYTHON} -m unittest -v test_tiled
           WORKING_DIRECTORY ${_dir})
  add_test(NAME capture.unit.compile
           COMMAND ${CSLF_CAPTURE_PYTHON} -c
                   "import sys; [compile(open(f).read(), f, 'exec') for f in sys.argv[1:]]"
                   ${CMAKE_SOURCE_DIR}/blender_capture/capture_cli.py
                   ${CMAKE_SOURCE_DIR}/blender_capture/cslf_capture/__init__.py
                   ${CMAKE_SOURCE_DIR}/blender_capture/cslf_capture/geometry.py
                   ${CMAKE_SOURCE_DIR}/blender_capture/cslf_capture/manifest.py
                   ${CMAKE_SOURCE_DIR}/blender_capture/cslf_capture/ocio_identity.py
                   ${CMAKE_SOURCE_DIR}/blender_capture/cslf_capture/budget.py
                   ${CMAKE_SOURCE_DIR}/blender_capture/cslf_capture/blender_scene.py
                   ${CMAKE_SOURCE_DIR}/blender_capture/cslf_capture/render.py
                   ${CMAKE_SOURCE_DIR}/blender_capture/cslf_capture/tiled_camera.py
                   ${CMAKE_SOURCE_DIR}/blender_capture/cslf_capture/blender_exr.py
                   ${CMAKE_SOURCE_DIR}/blender_capture/cslf_capture/addon.py
                   ${CMAKE_SOURCE_DIR}/blender_capture/cslf_capture/programs.py
                   ${CMAKE_SOURCE_DIR}/blender_capture/bpy_blender.py
                   ${CMAKE_SOURCE_DIR}/examples/blender_compat.py
                   ${CMAKE_SOURCE_DIR}/examples/cornell_box.py
                   ${CMAKE_SOURCE_DIR}/examples/glossy_scene.py
                   ${CMAKE_SOURCE_DIR}/examples/open_scene.py)
  set_tests_properties(capture.unit.geometry_manifest capture.unit.budget capture.unit.tiled
                       capture.unit.ocio_identity
                       capture.unit.compile
                       PROPERTIES
                       LABELS unit ENVIRONMENT "${_env}" TIMEOUT 60)
endif()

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
foreach(version 4.5 5.0)
  list(APPEND _engines bpy-${version})
  set(_engine_bpy-${version} "${_bpy_home}/bpy-${version}/bin/blender")
endforeach()
set(_groups Marker NearEdge TightBox Reliability Pairs Environment Budget Truth Examples Builds
            Driver Addon Extension AddonGui TiledCamera CameraPath)
if(CSLF_CAPTURE_PYTHON)
  foreach(engine ${_engines})
    set(_exe "${_engine_${engine}}")
    foreach(group ${_groups})
      # the add-on's panel needs Blender's user interface, which the bpy module has not
      if(group STREQUAL "AddonGui" AND NOT engine STREQUAL "debian")
        continue()
      endif()
      string(TOLOWER ${group} _name)
      add_test(NAME capture.${engine}.${_name}
               COMMAND sh ${_dir}/run_blender_group.sh "${_exe}" ${CSLF_CAPTURE_PYTHON}
                       test_blender.${group}
               WORKING_DIRECTORY ${_dir})
      set_tests_properties(capture.${engine}.${_name} PROPERTIES
                           LABELS "blender;blender-${engine}" TIMEOUT 480 SKIP_RETURN_CODE 77
                           ENVIRONMENT "${_env};CSLF_PACK=$<TARGET_FILE:cslf-pack>;\
CSLF_RENDER=$<TARGET_FILE:cslf-render>")
    endforeach()
  endforeach()
endif()
