#include "texel_codecs.h"

#include <algorithm>
#include <cstdint>

#include "cslf/check.h"

namespace cslf {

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

float sanitizeColour(float v, float hi) {
    if (!(v > 0.0f)) return 0.0f;  // negative and NaN
    return std::min(v, hi);
}

namespace {

void putHalf(std::byte* p, float v) {
    const std::uint16_t h = floatToHalf(v);
    p[0] = std::byte(h & 0xffu);
    p[1] = std::byte(h >> 8);
}

float getHalf(const std::byte* p) {
    return halfToFloat(
        static_cast<std::uint16_t>(std::uint16_t(p[0]) | (std::uint16_t(p[1]) << 8)));
}

}  // namespace

void encodeTile(Codec codec, int w, std::span<const glm::vec4> px, Bc1Encoder bc1,
                const TexelCurve& curve, std::byte* out) {
    CSLF_CHECK_EQ(px.size(), std::size_t(w) * std::size_t(w));
    if (isBlockCodec(codec)) CSLF_CHECK_EQ(w % 4, 0);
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
                for (int c = 0; c < 3; ++c)
                    putHalf(out + 8 * p + 2 * std::size_t(c), sanitizeColour(v[c], 65504.0f));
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
                    const std::size_t block =
                        std::size_t(by) * std::size_t(w / 4) + std::size_t(bx);
                    encodeBc1Block(rgba, reinterpret_cast<std::uint8_t*>(out + block * 8), bc1);
                }
            }
            break;
        }
    }
}

void decodeTile(Codec codec, int w, const std::byte* in, const TexelCurve& curve,
                std::span<glm::vec4> out) {
    CSLF_CHECK_EQ(out.size(), std::size_t(w) * std::size_t(w));
    if (isBlockCodec(codec)) CSLF_CHECK_EQ(w % 4, 0);
    switch (codec) {
        case Codec::Rgba8:
            for (std::size_t p = 0; p < out.size(); ++p) {
                const std::byte* t = in + 4 * p;
                out[p] =
                    glm::vec4(curve.decode8(std::uint8_t(t[0])), curve.decode8(std::uint8_t(t[1])),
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
                    const std::size_t block =
                        std::size_t(by) * std::size_t(w / 4) + std::size_t(bx);
                    decodeBc1Block(reinterpret_cast<const std::uint8_t*>(in + block * 8), rgba);
                    for (int r = 0; r < 4; ++r) {
                        for (int c = 0; c < 4; ++c) {
                            const std::uint8_t* p = rgba + 4 * (4 * r + c);
                            out[std::size_t(4 * by + r) * std::size_t(w) +
                                std::size_t(4 * bx + c)] =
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

}  // namespace cslf
