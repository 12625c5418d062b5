// Both eyes of a stereo pair into the bound framebuffer, as the layout places them: side by
// side (each eye half the width), over-under (left eye on top, each half the height), or
// anaglyph (the left eye into red, the right into green and blue, both full size).
#pragma once

#include <functional>

#include "cslf/stereo.h"
#include "light_field_renderer.h"

namespace cslf {

// `frame` is the whole framebuffer's camera; each eye gets its own viewport's size and
// aspect with frame's vertical field of view, then `pass` (when given: a pass of depth of
// field or antialiasing, pixel_filter.h, made of each eye as cslf-render makes it). Returns
// false when either eye is inside the box.
bool drawStereo(LightFieldRenderer& renderer, const GpuLightField& lf, const Camera& frame,
                Interp mode, const GpuBackground& world, const StereoSettings& settings,
                const std::function<Camera(const Camera&)>& pass = {});

}  // namespace cslf
