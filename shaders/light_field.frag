// Algorithm 1 of the paper per fragment: the ray from the eye through this point of the box,
// its light-field coordinates, and the interpolated colour. The baseline fetches every tap:
// 1 (NNI), 4 (LI), 16 (BLI) or 64 (BCI, CBSI) texels, with the bilinear (s, t) part done by
// the texture filter (so 1, 1, 4, 16, 16 fetches).
uniform sampler2DArray uViews;  // atlas layout, docs/format.md
uniform vec3 uHalfExtents;
uniform vec3 uForward;          // camera basis: forward, and right and up scaled so that
uniform vec3 uRight;            // the pixel at NDC (x, y) looks along
uniform vec3 uUp;               // uForward + x uRight + y uUp (docs/conventions.md)
uniform vec2 uViewportSize;
uniform int uAngular;           // N
uniform int uSpatial;           // W
uniform int uTilesPerSide;      // T
uniform int uMode;
uniform vec3 uBackground;

in vec3 vBoxPoint;
flat in int vFace;
out vec4 fragColour;

// The view's tile in the atlas and its layer.
ivec3 viewTile(int pair, int i, int j) {
    int g = (pair * uAngular + j) * uAngular + i;
    int perLayer = uTilesPerSide * uTilesPerSide;
    int k = g % perLayer;
    return ivec3(k % uTilesPerSide, k / uTilesPerSide, g / perLayer);
}

// One view at (s, t): nearest texel, or bilinear by the texture unit with clamp to the tile's
// edge (the coordinate is held inside the outermost texel centres, so no neighbour bleeds in).
vec4 fetchView(int pair, int i, int j, vec2 st, bool nearest) {
    ivec3 tile = viewTile(pair, i, j);
    float w = float(uSpatial);
    if (nearest) {
        ivec2 xy = clamp(ivec2(floor(st * w)), ivec2(0), ivec2(uSpatial - 1));
        return texelFetch(uViews, ivec3(tile.xy * uSpatial + xy, tile.z), 0);
    }
    vec2 xy = clamp(st * w - 0.5, vec2(0.0), vec2(w - 1.0));
    vec2 tc = (vec2(tile.xy) * w + xy + 0.5) / (w * float(uTilesPerSide));
    return texture(uViews, vec3(tc, float(tile.z)));
}

void main() {
    // The ray's direction comes from the camera basis: vBoxPoint - eye would cancel
    // catastrophically for an eye near the box. Its origin is the rasterised point, exact at
    // box scale however far the eye, snapped onto its face.
    vec2 ndc = 2.0 * gl_FragCoord.xy / uViewportSize - 1.0;
    vec3 d = uForward + ndc.x * uRight + ndc.y * uUp;
    RayCoords c = rayCoordsFromBoxPoint(snapToFace(vFace, vBoxPoint, uHalfExtents), d, uHalfExtents);
    if (!c.hit) {
        fragColour = vec4(uBackground, 0.0);
        return;
    }
    int pair = facePairIndex(c.m, c.n);
    int kernel = angularKernel(uMode);
    Taps1D tu = taps1D(kernel, c.uv.x * float(uAngular) - 0.5, uAngular);
    Taps1D tv = taps1D(kernel, c.uv.y * float(uAngular) - 0.5, uAngular);
    bool nearest = uMode == kNNI;
    vec4 sum = vec4(0.0);
    for (int b = 0; b < tv.count; ++b) {
        for (int a = 0; a < tu.count; ++a) {
            sum += tu.weight[a] * tv.weight[b] * fetchView(pair, tu.index[a], tv.index[b], c.st, nearest);
        }
    }
    fragColour = vec4(sum.rgb + (1.0 - sum.a) * uBackground, sum.a);
}
