// The header extension of version 5 (docs/format.md, "Header extension"): header bytes
// 256..511, after the 256 bytes every version shares, with a CRC-32 of their own so that
// bytes 0..255 keep one meaning in every version. It holds what the scene says about how to
// look at it: the camera the artist framed in Blender.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>

#include "cslf/camera.h"

namespace cslf {

inline constexpr std::size_t kHeaderExtensionOffset = 256;
inline constexpr std::size_t kHeaderExtensionSize = 256;

struct HeaderExtension {
    std::optional<Camera> sceneCamera;
};

using HeaderExtensionBytes = std::span<std::byte, kHeaderExtensionSize>;
void encodeHeaderExtension(const HeaderExtension& e, HeaderExtensionBytes out);
// Validates the CRC, the flags, the camera and that unused bytes are zero; throws Error
// naming `name`.
HeaderExtension decodeHeaderExtension(std::span<const std::byte, kHeaderExtensionSize> in,
                                      const std::string& name);

}  // namespace cslf
