// Click to focus: how far along a camera's view axis the surface is that a pixel shows,
// read from the light field's own depth: the view of the ray's nearest sample point (as NNI
// picks it), at the ray's exit coordinates, gives the distance from that sample point to the
// surface. The player focuses its thin lens there.
#pragma once

#include <optional>

#include "cslf/camera.h"
#include "cslf/light_field_file.h"

namespace cslf {

// None where the file has no depth, the ray misses the box or the eye is inside it, or the
// view sees nothing there. (x, y): the pixel, row 0 on top, as Camera::rayDirection takes it.
std::optional<double> focusDistanceAt(const LightFieldFile& file, const Camera& camera, double x,
                                      double y);

}  // namespace cslf
