// The box as proxy geometry: 36 vertices of 12 triangles from gl_VertexID, no buffers.
// Positions are box-local, so the rasteriser interpolates exact entry points at box scale.
#include "glsl_subset.glsl"
#include "shared/interface.glsl"
#include "shared/light_field_uniforms.glsl"

out vec3 vBoxPoint;
// The clip position again, for the pixel's ray: gl_FragCoord, which it replaces, came out of
// Mesa's llvmpipe mirrored in a framebuffer object once the same program had drawn into the
// window (the player's first frame direct, then depth of field or antialiasing passes).
out vec4 vClip;
flat out int vFace;

// Per face (in the face order +X..-Z), two counter-clockwise triangles seen from outside.
const int kCorners[36] = int[36](1, 3, 7, 1, 7, 5, 0, 4, 6, 0, 6, 2, 2, 6, 7, 2, 7, 3, 0, 1, 5, 0,
                                 5, 4, 4, 5, 7, 4, 7, 6, 0, 2, 3, 0, 3, 1);

void main() {
    int c = kCorners[gl_VertexID];
    vec3 corner =
        vec3((c & 1) != 0 ? 1.0 : -1.0, (c & 2) != 0 ? 1.0 : -1.0, (c & 4) != 0 ? 1.0 : -1.0);
    vBoxPoint = corner * uHalfExtents;
    vFace = gl_VertexID / 6;
    gl_Position = uViewProjection * vec4(vBoxPoint, 1.0);
    vClip = gl_Position;
}
