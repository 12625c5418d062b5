#include "cslf/light_field_file.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include <unistd.h>

#include "cslf/atomic_file.h"
#include "cslf/error.h"
#include "cslf/parallel.h"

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

AtlasLayout chooseAtlasLayout(Resolution res) {
    if (res.angular < 1 || res.angular > kMaxAngular) {
        throw Error("angular resolution " + std::to_string(res.angular) + " is outside 1.." +
                    std::to_string(kMaxAngular));
    }
    if (res.spatial < 1 || res.spatial > kMaxLayerSize) {
        throw Error("spatial resolution " + std::to_string(res.spatial) + " is outside 1.." +
                    std::to_string(kMaxLayerSize) + " (a view must fit one texture layer)");
    }
    const long long views = viewCount(res);
    long long side = static_cast<long long>(std::ceil(std::sqrt(double(views))));
    while (side * side < views) ++side;
    while (side > 1 && (side - 1) * (side - 1) >= views) --side;
    const long long tiles = std::min<long long>(side, kMaxLayerSize / res.spatial);
    const long long layers = (views + tiles * tiles - 1) / (tiles * tiles);
    if (layers > kMaxLayers) {
        throw Error("light field of " + std::to_string(views) + " views of " +
                    std::to_string(res.spatial) + "x" + std::to_string(res.spatial) +
                    " needs " + std::to_string(layers) + " texture layers, more than " +
                    std::to_string(kMaxLayers));
    }
    return {static_cast<int>(tiles), static_cast<int>(layers)};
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

TileLocation LightFieldFile::tile(int g) const {
    const int perLayer = tilesPerSide * tilesPerSide;
    const int k = g % perLayer;
    return {g / perLayer, (k % tilesPerSide) * res.spatial, (k / tilesPerSide) * res.spatial};
}

std::span<const std::uint16_t> LightFieldFile::viewDepth(int g) const {
    if (depthResolution == 0) return {};
    const std::size_t n = std::size_t(depthResolution) * std::size_t(depthResolution);
    return std::span<const std::uint16_t>(depth).subspan(std::size_t(g) * n, n);
}

// ---------------------------------------------------------------------------------------------
// Header (256 bytes, little-endian; docs/format.md)

namespace {

constexpr std::array<unsigned char, 8> kMagic = {'C', 'S', 'L', 'F', '\r', '\n', 0x1a, '\n'};
constexpr std::size_t kHeaderSize = 256;
constexpr std::size_t kHeaderCrcOffset = 252;
constexpr std::uint32_t kLayoutAtlas = 1;
constexpr std::uint32_t kDepthNone = 0;
constexpr std::uint32_t kDepthHalf = 1;

// The fuzzer build (tests/pack/run_fuzz.sh) skips the CRC checks so that mutated inputs reach
// every size check and decoder behind them; everything else is the same code.
#ifdef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
constexpr bool kVerifyChecksums = false;
#else
constexpr bool kVerifyChecksums = true;
#endif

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
};

class Writer {
public:
    explicit Writer(std::byte* p) : p_(p) {}
    void u32(std::size_t at, std::uint32_t v) {
        for (int k = 0; k < 4; ++k) p_[at + k] = std::byte((v >> (8 * k)) & 0xffu);
    }
    void u64(std::size_t at, std::uint64_t v) {
        for (int k = 0; k < 8; ++k) p_[at + k] = std::byte((v >> (8 * k)) & 0xffu);
    }
    void f64(std::size_t at, double v) { u64(at, std::bit_cast<std::uint64_t>(v)); }

private:
    std::byte* p_;
};

class Reader {
public:
    explicit Reader(const std::byte* p) : p_(p) {}
    std::uint32_t u32(std::size_t at) const {
        std::uint32_t v = 0;
        for (int k = 0; k < 4; ++k) v |= std::uint32_t(p_[at + k]) << (8 * k);
        return v;
    }
    std::uint64_t u64(std::size_t at) const {
        std::uint64_t v = 0;
        for (int k = 0; k < 8; ++k) v |= std::uint64_t(p_[at + k]) << (8 * k);
        return v;
    }
    double f64(std::size_t at) const { return std::bit_cast<double>(u64(at)); }

private:
    const std::byte* p_;
};

std::array<std::byte, kHeaderSize> encodeHeader(const Header& h) {
    std::array<std::byte, kHeaderSize> b{};
    std::memcpy(b.data(), kMagic.data(), kMagic.size());
    Writer w(b.data());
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
    w.u32(kHeaderCrcOffset, crc32(std::span<const std::byte>(b.data(), kHeaderCrcOffset)));
    return b;
}

[[noreturn]] void fail(const std::string& name, const std::string& problem) {
    throw Error(name + ": " + problem);
}

std::string str(std::uint64_t v) { return std::to_string(v); }

// Validates everything in the header against the real file size; after this, every section
// lies inside the file and every size is consistent, so allocating them is safe.
Header decodeHeader(std::span<const std::byte> bytes, std::uint64_t actualSize,
                    const std::string& name) {
    if (actualSize == 0 || bytes.empty()) fail(name, "empty file, not a .cslf light field (bad magic)");
    const std::size_t magicHave = std::min(bytes.size(), kMagic.size());
    if (std::memcmp(bytes.data(), kMagic.data(), magicHave) != 0) {
        fail(name, "not a .cslf light field file (bad magic)");
    }
    if (actualSize < kHeaderSize || bytes.size() < kHeaderSize) {
        fail(name, "truncated: " + str(actualSize) + " bytes, shorter than the " +
                       str(kHeaderSize) + "-byte header");
    }
    const Reader r(bytes.data());
    Header h;
    h.version = r.u32(8);
    if (h.version != kLightFieldFileVersion) {
        fail(name, "unsupported .cslf version " + str(h.version) + " (this program reads " +
                       str(kLightFieldFileVersion) + ")");
    }
    h.headerSize = r.u32(12);
    if (h.headerSize != kHeaderSize) {
        fail(name, "bad header size " + str(h.headerSize) + " (version 1 has " +
                       str(kHeaderSize) + ")");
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
    const std::uint64_t views = 30ull * h.angular * h.angular;
    if (h.tiles < 1 || std::uint64_t(h.tiles) * h.spatial > std::uint64_t(kMaxLayerSize)) {
        fail(name, "bad tiles per side " + str(h.tiles));
    }
    const std::uint64_t perLayer = std::uint64_t(h.tiles) * h.tiles;
    if (h.layers < 1 || h.layers > std::uint32_t(kMaxLayers) || perLayer * h.layers < views ||
        perLayer * (h.layers - 1) >= views) {
        fail(name, "layer count " + str(h.layers) + " does not fit " + str(views) +
                       " views of " + str(perLayer) + " tiles per layer");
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
    if (h.depthResolution == 0) {
        if (h.depthEncoding != kDepthNone || h.depthSize != 0 || h.depthOffset != 0) {
            fail(name, "depth section given without a depth resolution");
        }
    } else {
        if (h.depthEncoding != kDepthHalf) {
            fail(name, "unknown depth encoding " + str(h.depthEncoding));
        }
        if (h.depthResolution > h.spatial || h.spatial % h.depthResolution != 0 ||
            (h.spatial / h.depthResolution != 1 && h.spatial / h.depthResolution != 2 &&
             h.spatial / h.depthResolution != 4)) {
            fail(name, "depth resolution " + str(h.depthResolution) + " is not W, W/2 or W/4");
        }
        if (h.depthSize != views * h.depthResolution * h.depthResolution * 2) {
            fail(name, "depth size " + str(h.depthSize) + " is not views x resolution^2 x 2");
        }
        if (h.depthOffset % kPayloadAlignment != 0 ||
            h.depthOffset < h.payloadOffset + h.payloadSize) {
            fail(name, "depth offset " + str(h.depthOffset) +
                           " is not aligned to 4096 after the payload");
        }
        if (h.depthOffset > actualSize || h.depthSize > actualSize - h.depthOffset) {
            fail(name, "truncated: the depth section (" + str(h.depthSize) + " bytes at " +
                           str(h.depthOffset) + ") runs past the end of the file");
        }
    }
    return h;
}

LightFieldFile fromHeader(const Header& h) {
    LightFieldFile f;
    f.box.center = {h.center[0], h.center[1], h.center[2]};
    f.box.halfExtents = {h.half[0], h.half[1], h.half[2]};
    f.res = {int(h.angular), int(h.spatial)};
    f.codec = static_cast<Codec>(h.codec);
    f.tilesPerSide = int(h.tiles);
    f.layers = int(h.layers);
    f.layerBytes = static_cast<std::size_t>(h.layerBytes);
    f.depthResolution = int(h.depthResolution);
    return f;
}

void decodeDepthBytes(std::span<const std::byte> bytes, std::vector<std::uint16_t>& out) {
    out.resize(bytes.size() / 2);
    for (std::size_t k = 0; k < out.size(); ++k) {
        out[k] = static_cast<std::uint16_t>(std::uint16_t(bytes[2 * k]) |
                                            (std::uint16_t(bytes[2 * k + 1]) << 8));
    }
}

std::vector<std::byte> depthBytes(const std::vector<std::uint16_t>& depth) {
    std::vector<std::byte> out(depth.size() * 2);
    for (std::size_t k = 0; k < depth.size(); ++k) {
        out[2 * k] = std::byte(depth[k] & 0xffu);
        out[2 * k + 1] = std::byte(depth[k] >> 8);
    }
    return out;
}

std::uint64_t alignUp(std::uint64_t v) {
    return (v + kPayloadAlignment - 1) / kPayloadAlignment * kPayloadAlignment;
}

void checkConsistent(const LightFieldFile& lf) {
    const AtlasLayout layout{lf.tilesPerSide, lf.layers};
    if (layout.tilesPerSide < 1 || lf.layers < 1 ||
        lf.layerBytes != layerByteSize(lf.codec, std::uint64_t(lf.layerSize())) ||
        lf.payload.size() != lf.layerBytes * std::size_t(lf.layers)) {
        throw Error("light field file: inconsistent layout or payload size");
    }
    const std::size_t d = std::size_t(lf.depthResolution);
    if (lf.depth.size() != std::size_t(lf.views()) * d * d) {
        throw Error("light field file: depth size does not match its resolution");
    }
}

Header makeHeader(const LightFieldFile& lf, const std::vector<std::byte>& depth) {
    checkConsistent(lf);
    Header h;
    for (int k = 0; k < 3; ++k) {
        h.center[k] = lf.box.center[k];
        h.half[k] = lf.box.halfExtents[k];
    }
    h.angular = std::uint32_t(lf.res.angular);
    h.spatial = std::uint32_t(lf.res.spatial);
    h.codec = static_cast<std::uint32_t>(lf.codec);
    h.tiles = std::uint32_t(lf.tilesPerSide);
    h.layers = std::uint32_t(lf.layers);
    h.layerBytes = lf.layerBytes;
    h.payloadOffset = kPayloadAlignment;
    h.payloadSize = lf.payload.size();
    h.payloadCrc = crc32(lf.payload);
    std::uint64_t end = h.payloadOffset + h.payloadSize;
    if (lf.depthResolution > 0) {
        h.depthResolution = std::uint32_t(lf.depthResolution);
        h.depthEncoding = kDepthHalf;
        h.depthOffset = alignUp(end);
        h.depthSize = depth.size();
        h.depthCrc = crc32(depth);
        end = h.depthOffset + h.depthSize;
    }
    h.fileSize = end;
    return h;
}

}  // namespace

LightFieldFile parseLightFieldFile(std::span<const std::byte> bytes, const std::string& name) {
    const Header h = decodeHeader(bytes, bytes.size(), name);
    LightFieldFile f = fromHeader(h);
    const auto payload = bytes.subspan(h.payloadOffset, h.payloadSize);
    if (kVerifyChecksums && crc32(payload) != h.payloadCrc) fail(name, "payload checksum mismatch (corrupt file)");
    f.payload.assign(payload.begin(), payload.end());
    if (h.depthResolution > 0) {
        const auto depth = bytes.subspan(h.depthOffset, h.depthSize);
        if (kVerifyChecksums && crc32(depth) != h.depthCrc) fail(name, "depth checksum mismatch (corrupt file)");
        decodeDepthBytes(depth, f.depth);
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
    LightFieldFile f = fromHeader(h);
    const auto readSection = [&](std::uint64_t offset, std::uint64_t bytes,
                                 std::vector<std::byte>& out, const char* what) {
        out.resize(static_cast<std::size_t>(bytes));
        in.seekg(static_cast<std::streamoff>(offset));
        in.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(bytes));
        if (!in) fail(name, std::string("cannot read the ") + what + " (truncated?)");
    };
    readSection(h.payloadOffset, h.payloadSize, f.payload, "payload");
    if (kVerifyChecksums && crc32(f.payload) != h.payloadCrc) fail(name, "payload checksum mismatch (corrupt file)");
    if (h.depthResolution > 0) {
        std::vector<std::byte> depth;
        readSection(h.depthOffset, h.depthSize, depth, "depth section");
        if (kVerifyChecksums && crc32(depth) != h.depthCrc) fail(name, "depth checksum mismatch (corrupt file)");
        decodeDepthBytes(depth, f.depth);
    }
    return f;
}

std::vector<std::byte> serializeLightFieldFile(const LightFieldFile& lf) {
    const std::vector<std::byte> depth = depthBytes(lf.depth);
    const Header h = makeHeader(lf, depth);
    std::vector<std::byte> out(static_cast<std::size_t>(h.fileSize));
    const auto head = encodeHeader(h);
    std::copy(head.begin(), head.end(), out.begin());
    std::copy(lf.payload.begin(), lf.payload.end(), out.begin() + std::ptrdiff_t(h.payloadOffset));
    std::copy(depth.begin(), depth.end(), out.begin() + std::ptrdiff_t(h.depthOffset));
    return out;
}

void writeLightFieldFile(const std::filesystem::path& file, const LightFieldFile& lf) {
    const std::vector<std::byte> depth = depthBytes(lf.depth);
    const Header h = makeHeader(lf, depth);
    const auto head = encodeHeader(h);
    writeAtomically(file, [&](const std::filesystem::path& temp) {
        std::ofstream out(temp, std::ios::binary | std::ios::trunc);
        if (!out) fail(file.string(), "cannot open for writing");
        const auto put = [&](const std::byte* p, std::uint64_t n) {
            out.write(reinterpret_cast<const char*>(p), static_cast<std::streamsize>(n));
        };
        const std::vector<std::byte> zeros(kPayloadAlignment);
        put(head.data(), head.size());
        put(zeros.data(), h.payloadOffset - head.size());
        put(lf.payload.data(), lf.payload.size());
        if (h.depthSize > 0) {
            put(zeros.data(), h.depthOffset - (h.payloadOffset + h.payloadSize));
            put(depth.data(), depth.size());
        }
        out.close();
        if (!out) fail(file.string(), "cannot write (disk full?)");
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

void encodeTile(LightFieldFile& f, int g, std::span<const glm::vec4> px, Bc1Encoder bc1) {
    const int w = f.res.spatial;
    const std::size_t side = std::size_t(f.layerSize());
    const TileLocation t = f.tile(g);
    std::byte* layer = f.layer(t.layer).data();
    switch (f.codec) {
        case Codec::Rgba8:
            for (int y = 0; y < w; ++y) {
                std::byte* row = layer + ((std::size_t(t.y0 + y)) * side + std::size_t(t.x0)) * 4;
                for (int x = 0; x < w; ++x) {
                    const glm::vec4& v = px[std::size_t(y) * std::size_t(w) + std::size_t(x)];
                    row[4 * x + 0] = std::byte(srgbEncode8(v.r));
                    row[4 * x + 1] = std::byte(srgbEncode8(v.g));
                    row[4 * x + 2] = std::byte(srgbEncode8(v.b));
                    row[4 * x + 3] = std::byte(unorm8(v.a));
                }
            }
            break;
        case Codec::Rgba16f:
            for (int y = 0; y < w; ++y) {
                std::byte* row = layer + ((std::size_t(t.y0 + y)) * side + std::size_t(t.x0)) * 8;
                for (int x = 0; x < w; ++x) {
                    const glm::vec4& v = px[std::size_t(y) * std::size_t(w) + std::size_t(x)];
                    for (int c = 0; c < 3; ++c) putHalf(row + 8 * x + 2 * c, sanitizeColour(v[c], 65504.0f));
                    putHalf(row + 8 * x + 6, sanitizeColour(v.a, 1.0f));
                }
            }
            break;
        case Codec::Bc1: {
            const std::size_t blocksPerRow = side / 4;
            std::uint8_t rgba[64];
            for (int by = 0; by < w / 4; ++by) {
                for (int bx = 0; bx < w / 4; ++bx) {
                    for (int r = 0; r < 4; ++r) {
                        for (int c = 0; c < 4; ++c) {
                            const glm::vec4& v = px[std::size_t(4 * by + r) * std::size_t(w) +
                                                    std::size_t(4 * bx + c)];
                            std::uint8_t* o = rgba + 4 * (4 * r + c);
                            o[0] = srgbEncode8(v.r);
                            o[1] = srgbEncode8(v.g);
                            o[2] = srgbEncode8(v.b);
                            o[3] = unorm8(v.a);
                        }
                    }
                    const std::size_t block =
                        (std::size_t(t.y0 / 4 + by)) * blocksPerRow + std::size_t(t.x0 / 4 + bx);
                    encodeBc1Block(rgba, reinterpret_cast<std::uint8_t*>(layer + block * 8), bc1);
                }
            }
            break;
        }
    }
}

void encodeDepth(LightFieldFile& f, int g, std::span<const float> d) {
    const int w = f.res.spatial;
    const int dr = f.depthResolution;
    const int div = w / dr;
    std::uint16_t* out = f.depth.data() + std::size_t(g) * std::size_t(dr) * std::size_t(dr);
    for (int y = 0; y < dr; ++y) {
        for (int x = 0; x < dr; ++x) {
            float m = std::numeric_limits<float>::infinity();
            for (int yy = 0; yy < div; ++yy) {
                for (int xx = 0; xx < div; ++xx) {
                    const float v = d[std::size_t(y * div + yy) * std::size_t(w) +
                                      std::size_t(x * div + xx)];
                    if (v >= 0.0f && v < m) m = v;  // NaN and negatives count as nothing hit
                }
            }
            out[std::size_t(y) * std::size_t(dr) + std::size_t(x)] = floatToHalf(m);
        }
    }
}

}  // namespace

LightFieldFile encodeViews(const Box& box, Resolution res, const EncodeOptions& options,
                           const ViewSource& source) {
    const AtlasLayout layout = chooseAtlasLayout(res);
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
    const std::uint64_t payloadBytes =
        layerByteSize(options.codec, std::uint64_t(layout.tilesPerSide) * std::uint64_t(res.spatial)) *
        std::uint64_t(layout.layers);
    const long pages = ::sysconf(_SC_PHYS_PAGES), pageSize = ::sysconf(_SC_PAGE_SIZE);
    if (pages > 0 && pageSize > 0 &&
        payloadBytes > std::uint64_t(pages) / 10 * 9 * std::uint64_t(pageSize)) {
        throw Error("the packed light field needs " + std::to_string(payloadBytes >> 20) +
                    " MiB of memory, more than 90% of this machine's " +
                    std::to_string((std::uint64_t(pages) * std::uint64_t(pageSize)) >> 20) +
                    " MiB; use a smaller N or W, or bc1");
    }
    LightFieldFile f;
    f.box = box;
    f.res = res;
    f.codec = options.codec;
    f.tilesPerSide = layout.tilesPerSide;
    f.layers = layout.layers;
    f.layerBytes = static_cast<std::size_t>(layerByteSize(options.codec, std::uint64_t(f.layerSize())));
    f.payload.assign(f.layerBytes * std::size_t(f.layers), std::byte{0});
    const std::size_t w2 = std::size_t(res.spatial) * std::size_t(res.spatial);
    if (div > 0) {
        f.depthResolution = res.spatial / div;
        f.depth.assign(std::size_t(f.views()) * std::size_t(f.depthResolution) *
                           std::size_t(f.depthResolution),
                       floatToHalf(std::numeric_limits<float>::infinity()));
    }
    parallelFor(f.views(), [&](int g) {
        thread_local std::vector<glm::vec4> rgba;
        thread_local std::vector<float> depth;
        rgba.assign(w2, glm::vec4(0.0f));
        depth.assign(div > 0 ? w2 : 0, std::numeric_limits<float>::infinity());
        source(g, rgba, depth);
        encodeTile(f, g, rgba, options.bc1);
        if (div > 0) encodeDepth(f, g, depth);
    }, options.threads);
    return f;
}

LightFieldFile encodeLightField(const LightField& lf, Codec codec, int threads) {
    EncodeOptions options;
    options.codec = codec;
    options.threads = threads;
    options.depthDivisor = lf.hasDepth() ? lf.spatial() / lf.depthResolution() : 0;
    const int n = lf.angular(), w = lf.spatial(), div = options.depthDivisor;
    return encodeViews(lf.box(), lf.resolution(), options,
                       [&](int g, std::span<glm::vec4> rgba, std::span<float> depth) {
                           const ViewId v = viewOfGlobalIndex(g, n);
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

void decodeView(const LightFieldFile& f, int g, std::span<glm::vec4> out) {
    const int w = f.res.spatial;
    const std::size_t side = std::size_t(f.layerSize());
    const TileLocation t = f.tile(g);
    const std::byte* layer = f.layer(t.layer).data();
    switch (f.codec) {
        case Codec::Rgba8:
            for (int y = 0; y < w; ++y) {
                const std::byte* row = layer + (std::size_t(t.y0 + y) * side + std::size_t(t.x0)) * 4;
                for (int x = 0; x < w; ++x) {
                    out[std::size_t(y) * std::size_t(w) + std::size_t(x)] = glm::vec4(
                        srgbDecode8(std::uint8_t(row[4 * x])), srgbDecode8(std::uint8_t(row[4 * x + 1])),
                        srgbDecode8(std::uint8_t(row[4 * x + 2])), float(row[4 * x + 3]) / 255.0f);
                }
            }
            break;
        case Codec::Rgba16f:
            for (int y = 0; y < w; ++y) {
                const std::byte* row = layer + (std::size_t(t.y0 + y) * side + std::size_t(t.x0)) * 8;
                for (int x = 0; x < w; ++x) {
                    out[std::size_t(y) * std::size_t(w) + std::size_t(x)] =
                        glm::vec4(getHalf(row + 8 * x), getHalf(row + 8 * x + 2),
                                  getHalf(row + 8 * x + 4), getHalf(row + 8 * x + 6));
                }
            }
            break;
        case Codec::Bc1: {
            const std::size_t blocksPerRow = side / 4;
            std::uint8_t rgba[64];
            for (int by = 0; by < w / 4; ++by) {
                for (int bx = 0; bx < w / 4; ++bx) {
                    const std::size_t block =
                        std::size_t(t.y0 / 4 + by) * blocksPerRow + std::size_t(t.x0 / 4 + bx);
                    decodeBc1Block(reinterpret_cast<const std::uint8_t*>(layer + block * 8), rgba);
                    for (int r = 0; r < 4; ++r) {
                        for (int c = 0; c < 4; ++c) {
                            const std::uint8_t* p = rgba + 4 * (4 * r + c);
                            out[std::size_t(4 * by + r) * std::size_t(w) + std::size_t(4 * bx + c)] =
                                glm::vec4(srgbDecode8(p[0]), srgbDecode8(p[1]), srgbDecode8(p[2]),
                                          float(p[3]) / 255.0f);
                        }
                    }
                }
            }
            break;
        }
    }
}

LightField decodeLightField(const LightFieldFile& f, int threads) {
    LightField lf(f.box, f.res);
    if (f.depthResolution > 0) lf.allocateDepth(f.depthResolution);
    const int n = f.res.angular;
    parallelFor(f.views(), [&](int g) {
        const ViewId v = viewOfGlobalIndex(g, n);
        decodeView(f, g, lf.view(v));
        if (f.depthResolution == 0) return;
        const auto in = f.viewDepth(g);
        const auto out = lf.viewDepth(v);
        for (std::size_t k = 0; k < in.size(); ++k) out[k] = halfToFloat(in[k]);
    }, threads);
    return lf;
}

std::vector<float> decodeDepth(const LightFieldFile& f) {
    std::vector<float> out(f.depth.size());
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = halfToFloat(f.depth[k]);
    return out;
}

}  // namespace cslf
