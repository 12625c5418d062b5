// The C++ side of the common subset of C++ and GLSL that shaders/shared/ is written in
// (shaders/shared/README.md): GLSL's type and function names over glm, in double precision.
// A shared file is included inside a struct of namespace cslf::glsl, whose members it becomes.
#pragma once

#include <limits>

#include <glm/glm.hpp>

namespace cslf::glsl {

using namespace glm;  // dot, mix, clamp, floor, equal, any, isnan, ... as GLSL names them

using real = double;
using vec2 = glm::dvec2;
using vec3 = glm::dvec3;
using vec4 = glm::dvec4;
// The GLSL side's kBig is a large float: on the CPU infinity itself.
inline constexpr real kBig = std::numeric_limits<real>::infinity();

}  // namespace cslf::glsl
