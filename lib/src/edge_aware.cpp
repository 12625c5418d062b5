#include "cslf/edge_aware.h"

#include "cslf/depth_correction.h"
#include "cslf/error.h"
#include "cslf/light_field.h"
#include "cslf/shader_interface.h"
#include "light_field_reads.h"

namespace cslf {
namespace glsl {
namespace {

class EdgeAwareSampler : LightFieldReads {
public:
    explicit EdgeAwareSampler(const LightField& lf) : LightFieldReads(lf, Interp::EBLI) {}

    glm::vec4 operator()(const cslf::RayCoords& c) {
        return glm::vec4(edgeAwareSample({true, c.m, c.uv, c.n, c.st}, uHalfExtents));
    }

private:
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
