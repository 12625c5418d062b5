// The depth section's codecs (docs/format.md): per stored view, binary16 distances or BC4
// blocks of fractions of each texel's ray to its exit face, at W, W/2 or W/4 per side.
#pragma once

#include <cstdint>
#include <span>

#include "cslf/light_field_file.h"

namespace cslf {

// Binary16 depth: each of the D x D texels of a W x W view (D = w / divisor) gets the nearest
// distance among its pixels (+inf where none hits).
void encodeDepth(int w, int dr, std::span<const float> d, std::uint16_t* out);
// BC4 depth, first step: the same nearest distance as a fraction of the texel's ray length,
// clamped to [0, 1] (a surface beyond the exit face reads as on it); -1 where nothing is hit.
void depthFractions(const Box& box, Resolution res, const ViewId& v, int w, int dr,
                    std::span<const float> d, float* out);
// BC4 depth, second step, once the range [lo, hi] over every view is known: the view's blocks.
void encodeDepthBc4(int dr, const float* q, float lo, float hi, std::uint8_t* blocks);

}  // namespace cslf
