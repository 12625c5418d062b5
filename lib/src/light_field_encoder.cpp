// Views to a LightFieldFile: each view encoded on its own, then the stored ones placed in the
// atlas once it is known which are empty.
#include <algorithm>
#include <limits>

#include "atlas_layout.h"
#include "cslf/check.h"
#include "cslf/error.h"
#include "cslf/light_field_file.h"
#include "cslf/parallel.h"
#include "depth_codecs.h"
#include "file_validation.h"
#include "memory_policy.h"
#include "texel_codecs.h"

namespace cslf {

namespace {

// Empty: every value is 0 after any codec's clamp (!(v > 0) is what each of them stores as
// 0) and no depth is finite (encodeDepth's test), so the view reads back exactly as nothing.
bool isEmptyView(std::span<const glm::vec4> rgba, std::span<const float> depth) {
    for (const glm::vec4& v : rgba) {
        if (v.r > 0.0f || v.g > 0.0f || v.b > 0.0f || v.a > 0.0f) return false;
    }
    for (float d : depth) {
        if (d >= 0.0f && d < std::numeric_limits<float>::infinity()) return false;
    }
    return true;
}

}  // namespace

LightFieldFile encodeViews(const Box& box, Resolution res, const EncodeOptions& options,
                           const ViewSource& source) {
    const AtlasLayout dense = chooseAtlasLayout(res, viewCount(res));
    throwIfProblem(blockCodecSpatialProblem(options.codec, res.spatial));
    const int div = options.depthDivisor;
    if (div != 0 && div != 1 && div != 2 && div != 4) {
        throw Error("depth divisor must be 0 (none), 1, 2 or 4");
    }
    if (div > 1 && res.spatial % div != 0) {
        throw Error("spatial resolution " + std::to_string(res.spatial) +
                    " is not divisible by the depth divisor " + std::to_string(div));
    }
    const bool bc4 = div > 0 && options.depthCodec == DepthCodec::Bc4;
    if (bc4) throwIfProblem(bc4DepthProblem(res.spatial / div));
    // The worst case, every view stored, must fit: the views are encoded before it is known
    // how many are empty.
    const std::uint64_t payloadBytes =
        layerByteSize(options.codec,
                      std::uint64_t(dense.tilesPerSide) * std::uint64_t(res.spatial)) *
        std::uint64_t(dense.layers);
    checkPayloadFitsMemory(payloadBytes);
    throwIfProblem(log2CodecProblem(options.colourEncoding, options.codec));
    const TexelCurve curve = options.colourEncoding == ColourEncoding::Log2
                                 ? TexelCurve::log2(options.log2Range)
                                 : TexelCurve::srgb();
    const int views = viewCount(res);
    const int w = res.spatial;
    const std::size_t w2 = std::size_t(w) * std::size_t(w);
    const int dr = div > 0 ? w / div : 0;
    const std::size_t d2 = std::size_t(dr) * std::size_t(dr);
    // Pass 1: every captured view into its own tile (the slots depend on which are empty).
    struct EncodedView {
        std::uint32_t state = kEmptyView;  // kEmptyView, kMissingView, or 0 for stored
        std::vector<std::byte> tile;
        std::vector<std::uint16_t> depth;
        std::vector<float> fraction;  // bc4: depthFractions
    };
    std::vector<EncodedView> encoded(static_cast<std::size_t>(views));
    parallelFor(
        views,
        [&](int g) {
            EncodedView& e = encoded[std::size_t(g)];
            if (options.captured && !options.captured(g)) {
                e.state = kMissingView;
                return;
            }
            thread_local std::vector<glm::vec4> rgba;
            thread_local std::vector<float> depth;
            rgba.assign(w2, glm::vec4(0.0f));
            depth.assign(div > 0 ? w2 : 0, std::numeric_limits<float>::infinity());
            source(g, rgba, depth);
            if (isEmptyView(rgba, depth)) return;
            e.state = 0;
            e.tile.resize(tileBytes(options.codec, w));
            encodeTile(options.codec, w, rgba, options.bc1, curve, e.tile.data());
            if (bc4) {
                e.fraction.resize(d2);
                depthFractions(box, res, viewOfGlobalIndex(g, res), w, dr, depth,
                               e.fraction.data());
            } else if (div > 0) {
                e.depth.resize(d2);
                encodeDepth(w, dr, depth, e.depth.data());
            }
        },
        options.threads);
    // BC4: the range of the fractions over every view.
    float lo = 1.0f, hi = 0.0f;
    for (const EncodedView& e : encoded) {
        for (float q : e.fraction) {
            if (q < 0.0f) continue;
            lo = std::min(lo, q);
            hi = std::max(hi, q);
        }
    }
    if (lo > hi) lo = 0.0f, hi = 1.0f;  // nothing hit anywhere

    LightFieldFile f;
    f.box = box;
    f.res = res;
    f.codec = options.codec;
    f.depthResolution = dr;
    f.depthCodec = bc4 ? DepthCodec::Bc4 : DepthCodec::Half;
    if (bc4) f.depthRange = {lo, hi};
    f.colourEncoding = options.colourEncoding;
    if (f.colourEncoding == ColourEncoding::Log2) f.log2Range = options.log2Range;
    f.viewSlots.resize(std::size_t(views));
    std::uint32_t stored = 0;
    for (int g = 0; g < views; ++g) {
        const std::uint32_t s = encoded[std::size_t(g)].state;
        f.viewSlots[std::size_t(g)] = s == 0 ? stored++ : s;
    }
    const AtlasLayout layout = chooseAtlasLayout(res, stored);
    f.tilesPerSide = layout.tilesPerSide;
    f.layers = layout.layers;
    f.layerBytes =
        static_cast<std::size_t>(layerByteSize(options.codec, std::uint64_t(f.layerSize())));
    f.payload.assign(f.layerBytes * std::size_t(f.layers), std::byte{0});
    const std::size_t blockBytes = bc4 ? d2 / 2 : 0;  // (dr / 4)^2 blocks of 8 bytes
    if (bc4) {
        f.depthBlocks.resize(std::size_t(stored) * blockBytes);
    } else {
        f.depth.resize(std::size_t(stored) * d2);
    }
    // Pass 2: each stored tile into its slot's place in the atlas, its depth at its slot.
    parallelFor(
        views,
        [&](int g) {
            EncodedView& e = encoded[std::size_t(g)];
            if (f.viewState(g) != ViewState::Stored) return;
            const TileLocation t = f.tile(g);
            const TileRows r = tileRows(f, t);
            CSLF_CHECK_EQ(e.tile.size(), r.rows * r.rowBytes);
            std::byte* layer = f.layer(t.layer).data() + r.first;
            for (std::size_t row = 0; row < r.rows; ++row) {
                std::copy_n(e.tile.data() + row * r.rowBytes, r.rowBytes,
                            layer + row * r.layerRowBytes);
            }
            if (bc4) {
                encodeDepthBc4(
                    dr, e.fraction.data(), lo, hi,
                    f.depthBlocks.data() + std::size_t(f.viewSlots[std::size_t(g)]) * blockBytes);
            } else {
                std::copy(e.depth.begin(), e.depth.end(),
                          f.depth.begin() + std::ptrdiff_t(f.viewSlots[std::size_t(g)] * d2));
            }
            e = EncodedView{};
        },
        options.threads);
    return f;
}

LightFieldFile encodeLightField(const LightField& lf, Codec codec, int threads,
                                DepthCodec depthCodec, ColourEncoding colourEncoding,
                                Log2Range log2Range) {
    EncodeOptions options;
    options.codec = codec;
    options.colourEncoding = colourEncoding;
    options.log2Range = log2Range;
    options.depthCodec = depthCodec;
    options.threads = threads;
    options.depthDivisor = lf.hasDepth() ? lf.spatial() / lf.depthResolution() : 0;
    const Resolution res = lf.resolution();
    const int w = lf.spatial(), div = options.depthDivisor;
    options.captured = [&](int g) {
        return lf.viewState(viewOfGlobalIndex(g, res)) != ViewState::Missing;
    };
    return encodeViews(
        lf.box(), lf.resolution(), options,
        [&](int g, std::span<glm::vec4> rgba, std::span<float> depth) {
            const ViewId v = viewOfGlobalIndex(g, res);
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

}  // namespace cslf
