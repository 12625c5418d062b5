#include "cslf/light_field.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cslf/depth_correction.h"
#include "cslf/edge_aware.h"
#include "cslf/error.h"

namespace cslf {

LightField::LightField(const Box& box, Resolution res) : box_(box), res_(res) {
    if (res.angular < 1 || res.spatial < 1) {
        throw Error("light field resolution must be at least 1x1 samples and 1x1 pixels");
    }
    // Every face count in 1..N, the largest N: what the file format can say (withFaceSamples).
    int largest = 0;
    for (int f = 0; f < kFaceCount; ++f) {
        const glm::ivec2 s = res.samples(f);
        if (s.x < 1 || s.y < 1 || s.x > res.angular || s.y > res.angular) {
            throw Error("face " + std::string(kFaceNames[std::size_t(f)]) + "'s sample grid " +
                        std::to_string(s.x) + "x" + std::to_string(s.y) + " is not within 1.." +
                        std::to_string(res.angular) + " (N)");
        }
        largest = std::max(largest, std::max(s.x, s.y));
    }
    if (largest != res.angular) {
        throw Error("the largest face sample count is " + std::to_string(largest) + ", N is " +
                    std::to_string(res.angular));
    }
    for (int p = 0; p < kFacePairCount; ++p) pairBase_[std::size_t(p)] = pairViewBase(res, p);
    const std::size_t views = static_cast<std::size_t>(viewCount(res));
    texels_.resize(views * static_cast<std::size_t>(res.spatial) *
                   static_cast<std::size_t>(res.spatial));
    states_.assign(views, ViewState::Stored);
}

void LightField::setViewState(const ViewId& v, ViewState s) {
    states_[viewIndex(v)] = s;
    if (s != ViewState::Stored) {
        const auto pixels = view(v);
        std::fill(pixels.begin(), pixels.end(), glm::vec4(0.0f));
        if (hasDepth()) {
            const auto depth = viewDepth(v);
            std::fill(depth.begin(), depth.end(), std::numeric_limits<float>::infinity());
        }
    }
}

bool LightField::covers(const RayCoords& c) const {
    const glm::ivec2 n = res_.samples(c.m);
    const int i = taps1D(Kernel1D::Nearest, gridCoordinate(c.uv.x, n.x), n.x).index[0];
    const int j = taps1D(Kernel1D::Nearest, gridCoordinate(c.uv.y, n.y), n.y).index[0];
    return viewState({c.m, i, j, c.n}) != ViewState::Missing;
}

std::span<glm::vec4> LightField::view(const ViewId& v) {
    const std::size_t w = static_cast<std::size_t>(res_.spatial);
    return {texels_.data() + texelIndex(facePairIndex(v.m, v.n), v.i, v.j, 0, 0), w * w};
}

std::span<const glm::vec4> LightField::view(const ViewId& v) const {
    const std::size_t w = static_cast<std::size_t>(res_.spatial);
    return {texels_.data() + texelIndex(facePairIndex(v.m, v.n), v.i, v.j, 0, 0), w * w};
}

void LightField::allocateDepth(int resolution) {
    const int w = res_.spatial;
    if (resolution < 1 || resolution > w || w % resolution != 0 ||
        (w / resolution != 1 && w / resolution != 2 && w / resolution != 4)) {
        throw Error("depth resolution " + std::to_string(resolution) +
                    " is not W, W/2 or W/4 (W = " + std::to_string(w) + ")");
    }
    depthResolution_ = resolution;
    depth_.assign(texels_.size() / (std::size_t(w) * std::size_t(w)) * std::size_t(resolution) *
                      std::size_t(resolution),
                  std::numeric_limits<float>::infinity());
}

std::span<float> LightField::viewDepth(const ViewId& v) {
    const std::size_t d2 = std::size_t(depthResolution_) * std::size_t(depthResolution_);
    return {depth_.data() + viewIndex(v) * d2, d2};
}

std::span<const float> LightField::viewDepth(const ViewId& v) const {
    const std::size_t d2 = std::size_t(depthResolution_) * std::size_t(depthResolution_);
    return {depth_.data() + viewIndex(v) * d2, d2};
}

float LightField::depthAt(int pair, int i, int j, const glm::dvec2& st) const {
    const int d = depthResolution_;
    const int x = std::clamp(static_cast<int>(std::floor(st.x * d)), 0, d - 1);
    const int y = std::clamp(static_cast<int>(std::floor(st.y * d)), 0, d - 1);
    return depth_[viewIndex(pair, i, j) * std::size_t(d) * std::size_t(d) +
                  std::size_t(y) * std::size_t(d) + std::size_t(x)];
}

glm::dvec4 LightField::sampleView(int pair, int i, int j, const glm::dvec2& st,
                                  Kernel1D spatial) const {
    const int w = res_.spatial;
    const auto ts = taps1D(spatial, gridCoordinate(st.x, w), w);
    const auto tt = taps1D(spatial, gridCoordinate(st.y, w), w);
    glm::dvec4 sum(0.0);
    for (int y = 0; y < tt.count; ++y) {
        for (int x = 0; x < ts.count; ++x) {
            sum += ts.weight[x] * tt.weight[y] *
                   glm::dvec4(texel(pair, i, j, ts.index[x], tt.index[y]));
        }
    }
    return sum;
}

glm::vec4 LightField::sample(const RayCoords& c, Interp mode) const {
    if (isDepthCorrected(mode)) return sampleDepthCorrected(*this, c, mode);
    if (isEdgeAware(mode)) return sampleEdgeAware(*this, c);
    const int pair = facePairIndex(c.m, c.n);
    const glm::ivec2 n = res_.samples(c.m);
    const auto tu = taps1D(angularKernel(mode), gridCoordinate(c.uv.x, n.x), n.x);
    const auto tv = taps1D(angularKernel(mode), gridCoordinate(c.uv.y, n.y), n.y);
    glm::dvec4 sum(0.0);
    for (int b = 0; b < tv.count; ++b) {
        for (int a = 0; a < tu.count; ++a) {
            sum += tu.weight[a] * tv.weight[b] *
                   sampleView(pair, tu.index[a], tv.index[b], c.st, spatialKernel(mode));
        }
    }
    return glm::vec4(sum);
}

}  // namespace cslf
