// The uniforms of the light-field program and the background pass: one std140 block, which
// the renderer fills from its C++ compilation (player/light_field_uniforms.h, held to std140
// by static_asserts). CSLF_UNIFORM_BLOCK opens a std140 uniform block in GLSL and a struct of
// GL's float types in C++; the members are ordered so that C++'s natural layout is std140's
// (each vec3 followed by a scalar, each vec2 in a pair, arrays of ivec4).
CSLF_UNIFORM_BLOCK(LightFieldUniforms, kLightFieldUniformsBinding) {
    mat4 uViewProjection;  // box-local to clip space
    vec3 uHalfExtents;
    float uDepthTolerance;  // kDepthTolerance depth texels of the box's longest side
    vec3 uForward;          // the camera basis: forward, and right and up scaled so that
    int uAngular;           // N: the largest per-face count (the volume's slices)
    vec3 uRight;            // the pixel at NDC (x, y) looks along
    int uSpatial;           // W
    vec3 uUp;               // uForward + x uRight + y uUp (docs/conventions.md)
    int uDepthResolution;   // D
    vec3 uBackground;       // the world's colour, where it has no environment map
    int uDepthTiles;        // T: tiles per depth layer side
    vec2 uLog2Range;        // rgba8 / bc1 log2 codes: low, high stops
    vec2 uDepthRange;       // BC4 depth fractions: low, and (high - low) / 254
    ivec2 uTiles;           // atlas: T x T tiles per layer; volume: tiles across, down
    ivec2 uUnused;          // std140: the arrays start at a multiple of 16 bytes
    // Per-face grids (docs/conventions.md, "Sample grids"), read only when
    // CSLF_UNIFORM_GRID is 0: face f's Nu x Nv in xy; per pair p: Nu of its entry face, the
    // global index of its first view, and (volume) the tile of its row j = 0.
    ivec4 uFaceSamples[6];
    ivec4 uPairs[30];
};
