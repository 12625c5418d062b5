// The .cslf header (docs/format.md): 256 little-endian bytes every version shares, then, from
// version 5 on, the 256-byte extension (header_extension.h). One table of fields,
// forEachHeaderField, is what both the writer and the reader go through.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "cslf/box.h"
#include "cslf/light_field_file.h"
#include "colour_origin_block.h"
#include "header_extension.h"

namespace cslf {

inline constexpr std::array<unsigned char, 8> kMagic = {'C', 'S', 'L', 'F', '\r', '\n', 0x1a, '\n'};
// Versions 1 to 4: 256 bytes; version 5 adds the extension; version 6 keeps 5's size;
// version 7 adds the 256-byte colour origin block (colour_origin_block.h); version 8 keeps 7's
// size.
inline constexpr std::size_t kBaseHeaderSize = 256;
inline constexpr std::size_t kHeaderSize =
    kBaseHeaderSize + kHeaderExtensionSize + kColourOriginSize;
constexpr std::size_t headerSizeOf(std::uint32_t version) {
    return version >= 7   ? kHeaderSize
           : version >= 5 ? kBaseHeaderSize + kHeaderExtensionSize
                          : kBaseHeaderSize;
}
inline constexpr std::size_t kVersionOffset = 8;
inline constexpr std::size_t kHeaderSizeOffset = 12;
inline constexpr std::size_t kHeaderCrcOffset = 252;  // CRC-32 of bytes 0..251

inline constexpr std::uint32_t kLayoutAtlas = 1;
inline constexpr std::uint32_t kDepthNone = 0;
inline constexpr std::uint32_t kDepthHalf = 1;
inline constexpr std::uint32_t kDepthBc4 = 2;
inline constexpr std::uint32_t kEnvironmentNone = 0;
inline constexpr std::uint32_t kEnvironmentRgbHalf = 1;

struct FileHeader {
    std::uint32_t version = kLightFieldFileVersion;
    std::uint32_t headerSize = kHeaderSize;
    double center[3]{};
    double half[3]{};
    std::uint32_t angular = 0, spatial = 0, codec = 0, layout = kLayoutAtlas;
    std::uint32_t tiles = 0, layers = 0;
    std::uint64_t layerBytes = 0, payloadOffset = 0, payloadSize = 0;
    std::uint64_t depthOffset = 0, depthSize = 0;
    std::uint32_t depthResolution = 0, depthEncoding = kDepthNone;
    std::uint32_t payloadCrc = 0, depthCrc = 0;
    std::uint64_t fileSize = 0;
    // Version 2: the view table and the world colour. A version-1 file reads as all views
    // stored (slot g = g, no table section) over a black world.
    std::uint64_t tableOffset = 0, tableSize = 0;
    std::uint32_t tableCrc = 0, storedViews = 0;
    float background[3]{};
    // Version 3: the environment map.
    std::uint64_t environmentOffset = 0, environmentSize = 0;
    std::uint32_t environmentWidth = 0, environmentHeight = 0;
    std::uint32_t environmentEncoding = kEnvironmentNone, environmentCrc = 0;
    // Version 3: the per-face sample grids (Nu, Nv); all 0: N x N on every face.
    std::uint16_t faceSamples[kFaceCount][2]{};
    // Version 4: the range of BC4 depth fractions (0, 0 for other depth encodings).
    float depthRange[2]{};
    // Version 5: the header extension.
    HeaderExtension extension;
    // Version 7: which OpenColorIO config the colour names are of.
    std::optional<ColourOrigin> colourOrigin;
    // Version 8: where the baked view section lies (in the colour origin block).
    BakedViewPlace bakedView;
};

// Every field of the base header: field(byte offset, first version that has it, member). H is
// FileHeader or const FileHeader, so that one list serves the writer and the reader.
template <class H, class Field>
void forEachHeaderField(H& h, Field&& field) {
    field(kVersionOffset, 1u, h.version);
    field(kHeaderSizeOffset, 1u, h.headerSize);
    for (std::size_t k = 0; k < 3; ++k) field(16 + 8 * k, 1u, h.center[k]);
    for (std::size_t k = 0; k < 3; ++k) field(40 + 8 * k, 1u, h.half[k]);
    field(64, 1u, h.angular);
    field(68, 1u, h.spatial);
    field(72, 1u, h.codec);
    field(76, 1u, h.layout);
    field(80, 1u, h.tiles);
    field(84, 1u, h.layers);
    field(88, 1u, h.layerBytes);
    field(96, 1u, h.payloadOffset);
    field(104, 1u, h.payloadSize);
    field(112, 1u, h.depthOffset);
    field(120, 1u, h.depthSize);
    field(128, 1u, h.depthResolution);
    field(132, 1u, h.depthEncoding);
    field(136, 1u, h.payloadCrc);
    field(140, 1u, h.depthCrc);
    field(144, 1u, h.fileSize);
    field(152, 2u, h.tableOffset);
    field(160, 2u, h.tableSize);
    field(168, 2u, h.tableCrc);
    field(172, 2u, h.storedViews);
    for (std::size_t k = 0; k < 3; ++k) field(176 + 4 * k, 2u, h.background[k]);
    field(188, 3u, h.environmentOffset);
    field(196, 3u, h.environmentSize);
    field(204, 3u, h.environmentWidth);
    field(208, 3u, h.environmentHeight);
    field(212, 3u, h.environmentEncoding);
    field(216, 3u, h.environmentCrc);
    for (std::size_t f = 0; f < std::size_t(kFaceCount); ++f) {
        for (std::size_t k = 0; k < 2; ++k) field(220 + 4 * f + 2 * k, 3u, h.faceSamples[f][k]);
    }
    field(244, 4u, h.depthRange[0]);
    field(248, 4u, h.depthRange[1]);
}

// The header's bytes: magic, fields, header CRC and the extension.
std::array<std::byte, kHeaderSize> encodeHeader(const FileHeader& h);

// Reads and validates the header from the file's first bytes (at least kHeaderSize of them,
// or the whole file when shorter) against the file's real size; afterwards every section lies
// inside the file and every size is consistent, so allocating them is safe. Throws Error
// naming `name`.
FileHeader decodeHeader(std::span<const std::byte> bytes, std::uint64_t actualSize,
                        const std::string& name);

// Sections start at multiples of kPayloadAlignment.
constexpr std::uint64_t alignUp(std::uint64_t v) {
    return (v + kPayloadAlignment - 1) / kPayloadAlignment * kPayloadAlignment;
}

}  // namespace cslf
