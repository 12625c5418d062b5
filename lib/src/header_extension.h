// The header extension of version 5 (docs/format.md, "Header extension"): header bytes
// 256..511, after the 256 bytes every version shares, with a CRC-32 of their own so that
// bytes 0..255 keep one meaning in every version. It holds what the scene says about how to
// look at it: the camera the artist framed in Blender, and (version 6) how its colours are
// shown and how rgba8 / bc1 store them.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>

#include "cslf/camera.h"
#include "cslf/colour_encoding.h"
#include "cslf/colour_settings.h"

namespace cslf {

inline constexpr std::size_t kHeaderExtensionOffset = 256;
inline constexpr std::size_t kHeaderExtensionSize = 256;

struct HeaderExtension {
    std::optional<Camera> sceneCamera;
    // Version 6.
    ColourEncoding colourEncoding = ColourEncoding::Srgb;
    Log2Range log2Range;                   // ColourEncoding::Log2 only
    std::optional<ColourSettings> colour;  // none: not recorded (shown as Standard)
};

using HeaderExtensionBytes = std::span<std::byte, kHeaderExtensionSize>;
void encodeHeaderExtension(const HeaderExtension& e, HeaderExtensionBytes out);
// Validates the CRC, the flags, the camera, the colour fields (version 6) and that unused bytes
// are zero; throws Error naming `name`.
HeaderExtension decodeHeaderExtension(std::span<const std::byte, kHeaderExtensionSize> in,
                                      const std::string& name, std::uint32_t version);

}  // namespace cslf
