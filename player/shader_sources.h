// The GLSL sources of shaders/, embedded into the binary at build time (embed_shaders.cmake),
// assembled into complete programs.
#pragma once

#include <string>

namespace cslf {

std::string lightFieldVertexSource();
// The fragment shader specialised for an interpolation mode (0..9, Interp's order), a layout,
// and whether views go through the view table (sparse) or slot g is view g (dense).
std::string lightFieldFragmentSource(int mode, bool volumeLayout, bool sparse);

}  // namespace cslf
