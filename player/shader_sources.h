// The GLSL sources of shaders/, embedded into the binary at build time (embed_shaders.cmake),
// assembled into complete programs.
#pragma once

#include <string>

namespace cslf {

std::string lightFieldVertexSource();
// The fragment shader specialised for an interpolation mode (0..9, Interp's order) and layout.
std::string lightFieldFragmentSource(int mode, bool volumeLayout);

}  // namespace cslf
