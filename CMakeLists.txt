cmake_minimum_required(VERSION 3.25)
project(cslf VERSION 0.1.0 DESCRIPTION "Cube surface light field: capture, pack, play" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(CSLF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

# Every cslf target links this for its warnings; third-party headers come in as SYSTEM.
add_library(cslf_warnings INTERFACE)
target_compile_options(cslf_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror)
if(CSLF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Dependencies: Debian packages only (./cslf setup installs them).
macro(cslf_require_package name)
  find_package(${name} ${ARGN})
  if(NOT ${name}_FOUND)
    message(FATAL_ERROR "cslf needs ${name}; run ./cslf setup to install the Debian packages")
  endif()
endmacro()
cslf_require_package(glm CONFIG)
cslf_require_package(nlohmann_json CONFIG)
cslf_require_package(CLI11 CONFIG)
cslf_require_package(Threads)
find_package(PkgConfig REQUIRED)
# Debian's OpenImageIO CMake config names /usr/include/opencv4 even without OpenCV installed;
# its pkg-config file is clean.
pkg_check_modules(OpenImageIO REQUIRED IMPORTED_TARGET OpenImageIO)

enable_testing()
add_subdirectory(lib)
foreach(dir packer player bench tests)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
