// The sample grids: Nu x Nv sample points on each face (angular; N x N in the paper's cube),
// W x W pixels per view (spatial), and the global numbering of views (docs/conventions.md).
#pragma once

#include <array>

#include <glm/glm.hpp>

#include "cslf/box.h"

namespace cslf {

// Cell centre k of a grid of `count` cells over [0, 1].
template <typename T = double>
constexpr T cellCentre(int k, int count) {
    return (T(k) + T(0.5)) / T(count);
}

// Sample point (i, j) of a face's grid of grid.x x grid.y points, box-local, on face m
// (docs/conventions.md: the points sit at the cells' centres).
inline glm::dvec3 samplePoint(int m, int i, int j, glm::ivec2 grid, const glm::dvec3& half) {
    return facePoint(m, {cellCentre(i, grid.x), cellCentre(j, grid.y)}, half);
}

// Continuous grid coordinate of x in [0, 1]: cell centre k is at k.
template <typename T>
constexpr T gridCoordinate(T x, int count) {
    return x * T(count) - T(0.5);
}

// The resolution of a light field. Face f carries samples(f) = (Nu, Nv) sample points along
// its u and v axes: N x N on every face unless faceSamples says otherwise (a tight box's
// grids proportional to its sides). W x W pixels per view.
struct Resolution {
    int angular = 0;  // N: the count along the box's longest side (the largest of all counts)
    int spatial = 0;  // W
    std::array<glm::ivec2, kFaceCount> faceSamples{};  // all (0, 0): N x N on every face

    constexpr glm::ivec2 samples(int face) const {
        const glm::ivec2 s = faceSamples[std::size_t(face)];
        return s.x > 0 ? s : glm::ivec2(angular);
    }
    constexpr bool uniform() const {
        for (int f = 0; f < kFaceCount; ++f) {
            if (samples(f) != glm::ivec2(angular)) return false;
        }
        return true;
    }
};

// The same resolution with these per-face counts; N is their largest.
Resolution withFaceSamples(const std::array<glm::ivec2, kFaceCount>& samples, int spatial);
// The grids proportional to the box's sides, N along the longest (docs/conventions.md):
// Nu = max(1, floor(N Lu / Lmax + 0.5)), Nv likewise, Lu and Lv the face's side lengths.
std::array<glm::ivec2, kFaceCount> proportionalFaceSamples(const Box& box, int angular);

// One captured view: from sample (i, j) of face m toward face n.
struct ViewId {
    int m = 0;
    int i = 0;
    int j = 0;
    int n = 0;
};

// Views of pair (m, n): the sample points of face m.
constexpr int viewsOfPair(const Resolution& res, int pair) {
    const glm::ivec2 s = res.samples(facePairOf(pair).m);
    return s.x * s.y;
}
// Global view index of the first view of `pair`: the views of the pairs before it.
constexpr int pairViewBase(const Resolution& res, int pair) {
    int base = 0;
    for (int p = 0; p < pair; ++p) base += viewsOfPair(res, p);
    return base;
}
constexpr int viewCount(const Resolution& res) { return pairViewBase(res, kFacePairCount); }
// Global view index of sample (i, j) of face pair `pair`: base(pair) + j Nu + i (pair N^2 +
// j N + i on uniform grids).
constexpr int globalViewIndex(const Resolution& res, int pair, int i, int j) {
    return pairViewBase(res, pair) + j * res.samples(facePairOf(pair).m).x + i;
}
// The pair that view g belongs to, and the view itself.
int pairOfGlobalIndex(int g, const Resolution& res);
ViewId viewOfGlobalIndex(int g, const Resolution& res);

}  // namespace cslf
