// The pixel and block codecs: half floats, 8-bit sRGB, CRC-32, BC1.
#include "cslf/block_codec.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <string_view>

#include <gtest/gtest.h>

#include "cslf/image.h"

namespace cslf {
namespace {

TEST(Half, EveryHalfRoundTripsThroughFloat) {
    for (std::uint32_t h = 0; h < 65536; ++h) {
        const float f = halfToFloat(std::uint16_t(h));
        if (std::isnan(f)) {
            EXPECT_TRUE(std::isnan(halfToFloat(floatToHalf(f)))) << h;
        } else {
            EXPECT_EQ(floatToHalf(f), h) << h;
        }
    }
}

TEST(Half, KnownValuesAndRounding) {
    EXPECT_EQ(floatToHalf(1.0f), 0x3c00);
    EXPECT_EQ(floatToHalf(-2.0f), 0xc000);
    EXPECT_EQ(floatToHalf(65504.0f), 0x7bff);
    EXPECT_EQ(floatToHalf(65519.0f), 0x7bff);  // rounds down to the largest finite half
    EXPECT_EQ(floatToHalf(65520.0f), 0x7c00);  // rounds up to inf
    EXPECT_EQ(floatToHalf(1e30f), 0x7c00);
    EXPECT_EQ(floatToHalf(std::numeric_limits<float>::infinity()), 0x7c00);
    EXPECT_EQ(floatToHalf(-std::numeric_limits<float>::infinity()), 0xfc00);
    EXPECT_TRUE(std::isnan(halfToFloat(floatToHalf(std::numeric_limits<float>::quiet_NaN()))));
    EXPECT_EQ(floatToHalf(1e-9f), 0x0000);
    EXPECT_EQ(floatToHalf(5.9604644775390625e-8f), 0x0001);  // smallest subnormal
    // 1 + 2^-11 is halfway between 1 and 1 + 2^-10: ties to even (1).
    EXPECT_EQ(floatToHalf(1.0f + 0.00048828125f), 0x3c00);
    EXPECT_EQ(floatToHalf(1.0f + 3 * 0.00048828125f), 0x3c02);
    // Relative error of any normal value within half range is at most 2^-11.
    for (float x = 6.2e-5f; x < 60000.0f; x *= 1.0137f) {
        EXPECT_LE(std::abs(halfToFloat(floatToHalf(x)) - x), x * 0.00048828125f * 1.0001f) << x;
    }
}

TEST(Srgb8, MatchesTheTransferFunctionAndInvertsItsDecode) {
    for (int k = 0; k < 256; ++k) {
        EXPECT_NEAR(srgbDecode8(std::uint8_t(k)), srgbDecode(float(k) / 255.0f), 1e-6f) << k;
        EXPECT_EQ(srgbEncode8(srgbDecode8(std::uint8_t(k))), k) << k;
    }
    int mismatches = 0;
    for (int s = 0; s <= 100000; ++s) {
        const float x = float(s) / 100000.0f;
        const long ref = std::lround(srgbEncode(x) * 255.0f);
        const int got = srgbEncode8(x);
        EXPECT_LE(std::abs(got - ref), 1) << x;
        mismatches += got != ref;
    }
    EXPECT_LT(mismatches, 20);  // only float rounding right at the code boundaries
    EXPECT_EQ(srgbEncode8(-1.0f), 0);
    EXPECT_EQ(srgbEncode8(7.0f), 255);
    EXPECT_EQ(srgbEncode8(std::numeric_limits<float>::quiet_NaN()), 0);
    EXPECT_EQ(unorm8(0.5f), 128);
    EXPECT_EQ(unorm8(std::numeric_limits<float>::quiet_NaN()), 0);
    EXPECT_EQ(unorm8(2.0f), 255);
}

TEST(Crc32, StandardCheckValueAndIncremental) {
    const std::string_view s = "123456789";
    const auto bytes = std::as_bytes(std::span<const char>(s.data(), s.size()));
    EXPECT_EQ(crc32(bytes), 0xCBF43926u);
    EXPECT_EQ(crc32(bytes.subspan(4), crc32(bytes.first(4))), 0xCBF43926u);
    EXPECT_EQ(crc32({}), 0u);
    std::vector<std::byte> big(1000);
    for (std::size_t k = 0; k < big.size(); ++k) big[k] = std::byte(k * 7 + 3);
    std::uint32_t bytewise = 0;
    for (std::size_t k = 0; k < big.size(); ++k)
        bytewise = crc32(std::span(big).subspan(k, 1), bytewise);
    EXPECT_EQ(crc32(big), bytewise);
}

TEST(Bc1, DecodesFourAndThreeColourBlocks) {
    // c0 = white (0xffff) > c1 = black: 4-colour mode; indices 0,1,2,3 in the first row.
    const std::uint8_t four[8] = {0xff, 0xff, 0x00, 0x00, 0b11100100, 0, 0, 0};
    std::uint8_t out[64];
    decodeBc1Block(four, out);
    EXPECT_EQ(out[0], 255);
    EXPECT_EQ(out[3], 255);
    EXPECT_EQ(out[4], 0);
    EXPECT_EQ(out[7], 255);
    EXPECT_EQ(out[8], 170);
    EXPECT_EQ(out[12], 85);
    EXPECT_EQ(out[16 * 4 - 4], 255);  // last pixel: index 0
    // c0 = black <= c1 = white: 3-colour mode, index 3 transparent black.
    const std::uint8_t three[8] = {0x00, 0x00, 0xff, 0xff, 0b11100100, 0, 0, 0};
    decodeBc1Block(three, out);
    EXPECT_EQ(out[0], 0);
    EXPECT_EQ(out[4], 255);
    EXPECT_EQ(out[8], 128);
    EXPECT_EQ(out[11], 255);
    EXPECT_EQ(out[12], 0);
    EXPECT_EQ(out[15], 0);
}

TEST(Bc1, EveryEncoderKeepsTransparencyAndColours) {
    for (Bc1Encoder e : {Bc1Encoder::Squish, Bc1Encoder::SquishIter, Bc1Encoder::Stb}) {
        std::uint8_t px[64];
        for (int p = 0; p < 16; ++p) {
            const bool clear = p % 5 == 0;
            px[4 * p + 0] = clear ? 0 : 200;
            px[4 * p + 1] = clear ? 0 : 100;
            px[4 * p + 2] = clear ? 0 : 40;
            px[4 * p + 3] = clear ? 20 : 250;
        }
        std::uint8_t block[8], out[64];
        encodeBc1Block(px, block, e);
        decodeBc1Block(block, out);
        for (int p = 0; p < 16; ++p) {
            if (p % 5 == 0) {
                EXPECT_EQ(out[4 * p + 3], 0) << bc1EncoderName(e) << p;
                EXPECT_EQ(out[4 * p + 0] + out[4 * p + 1] + out[4 * p + 2], 0);
            } else {
                EXPECT_EQ(out[4 * p + 3], 255) << bc1EncoderName(e) << p;
                EXPECT_NEAR(out[4 * p + 0], 200, 4) << bc1EncoderName(e);
                EXPECT_NEAR(out[4 * p + 1], 100, 2) << bc1EncoderName(e);
                EXPECT_NEAR(out[4 * p + 2], 40, 4) << bc1EncoderName(e);
            }
        }
        // A gradient block, fully opaque: every pixel stays opaque and close.
        for (int p = 0; p < 16; ++p) {
            px[4 * p + 0] = std::uint8_t(p * 16);
            px[4 * p + 1] = std::uint8_t(255 - p * 16);
            px[4 * p + 2] = 128;
            px[4 * p + 3] = 255;
        }
        encodeBc1Block(px, block, e);
        decodeBc1Block(block, out);
        int sumError = 0;
        for (int p = 0; p < 16; ++p) {
            EXPECT_EQ(out[4 * p + 3], 255) << bc1EncoderName(e);
            // 16 steps on a line, 4 palette entries: at most half a palette step (~43) off
            EXPECT_NEAR(out[4 * p + 0], p * 16, 44) << bc1EncoderName(e);
            sumError += std::abs(out[4 * p + 0] - p * 16);
        }
        EXPECT_LT(sumError / 16, 20) << bc1EncoderName(e);
    }
}

// BC4 (RGTC1): both modes decode as the GL spec's palette, in float as the shader does it.
TEST(Bc4, DecodesEightAndSixValueBlocks) {
    EXPECT_EQ(std::bit_cast<std::uint32_t>(1.0f / 7.0f), 0x3E124925u);  // the shader's constants
    EXPECT_EQ(std::bit_cast<std::uint32_t>(1.0f / 5.0f), 0x3E4CCCCDu);
    // 8-value mode (r0 > r1): indices 0..7 on texels 0..7, then 0 again.
    std::uint8_t block[8] = {200, 60, 0, 0, 0, 0, 0, 0};
    std::uint64_t bits = 0;
    for (int p = 0; p < 16; ++p) bits |= std::uint64_t(p % 8) << (3 * p);
    for (int b = 0; b < 6; ++b) block[2 + b] = std::uint8_t(bits >> (8 * b));
    float v[16];
    decodeBc4Block(block, v);
    EXPECT_EQ(v[0], 200.0f);
    EXPECT_EQ(v[1], 60.0f);
    for (int k = 2; k < 8; ++k) {
        EXPECT_EQ(v[k], float((8 - k) * 200 + (k - 1) * 60) * (1.0f / 7.0f)) << k;
        EXPECT_NEAR(v[k], ((8 - k) * 200.0 + (k - 1) * 60.0) / 7.0, 1e-4) << k;
        EXPECT_EQ(v[k + 8], v[k]);
    }
    // 6-value mode (r0 <= r1): 4 interpolated values, then 0 and 255.
    block[0] = 60;
    block[1] = 200;
    decodeBc4Block(block, v);
    for (int k = 2; k < 6; ++k)
        EXPECT_NEAR(v[k], ((6 - k) * 60.0 + (k - 1) * 200.0) / 5.0, 1e-4) << k;
    EXPECT_EQ(v[6], 0.0f);
    EXPECT_EQ(v[7], 255.0f);
}

TEST(Bc4, EncoderKeepsZeroExactAndNothingElseDecodesToIt) {
    std::uint32_t seed = 1;
    const auto next = [&]() { return seed = seed * 1664525u + 1013904223u; };
    double worstEdge = 0.0;
    for (int trial = 0; trial < 20000; ++trial) {
        std::uint8_t codes[16];
        const int kind = trial % 4;  // smooth, smooth with holes, two clusters, random
        const int base = 1 + int(next() % 200), slope = int(next() % 7);
        for (int p = 0; p < 16; ++p) {
            int c = base + slope * (p % 4) + (slope / 2) * (p / 4);
            if (kind == 1 && next() % 3 == 0) c = 0;
            if (kind == 2) c = p % 4 >= 2 ? std::min(255, base + 40) : base;
            if (kind == 3) c = int(next() % 256);
            codes[p] = std::uint8_t(std::clamp(c, 0, 255));
        }
        std::uint8_t block[8];
        encodeBc4Block(codes, block);
        float v[16];
        decodeBc4Block(block, v);
        std::uint8_t lo = 255, hi = 0;
        for (int p = 0; p < 16; ++p) {
            if (codes[p] == 0) continue;
            lo = std::min(lo, codes[p]);
            hi = std::max(hi, codes[p]);
        }
        for (int p = 0; p < 16; ++p) {
            if (codes[p] == 0) {
                ASSERT_EQ(v[p], 0.0f) << trial;
                continue;
            }
            ASSERT_GT(v[p], 0.0f) << trial;
            // Within half a palette step of the block's range (7 steps; 5 with a hole).
            const double step = double(hi - lo) / (kind == 1 || kind == 3 ? 5.0 : 7.0);
            ASSERT_LE(std::abs(v[p] - codes[p]), 0.5 * step + 0.5) << trial << " texel " << p;
            if (kind == 2) worstEdge = std::max(worstEdge, double(std::abs(v[p] - codes[p])));
        }
    }
    EXPECT_LE(worstEdge, 0.5);  // two flat clusters: both endpoints, exact
}

}  // namespace
}  // namespace cslf
