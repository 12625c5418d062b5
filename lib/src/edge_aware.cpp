#include "cslf/edge_aware.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "cslf/depth_correction.h"
#include "cslf/error.h"
#include "cslf/light_field.h"
#include "cslf/sample_grid.h"

namespace cslf {

namespace {

struct Tap {
    int i = 0, j = 0;
    double w = 0.0;
    glm::dvec3 p{};
};

// Where the ray from p (on face m) along dir leaves the box: its exit face and (s, t); false
// when it does not enter through face m.
bool exitOf(int m, const glm::dvec3& p, const glm::dvec3& dir, const glm::dvec3& half, int& n,
            glm::dvec2& st) {
    const auto r = rayCoordsFromBoxPoint(p, dir, half);
    if (!r || r->m != m) return false;
    n = r->n;
    st = r->st;
    return true;
}

double weightedSpread(const std::array<glm::dvec4, 4>& c, const std::array<double, 4>& w, double total) {
    glm::dvec3 mean(0.0);
    for (int k = 0; k < 4; ++k) mean += w[k] * glm::dvec3(c[k]);
    mean /= total;
    double s = 0.0;
    for (int k = 0; k < 4; ++k) {
        const glm::dvec3 d = glm::dvec3(c[k]) - mean;
        s += w[k] * glm::dot(d, d);
    }
    return s / total;
}

}  // namespace

glm::vec4 sampleEdgeAware(const LightField& lf, const RayCoords<double>& c) {
    if (!lf.hasDepth()) throw Error("EBLI needs the light field's depth, and it has none");
    const glm::dvec3 half = lf.box().halfExtents;
    const glm::ivec2 n = lf.samples(c.m);
    const BoxSegment<double> seg = segmentOf(c, half);
    const glm::dvec3 a = seg.from, b = seg.to;
    const double length = glm::length(b - a);
    const glm::dvec3 dir = (b - a) / length;
    const int pairN = facePairIndex(c.m, c.n);
    const double faceSize = 2.0 * std::max(half.x, std::max(half.y, half.z));
    const double tolerance = kDepthTolerance * faceSize / lf.depthResolution();

    const auto tu = taps1D(Kernel1D::Linear, gridCoordinate(c.uv.x, n.x), n.x);
    const auto tv = taps1D(Kernel1D::Linear, gridCoordinate(c.uv.y, n.y), n.y);
    std::array<Tap, 4> taps;
    for (int k = 0; k < 4; ++k) {
        Tap& t = taps[std::size_t(k)];
        t.i = tu.index[k & 1];
        t.j = tv.index[k >> 1];
        t.w = tu.weight[k & 1] * tv.weight[k >> 1];
        t.p = facePoint<double>(c.m, {cellCentre(t.i, n.x), cellCentre(t.j, n.y)}, half);
    }
    const auto onRay = [&](const glm::dvec3& seen) {
        return glm::clamp(glm::dot(seen - a, dir), 1e-3 * length, length);
    };

    // 1. One candidate per tap that sees something towards b, refined from that tap, and
    // DBLI's: the nearest of the four, refined from the tap of the largest weight.
    const auto refineFrom = [&](const Tap& t, double zk) {
        for (int r = 0; r < kEdgeRefinements; ++r) {
            const glm::dvec3 x = a + zk * dir;
            int exitFace = -1;
            glm::dvec2 st;
            if (!exitOf(c.m, t.p, x - t.p, half, exitFace, st)) break;
            const double dr = lf.depthAt(facePairIndex(c.m, exitFace), t.i, t.j, st);
            if (!std::isfinite(dr)) break;
            zk = onRay(t.p + dr * glm::normalize(x - t.p));
        }
        return zk;
    };
    std::array<double, 5> z{};
    std::array<bool, 5> has{};
    int nearest = 0;
    for (int k = 1; k < 4; ++k) nearest = taps[std::size_t(k)].w > taps[std::size_t(nearest)].w ? k : nearest;
    for (int k = 0; k < 4; ++k) {
        const Tap& t = taps[std::size_t(k)];
        const double d = lf.depthAt(pairN, t.i, t.j, c.st);
        if (!std::isfinite(d)) continue;
        has[std::size_t(k)] = true;
        const double zk = onRay(t.p + d * glm::normalize(b - t.p));
        z[4] = has[4] ? std::min(z[4], zk) : zk;
        has[4] = true;
        z[std::size_t(k)] = refineFrom(t, zk);
    }
    if (has[4]) z[4] = refineFrom(taps[std::size_t(nearest)], z[4]);
    // Nearest first (ties: lower index first).
    std::array<int, 5> order = {0, 1, 2, 3, 4};
    std::stable_sort(order.begin(), order.end(), [&](int p, int q) {
        if (has[std::size_t(p)] != has[std::size_t(q)]) return bool(has[std::size_t(p)]);
        return has[std::size_t(p)] && z[std::size_t(p)] < z[std::size_t(q)];
    });

    // 2 and 3. The nearest candidate that more of the taps see than see past.
    for (int o = 0; o < 5; ++o) {
        const int kc = order[std::size_t(o)];
        if (!has[std::size_t(kc)]) break;
        const glm::dvec3 x = a + z[std::size_t(kc)] * dir;
        double consistent = 0.0, free = 0.0;
        std::array<glm::dvec4, 4> colour{};
        std::array<double, 4> w{};
        for (int k = 0; k < 4; ++k) {
            const Tap& t = taps[std::size_t(k)];
            int exitFace = c.n;
            glm::dvec2 st = c.st;
            if (!exitOf(c.m, t.p, x - t.p, half, exitFace, st)) {
                exitFace = c.n;
                st = c.st;
            }
            const int pair = facePairIndex(c.m, exitFace);
            const double d = lf.depthAt(pair, t.i, t.j, st);
            const double e = glm::length(x - t.p);
            const double tol = tolerance + kRelativeTolerance * e;
            if (std::abs(d - e) <= tol) {
                consistent += t.w;
                w[std::size_t(k)] = t.w;
                colour[std::size_t(k)] = lf.sampleView(pair, t.i, t.j, st, Kernel1D::Linear);
            } else if (!(d <= e + kFreeMargin * tol)) {  // also +inf
                free += t.w;
            }
        }
        if (!(consistent > free)) continue;
        glm::dvec4 sum(0.0);
        for (int k = 0; k < 4; ++k) sum += w[std::size_t(k)] * colour[std::size_t(k)];
        sum /= consistent;
        // 4. View dependence: only where no tap disagrees.
        bool all = true;
        for (int k = 0; k < 4; ++k) all = all && (taps[std::size_t(k)].w == 0.0 || w[std::size_t(k)] > 0.0);
        if (all && weightedSpread(colour, w, consistent) > kSpreadFloor) {
            std::array<glm::dvec4, 4> plain{};
            std::array<double, 4> pw{};
            glm::dvec4 bli(0.0);
            for (int k = 0; k < 4; ++k) {
                const Tap& t = taps[std::size_t(k)];
                plain[std::size_t(k)] = lf.sampleView(pairN, t.i, t.j, c.st, Kernel1D::Linear);
                pw[std::size_t(k)] = t.w;
                bli += t.w * plain[std::size_t(k)];
            }
            if (weightedSpread(plain, pw, 1.0) < kSpreadRatio * weightedSpread(colour, w, consistent)) {
                return glm::vec4(bli);
            }
        }
        return glm::vec4(sum);
    }

    // Nothing on the ray: the taps whose parallel rays see nothing.
    double nothing = 0.0;
    glm::dvec4 sum(0.0);
    for (int k = 0; k < 4; ++k) {
        const Tap& t = taps[std::size_t(k)];
        int exitFace = c.n;
        glm::dvec2 st = c.st;
        if (!exitOf(c.m, t.p, dir, half, exitFace, st)) {
            exitFace = c.n;
            st = c.st;
        }
        const int pair = facePairIndex(c.m, exitFace);
        if (std::isfinite(lf.depthAt(pair, t.i, t.j, st))) continue;
        nothing += t.w;
        sum += t.w * lf.sampleView(pair, t.i, t.j, st, Kernel1D::Linear);
    }
    if (nothing > 0.0) return glm::vec4(sum / nothing);
    glm::dvec4 bli(0.0);
    for (int k = 0; k < 4; ++k) {
        const Tap& t = taps[std::size_t(k)];
        bli += t.w * lf.sampleView(pairN, t.i, t.j, c.st, Kernel1D::Linear);
    }
    return glm::vec4(bli);
}

}  // namespace cslf
