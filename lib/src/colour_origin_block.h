// The colour origin block of version 7 (docs/format.md, "Colour origin"): header bytes
// 512..767, after the header extension, with a CRC-32 of their own. Version 8 places the baked
// view section (baked_view_section.h) in bytes that version 7 keeps zero: it is the transform
// of those names where this program's OpenColorIO cannot build it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "cslf/colour_origin.h"

namespace cslf {

inline constexpr std::size_t kColourOriginOffset = 512;
inline constexpr std::size_t kColourOriginSize = 256;

// Where the baked view section lies (version 8); size 0: none, and offset and CRC 0 too.
struct BakedViewPlace {
    std::uint64_t offset = 0, size = 0;
    std::uint32_t crc = 0;
};

void encodeColourOrigin(const std::optional<ColourOrigin>& origin, const BakedViewPlace& baked,
                        std::span<std::byte, kColourOriginSize> out);
// Validates the CRC, the hash (all zero: none recorded, and no names), the UTF-8 names and that
// unused bytes are zero (in version 7 also the baked view's place); throws Error naming `name`.
std::optional<ColourOrigin> decodeColourOrigin(std::span<const std::byte, kColourOriginSize> in,
                                               const std::string& name, std::uint32_t version,
                                               BakedViewPlace& baked);

}  // namespace cslf
