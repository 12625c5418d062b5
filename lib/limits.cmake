# Writes cslf/limits.h from lib/limits.json, the one definition of the limits that the C++ and
# the capture's Python share. The constants keep the names the C++ has always used.
function(cslf_generate_limits_header json_file out_dir)
  if(NOT CMAKE_SCRIPT_MODE_FILE)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${json_file}")
  endif()
  file(READ "${json_file}" json)
  string(JSON angular_max GET "${json}" angular max)
  string(JSON spatial_max GET "${json}" spatial max)
  string(JSON layers_max GET "${json}" layers max)
  string(JSON environment_min GET "${json}" environment_width min)
  string(JSON environment_max GET "${json}" environment_width max)
  configure_file("${CMAKE_CURRENT_FUNCTION_LIST_DIR}/limits.h.in"
                 "${out_dir}/cslf/limits.h" @ONLY)
endfunction()

# As a script (cmake -DJSON=... -DOUT_DIR=... -P limits.cmake): builds outside CMake's, such as
# the fuzzer's (tests/pack/run_fuzz.sh).
if(CMAKE_SCRIPT_MODE_FILE)
  cslf_generate_limits_header("${JSON}" "${OUT_DIR}")
endif()
