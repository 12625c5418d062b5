#include "cslf/depth_correction.h"

#include <algorithm>
#include <cmath>

#include "cslf/error.h"
#include "cslf/light_field.h"
#include "cslf/shader_interface.h"

namespace cslf {
namespace glsl {
namespace {

// The host of shaders/shared/depth_correction.glsl on the CPU: what the shader reads from its
// uniforms and textures, read from the light field, under the shader's names.
class DepthCorrectedSampler : BoxMath, Interpolation {
public:
    DepthCorrectedSampler(const LightField& lf, Interp mode)
        : lf_(lf), spatial_(cslf::spatialKernel(mode)), kKernels(int(paperMode(mode))),
          uDepthTolerance(depthTolerance(lf.box(), lf.depthResolution())) {}

    glm::vec4 operator()(const cslf::RayCoords& c) {
        return glm::vec4(depthCorrectedSample({true, c.m, c.uv, c.n, c.st}, lf_.box().halfExtents));
    }

private:
    ivec2 faceSamples(int m) const { return lf_.samples(m); }
    real depthAt(int pair, int i, int j, vec2 st) const { return lf_.depthAt(pair, i, j, st); }
    vec4 sampleView(int pair, int i, int j, vec2 st) const {
        return lf_.sampleView(pair, i, j, st, spatial_);
    }

    const LightField& lf_;
    const Kernel1D spatial_;
    const int kKernels;
    const real uDepthTolerance;

#include "shared/depth_correction.glsl"
};

}  // namespace
}  // namespace glsl

double depthTolerance(const Box& box, int depthResolution) {
    const glm::dvec3 h = box.halfExtents;
    return kDepthTolerance * 2.0 * std::max(h.x, std::max(h.y, h.z)) / depthResolution;
}

glm::vec4 sampleDepthCorrected(const LightField& lf, const RayCoords& c, Interp mode) {
    if (!lf.hasDepth()) {
        throw Error(std::string(interpName(mode)) +
                    " needs the light field's depth, and it has none");
    }
    return glsl::DepthCorrectedSampler(lf, mode)(c);
}

}  // namespace cslf
