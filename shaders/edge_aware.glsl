// EBLI, the edge-aware BLI of lib/include/cslf/edge_aware.h (where the method and its
// reasons are written up), line for line in float. Appended after depth_correction.glsl,
// whose depth and view fetches it uses; main() in light_field.frag calls edgeAwareSample.
const int kEdgeRefinements = 2;
const float kFreeMargin = 2.0;
const float kRelativeTolerance = 0.1;
const float kSpreadFloor = 1e-4;
const float kSpreadRatio = 0.5;

float weightedSpread(vec4 c0, vec4 c1, vec4 c2, vec4 c3, vec4 w, float total) {
    vec3 mean = (w.x * c0.rgb + w.y * c1.rgb + w.z * c2.rgb + w.w * c3.rgb) / total;
    vec3 d0 = c0.rgb - mean, d1 = c1.rgb - mean, d2 = c2.rgb - mean, d3 = c3.rgb - mean;
    return (w.x * dot(d0, d0) + w.y * dot(d1, d1) + w.z * dot(d2, d2) + w.w * dot(d3, d3)) / total;
}

// kEdgeRefinements times: the surface the tap at p sees in the direction of the ray's point
// z, projected back onto the ray.
float refineFrom(vec3 p, int i, int j, float z, int m, vec3 a, vec3 dir, float len, vec3 halfExtents) {
    for (int r = 0; r < kEdgeRefinements; ++r) {
        vec3 x = a + z * dir;
        Reprojection q = reproject(m, p, x, halfExtents);
        if (!q.ok) break;
        float d = depthAt(facePairIndex(m, q.n), i, j, q.st);
        if (!isFiniteDepth(d)) break;
        z = clamp(dot(p + d * normalize(x - p) - a, dir), 1e-3 * len, len);
    }
    return z;
}

vec4 edgeAwareSample(RayCoords c, vec3 halfExtents) {
    vec3 a = facePoint(c.m, c.uv, halfExtents);
    vec3 b = facePoint(c.n, c.st, halfExtents);
    float len = length(b - a);
    vec3 dir = (b - a) / len;
    ivec2 samples = faceSamples(c.m);
    int pairN = facePairIndex(c.m, c.n);
    Taps1D tu = taps1D(kLinear, c.uv.x * float(samples.x) - 0.5, samples.x);
    Taps1D tv = taps1D(kLinear, c.uv.y * float(samples.y) - 0.5, samples.y);
    ivec4 ti = ivec4(tu.index[0], tu.index[1], tu.index[0], tu.index[1]);
    ivec4 tj = ivec4(tv.index[0], tv.index[0], tv.index[1], tv.index[1]);
    vec4 tw = vec4(tu.weight[0] * tv.weight[0], tu.weight[1] * tv.weight[0],
                   tu.weight[0] * tv.weight[1], tu.weight[1] * tv.weight[1]);
    vec3 tp[4];
    for (int k = 0; k < 4; ++k) tp[k] = samplePoint(c.m, ti[k], tj[k], halfExtents);

    // 1. One candidate per tap that sees something towards b, refined from that tap.
    // The fifth: DBLI's surface point, the nearest of the four unrefined, refined from the
    // nearest sample point (the tap of the largest weight, lower k on ties).
    float z[5];
    bool has[5];
    int nearest = 0;
    for (int k = 1; k < 4; ++k) nearest = tw[k] > tw[nearest] ? k : nearest;
    has[4] = false;
    z[4] = 0.0;
    for (int k = 0; k < 4; ++k) {
        has[k] = false;
        z[k] = 0.0;
        float d = depthAt(pairN, ti[k], tj[k], c.st);
        if (!isFiniteDepth(d)) continue;
        has[k] = true;
        vec3 seen = tp[k] + d * normalize(b - tp[k]);
        float zk = clamp(dot(seen - a, dir), 1e-3 * len, len);
        z[4] = has[4] ? min(z[4], zk) : zk;
        has[4] = true;
        z[k] = refineFrom(tp[k], ti[k], tj[k], zk, c.m, a, dir, len, halfExtents);
    }
    if (has[4]) z[4] = refineFrom(tp[nearest], ti[nearest], tj[nearest], z[4], c.m, a, dir, len, halfExtents);
    // Nearest first (ties: lower index first), as a stable sort: rank = candidates before k.
    int order[5];
    for (int k = 0; k < 5; ++k) order[k] = 4;
    for (int k = 0; k < 5; ++k) {
        if (!has[k]) continue;
        int rank = 0;
        for (int q = 0; q < 5; ++q) {
            bool before = has[q] && (z[q] < z[k] || (z[q] == z[k] && q < k));
            rank += before ? 1 : 0;
        }
        order[rank] = k;
    }
    int candidates = 0;
    for (int k = 0; k < 5; ++k) candidates += has[k] ? 1 : 0;

    // 2 and 3. The nearest candidate that more of the taps see than see past.
    for (int o = 0; o < candidates; ++o) {
        vec3 x = a + z[order[o]] * dir;
        float consistent = 0.0, free_ = 0.0;
        vec4 col[4];
        vec4 w = vec4(0.0);
        for (int k = 0; k < 4; ++k) {
            Reprojection q = reproject(c.m, tp[k], x, halfExtents);
            int pair = facePairIndex(c.m, q.ok ? q.n : c.n);
            vec2 st = q.ok ? q.st : c.st;
            float d = depthAt(pair, ti[k], tj[k], st);
            float e = length(x - tp[k]);
            col[k] = vec4(0.0);
            float tol = uDepthTolerance + kRelativeTolerance * e;
            if (abs(d - e) <= tol) {
                consistent += tw[k];
                w[k] = tw[k];
                col[k] = sampleView(pair, ti[k], tj[k], st);
            } else if (!(d <= e + kFreeMargin * tol)) {
                free_ += tw[k];
            }
        }
        if (!(consistent > free_)) continue;
        vec4 sum = (w.x * col[0] + w.y * col[1] + w.z * col[2] + w.w * col[3]) / consistent;
        // 4. View dependence: only where no tap disagrees.
        bool agree = all(bvec4(tw.x == 0.0 || w.x > 0.0, tw.y == 0.0 || w.y > 0.0,
                             tw.z == 0.0 || w.z > 0.0, tw.w == 0.0 || w.w > 0.0));
        if (agree) {
            float aligned = weightedSpread(col[0], col[1], col[2], col[3], w, consistent);
            if (aligned > kSpreadFloor) {
                vec4 p0 = sampleView(pairN, ti[0], tj[0], c.st), p1 = sampleView(pairN, ti[1], tj[1], c.st);
                vec4 p2 = sampleView(pairN, ti[2], tj[2], c.st), p3 = sampleView(pairN, ti[3], tj[3], c.st);
                if (weightedSpread(p0, p1, p2, p3, tw, 1.0) < kSpreadRatio * aligned) {
                    return tw.x * p0 + tw.y * p1 + tw.z * p2 + tw.w * p3;
                }
            }
        }
        return sum;
    }

    // Nothing on the ray: the taps whose parallel rays see nothing.
    float nothing = 0.0;
    vec4 sum = vec4(0.0);
    for (int k = 0; k < 4; ++k) {
        Reprojection q = reproject(c.m, tp[k], tp[k] + dir, halfExtents);
        int pair = facePairIndex(c.m, q.ok ? q.n : c.n);
        vec2 st = q.ok ? q.st : c.st;
        if (isFiniteDepth(depthAt(pair, ti[k], tj[k], st))) continue;
        nothing += tw[k];
        sum += tw[k] * sampleView(pair, ti[k], tj[k], st);
    }
    if (nothing > 0.0) return sum / nothing;
    vec4 bli = vec4(0.0);
    for (int k = 0; k < 4; ++k) bli += tw[k] * sampleView(pairN, ti[k], tj[k], c.st);
    return bli;
}
