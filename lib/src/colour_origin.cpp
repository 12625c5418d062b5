#include "cslf/colour_origin.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <vector>

#include "byte_fields.h"
#include "checksum_policy.h"
#include "colour_origin_block.h"
#include "cslf/block_codec.h"
#include "cslf/error.h"
#include "utf8_field.h"

namespace cslf {

namespace {

// SHA-256 (FIPS 180-4) of a byte string.
std::array<std::uint8_t, 32> sha256(const std::vector<std::uint8_t>& message) {
    static constexpr std::uint32_t k[64] = {
        0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4,
        0xab1c5ed5, 0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe,
        0x9bdc06a7, 0xc19bf174, 0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f,
        0x4a7484aa, 0x5cb0a9dc, 0x76f988da, 0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7,
        0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967, 0x27b70a85, 0x2e1b2138, 0x4d2c6dfc,
        0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85, 0xa2bfe8a1, 0xa81a664b,
        0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070, 0x19a4c116,
        0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
        0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7,
        0xc67178f2};
    std::uint32_t h[8] = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                          0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
    std::vector<std::uint8_t> m = message;
    const std::uint64_t bits = std::uint64_t(message.size()) * 8;
    m.push_back(0x80);
    while (m.size() % 64 != 56) m.push_back(0);
    for (int b = 7; b >= 0; --b) m.push_back(std::uint8_t(bits >> (8 * b)));
    const auto rotr = [](std::uint32_t x, int n) { return (x >> n) | (x << (32 - n)); };
    for (std::size_t block = 0; block < m.size(); block += 64) {
        std::uint32_t w[64];
        for (int t = 0; t < 16; ++t) {
            const std::uint8_t* p = &m[block + 4 * std::size_t(t)];
            w[t] = std::uint32_t(p[0]) << 24 | std::uint32_t(p[1]) << 16 |
                   std::uint32_t(p[2]) << 8 | p[3];
        }
        for (int t = 16; t < 64; ++t) {
            const std::uint32_t s0 = rotr(w[t - 15], 7) ^ rotr(w[t - 15], 18) ^ (w[t - 15] >> 3);
            const std::uint32_t s1 = rotr(w[t - 2], 17) ^ rotr(w[t - 2], 19) ^ (w[t - 2] >> 10);
            w[t] = w[t - 16] + s0 + w[t - 7] + s1;
        }
        std::uint32_t a = h[0], b = h[1], c = h[2], d = h[3], e = h[4], f = h[5], g = h[6],
                      hh = h[7];
        for (int t = 0; t < 64; ++t) {
            const std::uint32_t t1 =
                hh + (rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25)) + ((e & f) ^ (~e & g)) + k[t] + w[t];
            const std::uint32_t t2 =
                (rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22)) + ((a & b) ^ (a & c) ^ (b & c));
            hh = g;
            g = f;
            f = e;
            e = d + t1;
            d = c;
            c = b;
            b = a;
            a = t1 + t2;
        }
        const std::uint32_t add[8] = {a, b, c, d, e, f, g, hh};
        for (int i = 0; i < 8; ++i) h[i] += add[i];
    }
    std::array<std::uint8_t, 32> out{};
    for (int i = 0; i < 32; ++i) out[std::size_t(i)] = std::uint8_t(h[i / 4] >> (24 - 8 * (i % 4)));
    return out;
}

// Offsets inside the block (file offset = 512 + these); docs/format.md lists them.
constexpr std::size_t kSha256 = 0;  // 32 bytes; all zero: no colour origin recorded
constexpr std::size_t kName = 32, kNameSize = 64;
constexpr std::size_t kDescription = 96, kDescriptionSize = 64;
constexpr std::size_t kBuild = 160, kBuildSize = 64;
// Version 8: the baked view section's u64 offset, u64 size and u32 CRC (zero in version 7)
constexpr std::size_t kBakedOffset = 224, kBakedSize = 232, kBakedCrc = 240;
constexpr std::size_t kCrc = 252;  // u32: CRC-32 of bytes 0..251; the others are zero
constexpr std::size_t kNamesEnd = kBuild + kBuildSize;
constexpr std::size_t kUsedEnd = kBakedCrc + 4;

int hexDigit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
}

}  // namespace

std::string sha256OfFile(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw Error(file.string() + ": cannot read the file to hash it");
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                          std::istreambuf_iterator<char>());
    static const char* hex = "0123456789abcdef";
    std::string out;
    for (std::uint8_t b : sha256(bytes)) {
        out += hex[b >> 4];
        out += hex[b & 15];
    }
    return out;
}

std::string utf8Prefix(const std::string& text, std::size_t bytes) {
    if (text.size() <= bytes) return text;
    std::size_t n = bytes;  // back off continuation bytes (10xxxxxx) to a character's start
    while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0) == 0x80) --n;
    return text.substr(0, n);
}

void encodeColourOrigin(const std::optional<ColourOrigin>& origin, const BakedViewPlace& baked,
                        std::span<std::byte, kColourOriginSize> out) {
    std::fill(out.begin(), out.end(), std::byte{0});
    FieldWriter w(out.data());
    w.u64(kBakedOffset, baked.offset);
    w.u64(kBakedSize, baked.size);
    w.u32(kBakedCrc, baked.crc);
    if (origin) {
        const std::string& sha = origin->configSha256;
        if (sha.size() != 64 ||
            std::any_of(sha.begin(), sha.end(), [](char c) { return hexDigit(c) < 0; })) {
            throw Error("light field file: the OpenColorIO config's SHA-256 '" + sha +
                        "' is not 64 lowercase hex digits");
        }
        for (std::size_t i = 0; i < 32; ++i) {
            out[kSha256 + i] = std::byte(hexDigit(sha[2 * i]) << 4 | hexDigit(sha[2 * i + 1]));
        }
        writeName(out.data() + kName, kNameSize, origin->configName, "OpenColorIO config name");
        writeName(out.data() + kDescription, kDescriptionSize,
                  utf8Prefix(origin->configDescription, kDescriptionSize - 1),
                  "OpenColorIO config description");
        writeName(out.data() + kBuild, kBuildSize, origin->blenderBuild, "Blender build");
    }
    w.u32(kCrc, crc32(std::span<const std::byte>(out.data(), kCrc)));
}

std::optional<ColourOrigin> decodeColourOrigin(std::span<const std::byte, kColourOriginSize> in,
                                               const std::string& name, std::uint32_t version,
                                               BakedViewPlace& baked) {
    if (kVerifyChecksums &&
        FieldReader(in.data()).u32(kCrc) != crc32(std::span<const std::byte>(in.data(), kCrc))) {
        throw Error(name + ": colour origin checksum mismatch (corrupt file)");
    }
    const auto zero = [&](std::size_t from, std::size_t to) {
        return std::all_of(in.begin() + std::ptrdiff_t(from), in.begin() + std::ptrdiff_t(to),
                           [](std::byte b) { return b == std::byte{0}; });
    };
    const std::size_t usedEnd = version >= 8 ? kUsedEnd : kNamesEnd;
    if (!zero(usedEnd, kCrc)) throw Error(name + ": colour origin: reserved bytes are not zero");
    const FieldReader r(in.data());
    baked = version >= 8 ? BakedViewPlace{r.u64(kBakedOffset), r.u64(kBakedSize), r.u32(kBakedCrc)}
                         : BakedViewPlace{};
    if (zero(kSha256, kSha256 + 32)) {
        if (!zero(0, kNamesEnd)) {
            throw Error(name + ": colour origin: names without the config's SHA-256");
        }
        return std::nullopt;
    }
    ColourOrigin o;
    static const char* hex = "0123456789abcdef";
    for (std::size_t i = 0; i < 32; ++i) {
        const auto b = static_cast<unsigned>(in[kSha256 + i]);
        o.configSha256 += hex[b >> 4];
        o.configSha256 += hex[b & 15];
    }
    o.configName = readName(in, kName, kNameSize, name, "OpenColorIO config name");
    o.configDescription =
        readName(in, kDescription, kDescriptionSize, name, "OpenColorIO config description");
    o.blenderBuild = readName(in, kBuild, kBuildSize, name, "Blender build");
    return o;
}

}  // namespace cslf
