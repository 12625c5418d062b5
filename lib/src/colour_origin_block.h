// The colour origin block of version 7 (docs/format.md, "Colour origin"): header bytes
// 512..767, after the header extension, with a CRC-32 of their own.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>

#include "cslf/colour_origin.h"

namespace cslf {

inline constexpr std::size_t kColourOriginOffset = 512;
inline constexpr std::size_t kColourOriginSize = 256;

void encodeColourOrigin(const std::optional<ColourOrigin>& origin,
                        std::span<std::byte, kColourOriginSize> out);
// Validates the CRC, the hash (all zero: none recorded, every other byte zero too), the UTF-8
// names and that unused bytes are zero; throws Error naming `name`.
std::optional<ColourOrigin> decodeColourOrigin(std::span<const std::byte, kColourOriginSize> in,
                                               const std::string& name);

}  // namespace cslf
