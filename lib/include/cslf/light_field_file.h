// The .cslf file: a packed light field in the GPU's layout (docs/format.md is the byte-level
// description). The S stored views sit in one 2D texture array of square atlas layers of
// T x T tiles; a view table maps every view g (sample_grid.h) to its slot k (stored
// views in increasing g), or marks it empty or missing. Slot k is tile k % T^2 of layer
// k / T^2, at tile column k % T and tile row k / T. Layer rows are stored from row 0
// (t smallest) upward, as glTexImage3D / glCompressedTexSubImage3D take them.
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

#include "cslf/baked_view.h"
#include "cslf/block_codec.h"
#include "cslf/box.h"
#include "cslf/camera.h"
#include "cslf/colour_encoding.h"
#include "cslf/colour_origin.h"
#include "cslf/colour_settings.h"
#include "cslf/environment_map.h"
#include "cslf/light_field.h"
#include "cslf/limits.h"
#include "cslf/sample_grid.h"
#include "cslf/shader_interface.h"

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

inline constexpr std::uint32_t kLightFieldFileVersion = 8;  // versions 1 to 7 are still read
inline constexpr std::size_t kPayloadAlignment = 4096;

// View indices and counts: sample_grid.h.

// View table entries that are not slots (docs/format.md): kEmptyView and kMissingView of
// cslf/shader_interface.h.

// Encodings of the depth section; the numbers are the values stored in the file.
enum class DepthCodec : std::uint32_t {
    Half = 1,  // binary16 distances in metres (+inf: nothing hit), 2 B/texel
    // BC4 (RGTC1) blocks of the distance as a fraction of the texel's ray to its exit face,
    // code 0 = nothing hit (docs/format.md, version 4), 0.5 B/texel; D a multiple of 4.
    Bc4 = 2,
};
std::string_view depthCodecName(DepthCodec c);  // "half", "bc4"

// How a light field's depth is stored, by cslf-pack's --depth names: full, half, quarter
// (binary16 at W, W/2, W/4), bc4, bc4-half (BC4 blocks at W, W/2); nothing for another name.
struct DepthStorage {
    int divisor = 1;  // depth at W / divisor
    DepthCodec codec = DepthCodec::Half;
};
std::optional<DepthStorage> parseDepthStorage(std::string_view name);

struct AtlasLayout {
    int tilesPerSide = 0;  // T
    int layers = 0;        // L
};
// For `tiles` stored views (0 counts as 1: a GL texture cannot be empty):
// T = min(ceil(sqrt(tiles)), floor(8192 / W)), L = ceil(tiles / T^2). Throws Error when N or
// W is out of range or L would be over 2048.
AtlasLayout chooseAtlasLayout(Resolution res, long long tiles);

// Bytes of one layer of `size` x `size` texels in a codec.
std::uint64_t layerByteSize(Codec codec, std::uint64_t size);

// Bytes of the file of a light field with every view stored (and the same environment map and
// baked view lattice edge, 0: none): what empty and missing views save against.
std::uint64_t denseFileSize(Resolution res, Codec codec, int depthResolution,
                            int environmentWidth = 0, DepthCodec depthCodec = DepthCodec::Half,
                            int bakedViewEdge = 0);

struct TileLocation {
    int layer = 0;
    int x0 = 0;  // first texel column of the view in the layer
    int y0 = 0;  // first texel row
};

struct LightFieldFile {
    std::uint32_t formatVersion = kLightFieldFileVersion;  // of the file it was read from
    Box box;
    Resolution res;
    Codec codec = Codec::Bc1;
    int tilesPerSide = 0;  // T
    int layers = 0;        // L
    std::size_t layerBytes = 0;
    std::vector<std::byte> payload;  // layers * layerBytes: layer 0, then layer 1, ...
    // Per view g: its slot (0, 1, ... in increasing g), kEmptyView or kMissingView.
    std::vector<std::uint32_t> viewSlots;
    // Depth: distance along the ray per stored view, as half floats (+inf: nothing hit), at
    // depthResolution x depthResolution per view (W, W/2 or W/4; 0: no depth), in slot order,
    // each view row-major with row 0 at t smallest.
    int depthResolution = 0;
    DepthCodec depthCodec = DepthCodec::Half;
    std::vector<std::uint16_t> depth;  // DepthCodec::Half
    // DepthCodec::Bc4 (version 4): per stored view (D/4)^2 BC4 blocks of 8 bytes, row-major
    // (block row 0 at t smallest), in slot order. Code c >= 1 of a texel is the fraction
    // q = depthRange[0] + (c - 1) (depthRange[1] - depthRange[0]) / 254 of the distance from
    // the view's sample point to the texel centre's point on the exit face; 0: nothing hit.
    std::vector<std::uint8_t> depthBlocks;
    glm::vec2 depthRange{0.0f, 1.0f};
    // Linear RGB of rays that hit nothing: the scene's world colour (0 when unknown).
    glm::vec3 background{0.0f};
    // The world as an equirectangular environment map (environment_map.h): RGB binary16 per
    // texel, row 0 at v smallest, environmentWidth x environmentWidth / 2 texels; width 0:
    // none, the background colour stands for the world (version 3).
    int environmentWidth = 0;
    std::vector<std::uint16_t> environment;
    // The scene's active camera when it was captured, for players to start from (version 5;
    // none in older files and captures without a perspective scene camera).
    std::optional<Camera> sceneCamera;
    // How rgba8 / bc1 codes map to colour (version 6; sRGB in older files and rgba16f).
    ColourEncoding colourEncoding = ColourEncoding::Srgb;
    Log2Range log2Range;  // ColourEncoding::Log2
    // The scene's colour management as Blender showed its render (version 6; none in older
    // files and captures without it: shown as Standard).
    std::optional<ColourSettings> colour;
    // Which OpenColorIO config those names are of, and the Blender build (version 7; none in
    // older files and captures that do not record it).
    std::optional<ColourOrigin> colourOrigin;
    // The recorded view transform baked into a table, where the capture found that an older
    // OpenColorIO cannot build it (version 8; none otherwise: cslf/baked_view.h).
    std::optional<BakedView> bakedView;

    TexelCurve texelCurve() const;  // of rgba8 / bc1 codes
    int environmentHeight() const { return environmentWidth / 2; }
    int layerSize() const { return tilesPerSide * res.spatial; }  // texels per layer side
    int views() const { return viewCount(res); }
    int storedViews() const;  // S
    ViewState viewState(int g) const;
    std::span<const std::byte> layer(int l) const;
    std::span<std::byte> layer(int l);
    TileLocation tile(int g) const;  // of a stored view g: the tile of its slot
    std::span<const std::uint16_t> viewDepth(int g) const;  // empty without depth or stored view
    std::span<const std::uint8_t> viewDepthBlocks(int g) const;  // Bc4: the same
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
    DepthCodec depthCodec = DepthCodec::Half;  // Bc4: W / divisor must be a multiple of 4
    // Whether view g was captured; a view it says no to is stored as missing and its source
    // never asked. Unset: every view was captured.
    std::function<bool(int g)> captured;
    // rgba8 / bc1 colour codes (colour_encoding.h); Log2 is refused for rgba16f.
    ColourEncoding colourEncoding = ColourEncoding::Srgb;
    Log2Range log2Range;
};

// Fills one view g: rgba gets W*W pixels, row-major, row 0 at t smallest, premultiplied
// linear; depth (empty when no depth is wanted) gets W*W distances. Called from several
// threads at once, each captured g exactly once.
using ViewSource = std::function<void(int g, std::span<glm::vec4> rgba, std::span<float> depth)>;

// Packs views into the atlas; the layout comes from chooseAtlasLayout for the stored views.
// Values are clamped to the codec's range (negative to 0; rgba8/bc1 to [0, 1], or to the
// log2 range's white; rgba16f to +-65504); a NaN is stored as 0.
// A view whose every value is 0 after that clamp and whose
// depth is +inf everywhere is empty: not stored. Throws Error for a resolution the layout or
// codec cannot hold.
LightFieldFile encodeViews(const Box& box, Resolution res, const EncodeOptions& options,
                           const ViewSource& source);
// Missing views of lf stay missing.
LightFieldFile encodeLightField(const LightField& lf, Codec codec, int threads = 0,
                                DepthCodec depthCodec = DepthCodec::Half,
                                ColourEncoding colourEncoding = ColourEncoding::Srgb,
                                Log2Range log2Range = {});

// CPU decode: linear premultiplied RGBA (rgba8 and bc1 codes through the file's curve), what
// the shader decodes from each texel before it interpolates;
// empty and missing views are zeros and carry their ViewState.
LightField decodeLightField(const LightFieldFile& file, int threads = 0);
// Depth as floats for every view, view g at g * depthResolution^2 (+inf for empty and missing
// views); empty without depth. BC4 depth decodes to q times the texel's ray length (metres).
std::vector<float> decodeDepth(const LightFieldFile& file);
// One view's depth, D x D floats (+inf: nothing hit; all +inf for empty and missing views).
void decodeViewDepth(const LightFieldFile& file, int g, std::span<float> out);
// Length of the ray from view (m, i, j, n)'s sample point to the centre of depth texel (x, y)
// of a D x D map on face n: what BC4 depth fractions are fractions of.
double depthTexelRayLength(const Box& box, Resolution res, const ViewId& v, int x, int y, int d);
// The file's environment map as floats, what a GL sampler of its RGB16F texture returns
// (empty when it has none).
EnvironmentMap decodeEnvironment(const LightFieldFile& file);
// Stores an environment map in the file (binary16; negative and NaN as 0, above 65504 as
// 65504). Throws Error unless its width is even, kMinEnvironmentWidth..kMaxEnvironmentWidth
// (cslf/limits.h), and its height half the width.
void setEnvironment(LightFieldFile& file, const EnvironmentMap& map);

// Decodes one view (W*W pixels) into out; zeros for an empty or missing view.
void decodeView(const LightFieldFile& file, int g, std::span<glm::vec4> out);

}  // namespace cslf
