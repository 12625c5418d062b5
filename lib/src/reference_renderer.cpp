#include "cslf/reference_renderer.h"

#include <atomic>

#include "cslf/parallel.h"
#include "cslf/ray_coords.h"

namespace cslf {

Rendering renderReference(const LightField& lf, const Camera& camera, Interp mode,
                          const Background& world) {
    Rendering r{Image(camera.width, camera.height), false, 0};
    const glm::dvec3 half = lf.box().halfExtents;
    const glm::dvec3 eye = camera.eye - lf.box().center;
    r.eyeInside = insideClosedBox(eye, half);
    std::atomic<int> uncovered{0};
    parallelFor(camera.height, [&](int y) {
        for (int x = 0; x < camera.width; ++x) {
            const glm::dvec3 direction = camera.rayDirection(x, y);
            const glm::vec3 background = world.radiance(direction);
            r.image.at(x, y) = glm::vec4(background, 0.0f);
            if (r.eyeInside) continue;
            const ClassifiedRay ray = classifyRay(eye, direction, half);
            if (ray.kind != RayClass::Hit) continue;
            if (!lf.covers(ray.coords)) {
                r.image.at(x, y) = glm::vec4(background, kUncoveredAlpha);
                ++uncovered;
                continue;
            }
            const glm::vec4 c = lf.sample(ray.coords, mode);
            r.image.at(x, y) = glm::vec4(glm::vec3(c) + (1.0f - c.a) * background, c.a);
        }
    });
    r.uncoveredPixels = uncovered.load();
    return r;
}

}  // namespace cslf
