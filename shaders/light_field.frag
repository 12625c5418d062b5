// Algorithm 1 of the paper per fragment: the ray from the eye through this point of the box,
// its light-field coordinates, and the interpolated colour.
//
// Two layouts (docs/format.md, player/gpu_light_field.h):
// - atlas (the paper's way, the baseline): every view a tile of a 2D array texture; the
//   texture filter does the bilinear (s, t) part and every (u, v) tap is its own fetch:
//   1, 1, 4, 16, 16 fetches for NNI, LI, BLI, BCI, CBSI. Holds block-compressed payloads.
// - volume: the N views along u of one (pair, v) row are the slices of a 3D texture, so the
//   filter is linear in u too. Pairs of u taps with weights of one sign become one fetch at
//   the weighted position (GPU Gems 2, ch. 20): 1, 1, 2, 12, 8 fetches. Uncompressed only.
// Both evaluate the same taps1D weights as the CPU reference.
//
// The depth-corrected modes (CSLF_MODE 5..9) read every angular tap on its own ray through
// the surface point (shared/depth_correction.glsl, over depth_fetch.glsl); EBLI (CSLF_MODE
// 10) is the edge-aware BLI of shared/edge_aware.glsl.
//
// The mode, the layout, sparseness, the environment and uniform sample grids are compile-time
// constants (CSLF_MODE, CSLF_VOLUME, CSLF_SPARSE, CSLF_ENVIRONMENT, CSLF_UNIFORM_GRID, defined
// by the renderer before this source): one program per combination, so
// each runs only its own code.
// llvmpipe, for one, executes both sides of a branch on a uniform.
#include "glsl_subset.glsl"
#include "shared/interface.glsl"
#include "shared/light_field_uniforms.glsl"
#include "shared/box.glsl"
#include "shared/interpolation.glsl"
#include "environment.glsl"

const int kMode = CSLF_MODE;  // Interp's order: the paper's five, the same depth-corrected, EBLI
const bool kEdgeAware = kMode == kEBLI;
const bool kDepthCorrected = kMode >= kDNNI && kMode <= kDCBSI;
// the paper's mode it filters like
const int kKernels = kEdgeAware ? kBLI : (kDepthCorrected ? kMode - kDNNI : kMode);
const bool kVolumeLayout = CSLF_VOLUME != 0;
layout(binding = kAtlasUnit) uniform sampler2DArray uAtlas;
layout(binding = kVolumeUnit) uniform sampler3D uVolume;
// With N x N on every face the per-face grids are arithmetic, which llvmpipe runs far faster
// than per-pixel reads of the uniform arrays.
const bool kUniformGrid = CSLF_UNIFORM_GRID != 0;
ivec2 faceSamples(int m) { return kUniformGrid ? ivec2(uAngular) : ivec2(uFaceSamples[m]); }
// Nu of a pair's entry face (no division by 5 per tap)
int pairSamplesU(int pair) { return kUniformGrid ? uAngular : uPairs[pair].x; }
int pairViewBase(int pair) { return kUniformGrid ? pair * uAngular * uAngular : uPairs[pair].y; }
int pairRowBase(int pair) { return kUniformGrid ? pair * uAngular : uPairs[pair].z; }
// view g at texel (g % kViewTableWidth, g / kViewTableWidth): slot, empty or missing
layout(binding = kViewTableUnit) uniform usampler2D uViewTable;

in vec3 vBoxPoint;
in vec4 vClip;
flat in int vFace;
out vec4 fragColour;

// Texel offset of (s, t) inside a W x W tile: held within the outermost texel centres, so the
// bilinear filter never reads a neighbouring tile (clamp to the tile's edge).
vec2 tileTexel(vec2 st) {
    float w = float(uSpatial);
    return clamp(st * w - 0.5, vec2(0.0), vec2(w - 1.0)) + 0.5;
}

// Quotient and remainder of small non-negative integers in float arithmetic (exact below
// 2^22): integer division has no vector instruction on CPUs, so llvmpipe would run it lane by
// lane, several times per fetch.
vec2 divMod(float a, float b) {
    float q = floor((a + 0.5) / b);
    return vec2(q, a - q * b);
}

// The view table (docs/format.md): the atlas slot of view (pair, i, j), or kEmptyView or
// kMissingView (shared/interface.glsl). A dense light field (every view stored, CSLF_SPARSE
// 0) skips the table: slot g is view g, and one fetch per tap is saved.
const bool kSparse = CSLF_SPARSE != 0;
uint viewSlot(int pair, int i, int j) {
    int g = pairViewBase(pair) + j * pairSamplesU(pair) + i;
    return kSparse ? texelFetch(uViewTable,
                                ivec2(g & (kViewTableWidth - 1), g >> kViewTableWidthLog2), 0)
                         .r
                   : uint(g);
}

#if CSLF_LOG2_CODES
// rgba8 / bc1 log2 codes (docs/format.md, "Colour encodings"), decoded texel by texel before
// the bilinear weights, as GL decodes sRGB codes and as the CPU reference reads every codec.
vec4 decodeCodes(vec4 c) {
    vec3 stops = uLog2Range.x + c.rgb * (uLog2Range.y - uLog2Range.x);
    return vec4(exp2(stops) - exp2(uLog2Range.x), c.a);
}
vec4 atlasTexel(ivec2 tile, int layer, ivec2 xy) {
    xy = clamp(xy, ivec2(0), ivec2(uSpatial - 1));
    return decodeCodes(texelFetch(uAtlas, ivec3(tile * uSpatial + xy, layer), 0));
}
#endif

vec4 fetchAtlas(int pair, int i, int j, vec2 st, bool nearest) {
    uint slot = viewSlot(pair, i, j);
    if (kSparse && slot >= kMissingView)
        return vec4(0.0);  // empty, or missing (as zeros, like the CPU)
    vec2 layerAndTile = divMod(float(slot), float(uTiles.x * uTiles.y));
    vec2 rowAndColumn = divMod(layerAndTile.y, float(uTiles.x));
    ivec2 tile = ivec2(rowAndColumn.y, rowAndColumn.x);
    int layer = int(layerAndTile.x);
    if (nearest) {
        ivec2 xy = clamp(ivec2(floor(st * float(uSpatial))), ivec2(0), ivec2(uSpatial - 1));
#if CSLF_LOG2_CODES
        return atlasTexel(tile, layer, xy);
#else
        return texelFetch(uAtlas, ivec3(tile * uSpatial + xy, layer), 0);
#endif
    }
#if CSLF_LOG2_CODES
    vec2 p = tileTexel(st) - 0.5;  // texel centres at integers, clamped to the view's edge
    ivec2 base = ivec2(floor(p));
    vec2 f = p - vec2(base);
    vec4 below =
        mix(atlasTexel(tile, layer, base), atlasTexel(tile, layer, base + ivec2(1, 0)), f.x);
    vec4 above = mix(atlasTexel(tile, layer, base + ivec2(0, 1)),
                     atlasTexel(tile, layer, base + ivec2(1, 1)), f.x);
    return mix(below, above, f.y);
#else
    vec2 tc = (vec2(tile * uSpatial) + tileTexel(st)) / vec2(uTiles * uSpatial);
    return texture(uAtlas, vec3(tc, float(layer)));
#endif
}

// Volume: tile (row base of the pair + j), slice coordinate a along u (sample i at a = i),
// clamped to the face's grid so the filter's clamp-to-edge matches the clamped taps of
// taps1D (slices past a face's Nu are zeros, never read).
vec4 fetchVolume(int pair, int j, float a, vec2 st, bool nearest) {
    vec2 rowAndColumn = divMod(float(pairRowBase(pair) + j), float(uTiles.x));
    ivec2 tile = ivec2(rowAndColumn.y, rowAndColumn.x);
    if (nearest) {
        ivec2 xy = clamp(ivec2(floor(st * float(uSpatial))), ivec2(0), ivec2(uSpatial - 1));
        return texelFetch(uVolume, ivec3(tile * uSpatial + xy, int(a)), 0);
    }
    vec2 tc = (vec2(tile * uSpatial) + tileTexel(st)) / vec2(uTiles * uSpatial);
    float z = (clamp(a, 0.0, float(pairSamplesU(pair) - 1)) + 0.5) / float(uAngular);
    return texture(uVolume, vec3(tc, z));
}

// One v row of the volume: the u taps of tu merged in pairs of one sign into linear fetches.
// A merged fetch at p + w_b / (w_a + w_b) between taps p and p + 1 equals the two taps,
// clamping included: a pair past the grid's edge clamps to the edge sample either way.
vec4 volumeRow(int pair, int j, Taps1D tu, vec2 st, bool nearest) {
    if (tu.count == 1) return fetchVolume(pair, j, float(tu.index[0]), st, nearest);
    if (tu.count == 2) return fetchVolume(pair, j, tu.base + tu.weight[1], st, false);
    vec4 w = tu.weight;       // taps at base - 1 .. base + 2
    if (kKernels == kCBSI) {  // B-spline weights are all positive: (0, 1) and (2, 3) merge
        return (w.x + w.y) * fetchVolume(pair, j, tu.base - 1.0 + w.y / (w.x + w.y), st, false) +
               (w.z + w.w) * fetchVolume(pair, j, tu.base + 1.0 + w.w / (w.z + w.w), st, false);
    }
    // Keys: the outer weights are negative, the inner two positive: only (1, 2) merges.
    return w.x * fetchVolume(pair, j, float(tu.index[0]), st, false) +
           (w.y + w.z) * fetchVolume(pair, j, tu.base + w.z / (w.y + w.z), st, false) +
           w.w * fetchVolume(pair, j, float(tu.index[3]), st, false);
}

#include "depth_fetch.glsl"
#include "shared/depth_correction.glsl"
#include "shared/edge_aware.glsl"

void main() {
    // The ray's direction comes from the camera basis at the pixel's place in the viewport
    // (vClip: light_field.vert): vBoxPoint - eye would cancel catastrophically for an eye near
    // the box. Its origin is the rasterised point, exact at box scale however far the eye,
    // snapped onto its face.
    vec2 ndc = vClip.xy / vClip.w;
    vec3 d = uForward + ndc.x * uRight + ndc.y * uUp;
    RayCoords c =
        rayCoordsFromBoxPoint(snapToFace(vFace, vBoxPoint, uHalfExtents), d, uHalfExtents);
    if (!c.hit) {
        fragColour = vec4(backgroundRadiance(d), 0.0);
        return;
    }
    int pair = facePairIndex(c.m, c.n);
    // Uncovered (docs/conventions.md): the nearest angular sample's view was not captured.
    ivec2 samples = faceSamples(c.m);
    Taps1D nearestU = taps1D(kNearest, c.uv.x * float(samples.x) - 0.5, samples.x);
    Taps1D nearestV = taps1D(kNearest, c.uv.y * float(samples.y) - 0.5, samples.y);
    if (kSparse && viewSlot(pair, nearestU.index[0], nearestV.index[0]) == kMissingView) {
        fragColour = vec4(backgroundRadiance(d), -1.0);
        return;
    }
    int kernel = angularKernel(kKernels);
    Taps1D tu = taps1D(kernel, c.uv.x * float(samples.x) - 0.5, samples.x);
    Taps1D tv = taps1D(kernel, c.uv.y * float(samples.y) - 0.5, samples.y);
    if (kEdgeAware) {
        vec4 e = edgeAwareSample(c, uHalfExtents);
        fragColour = vec4(e.rgb + (1.0 - e.a) * backgroundRadiance(d), e.a);
        return;
    }
    if (kDepthCorrected) {
        vec4 corrected = depthCorrectedSample(c, uHalfExtents);
        fragColour = vec4(corrected.rgb + (1.0 - corrected.a) * backgroundRadiance(d), corrected.a);
        return;
    }
    bool nearest = kKernels == kNNI;
    vec4 sum = vec4(0.0);
    for (int b = 0; b < tv.count; ++b) {
        if (kVolumeLayout) {
            sum += tv.weight[b] * volumeRow(pair, tv.index[b], tu, c.st, nearest);
            continue;
        }
        for (int a = 0; a < tu.count; ++a) {
            sum += tu.weight[a] * tv.weight[b] *
                   fetchAtlas(pair, tu.index[a], tv.index[b], c.st, nearest);
        }
    }
    fragColour = vec4(sum.rgb + (1.0 - sum.a) * backgroundRadiance(d), sum.a);
}
