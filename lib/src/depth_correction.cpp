#include "cslf/depth_correction.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "cslf/error.h"
#include "cslf/light_field.h"
#include "cslf/sample_grid.h"

namespace cslf {

namespace {

// Where the ray from sample point p (on face m) through x leaves the box; nothing if that ray
// does not enter through face m (x on face m itself, or x = p).
struct Reprojection {
    int n = -1;
    glm::dvec2 st{};
};
std::optional<Reprojection> reproject(int m, const glm::dvec3& p, const glm::dvec3& x,
                                      const glm::dvec3& half) {
    const auto r = rayCoordsFromBoxPoint(p, x - p, half);
    if (!r || r->m != m) return std::nullopt;
    return Reprojection{r->n, r->st};
}

glm::dvec3 samplePoint(int m, int i, int j, glm::ivec2 samples, const glm::dvec3& half) {
    return facePoint<double>(m, {cellCentre(i, samples.x), cellCentre(j, samples.y)}, half);
}

}  // namespace

glm::vec4 sampleDepthCorrected(const LightField& lf, const RayCoords<double>& c, Interp mode) {
    if (!lf.hasDepth()) {
        throw Error(std::string(interpName(mode)) + " needs the light field's depth, and it has none");
    }
    const glm::dvec3 half = lf.box().halfExtents;
    const glm::ivec2 n = lf.samples(c.m);  // taps on other exit faces share face m's grid
    const BoxSegment<double> seg = segmentOf(c, half);
    const glm::dvec3 a = seg.from;
    const double length = glm::length(seg.to - seg.from);
    const glm::dvec3 dir = (seg.to - seg.from) / length;

    const auto tu = taps1D(angularKernel(mode), gridCoordinate(c.uv.x, n.x), n.x);
    const auto tv = taps1D(angularKernel(mode), gridCoordinate(c.uv.y, n.y), n.y);
    const auto nearest = [](double x, int count) {
        return taps1D(Kernel1D::Nearest, gridCoordinate(x, count), count).index[0];
    };
    const int i0 = nearest(c.uv.x, n.x), j0 = nearest(c.uv.y, n.y);
    const glm::dvec3 p0 = samplePoint(c.m, i0, j0, n, half);

    // 1. The surface point: z along the ray from a. First the nearest surface that the four
    // closest sample points see on their rays towards b (the paper's rays): at an occlusion
    // edge some of them see the occluder, so it gets no holes. Then refined from the nearest
    // sample point, whose view of x decides which side of the edge the ray is on.
    double z = length;
    bool surface = false;
    const auto bl = taps1D(Kernel1D::Linear, gridCoordinate(c.uv.x, n.x), n.x);
    const auto bv = taps1D(Kernel1D::Linear, gridCoordinate(c.uv.y, n.y), n.y);
    const int pairN = facePairIndex(c.m, c.n);
    for (int b = 0; b < 2; ++b) {
        for (int q = 0; q < 2; ++q) {
            const double d = lf.depthAt(pairN, bl.index[q], bv.index[b], c.st);
            if (!std::isfinite(d)) continue;
            const glm::dvec3 p = samplePoint(c.m, bl.index[q], bv.index[b], n, half);
            const glm::dvec3 seen = p + d * glm::normalize(seg.to - p);
            const double zk = glm::clamp(glm::dot(seen - a, dir), 1e-3 * length, length);
            if (!surface || zk < z) z = zk;
            surface = true;
        }
    }
    for (int iteration = 0; surface && iteration < kDepthIterations; ++iteration) {
        const glm::dvec3 x = a + z * dir;
        const auto r = reproject(c.m, p0, x, half);
        if (!r) break;
        const double d = lf.depthAt(facePairIndex(c.m, r->n), i0, j0, r->st);
        if (!std::isfinite(d)) break;
        const glm::dvec3 seen = p0 + d * glm::normalize(x - p0);
        z = glm::clamp(glm::dot(seen - a, dir), 1e-3 * length, length);
    }
    const glm::dvec3 x = a + z * dir;

    // 2 and 3. Each tap reads its view through x and says whether it sees x there.
    const Kernel1D spatial = spatialKernel(mode);
    const double faceSize = 2.0 * std::max(half.x, std::max(half.y, half.z));
    const double tolerance = kDepthTolerance * faceSize / lf.depthResolution();
    const auto tapColour = [&](int i, int j, bool& consistent) {
        const glm::dvec3 p = samplePoint(c.m, i, j, n, half);
        const auto r = reproject(c.m, p, x, half);
        const int exitFace = r ? r->n : c.n;
        const glm::dvec2 st = r ? r->st : c.st;
        const int pair = facePairIndex(c.m, exitFace);
        const double d = lf.depthAt(pair, i, j, st);
        const double expected = glm::length(x - p);
        consistent = surface ? std::abs(d - expected) <= tolerance : !std::isfinite(d);
        return lf.sampleView(pair, i, j, st, spatial);
    };
    // Where every tap agrees, the mode's own weights; where some disagree (an occlusion edge),
    // the side with the larger share of the (positive parts of the) weights, renormalised: a
    // convex blend of one surface's views.
    glm::dvec4 all(0.0), agreeing(0.0), disagreeing(0.0);
    double agreeingWeight = 0.0, disagreeingWeight = 0.0;
    for (int b = 0; b < tv.count; ++b) {
        for (int q = 0; q < tu.count; ++q) {
            bool consistent = true;
            const double w = tu.weight[q] * tv.weight[b];
            const double share = std::max(w, 0.0);
            const glm::dvec4 colour = tapColour(tu.index[q], tv.index[b], consistent);
            all += w * colour;
            if (consistent) {
                agreeing += share * colour;
                agreeingWeight += share;
            } else {
                disagreeing += share * colour;
                disagreeingWeight += share;
            }
        }
    }
    const glm::dvec4 sum = disagreeingWeight == 0.0          ? all
                           : agreeingWeight >= disagreeingWeight ? agreeing / agreeingWeight
                                                                 : disagreeing / disagreeingWeight;
    return glm::vec4(sum);
}

}  // namespace cslf
