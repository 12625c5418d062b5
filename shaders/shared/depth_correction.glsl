// The depth-corrected modes: lib/include/cslf/depth_correction.h writes up the method and its
// reasons. Common subset of C++ and GLSL (shaders/shared/README.md), after box.glsl and
// interpolation.glsl. Its host provides:
//   ivec2 faceSamples(int m)                          face m's sample grid (Nu, Nv)
//   real depthAt(int pair, int i, int j, vec2 st)     view (pair, i, j)'s depth at (s, t);
//                                                     kBig where it sees nothing
//   vec4 sampleView(int pair, int i, int j, vec2 st)  its colour, with the mode's spatial kernel
//   kKernels                                          the paper mode whose kernels are used
//   uDepthTolerance                                   kDepthTolerance in distance units

vec3 samplePoint(int m, int i, int j, vec3 halfExtents) {
    return facePoint(m, (vec2(i, j) + 0.5) / vec2(faceSamples(m)), halfExtents);
}

bool isFiniteDepth(real d) { return d < kBig; }

// Where the ray from sample point p (on face m) through x leaves the box; not ok when that
// ray does not enter through face m (x on face m itself, or x = p).
struct Reprojection {
    bool ok;
    int n;
    vec2 st;
};
Reprojection reproject(int m, vec3 p, vec3 x, vec3 halfExtents) {
    RayCoords r = rayCoordsFromBoxPoint(p, x - p, halfExtents);
    Reprojection q;
    q.ok = r.hit && r.m == m;
    q.n = r.n;
    q.st = r.st;
    return q;
}

vec4 depthCorrectedSample(RayCoords c, vec3 halfExtents) {
    vec3 a = facePoint(c.m, c.uv, halfExtents);
    vec3 b = facePoint(c.n, c.st, halfExtents);
    real len = length(b - a);
    vec3 dir = (b - a) / len;
    ivec2 samples = faceSamples(c.m);  // taps on other exit faces share face m's grid
    int kernel = angularKernel(kKernels);
    Taps1D tu = taps1D(kernel, c.uv.x * real(samples.x) - 0.5, samples.x);
    Taps1D tv = taps1D(kernel, c.uv.y * real(samples.y) - 0.5, samples.y);
    int i0 = clamp(int(floor(c.uv.x * real(samples.x))), 0, samples.x - 1);
    int j0 = clamp(int(floor(c.uv.y * real(samples.y))), 0, samples.y - 1);
    vec3 p0 = samplePoint(c.m, i0, j0, halfExtents);

    // 1. The surface point: the nearest surface the four closest sample points see towards
    // b, then refined from the nearest sample point.
    real z = len;
    bool surface = false;
    Taps1D bu = taps1D(kLinear, c.uv.x * real(samples.x) - 0.5, samples.x);
    Taps1D bv = taps1D(kLinear, c.uv.y * real(samples.y) - 0.5, samples.y);
    int pairN = facePairIndex(c.m, c.n);
    for (int q = 0; q < 4; ++q) {
        int i = bu.index[q & 1], j = bv.index[q >> 1];
        real d = depthAt(pairN, i, j, c.st);
        if (!isFiniteDepth(d)) continue;
        vec3 p = samplePoint(c.m, i, j, halfExtents);
        vec3 seen = p + d * normalize(b - p);
        real zk = clamp(dot(seen - a, dir), 1e-3 * len, len);
        z = surface ? min(z, zk) : zk;
        surface = true;
    }
    for (int iteration = 0; surface && iteration < kDepthIterations; ++iteration) {
        vec3 x = a + z * dir;
        Reprojection r = reproject(c.m, p0, x, halfExtents);
        if (!r.ok) break;
        real d = depthAt(facePairIndex(c.m, r.n), i0, j0, r.st);
        if (!isFiniteDepth(d)) break;
        vec3 seen = p0 + d * normalize(x - p0);
        z = clamp(dot(seen - a, dir), 1e-3 * len, len);
    }
    vec3 x = a + z * dir;

    // 2 and 3. Every tap through x; where some disagree, the side with the larger share.
    vec4 everyTap = vec4(0.0), agreeing = vec4(0.0), disagreeing = vec4(0.0);
    real agreeingWeight = 0.0, disagreeingWeight = 0.0;
    for (int tb = 0; tb < tv.count; ++tb) {
        for (int ta = 0; ta < tu.count; ++ta) {
            int i = tu.index[ta], j = tv.index[tb];
            vec3 p = samplePoint(c.m, i, j, halfExtents);
            Reprojection r = reproject(c.m, p, x, halfExtents);
            int pair = facePairIndex(c.m, r.ok ? r.n : c.n);
            vec2 st = r.ok ? r.st : c.st;
            real d = depthAt(pair, i, j, st);
            bool consistent =
                surface ? abs(d - length(x - p)) <= uDepthTolerance : !isFiniteDepth(d);
            real w = tu.weight[ta] * tv.weight[tb];
            real share = max(w, 0.0);
            vec4 colour = sampleView(pair, i, j, st);
            everyTap += w * colour;
            if (consistent) {
                agreeing += share * colour;
                agreeingWeight += share;
            } else {
                disagreeing += share * colour;
                disagreeingWeight += share;
            }
        }
    }
    return disagreeingWeight == 0.0
               ? everyTap
               : (agreeingWeight >= disagreeingWeight ? agreeing / agreeingWeight
                                                      : disagreeing / disagreeingWeight);
}
