# Tests of the Blender capture (blender_capture/). Labels: `unit` (plain Python, no Blender)
# and `blender` (headless Blender 3.4+ with Cycles; each test well under a minute on 2 cores).
# The system Python is preferred: Debian's Blender runs on it, and the Blender tests read EXRs
# with its OpenImageIO module (python3-openimageio, python3-numpy).
find_program(CSLF_CAPTURE_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT CSLF_CAPTURE_PYTHON)
  find_program(CSLF_CAPTURE_PYTHON python3)
endif()
find_program(CSLF_BLENDER blender)

set(_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(_env "PYTHONDONTWRITEBYTECODE=1")

if(CSLF_CAPTURE_PYTHON)
  add_test(NAME capture.unit.geometry_manifest
           COMMAND ${CSLF_CAPTURE_PYTHON} -m unittest -v test_geometry
           WORKING_DIRECTORY ${_dir})
  add_test(NAME capture.unit.budget
           COMMAND ${CSLF_CAPTURE_PYTHON} -m unittest -v test_budget
           WORKING_DIRECTORY ${_dir})
  add_test(NAME capture.unit.compile
           COMMAND ${CSLF_CAPTURE_PYTHON} -c
                   "import sys; [compile(open(f).read(), f, 'exec') for f in sys.argv[1:]]"
                   ${CMAKE_SOURCE_DIR}/blender_capture/capture_cli.py
                   ${CMAKE_SOURCE_DIR}/blender_capture/cslf_capture/__init__.py
                   ${CMAKE_SOURCE_DIR}/blender_capture/cslf_capture/geometry.py
                   ${CMAKE_SOURCE_DIR}/blender_capture/cslf_capture/manifest.py
                   ${CMAKE_SOURCE_DIR}/blender_capture/cslf_capture/budget.py
                   ${CMAKE_SOURCE_DIR}/blender_capture/cslf_capture/blender_scene.py
                   ${CMAKE_SOURCE_DIR}/blender_capture/cslf_capture/render.py
                   ${CMAKE_SOURCE_DIR}/blender_capture/cslf_capture/addon.py
                   ${CMAKE_SOURCE_DIR}/examples/cornell_box.py
                   ${CMAKE_SOURCE_DIR}/examples/glossy_scene.py
                   ${CMAKE_SOURCE_DIR}/examples/open_scene.py)
  set_tests_properties(capture.unit.geometry_manifest capture.unit.budget capture.unit.compile
                       PROPERTIES
                       LABELS unit ENVIRONMENT "${_env}" TIMEOUT 60)
endif()

if(CSLF_CAPTURE_PYTHON AND CSLF_BLENDER)
  foreach(group Marker NearEdge TightBox Reliability Pairs Environment Budget Truth Examples Driver
                Addon AddonGui)
    string(TOLOWER ${group} _name)
    add_test(NAME capture.blender.${_name}
             COMMAND ${CSLF_CAPTURE_PYTHON} -m unittest -v test_blender.${group}
             WORKING_DIRECTORY ${_dir})
    set_tests_properties(capture.blender.${_name} PROPERTIES
                         LABELS blender TIMEOUT 180
                         ENVIRONMENT "${_env};BLENDER=${CSLF_BLENDER};CSLF_PACK=$<TARGET_FILE:cslf-pack>")
  endforeach()
else()
  message(STATUS "cslf capture: Blender or python3 not found, the `blender` capture tests are off")
endif()
