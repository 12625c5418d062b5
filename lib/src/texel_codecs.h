// The payload's texel codecs: one W x W view to and from a contiguous tile of rgba8, rgba16f
// or BC1 blocks (the atlas places tiles: atlas_layout.h).
#pragma once

#include <cstddef>
#include <span>

#include <glm/glm.hpp>

#include "cslf/block_codec.h"
#include "cslf/colour_encoding.h"
#include "cslf/light_field_file.h"

namespace cslf {

// A colour value as the codecs store it: negative and NaN as 0, at most `hi`.
float sanitizeColour(float v, float hi);

// Encodes a W x W view into a contiguous tile of its codec (tileBytes(codec, w) bytes).
void encodeTile(Codec codec, int w, std::span<const glm::vec4> px, Bc1Encoder bc1,
                const TexelCurve& curve, std::byte* out);
// Decodes a contiguous tile of its codec into W x W pixels.
void decodeTile(Codec codec, int w, const std::byte* in, const TexelCurve& curve,
                std::span<glm::vec4> out);

}  // namespace cslf
