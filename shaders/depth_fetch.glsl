// The GPU's host of shared/depth_correction.glsl: the depth and colour of a view at (s, t)
// from the textures. Included by light_field.frag after its fetch functions.
#if CSLF_DEPTH_BC4
// per stored view (D/4)^2 BC4 blocks, one RG32UI texel each
layout(binding = kDepthUnit) uniform usampler2DArray uDepth;
#else
// per stored view D x D distances, in the atlas's slot order
layout(binding = kDepthUnit) uniform sampler2DArray uDepth;
#endif

vec3 samplePoint(int m, int i, int j, vec3 halfExtents);  // shared/depth_correction.glsl

// BC4 (docs/format.md; decodeBc4Block in lib/src/block_codec.cpp, the same integer and float
// operations): texel p = 4 row + column of a block's palette, in code units.
float bc4Code(uvec2 block, int p) {
    uint r0 = block.x & 0xffu, r1 = (block.x >> 8) & 0xffu;
    uint bit = 16u + 3u * uint(p);  // bits of the 64-bit block, little-endian
    uint k = (bit < 32u ? ((block.x >> bit) | (bit > 29u ? block.y << (32u - bit) : 0u))
                        : (block.y >> (bit - 32u))) &
             7u;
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
    ivec2 xy =
        clamp(ivec2(floor(st * float(uDepthResolution))), ivec2(0), ivec2(uDepthResolution - 1));
#if CSLF_DEPTH_BC4
    uvec2 block =
        texelFetch(uDepth, ivec3(tile * (uDepthResolution / 4) + (xy >> 2), int(layerAndTile.x)), 0)
            .rg;
    float code = bc4Code(block, 4 * (xy.y & 3) + (xy.x & 3));
    if (code == 0.0) return kBig;  // nothing hit
    // The code's fraction of the ray from the sample point to the texel centre on face n.
    vec2 mk = divMod(float(pair), 5.0);
    int m = int(mk.x), k = int(mk.y);
    int n = k < m ? k : k + 1;
    vec3 b = facePoint(n, (vec2(xy) + 0.5) / float(uDepthResolution), uHalfExtents);
    return (uDepthRange.x + (code - 1.0) * uDepthRange.y) *
           length(b - samplePoint(m, i, j, uHalfExtents));
#else
    return texelFetch(uDepth, ivec3(tile * uDepthResolution + xy, int(layerAndTile.x)), 0).r;
#endif
}

bool viewCaptured(int pair, int i, int j) {
    return !(kSparse && viewSlot(pair, i, j) == kMissingView);
}

vec4 sampleView(int pair, int i, int j, vec2 st) {
    bool nearest = kKernels == kNNI;
    return kVolumeLayout ? fetchVolume(pair, j, float(i), st, nearest)
                         : fetchAtlas(pair, i, j, st, nearest);
}
