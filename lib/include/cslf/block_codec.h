// Pixel and block codecs of the .cslf format (docs/format.md): half floats, 8-bit sRGB,
// BC1 (DXT1) blocks and the CRC-32 that guards every section of a file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace cslf {

// IEEE 754 binary16. floatToHalf rounds to nearest even; values beyond the largest finite
// half become +-inf, NaN stays NaN. halfToFloat is exact.
std::uint16_t floatToHalf(float value);
float halfToFloat(std::uint16_t half);

// 8-bit sRGB: srgbEncode8 clamps to [0, 1], applies the sRGB transfer function
// (docs/conventions.md) and rounds to the nearest of 256 codes; srgbDecode8 is its inverse
// as GL_SRGB8_ALPHA8 defines it (code / 255 through the sRGB decode). NaN encodes to 0.
std::uint8_t srgbEncode8(float linear);
float srgbDecode8(std::uint8_t code);
// Plain 8-bit unorm (alpha): clamp to [0, 1], round(x * 255); NaN encodes to 0.
std::uint8_t unorm8(float value);

// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, the one zlib and PNG use), continued
// from `crc` (0 to start).
std::uint32_t crc32(std::span<const std::byte> data, std::uint32_t crc = 0);

// BC1 encoders of a 4x4 block of 8-bit RGBA (16 pixels, row-major, 64 bytes, colours sRGB
// codes, alpha linear) into 8 bytes. Pixels with alpha < 128 become transparent black (the
// block then uses BC1's 3-colour mode); the others are opaque.
enum class Bc1Encoder {
    Squish,      // libsquish, cluster fit, colour weighted by alpha (the default)
    SquishIter,  // libsquish iterative cluster fit: slowest
    Stb,         // stb_dxt high quality for opaque blocks; squish for blocks with transparency
};
std::string_view bc1EncoderName(Bc1Encoder e);
void encodeBc1Block(const std::uint8_t* rgba64, std::uint8_t* block8, Bc1Encoder encoder);
// The reference BC1 decoder: endpoints expanded from 5:6:5 by bit replication, the two
// middle colours (2 c0 + c1) / 3 and (c0 + 2 c1) / 3 (4-colour mode, c0 > c1) or (c0 + c1) / 2
// and transparent black (3-colour mode), each rounded to nearest. Writes 64 bytes.
void decodeBc1Block(const std::uint8_t* block8, std::uint8_t* rgba64);

// BC4 (GL_COMPRESSED_RED_RGTC1) blocks of 16 8-bit codes (row-major) in 8 bytes: endpoints
// r0, r1, then 16 three-bit indices (texel p at bits 3p .. 3p + 2 of bytes 2..7, little-endian).
// The depth section uses code 0 for "nothing hit" (docs/format.md), so the encoder keeps 0
// exact: a block with a 0 uses the 6-value mode (r0 <= r1, index 6 = 0, index 7 = 255) with
// its endpoints over the other codes, and a block without one stb_dxt's 8-value mode
// (endpoints its minimum and maximum); in both no code other than 0 decodes to 0.
void encodeBc4Block(const std::uint8_t* codes16, std::uint8_t* block8);
// The decoded palette value of each texel in code units (0 .. 255), as float: the endpoints
// exactly, and the interpolated entries as float(numerator) * (1/7 or 1/5 as float), e.g.
// float(6 r0 + r1) * float(1/7). The shader (shaders/depth_bc4.glsl) computes the same float
// operations from the same integers, so both decode every block bit for bit alike. (GL's own
// RGTC1 decode is the same palette with implementation-defined rounding.)
void decodeBc4Block(const std::uint8_t* block8, float* codes16);

}  // namespace cslf
