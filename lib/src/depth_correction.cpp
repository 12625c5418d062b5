#include "cslf/depth_correction.h"

#include <algorithm>
#include <cmath>

#include "cslf/error.h"
#include "cslf/light_field.h"
#include "cslf/shader_interface.h"
#include "light_field_reads.h"

namespace cslf {
namespace glsl {
namespace {

class DepthCorrectedSampler : LightFieldReads {
public:
    DepthCorrectedSampler(const LightField& lf, Interp mode) : LightFieldReads(lf, mode) {}

    glm::vec4 operator()(const cslf::RayCoords& c) {
        return glm::vec4(depthCorrectedSample({true, c.m, c.uv, c.n, c.st}, uHalfExtents));
    }

private:
#include "shared/depth_correction.glsl"
};

}  // namespace
}  // namespace glsl

double depthTolerance(const Box& box, int depthResolution) {
    const glm::dvec3 h = box.halfExtents;
    return kDepthTolerance * 2.0 * std::max(h.x, std::max(h.y, h.z)) / depthResolution;
}

double depthCorrectionTolerance(const Box& box, int depthResolution, int spatial) {
    return depthTolerance(box, std::min(depthResolution, std::max(1, spatial / 2)));
}

glm::vec4 sampleDepthCorrected(const LightField& lf, const RayCoords& c, Interp mode) {
    if (!lf.hasDepth()) {
        throw Error(std::string(interpName(mode)) +
                    " needs the light field's depth, and it has none");
    }
    return glsl::DepthCorrectedSampler(lf, mode)(c);
}

}  // namespace cslf
