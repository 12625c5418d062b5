// Procedural scenes whose colour along any ray is known in closed form. They sample a light
// field at any resolution without Blender and give exact novel views.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "cslf/box.h"
#include "cslf/camera.h"
#include "cslf/environment_map.h"
#include "cslf/image.h"
#include "cslf/light_field.h"
#include "cslf/light_field_file.h"

namespace cslf {

struct SurfaceHit {
    double distance = 0.0;  // along the normalised ray
    glm::vec3 radiance{0.0f};
};

class AnalyticScene {
public:
    virtual ~AnalyticScene() = default;
    // First surface along origin + t dir (dir normalised, t > 0), world coordinates.
    virtual std::optional<SurfaceHit> trace(const glm::dvec3& origin,
                                            const glm::dvec3& dir) const = 0;
    // A box that contains every surface strictly inside it.
    virtual Box box() const = 0;
};

// "matte": a textured emissive sphere over a textured floor (view-independent).
// "glossy": the same with a view-dependent highlight. Suffix "-offset" moves the scene (and
// its box) 1000 m away from the origin. "glossy-wide": three glossy spheres in a row over a
// floor 4.9 m x 1.7 m, in a box of 5.2 x 2 x 2 m (an elongated scene, for per-face grids).
std::unique_ptr<AnalyticScene> makeAnalyticScene(std::string_view name);
std::vector<std::string> analyticSceneNames();

// Samples the light field of `scene` on `box` at resolution `res`, with full-resolution depth
// (multithreaded).
LightField captureAnalytic(const AnalyticScene& scene, const Box& box, Resolution res);
// The same packed as cslf-pack packs a capture: colour in `codec`, depth at W / depthDivisor
// (each block's nearest) in depthCodec.
LightFieldFile packAnalytic(const AnalyticScene& scene, Resolution res, Codec codec,
                            int depthDivisor, DepthCodec depthCodec);

// A sky for tests: a ground-to-zenith gradient tinted by longitude,
// with an HDR sun (peak 8) at azimuth 30 degrees, elevation 40; smooth everywhere, including
// across the -X seam and at the poles.
glm::vec3 analyticSkyRadiance(const glm::dvec3& direction);
// analyticSkyRadiance at the texel centres of a width x width/2 map.
EnvironmentMap analyticSky(int width);

// The exact image of a camera: a ray that hits nothing sees the world.
Image renderAnalytic(const AnalyticScene& scene, const Camera& camera, const Background& world);

}  // namespace cslf
