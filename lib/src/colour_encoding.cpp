#include "cslf/colour_encoding.h"

#include <algorithm>
#include <cmath>

#include "cslf/block_codec.h"

namespace cslf {

std::string_view colourEncodingName(ColourEncoding e) {
    return e == ColourEncoding::Log2 ? "log2" : "srgb";
}

std::optional<ColourEncoding> parseColourEncoding(std::string_view name) {
    if (name == "srgb") return ColourEncoding::Srgb;
    if (name == "log2") return ColourEncoding::Log2;
    return std::nullopt;
}

Log2Range log2RangeForWhite(float white, float low) {
    return {low, float(std::log2(double(white) + std::exp2(double(low))))};
}

TexelCurve TexelCurve::srgb() {
    TexelCurve t;
    for (int k = 0; k < 256; ++k) t.decode_[std::size_t(k)] = srgbDecode8(std::uint8_t(k));
    return t;
}

TexelCurve TexelCurve::log2(Log2Range range) {
    TexelCurve t;
    t.srgb_ = false;
    t.range_ = range;
    for (int k = 0; k < 256; ++k) {
        const float c = float(k) / 255.0f;
        t.decode_[std::size_t(k)] =
            std::exp2(range.low + c * (range.high - range.low)) - std::exp2(range.low);
    }
    return t;
}

std::uint8_t TexelCurve::encode8(float linear) const {
    if (srgb_) return srgbEncode8(linear);
    if (!(linear > 0.0f)) return 0;  // NaN, negative and 0
    const double c = (std::log2(double(linear) + std::exp2(double(range_.low))) - range_.low) /
                     (double(range_.high) - range_.low);
    return std::uint8_t(std::lround(std::clamp(c, 0.0, 1.0) * 255.0));
}

}  // namespace cslf
