// A view transform baked into one 3D table, so that the GPU applies it with a single
// hardware-filtered (trilinear) fetch per pixel inside the light-field shader instead of
// OpenColorIO's own GLSL in a separate full-screen pass. The table's lattice lies on a log2
// shaper (below); its values come from OpenColorIO's CPU processor, which stays the exact
// reference (DisplayTransform::apply). Exposure is not baked in: the shader scales by 2^exposure
// first, so the slider needs no new table; view, look, display and gamma do.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "cslf/display_transform.h"

namespace cslf {

struct DisplayLut {
    int edge = 0;  // lattice points along each axis
    // The shaper: a channel v >= 0 is at t = (log2(v + 2^low) - low) / (high - low) of the
    // axis, clamped to [0, 1]: 0 is the first lattice point exactly, and below 2^low the steps
    // become even (black and the darks stay exact), above it each is the same ratio.
    float lowStops = 0.0f, highStops = 0.0f;
    std::vector<glm::vec3> values;  // edge^3 display-referred RGB, red fastest, then green
    // How far the table strays from the exact transform: the 99.9th percentile, in codes of an
    // 8-bit display, over 4096 colours spread evenly in stops from 2^-12 to the shaper's top.
    // AgX, Filmic and Standard stay within a few codes; False Color's bands, steps in a
    // function of luminance, cannot be followed by a lattice in R, G, B (about 200 codes).
    float probeErrorCodes = 0.0f;
    static constexpr float kFaithfulCodes = 8.0f;
    bool faithful() const { return probeErrorCodes <= kFaithfulCodes; }
    bool operator==(const DisplayLut&) const = default;

    // What the GPU computes (shaders/display_lut.glsl), on the CPU: the shaper, then trilinear
    // interpolation between the lattice points. `linear` is after exposure.
    glm::vec3 lookup(glm::vec3 linear) const;
    // The lattice coordinate in [0, edge - 1] of one channel.
    float lattice(float v) const;
};

// Bakes `transform` without its exposure. The shaper spans from 2^-12.5 (where AgX's and
// Filmic's logs start) to about 16 times the transform's scene white (sceneWhite(), at most
// 2^16), stretched so that 1 is a lattice point: highlights far above white keep their hue,
// and Standard's clip at 1 falls on the lattice.
DisplayLut bakeDisplayLut(const DisplayTransform& transform, int edge = 65);

}  // namespace cslf
