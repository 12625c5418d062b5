#include "depth_codecs.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cslf/block_codec.h"
#include "cslf/check.h"

namespace cslf {

std::string_view depthCodecName(DepthCodec c) {
    switch (c) {
        case DepthCodec::Half: return "half";
        case DepthCodec::Bc4: return "bc4";
    }
    return "?";
}

std::optional<DepthStorage> parseDepthStorage(std::string_view name) {
    if (name == "full") return DepthStorage{1, DepthCodec::Half};
    if (name == "half") return DepthStorage{2, DepthCodec::Half};
    if (name == "quarter") return DepthStorage{4, DepthCodec::Half};
    if (name == "bc4") return DepthStorage{1, DepthCodec::Bc4};
    if (name == "bc4-half") return DepthStorage{2, DepthCodec::Bc4};
    return std::nullopt;
}

double depthTexelRayLength(const Box& box, Resolution res, const ViewId& v, int x, int y, int d) {
    const glm::dvec3 p = samplePoint(v.m, v.i, v.j, res.samples(v.m), box.halfExtents);
    const glm::dvec3 b = facePoint(v.n, {(x + 0.5) / d, (y + 0.5) / d}, box.halfExtents);
    return glm::length(b - p);
}

// The nearest distance among the pixels of depth texel (x, y), div x div pixels of a w x w
// view; infinity where none hits (NaN and negatives count as nothing hit).
namespace {

float nearestInTexel(std::span<const float> d, int w, int div, int x, int y) {
    float m = std::numeric_limits<float>::infinity();
    for (int yy = 0; yy < div; ++yy) {
        for (int xx = 0; xx < div; ++xx) {
            const float v =
                d[std::size_t(y * div + yy) * std::size_t(w) + std::size_t(x * div + xx)];
            if (v >= 0.0f && v < m) m = v;
        }
    }
    return m;
}

}  // namespace

void encodeDepth(int w, int dr, std::span<const float> d, std::uint16_t* out) {
    for (int y = 0; y < dr; ++y) {
        for (int x = 0; x < dr; ++x) {
            out[std::size_t(y) * std::size_t(dr) + std::size_t(x)] =
                floatToHalf(nearestInTexel(d, w, w / dr, x, y));
        }
    }
}

void depthFractions(const Box& box, Resolution res, const ViewId& v, int w, int dr,
                    std::span<const float> d, float* out) {
    for (int y = 0; y < dr; ++y) {
        for (int x = 0; x < dr; ++x) {
            const float m = nearestInTexel(d, w, w / dr, x, y);
            out[std::size_t(y) * std::size_t(dr) + std::size_t(x)] =
                std::isfinite(m)
                    ? float(std::clamp(double(m) / depthTexelRayLength(box, res, v, x, y, dr), 0.0,
                                       1.0))
                    : -1.0f;
        }
    }
}

void encodeDepthBc4(int dr, const float* q, float lo, float hi, std::uint8_t* blocks) {
    CSLF_CHECK_EQ(dr % 4, 0);
    const double scale = hi > lo ? 254.0 / (double(hi) - double(lo)) : 0.0;
    std::uint8_t codes[16];
    for (int by = 0; by < dr / 4; ++by) {
        for (int bx = 0; bx < dr / 4; ++bx) {
            for (int r = 0; r < 4; ++r) {
                for (int c = 0; c < 4; ++c) {
                    const float v =
                        q[std::size_t(4 * by + r) * std::size_t(dr) + std::size_t(4 * bx + c)];
                    codes[4 * r + c] =
                        v < 0.0f
                            ? 0
                            : std::uint8_t(
                                  1 + std::clamp(std::lround((double(v) - lo) * scale), 0L, 254L));
                }
            }
            encodeBc4Block(codes,
                           blocks + (std::size_t(by) * std::size_t(dr / 4) + std::size_t(bx)) * 8);
        }
    }
}

void decodeViewDepth(const LightFieldFile& f, int g, std::span<float> out) {
    std::fill(out.begin(), out.end(), std::numeric_limits<float>::infinity());
    if (f.depthCodec == DepthCodec::Half) {
        const auto in = f.viewDepth(g);  // empty for empty and missing views
        for (std::size_t k = 0; k < in.size(); ++k) out[k] = halfToFloat(in[k]);
        return;
    }
    const auto blocks = f.viewDepthBlocks(g);
    if (blocks.empty()) return;
    const int d = f.depthResolution;
    const ViewId v = viewOfGlobalIndex(g, f.res);
    const double lo = f.depthRange[0], step = (double(f.depthRange[1]) - lo) / 254.0;
    float codes[16];
    for (int by = 0; by < d / 4; ++by) {
        for (int bx = 0; bx < d / 4; ++bx) {
            decodeBc4Block(
                blocks.data() + (std::size_t(by) * std::size_t(d / 4) + std::size_t(bx)) * 8,
                codes);
            for (int r = 0; r < 4; ++r) {
                for (int c = 0; c < 4; ++c) {
                    const float code = codes[4 * r + c];
                    if (code == 0.0f) continue;  // nothing hit
                    const int x = 4 * bx + c, y = 4 * by + r;
                    out[std::size_t(y) * std::size_t(d) + std::size_t(x)] =
                        float((lo + (double(code) - 1.0) * step) *
                              depthTexelRayLength(f.box, f.res, v, x, y, d));
                }
            }
        }
    }
}

std::vector<float> decodeDepth(const LightFieldFile& f) {
    const std::size_t d2 = std::size_t(f.depthResolution) * std::size_t(f.depthResolution);
    std::vector<float> out(std::size_t(f.views()) * d2, std::numeric_limits<float>::infinity());
    for (int g = 0; g < f.views(); ++g) {
        decodeViewDepth(f, g, std::span<float>(out).subspan(std::size_t(g) * d2, d2));
    }
    return out;
}

}  // namespace cslf
