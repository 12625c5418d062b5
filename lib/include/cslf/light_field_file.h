// The .cslf file: a packed light field in the GPU's layout (docs/format.md is the byte-level
// description). All 30 N^2 views sit in one 2D texture array of square atlas layers of
// T x T tiles; view g = pair N^2 + j N + i is tile g % T^2 of layer g / T^2, at tile column
// k % T and tile row k / T. Layer rows are stored from row 0 (t smallest) upward, as
// glTexImage3D / glCompressedTexSubImage3D take them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "cslf/block_codec.h"
#include "cslf/box.h"
#include "cslf/light_field.h"
#include "cslf/sample_grid.h"

namespace cslf {

// Texel encodings of the payload; the numbers are the values stored in the file.
enum class Codec : std::uint32_t {
    Rgba8 = 1,    // GL_SRGB8_ALPHA8: sRGB-encoded premultiplied RGB + linear alpha, 4 B/texel
    Bc1 = 2,      // GL_COMPRESSED_SRGB_ALPHA_S3TC_DXT1_EXT: 8 B per 4x4 block, 1-bit alpha
    Rgba16f = 3,  // GL_RGBA16F: linear premultiplied half floats (HDR kept), 8 B/texel
};
std::string_view codecName(Codec c);
std::optional<Codec> parseCodec(std::string_view name);  // "rgba8", "bc1", "rgba16f"
bool isBlockCodec(Codec c);

inline constexpr std::uint32_t kLightFieldFileVersion = 1;
inline constexpr int kMaxLayerSize = 8192;   // texels per layer side (GL_MAX_TEXTURE_SIZE)
inline constexpr int kMaxLayers = 2048;      // GL_MAX_ARRAY_TEXTURE_LAYERS
inline constexpr int kMaxAngular = 1024;     // N
inline constexpr std::size_t kPayloadAlignment = 4096;

// Global view index of sample (i, j) of face pair `pair`: pair N^2 + j N + i.
constexpr int globalViewIndex(int pair, int i, int j, int angular) {
    return (pair * angular + j) * angular + i;
}
// The view with global index g.
constexpr ViewId viewOfGlobalIndex(int g, int angular) {
    const int pair = g / (angular * angular), r = g % (angular * angular);
    const FacePair fp = facePairOf(pair);
    return {fp.m, r % angular, r / angular, fp.n};
}
constexpr int viewCount(Resolution res) { return kFacePairCount * res.angular * res.angular; }

struct AtlasLayout {
    int tilesPerSide = 0;  // T
    int layers = 0;        // L
};
// T = min(ceil(sqrt(30 N^2)), floor(8192 / W)), L = ceil(30 N^2 / T^2). Throws Error when W is
// over 8192 or L would be over 2048.
AtlasLayout chooseAtlasLayout(Resolution res);

// Bytes of one layer of `size` x `size` texels in a codec.
std::uint64_t layerByteSize(Codec codec, std::uint64_t size);

struct TileLocation {
    int layer = 0;
    int x0 = 0;  // first texel column of the view in the layer
    int y0 = 0;  // first texel row
};

struct LightFieldFile {
    Box box;
    Resolution res;
    Codec codec = Codec::Bc1;
    int tilesPerSide = 0;  // T
    int layers = 0;        // L
    std::size_t layerBytes = 0;
    std::vector<std::byte> payload;  // layers * layerBytes: layer 0, then layer 1, ...
    // Depth: distance along the ray per view, as half floats (+inf: nothing hit), at
    // depthResolution x depthResolution per view (W, W/2 or W/4; 0: no depth), in view order
    // g, each view row-major with row 0 at t smallest.
    int depthResolution = 0;
    std::vector<std::uint16_t> depth;

    int layerSize() const { return tilesPerSide * res.spatial; }  // texels per layer side
    int views() const { return viewCount(res); }
    std::span<const std::byte> layer(int l) const;
    std::span<std::byte> layer(int l);
    TileLocation tile(int g) const;
    std::span<const std::uint16_t> viewDepth(int g) const;  // empty without depth
};

// Reads and validates a file: every size is checked against the file size before anything
// is allocated, and every section against its CRC-32. Throws Error naming the file.
LightFieldFile readLightFieldFile(const std::filesystem::path& file);
// The same from bytes in memory; `name` is used in messages.
LightFieldFile parseLightFieldFile(std::span<const std::byte> bytes, const std::string& name);

// Writes atomically (temporary name, then rename). Throws Error naming the file.
void writeLightFieldFile(const std::filesystem::path& file, const LightFieldFile& lf);
// The exact bytes writeLightFieldFile writes.
std::vector<std::byte> serializeLightFieldFile(const LightFieldFile& lf);

struct EncodeOptions {
    Codec codec = Codec::Bc1;
    int threads = 0;  // 0: all hardware threads
    Bc1Encoder bc1 = Bc1Encoder::Squish;
    int depthDivisor = 0;  // 0: no depth; 1, 2 or 4: depth at W / divisor (min over blocks)
};

// Fills one view g: rgba gets W*W pixels, row-major, row 0 at t smallest, premultiplied
// linear; depth (empty when no depth is wanted) gets W*W distances. Called from several
// threads at once, each g exactly once.
using ViewSource = std::function<void(int g, std::span<glm::vec4> rgba, std::span<float> depth)>;

// Packs views into the atlas; the layout comes from chooseAtlasLayout. Values are clamped to
// the codec's range (negative to 0; rgba8/bc1 to [0, 1]; rgba16f to +-65504); a NaN is
// stored as 0. Throws Error for a resolution the layout or codec cannot hold.
LightFieldFile encodeViews(const Box& box, Resolution res, const EncodeOptions& options,
                           const ViewSource& source);
LightFieldFile encodeLightField(const LightField& lf, Codec codec, int threads = 0);

// CPU decode: linear premultiplied RGBA (sRGB-decoded for rgba8 and bc1), what a GL sampler
// returns for each texel.
LightField decodeLightField(const LightFieldFile& file, int threads = 0);
// Depth as floats, view g at g * depthResolution^2; empty without depth.
std::vector<float> decodeDepth(const LightFieldFile& file);
// Decodes one view (W*W pixels) into out.
void decodeView(const LightFieldFile& file, int g, std::span<glm::vec4> out);


}  // namespace cslf
