// The numbers the library and the shaders agree on (shaders/shared/interface.glsl, one
// definition for both): mode and kernel numbering, view-table markers, depth correction's
// constants and the texture units.
#pragma once

#include <cstdint>

namespace cslf {

using uint = std::uint32_t;  // GLSL's name, for the shared file
#include "shared/interface.glsl"

}  // namespace cslf
