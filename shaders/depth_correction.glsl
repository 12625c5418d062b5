// The depth-corrected modes of lib/include/cslf/depth_correction.h (where the method and
// its reasons are written up), line for line in float. Appended after light_field.frag,
// whose fetches it uses; main() there calls depthCorrectedSample.
#if CSLF_DEPTH_BC4
uniform usampler2DArray uDepth; // per stored view (D/4)^2 BC4 blocks, one RG32UI texel each
uniform vec2 uDepthRange;       // BC4 fractions: low, and (high - low) / 254
#else
uniform sampler2DArray uDepth;  // per stored view D x D distances, in the atlas's slot order
#endif
uniform int uDepthResolution;   // D
uniform int uDepthTiles;        // T: tiles per depth layer side
uniform float uDepthTolerance;  // kDepthTolerance depth texels of the box's longest side

const int kDepthIterations = 2;

vec3 samplePoint(int m, int i, int j, vec3 halfExtents);

// BC4 (docs/format.md; decodeBc4Block in lib/src/block_codec.cpp, the same integer and float
// operations): texel p = 4 row + column of a block's palette, in code units.
float bc4Code(uvec2 block, int p) {
    uint r0 = block.x & 0xffu, r1 = (block.x >> 8) & 0xffu;
    uint bit = 16u + 3u * uint(p);  // bits of the 64-bit block, little-endian
    uint k = (bit < 32u ? ((block.x >> bit) | (bit > 29u ? block.y << (32u - bit) : 0u))
                        : (block.y >> (bit - 32u))) & 7u;
    if (k == 0u) return float(r0);
    if (k == 1u) return float(r1);
    if (r0 > r1) return float((8u - k) * r0 + (k - 1u) * r1) * uintBitsToFloat(0x3E124925u);  // 1/7
    if (k < 6u) return float((6u - k) * r0 + (k - 1u) * r1) * uintBitsToFloat(0x3E4CCCCDu);   // 1/5
    return k == 6u ? 0.0 : 255.0;
}

// Empty and missing views are not stored: they see nothing (+inf).
float depthAt(int pair, int i, int j, vec2 st) {
    uint slot = viewSlot(pair, i, j);
    if (kSparse && slot >= kMissingView) return kBig;  // not below kBig: no surface (isFiniteDepth)
    vec2 layerAndTile = divMod(float(slot), float(uDepthTiles * uDepthTiles));
    vec2 rowAndColumn = divMod(layerAndTile.y, float(uDepthTiles));
    ivec2 tile = ivec2(rowAndColumn.y, rowAndColumn.x);
    ivec2 xy = clamp(ivec2(floor(st * float(uDepthResolution))), ivec2(0), ivec2(uDepthResolution - 1));
#if CSLF_DEPTH_BC4
    uvec2 block = texelFetch(uDepth, ivec3(tile * (uDepthResolution / 4) + (xy >> 2), int(layerAndTile.x)), 0).rg;
    float code = bc4Code(block, 4 * (xy.y & 3) + (xy.x & 3));
    if (code == 0.0) return kBig;  // nothing hit
    // The code's fraction of the ray from the sample point to the texel centre on face n.
    vec2 mk = divMod(float(pair), 5.0);
    int m = int(mk.x), k = int(mk.y);
    int n = k < m ? k : k + 1;
    vec3 b = facePoint(n, (vec2(xy) + 0.5) / float(uDepthResolution), uHalfExtents);
    return (uDepthRange.x + (code - 1.0) * uDepthRange.y) * length(b - samplePoint(m, i, j, uHalfExtents));
#else
    return texelFetch(uDepth, ivec3(tile * uDepthResolution + xy, int(layerAndTile.x)), 0).r;
#endif
}

vec4 sampleView(int pair, int i, int j, vec2 st) {
    bool nearest = kKernels == kNNI;
    return kVolumeLayout ? fetchVolume(pair, j, float(i), st, nearest)
                         : fetchAtlas(pair, i, j, st, nearest);
}

vec3 samplePoint(int m, int i, int j, vec3 halfExtents) {
    return facePoint(m, (vec2(i, j) + 0.5) / vec2(faceSamples(m)), halfExtents);
}

bool isFiniteDepth(float d) { return d < kBig; }

// Where the ray from sample point p (on face m) through x leaves the box.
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

vec4 depthCorrectedSample(RayCoords c, Taps1D tu, Taps1D tv, vec3 halfExtents) {
    vec3 a = facePoint(c.m, c.uv, halfExtents);
    vec3 b = facePoint(c.n, c.st, halfExtents);
    float len = length(b - a);
    vec3 dir = (b - a) / len;
    ivec2 samples = faceSamples(c.m);  // taps on other exit faces share face m's grid
    int i0 = clamp(int(floor(c.uv.x * float(samples.x))), 0, samples.x - 1);
    int j0 = clamp(int(floor(c.uv.y * float(samples.y))), 0, samples.y - 1);
    vec3 p0 = samplePoint(c.m, i0, j0, halfExtents);

    // 1. The surface point: the nearest surface the four closest sample points see towards
    // b, then refined from the nearest sample point.
    float z = len;
    bool surface = false;
    Taps1D bu = taps1D(kLinear, c.uv.x * float(samples.x) - 0.5, samples.x);
    Taps1D bv = taps1D(kLinear, c.uv.y * float(samples.y) - 0.5, samples.y);
    int pairN = facePairIndex(c.m, c.n);
    for (int q = 0; q < 4; ++q) {
        int i = bu.index[q & 1], j = bv.index[q >> 1];
        float d = depthAt(pairN, i, j, c.st);
        if (!isFiniteDepth(d)) continue;
        vec3 p = samplePoint(c.m, i, j, halfExtents);
        vec3 seen = p + d * normalize(b - p);
        float zk = clamp(dot(seen - a, dir), 1e-3 * len, len);
        z = surface ? min(z, zk) : zk;
        surface = true;
    }
    for (int iteration = 0; surface && iteration < kDepthIterations; ++iteration) {
        vec3 x = a + z * dir;
        Reprojection r = reproject(c.m, p0, x, halfExtents);
        if (!r.ok) break;
        float d = depthAt(facePairIndex(c.m, r.n), i0, j0, r.st);
        if (!isFiniteDepth(d)) break;
        vec3 seen = p0 + d * normalize(x - p0);
        z = clamp(dot(seen - a, dir), 1e-3 * len, len);
    }
    vec3 x = a + z * dir;

    // 2 and 3. Every tap through x; where some disagree, the side with the larger share.
    vec4 all = vec4(0.0), agreeing = vec4(0.0), disagreeing = vec4(0.0);
    float agreeingWeight = 0.0, disagreeingWeight = 0.0;
    for (int tb = 0; tb < tv.count; ++tb) {
        for (int ta = 0; ta < tu.count; ++ta) {
            int i = tu.index[ta], j = tv.index[tb];
            vec3 p = samplePoint(c.m, i, j, halfExtents);
            Reprojection r = reproject(c.m, p, x, halfExtents);
            int pair = facePairIndex(c.m, r.ok ? r.n : c.n);
            vec2 st = r.ok ? r.st : c.st;
            float d = depthAt(pair, i, j, st);
            bool consistent = surface ? abs(d - length(x - p)) <= uDepthTolerance : !isFiniteDepth(d);
            float w = tu.weight[ta] * tv.weight[tb];
            float share = max(w, 0.0);
            vec4 colour = sampleView(pair, i, j, st);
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
    return disagreeingWeight == 0.0 ? all
         : (agreeingWeight >= disagreeingWeight ? agreeing / agreeingWeight
                                                : disagreeing / disagreeingWeight);
}
