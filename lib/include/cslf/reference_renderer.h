// The CPU reference renderer: the paper's Algorithm 1 in double precision, any mode.
#pragma once

#include <glm/glm.hpp>

#include "cslf/camera.h"
#include "cslf/environment_map.h"
#include "cslf/image.h"
#include "cslf/interpolation.h"
#include "cslf/light_field.h"

namespace cslf {

// Alpha of a pixel whose ray the light field cannot answer (its view was not captured); the
// pixel's rgb is the background (docs/conventions.md).
inline constexpr float kUncoveredAlpha = -1.0f;
// Tests for it below -0.5, not below 0: BCI's negative lobes can take a covered pixel's alpha
// a little below 0 next to empty space.
constexpr bool isUncovered(const glm::vec4& pixel) { return pixel.a < -0.5f; }

struct Rendering {
    Image image;              // rgb composited over the background; alpha = coverage, or -1
                              // where the ray is uncovered (docs/conventions.md)
    bool eyeInside = false;   // the eye is inside the box: image is all background
    int uncoveredPixels = 0;  // rays whose nearest angular sample's view is Missing
};

// Every pixel over the world's radiance along its ray (a colour or the environment map).
Rendering renderReference(const LightField& lf, const Camera& camera, Interp mode,
                          const Background& world);

}  // namespace cslf
