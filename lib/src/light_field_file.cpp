#include "cslf/light_field_file.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <limits>

#include <unistd.h>

#include "cslf/atomic_file.h"
#include "cslf/error.h"
#include "cslf/parallel.h"
#include "byte_fields.h"
#include "checksum_policy.h"
#include "colour_origin_block.h"
#include "header_extension.h"

namespace cslf {

// ---------------------------------------------------------------------------------------------
// Codecs and layout

std::string_view codecName(Codec c) {
    switch (c) {
        case Codec::Rgba8: return "rgba8";
        case Codec::Bc1: return "bc1";
        case Codec::Rgba16f: return "rgba16f";
    }
    return "unknown";
}

std::optional<Codec> parseCodec(std::string_view name) {
    for (Codec c : {Codec::Rgba8, Codec::Bc1, Codec::Rgba16f}) {
        if (codecName(c) == name) return c;
    }
    return std::nullopt;
}

bool isBlockCodec(Codec c) { return c == Codec::Bc1; }

namespace {
bool knownCodec(std::uint32_t c) { return c >= 1 && c <= 3; }
}  // namespace

AtlasLayout chooseAtlasLayout(Resolution res, long long tiles) {
    if (res.angular < 1 || res.angular > kMaxAngular) {
        throw Error("angular resolution " + std::to_string(res.angular) + " is outside 1.." +
                    std::to_string(kMaxAngular));
    }
    if (res.spatial < 1 || res.spatial > kMaxLayerSize) {
        throw Error("spatial resolution " + std::to_string(res.spatial) + " is outside 1.." +
                    std::to_string(kMaxLayerSize) + " (a view must fit one texture layer)");
    }
    const long long views = std::max(1ll, tiles);
    long long side = static_cast<long long>(std::ceil(std::sqrt(double(views))));
    while (side * side < views) ++side;
    while (side > 1 && (side - 1) * (side - 1) >= views) --side;
    const long long across = std::min<long long>(side, kMaxLayerSize / res.spatial);
    const long long layers = (views + across * across - 1) / (across * across);
    if (layers > kMaxLayers) {
        throw Error("light field of " + std::to_string(views) + " stored views of " +
                    std::to_string(res.spatial) + "x" + std::to_string(res.spatial) +
                    " needs " + std::to_string(layers) + " texture layers, more than " +
                    std::to_string(kMaxLayers));
    }
    return {static_cast<int>(across), static_cast<int>(layers)};
}

std::uint64_t layerByteSize(Codec codec, std::uint64_t size) {
    switch (codec) {
        case Codec::Rgba8: return size * size * 4;
        case Codec::Rgba16f: return size * size * 8;
        case Codec::Bc1: return ((size + 3) / 4) * ((size + 3) / 4) * 8;
    }
    return 0;
}

std::span<const std::byte> LightFieldFile::layer(int l) const {
    return std::span<const std::byte>(payload).subspan(std::size_t(l) * layerBytes, layerBytes);
}
std::span<std::byte> LightFieldFile::layer(int l) {
    return std::span<std::byte>(payload).subspan(std::size_t(l) * layerBytes, layerBytes);
}

int LightFieldFile::storedViews() const {
    return int(std::count_if(viewSlots.begin(), viewSlots.end(),
                             [](std::uint32_t s) { return s < kMissingView; }));
}

ViewState LightFieldFile::viewState(int g) const {
    const std::uint32_t s = viewSlots[std::size_t(g)];
    return s == kEmptyView ? ViewState::Empty : s == kMissingView ? ViewState::Missing : ViewState::Stored;
}

TileLocation LightFieldFile::tile(int g) const {
    const int slot = int(viewSlots[std::size_t(g)]);
    const int perLayer = tilesPerSide * tilesPerSide;
    const int k = slot % perLayer;
    return {slot / perLayer, (k % tilesPerSide) * res.spatial, (k / tilesPerSide) * res.spatial};
}

std::span<const std::uint16_t> LightFieldFile::viewDepth(int g) const {
    if (depthResolution == 0 || depthCodec != DepthCodec::Half || viewState(g) != ViewState::Stored) return {};
    const std::size_t n = std::size_t(depthResolution) * std::size_t(depthResolution);
    return std::span<const std::uint16_t>(depth).subspan(std::size_t(viewSlots[std::size_t(g)]) * n, n);
}

std::span<const std::uint8_t> LightFieldFile::viewDepthBlocks(int g) const {
    if (depthResolution == 0 || depthCodec != DepthCodec::Bc4 || viewState(g) != ViewState::Stored) return {};
    const std::size_t n = std::size_t(depthResolution / 4) * std::size_t(depthResolution / 4) * 8;
    return std::span<const std::uint8_t>(depthBlocks).subspan(std::size_t(viewSlots[std::size_t(g)]) * n, n);
}

std::string_view depthCodecName(DepthCodec c) {
    switch (c) {
        case DepthCodec::Half: return "half";
        case DepthCodec::Bc4: return "bc4";
    }
    return "?";
}

double depthTexelRayLength(const Box& box, Resolution res, const ViewId& v, int x, int y, int d) {
    const glm::ivec2 n = res.samples(v.m);
    const glm::dvec3 p = facePoint<double>(v.m, {cellCentre(v.i, n.x), cellCentre(v.j, n.y)}, box.halfExtents);
    const glm::dvec3 b = facePoint<double>(v.n, {(x + 0.5) / d, (y + 0.5) / d}, box.halfExtents);
    return glm::length(b - p);
}

// ---------------------------------------------------------------------------------------------
// Header (256 bytes, little-endian; docs/format.md)

namespace {

constexpr std::array<unsigned char, 8> kMagic = {'C', 'S', 'L', 'F', '\r', '\n', 0x1a, '\n'};
// Versions 1 to 4: 256 bytes; version 5 adds the 256-byte extension (header_extension.h),
// version 7 the 256-byte colour origin block (colour_origin_block.h).
constexpr std::size_t kBaseHeaderSize = 256;
constexpr std::size_t kHeaderSize = kBaseHeaderSize + kHeaderExtensionSize + kColourOriginSize;
constexpr std::size_t headerSizeOf(std::uint32_t version) {  // version 6: the same as 5
    return version >= 7   ? kHeaderSize
           : version >= 5 ? kBaseHeaderSize + kHeaderExtensionSize
                          : kBaseHeaderSize;
}
constexpr std::size_t kHeaderCrcOffset = 252;
constexpr std::uint32_t kLayoutAtlas = 1;
constexpr std::uint32_t kDepthNone = 0;
constexpr std::uint32_t kDepthHalf = 1;
constexpr std::uint32_t kDepthBc4 = 2;
constexpr std::uint32_t kEnvironmentNone = 0;
constexpr std::uint32_t kEnvironmentRgbHalf = 1;


struct Header {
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
};

std::array<std::byte, kHeaderSize> encodeHeader(const Header& h) {
    std::array<std::byte, kHeaderSize> b{};
    std::memcpy(b.data(), kMagic.data(), kMagic.size());
    FieldWriter w(b.data());
    w.u32(8, h.version);
    w.u32(12, h.headerSize);
    for (int k = 0; k < 3; ++k) w.f64(16 + 8 * std::size_t(k), h.center[k]);
    for (int k = 0; k < 3; ++k) w.f64(40 + 8 * std::size_t(k), h.half[k]);
    w.u32(64, h.angular);
    w.u32(68, h.spatial);
    w.u32(72, h.codec);
    w.u32(76, h.layout);
    w.u32(80, h.tiles);
    w.u32(84, h.layers);
    w.u64(88, h.layerBytes);
    w.u64(96, h.payloadOffset);
    w.u64(104, h.payloadSize);
    w.u64(112, h.depthOffset);
    w.u64(120, h.depthSize);
    w.u32(128, h.depthResolution);
    w.u32(132, h.depthEncoding);
    w.u32(136, h.payloadCrc);
    w.u32(140, h.depthCrc);
    w.u64(144, h.fileSize);
    w.u64(152, h.tableOffset);
    w.u64(160, h.tableSize);
    w.u32(168, h.tableCrc);
    w.u32(172, h.storedViews);
    for (int k = 0; k < 3; ++k) w.f32(176 + 4 * std::size_t(k), h.background[k]);
    w.u64(188, h.environmentOffset);
    w.u64(196, h.environmentSize);
    w.u32(204, h.environmentWidth);
    w.u32(208, h.environmentHeight);
    w.u32(212, h.environmentEncoding);
    w.u32(216, h.environmentCrc);
    for (int f = 0; f < kFaceCount; ++f) {
        for (int k = 0; k < 2; ++k) w.u16(220 + 4 * std::size_t(f) + 2 * std::size_t(k), h.faceSamples[f][k]);
    }
    w.f32(244, h.depthRange[0]);
    w.f32(248, h.depthRange[1]);
    w.u32(kHeaderCrcOffset, crc32(std::span<const std::byte>(b.data(), kHeaderCrcOffset)));
    encodeHeaderExtension(h.extension, HeaderExtensionBytes(b.data() + kHeaderExtensionOffset,
                                                            kHeaderExtensionSize));
    encodeColourOrigin(h.colourOrigin, std::span<std::byte, kColourOriginSize>(
                                           b.data() + kColourOriginOffset, kColourOriginSize));
    return b;
}

[[noreturn]] void fail(const std::string& name, const std::string& problem) {
    throw Error(name + ": " + problem);
}

std::string str(std::uint64_t v) { return std::to_string(v); }

// The resolution a header gives, its per-face grids checked: all zero (N x N), or each count
// in 1..N with N the largest.
Resolution headerResolution(const Header& h, const std::string& name) {
    const Resolution uniform{int(h.angular), int(h.spatial)};
    bool any = false;
    for (const auto& s : h.faceSamples) any = any || s[0] != 0 || s[1] != 0;
    if (!any) return uniform;
    std::array<glm::ivec2, kFaceCount> samples{};
    int largest = 0;
    for (int f = 0; f < kFaceCount; ++f) {
        samples[std::size_t(f)] = {h.faceSamples[f][0], h.faceSamples[f][1]};
        for (int k = 0; k < 2; ++k) {
            if (h.faceSamples[f][k] < 1 || h.faceSamples[f][k] > h.angular) {
                fail(name, "face " + std::string(kFaceNames[std::size_t(f)]) + "'s sample grid " +
                               str(h.faceSamples[f][0]) + "x" + str(h.faceSamples[f][1]) +
                               " is not within 1.." + str(h.angular) + " (N) on both sides");
            }
            largest = std::max<int>(largest, h.faceSamples[f][k]);
        }
    }
    if (largest != int(h.angular)) {
        fail(name, "the largest face sample count is " + str(std::uint64_t(largest)) + ", N is " + str(h.angular));
    }
    return withFaceSamples(samples, int(h.spatial));
}

// A section at `offset` of `size` bytes: aligned to 4096 at or after `sectionsEnd` (the end of
// the one before it, named `after`), and inside the file. Overflow-free: offset <= actualSize
// is checked before actualSize - offset.
void checkSectionPlace(const std::string& name, const std::string& offsetName,
                       const std::string& section, const std::string& after, std::uint64_t offset,
                       std::uint64_t size, std::uint64_t sectionsEnd, std::uint64_t actualSize) {
    if (offset % kPayloadAlignment != 0 || offset < sectionsEnd) {
        fail(name, offsetName + " " + str(offset) + " is not aligned to 4096 after " + after);
    }
    if (offset > actualSize || size > actualSize - offset) {
        fail(name, "truncated: " + section + " (" + str(size) + " bytes at " + str(offset) +
                       ") runs past the end of the file");
    }
}

// The environment section (version 3) follows the last of the others.
void checkEnvironmentSection(const Header& h, std::uint64_t sectionsEnd, std::uint64_t actualSize,
                             const std::string& name) {
    if (h.environmentWidth == 0) {
        if (h.environmentEncoding != kEnvironmentNone || h.environmentHeight != 0 ||
            h.environmentSize != 0 || h.environmentOffset != 0) {
            fail(name, "environment section given without an environment width");
        }
        return;
    }
    if (h.environmentEncoding != kEnvironmentRgbHalf) {
        fail(name, "unknown environment encoding " + str(h.environmentEncoding));
    }
    if (h.environmentWidth % 2 != 0 || h.environmentWidth < std::uint32_t(kMinEnvironmentWidth) ||
        h.environmentWidth > std::uint32_t(kMaxEnvironmentWidth) ||
        h.environmentHeight != h.environmentWidth / 2) {
        fail(name, "environment map " + str(h.environmentWidth) + "x" + str(h.environmentHeight) +
                       " is not W x W/2 with W even, " + str(kMinEnvironmentWidth) + ".." +
                       str(kMaxEnvironmentWidth));
    }
    if (h.environmentSize != std::uint64_t(h.environmentWidth) * h.environmentHeight * 6) {
        fail(name, "environment size " + str(h.environmentSize) + " is not width x height x 6");
    }
    checkSectionPlace(name, "environment offset", "the environment map", "the other sections",
                      h.environmentOffset, h.environmentSize, sectionsEnd, actualSize);
}

// Validates everything in the header against the real file size; after this, every section
// lies inside the file and every size is consistent, so allocating them is safe.
Header decodeHeader(std::span<const std::byte> bytes, std::uint64_t actualSize,
                    const std::string& name) {
    if (actualSize == 0 || bytes.empty()) fail(name, "empty file, not a .cslf light field (bad magic)");
    const std::size_t magicHave = std::min(bytes.size(), kMagic.size());
    if (std::memcmp(bytes.data(), kMagic.data(), magicHave) != 0) {
        fail(name, "not a .cslf light field file (bad magic)");
    }
    if (actualSize < kBaseHeaderSize || bytes.size() < kBaseHeaderSize) {
        fail(name, "truncated: " + str(actualSize) + " bytes, shorter than the " +
                       str(kBaseHeaderSize) + "-byte header");
    }
    const FieldReader r(bytes.data());
    Header h;
    h.version = r.u32(8);
    if (h.version < 1 || h.version > kLightFieldFileVersion) {
        fail(name, "unsupported .cslf version " + str(h.version) + " (this program reads 1 to " +
                       str(kLightFieldFileVersion) + ")");
    }
    h.headerSize = r.u32(12);
    if (h.headerSize != headerSizeOf(h.version)) {
        fail(name, "bad header size " + str(h.headerSize) + " (version " + str(h.version) +
                       " has " + str(headerSizeOf(h.version)) + ")");
    }
    if (actualSize < h.headerSize || bytes.size() < h.headerSize) {
        fail(name, "truncated: " + str(actualSize) + " bytes, shorter than the " +
                       str(h.headerSize) + "-byte header");
    }
    const std::uint32_t headerCrc = r.u32(kHeaderCrcOffset);
    if (kVerifyChecksums && crc32(bytes.first(kHeaderCrcOffset)) != headerCrc) {
        fail(name, "header checksum mismatch (corrupt file)");
    }
    for (int k = 0; k < 3; ++k) h.center[k] = r.f64(16 + 8 * std::size_t(k));
    for (int k = 0; k < 3; ++k) h.half[k] = r.f64(40 + 8 * std::size_t(k));
    h.angular = r.u32(64);
    h.spatial = r.u32(68);
    h.codec = r.u32(72);
    h.layout = r.u32(76);
    h.tiles = r.u32(80);
    h.layers = r.u32(84);
    h.layerBytes = r.u64(88);
    h.payloadOffset = r.u64(96);
    h.payloadSize = r.u64(104);
    h.depthOffset = r.u64(112);
    h.depthSize = r.u64(120);
    h.depthResolution = r.u32(128);
    h.depthEncoding = r.u32(132);
    h.payloadCrc = r.u32(136);
    h.depthCrc = r.u32(140);
    h.fileSize = r.u64(144);
    if (h.version >= 2) {
        h.tableOffset = r.u64(152);
        h.tableSize = r.u64(160);
        h.tableCrc = r.u32(168);
        h.storedViews = r.u32(172);
        for (int k = 0; k < 3; ++k) h.background[k] = r.f32(176 + 4 * std::size_t(k));
    }
    if (h.version >= 3) {
        h.environmentOffset = r.u64(188);
        h.environmentSize = r.u64(196);
        h.environmentWidth = r.u32(204);
        h.environmentHeight = r.u32(208);
        h.environmentEncoding = r.u32(212);
        h.environmentCrc = r.u32(216);
        for (int f = 0; f < kFaceCount; ++f) {
            for (int k = 0; k < 2; ++k) h.faceSamples[f][k] = r.u16(220 + 4 * std::size_t(f) + 2 * std::size_t(k));
        }
    }
    if (h.version >= 4) {
        h.depthRange[0] = r.f32(244);
        h.depthRange[1] = r.f32(248);
    }
    if (h.version >= 5) {
        h.extension = decodeHeaderExtension(
            std::span<const std::byte, kHeaderExtensionSize>(bytes.data() + kHeaderExtensionOffset,
                                                             kHeaderExtensionSize),
            name, h.version);
    }
    if (h.version >= 7) {
        h.colourOrigin = decodeColourOrigin(
            std::span<const std::byte, kColourOriginSize>(bytes.data() + kColourOriginOffset,
                                                          kColourOriginSize),
            name);
    }

    if (actualSize < h.fileSize) {
        fail(name, "truncated: " + str(actualSize) + " bytes, the header says " +
                       str(h.fileSize));
    }
    if (actualSize > h.fileSize) {
        fail(name, "file is " + str(actualSize) + " bytes, the header says " + str(h.fileSize) +
                       " (trailing data)");
    }
    for (int k = 0; k < 3; ++k) {
        if (!std::isfinite(h.center[k]) || !std::isfinite(h.half[k]) || !(h.half[k] > 0.0)) {
            fail(name, "bad box (centre and half-extents must be finite, half-extents > 0)");
        }
    }
    if (!knownCodec(h.codec)) fail(name, "unknown codec " + str(h.codec));
    if (h.extension.colourEncoding == ColourEncoding::Log2 &&
        static_cast<Codec>(h.codec) == Codec::Rgba16f) {
        fail(name, "the log2 colour encoding is for rgba8 and bc1, not rgba16f (linear)");
    }
    if (h.layout != kLayoutAtlas) fail(name, "unknown layout " + str(h.layout));
    if (h.angular < 1 || h.angular > std::uint32_t(kMaxAngular)) {
        fail(name, "angular resolution " + str(h.angular) + " is outside 1.." + str(kMaxAngular));
    }
    if (h.spatial < 1 || h.spatial > std::uint32_t(kMaxLayerSize)) {
        fail(name, "spatial resolution " + str(h.spatial) + " is outside 1.." +
                       str(kMaxLayerSize));
    }
    const Codec codec = static_cast<Codec>(h.codec);
    if (isBlockCodec(codec) && h.spatial % 4 != 0) {
        fail(name, "spatial resolution " + str(h.spatial) + " is not a multiple of 4 (" +
                       std::string(codecName(codec)) + ")");
    }
    const std::uint64_t views = std::uint64_t(viewCount(headerResolution(h, name)));
    if (h.version == 1) h.storedViews = std::uint32_t(views);
    if (h.storedViews > views) {
        fail(name, "stored view count " + str(h.storedViews) + " is more than the " + str(views) +
                       " views of the light field");
    }
    for (int k = 0; k < 3; ++k) {
        if (!std::isfinite(h.background[k]) || h.background[k] < 0.0f) {
            fail(name, "bad background colour (must be finite and >= 0)");
        }
    }
    const std::uint64_t tilesNeeded = std::max<std::uint64_t>(h.storedViews, 1);
    if (h.tiles < 1 || std::uint64_t(h.tiles) * h.spatial > std::uint64_t(kMaxLayerSize)) {
        fail(name, "bad tiles per side " + str(h.tiles));
    }
    const std::uint64_t perLayer = std::uint64_t(h.tiles) * h.tiles;
    if (h.layers < 1 || h.layers > std::uint32_t(kMaxLayers) || perLayer * h.layers < tilesNeeded ||
        perLayer * (h.layers - 1) >= tilesNeeded) {
        fail(name, "layer count " + str(h.layers) + " does not fit " + str(h.storedViews) +
                       " stored views of " + str(perLayer) + " tiles per layer");
    }
    const std::uint64_t layerSide = std::uint64_t(h.tiles) * h.spatial;
    if (h.layerBytes != layerByteSize(codec, layerSide)) {
        fail(name, "layer size " + str(h.layerBytes) + " bytes is wrong for " +
                       std::string(codecName(codec)) + " layers of " + str(layerSide) + "x" +
                       str(layerSide));
    }
    // layerBytes <= 8192^2 * 8 and layers <= 2048: the product fits 64 bits.
    if (h.payloadSize != h.layerBytes * h.layers) {
        fail(name, "payload size " + str(h.payloadSize) + " is not layers x layer size");
    }
    if (h.payloadOffset % kPayloadAlignment != 0 || h.payloadOffset < kHeaderSize) {
        fail(name, "payload offset " + str(h.payloadOffset) + " is not a multiple of " +
                       str(kPayloadAlignment) + " after the header");
    }
    if (h.payloadOffset > actualSize || h.payloadSize > actualSize - h.payloadOffset) {
        fail(name, "truncated: the payload (" + str(h.payloadSize) + " bytes at " +
                       str(h.payloadOffset) + ") runs past the end of the file (" +
                       str(actualSize) + " bytes)");
    }
    // The section before the depth section: the payload (version 1) or the view table.
    std::uint64_t sectionsEnd = h.payloadOffset + h.payloadSize;
    if (h.version >= 2) {
        if (h.tableSize != views * 4) {
            fail(name, "view table size " + str(h.tableSize) + " is not 4 bytes x " + str(views) +
                           " views");
        }
        checkSectionPlace(name, "view table offset", "the view table", "the payload", h.tableOffset,
                          h.tableSize, sectionsEnd, actualSize);
        sectionsEnd = h.tableOffset + h.tableSize;
    }
    if (h.depthResolution == 0) {
        if (h.depthEncoding != kDepthNone || h.depthSize != 0 || h.depthOffset != 0) {
            fail(name, "depth section given without a depth resolution");
        }
    } else {
        if (h.depthEncoding != kDepthHalf && !(h.depthEncoding == kDepthBc4 && h.version >= 4)) {
            fail(name, "unknown depth encoding " + str(h.depthEncoding));
        }
        if (h.depthResolution > h.spatial || h.spatial % h.depthResolution != 0 ||
            (h.spatial / h.depthResolution != 1 && h.spatial / h.depthResolution != 2 &&
             h.spatial / h.depthResolution != 4)) {
            fail(name, "depth resolution " + str(h.depthResolution) + " is not W, W/2 or W/4");
        }
        if (h.depthEncoding == kDepthHalf &&
            h.depthSize != std::uint64_t(h.storedViews) * h.depthResolution * h.depthResolution * 2) {
            fail(name, "depth size " + str(h.depthSize) +
                           " is not stored views x resolution^2 x 2");
        }
        if (h.depthEncoding == kDepthBc4) {
            if (h.depthResolution % 4 != 0) {
                fail(name, "depth resolution " + str(h.depthResolution) + " is not a multiple of 4 (bc4)");
            }
            if (h.depthSize != std::uint64_t(h.storedViews) * (h.depthResolution / 4) * (h.depthResolution / 4) * 8) {
                fail(name, "depth size " + str(h.depthSize) +
                               " is not stored views x (resolution / 4)^2 x 8 (bc4)");
            }
            const float lo = h.depthRange[0], hi = h.depthRange[1];
            if (!(lo >= 0.0f && lo <= hi && hi <= 1.0f)) {
                fail(name, "bad depth range (bc4 needs 0 <= low <= high <= 1)");
            }
        }
    }
    if (h.depthEncoding != kDepthBc4 && (h.depthRange[0] != 0.0f || h.depthRange[1] != 0.0f)) {
        fail(name, "depth range given without bc4 depth");
    }
    if (h.depthResolution > 0) {
        checkSectionPlace(name, "depth offset", "the depth section",
                          h.version >= 2 ? "the view table" : "the payload", h.depthOffset, h.depthSize,
                          sectionsEnd, actualSize);
        sectionsEnd = h.depthOffset + h.depthSize;
    }
    checkEnvironmentSection(h, sectionsEnd, actualSize, name);
    return h;
}

LightFieldFile fromHeader(const Header& h, const std::string& name) {
    LightFieldFile f;
    f.formatVersion = h.version;
    f.box.center = {h.center[0], h.center[1], h.center[2]};
    f.box.halfExtents = {h.half[0], h.half[1], h.half[2]};
    f.res = headerResolution(h, name);
    f.codec = static_cast<Codec>(h.codec);
    f.tilesPerSide = int(h.tiles);
    f.layers = int(h.layers);
    f.layerBytes = static_cast<std::size_t>(h.layerBytes);
    f.depthResolution = int(h.depthResolution);
    f.depthCodec = h.depthEncoding == kDepthBc4 ? DepthCodec::Bc4 : DepthCodec::Half;
    if (f.depthCodec == DepthCodec::Bc4) f.depthRange = {h.depthRange[0], h.depthRange[1]};
    f.background = {h.background[0], h.background[1], h.background[2]};
    f.environmentWidth = int(h.environmentWidth);
    f.sceneCamera = h.extension.sceneCamera;
    f.colourEncoding = h.extension.colourEncoding;
    f.log2Range = h.extension.log2Range;
    f.colour = h.extension.colour;
    f.colourOrigin = h.colourOrigin;
    return f;
}

// Every entry is a slot, kEmptyView or kMissingView; slots 0 .. S-1 each once, in increasing
// g, so that the depth section and the atlas are in view order too. Returns the problem, or
// an empty string.
std::string viewTableProblem(const std::vector<std::uint32_t>& slots, std::uint64_t stored) {
    std::uint64_t next = 0;
    for (std::size_t g = 0; g < slots.size(); ++g) {
        const std::uint32_t s = slots[g];
        if (s == kEmptyView || s == kMissingView) continue;
        if (s != next) {
            return "view table entry " + str(g) + " is slot " + str(s) + ", expected slot " +
                   str(next) + " (slots must be 0, 1, ... in view order, below " + str(stored) + ")";
        }
        ++next;
    }
    if (next != stored) {
        return "view table holds " + str(next) + " stored views, the header says " + str(stored);
    }
    return "";
}

void decodeViewTable(std::span<const std::byte> bytes, const Header& h, LightFieldFile& f,
                     const std::string& name) {
    if (h.version == 1) {  // every view stored, in view order
        f.viewSlots.resize(std::size_t(f.views()));
        for (std::size_t g = 0; g < f.viewSlots.size(); ++g) f.viewSlots[g] = std::uint32_t(g);
        return;
    }
    if (kVerifyChecksums && crc32(bytes) != h.tableCrc) fail(name, "view table checksum mismatch (corrupt file)");
    const FieldReader r(bytes.data());
    f.viewSlots.resize(bytes.size() / 4);
    for (std::size_t g = 0; g < f.viewSlots.size(); ++g) f.viewSlots[g] = r.u32(4 * g);
    if (const std::string p = viewTableProblem(f.viewSlots, h.storedViews); !p.empty()) fail(name, p);
}

// Depth and the environment map: little-endian binary16 values (BC4 depth: its bytes).
void decodeHalfBytes(std::span<const std::byte> bytes, std::vector<std::uint16_t>& out);
void decodeDepthBytes(std::span<const std::byte> bytes, LightFieldFile& f) {
    if (f.depthCodec == DepthCodec::Bc4) {
        f.depthBlocks.resize(bytes.size());
        std::memcpy(f.depthBlocks.data(), bytes.data(), bytes.size());
    } else {
        decodeHalfBytes(bytes, f.depth);
    }
}
void decodeHalfBytes(std::span<const std::byte> bytes, std::vector<std::uint16_t>& out) {
    out.resize(bytes.size() / 2);
    for (std::size_t k = 0; k < out.size(); ++k) {
        out[k] = static_cast<std::uint16_t>(std::uint16_t(bytes[2 * k]) |
                                            (std::uint16_t(bytes[2 * k + 1]) << 8));
    }
}

std::vector<std::byte> halfBytes(const std::vector<std::uint16_t>& values) {
    std::vector<std::byte> out(values.size() * 2);
    for (std::size_t k = 0; k < values.size(); ++k) {
        out[2 * k] = std::byte(values[k] & 0xffu);
        out[2 * k + 1] = std::byte(values[k] >> 8);
    }
    return out;
}

std::vector<std::byte> depthBytes(const LightFieldFile& lf) {
    if (lf.depthCodec != DepthCodec::Bc4) return halfBytes(lf.depth);
    std::vector<std::byte> out(lf.depthBlocks.size());
    std::memcpy(out.data(), lf.depthBlocks.data(), out.size());
    return out;
}

std::vector<std::byte> viewTableBytes(const std::vector<std::uint32_t>& slots) {
    std::vector<std::byte> out(slots.size() * 4);
    FieldWriter w(out.data());
    for (std::size_t g = 0; g < slots.size(); ++g) w.u32(4 * g, slots[g]);
    return out;
}

std::uint64_t alignUp(std::uint64_t v) {
    return (v + kPayloadAlignment - 1) / kPayloadAlignment * kPayloadAlignment;
}

void checkConsistent(const LightFieldFile& lf) {
    if (lf.viewSlots.size() != std::size_t(lf.views())) {
        throw Error("light field file: the view table has " + std::to_string(lf.viewSlots.size()) +
                    " entries for " + std::to_string(lf.views()) + " views");
    }
    const int stored = lf.storedViews();
    if (const std::string p = viewTableProblem(lf.viewSlots, std::uint64_t(stored)); !p.empty()) {
        throw Error("light field file: " + p);
    }
    const long long perLayer = (long long)lf.tilesPerSide * lf.tilesPerSide;
    if (lf.tilesPerSide < 1 || lf.layers < 1 || perLayer * lf.layers < std::max(stored, 1) ||
        lf.layerBytes != layerByteSize(lf.codec, std::uint64_t(lf.layerSize())) ||
        lf.payload.size() != lf.layerBytes * std::size_t(lf.layers)) {
        throw Error("light field file: inconsistent layout or payload size");
    }
    const std::size_t d = std::size_t(lf.depthResolution);
    const bool bc4 = lf.depthCodec == DepthCodec::Bc4 && d > 0;
    if ((bc4 && (d % 4 != 0 || !lf.depth.empty() || lf.depthBlocks.size() != std::size_t(stored) * (d / 4) * (d / 4) * 8 ||
                 !(lf.depthRange[0] >= 0.0f && lf.depthRange[0] <= lf.depthRange[1] && lf.depthRange[1] <= 1.0f))) ||
        (!bc4 && (!lf.depthBlocks.empty() || lf.depth.size() != std::size_t(stored) * d * d))) {
        throw Error("light field file: depth size does not match its resolution");
    }
    const std::size_t ew = std::size_t(lf.environmentWidth);
    if (lf.environmentWidth < 0 || lf.environmentWidth % 2 != 0 ||
        (lf.environmentWidth > 0 && lf.environmentWidth < kMinEnvironmentWidth) ||
        lf.environmentWidth > kMaxEnvironmentWidth || lf.environment.size() != ew * (ew / 2) * 3) {
        throw Error("light field file: environment size does not match its width");
    }
}

// The sections in file order: payload, view table, depth, environment, each at a multiple
// of 4096.
Header makeHeader(const LightFieldFile& lf, const std::vector<std::byte>& table,
                  const std::vector<std::byte>& depth, const std::vector<std::byte>& environment) {
    checkConsistent(lf);
    Header h;
    for (int k = 0; k < 3; ++k) {
        h.center[k] = lf.box.center[k];
        h.half[k] = lf.box.halfExtents[k];
        h.background[k] = lf.background[k];
    }
    h.angular = std::uint32_t(lf.res.angular);
    if (!lf.res.uniform()) {
        for (int f = 0; f < kFaceCount; ++f) {
            for (int k = 0; k < 2; ++k) h.faceSamples[f][k] = std::uint16_t(lf.res.samples(f)[k]);
        }
    }
    h.spatial = std::uint32_t(lf.res.spatial);
    h.codec = static_cast<std::uint32_t>(lf.codec);
    h.tiles = std::uint32_t(lf.tilesPerSide);
    h.layers = std::uint32_t(lf.layers);
    h.layerBytes = lf.layerBytes;
    if (lf.sceneCamera) lf.sceneCamera->validate("light field file: scene camera");
    h.extension.sceneCamera = lf.sceneCamera;
    if (lf.colourEncoding == ColourEncoding::Log2 && lf.codec == Codec::Rgba16f) {
        throw Error("light field file: the log2 colour encoding is for rgba8 and bc1, not rgba16f");
    }
    h.extension.colourEncoding = lf.colourEncoding;
    h.extension.log2Range = lf.log2Range;
    h.extension.colour = lf.colour;
    h.colourOrigin = lf.colourOrigin;
    h.payloadOffset = kPayloadAlignment;
    h.payloadSize = lf.payload.size();
    h.payloadCrc = crc32(lf.payload);
    h.storedViews = std::uint32_t(lf.storedViews());
    h.tableOffset = alignUp(h.payloadOffset + h.payloadSize);
    h.tableSize = table.size();
    h.tableCrc = crc32(table);
    std::uint64_t end = h.tableOffset + h.tableSize;
    if (lf.depthResolution > 0) {
        h.depthResolution = std::uint32_t(lf.depthResolution);
        h.depthEncoding = lf.depthCodec == DepthCodec::Bc4 ? kDepthBc4 : kDepthHalf;
        if (lf.depthCodec == DepthCodec::Bc4) {
            h.depthRange[0] = lf.depthRange[0];
            h.depthRange[1] = lf.depthRange[1];
        }
        h.depthOffset = alignUp(end);
        h.depthSize = depth.size();
        h.depthCrc = crc32(depth);
        end = h.depthOffset + h.depthSize;
    }
    if (lf.environmentWidth > 0) {
        h.environmentWidth = std::uint32_t(lf.environmentWidth);
        h.environmentHeight = std::uint32_t(lf.environmentHeight());
        h.environmentEncoding = kEnvironmentRgbHalf;
        h.environmentOffset = alignUp(end);
        h.environmentSize = environment.size();
        h.environmentCrc = crc32(environment);
        end = h.environmentOffset + h.environmentSize;
    }
    h.fileSize = end;
    return h;
}

}  // namespace

// The layout of makeHeader with every view stored (S = V).
std::uint64_t denseFileSize(Resolution res, Codec codec, int depthResolution, int environmentWidth,
                            DepthCodec depthCodec) {
    const std::uint64_t views = std::uint64_t(viewCount(res));
    const AtlasLayout a = chooseAtlasLayout(res, (long long)views);
    const std::uint64_t payload =
        layerByteSize(codec, std::uint64_t(a.tilesPerSide) * std::uint64_t(res.spatial)) * std::uint64_t(a.layers);
    std::uint64_t end = alignUp(kPayloadAlignment + payload) + views * 4;
    if (depthResolution > 0) {
        end = alignUp(end) + views * (depthCodec == DepthCodec::Bc4
                                          ? std::uint64_t(depthResolution / 4) * std::uint64_t(depthResolution / 4) * 8
                                          : std::uint64_t(depthResolution) * std::uint64_t(depthResolution) * 2);
    }
    if (environmentWidth > 0) {
        const std::uint64_t w = std::uint64_t(environmentWidth);
        end = alignUp(end) + w * (w / 2) * 6;
    }
    return end;
}

LightFieldFile parseLightFieldFile(std::span<const std::byte> bytes, const std::string& name) {
    const Header h = decodeHeader(bytes, bytes.size(), name);
    LightFieldFile f = fromHeader(h, name);
    const auto payload = bytes.subspan(h.payloadOffset, h.payloadSize);
    if (kVerifyChecksums && crc32(payload) != h.payloadCrc) fail(name, "payload checksum mismatch (corrupt file)");
    f.payload.assign(payload.begin(), payload.end());
    decodeViewTable(bytes.subspan(h.tableOffset, h.tableSize), h, f, name);
    if (h.depthResolution > 0) {
        const auto depth = bytes.subspan(h.depthOffset, h.depthSize);
        if (kVerifyChecksums && crc32(depth) != h.depthCrc) fail(name, "depth checksum mismatch (corrupt file)");
        decodeDepthBytes(depth, f);
    }
    if (h.environmentWidth > 0) {
        const auto env = bytes.subspan(h.environmentOffset, h.environmentSize);
        if (kVerifyChecksums && crc32(env) != h.environmentCrc) fail(name, "environment checksum mismatch (corrupt file)");
        decodeHalfBytes(env, f.environment);
    }
    return f;
}

LightFieldFile readLightFieldFile(const std::filesystem::path& file) {
    const std::string name = file.string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) fail(name, "no such file");
    const std::uint64_t size = std::filesystem::file_size(file, ec);
    if (ec) fail(name, "cannot read the file size: " + ec.message());
    std::ifstream in(file, std::ios::binary);
    if (!in) fail(name, "cannot open for reading");
    std::array<std::byte, kHeaderSize> head{};
    const std::size_t headHave = static_cast<std::size_t>(std::min<std::uint64_t>(size, kHeaderSize));
    in.read(reinterpret_cast<char*>(head.data()), static_cast<std::streamsize>(headHave));
    if (!in) fail(name, "cannot read the header");
    const Header h = decodeHeader(std::span<const std::byte>(head.data(), headHave), size, name);
    LightFieldFile f = fromHeader(h, name);
    const auto readSection = [&](std::uint64_t offset, std::uint64_t bytes,
                                 std::vector<std::byte>& out, const char* what) {
        out.resize(static_cast<std::size_t>(bytes));
        in.seekg(static_cast<std::streamoff>(offset));
        in.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(bytes));
        if (!in) fail(name, std::string("cannot read the ") + what + " (truncated?)");
    };
    readSection(h.payloadOffset, h.payloadSize, f.payload, "payload");
    if (kVerifyChecksums && crc32(f.payload) != h.payloadCrc) fail(name, "payload checksum mismatch (corrupt file)");
    std::vector<std::byte> table;
    if (h.tableSize > 0) readSection(h.tableOffset, h.tableSize, table, "view table");
    decodeViewTable(table, h, f, name);
    if (h.depthResolution > 0) {
        std::vector<std::byte> depth;
        readSection(h.depthOffset, h.depthSize, depth, "depth section");
        if (kVerifyChecksums && crc32(depth) != h.depthCrc) fail(name, "depth checksum mismatch (corrupt file)");
        decodeDepthBytes(depth, f);
    }
    if (h.environmentWidth > 0) {
        std::vector<std::byte> env;
        readSection(h.environmentOffset, h.environmentSize, env, "environment map");
        if (kVerifyChecksums && crc32(env) != h.environmentCrc) fail(name, "environment checksum mismatch (corrupt file)");
        decodeHalfBytes(env, f.environment);
    }
    return f;
}

std::vector<std::byte> serializeLightFieldFile(const LightFieldFile& lf) {
    const std::vector<std::byte> table = viewTableBytes(lf.viewSlots);
    const std::vector<std::byte> depth = depthBytes(lf);
    const std::vector<std::byte> environment = halfBytes(lf.environment);
    const Header h = makeHeader(lf, table, depth, environment);
    std::vector<std::byte> out(static_cast<std::size_t>(h.fileSize));
    const auto head = encodeHeader(h);
    std::copy(head.begin(), head.end(), out.begin());
    std::copy(lf.payload.begin(), lf.payload.end(), out.begin() + std::ptrdiff_t(h.payloadOffset));
    std::copy(table.begin(), table.end(), out.begin() + std::ptrdiff_t(h.tableOffset));
    std::copy(depth.begin(), depth.end(), out.begin() + std::ptrdiff_t(h.depthOffset));
    std::copy(environment.begin(), environment.end(), out.begin() + std::ptrdiff_t(h.environmentOffset));
    return out;
}

void writeLightFieldFile(const std::filesystem::path& file, const LightFieldFile& lf) {
    const std::vector<std::byte> table = viewTableBytes(lf.viewSlots);
    const std::vector<std::byte> depth = depthBytes(lf);
    const std::vector<std::byte> environment = halfBytes(lf.environment);
    const Header h = makeHeader(lf, table, depth, environment);
    const auto head = encodeHeader(h);
    writeAtomically(file, [&](const std::filesystem::path& temp) {
        std::ofstream out(temp, std::ios::binary | std::ios::trunc);
        if (!out) fail(file.string(), std::string("cannot open for writing: ") + std::strerror(errno));
        std::uint64_t at = 0;
        const std::vector<std::byte> zeros(kPayloadAlignment);
        // Zeros up to `offset`, then the section.
        const auto section = [&](std::uint64_t offset, std::span<const std::byte> bytes) {
            out.write(reinterpret_cast<const char*>(zeros.data()), static_cast<std::streamsize>(offset - at));
            out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
            at = offset + bytes.size();
        };
        section(0, head);
        section(h.payloadOffset, lf.payload);
        section(h.tableOffset, table);
        if (h.depthResolution > 0) section(h.depthOffset, depth);
        if (h.environmentWidth > 0) section(h.environmentOffset, environment);
        out.close();
        if (!out) {
            const int err = errno;
            const std::filesystem::path folder = std::filesystem::absolute(file).parent_path();
            std::error_code ec;
            const auto space = std::filesystem::space(folder, ec);
            const std::uint64_t needed = at;
            if (err == ENOSPC || err == EDQUOT || (!ec && space.available < needed)) {
                fail(file.string(), "cannot write: no space left on the device: the file system of " +
                                        folder.string() + " has " +
                                        (ec ? std::string("an unknown number of") : std::to_string(space.available)) +
                                        " bytes free, the file needs " + std::to_string(needed) +
                                        "; nothing was written (no half-written file is left): free some "
                                        "space and pack again");
            }
            fail(file.string(), std::string("cannot write: ") + (err ? std::strerror(err) : "I/O error") +
                                    "; nothing was written (no half-written file is left)");
        }
    });
}

// ---------------------------------------------------------------------------------------------
// Encoding and decoding

namespace {

float sanitizeColour(float v, float hi) {
    if (!(v > 0.0f)) return 0.0f;  // negative and NaN
    return std::min(v, hi);
}

void putHalf(std::byte* p, float v) {
    const std::uint16_t h = floatToHalf(v);
    p[0] = std::byte(h & 0xffu);
    p[1] = std::byte(h >> 8);
}

float getHalf(const std::byte* p) {
    return halfToFloat(static_cast<std::uint16_t>(std::uint16_t(p[0]) | (std::uint16_t(p[1]) << 8)));
}

// A tile's bytes as rows of its codec's units (texels, or 4x4 blocks for BC1): `rows` rows of
// `rowBytes`, contiguous in a tile buffer, `layerRowBytes` apart in the layer from `first`.
struct TileRows {
    std::size_t rows = 0, rowBytes = 0, layerRowBytes = 0, first = 0;
};

TileRows tileRows(const LightFieldFile& f, TileLocation t) {
    const std::size_t w = std::size_t(f.res.spatial), side = std::size_t(f.layerSize());
    if (isBlockCodec(f.codec)) {
        return {w / 4, w / 4 * 8, side / 4 * 8, (std::size_t(t.y0) / 4 * (side / 4) + std::size_t(t.x0) / 4) * 8};
    }
    const std::size_t texel = f.codec == Codec::Rgba8 ? 4 : 8;
    return {w, w * texel, side * texel, (std::size_t(t.y0) * side + std::size_t(t.x0)) * texel};
}

std::size_t tileBytes(Codec codec, int w) { return std::size_t(layerByteSize(codec, std::uint64_t(w))); }

// Encodes a W x W view into a contiguous tile of its codec.
void encodeTile(Codec codec, int w, std::span<const glm::vec4> px, Bc1Encoder bc1,
                const TexelCurve& curve, std::byte* out) {
    switch (codec) {
        case Codec::Rgba8:
            for (std::size_t p = 0; p < px.size(); ++p) {
                const glm::vec4& v = px[p];
                out[4 * p + 0] = std::byte(curve.encode8(v.r));
                out[4 * p + 1] = std::byte(curve.encode8(v.g));
                out[4 * p + 2] = std::byte(curve.encode8(v.b));
                out[4 * p + 3] = std::byte(unorm8(v.a));
            }
            break;
        case Codec::Rgba16f:
            for (std::size_t p = 0; p < px.size(); ++p) {
                const glm::vec4& v = px[p];
                for (int c = 0; c < 3; ++c) putHalf(out + 8 * p + 2 * std::size_t(c), sanitizeColour(v[c], 65504.0f));
                putHalf(out + 8 * p + 6, sanitizeColour(v.a, 1.0f));
            }
            break;
        case Codec::Bc1: {
            std::uint8_t rgba[64];
            for (int by = 0; by < w / 4; ++by) {
                for (int bx = 0; bx < w / 4; ++bx) {
                    for (int r = 0; r < 4; ++r) {
                        for (int c = 0; c < 4; ++c) {
                            const glm::vec4& v = px[std::size_t(4 * by + r) * std::size_t(w) +
                                                    std::size_t(4 * bx + c)];
                            std::uint8_t* o = rgba + 4 * (4 * r + c);
                            o[0] = curve.encode8(v.r);
                            o[1] = curve.encode8(v.g);
                            o[2] = curve.encode8(v.b);
                            o[3] = unorm8(v.a);
                        }
                    }
                    const std::size_t block = std::size_t(by) * std::size_t(w / 4) + std::size_t(bx);
                    encodeBc1Block(rgba, reinterpret_cast<std::uint8_t*>(out + block * 8), bc1);
                }
            }
            break;
        }
    }
}

// Decodes a contiguous tile of its codec into W x W pixels.
void decodeTile(Codec codec, int w, const std::byte* in, const TexelCurve& curve,
                std::span<glm::vec4> out) {
    switch (codec) {
        case Codec::Rgba8:
            for (std::size_t p = 0; p < out.size(); ++p) {
                const std::byte* t = in + 4 * p;
                out[p] = glm::vec4(curve.decode8(std::uint8_t(t[0])),
                                   curve.decode8(std::uint8_t(t[1])),
                                   curve.decode8(std::uint8_t(t[2])), float(t[3]) / 255.0f);
            }
            break;
        case Codec::Rgba16f:
            for (std::size_t p = 0; p < out.size(); ++p) {
                const std::byte* t = in + 8 * p;
                out[p] = glm::vec4(getHalf(t), getHalf(t + 2), getHalf(t + 4), getHalf(t + 6));
            }
            break;
        case Codec::Bc1: {
            std::uint8_t rgba[64];
            for (int by = 0; by < w / 4; ++by) {
                for (int bx = 0; bx < w / 4; ++bx) {
                    const std::size_t block = std::size_t(by) * std::size_t(w / 4) + std::size_t(bx);
                    decodeBc1Block(reinterpret_cast<const std::uint8_t*>(in + block * 8), rgba);
                    for (int r = 0; r < 4; ++r) {
                        for (int c = 0; c < 4; ++c) {
                            const std::uint8_t* p = rgba + 4 * (4 * r + c);
                            out[std::size_t(4 * by + r) * std::size_t(w) + std::size_t(4 * bx + c)] =
                                glm::vec4(curve.decode8(p[0]), curve.decode8(p[1]),
                                          curve.decode8(p[2]), float(p[3]) / 255.0f);
                        }
                    }
                }
            }
            break;
        }
    }
}

// The nearest distance among the pixels of depth texel (x, y), div x div pixels of a w x w
// view; infinity where none hits (NaN and negatives count as nothing hit).
float nearestInTexel(std::span<const float> d, int w, int div, int x, int y) {
    float m = std::numeric_limits<float>::infinity();
    for (int yy = 0; yy < div; ++yy) {
        for (int xx = 0; xx < div; ++xx) {
            const float v = d[std::size_t(y * div + yy) * std::size_t(w) + std::size_t(x * div + xx)];
            if (v >= 0.0f && v < m) m = v;
        }
    }
    return m;
}

void encodeDepth(int w, int dr, std::span<const float> d, std::uint16_t* out) {
    for (int y = 0; y < dr; ++y) {
        for (int x = 0; x < dr; ++x) {
            out[std::size_t(y) * std::size_t(dr) + std::size_t(x)] = floatToHalf(nearestInTexel(d, w, w / dr, x, y));
        }
    }
}

// BC4 depth: the nearest distance of each depth texel's pixels (encodeDepth's minimum) as a
// fraction of the texel's ray length, clamped to [0, 1] (a surface beyond the exit face reads
// as on it); -1 where nothing is hit.
void depthFractions(const Box& box, Resolution res, const ViewId& v, int w, int dr,
                    std::span<const float> d, float* out) {
    for (int y = 0; y < dr; ++y) {
        for (int x = 0; x < dr; ++x) {
            const float m = nearestInTexel(d, w, w / dr, x, y);
            out[std::size_t(y) * std::size_t(dr) + std::size_t(x)] =
                std::isfinite(m) ? float(std::clamp(double(m) / depthTexelRayLength(box, res, v, x, y, dr), 0.0, 1.0))
                                 : -1.0f;
        }
    }
}

// BC4 codes of fractions (depthFractions) in the range [lo, hi], then the view's blocks.
void encodeDepthBc4(int dr, const float* q, float lo, float hi, std::uint8_t* blocks) {
    const double scale = hi > lo ? 254.0 / (double(hi) - double(lo)) : 0.0;
    std::uint8_t codes[16];
    for (int by = 0; by < dr / 4; ++by) {
        for (int bx = 0; bx < dr / 4; ++bx) {
            for (int r = 0; r < 4; ++r) {
                for (int c = 0; c < 4; ++c) {
                    const float v = q[std::size_t(4 * by + r) * std::size_t(dr) + std::size_t(4 * bx + c)];
                    codes[4 * r + c] = v < 0.0f ? 0
                                                : std::uint8_t(1 + std::clamp(std::lround((double(v) - lo) * scale), 0L, 254L));
                }
            }
            encodeBc4Block(codes, blocks + (std::size_t(by) * std::size_t(dr / 4) + std::size_t(bx)) * 8);
        }
    }
}

// Empty: every value is 0 after any codec's clamp (!(v > 0) is what each of them stores as
// 0) and no depth is finite (encodeDepth's test), so the view reads back exactly as nothing.
bool isEmptyView(std::span<const glm::vec4> rgba, std::span<const float> depth) {
    for (const glm::vec4& v : rgba) {
        if (v.r > 0.0f || v.g > 0.0f || v.b > 0.0f || v.a > 0.0f) return false;
    }
    for (float d : depth) {
        if (d >= 0.0f && d < std::numeric_limits<float>::infinity()) return false;
    }
    return true;
}

}  // namespace

LightFieldFile encodeViews(const Box& box, Resolution res, const EncodeOptions& options,
                           const ViewSource& source) {
    const AtlasLayout dense = chooseAtlasLayout(res, viewCount(res));
    if (isBlockCodec(options.codec) && res.spatial % 4 != 0) {
        throw Error("spatial resolution " + std::to_string(res.spatial) +
                    " is not a multiple of 4, which " + std::string(codecName(options.codec)) +
                    " needs (4x4 blocks)");
    }
    const int div = options.depthDivisor;
    if (div != 0 && div != 1 && div != 2 && div != 4) {
        throw Error("depth divisor must be 0 (none), 1, 2 or 4");
    }
    if (div > 1 && res.spatial % div != 0) {
        throw Error("spatial resolution " + std::to_string(res.spatial) +
                    " is not divisible by the depth divisor " + std::to_string(div));
    }
    const bool bc4 = div > 0 && options.depthCodec == DepthCodec::Bc4;
    if (bc4 && (res.spatial / div) % 4 != 0) {
        throw Error("bc4 depth of " + std::to_string(res.spatial / div) +
                    " texels per view side is not a multiple of 4 (4x4 blocks)");
    }
    // The worst case, every view stored, must fit: the views are encoded before it is known
    // how many are empty.
    const std::uint64_t payloadBytes =
        layerByteSize(options.codec, std::uint64_t(dense.tilesPerSide) * std::uint64_t(res.spatial)) *
        std::uint64_t(dense.layers);
    const long pages = ::sysconf(_SC_PHYS_PAGES), pageSize = ::sysconf(_SC_PAGE_SIZE);
    if (pages > 0 && pageSize > 0 &&
        payloadBytes > std::uint64_t(pages) / 10 * 9 * std::uint64_t(pageSize)) {
        throw Error("the packed light field needs " + std::to_string(payloadBytes >> 20) +
                    " MiB of memory, more than 90% of this machine's " +
                    std::to_string((std::uint64_t(pages) * std::uint64_t(pageSize)) >> 20) +
                    " MiB; use a smaller N or W, or bc1");
    }
    if (options.colourEncoding == ColourEncoding::Log2 && options.codec == Codec::Rgba16f) {
        throw Error("the log2 colour encoding is for rgba8 and bc1; rgba16f stays linear");
    }
    const TexelCurve curve = options.colourEncoding == ColourEncoding::Log2
                                 ? TexelCurve::log2(options.log2Range)
                                 : TexelCurve::srgb();
    const int views = viewCount(res);
    const int w = res.spatial;
    const std::size_t w2 = std::size_t(w) * std::size_t(w);
    const int dr = div > 0 ? w / div : 0;
    const std::size_t d2 = std::size_t(dr) * std::size_t(dr);
    // Pass 1: every captured view into its own tile (the slots depend on which are empty).
    struct EncodedView {
        std::uint32_t state = kEmptyView;  // kEmptyView, kMissingView, or 0 for stored
        std::vector<std::byte> tile;
        std::vector<std::uint16_t> depth;
        std::vector<float> fraction;  // bc4: depthFractions
    };
    std::vector<EncodedView> encoded(static_cast<std::size_t>(views));
    parallelFor(views, [&](int g) {
        EncodedView& e = encoded[std::size_t(g)];
        if (options.captured && !options.captured(g)) {
            e.state = kMissingView;
            return;
        }
        thread_local std::vector<glm::vec4> rgba;
        thread_local std::vector<float> depth;
        rgba.assign(w2, glm::vec4(0.0f));
        depth.assign(div > 0 ? w2 : 0, std::numeric_limits<float>::infinity());
        source(g, rgba, depth);
        if (isEmptyView(rgba, depth)) return;
        e.state = 0;
        e.tile.resize(tileBytes(options.codec, w));
        encodeTile(options.codec, w, rgba, options.bc1, curve, e.tile.data());
        if (bc4) {
            e.fraction.resize(d2);
            depthFractions(box, res, viewOfGlobalIndex(g, res), w, dr, depth, e.fraction.data());
        } else if (div > 0) {
            e.depth.resize(d2);
            encodeDepth(w, dr, depth, e.depth.data());
        }
    }, options.threads);
    // BC4: the range of the fractions over every view.
    float lo = 1.0f, hi = 0.0f;
    for (const EncodedView& e : encoded) {
        for (float q : e.fraction) {
            if (q < 0.0f) continue;
            lo = std::min(lo, q);
            hi = std::max(hi, q);
        }
    }
    if (lo > hi) lo = 0.0f, hi = 1.0f;  // nothing hit anywhere

    LightFieldFile f;
    f.box = box;
    f.res = res;
    f.codec = options.codec;
    f.depthResolution = dr;
    f.depthCodec = bc4 ? DepthCodec::Bc4 : DepthCodec::Half;
    if (bc4) f.depthRange = {lo, hi};
    f.colourEncoding = options.colourEncoding;
    if (f.colourEncoding == ColourEncoding::Log2) f.log2Range = options.log2Range;
    f.viewSlots.resize(std::size_t(views));
    std::uint32_t stored = 0;
    for (int g = 0; g < views; ++g) {
        const std::uint32_t s = encoded[std::size_t(g)].state;
        f.viewSlots[std::size_t(g)] = s == 0 ? stored++ : s;
    }
    const AtlasLayout layout = chooseAtlasLayout(res, stored);
    f.tilesPerSide = layout.tilesPerSide;
    f.layers = layout.layers;
    f.layerBytes = static_cast<std::size_t>(layerByteSize(options.codec, std::uint64_t(f.layerSize())));
    f.payload.assign(f.layerBytes * std::size_t(f.layers), std::byte{0});
    const std::size_t blockBytes = bc4 ? d2 / 2 : 0;  // (dr / 4)^2 blocks of 8 bytes
    if (bc4) {
        f.depthBlocks.resize(std::size_t(stored) * blockBytes);
    } else {
        f.depth.resize(std::size_t(stored) * d2);
    }
    // Pass 2: each stored tile into its slot's place in the atlas, its depth at its slot.
    parallelFor(views, [&](int g) {
        EncodedView& e = encoded[std::size_t(g)];
        if (f.viewState(g) != ViewState::Stored) return;
        const TileLocation t = f.tile(g);
        const TileRows r = tileRows(f, t);
        std::byte* layer = f.layer(t.layer).data() + r.first;
        for (std::size_t row = 0; row < r.rows; ++row) {
            std::copy_n(e.tile.data() + row * r.rowBytes, r.rowBytes, layer + row * r.layerRowBytes);
        }
        if (bc4) {
            encodeDepthBc4(dr, e.fraction.data(), lo, hi,
                           f.depthBlocks.data() + std::size_t(f.viewSlots[std::size_t(g)]) * blockBytes);
        } else {
            std::copy(e.depth.begin(), e.depth.end(),
                      f.depth.begin() + std::ptrdiff_t(f.viewSlots[std::size_t(g)] * d2));
        }
        e = EncodedView{};
    }, options.threads);
    return f;
}

LightFieldFile encodeLightField(const LightField& lf, Codec codec, int threads,
                                DepthCodec depthCodec, ColourEncoding colourEncoding,
                                Log2Range log2Range) {
    EncodeOptions options;
    options.codec = codec;
    options.colourEncoding = colourEncoding;
    options.log2Range = log2Range;
    options.depthCodec = depthCodec;
    options.threads = threads;
    options.depthDivisor = lf.hasDepth() ? lf.spatial() / lf.depthResolution() : 0;
    const Resolution res = lf.resolution();
    const int w = lf.spatial(), div = options.depthDivisor;
    options.captured = [&](int g) { return lf.viewState(viewOfGlobalIndex(g, res)) != ViewState::Missing; };
    return encodeViews(lf.box(), lf.resolution(), options,
                       [&](int g, std::span<glm::vec4> rgba, std::span<float> depth) {
                           const ViewId v = viewOfGlobalIndex(g, res);
                           const auto view = lf.view(v);
                           std::copy(view.begin(), view.end(), rgba.begin());
                           if (div == 0) return;
                           // Each depth texel stands for its div x div pixels.
                           const auto d = lf.viewDepth(v);
                           for (int y = 0; y < w; ++y) {
                               for (int x = 0; x < w; ++x) {
                                   depth[std::size_t(y) * std::size_t(w) + std::size_t(x)] =
                                       d[std::size_t(y / div) * std::size_t(w / div) + std::size_t(x / div)];
                               }
                           }
                       });
}

TexelCurve LightFieldFile::texelCurve() const {
    return colourEncoding == ColourEncoding::Log2 ? TexelCurve::log2(log2Range)
                                                  : TexelCurve::srgb();
}

void decodeView(const LightFieldFile& f, int g, std::span<glm::vec4> out) {
    if (f.viewState(g) != ViewState::Stored) {
        std::fill(out.begin(), out.end(), glm::vec4(0.0f));
        return;
    }
    const TileRows r = tileRows(f, f.tile(g));
    const std::byte* layer = f.layer(f.tile(g).layer).data() + r.first;
    thread_local std::vector<std::byte> tile;
    tile.resize(r.rows * r.rowBytes);
    for (std::size_t row = 0; row < r.rows; ++row) {
        std::copy_n(layer + row * r.layerRowBytes, r.rowBytes, tile.data() + row * r.rowBytes);
    }
    decodeTile(f.codec, f.res.spatial, tile.data(), f.texelCurve(), out);
}

LightField decodeLightField(const LightFieldFile& f, int threads) {
    LightField lf(f.box, f.res);
    for (int g = 0; g < f.views(); ++g) {
        if (f.viewState(g) != ViewState::Stored) lf.setViewState(viewOfGlobalIndex(g, f.res), f.viewState(g));
    }
    if (f.depthResolution > 0) lf.allocateDepth(f.depthResolution);  // +inf: nothing hit
    parallelFor(f.views(), [&](int g) {
        const ViewId v = viewOfGlobalIndex(g, f.res);
        decodeView(f, g, lf.view(v));
        if (f.depthResolution == 0) return;
        decodeViewDepth(f, g, lf.viewDepth(v));
    }, threads);
    return lf;
}

void decodeViewDepth(const LightFieldFile& f, int g, std::span<float> out) {
    std::fill(out.begin(), out.end(), std::numeric_limits<float>::infinity());
    if (f.depthCodec == DepthCodec::Half) {
        const auto in = f.viewDepth(g);  // empty for empty and missing views
        for (std::size_t k = 0; k < in.size(); ++k) out[k] = halfToFloat(in[k]);
        return;
    }
    const auto blocks = f.viewDepthBlocks(g);
    if (blocks.empty()) return;
    const int d = f.depthResolution;
    const ViewId v = viewOfGlobalIndex(g, f.res);
    const double lo = f.depthRange[0], step = (double(f.depthRange[1]) - lo) / 254.0;
    float codes[16];
    for (int by = 0; by < d / 4; ++by) {
        for (int bx = 0; bx < d / 4; ++bx) {
            decodeBc4Block(blocks.data() + (std::size_t(by) * std::size_t(d / 4) + std::size_t(bx)) * 8, codes);
            for (int r = 0; r < 4; ++r) {
                for (int c = 0; c < 4; ++c) {
                    const float code = codes[4 * r + c];
                    if (code == 0.0f) continue;  // nothing hit
                    const int x = 4 * bx + c, y = 4 * by + r;
                    out[std::size_t(y) * std::size_t(d) + std::size_t(x)] =
                        float((lo + (double(code) - 1.0) * step) * depthTexelRayLength(f.box, f.res, v, x, y, d));
                }
            }
        }
    }
}

std::vector<float> decodeDepth(const LightFieldFile& f) {
    const std::size_t d2 = std::size_t(f.depthResolution) * std::size_t(f.depthResolution);
    std::vector<float> out(std::size_t(f.views()) * d2, std::numeric_limits<float>::infinity());
    for (int g = 0; g < f.views(); ++g) {
        decodeViewDepth(f, g, std::span<float>(out).subspan(std::size_t(g) * d2, d2));
    }
    return out;
}

EnvironmentMap decodeEnvironment(const LightFieldFile& f) {
    EnvironmentMap map;
    map.width = f.environmentWidth;
    map.height = f.environmentHeight();
    map.texels.resize(f.environment.size() / 3);
    for (std::size_t k = 0; k < map.texels.size(); ++k) {
        for (std::size_t c = 0; c < 3; ++c) map.texels[k][int(c)] = halfToFloat(f.environment[3 * k + c]);
    }
    return map;
}

void setEnvironment(LightFieldFile& f, const EnvironmentMap& map) {
    if (map.width < kMinEnvironmentWidth || map.width % 2 != 0 || map.width > kMaxEnvironmentWidth ||
        map.height * 2 != map.width ||
        map.texels.size() != std::size_t(map.width) * std::size_t(map.height)) {
        throw Error("environment map " + std::to_string(map.width) + "x" + std::to_string(map.height) +
                    " is not W x W/2 with W even, " + std::to_string(kMinEnvironmentWidth) + ".." +
                    std::to_string(kMaxEnvironmentWidth));
    }
    f.environmentWidth = map.width;
    f.environment.resize(map.texels.size() * 3);
    for (std::size_t k = 0; k < map.texels.size(); ++k) {
        for (std::size_t c = 0; c < 3; ++c) {
            f.environment[3 * k + c] = floatToHalf(sanitizeColour(map.texels[k][int(c)], 65504.0f));
        }
    }
}

}  // namespace cslf
