// How rgba8 and bc1 store colour (docs/format.md, "Colour encodings"): 8-bit codes of the
// sRGB curve of values clamped to [0, 1] (encoding 0, every version), or of a log2 curve over
// [0, white] (encoding 1, version 6) that keeps the highlights a view transform such as Filmic
// or AgX still shows below white (16 scene-linear, where the sRGB codes stop at 1).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace cslf {

enum class ColourEncoding : std::uint32_t {
    Srgb = 0,  // rgba8 / bc1: sRGB codes of [0, 1]; rgba16f: linear (its only encoding)
    Log2 = 1,  // rgba8 / bc1: code c = (log2(v + 2^low) - low) / (high - low)
};
std::string_view colourEncodingName(ColourEncoding e);  // "srgb", "log2"
std::optional<ColourEncoding> parseColourEncoding(std::string_view name);

// The log2 curve's range in stops: code 0 is 0 exactly, code 1 is 2^high - 2^low (white);
// low sets how dark a value keeps its relative precision. Readers check low < high, both in
// [-24, 24].
struct Log2Range {
    float low = -8.0f;
    float high = 4.0f;
    bool operator==(const Log2Range&) const = default;
};
inline constexpr float kLog2RangeLimit = 24.0f;
// The range whose white is `white` (scene-linear, > 0), low kept.
Log2Range log2RangeForWhite(float white, float low = -8.0f);

// The 8-bit codes of rgba8 and bc1 colour in one encoding: encode rounds to the nearest of 256
// codes of the curve (clamping to its range, NaN as 0); decode is what a sampler's texel reads
// and the shader computes from it (shaders/light_field.frag, decodeCodes), in float:
// exp2(low + c (high - low)) - exp2(low) with c = code / 255.
class TexelCurve {
public:
    static TexelCurve srgb();
    static TexelCurve log2(Log2Range range);
    std::uint8_t encode8(float linear) const;
    float decode8(std::uint8_t code) const { return decode_[code]; }

private:
    TexelCurve() = default;
    bool srgb_ = true;
    Log2Range range_;
    std::array<float, 256> decode_{};
};

}  // namespace cslf
