// EBLI, the edge-aware BLI: lib/include/cslf/edge_aware.h writes up the method and its
// reasons. Common subset of C++ and GLSL (shaders/shared/README.md), after
// depth_correction.glsl, whose host functions, reprojection and sample points it uses; its
// host also provides uHalfExtents, the box's half-extents, and
//   bool viewCaptured(int pair, int i, int j)          false for a view not captured

const int kEdgeRefinements = 2;  // refinements of each candidate from its tap
// Consistent within tol + kRelativeTolerance e_k, free past e_k + kFreeMargin tol +
// kFreeRelative e_k: the relative parts are for grazing surfaces, whose depth changes fast
// across a depth texel. Chosen by the bench on the Cornell box and the hard cases.
const real kFreeMargin = 2.0;
const real kRelativeTolerance = 0.05;
const real kFreeRelative = 0.2;
const real kCovered = 0.5;       // colour alpha under which a tap sees past X
const real kSpreadFloor = 1e-4;  // aligned rgb variance below which no check runs
const real kSpreadRatio = 0.5;   // unaligned variance under this times the aligned one: BLI

// The ray, its four taps (k = 0..3: (i0, j0), (i1, j0), (i0, j1), (i1, j1)) and the
// tolerance: what every step reads.
struct EdgeRay {
    int m, n, pairN;
    vec2 st;
    vec3 a, b, dir;
    real len;
    ivec4 ti, tj;
    vec4 tw;
    vec3 tp[4];
    vec4 paper[4];  // each tap's colour at (s, t): the paper's BLI taps (steps 4 and 5)
};

// Step 2's verdicts of the four taps on one candidate.
struct Verdicts {
    real consistent, free_;  // C and F
    bool empty;              // a tap sees nothing through X, or its depth holds X, its colour not
    vec4 w;                  // w_k of the consistent taps, 0 elsewhere
    vec4 col[4];             // every tap's colour where its ray through X leaves
    bvec4 occluded;          // the taps that see a surface nearer than X
    bvec4 past;              // the taps that see a surface past X
    vec4 depth;              // d_k: the depth each tap reads through X
};

real weightedSpread(vec4 c0, vec4 c1, vec4 c2, vec4 c3, vec4 w, real total) {
    vec3 mean = (w.x * vec3(c0) + w.y * vec3(c1) + w.z * vec3(c2) + w.w * vec3(c3)) / total;
    vec3 d0 = vec3(c0) - mean, d1 = vec3(c1) - mean, d2 = vec3(c2) - mean, d3 = vec3(c3) - mean;
    return (w.x * dot(d0, d0) + w.y * dot(d1, d1) + w.z * dot(d2, d2) + w.w * dot(d3, d3)) / total;
}

real onRay(EdgeRay r, vec3 seen) { return clamp(dot(seen - r.a, r.dir), 1e-3 * r.len, r.len); }

// kEdgeRefinements times: the surface tap k sees towards the ray's point z, back on the ray.
real refineFrom(EdgeRay r, int k, real z) {
    for (int it = 0; it < kEdgeRefinements; ++it) {
        vec3 x = r.a + z * r.dir;
        Reprojection q = reproject(r.m, r.tp[k], x, uHalfExtents);
        if (!q.ok) break;
        real d = depthAt(facePairIndex(r.m, q.n), r.ti[k], r.tj[k], q.st);
        if (!isFiniteDepth(d)) break;
        z = onRay(r, r.tp[k] + d * normalize(x - r.tp[k]));
    }
    return z;
}

// Step 2. relative: whether the tolerance grows with the distance (off at an edge between an
// object and nothing, where the ray itself must meet the object).
Verdicts judge(EdgeRay r, real z, bool relative) {
    vec3 x = r.a + z * r.dir;
    Verdicts v;
    v.consistent = 0.0;
    v.free_ = 0.0;
    v.empty = false;
    v.w = vec4(0.0);
    v.occluded = bvec4(false);
    v.past = bvec4(false);
    for (int k = 0; k < 4; ++k) {
        v.col[k] = vec4(0.0);
        Reprojection q = reproject(r.m, r.tp[k], x, uHalfExtents);
        int pair = facePairIndex(r.m, q.ok ? q.n : r.n);
        vec2 st = q.ok ? q.st : r.st;
        real d = depthAt(pair, r.ti[k], r.tj[k], st);
        v.depth[k] = d;
        // read for every tap: step 4 shows the free ones' colours where nothing else holds
        v.col[k] = sampleView(pair, r.ti[k], r.tj[k], st);
        real e = length(x - r.tp[k]);
        real tol = uDepthTolerance + (relative ? kRelativeTolerance * e : 0.0);
        real past = kFreeMargin * uDepthTolerance + (relative ? kFreeRelative * e : 0.0);
        if (abs(d - e) <= tol) {
            if (v.col[k].a < kCovered) {
                v.free_ += r.tw[k];
                v.empty = v.empty || r.tw[k] > 0.0;
                continue;
            }
            v.consistent += r.tw[k];
            v.w[k] = r.tw[k];
        } else if (!(d <= e + past)) {
            v.free_ += r.tw[k];
            v.empty = v.empty || (r.tw[k] > 0.0 && !isFiniteDepth(d));
            v.past[k] = isFiniteDepth(d);
        } else {
            v.occluded[k] = d < e;
        }
    }
    return v;
}

vec4 blend(Verdicts v) {
    vec4 sum = v.w.x * v.col[0] + v.w.y * v.col[1] + v.w.z * v.col[2] + v.w.w * v.col[3];
    return sum / v.consistent;
}

// The paper's BLI: the taps' colours at (s, t), read in step 1.
vec4 paperBli(EdgeRay r) {
    vec4 bli = vec4(0.0);
    for (int k = 0; k < 4; ++k) bli += r.tw[k] * r.paper[k];
    return bli;
}

// Step 5, where every tap is consistent: plain BLI when the unaligned colours agree better,
// and only where the paper rays see this surface too (onSurface).
vec4 viewDependent(EdgeRay r, Verdicts v, bool onSurface) {
    vec4 aligned = blend(v);
    real spread = weightedSpread(v.col[0], v.col[1], v.col[2], v.col[3], v.w, v.consistent);
    if (!onSurface || !(spread > kSpreadFloor)) return aligned;
    return weightedSpread(r.paper[0], r.paper[1], r.paper[2], r.paper[3], r.tw, 1.0) <
                   kSpreadRatio * spread
               ? paperBli(r)
               : aligned;
}

// The four bilinear taps of face f's sample grid at uv: k = 0..3 are (i0, j0), (i1, j0),
// (i0, j1), (i1, j1), with their weights.
struct FaceTaps {
    ivec4 i, j;
    vec4 w;
};
FaceTaps bilinearTaps(int f, vec2 uv) {
    ivec2 samples = faceSamples(f);
    Taps1D tu = taps1D(kLinear, uv.x * real(samples.x) - 0.5, samples.x);
    Taps1D tv = taps1D(kLinear, uv.y * real(samples.y) - 0.5, samples.y);
    FaceTaps t;
    t.i = ivec4(tu.index[0], tu.index[1], tu.index[0], tu.index[1]);
    t.j = ivec4(tv.index[0], tv.index[0], tv.index[1], tv.index[1]);
    t.w = vec4(tu.weight[0] * tv.weight[0], tu.weight[1] * tv.weight[0],
               tu.weight[0] * tv.weight[1], tu.weight[1] * tv.weight[1]);
    return t;
}

// Whether every one of the exit face's taps t (bilinearTaps(n, st)) has its view back toward
// the entry point pass the ray's point z nearer than `within`.
bool reversePassesWithin(EdgeRay r, FaceTaps t, real z, real within) {
    bool near = true;
    for (int k = 0; k < 4; ++k) {
        vec3 p = samplePoint(r.n, t.i[k], t.j[k], uHalfExtents);
        near = near && (t.w[k] == 0.0 || z * length(cross(r.dir, normalize(p - r.a))) < within);
    }
    return near;
}

// Whether the views from the exit face's taps t, looking back along the ray (from the sample
// points around where it leaves, toward where it enters), all meet nothing; false where one
// of them was not captured (it cannot say), and, without reading them, where `ask` is false.
bool reverseSeesNothing(RayCoords c, FaceTaps t, bool ask) {
    // a loop, not a branch: llvmpipe skips it where no pixel of a block needs the reads
    int reads = ask ? 4 : 0;
    int pair = facePairIndex(c.n, c.m);
    bool nothing = ask;
    for (int k = 0; k < reads; ++k) {
        if (t.w[k] == 0.0) continue;
        nothing = nothing && viewCaptured(pair, t.i[k], t.j[k]) &&
                  sampleView(pair, t.i[k], t.j[k], c.uv).a < kCovered;
    }
    return nothing;
}

// How far from the ray the nearest surface point lies that a consistent tap of v sees
// through the ray's point z (the tolerance where no tap is consistent).
real nearestSeen(EdgeRay r, Verdicts v, real z) {
    vec3 x = r.a + z * r.dir;
    real nearest = v.consistent > 0.0 ? kBig : uDepthTolerance;
    for (int k = 0; k < 4; ++k) {
        if (!(v.w[k] > 0.0)) continue;
        vec3 toX = x - r.tp[k];
        real e = length(toX);
        nearest = min(nearest, abs(e - v.depth[k]) * length(cross(toX / e, r.dir)));
    }
    return nearest;
}

bool allConsistent(EdgeRay r, Verdicts v) {
    return all(bvec4(r.tw.x == 0.0 || v.w.x > 0.0, r.tw.y == 0.0 || v.w.y > 0.0,
                     r.tw.z == 0.0 || v.w.z > 0.0, r.tw.w == 0.0 || v.w.w > 0.0));
}

vec4 edgeAwareSample(RayCoords c, vec3 halfExtents) {
    EdgeRay r;
    r.m = c.m;
    r.n = c.n;
    r.st = c.st;
    r.a = facePoint(c.m, c.uv, halfExtents);
    r.b = facePoint(c.n, c.st, halfExtents);
    r.len = length(r.b - r.a);
    r.dir = (r.b - r.a) / r.len;
    r.pairN = facePairIndex(c.m, c.n);
    FaceTaps taps = bilinearTaps(c.m, c.uv);
    r.ti = taps.i;
    r.tj = taps.j;
    r.tw = taps.w;
    for (int k = 0; k < 4; ++k) r.tp[k] = samplePoint(c.m, r.ti[k], r.tj[k], halfExtents);

    // 1. The paper rays' surfaces on the ray; none: nothing is there for any tap.
    real z[5];
    bool has[5];
    int nearest = 0, seeing = 0;
    for (int k = 1; k < 4; ++k) nearest = r.tw[k] > r.tw[nearest] ? k : nearest;
    z[4] = 0.0;
    for (int k = 0; k < 4; ++k) {
        has[k] = false;
        z[k] = 0.0;
        r.paper[k] = sampleView(r.pairN, r.ti[k], r.tj[k], c.st);
        real d = depthAt(r.pairN, r.ti[k], r.tj[k], c.st);
        if (!isFiniteDepth(d)) continue;
        has[k] = true;
        z[k] = onRay(r, r.tp[k] + d * normalize(r.b - r.tp[k]));
        z[4] = seeing++ > 0 ? min(z[4], z[k]) : z[k];
    }
    if (seeing == 0) return vec4(0.0);
    // An edge between an object and nothing: some tap of weight sees nothing.
    bool mixed = false;
    for (int k = 0; k < 4; ++k) mixed = mixed || (!has[k] && r.tw[k] > 0.0);
    has[4] = true;
    z[4] = refineFrom(r, nearest, z[4]);

    // 3. The common case: DBLI's point, and every tap agrees on it.
    Verdicts first = judge(r, z[4], !mixed);
    // Past an outline the taps may see a surface within the tolerance of a ray that passes
    // it. Where the views looking back along the ray pass its point nearer than anything those
    // taps see there, and meet nothing, the ray meets nothing (past a wall's edge near the
    // box's face, where a short ray runs almost along the views of the face it leaves by).
    FaceTaps back = bilinearTaps(c.n, c.st);
    real seen = nearestSeen(r, first, z[4]);
    if (reverseSeesNothing(c, back, reversePassesWithin(r, back, z[4], seen))) return vec4(0.0);
    if (allConsistent(r, first)) {
        bool onSurface = !mixed;
        vec3 x = r.a + z[4] * r.dir;
        for (int k = 0; k < 4; ++k) {
            real past = kFreeMargin * uDepthTolerance + kFreeRelative * length(x - r.tp[k]);
            onSurface = onSurface && (r.tw[k] == 0.0 || abs(z[k] - z[4]) <= past);
        }
        return viewDependent(r, first, onSurface);
    }

    // 4. An edge: one candidate per tap that sees something, refined from that tap, and
    // DBLI's; the nearest that more of the taps see than see past. Where DBLI's point holds,
    // only a surface nearer on the ray can come first, and only a tap that something nearer
    // hides X from proposes one.
    bool holds = first.consistent > first.free_;
    if (holds && !any(first.occluded)) return blend(first);  // no tap proposes: X stands
    // The candidates to refine, listed first and refined in one loop over the list: on
    // llvmpipe a loop runs as often as its busiest pixel needs, where a branch per tap runs
    // for every pixel.
    int refineTap[5];
    real refineZ[5];
    for (int q = 0; q < 5; ++q) {
        refineTap[q] = 0;
        refineZ[q] = 0.0;
    }
    int candidates = 1;
    for (int k = 0; k < 4; ++k) {
        has[k] = has[k] && (!holds || first.occluded[k]);
        if (!has[k]) continue;
        refineTap[candidates - 1] = k;
        refineZ[candidates - 1] = z[k];
        ++candidates;
    }
    // The last candidate, tried when none of those holds: the surface that the heaviest tap
    // seeing past DBLI's point sees there, refined from that tap. At an outline against
    // nothing, where the other candidates came from paper rays that meet something else, the
    // ray may meet the object only there. It is judged in the same loop: on llvmpipe, which
    // runs every branch for every pixel, a second judge() would cost every pixel.
    vec3 x = r.a + z[4] * r.dir;
    int kp = -1;
    for (int k = 0; k < 4; ++k) kp = first.past[k] && (kp < 0 || r.tw[k] > r.tw[kp]) ? k : kp;
    int refines = candidates - 1;
    if (kp >= 0) {
        refineTap[refines] = kp;
        refineZ[refines] = onRay(r, r.tp[kp] + first.depth[kp] * normalize(x - r.tp[kp]));
        ++refines;
    }
    for (int q = 0; q < refines; ++q) refineZ[q] = refineFrom(r, refineTap[q], refineZ[q]);
    for (int q = 0; q < 4; ++q) {  // four fixed turns: over candidates - 1, llvmpipe was slower
        if (q < candidates - 1) z[refineTap[q]] = refineZ[q];
    }
    int tried = kp >= 0 ? candidates + 1 : candidates;
    real zPast = kp >= 0 ? refineZ[candidates - 1] : 0.0;
    // Nearest first (ties: lower index first), as a stable sort: rank = candidates before k.
    int order[5];
    for (int k = 0; k < 5; ++k) order[k] = 4;
    for (int k = 0; k < 5; ++k) {
        if (!has[k]) continue;
        int rank = 0;
        for (int q = 0; q < 5; ++q) {
            rank += has[q] && (z[q] < z[k] || (z[q] == z[k] && q < k)) ? 1 : 0;
        }
        order[rank] = k;
    }
    bool nothing = mixed || first.empty;
    real judged = -1.0;  // the last candidate that failed: one within tol after it fails too
    for (int o = 0; o < tried; ++o) {
        bool last = o == candidates;
        // min(): never out of bounds, also where a compiler evaluates both sides of ?:
        int kc = last ? 5 : order[min(o, 4)];
        real zc = last ? zPast : z[min(kc, 4)];
        if (kc < 4 && zc - judged <= uDepthTolerance) continue;
        Verdicts v;
        if (kc == 4) {
            v = first;
        } else {
            v = judge(r, zc, !mixed);
        }
        if (v.consistent > v.free_) return blend(v);
        if (last) break;
        nothing = nothing || v.empty;
        judged = zc;
    }
    // Still none: where some tap sees nothing (on its paper ray or through a candidate), the
    // ray meets nothing; where taps see a surface past DBLI's point (through a gap no
    // candidate of theirs is seen in), what they see through it; else BLI.
    if (nothing) return vec4(0.0);
    real behind = 0.0;
    vec4 through = vec4(0.0);
    for (int k = 0; k < 4; ++k) {
        if (!first.past[k]) continue;
        behind += r.tw[k];
        through += r.tw[k] * first.col[k];
    }
    if (behind > 0.0) return through / behind;
    // Every tap sees a surface nearer than every candidate: none sees the ray's points. Where
    // the views looking back along the ray meet nothing either, the ray crosses a sliver that
    // no sample point of face m sees into (beside a wall seen edge-on, along the box's edge)
    // and meets nothing; else a surface hidden from every tap is there, and BLI guesses it.
    if (reverseSeesNothing(c, back, true)) return vec4(0.0);
    return paperBli(r);
}
