#include "cslf/edge_aware.h"

#include "cslf/depth_correction.h"
#include "cslf/error.h"
#include "cslf/light_field.h"
#include "cslf/shader_interface.h"

namespace cslf {
namespace glsl {
namespace {

// The host of shaders/shared/edge_aware.glsl (over depth_correction.glsl) on the CPU: what the
// shader reads from its uniforms and textures, read from the light field, under the shader's
// names. EBLI filters like BLI.
class EdgeAwareSampler : BoxMath, Interpolation {
public:
    explicit EdgeAwareSampler(const LightField& lf)
        : lf_(lf), kKernels(kBLI), uHalfExtents(lf.box().halfExtents),
          uDepthTolerance(depthTolerance(lf.box(), lf.depthResolution())) {}

    glm::vec4 operator()(const cslf::RayCoords& c) {
        return glm::vec4(edgeAwareSample({true, c.m, c.uv, c.n, c.st}, uHalfExtents));
    }

private:
    ivec2 faceSamples(int m) const { return lf_.samples(m); }
    real depthAt(int pair, int i, int j, vec2 st) const { return lf_.depthAt(pair, i, j, st); }
    vec4 sampleView(int pair, int i, int j, vec2 st) const {
        return lf_.sampleView(pair, i, j, st, Kernel1D::Linear);
    }

    const LightField& lf_;
    const int kKernels;
    const vec3 uHalfExtents;
    const real uDepthTolerance;

#include "shared/depth_correction.glsl"
#include "shared/edge_aware.glsl"
};

}  // namespace
}  // namespace glsl

glm::vec4 sampleEdgeAware(const LightField& lf, const RayCoords& c) {
    if (!lf.hasDepth()) throw Error("EBLI needs the light field's depth, and it has none");
    return glsl::EdgeAwareSampler(lf)(c);
}

}  // namespace cslf
