// The GLSL sources of shaders/, embedded into the binary at build time (embed_shaders.cmake),
// assembled into complete programs.
#pragma once

#include <string>

namespace cslf {

std::string lightFieldVertexSource();
std::string lightFieldFragmentSource();

}  // namespace cslf
