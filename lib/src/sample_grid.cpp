#include "cslf/sample_grid.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "cslf/error.h"

namespace cslf {

Resolution withFaceSamples(const std::array<glm::ivec2, kFaceCount>& samples, int spatial) {
    Resolution res;
    res.spatial = spatial;
    res.faceSamples = samples;
    for (const glm::ivec2& s : samples) {
        if (s.x < 1 || s.y < 1) {
            throw Error("a face's sample grid must be at least 1 x 1, got " + std::to_string(s.x) +
                        " x " + std::to_string(s.y));
        }
        res.angular = std::max(res.angular, std::max(s.x, s.y));
    }
    return res;
}

std::array<glm::ivec2, kFaceCount> proportionalFaceSamples(const Box& box, int angular) {
    const glm::dvec3 side = 2.0 * box.halfExtents;
    const double longest = std::max(side.x, std::max(side.y, side.z));
    const auto count = [&](int axis) {
        return std::max(1, int(std::floor(double(angular) * side[axis] / longest + 0.5)));
    };
    std::array<glm::ivec2, kFaceCount> out{};
    for (int f = 0; f < kFaceCount; ++f) {
        out[std::size_t(f)] = {count(axisOf(faceU(f))), count(axisOf(faceV(f)))};
    }
    return out;
}

int pairOfGlobalIndex(int g, const Resolution& res) {
    int pair = 0, next = viewsOfPair(res, 0);  // next: the first view of pair + 1
    while (pair + 1 < kFacePairCount && next <= g) next += viewsOfPair(res, ++pair);
    return pair;
}

ViewId viewOfGlobalIndex(int g, const Resolution& res) {
    const int pair = pairOfGlobalIndex(g, res);
    const FacePair fp = facePairOf(pair);
    const int r = g - pairViewBase(res, pair), nu = res.samples(fp.m).x;
    return {fp.m, r % nu, r / nu, fp.n};
}

}  // namespace cslf
