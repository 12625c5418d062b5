#include "cslf/view_filter.h"

#include <atomic>
#include <cmath>
#include <vector>

#include "cslf/depth_correction.h"
#include "cslf/error.h"
#include "cslf/parallel.h"

namespace cslf {
namespace {

double largestChannel(const glm::dvec3& c) { return std::max(c.r, std::max(c.g, c.b)); }

}  // namespace

LightField filterViews(const LightField& lf, const ViewFilterOptions& o, ViewFilterStats* stats) {
    if (!lf.hasDepth() || lf.depthResolution() != lf.spatial())
        throw Error("the cross-view filter needs each view's depth at W (the capture's)");
    LightField out = lf;
    const Resolution res = lf.resolution();
    const int w = lf.spatial();
    const glm::dvec3 half = lf.box().halfExtents;
    const double tolerance = depthTolerance(lf.box(), w);
    std::atomic<std::int64_t> filtered{0}, counted{0};
    parallelFor(
        viewCount(res),
        [&](int g) {
            const ViewId v = viewOfGlobalIndex(g, res);
            if (lf.viewState(v) != ViewState::Stored) return;
            const int pair = facePairIndex(v.m, v.n);
            const glm::ivec2 grid = lf.samples(v.m);
            const glm::dvec3 p = samplePoint(v.m, v.i, v.j, grid, half);
            const auto depth = lf.viewDepth(v);
            auto target = out.view(v);
            // the neighbours' sample points, (di, dj) at (dj + r) (2r + 1) + di + r
            const int side = 2 * o.radius + 1;
            std::vector<glm::dvec3> neighbour(std::size_t(side * side));
            for (int dj = -o.radius; dj <= o.radius; ++dj) {
                for (int di = -o.radius; di <= o.radius; ++di) {
                    neighbour[std::size_t((dj + o.radius) * side + di + o.radius)] =
                        samplePoint(v.m, v.i + di, v.j + dj, grid, half);
                }
            }
            std::int64_t texels = 0, neighbours = 0;
            for (int y = 0; y < w; ++y) {
                for (int x = 0; x < w; ++x) {
                    const std::size_t k = std::size_t(y) * std::size_t(w) + std::size_t(x);
                    const glm::vec4 own = lf.texel(pair, v.i, v.j, x, y);
                    const double d = depth[k];
                    if (own.a < 1.0f || !std::isfinite(d)) continue;
                    const glm::dvec3 b = facePoint(v.n, {cellCentre(x, w), cellCentre(y, w)}, half);
                    const glm::dvec3 seen = p + d * glm::normalize(b - p);
                    glm::dvec3 sum(own), ownRgb(own);
                    double weights = 1.0;
                    for (int dj = -o.radius; dj <= o.radius; ++dj) {
                        for (int di = -o.radius; di <= o.radius; ++di) {
                            const int i = v.i + di, j = v.j + dj;
                            if ((di == 0 && dj == 0) || i < 0 || j < 0 || i >= grid.x ||
                                j >= grid.y)
                                continue;
                            const glm::dvec3& q =
                                neighbour[std::size_t((dj + o.radius) * side + di + o.radius)];
                            // the neighbour's ray through the point must leave by face m's
                            // opposite side, as every ray of face m's views does
                            const auto c = rayCoordsFromBoxPoint(q, seen - q, half);
                            if (!c || c->m != v.m) continue;
                            const int theirs = facePairIndex(v.m, c->n);
                            if (lf.viewState({v.m, i, j, c->n}) != ViewState::Stored) continue;
                            const double e = glm::length(seen - q);
                            if (std::abs(lf.depthAt(theirs, i, j, c->st) - e) > tolerance)
                                continue;  // it sees another surface there: occluded
                            const glm::dvec4 colour =
                                lf.sampleView(theirs, i, j, c->st, Kernel1D::Linear);
                            if (colour.a < 0.999) continue;  // an outline in that view
                            const glm::dvec3 rgb(colour);
                            const double allowed =
                                o.agreeAbsolute + o.agreeRelative * std::max(largestChannel(ownRgb),
                                                                             largestChannel(rgb));
                            const double off = largestChannel(glm::abs(rgb - ownRgb)) / allowed;
                            if (off >= 1.0) continue;  // view-dependent: keeps its own
                            const double weight = 1.0 - off * off;
                            sum += weight * rgb;
                            weights += weight;
                            ++neighbours;
                        }
                    }
                    ++texels;
                    target[k] = glm::vec4(glm::vec3(sum / weights), own.a);
                }
            }
            filtered += texels;
            counted += neighbours;
        },
        o.threads);
    if (stats) *stats = {filtered.load(), counted.load()};
    return out;
}

}  // namespace cslf
