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

// The ray, its four taps and the tolerance: what every step reads.
struct Ray {
    glm::dvec3 a{}, b{}, dir{};
    double length = 0.0;
    int pairN = 0;
    double tolerance = 0.0;
    std::array<Tap, 4> taps;
};

// Step 2's verdicts of the four taps on one candidate.
struct Verdicts {
    double consistent = 0.0, free = 0.0;  // C and F
    bool empty = false;  // a tap sees nothing through X, or its depth holds X and its colour not
    std::array<double, 4> w{};            // w_k of the consistent taps, 0 elsewhere
    std::array<glm::dvec4, 4> colour{};   // their colours where their rays through X leave
    std::array<bool, 4> occluded{};       // the taps that see a surface nearer than X
    std::array<bool, 4> past{};           // the taps that see a surface past X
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

double weightedSpread(const std::array<glm::dvec4, 4>& c, const std::array<double, 4>& w,
                      double total) {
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

double onRay(const Ray& r, const glm::dvec3& seen) {
    return glm::clamp(glm::dot(seen - r.a, r.dir), 1e-3 * r.length, r.length);
}

// kEdgeRefinements times: the surface tap t sees towards the ray's point z, back on the ray.
double refineFrom(const LightField& lf, const RayCoords<double>& c, const Ray& r, const Tap& t,
                  double z) {
    const glm::dvec3 half = lf.box().halfExtents;
    for (int k = 0; k < kEdgeRefinements; ++k) {
        const glm::dvec3 x = r.a + z * r.dir;
        int exitFace = -1;
        glm::dvec2 st;
        if (!exitOf(c.m, t.p, x - t.p, half, exitFace, st)) break;
        const double d = lf.depthAt(facePairIndex(c.m, exitFace), t.i, t.j, st);
        if (!std::isfinite(d)) break;
        z = onRay(r, t.p + d * glm::normalize(x - t.p));
    }
    return z;
}

// What tap t sees through the point x: where its ray leaves the box.
struct Sight {
    int pair = 0;
    glm::dvec2 st{};
};
Sight sightOf(const LightField& lf, const RayCoords<double>& c, const Tap& t,
              const glm::dvec3& x) {
    int exitFace = c.n;
    glm::dvec2 st = c.st;
    if (!exitOf(c.m, t.p, x - t.p, lf.box().halfExtents, exitFace, st)) {
        exitFace = c.n;
        st = c.st;
    }
    return {facePairIndex(c.m, exitFace), st};
}

// Step 2. `relative`: whether the tolerance grows with the distance (off at an edge between
// an object and nothing, where the ray itself must meet the object).
Verdicts judge(const LightField& lf, const RayCoords<double>& c, const Ray& r, double z,
               bool relative) {
    const glm::dvec3 x = r.a + z * r.dir;
    Verdicts v;
    for (int k = 0; k < 4; ++k) {
        const Tap& t = r.taps[std::size_t(k)];
        const auto [pair, st] = sightOf(lf, c, t, x);
        const double d = lf.depthAt(pair, t.i, t.j, st);
        const double e = glm::length(x - t.p);
        const double tol = r.tolerance + (relative ? kRelativeTolerance * e : 0.0);
        const double past = kFreeMargin * r.tolerance + (relative ? kFreeRelative * e : 0.0);
        if (std::abs(d - e) <= tol) {
            // A depth texel holds its block's nearest surface; the colour, at W, says whether
            // the surface covers this point: under kCovered the tap sees past it.
            const glm::dvec4 colour = lf.sampleView(pair, t.i, t.j, st, Kernel1D::Linear);
            if (colour.a < kCovered) {
                v.free += t.w;
                v.empty = v.empty || t.w > 0.0;
                continue;
            }
            v.consistent += t.w;
            v.w[std::size_t(k)] = t.w;
            v.colour[std::size_t(k)] = colour;
        } else if (!(d <= e + past)) {  // also +inf
            v.free += t.w;
            v.empty = v.empty || (t.w > 0.0 && !std::isfinite(d));
            v.past[std::size_t(k)] = std::isfinite(d);
        } else {
            v.occluded[std::size_t(k)] = d < e;
        }
    }
    return v;
}

glm::dvec4 blend(const Verdicts& v) {
    glm::dvec4 sum(0.0);
    for (int k = 0; k < 4; ++k) sum += v.w[std::size_t(k)] * v.colour[std::size_t(k)];
    return sum / v.consistent;
}

// Step 5, where every tap is consistent: plain BLI when the unaligned colours agree better,
// and only where the paper rays see this surface too (onSurface).
glm::dvec4 viewDependent(const LightField& lf, const RayCoords<double>& c, const Ray& r,
                         const Verdicts& v, bool onSurface) {
    const glm::dvec4 aligned = blend(v);
    const double spread = weightedSpread(v.colour, v.w, v.consistent);
    if (!onSurface || !(spread > kSpreadFloor)) return aligned;
    std::array<glm::dvec4, 4> plain{};
    std::array<double, 4> pw{};
    glm::dvec4 bli(0.0);
    for (int k = 0; k < 4; ++k) {
        const Tap& t = r.taps[std::size_t(k)];
        plain[std::size_t(k)] = lf.sampleView(r.pairN, t.i, t.j, c.st, Kernel1D::Linear);
        pw[std::size_t(k)] = t.w;
        bli += t.w * plain[std::size_t(k)];
    }
    return weightedSpread(plain, pw, 1.0) < kSpreadRatio * spread ? bli : aligned;
}

bool allConsistent(const Ray& r, const Verdicts& v) {
    bool all = true;
    for (int k = 0; k < 4; ++k) {
        all = all && (r.taps[std::size_t(k)].w == 0.0 || v.w[std::size_t(k)] > 0.0);
    }
    return all;
}

}  // namespace

glm::vec4 sampleEdgeAware(const LightField& lf, const RayCoords<double>& c) {
    if (!lf.hasDepth()) throw Error("EBLI needs the light field's depth, and it has none");
    const glm::dvec3 half = lf.box().halfExtents;
    const glm::ivec2 n = lf.samples(c.m);
    const BoxSegment<double> seg = segmentOf(c, half);
    Ray r;
    r.a = seg.from;
    r.b = seg.to;
    r.length = glm::length(r.b - r.a);
    r.dir = (r.b - r.a) / r.length;
    r.pairN = facePairIndex(c.m, c.n);
    const double faceSize = 2.0 * std::max(half.x, std::max(half.y, half.z));
    r.tolerance = kDepthTolerance * faceSize / lf.depthResolution();
    const auto tu = taps1D(Kernel1D::Linear, gridCoordinate(c.uv.x, n.x), n.x);
    const auto tv = taps1D(Kernel1D::Linear, gridCoordinate(c.uv.y, n.y), n.y);
    for (int k = 0; k < 4; ++k) {
        Tap& t = r.taps[std::size_t(k)];
        t.i = tu.index[k & 1];
        t.j = tv.index[k >> 1];
        t.w = tu.weight[k & 1] * tv.weight[k >> 1];
        t.p = facePoint<double>(c.m, {cellCentre(t.i, n.x), cellCentre(t.j, n.y)}, half);
    }

    // 1. The paper rays' surfaces on the ray; none: nothing is there for any tap.
    std::array<double, 5> z{};
    std::array<bool, 5> has{};
    int nearest = 0, seeing = 0;
    for (int k = 1; k < 4; ++k) {
        nearest = r.taps[std::size_t(k)].w > r.taps[std::size_t(nearest)].w ? k : nearest;
    }
    for (int k = 0; k < 4; ++k) {
        const Tap& t = r.taps[std::size_t(k)];
        const double d = lf.depthAt(r.pairN, t.i, t.j, c.st);
        if (!std::isfinite(d)) continue;
        has[std::size_t(k)] = true;
        z[std::size_t(k)] = onRay(r, t.p + d * glm::normalize(r.b - t.p));
        z[4] = seeing++ > 0 ? std::min(z[4], z[std::size_t(k)]) : z[std::size_t(k)];
    }
    if (seeing == 0) return glm::vec4(0.0f);
    // An edge between an object and nothing: some tap of weight sees nothing.
    bool mixed = false;
    for (int k = 0; k < 4; ++k) {
        mixed = mixed || (!has[std::size_t(k)] && r.taps[std::size_t(k)].w > 0.0);
    }
    has[4] = true;
    z[4] = refineFrom(lf, c, r, r.taps[std::size_t(nearest)], z[4]);

    // 3. The common case: DBLI's point, and every tap agrees on it.
    const Verdicts first = judge(lf, c, r, z[4], !mixed);
    if (allConsistent(r, first)) {
        bool onSurface = !mixed;
        const glm::dvec3 x = r.a + z[4] * r.dir;
        for (int k = 0; k < 4; ++k) {
            const Tap& t = r.taps[std::size_t(k)];
            const double past = kFreeMargin * r.tolerance + kFreeRelative * glm::length(x - t.p);
            onSurface = onSurface && (t.w == 0.0 || std::abs(z[std::size_t(k)] - z[4]) <= past);
        }
        return glm::vec4(viewDependent(lf, c, r, first, onSurface));
    }

    // 4. An edge: one candidate per tap that sees something, refined from that tap, and
    // DBLI's; the nearest that more of the taps see than see past. Where DBLI's point holds,
    // only a surface nearer on the ray can come first, and only a tap that something nearer
    // hides X from proposes one.
    const bool holds = first.consistent > first.free;
    bool nearer = false;
    for (bool o : first.occluded) nearer = nearer || o;
    if (holds && !nearer) return glm::vec4(blend(first));  // no tap proposes: X stands
    for (int k = 0; k < 4; ++k) {
        const auto q = std::size_t(k);
        has[q] = has[q] && (!holds || first.occluded[q]);
        if (has[q]) z[q] = refineFrom(lf, c, r, r.taps[q], z[q]);
    }
    std::array<int, 5> order = {0, 1, 2, 3, 4};
    std::stable_sort(order.begin(), order.end(), [&](int p, int q) {
        if (has[std::size_t(p)] != has[std::size_t(q)]) return bool(has[std::size_t(p)]);
        return has[std::size_t(p)] && z[std::size_t(p)] < z[std::size_t(q)];
    });
    bool nothing = mixed || first.empty;
    double judged = -1.0;  // the last candidate that failed: one within tol after it fails too
    for (int o = 0; o < 5; ++o) {
        const auto kc = std::size_t(order[std::size_t(o)]);
        if (!has[kc]) break;
        if (kc != 4 && z[kc] - judged <= r.tolerance) continue;
        const Verdicts v = kc == 4 ? first : judge(lf, c, r, z[kc], !mixed);
        if (v.consistent > v.free) return glm::vec4(blend(v));
        nothing = nothing || v.empty;
        judged = z[kc];
    }

    // None holds: where some tap sees nothing (on its paper ray or through a candidate), the
    // ray meets nothing; where taps see a surface past DBLI's point (through a gap no
    // candidate of theirs is seen in), what they see through it; else BLI.
    if (nothing) return glm::vec4(0.0f);
    double behind = 0.0;
    glm::dvec4 through(0.0);
    for (int k = 0; k < 4; ++k) {
        if (!first.past[std::size_t(k)]) continue;
        const Tap& t = r.taps[std::size_t(k)];
        const Sight s = sightOf(lf, c, t, r.a + z[4] * r.dir);
        behind += t.w;
        through += t.w * lf.sampleView(s.pair, t.i, t.j, s.st, Kernel1D::Linear);
    }
    if (behind > 0.0) return glm::vec4(through / behind);
    glm::dvec4 bli(0.0);
    for (const Tap& t : r.taps) {
        bli += t.w * lf.sampleView(r.pairN, t.i, t.j, c.st, Kernel1D::Linear);
    }
    return glm::vec4(bli);
}

}  // namespace cslf
