// The CPU reference renderer: the paper's Algorithm 1 in double precision, any mode.
#pragma once

#include <glm/glm.hpp>

#include "cslf/camera.h"
#include "cslf/image.h"
#include "cslf/interpolation.h"
#include "cslf/light_field.h"

namespace cslf {

struct Rendering {
    Image image;             // rgb composited over the background; alpha = coverage
    bool eyeInside = false;  // the eye is inside the box: image is all background
};

Rendering renderReference(const LightField& lf, const Camera& camera, Interp mode,
                          glm::vec3 background);

}  // namespace cslf
