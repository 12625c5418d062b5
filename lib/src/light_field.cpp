#include "cslf/light_field.h"

#include <algorithm>

#include "cslf/error.h"

namespace cslf {

LightField::LightField(const Box& box, Resolution res) : box_(box), res_(res) {
    if (res.angular < 1 || res.spatial < 1) {
        throw Error("light field resolution must be at least 1x1 samples and 1x1 pixels");
    }
    texels_.resize(static_cast<std::size_t>(kFacePairCount) * res.angular * res.angular *
                   res.spatial * res.spatial);
    states_.assign(static_cast<std::size_t>(kFacePairCount) * res.angular * res.angular,
                   ViewState::Stored);
}

void LightField::setViewState(const ViewId& v, ViewState s) {
    states_[stateIndex(v)] = s;
    if (s != ViewState::Stored) {
        const auto pixels = view(v);
        std::fill(pixels.begin(), pixels.end(), glm::vec4(0.0f));
    }
}

bool LightField::covers(const RayCoords<double>& c) const {
    const int n = res_.angular;
    const int i = taps1D(Kernel1D::Nearest, gridCoordinate(c.uv.x, n), n).index[0];
    const int j = taps1D(Kernel1D::Nearest, gridCoordinate(c.uv.y, n), n).index[0];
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

glm::vec4 LightField::sample(const RayCoords<double>& c, Interp mode) const {
    const int pair = facePairIndex(c.m, c.n);
    const int n = res_.angular, w = res_.spatial;
    const auto tu = taps1D(angularKernel(mode), gridCoordinate(c.uv.x, n), n);
    const auto tv = taps1D(angularKernel(mode), gridCoordinate(c.uv.y, n), n);
    const auto ts = taps1D(spatialKernel(mode), gridCoordinate(c.st.x, w), w);
    const auto tt = taps1D(spatialKernel(mode), gridCoordinate(c.st.y, w), w);
    glm::dvec4 sum(0.0);
    for (int b = 0; b < tv.count; ++b) {
        for (int a = 0; a < tu.count; ++a) {
            const double wuv = tu.weight[a] * tv.weight[b];
            for (int y = 0; y < tt.count; ++y) {
                for (int x = 0; x < ts.count; ++x) {
                    const double wt = wuv * ts.weight[x] * tt.weight[y];
                    sum += wt * glm::dvec4(texel(pair, tu.index[a], tv.index[b], ts.index[x],
                                                 tt.index[y]));
                }
            }
        }
    }
    return glm::vec4(sum);
}

}  // namespace cslf
