#include "cslf/block_codec.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>

#include <squish.h>

#define STB_DXT_STATIC
#define STB_DXT_IMPLEMENTATION
#include <stb/stb_dxt.h>

namespace cslf {

std::uint16_t floatToHalf(float value) {
    // Round to nearest even (F. Giesen, "float_to_half_fast3_rtne").
    std::uint32_t x = std::bit_cast<std::uint32_t>(value);
    const std::uint32_t sign = x & 0x80000000u;
    x ^= sign;
    std::uint32_t out;
    if (x >= 0x47800000u) {  // >= 65536, inf or NaN
        out = x > 0x7f800000u ? 0x7e00u : 0x7c00u;
    } else if (x < 0x38800000u) {  // below the smallest normal half: subnormal or zero
        const float f = std::bit_cast<float>(x) + std::bit_cast<float>(0x3f000000u);
        out = std::bit_cast<std::uint32_t>(f) - 0x3f000000u;
    } else {
        const std::uint32_t odd = (x >> 13) & 1u;
        x += 0xc8000fffu;  // rebias the exponent ((15 - 127) << 23) and round
        x += odd;
        out = x >> 13;  // may carry into inf for values >= 65520
    }
    return static_cast<std::uint16_t>(out | (sign >> 16));
}

float halfToFloat(std::uint16_t half) {
    const std::uint32_t sign = (std::uint32_t(half) & 0x8000u) << 16;
    const std::uint32_t exponent = (half >> 10) & 0x1fu;
    const std::uint32_t mantissa = half & 0x3ffu;
    std::uint32_t bits;
    if (exponent == 0x1f) {
        bits = sign | 0x7f800000u | (mantissa << 13);
    } else if (exponent != 0) {
        bits = sign | ((exponent + 112) << 23) | (mantissa << 13);
    } else {
        // zero or subnormal: mantissa * 2^-24, exact in float
        const float f = float(mantissa) * 5.9604644775390625e-8f;
        return sign ? -f : f;
    }
    return std::bit_cast<float>(bits);
}

namespace {

double srgbDecodeExact(double x) {
    return x <= 0.04045 ? x / 12.92 : std::pow((x + 0.055) / 1.055, 2.4);
}

struct SrgbTables {
    std::array<float, 255> threshold{};  // linear value at which code k + 1 starts
    std::array<float, 256> decode{};
    SrgbTables() {
        for (int k = 0; k < 255; ++k) {
            threshold[k] = static_cast<float>(srgbDecodeExact((k + 0.5) / 255.0));
        }
        for (int k = 0; k < 256; ++k) decode[k] = static_cast<float>(srgbDecodeExact(k / 255.0));
    }
};

const SrgbTables& srgbTables() {
    static const SrgbTables tables;
    return tables;
}

struct CrcTables {
    std::array<std::array<std::uint32_t, 256>, 8> t{};
    CrcTables() {
        for (std::uint32_t i = 0; i < 256; ++i) {
            std::uint32_t c = i;
            for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
            t[0][i] = c;
        }
        for (std::uint32_t i = 0; i < 256; ++i) {
            for (int s = 1; s < 8; ++s) t[s][i] = (t[s - 1][i] >> 8) ^ t[0][t[s - 1][i] & 0xffu];
        }
    }
};

const CrcTables& crcTables() {
    static const CrcTables tables;
    return tables;
}

}  // namespace

std::uint8_t srgbEncode8(float linear) {
    if (!(linear > 0.0f)) return 0;  // also NaN
    const auto& t = srgbTables().threshold;
    return static_cast<std::uint8_t>(std::upper_bound(t.begin(), t.end(), linear) - t.begin());
}

float srgbDecode8(std::uint8_t code) { return srgbTables().decode[code]; }

std::uint8_t unorm8(float value) {
    if (!(value > 0.0f)) return 0;
    if (value >= 1.0f) return 255;
    return static_cast<std::uint8_t>(std::lround(value * 255.0f));
}

std::uint32_t crc32(std::span<const std::byte> data, std::uint32_t crc) {
    const auto& t = crcTables().t;
    std::uint32_t c = ~crc;
    const auto* p = reinterpret_cast<const unsigned char*>(data.data());
    std::size_t n = data.size();
    while (n >= 8) {
        const std::uint32_t lo = std::uint32_t(p[0]) | (std::uint32_t(p[1]) << 8) |
                                 (std::uint32_t(p[2]) << 16) | (std::uint32_t(p[3]) << 24);
        const std::uint32_t hi = std::uint32_t(p[4]) | (std::uint32_t(p[5]) << 8) |
                                 (std::uint32_t(p[6]) << 16) | (std::uint32_t(p[7]) << 24);
        const std::uint32_t x = lo ^ c;
        c = t[7][x & 0xffu] ^ t[6][(x >> 8) & 0xffu] ^ t[5][(x >> 16) & 0xffu] ^ t[4][x >> 24] ^
            t[3][hi & 0xffu] ^ t[2][(hi >> 8) & 0xffu] ^ t[1][(hi >> 16) & 0xffu] ^ t[0][hi >> 24];
        p += 8;
        n -= 8;
    }
    while (n-- > 0) c = t[0][(c ^ *p++) & 0xffu] ^ (c >> 8);
    return ~c;
}

std::string_view bc1EncoderName(Bc1Encoder e) {
    switch (e) {
        case Bc1Encoder::Squish: return "squish";
        case Bc1Encoder::SquishIter: return "squish-iter";
        case Bc1Encoder::Stb: return "stb";
    }
    return "?";
}

void encodeBc1Block(const std::uint8_t* rgba64, std::uint8_t* block8, Bc1Encoder encoder) {
    int squishFlags = squish::kDxt1 | squish::kWeightColourByAlpha;
    switch (encoder) {
        case Bc1Encoder::Squish: squishFlags |= squish::kColourClusterFit; break;
        case Bc1Encoder::SquishIter: squishFlags |= squish::kColourIterativeClusterFit; break;
        case Bc1Encoder::Stb: {
            bool opaque = true;
            for (int p = 0; p < 16; ++p) opaque = opaque && rgba64[4 * p + 3] >= 128;
            if (opaque) {
                stb_compress_dxt_block(block8, rgba64, 0, STB_DXT_HIGHQUAL);
                // stb_dxt knows only 4-colour blocks; make sure none decodes as transparent.
                std::uint8_t check[64];
                decodeBc1Block(block8, check);
                bool ok = true;
                for (int p = 0; p < 16; ++p) ok = ok && check[4 * p + 3] == 255;
                if (ok) return;
            }
            squishFlags |= squish::kColourClusterFit;
            break;
        }
    }
    squish::Compress(rgba64, block8, squishFlags);
}

void decodeBc1Block(const std::uint8_t* block8, std::uint8_t* rgba64) {
    const unsigned c0 = block8[0] | (unsigned(block8[1]) << 8);
    const unsigned c1 = block8[2] | (unsigned(block8[3]) << 8);
    const std::uint32_t indices = block8[4] | (std::uint32_t(block8[5]) << 8) |
                                  (std::uint32_t(block8[6]) << 16) |
                                  (std::uint32_t(block8[7]) << 24);
    const auto expand = [](unsigned c, std::uint8_t* out) {
        const unsigned r = (c >> 11) & 31u, g = (c >> 5) & 63u, b = c & 31u;
        out[0] = static_cast<std::uint8_t>((r << 3) | (r >> 2));
        out[1] = static_cast<std::uint8_t>((g << 2) | (g >> 4));
        out[2] = static_cast<std::uint8_t>((b << 3) | (b >> 2));
        out[3] = 255;
    };
    std::uint8_t palette[4][4];
    expand(c0, palette[0]);
    expand(c1, palette[1]);
    for (int k = 0; k < 3; ++k) {
        const unsigned a = palette[0][k], b = palette[1][k];
        if (c0 > c1) {
            palette[2][k] = static_cast<std::uint8_t>((2 * a + b + 1) / 3);
            palette[3][k] = static_cast<std::uint8_t>((a + 2 * b + 1) / 3);
        } else {
            palette[2][k] = static_cast<std::uint8_t>((a + b + 1) / 2);
            palette[3][k] = 0;
        }
    }
    palette[2][3] = 255;
    palette[3][3] = c0 > c1 ? 255 : 0;
    for (int p = 0; p < 16; ++p) {
        std::memcpy(rgba64 + 4 * p, palette[(indices >> (2 * p)) & 3u], 4);
    }
}

namespace {

// The palette of a BC4 block in code units (decodeBc4Block's values).
std::array<float, 8> bc4Palette(unsigned r0, unsigned r1) {
    std::array<float, 8> p{};
    p[0] = float(r0);
    p[1] = float(r1);
    if (r0 > r1) {
        for (unsigned k = 2; k < 8; ++k) p[k] = float((8 - k) * r0 + (k - 1) * r1) * (1.0f / 7.0f);
    } else {
        for (unsigned k = 2; k < 6; ++k) p[k] = float((6 - k) * r0 + (k - 1) * r1) * (1.0f / 5.0f);
        p[6] = 0.0f;
        p[7] = 255.0f;
    }
    return p;
}

}  // namespace

void encodeBc4Block(const std::uint8_t* codes16, std::uint8_t* block8) {
    bool hasZero = false;
    unsigned lo = 255, hi = 1;
    for (int p = 0; p < 16; ++p) {
        hasZero = hasZero || codes16[p] == 0;
        if (codes16[p] != 0 && codes16[p] != 255) {
            lo = std::min<unsigned>(lo, codes16[p]);
            hi = std::max<unsigned>(hi, codes16[p]);
        }
    }
    if (!hasZero) {
        stb_compress_bc4_block(block8, codes16);
        return;
    }
    // 6-value mode: r0 <= r1, both >= 1 so that only index 6 decodes to 0.
    if (lo > hi) lo = hi = 255;  // only 0 and 255 in the block
    const std::array<float, 8> palette = bc4Palette(lo, hi);
    std::uint64_t indices = 0;
    for (int p = 0; p < 16; ++p) {
        unsigned best = 6;
        if (codes16[p] != 0) {
            float bestError = std::abs(palette[7] - float(codes16[p]));
            best = 7;
            for (unsigned k = 0; k < 6; ++k) {
                const float e = std::abs(palette[k] - float(codes16[p]));
                if (e < bestError) {
                    bestError = e;
                    best = k;
                }
            }
        }
        indices |= std::uint64_t(best) << (3 * p);
    }
    block8[0] = std::uint8_t(lo);
    block8[1] = std::uint8_t(hi);
    for (int b = 0; b < 6; ++b) block8[2 + b] = std::uint8_t(indices >> (8 * b));
}

void decodeBc4Block(const std::uint8_t* block8, float* codes16) {
    const std::array<float, 8> palette = bc4Palette(block8[0], block8[1]);
    std::uint64_t indices = 0;
    for (int b = 0; b < 6; ++b) indices |= std::uint64_t(block8[2 + b]) << (8 * b);
    for (int p = 0; p < 16; ++p) codes16[p] = palette[(indices >> (3 * p)) & 7u];
}

}  // namespace cslf
